# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 8 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 37.59074079470528, sigma: 2.5699578746993716,
  units: deg, sigma_dof: 4.166036699361526, kind: synthetic, source: 'scoria measurements from-runs: data-outside_mu_f_halved-repose-s11,
    data-outside_mu_f_halved-repose-s12, data-outside_mu_f_halved-repose-s13, data-outside_mu_f_halved-repose-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: heap_height, test: repose, sample: sample1, value: 0.04798276239948306, sigma: 0.004899267302003067,
  units: m, sigma_dof: 7.678917324669938, kind: synthetic, source: 'scoria measurements from-runs: data-outside_mu_f_halved-repose-s11,
    data-outside_mu_f_halved-repose-s12, data-outside_mu_f_halved-repose-s13, data-outside_mu_f_halved-repose-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.14436302272467316, sigma: 0.004062326209932779,
  units: m, sigma_dof: 14.51473440254739, kind: synthetic, source: 'scoria measurements from-runs: data-outside_mu_f_halved-repose-s11,
    data-outside_mu_f_halved-repose-s12, data-outside_mu_f_halved-repose-s13, data-outside_mu_f_halved-repose-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: porosity, test: specimen, sample: sample1, value: 0.44400070238065525, sigma: 0.032230492129607116,
  units: '1', sigma_dof: 3.673149146614833, kind: synthetic, source: 'scoria measurements from-runs: data-outside_mu_f_halved-specimen-s11,
    data-outside_mu_f_halved-specimen-s12, data-outside_mu_f_halved-specimen-s13, data-outside_mu_f_halved-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 3.015440202957236, sigma: 0.11069201442871213,
  units: '1', sigma_dof: 13.148330688164425, kind: synthetic, source: 'scoria measurements from-runs:
    data-outside_mu_f_halved-specimen-s11, data-outside_mu_f_halved-specimen-s12, data-outside_mu_f_halved-specimen-s13,
    data-outside_mu_f_halved-specimen-s14; sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.1698109565423272, sigma: 0.0357466791788283,
  units: '1', sigma_dof: 76.03175723703731, kind: synthetic, source: 'scoria measurements from-runs: data-outside_mu_f_halved-specimen-s11,
    data-outside_mu_f_halved-specimen-s12, data-outside_mu_f_halved-specimen-s13, data-outside_mu_f_halved-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.5015800538245456, sigma: 0.011186936547434988,
  units: '1', sigma_dof: 2731.3844736608557, kind: synthetic, source: 'scoria measurements from-runs:
    data-outside_mu_f_halved-specimen-s11, data-outside_mu_f_halved-specimen-s12, data-outside_mu_f_halved-specimen-s13,
    data-outside_mu_f_halved-specimen-s14; sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 0.9886181199364036, sigma: 0.024267526175814243,
  units: '1', sigma_dof: 5.900719904272519, kind: synthetic, source: 'scoria measurements from-runs: data-outside_mu_f_halved-specimen-s11,
    data-outside_mu_f_halved-specimen-s12, data-outside_mu_f_halved-specimen-s13, data-outside_mu_f_halved-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
