# quick: a few minutes per specimen (~4,600 spheres sample1, ~5,800 sample2).
# Reduction: a 12 cm cube (6.3 Dmax) instead of 30 cm and the GSD truncated below 4.2 mm, the same cut
# that gives the paper profile its ~70,000 / ~90,000 spheres, so quick is the paper's specimen with the
# cube scaled down (GSD shape above the cut kept); density scaling x 200 (taller column than smoke:
# overlap grows with s * rho * g * height, kept below ~1 % of the smaller radius).
profile: quick
specimen:
  box_side: 0.12
  target_height: 0.12
  truncate_below_mm: 4.2
  note: "12 cm cube (6.3 Dmax) instead of 30 cm; fines below 4.2 mm removed as in the paper profile"
numerics:
  density_scaling: 200.0
  # then unload to the real density and settle there with the final-stage settings of base.yaml
  # (dt 0.3 PW, rattler quench): without those the real-density settling did not converge here
  # (kinetic energy held by ~60 bouncing caged fines, dt 0.6 PW unstable).
  unload_steps: 5000
  # side walls frictionless for the first 2,500 steps of each halving, ~4 periods of the grain column
  # (estimate ~660 steps, docs/specimen.md): with base.yaml's 1000 (1.5 periods) the same seed gave
  # N_c 2.827 against the unscaled reference's 2.865 (-1.35 %); with 2500, 2.872 (+0.2 %)
  unload_release_steps: 2500
  dt_safety: 0.6             # deposit and unloading, as validated with the device in the study
  # end the final stage once the skeleton is at rest and every grain below 3 x the criterion's
  # kinetic energy: paired on 5 quick seeds N_c (cmc) -0.38 % (at most -0.76 %; tolerance 1 %),
  # porosity within 3e-5, 0.76 +- 0.11 of the steps kept (docs/specimen.md
  # "The final stage's rattlers", results/final_stage_quick/)
  final_rattler_ke_factor: 3.0
equilibrium:
  max_steps: 2000000
run:
  checkpoint_interval_s: 120.0
