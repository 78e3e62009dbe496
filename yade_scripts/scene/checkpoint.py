"""Resume a run from DIR/.checkpoint when its params are the same, else build it afresh.

Definition: with ``run.checkpoint_interval_s`` > 0 the run keeps DIR/.checkpoint/ holding
params.yaml (the resolved params), scene.yade.gz (O.save) and state.json (the script's state).
Running the same command again (same resolved params) O.loads the scene and continues, also when
the params differ only in RESUME_KEYS (the run's bookkeeping and the bed-sleep device; the changes
are printed and the checkpoint's params.yaml updated). Other params start afresh and keep the old checkpoint as
DIR/.checkpoint.other-params/ (-2, -3, ... when that name is taken; none is ever replaced), and a
kept checkpoint that the params of a later run can resume becomes the checkpoint again: a
mistyped --set cannot throw away a build of many hours. The export removes the checkpoint
once the new export is complete (scene/export.py); an interrupted run (Ctrl-C, kill) keeps the last
one. DIR itself was checked before any work (scene/outdir.py: a new or empty folder or a run
folder of the same command). Inside yade, but for the fork's checks and seeding (pure Python).

Forks (issue 14: paired tests of what acts only in the final stage). When a checkpointed run enters
its final stage (scene/protocol.py) it keeps a copy of the checkpoint of that moment in
DIR/.stage_final/ (kept after the export). ``launch.py specimen --fork DIR --out NEW --set
numerics.final_dt_safety=0.6`` starts NEW from that copy: its params may differ from DIR's only in
keys that act from the final stage on (FORK_KEYS; any other difference is refused before any work),
so NEW and DIR share the deposit and the unloading exactly and differ only by the change.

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
from .outdir import OTHER_PARAMS, kept_checkpoints


#: the checkpoint taken when the final stage begins, the start of forks (kept after the export)
STAGE_FINAL = ".stage_final"
#: what a fork may change (dotted keys; a trailing dot = the whole section): only what acts from the
#: final stage on (its time step, damping, rattler quench and stopping rule, the run's bookkeeping)
FORK_KEYS = ("numerics.final_dt_safety", "numerics.final_damping", "numerics.rattler_quench_every",
             "numerics.final_rattler_ke_factor", "equilibrium.", "run.")


#: what a resumed run may change: the run's bookkeeping (checkpoint and progress intervals,
#: snapshots; the stage a run is in is in its state) and the bed-sleep deposit device
#: (scene/bed_sleep.py: it changes when steps are cheap, its record says from which step it ran),
#: so that a long deposit can switch it on or off; absent in a checkpoint older than the device
RESUME_KEYS = ("run.", "numerics.bed_sleep_every", "numerics.bed_sleep_speed")


def _listed(key, keys):
    """True when the dotted ``key`` is one of ``keys`` (a key ending in '.' names its whole section)."""
    return any(key == k or (k.endswith(".") and key.startswith(k)) for k in keys)


def resume_changes(old, new):
    """(changes, resumable): {dotted key: (checkpoint's value, now)} of a checkpoint made with
    ``old`` params resumed with ``new``, and whether every change is one of RESUME_KEYS. A key
    absent from an older checkpoint (a default added since) counts as changed.

    >>> resume_changes({"run": {"seed": 1}}, {"run": {"seed": 1}})
    ({}, True)
    >>> resume_changes({"run": {"progress_interval_s": 5.0}}, {"run": {"progress_interval_s": 1.0}})
    ({'run.progress_interval_s': (5.0, 1.0)}, True)
    >>> resume_changes({"numerics": {"damping": 0.2}}, {"numerics": {"damping": 0.3}})[1]
    False
    >>> resume_changes({"numerics": {}}, {"numerics": {"bed_sleep_every": 200}})
    ({'numerics.bed_sleep_every': (None, 200)}, True)
    """
    changes = P.changed_keys(old, new) if isinstance(old, dict) else {"(unreadable params.yaml)": (old, None)}
    return changes, all(_listed(k, RESUME_KEYS) for k in changes)


class ForkError(P.ParamsError):
    """A fork that cannot start; the message is one line naming the folder or the key."""


def fork_changes(source_run, params):
    """{dotted key: (source value, fork value)} of a fork of ``source_run`` with ``params``.

    ForkError (one line) when the source has no final-stage copy or a key outside FORK_KEYS differs.
    Pure Python, writes nothing.

    >>> import tempfile
    >>> fork_changes(tempfile.mkdtemp(), {})                        # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    scene.checkpoint.ForkError: --fork ...: no final-stage copy (.stage_final/) ...
    """
    old = _params_of(os.path.join(source_run, STAGE_FINAL))
    if not isinstance(old, dict) or not os.path.isfile(os.path.join(source_run, STAGE_FINAL, "scene.yade.gz")):
        raise ForkError(f"--fork {source_run}: no final-stage copy ({STAGE_FINAL}/) in that folder: "
                        "only a run with run.checkpoint_interval_s > 0 that reached its final stage "
                        "(code of 2026-12-17 or later) has one")
    changes = P.changed_keys(old, P.to_plain(params))
    for k, (a, b) in changes.items():
        if not _listed(k, FORK_KEYS):
            raise ForkError(f"--fork {source_run}: {k} differs from the source run's ({a!r} -> {b!r}); "
                            f"a fork may change only what acts from the final stage on "
                            f"({', '.join(FORK_KEYS)})")
    return changes


def seed_fork(source_run, params, out_dir, changes):
    """Make ``out_dir``/.checkpoint the source's final-stage copy with ``params`` (a fork), unless
    ``out_dir`` already holds an export or a checkpoint of its own (then the run resumes or exits
    as any other). ``changes``: what ``fork_changes`` returned. Returns True when it seeded."""
    ckpt = os.path.join(out_dir, ".checkpoint")
    if os.path.exists(os.path.join(out_dir, "meta.yaml")) or os.path.exists(ckpt):
        return False
    src = os.path.join(source_run, STAGE_FINAL)
    part = ckpt + ".part"
    shutil.rmtree(part, ignore_errors=True)
    os.makedirs(part)
    shutil.copyfile(os.path.join(src, "scene.yade.gz"), os.path.join(part, "scene.yade.gz"))
    with open(os.path.join(src, "state.json")) as fh:
        state = json.load(fh)
    state["forked_from"] = {"run": os.path.abspath(source_run), "stage": "final",
                            "changes": {k: [a, b] for k, (a, b) in changes.items()}}
    with open(os.path.join(part, "state.json"), "w") as fh:
        json.dump(state, fh)
    P.dump(params, os.path.join(part, "params.yaml"))
    os.rename(part, ckpt)
    return True


def save_stage_entry(checkpoint_dir, state, params):
    """Keep the scene and state at the start of the final stage in RUN/.stage_final/ (atomically;
    the start of forks). No-op without checkpoints."""
    if not checkpoint_dir:
        return
    final = os.path.join(os.path.dirname(checkpoint_dir), STAGE_FINAL)
    part = final + ".part"
    shutil.rmtree(part, ignore_errors=True)
    save_checkpoint(part, state)
    P.dump(params, os.path.join(part, "params.yaml"))
    shutil.rmtree(final, ignore_errors=True)
    os.rename(part, final)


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
        keys = list(P.changed_keys(old, new))                  # the params' dotted keys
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
    now = P.to_plain(params)
    if use:
        _swap_in_kept(out_dir, ckpt, now, label)
    if use and os.path.isfile(os.path.join(ckpt, "params.yaml")):
        changes, resumable = resume_changes(_params_of(ckpt), now)
        said = ", ".join(f"{k} {a!r} -> {b!r}" for k, (a, b) in list(changes.items())[:8])
        if resumable:
            state = load_checkpoint(ckpt)
            if state is not None:
                state["resumed_at_step"] = int(O.iter)
                if changes:
                    P.dump(params, os.path.join(ckpt, "params.yaml"))
                    state.setdefault("resumed_with_changes", []).append(
                        {"step": int(O.iter), "changes": {k: [a, b] for k, (a, b) in changes.items()}})
                print(f"[{label}] resuming from checkpoint {ckpt} at step {O.iter}, "
                      f"t = {O.time:.4g} s" + (f"; changed: {said}" if changes else ""), flush=True)
        else:
            kept = _free_kept_name(out_dir)
            os.rename(ckpt, kept)
            print(f"[{label}] {ckpt} was made with other params ({said}{' ...' if len(changes) > 8 else ''}): "
                  f"starting afresh; that checkpoint is kept as {kept}", flush=True)
    if state is None:
        state = build()
        state["build_time"] = time.time() - t0
        if use:
            os.makedirs(ckpt, exist_ok=True)
            P.dump(params, os.path.join(ckpt, "params.yaml"))
    return state, (ckpt if use else None)


def _params_of(checkpoint_dir):
    """The params.yaml of a checkpoint as a dict, or None when unreadable."""
    try:
        with open(os.path.join(checkpoint_dir, "params.yaml")) as fh:
            return yaml.safe_load(fh)
    except (OSError, yaml.YAMLError):
        return None


def _free_kept_name(out_dir):
    """OUT_DIR/.checkpoint.other-params, or -2, -3, ...: the first free one (none is replaced)."""
    n, name = 1, OTHER_PARAMS
    while os.path.lexists(os.path.join(out_dir, name)):
        n += 1
        name = f"{OTHER_PARAMS}-{n}"
    return os.path.join(out_dir, name)


def _swap_in_kept(out_dir, ckpt, now, label):
    """When a kept checkpoint (``kept_checkpoints``) can be resumed with the params ``now`` and the
    current one cannot (or there is none), put the kept one back as the checkpoint, keeping the
    current one aside in its place: a run restarted by mistake and then given its old params back
    continues where it was."""
    if os.path.isfile(os.path.join(ckpt, "params.yaml")) and resume_changes(_params_of(ckpt), now)[1]:
        return
    for name in kept_checkpoints(out_dir):
        kept = os.path.join(out_dir, name)
        if os.path.isfile(os.path.join(kept, "scene.yade.gz")) and resume_changes(_params_of(kept), now)[1]:
            if os.path.lexists(ckpt):
                aside = _free_kept_name(out_dir)
                os.rename(ckpt, aside)
                print(f"[{label}] {ckpt} (other params) is kept as {aside}", flush=True)
            os.rename(kept, ckpt)
            print(f"[{label}] {kept} was made with these params: it is the checkpoint again", flush=True)
            return


#: functions run before every save_checkpoint: a device that takes contacts out of the scene
#: (scene/bed_sleep.py) puts them back first, so that a checkpoint is always the whole scene
_BEFORE_SAVE = []


def before_save(fn, remove=False):
    """Run ``fn()`` before every save_checkpoint from now on (or no longer, with ``remove``)."""
    if fn in _BEFORE_SAVE:
        _BEFORE_SAVE.remove(fn)
    if not remove:
        _BEFORE_SAVE.append(fn)


#: the O.tags entry that carries the state inside the saved scene
STATE_TAG = "scoria_checkpoint_state"


def save_checkpoint(checkpoint_dir, state):
    """O.save the scene and dump ``state`` (JSON) into ``checkpoint_dir`` atomically.

    The state also travels inside the scene file (``O.tags[STATE_TAG]``): the two files are
    replaced one after the other, so a kill between the two replacements would pair a new scene
    with the state of the checkpoint before (a stage that began in between would be resumed as
    the one before it). state.json stays for readers that do not load the scene (the status,
    the launcher's checks)."""
    for fn in _BEFORE_SAVE:
        fn()
    os.makedirs(checkpoint_dir, exist_ok=True)
    tmp = os.path.join(checkpoint_dir, "scene.part.yade.gz")
    from yade import O
    O.tags[STATE_TAG] = json.dumps(state)
    O.save(tmp)
    os.replace(tmp, os.path.join(checkpoint_dir, "scene.yade.gz"))
    tmpj = os.path.join(checkpoint_dir, "state.part.json")
    with open(tmpj, "w") as fh:
        json.dump(state, fh)
    os.replace(tmpj, os.path.join(checkpoint_dir, "state.json"))


def load_checkpoint(checkpoint_dir):
    """O.load a checkpoint; return its state dict, or None if there is none: the state saved
    inside the scene, plus the keys that only state.json has (what a tool added without loading
    the scene: a fork's ``forked_from``, seed_fork); state.json alone for a checkpoint of code
    before the tag."""
    scene = os.path.join(checkpoint_dir, "scene.yade.gz")
    sfile = os.path.join(checkpoint_dir, "state.json")
    if not (os.path.isfile(scene) and os.path.isfile(sfile)):
        return None
    with open(sfile) as fh:
        state = json.load(fh)
    from yade import O
    O.load(scene)
    if STATE_TAG in O.tags.keys():
        own = json.loads(O.tags[STATE_TAG])
        state = dict(own, **{k: v for k, v in state.items() if k not in own})
    return state
