# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 4 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 24.132768477761477, sigma: 33.33443281313474,
  units: deg, kind: synthetic, source: 'scoria measurements from-runs: data-cohesion-repose-s11, data-cohesion-repose-s12;
    noise file seed 5; 2026-12-23'}
- {name: heap_height, test: repose, sample: sample1, value: 0.13386188373665556, sigma: 0.003035771456616373,
  units: m, kind: synthetic, source: 'scoria measurements from-runs: data-cohesion-repose-s11, data-cohesion-repose-s12;
    noise file seed 5; 2026-12-23'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.07758370511288454, sigma: 0.0030302383506268862,
  units: m, kind: synthetic, source: 'scoria measurements from-runs: data-cohesion-repose-s11, data-cohesion-repose-s12;
    noise file seed 5; 2026-12-23'}
- {name: porosity, test: specimen, sample: sample1, value: 0.4692669523806552, sigma: 0.02012266166539607,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-cohesion-specimen-s11, data-cohesion-specimen-s12;
    noise file seed 5; 2026-12-23'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 2.561747890658374, sigma: 0.11387576895884244,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-cohesion-specimen-s11, data-cohesion-specimen-s12;
    noise file seed 5; 2026-12-23'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.27081783800818565, sigma: 0.04349300127358027,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-cohesion-specimen-s11, data-cohesion-specimen-s12;
    noise file seed 5; 2026-12-23'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.5443662710503557, sigma: 0.012220656596608164,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-cohesion-specimen-s11, data-cohesion-specimen-s12;
    noise file seed 5; 2026-12-23'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 0.985139170108064, sigma: 0.026113715982305594,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-cohesion-specimen-s11, data-cohesion-specimen-s12;
    noise file seed 5; 2026-12-23'}
