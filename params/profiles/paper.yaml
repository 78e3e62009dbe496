# paper: the paper's 30 cm x 30 cm cube (section 4), ~73,000 spheres sample1, ~91,000 sample2.
# A mass GSD down to Dmin in a 30 cm cube needs ~3.1e5 (sample1) / ~5.6e6 (sample2) spheres; the
# paper's 70,000 / 90,000 are both reproduced by removing the fines below 4.2 mm (curve renormalised),
# which is what this profile does. Density scaling x 80 (overlap ~ s * rho * g * height: the same
# relative overlap as smoke at x 300). Not run in CI (days on this machine).
profile: paper
specimen:
  box_side: 0.30
  target_height: 0.30
  truncate_below_mm: 4.2
  note: "30 cm cube as in the paper; fines below 4.2 mm removed (matches the paper's particle counts)"
numerics:
  density_scaling: 80.0
  unload_steps: 5000         # then unload to the real density (see smoke.yaml)
  # frictionless walls while the packing rebounds from each halving, for >= ~4 periods of the grain
  # column, 4 H / (d sqrt(kn / m)) ~ 1,650 steps here by the estimate in docs/specimen.md (smoke ~180
  # with base.yaml's 1000; quick ~660 with 2,500: 1.5 periods left quick's N_c 1.35 % low): 4 periods
  # exceed a halving, so the whole halving is released (smoke: +0.6 % N_c, within its scatter); not
  # validated by a paper-size run
  unload_release_steps: 5000
  dt_safety: 0.6             # as validated with the device in the study
  # end the final stage once the skeleton is at rest and every grain below 3 x the criterion's
  # kinetic energy: paired on 5 quick seeds N_c (cmc) -0.38 % (at most -0.76 %; tolerance 1 %),
  # porosity within 3e-5, 0.76 +- 0.11 of the steps kept; validated on quick, not on a paper
  # cube (docs/specimen.md "The final stage's rattlers", results/final_stage_quick/)
  final_rattler_ke_factor: 3.0
  # the collider's sweeps: at deposit step 33,500 YADE's defaults (targetInterv 100, verletDist
  # 0.5 Rmin) ran the collider every 1.6 steps (45 % of a step); every grain sweeping the same
  # 0.2 Rmin measured 1.77 x the step rate (1.60-1.94, 2 rounds; -1 alone 1.49 x). Contacts are
  # detected exactly either way (docs/specimen.md "Paper scale")
  collider_target_interv: -1
  collider_verlet_dist: -0.2
run:
  checkpoint_interval_s: 600.0
