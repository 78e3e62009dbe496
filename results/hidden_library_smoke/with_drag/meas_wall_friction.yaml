# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 8 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 36.97792751123007, sigma: 3.4296243361708876,
  units: deg, sigma_dof: 3.583401016282326, kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-repose-s11,
    data-wall_friction-repose-s12, data-wall_friction-repose-s13, data-wall_friction-repose-s14; sigma:
    seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: heap_height, test: repose, sample: sample1, value: 0.06248467639907806, sigma: 0.00613629820571748,
  units: m, sigma_dof: 5.1805020545223215, kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-repose-s11,
    data-wall_friction-repose-s12, data-wall_friction-repose-s13, data-wall_friction-repose-s14; sigma:
    seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.1469458348752715, sigma: 0.0046213282729074155,
  units: m, sigma_dof: 8.961594393275247, kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-repose-s11,
    data-wall_friction-repose-s12, data-wall_friction-repose-s13, data-wall_friction-repose-s14; sigma:
    seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: cylinder_drag_fraction, test: repose, sample: sample1, value: 0.2300844474096347, sigma: 0.024803478118747457,
  units: '1', sigma_dof: 4.27758616813871, kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-repose-s11,
    data-wall_friction-repose-s12, data-wall_friction-repose-s13, data-wall_friction-repose-s14; sigma:
    seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: porosity, test: specimen, sample: sample1, value: 0.4681429653248964, sigma: 0.0216044287512229,
  units: '1', sigma_dof: 4.859023306256053, kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-specimen-s11,
    data-wall_friction-specimen-s12, data-wall_friction-specimen-s13, data-wall_friction-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 2.515055516276347, sigma: 0.09317190085235899,
  units: '1', sigma_dof: 43.45195528589682, kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-specimen-s11,
    data-wall_friction-specimen-s12, data-wall_friction-specimen-s13, data-wall_friction-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.2686655103943784, sigma: 0.05457303182682147,
  units: '1', sigma_dof: 6.967685510651324, kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-specimen-s11,
    data-wall_friction-specimen-s12, data-wall_friction-specimen-s13, data-wall_friction-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.5160220874879257, sigma: 0.01358562501810066,
  units: '1', sigma_dof: 25.28984446856947, kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-specimen-s11,
    data-wall_friction-specimen-s12, data-wall_friction-specimen-s13, data-wall_friction-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 0.9950662470372896, sigma: 0.01779075269521674,
  units: '1', sigma_dof: 13.811804713131439, kind: synthetic, source: 'scoria measurements from-runs:
    data-wall_friction-specimen-s11, data-wall_friction-specimen-s12, data-wall_friction-specimen-s13,
    data-wall_friction-specimen-s14; sigma: seed sd of 4 runs; noise file seed 5; 2026-12-25'}
