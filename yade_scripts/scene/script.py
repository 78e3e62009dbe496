"""What every yade script of the suite shares: its arguments, the bad-input exit, its metadata.

A script (specimen.py, repose.py) is run either as ``yade -n -x SCRIPT RESOLVED.yaml OUT_DIR``
(the launcher resolved and checked the params) or by yade-batch with no arguments (the row of
$YADE_BATCH gives sample, profile and overrides; the run folder is runs/<table>/<description>/).
``start`` reads either, validates the params and the run folder before any scene is built, and
exits 2 with one line naming the file, row or field otherwise; ``common_meta`` is the part of
meta.yaml both scripts write (docs/contracts.md). Pure Python: the yade parts import yade inside.

>>> start.__name__, common_meta.__name__
('start', 'common_meta')
"""
import sys

import yaml

from . import outdir, table
from . import params as P


def read_args(command):
    """(params, out_dir, source, option): ``source`` names where the params came from (the
    resolved YAML file, or the table row), ``option`` what the run folder was given by."""
    if len(sys.argv) >= 3:
        with open(sys.argv[1]) as fh:
            return yaml.safe_load(fh), sys.argv[2], sys.argv[1], "--out"
    row, where, path = table.current_row()
    if row is None:
        raise P.ParamsError(f"usage: yade -n -x {command}.py RESOLVED.yaml OUT_DIR (or run by yade-batch)")
    params = P.resolve(command, None, None, table_row=row, table_where=where)
    return params, table.run_folder(P.ROOT, path, row["description"]), where, f"{where}: run folder"


def start(command, check=None, errors=()):
    """Arguments, params and run folder of ``command``, checked before any work: (params,
    out_dir, checked) where ``checked`` is what ``check(params, source)`` returned (a
    command's own params block, e.g. repose's). Bad input: one line on stderr, exit 2."""
    try:
        params, out_dir, source, option = read_args(command)
        P.validate(params)
        checked = check(params, source) if check else None
        outdir.check(out_dir, command, option=option)     # before any work (the launcher did too)
    except (P.ParamsError, table.TableError, OSError, yaml.YAMLError, *errors) as exc:
        print(f"error: {exc}".replace("\n", " "), file=sys.stderr, flush=True)
        sys.exit(2)
    return params, out_dir, checked


def common_meta(params, spec, state, equilibrium, domain, box, n_spheres):
    """The meta.yaml keys every script writes (contracts.md): effects, target GSD, size scale,
    domain and box (``{"min": [x, y, z], "max": [...]}``, m), gravity, wall time (s, build
    included), the equilibrium dict, time saving, scaling and performance (particle-steps per
    s of the DEM loop, without the build)."""
    from yade import O
    from .builder import GRAVITY, rotational_dt_bound
    sieve, passing = P.target_gsd(params)
    wall_time = state["wall_time"] + state.get("build_time", 0.0)
    loop_time = max(state["wall_time"], 1e-9)
    return {
        "effects": spec.applied,
        "gsd_target": {"sieve_mm": sieve, "passing_percent": passing},
        "size_scale": params["specimen"]["size_scale"],
        "domain": domain,
        "box": box,
        "gravity": list(GRAVITY),
        "wall_time": float(wall_time),
        "equilibrium": equilibrium,
        "time_saving": dict(spec.time_saving, dt=float(O.dt), dt_safety=params["numerics"]["dt_safety"],
                            dt_rotational_bound=float(rotational_dt_bound(params))),
        "scaling": P.describe_scaling(params),
        "performance": {"particle_steps_per_s": float(n_spheres * O.iter / loop_time),
                        "steps": int(O.iter), "run_wall_time": float(wall_time),
                        "stages": stage_performance(state, n_spheres)},
        "preparation": preparation_meta(params, state),
    }


def stage_performance(state, n_spheres):
    """meta.yaml ``performance.stages``: per stage label (in the order the stages ran) its steps,
    wall time (s, every session's chunks of ``O.run``, Python between chunks excluded) and
    particle-steps per s.

    >>> stage_performance({"stages": {"specimen deposit": {"steps": 100, "wall_s": 2.0}}}, 50)
    {'specimen deposit': {'steps': 100, 'wall_s': 2.0, 'particle_steps_per_s': 2500.0}}
    >>> stage_performance({}, 50)
    {}
    """
    return {k: {"steps": int(v["steps"]), "wall_s": float(v["wall_s"]),
                "particle_steps_per_s": float(n_spheres * v["steps"] / v["wall_s"]) if v["wall_s"] > 0 else None}
            for k, v in state.get("stages", {}).items()}


def preparation_meta(params, state):
    """meta.yaml ``preparation``: the method, the switch (its log line, None for gravity) and,
    for fill_then_switch, the fill's contact law.

    >>> preparation_meta({"preparation": {"method": "gravity", "fill_mu_f": 0.01, "fill_mu_r": 0.0}}, {})
    {'method': 'gravity', 'switch': None}
    """
    prep = params["preparation"]
    out = {"method": prep["method"], "switch": state.get("preparation_switch")}
    if prep["method"] in ("fill_then_switch", "relax_in_box"):
        out.update(fill_mu_f=prep["fill_mu_f"], fill_mu_r=prep["fill_mu_r"])
    if prep["method"] == "relax_in_box":
        out.update(relax_porosity=prep["relax_porosity"], growth_stages=prep["growth_stages"],
                   relax_overlap=prep["relax_overlap"], relax=state.get("relax"))
    return out
