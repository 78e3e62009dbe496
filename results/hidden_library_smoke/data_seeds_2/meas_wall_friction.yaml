# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 4 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 32.302018079636255, sigma: 3.1398764735837057,
  units: deg, kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-repose-s11,
    data-wall_friction-repose-s12; noise file seed 5; 2026-12-23'}
- {name: heap_height, test: repose, sample: sample1, value: 0.05637313881806057, sigma: 0.003077082227673562,
  units: m, kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-repose-s11, data-wall_friction-repose-s12;
    noise file seed 5; 2026-12-23'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.14474583348715866, sigma: 0.006389005140282474,
  units: m, kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-repose-s11, data-wall_friction-repose-s12;
    noise file seed 5; 2026-12-23'}
- {name: porosity, test: specimen, sample: sample1, value: 0.46238695238065525, sigma: 0.02124906144986174,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-specimen-s11,
    data-wall_friction-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 2.637505828113614, sigma: 0.10216117094744644,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-specimen-s11,
    data-wall_friction-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.28059344077734294, sigma: 0.07985070739222808,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-specimen-s11,
    data-wall_friction-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.5232947784506305, sigma: 0.015456590222933725,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-specimen-s11,
    data-wall_friction-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 0.9936980220295969, sigma: 0.02141695970559394,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-wall_friction-specimen-s11,
    data-wall_friction-specimen-s12; noise file seed 5; 2026-12-23'}
