# Repose quick profile (a few minutes on one core; the reduced sweep of ./run_all.sh uses it).
# Layered on params/profiles/quick.yaml. Reduction of the paper's test (printed, in meta.yaml):
#   * GSD of sample 1 truncated below 4.75 mm (fines removed, curve renormalised by mass), real
#     grain sizes (size_scale 1): ~1,400 grains of 4.75-19 mm;
#   * a 10 cm wide, 10 cm high fill (5.2 Dmax wide): the heap is ~6 median grains tall, so its
#     angle is resolved to ~2-3 degrees (see the CI in analysis.json);
#   * density scaling x 300: smoke heaps at 3000 read the cone-fit angle 5-6 deg low, at 30-300
#     they agree with unscaled heaps (studies/repose_scaling_study.py, docs/repose.md).
specimen:
  truncate_below_mm: 4.75
  expected_porosity: 0.50     # the loose fill of rough spheres (measured ~0.5-0.55)
  cloud_porosity: 0.70
  note: "repose quick: 10 cm wide fill, GSD truncated below 4.75 mm, density scaling x300"
numerics:
  density_scaling: 300.0
  dt_safety: 0.4
equilibrium:
  unbalanced_force_max: 0.05
  kinetic_energy_ratio_max: 1.0e-4   # heap at rest: Ek < 1e-4 x (lifting all grains by Dmin)
  consecutive_checks: 3
  check_every_steps: 500
  max_steps: 2000000
  max_simulated_time: 10.0
run:
  checkpoint_interval_s: 120.0
repose:
  cylinder_radius: 0.050     # m, inner radius of the vessel
  fill_height: 0.10          # m, settled fill height the grain count is sized for
  lift_speed: 0.10           # m/s, constant upward speed of the cylinder
  segments: 32               # facets around the cylinder
  floor_half_size: 0.25      # m, half side of the square floor (grains leaving it are removed)
  max_settle_time: 4.0       # s simulated after the lift for the heap to come to rest (else exit 3)
  stiffness_model: constant  # constant: kn = material.kn, ks = material.ks for every contact
                             # young: kn = 2 E_c R1 R2 / (R1 + R2) with E_c = material.E_c (paper)
