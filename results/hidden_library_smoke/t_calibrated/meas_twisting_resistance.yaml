# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 8 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 37.99262843733366, sigma: 1.6367179204931397,
  units: deg, sigma_dof: 7.6382719460270865, kind: synthetic, source: 'scoria measurements from-runs:
    data-twisting_resistance-repose-s11, data-twisting_resistance-repose-s12, data-twisting_resistance-repose-s13,
    data-twisting_resistance-repose-s14; sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: heap_height, test: repose, sample: sample1, value: 0.055656147746538064, sigma: 0.008516236130426805,
  units: m, sigma_dof: 3.9102562069483535, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-repose-s11,
    data-twisting_resistance-repose-s12, data-twisting_resistance-repose-s13, data-twisting_resistance-repose-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.14755203886625787, sigma: 0.0050211765698391616,
  units: m, sigma_dof: 7.255353309995637, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-repose-s11,
    data-twisting_resistance-repose-s12, data-twisting_resistance-repose-s13, data-twisting_resistance-repose-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: porosity, test: specimen, sample: sample1, value: 0.46122320238065523, sigma: 0.01872071774576676,
  units: '1', sigma_dof: 5.873760004672733, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-specimen-s11,
    data-twisting_resistance-specimen-s12, data-twisting_resistance-specimen-s13, data-twisting_resistance-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 2.62825996326877, sigma: 0.12068166204287313,
  units: '1', sigma_dof: 9.54714748992495, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-specimen-s11,
    data-twisting_resistance-specimen-s12, data-twisting_resistance-specimen-s13, data-twisting_resistance-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.28518902494107073, sigma: 0.04801108570936374,
  units: '1', sigma_dof: 9.712822925163826, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-specimen-s11,
    data-twisting_resistance-specimen-s12, data-twisting_resistance-specimen-s13, data-twisting_resistance-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.5216551381957242, sigma: 0.012911745297174367,
  units: '1', sigma_dof: 39.90050966270902, kind: synthetic, source: 'scoria measurements from-runs: data-twisting_resistance-specimen-s11,
    data-twisting_resistance-specimen-s12, data-twisting_resistance-specimen-s13, data-twisting_resistance-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 0.9816449953794993, sigma: 0.019230617266953947,
  units: '1', sigma_dof: 10.174070860021668, kind: synthetic, source: 'scoria measurements from-runs:
    data-twisting_resistance-specimen-s11, data-twisting_resistance-specimen-s12, data-twisting_resistance-specimen-s13,
    data-twisting_resistance-specimen-s14; sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
