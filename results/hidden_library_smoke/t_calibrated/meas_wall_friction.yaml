# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 8 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 35.02036096390231, sigma: 3.716104701793009,
  units: deg, sigma_dof: 3.486688350742889, kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-repose-s11,
    data-wall_friction-repose-s12, data-wall_friction-repose-s13, data-wall_friction-repose-s14; sigma:
    seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: heap_height, test: repose, sample: sample1, value: 0.057229585305328075, sigma: 0.0037409435666765837,
  units: m, sigma_dof: 23.552349425721196, kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-repose-s11,
    data-wall_friction-repose-s12, data-wall_friction-repose-s13, data-wall_friction-repose-s14; sigma:
    seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.1472907443249487, sigma: 0.0055114117293987895,
  units: m, sigma_dof: 6.058061024900544, kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-repose-s11,
    data-wall_friction-repose-s12, data-wall_friction-repose-s13, data-wall_friction-repose-s14; sigma:
    seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: porosity, test: specimen, sample: sample1, value: 0.4631832023806552, sigma: 0.020741181810992996,
  units: '1', sigma_dof: 5.092253248892565, kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-specimen-s11,
    data-wall_friction-specimen-s12, data-wall_friction-specimen-s13, data-wall_friction-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 2.6785793646792717, sigma: 0.11333793446082617,
  units: '1', sigma_dof: 11.915462466317846, kind: synthetic, source: 'scoria measurements from-runs:
    data-wall_friction-specimen-s11, data-wall_friction-specimen-s12, data-wall_friction-specimen-s13,
    data-wall_friction-specimen-s14; sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.2518664073671433, sigma: 0.07089050250811015,
  units: '1', sigma_dof: 4.731902506840808, kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-specimen-s11,
    data-wall_friction-specimen-s12, data-wall_friction-specimen-s13, data-wall_friction-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.5190826504729515, sigma: 0.01359311444087586,
  units: '1', sigma_dof: 25.184116448563024, kind: synthetic, source: 'scoria measurements from-runs:
    data-wall_friction-specimen-s11, data-wall_friction-specimen-s12, data-wall_friction-specimen-s13,
    data-wall_friction-specimen-s14; sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 0.9922254874653657, sigma: 0.01675844152157154,
  units: '1', sigma_dof: 18.91558629484659, kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-specimen-s11,
    data-wall_friction-specimen-s12, data-wall_friction-specimen-s13, data-wall_friction-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
