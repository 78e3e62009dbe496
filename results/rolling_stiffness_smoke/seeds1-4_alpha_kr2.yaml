# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 8 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 35.724659988115775, sigma: 2.233959209489424,
  units: deg, kind: synthetic, source: 'scoria measurements from-runs: baseline-repose-s1, baseline-repose-s2,
    baseline-repose-s3, baseline-repose-s4; 2026-12-24'}
- {name: heap_height, test: repose, sample: sample1, value: 0.06582200129395249, sigma: 0.009754158759197586,
  units: m, kind: synthetic, source: 'scoria measurements from-runs: baseline-repose-s1, baseline-repose-s2,
    baseline-repose-s3, baseline-repose-s4; 2026-12-24'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.15118516203268376, sigma: 0.003698874336367913,
  units: m, kind: synthetic, source: 'scoria measurements from-runs: baseline-repose-s1, baseline-repose-s2,
    baseline-repose-s3, baseline-repose-s4; 2026-12-24'}
- {name: porosity, test: specimen, sample: sample1, value: 0.44401375000000004, sigma: 0.01595868852955447,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: baseline-specimen-s1, baseline-specimen-s2,
    baseline-specimen-s3, baseline-specimen-s4; 2026-12-24'}
- {name: coordination_number, test: specimen, sample: sample1, value: 3.084065934065934, sigma: 0.19860023071450308,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: baseline-specimen-s1, baseline-specimen-s2,
    baseline-specimen-s3, baseline-specimen-s4; 2026-12-24'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 2.5354124819000288, sigma: 0.053239640822127766,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: baseline-specimen-s1, baseline-specimen-s2,
    baseline-specimen-s3, baseline-specimen-s4; 2026-12-24'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.30540251715665717, sigma: 0.022516261888192664,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: baseline-specimen-s1, baseline-specimen-s2,
    baseline-specimen-s3, baseline-specimen-s4; 2026-12-24'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.52277942334864, sigma: 0.014929808696976743,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: baseline-specimen-s1, baseline-specimen-s2,
    baseline-specimen-s3, baseline-specimen-s4; 2026-12-24'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 0.9959948198754152, sigma: 0.021710746868890952,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: baseline-specimen-s1, baseline-specimen-s2,
    baseline-specimen-s3, baseline-specimen-s4; 2026-12-24'}
