format_version: 1
kind: specimen
name: early_stop_f3
sample: sample1
profile: quick
seed: 1
params:
  sample: sample1
  profile: quick
  seed: 1
  material:
    Gs: 1.78
    density: 1780.0
    mu_f: 0.7
    kn: 10000000.0
    ks: 10000000.0
    E_c: 50000000000.0
    alpha_kr: 2.0
  walls:
    mu: 0.7
    young_factor: 1000.0
  effects:
    rolling_resistance:
      mu_r: 0.6
  numerics:
    damping: 0.2
    dt_safety: 0.6
    rotational_dt_safety: 0.8
    rotational_contacts: 4
    density_scaling: 200.0
    unload_steps: 5000
    unload_release_steps: 2500
    unload_release_floor: false
    final_dt_safety: 0.3
    final_damping: 0.7
    rattler_quench_every: 20
    handover_uf_factor: 10.0
    handover_ke_factor: 100.0
    handover_skeleton_ke_factor: 1.0
    cloud_window_every: 0
    collider_target_interv: 100
    collider_verlet_dist: -0.5
    final_rattler_ke_factor: 1.0
  specimen:
    box_side: 0.12
    target_height: 0.12
    expected_porosity: 0.4
    cloud_porosity: 0.65
    size_scale: 1.0
    truncate_below_mm: 4.2
    top_percentile: 10.0
    note: 12 cm cube (6.3 Dmax) instead of 30 cm; fines below 4.2 mm removed as in
      the paper profile
  preparation:
    method: gravity
    fill_mu_f: 0.01
    fill_mu_r: 0.0
    relax_porosity: 0.4
    growth_stages: 10
    relax_overlap: 0.005
  equilibrium:
    unbalanced_force_max: 0.01
    kinetic_energy_ratio_max: 1.0e-05
    consecutive_checks: 3
    check_every_steps: 500
    max_steps: 2000000
    max_simulated_time: 20.0
    settled_speed: 0.005
  run:
    progress_interval_s: 10.0
    checkpoint_interval_s: 120.0
    snapshot_final_ke_factor:
    - 10
    - 3
    - 1.5
  gsd:
    Dmin_mm: 2.0
    Dmax_mm: 19.05
    Cu: 2.98
    Cc: 1.05
    sieve_mm:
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
    passing_percent:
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
    assumption: 'The paper gives only Dmin, Dmax, Cu and Cc: three unknown sizes D10,
      D30, D60 with two equations. The missing degree of freedom is closed by assuming
      the curve is piecewise log-linear through (Dmin, 0), (D10, 10), (D30, 30), (D60,
      60), (Dmax, 100) with the same slope (percent per unit log size) from D60 to
      Dmax as from D30 to D60. The knots were then adjusted (D10 3.33, D30 6.01, D60
      9.86 mm) so that the sieve table, interpolated log-linearly, reproduces Cu and
      Cc; the percentages are that curve read at the sieves, rounded to 0.1 %.'
  command: specimen
yade_version: 2023.02a
steps: 277940
simulated_time: 0.5744538624818306
n_spheres: 4645
effects:
  rolling_resistance:
    mu_r: 0.6
gsd_target:
  sieve_mm:
  - 4.2
  - 4.75
  - 6.3
  - 8.0
  - 9.5
  - 12.5
  - 16.0
  - 19.05
  passing_percent:
  - 0.0
  - 5.055567863513744
  - 18.20172000548876
  - 35.85164649239967
  - 48.632627741542045
  - 68.83875047828144
  - 87.09729511991341
  - 100.0
size_scale: 1.0
domain:
  min:
  - 0.0
  - 0.0
  - 0.0
  max:
  - 0.12
  - 0.12
  - 0.14029307759513454
box:
  min:
  - 0.0
  - 0.0
  - 0.0
  max:
  - 0.12
  - 0.12
  - 0.2467904662055242
gravity:
- 0.0
- 0.0
- -9.81
wall_time: 3298.6023287773132
equilibrium:
  criterion: unbalancedForce < 0.01 and kineticEnergy / sum(m g Dmin) < 3e-05 for
    3 consecutive checks every 500 steps and the same ratio < 1e-05 for the grains
    with >= 2 contacts
  unbalanced_force: 0.0008733133860627123
  unbalanced_force_max: 0.01
  kinetic_energy_ratio: 2.3320911103883487e-05
  kinetic_energy_ratio_max: 3.0000000000000004e-05
  skeleton_kinetic_energy_ratio_max: 1.0e-05
  consecutive_checks: 3
  met: true
  step: 277940
  time_s: 0.5744538624818306
time_saving:
  density_scaling: 200.0
  dt: 3.852992099575054e-07
  dt_safety: 0.6
  dt_rotational_bound: 4.1972377306690896e-07
  dt_deposit: 5.935790523216299e-06
  unloaded_to_real_density: true
  final_stage: 'dt = 0.3 PWaveTimeStep (3.85e-07 s), local damping 0.7, rattler quench
    (contactless grains: upward velocity; single contact: twist) every 20 steps'
  final_stage_started_at_step: 140440
  unload_steps_per_halving: 5000
  deposit_steps: 67000
  steps_after_deposit: 210940
  cloud_window: null
scaling: 'profile quick: box side 0.12 m, target height 0.12 m; GSD truncated below
  4.2 mm (fines removed, curve renormalised); density scaling x 200, dt = 0.6 PWaveTimeStep
  (at most 0.8 x the rotational critical step); 12 cm cube (6.3 Dmax) instead of 30
  cm; fines below 4.2 mm removed as in the paper profile'
performance:
  particle_steps_per_s: 391790.7711034294
  steps: 277940
  run_wall_time: 3298.6023287773132
  stages:
    specimen deposit:
      steps: 67000
      wall_s: 534.30939412117
      particle_steps_per_s: 582462.152872841
    specimen unload:
      steps: 73440
      wall_s: 793.857349395752
      particle_steps_per_s: 429710.4514553549
    specimen at real density:
      steps: 137500
      wall_s: 1947.4652016162872
      particle_steps_per_s: 327958.36324568215
preparation:
  method: gravity
  switch: null
deposit_equilibrium:
  criterion: unbalancedForce < 0.01 and kineticEnergy / sum(m g Dmin) < 1e-05 for
    3 consecutive checks every 500 steps
  unbalanced_force: 0.0012492831921307092
  unbalanced_force_max: 0.01
  kinetic_energy_ratio: 2.8310239210373346e-06
  kinetic_energy_ratio_max: 1.0e-05
  skeleton_kinetic_energy_ratio_max: null
  consecutive_checks: 3
  met: true
  step: 67000
  time_s: 0.39769796505540345
height_rule: top = 10th percentile of the highest z+r in Dmax x Dmax columns (0.01899
  m)
walls:
  stiffness: 'rigid-wall limit: kn_wall = 2 kn, ks_wall = 2 ks (within 0.002)'
  friction: min(mu_wall, mu_f) = 0.7
