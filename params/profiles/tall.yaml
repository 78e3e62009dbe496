# tall: the quick cube's 12 x 12 cm section with the paper's 30 cm height (~11,500 spheres sample1).
# Reduction: the paper's fall height and overburden in a 6.3 Dmax wide column (issue 14's tall
# reference for the devices: what a 12 cm cube cannot show about a 30 cm deposit); fines below
# 4.2 mm removed as in the paper profile. Density scaling x 80 (overlap ~ s * rho * g * height: the
# paper profile's value for the same 30 cm height), then unloading as in the paper profile.
profile: tall
specimen:
  box_side: 0.12
  target_height: 0.30
  truncate_below_mm: 4.2
  note: "12 x 12 cm column 30 cm tall (the paper's height); fines below 4.2 mm removed as in the paper profile"
numerics:
  density_scaling: 80.0
  unload_steps: 5000
  unload_release_steps: 5000   # the paper profile's value for the same column height
  dt_safety: 0.6
  collider_target_interv: -1   # the paper profile's collider sweeps (docs/specimen.md "Paper scale")
  collider_verlet_dist: -0.2
equilibrium:
  max_steps: 4000000
run:
  checkpoint_interval_s: 300.0
