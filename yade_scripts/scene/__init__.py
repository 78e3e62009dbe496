"""Shared scene code of the yade scripts (specimen.py, repose.py); API in docs/specimen.md.

Pure-Python modules (importable without yade): params, gsd, spec, cloud, surface, table, outdir,
packing. YADE modules (import inside yade only): builder (materials, walls, engines, grains, time
step), runner (the stage runner: stepping, progress lines, checkpoints), equilibrium (the
criterion and its loop), protocol (the specimen's stages: deposit, unloading, final settling),
checkpoint (save, load, resume, skip of finished runs), export, cylinder (repose),
rolling_radius. Import what you use from its module,
so that a reader (and a tool) can follow every call.

Example (inside yade)
---------------------
>>> from scene.builder import build_engines                           # doctest: +SKIP
>>> from scene.equilibrium import run_to_equilibrium                  # doctest: +SKIP
>>> build_engines(spec, params); run_to_equilibrium(params, d_min)    # doctest: +SKIP
"""
