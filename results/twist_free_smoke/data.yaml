# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 8 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 37.87643269071017, sigma: 2.8100535988478157,
  units: deg, sigma_dof: 3.933096738372516, kind: synthetic, source: 'scoria measurements from-runs: twisting_resistance-0-repose-s300-seed5,
    twisting_resistance-0-repose-s300-seed6, twisting_resistance-0-repose-s300-seed7, twisting_resistance-0-repose-s300-seed8;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: heap_height, test: repose, sample: sample1, value: 0.06468292993927306, sigma: 0.004411970294020355,
  units: m, sigma_dof: 10.378464724638881, kind: synthetic, source: 'scoria measurements from-runs: twisting_resistance-0-repose-s300-seed5,
    twisting_resistance-0-repose-s300-seed6, twisting_resistance-0-repose-s300-seed7, twisting_resistance-0-repose-s300-seed8;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.15046393452995532, sigma: 0.0057345150350172095,
  units: m, sigma_dof: 5.686824333088947, kind: synthetic, source: 'scoria measurements from-runs: twisting_resistance-0-repose-s300-seed5,
    twisting_resistance-0-repose-s300-seed6, twisting_resistance-0-repose-s300-seed7, twisting_resistance-0-repose-s300-seed8;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: cylinder_drag_fraction, test: repose, sample: sample1, value: 0.26562243393442425, sigma: 0.023584880237189184,
  units: '1', sigma_dof: 4.459197621320309, kind: synthetic, source: 'scoria measurements from-runs: twisting_resistance-0-repose-s300-seed5,
    twisting_resistance-0-repose-s300-seed6, twisting_resistance-0-repose-s300-seed7, twisting_resistance-0-repose-s300-seed8;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: porosity, test: specimen, sample: sample1, value: 0.46978421532489645, sigma: 0.021054572098477782,
  units: '1', sigma_dof: 5.002325648868198, kind: synthetic, source: 'scoria measurements from-runs: twisting_resistance-0-seed5,
    twisting_resistance-0-seed6, twisting_resistance-0-seed7, twisting_resistance-0-seed8; sigma: seed
    sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 2.654565926458038, sigma: 0.10839332532933361,
  units: '1', sigma_dof: 14.473310306309806, kind: synthetic, source: 'scoria measurements from-runs:
    twisting_resistance-0-seed5, twisting_resistance-0-seed6, twisting_resistance-0-seed7, twisting_resistance-0-seed8;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.19811507695202504, sigma: 0.061301404948661486,
  units: '1', sigma_dof: 5.66825932549553, kind: synthetic, source: 'scoria measurements from-runs: twisting_resistance-0-seed5,
    twisting_resistance-0-seed6, twisting_resistance-0-seed7, twisting_resistance-0-seed8; sigma: seed
    sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.5175861344921905, sigma: 0.012618238895320396,
  units: '1', sigma_dof: 52.06380963248036, kind: synthetic, source: 'scoria measurements from-runs: twisting_resistance-0-seed5,
    twisting_resistance-0-seed6, twisting_resistance-0-seed7, twisting_resistance-0-seed8; sigma: seed
    sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 1.0034121065137964, sigma: 0.018378340354183266,
  units: '1', sigma_dof: 12.016829864590505, kind: synthetic, source: 'scoria measurements from-runs:
    twisting_resistance-0-seed5, twisting_resistance-0-seed6, twisting_resistance-0-seed7, twisting_resistance-0-seed8;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
