# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 8 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 33.16271042240756, sigma: 2.6929891511055266,
  units: deg, sigma_dof: 4.036409839539794, kind: synthetic, source: 'scoria measurements from-runs: data-rolling_resistance_weaker-repose-s11,
    data-rolling_resistance_weaker-repose-s12, data-rolling_resistance_weaker-repose-s13, data-rolling_resistance_weaker-repose-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: heap_height, test: repose, sample: sample1, value: 0.056822579209618064, sigma: 0.008070694231671916,
  units: m, sigma_dof: 4.039059700663505, kind: synthetic, source: 'scoria measurements from-runs: data-rolling_resistance_weaker-repose-s11,
    data-rolling_resistance_weaker-repose-s12, data-rolling_resistance_weaker-repose-s13, data-rolling_resistance_weaker-repose-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.16250463187899034, sigma: 0.009735415161981155,
  units: m, sigma_dof: 3.662555430467733, kind: synthetic, source: 'scoria measurements from-runs: data-rolling_resistance_weaker-repose-s11,
    data-rolling_resistance_weaker-repose-s12, data-rolling_resistance_weaker-repose-s13, data-rolling_resistance_weaker-repose-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: porosity, test: specimen, sample: sample1, value: 0.45948945238065525, sigma: 0.026787902431259274,
  units: '1', sigma_dof: 4.050169170887004, kind: synthetic, source: 'scoria measurements from-runs: data-rolling_resistance_weaker-specimen-s11,
    data-rolling_resistance_weaker-specimen-s12, data-rolling_resistance_weaker-specimen-s13, data-rolling_resistance_weaker-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 2.733824672509713, sigma: 0.09481442309843677,
  units: '1', sigma_dof: 36.14888214829936, kind: synthetic, source: 'scoria measurements from-runs: data-rolling_resistance_weaker-specimen-s11,
    data-rolling_resistance_weaker-specimen-s12, data-rolling_resistance_weaker-specimen-s13, data-rolling_resistance_weaker-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.22706249038279794, sigma: 0.05129688157468857,
  units: '1', sigma_dof: 8.039950289675689, kind: synthetic, source: 'scoria measurements from-runs: data-rolling_resistance_weaker-specimen-s11,
    data-rolling_resistance_weaker-specimen-s12, data-rolling_resistance_weaker-specimen-s13, data-rolling_resistance_weaker-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.5158695067455003, sigma: 0.014253132511622255,
  units: '1', sigma_dof: 18.345456485714077, kind: synthetic, source: 'scoria measurements from-runs:
    data-rolling_resistance_weaker-specimen-s11, data-rolling_resistance_weaker-specimen-s12, data-rolling_resistance_weaker-specimen-s13,
    data-rolling_resistance_weaker-specimen-s14; sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 1.019503111867638, sigma: 0.07656334409565205,
  units: '1', sigma_dof: 3.1807589240655756, kind: synthetic, source: 'scoria measurements from-runs:
    data-rolling_resistance_weaker-specimen-s11, data-rolling_resistance_weaker-specimen-s12, data-rolling_resistance_weaker-specimen-s13,
    data-rolling_resistance_weaker-specimen-s14; sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
