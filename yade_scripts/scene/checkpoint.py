"""Resume a run from DIR/.checkpoint when its params are the same, else build it afresh.

Definition: with ``run.checkpoint_interval_s`` > 0 the run keeps DIR/.checkpoint/ holding
params.yaml (the resolved params), scene.yade.gz (O.save) and state.json (the script's state).
Running the same command again (same resolved params) O.loads the scene and continues; other
params discard the checkpoint (it is this command's own file). The export removes the checkpoint
once the new export is complete (scene/export.py); an interrupted run (Ctrl-C, kill) keeps the last
one. DIR itself was checked before any work (scene/outdir.py: a new or empty folder or a run
folder of the same command). Inside yade.

Example (inside yade)
---------------------
>>> state, ckpt = resume_or_build(params, out_dir, lambda: build(params, spec), "specimen")  # doctest: +SKIP
"""
import json
import os
import shutil
import sys
import time

import yaml

from . import params as P


def exit_if_exported(params, out_dir, label):
    """Exit 0 when OUT_DIR already holds an export made with exactly these resolved params.

    Running the same command (or the same yade-batch table) again is then a no-op, whereas
    changed params (a new default in base.yaml, another --set) run it again and replace the old
    export atomically at the end; the keys that changed are printed.
    """
    meta = os.path.join(out_dir, "meta.yaml")
    if not os.path.isfile(meta):
        return
    try:
        with open(meta) as fh:
            old = (yaml.safe_load(fh) or {}).get("params")
    except (OSError, yaml.YAMLError):
        old = None
    new = P.to_plain(params)
    if old == new:
        # leftovers of this command, if the run was stopped between the export and the cleanup
        for own in (".checkpoint", ".export.part"):
            shutil.rmtree(os.path.join(out_dir, own), ignore_errors=True)
        print(f"[{label}] {out_dir} was already exported with these params: nothing to do "
              "(change a param or remove the folder to run it again)", flush=True)
        sys.exit(0)
    if isinstance(old, dict):
        flat_old, flat_new = P._flatten(old), P._flatten(new)    # the params' dotted keys
        keys = sorted(k for k in set(flat_old) | set(flat_new) if flat_old.get(k) != flat_new.get(k))
    else:
        keys = ["(unreadable meta.yaml)"]
    print(f"[{label}] {out_dir} was exported with other params (differs in: "
          f"{', '.join(keys[:8])}{' ...' if len(keys) > 8 else ''}): running again; the old export "
          "is replaced when the new one is complete", flush=True)


def resume_or_build(params, out_dir, build, label):
    """(state, checkpoint_dir or None). ``build()`` makes a fresh scene and returns its state dict.

    A resumed state has ``resumed_at_step``; a fresh one ``build_time`` (s).
    """
    from yade import O
    t0 = time.time()
    ckpt = os.path.join(out_dir, ".checkpoint")
    use = params["run"]["checkpoint_interval_s"] > 0
    state = None
    if use and os.path.isfile(os.path.join(ckpt, "params.yaml")):
        with open(os.path.join(ckpt, "params.yaml")) as fh:
            same = yaml.safe_load(fh) == P.to_plain(params)
        if same:
            state = load_checkpoint(ckpt)
            if state is not None:
                state["resumed_at_step"] = int(O.iter)
                print(f"[{label}] resuming from checkpoint {ckpt} at step {O.iter}, "
                      f"t = {O.time:.4g} s", flush=True)
        else:
            print(f"[{label}] {ckpt} was made with other params: starting afresh", flush=True)
            shutil.rmtree(ckpt)
    if state is None:
        state = build()
        state["build_time"] = time.time() - t0
        if use:
            os.makedirs(ckpt, exist_ok=True)
            P.dump(params, os.path.join(ckpt, "params.yaml"))
    return state, (ckpt if use else None)


def save_checkpoint(checkpoint_dir, state):
    """O.save the scene and dump ``state`` (JSON) into ``checkpoint_dir`` atomically."""
    os.makedirs(checkpoint_dir, exist_ok=True)
    tmp = os.path.join(checkpoint_dir, "scene.part.yade.gz")
    from yade import O
    O.save(tmp)
    os.replace(tmp, os.path.join(checkpoint_dir, "scene.yade.gz"))
    tmpj = os.path.join(checkpoint_dir, "state.part.json")
    with open(tmpj, "w") as fh:
        json.dump(state, fh)
    os.replace(tmpj, os.path.join(checkpoint_dir, "state.json"))


def load_checkpoint(checkpoint_dir):
    """O.load a checkpoint; return its state dict, or None if there is none."""
    scene = os.path.join(checkpoint_dir, "scene.yade.gz")
    sfile = os.path.join(checkpoint_dir, "state.json")
    if not (os.path.isfile(scene) and os.path.isfile(sfile)):
        return None
    with open(sfile) as fh:
        state = json.load(fh)
    from yade import O
    O.load(scene)
    return state
