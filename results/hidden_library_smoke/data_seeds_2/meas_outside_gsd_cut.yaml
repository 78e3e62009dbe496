# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 4 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 37.97732930003023, sigma: 5.317912312411974,
  units: deg, kind: synthetic, source: 'scoria measurements from-runs: data-outside_gsd_cut-repose-s11,
    data-outside_gsd_cut-repose-s12; noise file seed 5; 2026-12-23'}
- {name: heap_height, test: repose, sample: sample1, value: 0.05671323555931057, sigma: 0.0101248126780038,
  units: m, kind: synthetic, source: 'scoria measurements from-runs: data-outside_gsd_cut-repose-s11,
    data-outside_gsd_cut-repose-s12; noise file seed 5; 2026-12-23'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.14576351968823356, sigma: 0.01139637119226422,
  units: m, kind: synthetic, source: 'scoria measurements from-runs: data-outside_gsd_cut-repose-s11,
    data-outside_gsd_cut-repose-s12; noise file seed 5; 2026-12-23'}
- {name: porosity, test: specimen, sample: sample1, value: 0.4577894523806552, sigma: 0.012599714282474828,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-outside_gsd_cut-specimen-s11,
    data-outside_gsd_cut-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 2.578500330140887, sigma: 0.09455319173524424,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-outside_gsd_cut-specimen-s11,
    data-outside_gsd_cut-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.26410382511728087, sigma: 0.035333166208259464,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-outside_gsd_cut-specimen-s11,
    data-outside_gsd_cut-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.5402620582921935, sigma: 0.02252543714996093,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-outside_gsd_cut-specimen-s11,
    data-outside_gsd_cut-specimen-s12; noise file seed 5; 2026-12-23'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 0.9885547162490845, sigma: 0.017562152307098407,
  units: '1', kind: synthetic, source: 'scoria measurements from-runs: data-outside_gsd_cut-specimen-s11,
    data-outside_gsd_cut-specimen-s12; noise file seed 5; 2026-12-23'}
