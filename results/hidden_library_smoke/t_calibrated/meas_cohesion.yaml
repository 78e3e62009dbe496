# scoria measurements file (schema: scoria.measurements)
format_version: 1
description: synthetic measurements from 8 run(s)
observables:
- {name: angle_of_repose_deg, test: repose, sample: sample1, value: 46.30754820715668, sigma: 32.54569139089493,
  units: deg, sigma_dof: 3.0056725666111253, kind: synthetic, source: 'scoria measurements from-runs:
    data-cohesion-repose-s11, data-cohesion-repose-s12, data-cohesion-repose-s13, data-cohesion-repose-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: heap_height, test: repose, sample: sample1, value: 0.13501497002189305, sigma: 0.003448068215758732,
  units: m, sigma_dof: 50.80156942760437, kind: synthetic, source: 'scoria measurements from-runs: data-cohesion-repose-s11,
    data-cohesion-repose-s12, data-cohesion-repose-s13, data-cohesion-repose-s14; sigma: seed sd of 4
    runs; noise file seed 5; 2026-12-24'}
- {name: heap_base_diameter, test: repose, sample: sample1, value: 0.08158623092821936, sigma: 0.008412356139604147,
  units: m, sigma_dof: 3.937934537412897, kind: synthetic, source: 'scoria measurements from-runs: data-cohesion-repose-s11,
    data-cohesion-repose-s12, data-cohesion-repose-s13, data-cohesion-repose-s14; sigma: seed sd of 4
    runs; noise file seed 5; 2026-12-24'}
- {name: porosity, test: specimen, sample: sample1, value: 0.4761682023806552, sigma: 0.01775870977623845,
  units: '1', sigma_dof: 6.432641194263365, kind: synthetic, source: 'scoria measurements from-runs: data-cohesion-specimen-s11,
    data-cohesion-specimen-s12, data-cohesion-specimen-s13, data-cohesion-specimen-s14; sigma: seed sd
    of 4 runs; noise file seed 5; 2026-12-24'}
- {name: coordination_number_all, test: specimen, sample: sample1, value: 2.6059126315646424, sigma: 0.1188054122080541,
  units: '1', sigma_dof: 10.042114015205238, kind: synthetic, source: 'scoria measurements from-runs:
    data-cohesion-specimen-s11, data-cohesion-specimen-s12, data-cohesion-specimen-s13, data-cohesion-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.26778773913197657, sigma: 0.04434400170343012,
  units: '1', sigma_dof: 13.06167870936477, kind: synthetic, source: 'scoria measurements from-runs: data-cohesion-specimen-s11,
    data-cohesion-specimen-s12, data-cohesion-specimen-s13, data-cohesion-specimen-s14; sigma: seed sd
    of 4 runs; noise file seed 5; 2026-12-24'}
- {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.5379275708764912, sigma: 0.013926043120365671,
  units: '1', sigma_dof: 21.211142870897344, kind: synthetic, source: 'scoria measurements from-runs:
    data-cohesion-specimen-s11, data-cohesion-specimen-s12, data-cohesion-specimen-s13, data-cohesion-specimen-s14;
    sigma: seed sd of 4 runs; noise file seed 5; 2026-12-24'}
- {name: floor_load_fraction, test: specimen, sample: sample1, value: 0.9723884110150498, sigma: 0.05425193413147027,
  units: '1', sigma_dof: 3.376633841500885, kind: synthetic, source: 'scoria measurements from-runs: data-cohesion-specimen-s11,
    data-cohesion-specimen-s12, data-cohesion-specimen-s13, data-cohesion-specimen-s14; sigma: seed sd
    of 4 runs; noise file seed 5; 2026-12-24'}
