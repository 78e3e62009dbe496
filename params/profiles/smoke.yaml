# smoke: seconds per specimen, for CI and the model-error loop (~290 spheres per sample).
# Reduction: a 6 cm cube (3.1 Dmax) instead of 30 cm and the GSD truncated below 6.3 mm (the fines are
# removed and the rest renormalised: meta.yaml gsd_target is that truncated curve).
# Time-saving device (docs/specimen.md): deposit with density scaling x 300 and dt = 0.6 PWaveTimeStep,
# then unload gradually to the real density (s halved every 5000 steps, dt following, walls frictionless
# for the first 1000 steps of each halving) and settle again at the real density (base.yaml final stage).
# studies/density_scaling_study.py on this profile (5 seeds): porosity, coordination
# number, mean contact force and wall loads within the seed scatter of unscaled runs (s = 1, dt = 0.4
# PWaveTimeStep). Scaling WITHOUT the unloading (unload_steps: 0) raises the coordination number by ~6 %
# (beyond the scatter), and unloading against friction walls leaves the floor at ~70 x the weight.
profile: smoke
specimen:
  box_side: 0.06
  target_height: 0.06
  truncate_below_mm: 6.3
  note: "6 cm cube (3.1 Dmax) instead of 30 cm; fines below 6.3 mm removed"
numerics:
  density_scaling: 300.0
  dt_safety: 0.6
  unload_steps: 5000
equilibrium:
  unbalanced_force_max: 0.02
  kinetic_energy_ratio_max: 1.0e-5
  consecutive_checks: 2
  check_every_steps: 200
  max_steps: 500000
  max_simulated_time: 5.0
run:
  checkpoint_interval_s: 0.0
