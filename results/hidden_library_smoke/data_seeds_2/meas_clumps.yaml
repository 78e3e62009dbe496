# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 4 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 51.7698160168519, sigma: 1.011128033380539,
  units: deg, kind: synthetic, source: 'scoria measurements from-runs: data-clumps-repose-s11, data-clumps-repose-s12;
    noise file seed 5; 2026-12-24'}
- {name: heap_height, test: repose, sample: sample1, value: 0.05382303487005557, sigma: 0.003114834819244023,
  units: m, kind: synthetic, source: 'scoria measurements from-runs: data-clumps-repose-s11, data-clumps-repose-s12;
    noise file seed 5; 2026-12-24'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.11679590162426881, sigma: 0.003040455215639726,
  units: m, kind: synthetic, source: 'scoria measurements from-runs: data-clumps-repose-s11, data-clumps-repose-s12;
    noise file seed 5; 2026-12-24'}
- {name: porosity, test: specimen, sample: sample1, value: 0.4906969523806552, sigma: 0.037542513401475915,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-clumps-specimen-s11, data-clumps-specimen-s12;
    noise file seed 5; 2026-12-24'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 1.3979617841890497, sigma: 0.08410188470994029,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-clumps-specimen-s11, data-clumps-specimen-s12;
    noise file seed 5; 2026-12-24'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.9690542906221747, sigma: 0.03263407253386171,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-clumps-specimen-s11, data-clumps-specimen-s12;
    noise file seed 5; 2026-12-24'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.42583322998081563, sigma: 0.011120430872317047,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-clumps-specimen-s11, data-clumps-specimen-s12;
    noise file seed 5; 2026-12-24'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 0.9924012551888134, sigma: 0.013432522097175773,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-clumps-specimen-s11, data-clumps-specimen-s12;
    noise file seed 5; 2026-12-24'}
