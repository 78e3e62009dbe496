# Noise levels for synthetic measurements of smoke-profile specimens (scoria measurements from-runs
# --noise-from params/measurements/smoke_noise.yaml): Gaussian noise of these sigmas is added to the
# simulated values and, in quadrature, to their sigma. Only `sigma` matters here; `value` is the
# typical smoke value (bare linear contact, sample 1) for orientation.
# Why these sizes: "realistic" = what a repeat laboratory (or CT) measurement of one small specimen
# would scatter by, i.e. the seed-to-seed scatter of the smoke specimens (6 cm cube, fines < 6.3 mm
# removed, ~290 spheres, sample 1) measured on this machine (docs/model_error_loop.md): bare contact
# seeds 1, 2: porosity (cmc) 0.406 / 0.403, N_c (cmc) 4.48 / 4.33, N_c (all spheres) 3.40 / 3.34;
# rolling resistance mu_r 0.5, seeds 1, 2: 0.450 / 0.431, 3.08 / 3.35, 2.41 / 2.57.
format_version: 1
description: noise levels of synthetic smoke-profile measurements (sample 1 specimen, 6 cm cube)
observables:
  - {name: porosity, test: specimen, sample: sample1, value: 0.41, sigma: 0.01, units: "1",
     kind: synthetic, source: "seed-to-seed scatter of 6 cm smoke specimens (0.003 bare, 0.013 with mu_r 0.5)"}
  - {name: coordination_number, test: specimen, sample: sample1, value: 4.4, sigma: 0.15, units: "1",
     kind: synthetic, source: "seed-to-seed scatter of the ~1.9 Dmax cmc (~100 spheres): 0.1-0.2"}
  - {name: coordination_number_all, test: specimen, sample: sample1, value: 3.4, sigma: 0.08, units: "1",
     kind: synthetic, source: "seed-to-seed scatter of the whole 6 cm specimen (~290 spheres): 0.04-0.11"}
  - {name: fabric_anisotropy, test: specimen, sample: sample1, value: 0.12, sigma: 0.01, units: "1",
     kind: synthetic, source: "seed-to-seed scatter of smoke specimens (~0.008)"}
  - {name: angle_of_repose_deg, test: repose, sample: sample1, value: 31.0, sigma: 1.0, units: deg,
     kind: synthetic, source: "reading + repeatability of a small cylinder-lift test (~1 deg)"}
  # issue 15's laboratory observables: the one-run seed sd of smoke specimens of the paper's model
  # (sample 1, seeds 1-4 with the plan runs pooled, docs/model_error_loop.md "Fingerprints")
  - {name: porosity_lower_half, test: specimen, sample: sample1, value: 0.44, sigma: 0.011, units: "1",
     kind: synthetic, source: "one-run seed sd of smoke specimens, paper's model (0.011)"}
  - {name: rattler_fraction_all, test: specimen, sample: sample1, value: 0.2, sigma: 0.032, units: "1",
     kind: synthetic, source: "one-run seed sd of smoke specimens, paper's model (0.032)"}
  - {name: floor_load_fraction, test: specimen, sample: sample1, value: 0.95, sigma: 0.013, units: "1",
     kind: synthetic, source: "one-run seed sd of smoke specimens, paper's model (0.013): a load cell under the floor"}
  # heap dimensions: read off a photograph to about a quarter of a grain (19 mm Dmax, ~10 mm d50)
  - {name: heap_height, test: repose, sample: sample1, value: 0.066, sigma: 0.003, units: m,
     kind: synthetic, source: "reading a smoke heap's height to ~1/4 grain (3 mm)"}
  - {name: heap_base_diameter, test: repose, sample: sample1, value: 0.15, sigma: 0.003, units: m,
     kind: synthetic, source: "reading a smoke heap's base diameter to ~1/4 grain (3 mm)"}
  # the vessel's drag: a load cell on the lifting rod reads the rod's force during the lift's first
  # part to ~1 % of the grains' weight (one smoke heap's seed sd: 0.02 at x 3000, 0.04 at x 300)
  - {name: cylinder_drag_fraction, test: repose, sample: sample1, value: 0.26, sigma: 0.01, units: "1",
     kind: synthetic, source: "a load cell on the lifting rod, ~1 % of the grains' weight"}
