"""Shared scene code of the yade scripts (specimen.py, repose.py); API in docs/specimen.md.

Pure-Python modules (importable without yade): params, gsd, spec, cloud, surface, table, outdir.
YADE modules (import inside yade only): builder, equilibrium, export. Their main functions are
also reachable as attributes of this package, loaded on first use, e.g. ``scene.build_engines``.

Example (inside yade)
---------------------
>>> import scene                                                     # doctest: +SKIP
>>> scene.build_engines(spec, params); scene.run_to_equilibrium(params, d_min)  # doctest: +SKIP
"""
import importlib

_LAZY = {
    "grain_material": "builder", "grain_material_for_radius": "builder",
    "wall_material": "builder", "copy_material": "builder", "add_walls_box": "builder", "build_engines": "builder",
    "add_grains": "builder", "set_time_step": "builder", "rotational_time_step": "builder", "rescale_grain_density": "builder", "GRAVITY": "builder",
    "run_to_equilibrium": "equilibrium", "settle": "equilibrium", "NotSettled": "equilibrium", "exit_not_settled": "equilibrium",
    "save_checkpoint": "equilibrium", "load_checkpoint": "equilibrium",
    "criterion_text": "equilibrium",
    "resume_or_build": "checkpoint", "exit_if_exported": "checkpoint",
    "export_run": "export", "sphere_index": "export",
}


def __getattr__(name):
    if name in _LAZY:
        mod = importlib.import_module(f"{__name__}.{_LAZY[name]}")
        return getattr(mod, name)
    raise AttributeError(f"module 'scene' has no attribute '{name}'")
