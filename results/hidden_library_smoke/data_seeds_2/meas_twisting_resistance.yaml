# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 4 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 37.47163791138817, sigma: 1.008646448654382,
  units: deg, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-repose-s11,
    data-twisting_resistance-repose-s12; noise file seed 5; 2026-12-23'}
- {name: heap_height, test: repose, sample: sample1, value: 0.05054907411064557, sigma: 0.003886465688643061,
  units: m, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-repose-s11,
    data-twisting_resistance-repose-s12; noise file seed 5; 2026-12-23'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.1475568618143188, sigma: 0.0037446462273459298,
  units: m, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-repose-s11,
    data-twisting_resistance-repose-s12; noise file seed 5; 2026-12-23'}
- {name: porosity, test: specimen, sample: sample1, value: 0.45472695238065525, sigma: 0.015759134256043375,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-specimen-s11,
    data-twisting_resistance-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 2.585739296721874, sigma: 0.10437016221314892,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-specimen-s11,
    data-twisting_resistance-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.28118427391174255, sigma: 0.04330485677538256,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-specimen-s11,
    data-twisting_resistance-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.5270119959808097, sigma: 0.01189844719084476,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-specimen-s11,
    data-twisting_resistance-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 0.980160719594578, sigma: 0.02738978640929604,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-specimen-s11,
    data-twisting_resistance-specimen-s12; noise file seed 5; 2026-12-23'}
