# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 8 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 49.66298717896899, sigma: 4.162268431134551,
  units: deg, sigma_dof: 3.3788037150213577, kind: synthetic, source: 'scoria measurements from-runs:
    data-clumps-repose-s11, data-clumps-repose-s12, data-clumps-repose-s13, data-clumps-repose-s14; sigma:
    seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: heap_height, test: repose, sample: sample1, value: 0.05075884647338057, sigma: 0.004866937708476189,
  units: m, sigma_dof: 7.803210591196618, kind: synthetic, source: 'scoria measurements from-runs: data-clumps-repose-s11,
    data-clumps-repose-s12, data-clumps-repose-s13, data-clumps-repose-s14; sigma: seed sd of 4 runs;
    noise file seed 5; 2026-12-24'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.11635661146803797, sigma: 0.003321029233109333,
  units: m, sigma_dof: 88.62317159760039, kind: synthetic, source: 'scoria measurements from-runs: data-clumps-repose-s11,
    data-clumps-repose-s12, data-clumps-repose-s13, data-clumps-repose-s14; sigma: seed sd of 4 runs;
    noise file seed 5; 2026-12-24'}
- {name: porosity, test: specimen, sample: sample1, value: 0.4855219523806552, sigma: 0.023984324220901722,
  units: '1', sigma_dof: 4.395324608984078, kind: synthetic, source: 'scoria measurements from-runs: data-clumps-specimen-s11,
    data-clumps-specimen-s12, data-clumps-specimen-s13, data-clumps-specimen-s14; sigma: seed sd of 4
    runs; noise file seed 5; 2026-12-24'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 1.3906795899460684, sigma: 0.08493734473518016,
  units: '1', sigma_dof: 235.4458689386594, kind: synthetic, source: 'scoria measurements from-runs: data-clumps-specimen-s11,
    data-clumps-specimen-s12, data-clumps-specimen-s13, data-clumps-specimen-s14; sigma: seed sd of 4
    runs; noise file seed 5; 2026-12-24'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.9648955351597011, sigma: 0.03440028531351602,
  units: '1', sigma_dof: 165.38792804044925, kind: synthetic, source: 'scoria measurements from-runs:
    data-clumps-specimen-s11, data-clumps-specimen-s12, data-clumps-specimen-s13, data-clumps-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.42519679633930785, sigma: 0.01195644943801402,
  units: '1', sigma_dof: 127.17352556189398, kind: synthetic, source: 'scoria measurements from-runs:
    data-clumps-specimen-s11, data-clumps-specimen-s12, data-clumps-specimen-s13, data-clumps-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 0.9896391785014814, sigma: 0.01461270608745926,
  units: '1', sigma_dof: 68.9787723067476, kind: synthetic, source: 'scoria measurements from-runs: data-clumps-specimen-s11,
    data-clumps-specimen-s12, data-clumps-specimen-s13, data-clumps-specimen-s14; sigma: seed sd of 4
    runs; noise file seed 5; 2026-12-24'}
