format_version: 1
kind: repose
name: s1_seed3
sample: sample1
profile: smoke
seed: 3
params:
  sample: sample1
  profile: smoke
  seed: 3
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
    dt_safety: 0.4
    rotational_dt_safety: 0.8
    rotational_contacts: 4
    density_scaling: 1.0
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
    collider_target_interv: 100
    collider_verlet_dist: -0.5
    final_rattler_ke_factor: 1.0
  specimen:
    box_side: 0.06
    target_height: 0.06
    expected_porosity: 0.42
    cloud_porosity: 0.7
    size_scale: 1.0
    truncate_below_mm: 6.3
    top_percentile: 10.0
    note: 'repose smoke: 8 cm wide fill, GSD truncated below 6.3 mm, density scaling
      x3000'
  preparation:
    method: gravity
    fill_mu_f: 0.01
    fill_mu_r: 0.0
    relax_porosity: 0.4
    growth_stages: 10
    relax_overlap: 0.005
  equilibrium:
    unbalanced_force_max: 0.05
    kinetic_energy_ratio_max: 0.0001
    consecutive_checks: 2
    check_every_steps: 200
    max_steps: 20000000
    max_simulated_time: 20.0
    settled_speed: 0.005
  run:
    progress_interval_s: 10.0
    checkpoint_interval_s: 120.0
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
  repose:
    cylinder_radius: 0.04
    fill_height: 0.07
    lift_speed: 0.1
    segments: 24
    floor_half_size: 0.15
    max_settle_time: 3.0
    stiffness_model: constant
  command: repose
yade_version: 2023.02a
steps: 2050000
simulated_time: 1.896675071725695
n_spheres: 456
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
  - -0.06768471945486298
  - -0.08490902956977847
  - 0.0
  max:
  - 0.07088934328296807
  - 0.0688685927995214
  - 0.07665440290636755
box:
  min:
  - -0.15
  - -0.15
  - 0.0
  max:
  - 0.15
  - 0.15
  - 0.24978773707153734
gravity:
- 0.0
- 0.0
- -9.81
wall_time: 1737.1432728767395
equilibrium:
  criterion: unbalancedForce < 0.05 and kineticEnergy / sum(m g Dmin) < 0.0001 for
    2 consecutive checks every 200 steps
  unbalanced_force: 0.04845428653315904
  unbalanced_force_max: 0.05
  kinetic_energy_ratio: 8.145894749943495e-05
  kinetic_energy_ratio_max: 0.0001
  skeleton_kinetic_energy_ratio_max: null
  consecutive_checks: 2
  met: true
  step: 2050000
  time_s: 1.896675071725695
time_saving:
  density_scaling: 1.0
  dt: 9.252073520404369e-07
  dt_safety: 0.4
  dt_rotational_bound: 9.252073520404369e-07
scaling: 'profile smoke: box side 0.06 m, target height 0.06 m; GSD truncated below
  6.3 mm (fines removed, curve renormalised); density scaling x 1, dt = 0.4 PWaveTimeStep
  (at most 0.8 x the rotational critical step); repose smoke: 8 cm wide fill, GSD
  truncated below 6.3 mm, density scaling x3000'
performance:
  particle_steps_per_s: 538282.4206798872
  steps: 2050000
  run_wall_time: 1737.1432728767395
preparation:
  method: gravity
  switch: null
repose:
  cylinder_radius: 0.04
  cylinder_height: 0.24978773707153734
  segments: 24
  fill_height_target: 0.07
  fill_top: 0.10013690109331831
  lift_speed: 0.1
  lift_distance: 0.11895744324264909
  lift_time: 1.1896316132850693
  settle_time: 0.22167968155475393
  floor: 'smooth fixed box, top face z = 0, wall material: friction atan(walls.mu),
    rolling resistance as the grains (rolling_resistance effect)'
  floor_z: 0.0
  axis_xy:
  - 0.0
  - 0.0
  stiffness_model: constant
  stiffness:
    kn: 10000000.0
    ks: 10000000.0
  fill_equilibrium:
    criterion: unbalancedForce < 0.05 and kineticEnergy / sum(m g Dmin) < 0.0001 for
      2 consecutive checks every 200 steps
    unbalanced_force: 0.040986858585159644
    unbalanced_force_max: 0.05
    kinetic_energy_ratio: 4.572072572466322e-05
    kinetic_energy_ratio_max: 0.0001
    skeleton_kinetic_energy_ratio_max: null
    consecutive_checks: 2
    met: true
    step: 524600
    time_s: 0.48536377688587196
  switch_equilibrium: null
  lost_grains:
    n: 0
    mass_fraction: 0.0
    rule: grains whose centre left the floor square |x|, |y| <= 0.15 m were removed
  at_rest: true
  rest_criterion: unbalancedForce < 0.05 and kineticEnergy / sum(m g Dmin) < 0.0001
    for 2 consecutive checks every 200 steps
  mu_f: 0.7
  mu_r: 0.6
