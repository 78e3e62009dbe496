# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 8 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 41.241863364983764, sigma: 3.1068007283786785,
  units: deg, sigma_dof: 3.733538787165032, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-repose-s11,
    data-twisting_resistance-repose-s12, data-twisting_resistance-repose-s13, data-twisting_resistance-repose-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: heap_height, test: repose, sample: sample1, value: 0.06326829321189556, sigma: 0.006765195716408959,
  units: m, sigma_dof: 4.648423625495678, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-repose-s11,
    data-twisting_resistance-repose-s12, data-twisting_resistance-repose-s13, data-twisting_resistance-repose-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.14650165995947614, sigma: 0.005144185445317683,
  units: m, sigma_dof: 6.889183048334763, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-repose-s11,
    data-twisting_resistance-repose-s12, data-twisting_resistance-repose-s13, data-twisting_resistance-repose-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: cylinder_drag_fraction, test: repose, sample: sample1, value: 0.28286362800591835, sigma: 0.03244664476204683,
  units: '1', sigma_dof: 3.662779967521717, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-repose-s11,
    data-twisting_resistance-repose-s12, data-twisting_resistance-repose-s13, data-twisting_resistance-repose-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: porosity, test: specimen, sample: sample1, value: 0.47207796532489643, sigma: 0.02129299278322956,
  units: '1', sigma_dof: 4.938053389859401, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-specimen-s11,
    data-twisting_resistance-specimen-s12, data-twisting_resistance-specimen-s13, data-twisting_resistance-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 2.582730694844992, sigma: 0.10639246459067364,
  units: '1', sigma_dof: 15.883570528188566, kind: synthetic, source: 'scoria measurements from-runs:
    data-twisting_resistance-specimen-s11, data-twisting_resistance-specimen-s12, data-twisting_resistance-specimen-s13,
    data-twisting_resistance-specimen-s14; sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.2788307566333007, sigma: 0.08163228545305155,
  units: '1', sigma_dof: 4.18829290373878, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-specimen-s11,
    data-twisting_resistance-specimen-s12, data-twisting_resistance-specimen-s13, data-twisting_resistance-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.5181301239010786, sigma: 0.012995659207763454,
  units: '1', sigma_dof: 37.31439288179051, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-specimen-s11,
    data-twisting_resistance-specimen-s12, data-twisting_resistance-specimen-s13, data-twisting_resistance-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 1.008447934838873, sigma: 0.019015554589269894,
  units: '1', sigma_dof: 10.575084255803656, kind: synthetic, source: 'scoria measurements from-runs:
    data-twisting_resistance-specimen-s11, data-twisting_resistance-specimen-s12, data-twisting_resistance-specimen-s13,
    data-twisting_resistance-specimen-s14; sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
