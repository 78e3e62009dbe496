# Base parameters of every run (SI units: m, s, kg, N, Pa; *_mm keys in millimetres).
# Layering (later wins): base.yaml <- samples/<sample>.yaml <- profiles/<profile>.yaml
#   <- <command>/<profile>.yaml <- --params FILE <- --set/--effect/--no-effect <- yade-batch row.
# Aliases: mu_f, mu_r, kn, ks, damping, density_scaling, seed.  See docs/specimen.md.
sample: null                 # set by params/samples/<sample>.yaml
profile: null                # set by params/profiles/<profile>.yaml
seed: 1                      # reproducible cloud: same seed + same params -> same initial cloud

material:                    # paper sections 2-4
  Gs: 1.78                   # grain specific gravity (paraffin method, section 2)
  density: 1780.0            # kg/m3 grain density = Gs * 1000
  mu_f: 0.7                  # sliding friction coefficient; CohFrictMat frictionAngle = atan(mu_f)
  kn: 1.0e+7                 # N/m normal contact stiffness, the SAME for every sphere-sphere contact
  ks: 1.0e+7                 # N/m shear contact stiffness (section 4: kn = ks = 1e7 N/m)
  E_c: 5.0e+10               # Pa particle modulus (Bell 1983), for the repose tests (Potyondy & Cundall)
  alpha_kr: 2.0              # rolling stiffness kr = ks * alpha_kr * R1 * R2 (CohFrictMat default)
  alpha_ktw: 2.0             # twisting stiffness ktw = ks * alpha_ktw * R1 * R2 (CohFrictMat default): with the
                             # moment law on and no twisting_resistance effect the twist moment is this spring,
                             # elastic and unbounded (YADE's etaTwist < 0); twisting_resistance's own alpha_ktw
                             # replaces it. Both alphas go to grains and walls alike (YADE takes a contact's
                             # harmonic mean of its two materials' alphas), docs/rolling_resistance.md

walls:                       # box walls/floor: rigid-wall limit, see docs/specimen.md
  mu: 0.7                    # wall friction coefficient; a contact uses min(atan mu_wall, atan mu_f)
  young_factor: 1000.0       # wall young = factor * kn / Rmin -> wall contacts kn = 2 kn, ks = 2 ks (to 0.2 %)

effects:                     # physical effects (yade_scripts/effects/*.py), applied in this order
  rolling_resistance: {mu_r: 0.6}     # the paper's RRLCM (section 3: mu_r = 0.6)

numerics:
  damping: 0.2               # NewtonIntegrator local (non-viscous) damping; twisting resistance is off
  dt_safety: 0.4             # dt = dt_safety * PWaveTimeStep, capped by the rotational bound below
  # Rotational bound (every stage): dt <= rotational_dt_safety * 2 / omega_rot, omega_rot^2 =
  # rotational_contacts * k_rot / I of the stiffest grain, k_rot per contact = ks (alpha R1 Rmax +
  # R1^2) (grain) or 2 ks (alpha + 1) R1^2 (wall), alpha = max(alpha_kr, alpha_ktw) with a moment law.
  # The P-wave step ignores the rotational springs, which are 3-5 x stiffer for the small grains:
  # at 0.6 PW a grain between a wall and two large grains spun in a period-2 limit cycle (+-27 rad/s
  # every step, omega dt = 1.97) that kept a smoke run from settling (issue 19, docs/specimen.md).
  rotational_dt_safety: 0.8
  rotational_contacts: 4     # effective contacts acting on one rotation axis (6 contacts x 2/3 axes)
  density_scaling: 1.0       # time-saving device: grain mass and weight x s (= kn / s); dt x sqrt(s)
  unload_steps: 0            # > 0: after a scaled deposit, halve s every this many steps down to 1, settle again
                             # (steps at dt_safety x PWaveTimeStep: the halving and its release are stretched
                             # to the same simulated time when the rotational cap makes dt smaller)
  unload_release_steps: 1000 # side walls frictionless for this many steps after each halving (the elastic
                             # rebound, >= ~4 column periods: quick and paper set more); with friction all
                             # along they hold the packing like a cork (docs/specimen.md)
  unload_release_floor: false # true: the floor too (it set grains spinning and creeping without rolling resistance)
  # final settling at the real density (after the unloading; unscaled runs get it too), docs/specimen.md:
  final_dt_safety: 0.3       # dt = this * PWaveTimeStep: at the real density 0.6 PW grew unstable (quick GSD)
  final_damping: 0.7         # local damping of the final settling. At 0.2 (the deposit's) quick never settled:
                             # fines percolating through the pores kept Ek above the criterion (docs/specimen.md)
  rattler_quench_every: 20   # steps; contactless grains lose the upward part of their velocity (0 = off)
  # an unscaled run (s = 1) enters the final stage when its deposit has, against the criterion's
  # values: unbalanced force < handover_uf_factor x, kinetic-energy ratio < handover_ke_factor x
  # (keeps it out of the pour) and the skeleton's (grains with >= 2 contacts) < handover_skeleton_
  # ke_factor x: the skeleton is at rest and only caged rattlers still fly (the final stage's job)
  handover_uf_factor: 10.0
  handover_ke_factor: 100.0
  handover_skeleton_ke_factor: 1.0
  # deposit device (scene/cloud_window.py): > 0 = every this many steps, cloud grains far above
  # the pile are kept from seeing each other (collider masks; they fall in rigid translation, so
  # those pairs never touch and only cost time); 0 = off
  cloud_window_every: 0
  # deposit device (scene/bed_sleep.py): > 0 = every this many steps, grains slower than
  # bed_sleep_speed (m/s, max(|v|, |w| R)) at two checks that touch no faster grain sleep (not
  # dynamic, their contacts with each other and the walls out of the loop) until a moving grain
  # touches them or their load changes; the deposit ends only with every grain awake; 0 = off
  # (not adopted, unvalidated: ~2 x on the paper deposit's tail only; docs/specimen.md "The bed sleeps")
  bed_sleep_every: 0
  bed_sleep_speed: 1.0e-4
  # InsertionSortCollider.targetInterv: 100 = YADE's default (slow grains get a short sweep, the
  # collider runs whenever one of them moves); -1 = every grain sweeps verletDist (collision
  # detection is exact either way; only how often the collider runs and how many pairs it keeps)
  collider_target_interv: 100
  collider_verlet_dist: -0.5 # InsertionSortCollider.verletDist (m; negative = that fraction of the smallest
                             # radius, YADE's convention and default): a longer sweep means rarer collider runs
                             # and more pairs for the InteractionLoop to evaluate
  # time-saving device of the final stage: it ends when the skeleton (grains with >= 2 contacts)
  # meets the kinetic-energy criterion and all grains, caged rattlers included, are below this
  # factor x the criterion's ratio (1 = the plain criterion; validated: docs/specimen.md)
  final_rattler_ke_factor: 1.0

specimen:
  box_side: 0.30             # m, square box (paper: 30 cm x 30 cm cube)
  target_height: 0.30        # m, the deposit is sized so that the settled specimen reaches ~this height
  expected_porosity: 0.40    # used only to size the deposit (paper Table 2: n = 0.39)
  cloud_porosity: 0.65       # porosity of the loose initial cloud (generated just above the floor)
  size_scale: 1.0            # grain sizes = GSD sizes * size_scale
  truncate_below_mm: null    # null = full GSD; else fines below this size are removed (curve renormalised)
  top_percentile: 10.0       # specimen top = this percentile of the surface heights (Dmax x Dmax columns)
  note: ""                   # how the profile reduces the paper's specimen (printed, in meta.yaml)

preparation:                 # how the specimen is prepared (a model choice; docs/specimen.md "Preparation")
  # gravity: the loose cloud falls and settles with the study contact law (material.mu_f, the
  #   effects' mu_r). fill_then_switch: it falls and settles with fill_mu_f / fill_mu_r (grain
  #   contacts; a wall contact takes the smaller of the wall's and the grain's friction), then
  #   the study values are switched on and the specimen settles again. Itasca's own example
  #   "Rolling Resistance Linear Contact Model: Repose Angle" (PFC 7.0 manual) builds its column
  #   "at rest under gravity in a container" with fric 0.01, rfric 0.0 and an initial porosity
  #   0.3, before the heaps vary friction and rolling resistance (docs/specimen.md "Preparation").
  # relax_in_box: the grains grown to their radii in a box closed by a lid at the height of
  #   relax_porosity, without gravity and with fill_mu_f / fill_mu_r, calmed (velocities zeroed)
  #   every 50 steps; then the lid goes, the contacts are remade with the study values and the
  #   specimen settles under gravity (PFC's ball distribute with growth_stages 1, its radius
  #   expansion with more; scene/preparation.py)
  method: gravity
  fill_mu_f: 0.01            # sliding friction during the fill or the relaxation (Itasca's 0.01)
  fill_mu_r: 0.0             # rolling-resistance coefficient during it (with rolling resistance)
  relax_porosity: 0.40       # relax_in_box: porosity of the closed box at full radii (0.3-0.7)
  growth_stages: 10          # relax_in_box: radii grown from the shrunk start in this many equal steps
  relax_overlap: 0.005       # relax_in_box: each stage until the deepest overlap < this x the smaller radius

equilibrium:                 # all of: unbalancedForce < max AND Ek / sum(m g Dmin) < max, for N checks
  unbalanced_force_max: 0.01
  kinetic_energy_ratio_max: 1.0e-5
  consecutive_checks: 3
  check_every_steps: 500
  max_steps: 5000000         # hard limit: exit 3 WITHOUT exporting
  max_simulated_time: 20.0   # s, hard limit (same)
  settled_speed: 0.005       # m/s: a sphere counts as settled in the progress lines below this speed

run:
  progress_interval_s: 10.0  # progress line at least this often (wall time)
  checkpoint_interval_s: 0.0 # O.save into DIR/.checkpoint every this many s (0 = off)
  # validation of numerics.final_rattler_ke_factor: the first time the final stage meets the
  # criterion with factor F, the packing is exported to DIR/early_stop_fF/ and the run goes on to
  # its own criterion (the same trajectory, so the pair differs only by where it stopped); a number,
  # a list of numbers > 1 (one snapshot each), or null = off
  snapshot_final_ke_factor: null
