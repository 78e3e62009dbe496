# Repose smoke profile (CI, ~30 s wall): a small cylinder-lift heap, ~5 grains tall.
# Layered on params/profiles/smoke.yaml. Reduction of the paper's test, printed by the script
# and recorded in meta.yaml:
#   * GSD of sample 1 truncated below 6.3 mm (fines removed, curve renormalised by mass), real
#     grain sizes (size_scale 1): ~450 grains of 6.3-19 mm;
#   * an 8 cm wide, 7 cm high fill (4.2 Dmax wide) instead of a laboratory vessel;
#   * density scaling x 3000 (kn / (s rho g Dmax^3) ~ 3e4: overlaps under a grain's weight stay
#     ~0.1 % of D) so that dt allows the ~1.5 s of simulated fill, lift and run-out in ~30 s. It
#     reads the cone-fit angle 5-6 deg lower than s = 30-300 and unscaled heaps do (8 seeds per s,
#     docs/repose.md "Density scaling"): this profile is for the contract tests, not for angles;
#     --set numerics.density_scaling=300 (~2 x the wall time) for smoke numbers.
# The heap is only ~5 grains tall: its angle is resolved to a few degrees (see the CI in
# analysis.json); use quick or paper for numbers.
specimen:
  truncate_below_mm: 6.3
  expected_porosity: 0.42
  cloud_porosity: 0.70
  note: "repose smoke: 8 cm wide fill, GSD truncated below 6.3 mm, density scaling x3000"
numerics:
  density_scaling: 3000.0
  dt_safety: 0.4             # profiles/smoke.yaml's 0.6 gave NaN forces in a mu_r = 0 heap here
equilibrium:
  unbalanced_force_max: 0.05
  kinetic_energy_ratio_max: 1.0e-4   # heap at rest: Ek < 1e-4 x (lifting all grains by Dmin);
                                     # stricter values wait for lone rollers to leave the floor
  consecutive_checks: 2
  check_every_steps: 200
  max_steps: 400000
  max_simulated_time: 8.0
repose:
  cylinder_radius: 0.040     # m, inner radius of the vessel
  fill_height: 0.07          # m, settled fill height the grain count is sized for
  lift_speed: 0.10           # m/s, constant upward speed of the cylinder
  segments: 24               # facets around the cylinder
  floor_half_size: 0.15      # m, half side of the square floor (grains leaving it are removed)
  max_settle_time: 3.0       # s simulated after the lift for the heap to come to rest (else exit 3)
  stiffness_model: constant  # constant: kn = material.kn, ks = material.ks for every contact
                             # young: kn = 2 E_c R1 R2 / (R1 + R2) with E_c = material.E_c (paper)
