format_version: 1
kind: specimen
name: sleep_s5
sample: sample1
profile: smoke
seed: 5
params:
  sample: sample1
  profile: smoke
  seed: 5
  material:
    Gs: 1.78
    density: 1780.0
    mu_f: 0.7
    kn: 10000000.0
    ks: 10000000.0
    E_c: 50000000000.0
    alpha_kr: 2.0
    alpha_ktw: 2.0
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
    density_scaling: 300.0
    unload_steps: 5000
    unload_release_steps: 1000
    unload_release_floor: false
    final_dt_safety: 0.3
    final_damping: 0.7
    rattler_quench_every: 20
    handover_uf_factor: 10.0
    handover_ke_factor: 100.0
    handover_skeleton_ke_factor: 1.0
    cloud_window_every: 0
    bed_sleep_every: 200
    bed_sleep_speed: 0.0001
    collider_target_interv: 100
    collider_verlet_dist: -0.5
    final_rattler_ke_factor: 1.0
  specimen:
    box_side: 0.06
    target_height: 0.06
    expected_porosity: 0.4
    cloud_porosity: 0.65
    size_scale: 1.0
    truncate_below_mm: 6.3
    top_percentile: 10.0
    note: 6 cm cube (3.1 Dmax) instead of 30 cm; fines below 6.3 mm removed
  preparation:
    method: gravity
    fill_mu_f: 0.01
    fill_mu_r: 0.0
    relax_porosity: 0.4
    growth_stages: 10
    relax_overlap: 0.005
  equilibrium:
    unbalanced_force_max: 0.02
    kinetic_energy_ratio_max: 1.0e-05
    consecutive_checks: 2
    check_every_steps: 200
    max_steps: 500000
    max_simulated_time: 5.0
    settled_speed: 0.005
  run:
    progress_interval_s: 10.0
    checkpoint_interval_s: 0.0
    snapshot_final_ke_factor: null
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
steps: 82322
simulated_time: 0.49293200274958426
n_spheres: 287
effects:
  rolling_resistance:
    mu_r: 0.6
gsd_target:
  sieve_mm:
  - 6.3
  - 8.0
  - 9.5
  - 12.5
  - 16.0
  - 19.05
  passing_percent:
  - 0.0
  - 21.57738095238095
  - 37.202380952380956
  - 61.90476190476192
  - 84.22619047619048
  - 100.0
size_scale: 1.0
domain:
  min:
  - 0.0
  - 0.0
  - 0.0
  max:
  - 0.06
  - 0.06
  - 0.074807898615251
box:
  min:
  - 0.0
  - 0.0
  - 0.0
  max:
  - 0.06
  - 0.06
  - 0.12341963268332758
gravity:
- 0.0
- 0.0
- -9.81
wall_time: 21.893720388412476
equilibrium:
  criterion: unbalancedForce < 0.02 and kineticEnergy / sum(m g Dmin) < 1e-05 for
    2 consecutive checks every 200 steps
  unbalanced_force: 1.015388018674651e-09
  unbalanced_force_max: 0.02
  kinetic_energy_ratio: 1.397037193453257e-23
  kinetic_energy_ratio_max: 1.0e-05
  skeleton_kinetic_energy_ratio_max: null
  consecutive_checks: 2
  met: true
  step: 82322
  time_s: 0.49293200274958426
time_saving:
  density_scaling: 300.0
  dt: 7.077816480365135e-07
  dt_safety: 0.6
  dt_rotational_bound: 9.242369879956326e-07
  dt_deposit: 1.6008254214428618e-05
  unloaded_to_real_density: true
  final_stage: 'dt = 0.3 PWaveTimeStep (7.08e-07 s), local damping 0.7, rattler quench
    (contactless grains: upward velocity; single contact: twist) every 20 steps'
  final_stage_started_at_step: 81922
  unload_steps_per_halving: 5000
  deposit_steps: 13000
  steps_after_deposit: 69322
  cloud_window: null
  bed_sleep:
    every: 200
    speed_m_s: 0.0001
    done: true
    installed_at_step: 0
    asleep: 0
    stashed: 0
    woken: 83
    slept: 242
    checks: 61
    ended_at_step: 12400
scaling: 'profile smoke: box side 0.06 m, target height 0.06 m; GSD truncated below
  6.3 mm (fines removed, curve renormalised); density scaling x 300, dt = 0.6 PWaveTimeStep
  (at most 0.8 x the rotational critical step); 6 cm cube (3.1 Dmax) instead of 30
  cm; fines below 6.3 mm removed'
performance:
  particle_steps_per_s: 1117001.534404521
  steps: 82322
  run_wall_time: 21.893720388412476
  stages:
    specimen deposit:
      steps: 13000
      wall_s: 3.709782838821411
      particle_steps_per_s: 1005719.2461393048
    specimen unload:
      steps: 68922
      wall_s: 17.15824317932129
      particle_steps_per_s: 1152834.4594066094
    specimen at real density:
      steps: 400
      wall_s: 0.20708966255187988
      particle_steps_per_s: 554349.2542571527
preparation:
  method: gravity
  switch: null
deposit_equilibrium:
  criterion: unbalancedForce < 0.02 and kineticEnergy / sum(m g Dmin) < 1e-05 for
    2 consecutive checks every 200 steps
  unbalanced_force: 0.0015995826050562668
  unbalanced_force_max: 0.02
  kinetic_energy_ratio: 1.076947980115757e-06
  kinetic_energy_ratio_max: 1.0e-05
  skeleton_kinetic_energy_ratio_max: null
  consecutive_checks: 2
  met: true
  step: 13000
  time_s: 0.20810730478760642
height_rule: top = 10th percentile of the highest z+r in Dmax x Dmax columns (0.01886
  m)
walls:
  stiffness: 'rigid-wall limit: kn_wall = 2 kn, ks_wall = 2 ks (within 0.002)'
  friction: min(mu_wall, mu_f) = 0.7
