format_version: 1
description: 'Volcanic scoria (tezontle), Mexico City: laboratory angle of repose
  and grain specific gravity, the two sieve curves, and the paper''s own DEM results
  (Table 2, section 4.4) as reference simulation. Variant: the paper''s N_c read as
  the suite''s coordination_number (studies/paper_gap_study.py).'
observables:
- name: angle_of_repose_deg
  test: repose
  sample: sample1
  value: 31.0
  sigma: 1.5
  units: deg
  kind: laboratory
  source: 'paper section 2, Figure 5 (cylindrical vessel pouring method, sample 1
    GSD). Sigma 1.5 deg: the paper gives one test and no scatter; reading the slope
    of a photographed heap is good to about +-1 deg and repeat pourings of one granular
    material scatter by 1-2 deg (Beakawi Al-Hashemi & Baghabra Al-Amoudi 2018), so
    1.5 deg is the combined reading + repeatability uncertainty.'
- name: Gs
  test: specimen
  sample: sample1
  value: 1.78
  sigma: 0.05
  units: '1'
  kind: laboratory
  source: 'paper section 2 (paraffin method, ASTM C127-88, mean over the grain size
    classes). Sigma 0.05 (~3 %): the paper gives the mean only; porous scoria grains
    of different size classes differ in density by several percent, and paraffin coating
    adds ~1 %. A model input: compare checks that the run used this grain density
    (meta.yaml params material.Gs).'
- name: Gs
  test: specimen
  sample: sample2
  value: 1.78
  sigma: 0.05
  units: '1'
  kind: laboratory
  source: paper section 2 (same grains as sample 1; sample 2 only changes the GSD).
    Sigma as for sample 1.
- name: porosity
  test: specimen
  sample: sample1
  value: 0.39
  sigma: 0.01
  units: '1'
  kind: reference_simulation
  source: 'paper Table 2 (DEM, cmc of edge 12 Dmax, 1e7 Monte Carlo points). Sigma
    0.01: the value is given to 2 digits (rounding: +-0.005, sd 0.003) and one specimen,
    no seed scatter; the local-porosity standard deviation of a 12 Dmax cube (Figure
    10, eq. 4) and seed-to-seed scatter of such specimens are of order 0.005-0.01.
    0.01 covers both.'
- name: porosity
  test: specimen
  sample: sample2
  value: 0.39
  sigma: 0.01
  units: '1'
  kind: reference_simulation
  source: paper Table 2. Sigma 0.01 as for sample 1 (2-digit rounding + local-porosity
    scatter).
- name: coordination_number
  test: specimen
  sample: sample1
  value: 3.83
  sigma: 0.1
  units: '1'
  kind: reference_simulation
  source: 'paper Table 2 (mean contacts per particle). Sigma 0.1: rounding is negligible
    (3 digits) but the paper does not say whether rattlers and wall contacts are counted
    nor the contact criterion; these choices move N_c of a gravity deposit by ~0.1-0.3,
    seed scatter of a 70,000-sphere specimen is ~0.02. 0.1 is the part we can defend
    without the definition. Read here as coordination_number.'
- name: coordination_number
  test: specimen
  sample: sample2
  value: 4.27
  sigma: 0.1
  units: '1'
  kind: reference_simulation
  source: paper Table 2. Sigma 0.1 as for sample 1 (definition of N_c not stated).
    Read here as coordination_number.
- name: psd_mean_over_dmax
  test: specimen
  sample: sample1
  value: 0.15
  sigma: 0.02
  units: '1'
  kind: reference_simulation
  source: 'paper section 4.4 and abstract ("approximately 0.15 Dmax", Figure 14).
    Sigma 0.02 (~13 %): 2 digits and ''approximately''; the mean pore size of a PSD
    depends on the probe-size resolution of the method by ~10 %.'
- name: psd_mean_over_dmax
  test: specimen
  sample: sample2
  value: 0.012
  sigma: 0.002
  units: '1'
  kind: reference_simulation
  source: 'paper section 4.4 (''approximately 0.012 Dmax''). Sigma 0.002 (~17 %):
    2 digits, ''approximately'', method resolution.'
- name: gsd
  test: specimen
  sample: sample1
  x:
  - 2.0
  - 2.36
  - 2.8
  - 3.35
  - 4.0
  - 4.75
  - 6.3
  - 8.0
  - 9.5
  - 12.5
  - 16.0
  - 19.05
  y:
  - 0.0
  - 3.3
  - 6.6
  - 10.3
  - 16.2
  - 22.0
  - 32.8
  - 47.3
  - 57.8
  - 74.4
  - 89.4
  - 100.0
  sigma: 2.0
  x_units: mm
  units: '%'
  kind: laboratory
  source: 'sieve curve of sample 1 as in params/samples/sample1.yaml (Figure 1 is
    not in the text: the curve is reconstructed there from Dmin, Dmax, Cu = 2.98,
    Cc = 1.05; keep the two in step). Sigma 2 % passing: repeatability of a dry sieve
    analysis of coarse aggregate (ASTM C136: ~1-2 % passing) plus the reconstruction.
    Runs of a profile that truncates the fines will fail here by design.'
- name: gsd
  test: specimen
  sample: sample2
  x:
  - 0.85
  - 1.0
  - 1.18
  - 1.4
  - 1.7
  - 2.0
  - 2.36
  - 2.8
  - 3.35
  - 4.0
  - 4.75
  - 6.3
  - 8.0
  - 9.5
  - 12.5
  - 16.0
  - 19.05
  y:
  - 0.0
  - 6.6
  - 12.1
  - 16.5
  - 21.5
  - 25.7
  - 30.0
  - 35.7
  - 41.7
  - 47.7
  - 53.4
  - 62.9
  - 70.9
  - 76.7
  - 85.9
  - 94.2
  - 100.0
  sigma: 2.0
  x_units: mm
  units: '%'
  kind: laboratory
  source: the hypothetical subbase curve of sample 2 as in params/samples/sample2.yaml
    (reconstructed from Dmin = 0.85, Dmax = 19.05, Cu = 5.21, Cc = 0.87). Sigma 2
    % passing as for sample 1.
