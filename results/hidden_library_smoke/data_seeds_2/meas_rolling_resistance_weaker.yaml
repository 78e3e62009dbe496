# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 4 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 31.59550714605867, sigma: 2.820301994279497,
  units: deg, kind: synthetic, source: 'scoria measurements from-runs: data-rolling_resistance_weaker-repose-s11,
    data-rolling_resistance_weaker-repose-s12; noise file seed 5; 2026-12-23'}
- {name: heap_height, test: repose, sample: sample1, value: 0.051674104022235566, sigma: 0.008320286667509018,
  units: m, kind: synthetic, source: 'scoria measurements from-runs: data-rolling_resistance_weaker-repose-s11,
    data-rolling_resistance_weaker-repose-s12; noise file seed 5; 2026-12-23'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.1598678295171009, sigma: 0.012500619147861918,
  units: m, kind: synthetic, source: 'scoria measurements from-runs: data-rolling_resistance_weaker-repose-s11,
    data-rolling_resistance_weaker-repose-s12; noise file seed 5; 2026-12-23'}
- {name: porosity, test: specimen, sample: sample1, value: 0.4541119523806552, sigma: 0.0335262212678375,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-rolling_resistance_weaker-specimen-s11,
    data-rolling_resistance_weaker-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 2.7304755106154044, sigma: 0.09017395999725297,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-rolling_resistance_weaker-specimen-s11,
    data-rolling_resistance_weaker-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.22230984087283118, sigma: 0.051639197826667156,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-rolling_resistance_weaker-specimen-s11,
    data-rolling_resistance_weaker-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.5215119424836312, sigma: 0.015449314040261133,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-rolling_resistance_weaker-specimen-s11,
    data-rolling_resistance_weaker-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 1.0596819188155304, sigma: 0.10372159207713043,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-rolling_resistance_weaker-specimen-s11,
    data-rolling_resistance_weaker-specimen-s12; noise file seed 5; 2026-12-23'}
