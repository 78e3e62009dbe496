# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 8 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 37.01436368308385, sigma: 3.5280430643829295,
  units: deg, sigma_dof: 3.5470452802400234, kind: synthetic, source: 'scoria measurements from-runs:
    data-outside_gsd_cut-repose-s11, data-outside_gsd_cut-repose-s12, data-outside_gsd_cut-repose-s13,
    data-outside_gsd_cut-repose-s14; sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: heap_height, test: repose, sample: sample1, value: 0.06282499542595056, sigma: 0.009546767813027596,
  units: m, sigma_dof: 3.6934233985977087, kind: synthetic, source: 'scoria measurements from-runs: data-outside_gsd_cut-repose-s11,
    data-outside_gsd_cut-repose-s12, data-outside_gsd_cut-repose-s13, data-outside_gsd_cut-repose-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.14194238148191388, sigma: 0.008854292753409933,
  units: m, sigma_dof: 3.8285700189489202, kind: synthetic, source: 'scoria measurements from-runs: data-outside_gsd_cut-repose-s11,
    data-outside_gsd_cut-repose-s12, data-outside_gsd_cut-repose-s13, data-outside_gsd_cut-repose-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: porosity, test: specimen, sample: sample1, value: 0.4688907023806552, sigma: 0.01731926594624226,
  units: '1', sigma_dof: 6.750968352421803, kind: synthetic, source: 'scoria measurements from-runs: data-outside_gsd_cut-specimen-s11,
    data-outside_gsd_cut-specimen-s12, data-outside_gsd_cut-specimen-s13, data-outside_gsd_cut-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 2.60187250164299, sigma: 0.11560751966489986,
  units: '1', sigma_dof: 11.046152917404354, kind: synthetic, source: 'scoria measurements from-runs:
    data-outside_gsd_cut-specimen-s11, data-outside_gsd_cut-specimen-s12, data-outside_gsd_cut-specimen-s13,
    data-outside_gsd_cut-specimen-s14; sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.2647100983605602, sigma: 0.04151156810441105,
  units: '1', sigma_dof: 18.22141896268063, kind: synthetic, source: 'scoria measurements from-runs: data-outside_gsd_cut-specimen-s11,
    data-outside_gsd_cut-specimen-s12, data-outside_gsd_cut-specimen-s13, data-outside_gsd_cut-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.537523991512859, sigma: 0.016371762835040674,
  units: '1', sigma_dof: 9.96928097959978, kind: synthetic, source: 'scoria measurements from-runs: data-outside_gsd_cut-specimen-s11,
    data-outside_gsd_cut-specimen-s12, data-outside_gsd_cut-specimen-s13, data-outside_gsd_cut-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 0.993148143335305, sigma: 0.01560802235580046,
  units: '1', sigma_dof: 31.982652240113755, kind: synthetic, source: 'scoria measurements from-runs:
    data-outside_gsd_cut-specimen-s11, data-outside_gsd_cut-specimen-s12, data-outside_gsd_cut-specimen-s13,
    data-outside_gsd_cut-specimen-s14; sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
