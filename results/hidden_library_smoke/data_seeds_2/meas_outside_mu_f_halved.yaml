# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 4 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 39.1225375638141, sigma: 2.3029453364621246,
  units: deg, kind: synthetic, source: 'scoria measurements from-runs: data-outside_mu_f_halved-repose-s11,
    data-outside_mu_f_halved-repose-s12; noise file seed 5; 2026-12-23'}
- {name: heap_height, test: repose, sample: sample1, value: 0.046855938505385566, sigma: 0.004168111577302497,
  units: m, kind: synthetic, source: 'scoria measurements from-runs: data-outside_mu_f_halved-repose-s11,
    data-outside_mu_f_halved-repose-s12; noise file seed 5; 2026-12-23'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.14257654879298548, sigma: 0.00321712766585766,
  units: m, kind: synthetic, source: 'scoria measurements from-runs: data-outside_mu_f_halved-repose-s11,
    data-outside_mu_f_halved-repose-s12; noise file seed 5; 2026-12-23'}
- {name: porosity, test: specimen, sample: sample1, value: 0.4349969523806552, sigma: 0.042210306946289765,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-outside_mu_f_halved-specimen-s11,
    data-outside_mu_f_halved-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 3.0423876614867345, sigma: 0.14287698821794378,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-outside_mu_f_halved-specimen-s11,
    data-outside_mu_f_halved-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.1672847752247051, sigma: 0.0390996647505267,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-outside_mu_f_halved-specimen-s11,
    data-outside_mu_f_halved-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.5032472498018868, sigma: 0.011020895137317495,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-outside_mu_f_halved-specimen-s11,
    data-outside_mu_f_halved-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 1.0026879363206782, sigma: 0.013000746765032493,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-outside_mu_f_halved-specimen-s11,
    data-outside_mu_f_halved-specimen-s12; noise file seed 5; 2026-12-23'}
