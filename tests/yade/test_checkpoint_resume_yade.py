"""A killed run and the params it is resumed with (scene/checkpoint.py).

Changed bookkeeping (``run.``, checkpoint.RESUME_KEYS) resumes from the checkpoint, the change
printed; any other change starts afresh and keeps the old checkpoint as
``.checkpoint.other-params/`` (then ``-2``, ...), and the old params take it back: a mistyped
--set cannot throw away hours of a build.
"""
import subprocess

import pytest

from conftest import LAUNCH, ROOT, SYSTEM_PYTHON, kill_after_first_checkpoint, need_yade, read_meta

pytestmark = [pytest.mark.yade]

SMALL_SMOKE = ["--sample", "sample1", "--profile", "smoke", "--seed", "2",
               "--set", "specimen.box_side=0.05", "--set", "specimen.target_height=0.05"]


def _checkpointed(out):
    return [SYSTEM_PYTHON, LAUNCH, "specimen", *SMALL_SMOKE, "--out", str(out),
            "--set", "run.checkpoint_interval_s=1.0", "--set", "density_scaling=30"]


def test_a_killed_run_resumes_with_changed_bookkeeping(tmp_path):
    need_yade()
    out = tmp_path / "switch"
    kill_after_first_checkpoint(_checkpointed(out), out)
    res = subprocess.run(_checkpointed(out) + ["--set", "run.progress_interval_s=2.5"],
                         capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    assert "resuming from checkpoint" in res.stdout
    assert "; changed: run.progress_interval_s " in res.stdout and "-> 2.5" in res.stdout
    assert not (out / ".checkpoint.other-params").exists()
    assert read_meta(out)["params"]["run"]["progress_interval_s"] == 2.5


def test_other_params_keep_the_old_checkpoint_and_the_old_params_take_it_back(tmp_path):
    need_yade()
    out = tmp_path / "other"
    kill_after_first_checkpoint(_checkpointed(out), out)
    first = (out / ".checkpoint" / "state.json").read_text()
    # other params: a fresh run, the first checkpoint kept aside (killed once its own exists)
    kept = out / ".checkpoint.other-params"
    kill_after_first_checkpoint(_checkpointed(out) + ["--set", "numerics.damping=0.3"], out,
                                also=str(kept / "scene.yade.gz"))
    assert (kept / "state.json").read_text() == first
    assert " damping: 0.3" in (out / ".checkpoint" / "params.yaml").read_text()
    # the first params again: their kept checkpoint is resumed, the other one kept in turn
    res = subprocess.run(_checkpointed(out), capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    assert "was made with these params: it is the checkpoint again" in res.stdout
    assert "resuming from checkpoint" in res.stdout and "starting afresh" not in res.stdout
    second = out / ".checkpoint.other-params-2"
    assert (second / "scene.yade.gz").is_file() and " damping: 0.3" in (second / "params.yaml").read_text()
    assert not kept.exists()
    assert read_meta(out)["params"]["numerics"]["damping"] == 0.2


PAIR_PROBE = r'''
import json, os, sys
sys.path.insert(0, ROOT + "/yade_scripts")
from yade import O, utils
from scene.checkpoint import save_checkpoint, load_checkpoint
O.bodies.append(utils.sphere((0, 0, 0), 0.01))
save_checkpoint("ck", {"stage": "deposit", "step": 0})
stale = open(os.path.join("ck", "state.json")).read()
O.run(5, True)
save_checkpoint("ck", {"stage": "unload", "step": 5})
# a kill between the scene's replacement and state.json's, and a tool that edits state.json alone
json.dump(dict(json.loads(stale), forked_from={"run": "source"}), open(os.path.join("ck", "state.json"), "w"))
print("PROBE_JSON " + json.dumps({"state": load_checkpoint("ck"), "iter": O.iter}))
'''


def test_a_scene_is_resumed_with_its_own_state_even_if_state_json_is_older(tmp_path):
    """The state travels inside the scene (checkpoint.STATE_TAG), so a kill between the two files'
    replacements cannot resume a new scene as the stage before; what a tool added to state.json
    alone (a fork's forked_from) is kept."""
    from conftest import run_yade_probe
    res = run_yade_probe(tmp_path, f"ROOT = {ROOT!r}\n", PAIR_PROBE)
    assert res["iter"] == 5
    assert res["state"]["stage"] == "unload" and res["state"]["step"] == 5
    assert res["state"]["forked_from"] == {"run": "source"}
