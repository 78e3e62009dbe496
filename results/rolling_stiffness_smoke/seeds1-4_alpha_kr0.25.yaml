# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 8 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 35.949060747313254, sigma: 0.8863505003716883,
  units: deg, kind: synthetic, source: 'scoria measurements from-runs: alpha_kr0.25-repose-s1, alpha_kr0.25-repose-s2,
    alpha_kr0.25-repose-s3, alpha_kr0.25-repose-s4; 2026-12-24'}
- {name: heap_height, test: repose, sample: sample1, value: 0.056805523006935, sigma: 0.005331561982934706,
  units: m, kind: synthetic, source: 'scoria measurements from-runs: alpha_kr0.25-repose-s1, alpha_kr0.25-repose-s2,
    alpha_kr0.25-repose-s3, alpha_kr0.25-repose-s4; 2026-12-24'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.15084979573692786, sigma: 0.004334295983816818,
  units: m, kind: synthetic, source: 'scoria measurements from-runs: alpha_kr0.25-repose-s1, alpha_kr0.25-repose-s2,
    alpha_kr0.25-repose-s3, alpha_kr0.25-repose-s4; 2026-12-24'}
- {name: porosity, test: specimen, sample: sample1, value: 0.4336325, sigma: 0.013939449116326878, units: '1',
  kind: synthetic, source: 'scoria measurements from-runs: alpha_kr0.25-specimen-s1, alpha_kr0.25-specimen-s2,
    alpha_kr0.25-specimen-s3, alpha_kr0.25-specimen-s4; 2026-12-24'}
- {name: coordination_number, test: specimen, sample: sample1, value: 3.26128663003663, sigma: 0.020691833870755703,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: alpha_kr0.25-specimen-s1, alpha_kr0.25-specimen-s2,
    alpha_kr0.25-specimen-s3, alpha_kr0.25-specimen-s4; 2026-12-24'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 2.5598063467856127, sigma: 0.06769238474535295,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: alpha_kr0.25-specimen-s1, alpha_kr0.25-specimen-s2,
    alpha_kr0.25-specimen-s3, alpha_kr0.25-specimen-s4; 2026-12-24'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.2620738500151676, sigma: 0.046187079238300045,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: alpha_kr0.25-specimen-s1, alpha_kr0.25-specimen-s2,
    alpha_kr0.25-specimen-s3, alpha_kr0.25-specimen-s4; 2026-12-24'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.5153856506867407, sigma: 0.013016650379015211,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: alpha_kr0.25-specimen-s1, alpha_kr0.25-specimen-s2,
    alpha_kr0.25-specimen-s3, alpha_kr0.25-specimen-s4; 2026-12-24'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 1.001979085244669, sigma: 0.008812326349741344,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: alpha_kr0.25-specimen-s1, alpha_kr0.25-specimen-s2,
    alpha_kr0.25-specimen-s3, alpha_kr0.25-specimen-s4; 2026-12-24'}
