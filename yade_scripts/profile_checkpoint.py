"""Where a run's time goes: time N steps of a checkpointed scene engine by engine.

Run (headless; -jN sets YADE's OpenMP threads):
    yade -jN -n -x yade_scripts/profile_checkpoint.py RUN_DIR N_STEPS OUT.json [verlet=V] [cloud_window=K]
        [bed_sleep=K] [collider.ATTR=VALUE ...] [ig2.ATTR=VALUE ...]

verlet=V (optional; a bare number means the same): the collider's verletDist for the timed steps
(m; negative: a fraction of the smallest radius, YADE's convention), to measure what the potential
interactions cost. cloud_window=K (optional, a deposit checkpoint): the deposit device of
scene/cloud_window.py, checked every K steps, installed on the loaded scene (grains still in the
cloud's rigid fall are hidden), whatever the run's own params say. bed_sleep=K (optional, a deposit
checkpoint): the deposit device of scene/bed_sleep.py, checked every K steps, installed likewise;
its first 2 K + 10 steps (grains sleep after two calm checks) are run before the timing starts
and are not timed. collider.ATTR=VALUE: an
attribute of the InsertionSortCollider for the timed steps (e.g. collider.targetInterv=-1, the
same sweep distance for every grain; YADE's default 100 shrinks the sweep of slow grains).
ig2.ATTR=VALUE: an attribute set on each geometry functor of the InteractionLoop that has it (e.g.
ig2.updateRotations=0: no precomputed relative rotations, which the incremental moment law does
not read).

Loads RUN_DIR/.checkpoint (scene.yade.gz, state.json, params.yaml: a specimen killed or still
running), puts back the Python engines of the stage it was in (scene/protocol.py; a loaded scene
has the PyRunners but not the functions they call), switches on ``O.timingEnabled`` and runs
N_STEPS. Writes OUT.json: per engine the wall time (s) and its share, the step rate, particle-steps
per s, the number of real interactions and the threads; prints ``yade.timing.stats()``. The
checkpoint is only read: the run folder is not changed. Exit 2 on bad arguments.
"""
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))

import yaml  # noqa: E402


USAGE = ("usage: yade -jN -n -x profile_checkpoint.py RUN_DIR N_STEPS OUT.json [verlet=V] [cloud_window=K] "
         "[bed_sleep=K] [collider.ATTR=VALUE ...] [ig2.ATTR=VALUE ...]")


def _options(args):
    """{'verlet': float or None, 'cloud_window': int, 'bed_sleep': int, ...} from the arguments after OUT.json."""
    opts = {"verlet": None, "cloud_window": 0, "bed_sleep": 0}
    for arg in args:
        key, _, value = arg.rpartition("=") if "=" in arg else ("verlet", "=", arg)
        if key == "verlet":
            try:
                opts["verlet"] = float(value)
            except ValueError:
                raise ValueError(f"verlet: a number (m, or negative: a fraction of Rmin), got {value!r}") from None
        elif key.startswith(("collider.", "ig2.")):
            try:
                opts.setdefault(key.split(".", 1)[0], {})[key.split(".", 1)[1]] = float(value)
            except ValueError:
                raise ValueError(f"{key}: a number, got {value!r}") from None
        elif key in ("cloud_window", "bed_sleep"):
            if not value.isdigit() or int(value) < 1:
                raise ValueError(f"{key}: a whole number of steps >= 1, got {value!r}")
            opts[key] = int(value)
        else:
            raise ValueError(f"{arg!r}: unknown option ({USAGE})")
    return opts


def _args():
    if len(sys.argv) < 4:
        raise ValueError(USAGE)
    run_dir, steps, out = sys.argv[1], sys.argv[2], sys.argv[3]
    opts = _options(sys.argv[4:])
    ckpt = os.path.join(run_dir, ".checkpoint")
    for name in ("scene.yade.gz", "state.json", "params.yaml"):
        if not os.path.isfile(os.path.join(ckpt, name)):
            raise ValueError(f"{run_dir}: no checkpoint ({ckpt}/{name} missing)")
    if not steps.isdigit() or int(steps) < 1:
        raise ValueError(f"N_STEPS: a whole number >= 1, got {steps!r}")
    if os.path.exists(out) and not out.endswith(".json"):
        raise ValueError(f"{out}: exists and is no .json file")
    return ckpt, int(steps), out, opts


def main():
    try:
        ckpt, n_steps, out, opts = _args()
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr, flush=True)
        sys.exit(2)
    from yade import O, timing, utils
    from yade.wrapper import Sphere
    from scene.checkpoint import load_checkpoint
    from scene.protocol import enter_final_stage, install_twist_quench
    with open(os.path.join(ckpt, "params.yaml")) as fh:
        params = yaml.safe_load(fh)
    state = load_checkpoint(ckpt)
    stage = state.get("stage", "deposit")
    if stage == "final":
        enter_final_stage(params)
    else:
        install_twist_quench(params)
    verlet = opts["verlet"]
    if stage == "deposit" and (opts["cloud_window"] or "cloud_window" in state):
        from scene import cloud_window
        if opts["cloud_window"]:
            params["numerics"]["cloud_window_every"] = opts["cloud_window"]
        cloud_window.install(params, state)
    warmup = 10
    if opts["bed_sleep"]:
        if stage != "deposit":
            raise SystemExit(f"error: bed_sleep: a device of the deposit, the checkpoint is in stage {stage!r}")
        from scene import bed_sleep, params as P
        # a checkpoint of older code lacks the device's keys: today's defaults (params/base.yaml)
        for key, value in P.load_yaml(os.path.join(P.PARAMS_DIR, "base.yaml"))[0]["numerics"].items():
            params["numerics"].setdefault(key, value)
        params["numerics"]["bed_sleep_every"] = opts["bed_sleep"]
        bed_sleep.install(params, state)
        warmup = 2 * opts["bed_sleep"] + 10
    threads = O.numThreads           # yade -jN
    n_spheres = sum(1 for b in O.bodies if isinstance(b.shape, Sphere))
    for e in O.engines:
        if type(e).__name__ == "InsertionSortCollider":
            if verlet is not None:
                e.verletDist = verlet
            for attr, value in opts.get("collider", {}).items():
                if not hasattr(e, attr):
                    raise SystemExit(f"error: InsertionSortCollider has no attribute {attr!r}")
                setattr(e, attr, type(getattr(e, attr))(value))
        if type(e).__name__ == "InteractionLoop":
            for attr, value in opts.get("ig2", {}).items():
                having = [f for f in e.geomDispatcher.functors if hasattr(f, attr)]
                if not having:
                    raise SystemExit(f"error: no geometry functor has an attribute {attr!r}")
                for f in having:         # e.g. the sphere-sphere functor only
                    setattr(f, attr, type(getattr(f, attr))(value))
    O.run(warmup, True)             # the collider's first sort, lazy setup, the first sleepers: not timed
    O.timingEnabled = True
    timing.reset()
    t0, i0 = time.time(), O.iter
    O.run(n_steps, True)
    wall = time.time() - t0
    engines = []
    for e in O.engines:
        ns = e.execTime          # ns, accumulated while timingEnabled
        engines.append({"engine": type(e).__name__, "label": e.label, "wall_s": ns * 1e-9,
                        "calls": int(e.execCount)})
    total = sum(e["wall_s"] for e in engines)
    for e in engines:
        e["share"] = e["wall_s"] / total if total > 0 else 0.0
    res = {"checkpoint": os.path.abspath(ckpt), "stage": stage, "steps": int(O.iter - i0),
           "from_step": int(i0), "threads": int(threads), "n_spheres": n_spheres,
           "real_interactions": int(sum(1 for i in O.interactions if i.isReal)),
           "interactions": len(O.interactions),       # real + potential (bounding boxes overlap)
           "collider": {k: getattr(c, k) for c in O.engines if type(c).__name__ == "InsertionSortCollider"
                        for k in ("verletDist", "numAction", "targetInterv", "minSweepDistFactor")},
           "cloud_window": state.get("cloud_window"),
           "bed_sleep": state.get("bed_sleep"),
           "dt": float(O.dt), "wall_s": wall, "steps_per_s": (O.iter - i0) / wall,
           "particle_steps_per_s": n_spheres * (O.iter - i0) / wall,
           "engines_wall_s": total, "engines": engines,
           "unbalanced_force": float(utils.unbalancedForce())}
    timing.stats()
    tmp = out + ".part"
    with open(tmp, "w") as fh:
        json.dump(res, fh, indent=1)
    os.replace(tmp, out)
    print(f"[profile] {res['steps']} steps of stage {stage} at {threads} thread(s): {res['steps_per_s']:.2f} "
          f"steps/s, {res['particle_steps_per_s']:.3g} particle-steps/s; " + ", ".join(
              f"{e['label'] or e['engine']} {100 * e['share']:.0f} %" for e in engines if e["share"] >= 0.01),
          flush=True)


main()
sys.exit(0)
