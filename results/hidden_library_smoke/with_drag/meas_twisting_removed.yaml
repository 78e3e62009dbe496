# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 8 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 35.90805458110189, sigma: 2.30660044594521,
  units: deg, sigma_dof: 4.549479340660403, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_removed-repose-s11,
    data-twisting_removed-repose-s12, data-twisting_removed-repose-s13, data-twisting_removed-repose-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: heap_height, test: repose, sample: sample1, value: 0.054516244515725565, sigma: 0.003972297166002598,
  units: m, sigma_dof: 16.253180517750856, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_removed-repose-s11,
    data-twisting_removed-repose-s12, data-twisting_removed-repose-s13, data-twisting_removed-repose-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.1471212953056378, sigma: 0.0045742951177255246,
  units: m, sigma_dof: 9.23764426419662, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_removed-repose-s11,
    data-twisting_removed-repose-s12, data-twisting_removed-repose-s13, data-twisting_removed-repose-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: cylinder_drag_fraction, test: repose, sample: sample1, value: 0.34712102233506675, sigma: 0.08441975469412082,
  units: '1', sigma_dof: 3.0859962520083024, kind: synthetic, source: 'scoria measurements from-runs:
    data-twisting_removed-repose-s11, data-twisting_removed-repose-s12, data-twisting_removed-repose-s13,
    data-twisting_removed-repose-s14; sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: porosity, test: specimen, sample: sample1, value: 0.46025171532489645, sigma: 0.02489895626159191,
  units: '1', sigma_dof: 4.264903965900504, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_removed-specimen-s11,
    data-twisting_removed-specimen-s12, data-twisting_removed-specimen-s13, data-twisting_removed-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 2.5966415553132944, sigma: 0.1085384739436207,
  units: '1', sigma_dof: 14.381183633859267, kind: synthetic, source: 'scoria measurements from-runs:
    data-twisting_removed-specimen-s11, data-twisting_removed-specimen-s12, data-twisting_removed-specimen-s13,
    data-twisting_removed-specimen-s14; sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.2488023070611517, sigma: 0.07464552834635982,
  units: '1', sigma_dof: 4.503022749573902, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_removed-specimen-s11,
    data-twisting_removed-specimen-s12, data-twisting_removed-specimen-s13, data-twisting_removed-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.5166331576072769, sigma: 0.013311984161484044,
  units: '1', sigma_dof: 29.81823315022813, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_removed-specimen-s11,
    data-twisting_removed-specimen-s12, data-twisting_removed-specimen-s13, data-twisting_removed-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 1.0132135142979843, sigma: 0.017401979750375045,
  units: '1', sigma_dof: 15.360879379903787, kind: synthetic, source: 'scoria measurements from-runs:
    data-twisting_removed-specimen-s11, data-twisting_removed-specimen-s12, data-twisting_removed-specimen-s13,
    data-twisting_removed-specimen-s14; sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
