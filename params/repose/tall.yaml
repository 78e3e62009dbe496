# Repose tall profile: a heap at least 15 grains tall (~22,000 grains; ~400,000 steps at 3-16
# steps/s on one core: many hours, checkpointed, resumed over sessions).
# Layered on params/profiles/tall.yaml. The quick heap (~6 grains tall) is a staircase whose cone
# fit reads a few degrees low (docs/repose.md); this one is sized so the synthetic-cone check of
# the angle measurement holds (>~ 15 grains tall: within 1 deg):
#   * GSD of sample 1 truncated below 4.75 mm as the quick heap (real sizes);
#   * the paper profile's vessel radius 15 cm, filled 17.5 cm high: 15.8 x the quick fill, so the
#     heap is 2.5 x taller (~15 median grains);
#   * density scaling x 300 and the constant contact stiffness, as the quick heap, so the two
#     differ only by size (x 3000 read smoke heaps 5-6 deg low: studies/repose_scaling_study.py).
specimen:
  truncate_below_mm: 4.75
  expected_porosity: 0.50
  cloud_porosity: 0.70
  note: "repose tall: 30 cm wide fill 17.5 cm high (heap ~15 grains tall), GSD truncated below 4.75 mm, density scaling x300"
numerics:
  density_scaling: 300.0
  dt_safety: 0.4
  collider_target_interv: 100  # the quick heap's collider (the tall profile's sweeps are for the column)
  collider_verlet_dist: -0.5
equilibrium:
  unbalanced_force_max: 0.05
  kinetic_energy_ratio_max: 1.0e-4
  consecutive_checks: 3
  check_every_steps: 500
  max_steps: 3000000
  max_simulated_time: 12.0
run:
  checkpoint_interval_s: 300.0
repose:
  cylinder_radius: 0.150     # m, the paper profile's vessel
  fill_height: 0.175         # m
  lift_speed: 0.10           # m/s
  segments: 64
  floor_half_size: 0.60      # m
  max_settle_time: 5.0       # s simulated after the lift
  stiffness_model: constant
