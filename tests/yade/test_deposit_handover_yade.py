"""numerics.scaled_deposit_handover: once a scaled smoke deposit meets the unscaled runs' handover
rule (the skeleton at rest, contactless fines still flying) the rattler quench goes on at the
deposit's density until the plain criterion holds; then the run unloads and settles as usual.

The device and the plain run start from the same cloud and follow the same trajectory until the
looser rule first holds, so the handover comes no later than the plain deposit's end. Measured on
this box (seeds 1-4, session 26): handover at 9,000-11,800 steps, the device's deposit ending at
11,200-13,800 against the plain 11,800-14,000 (this small box has no long tail; quick and paper
do).

A killed run resumes with the device switched on (a key a resume may change); with any other
change it starts afresh and keeps the old checkpoint aside (scene/checkpoint.py).
"""

import subprocess

import pytest

from conftest import LAUNCH, ROOT, SYSTEM_PYTHON, kill_after_first_checkpoint, launch, need_yade, read_meta

pytestmark = [pytest.mark.yade]

SMALL_SMOKE = ["--sample", "sample1", "--profile", "smoke", "--seed", "2",
               "--set", "specimen.box_side=0.05", "--set", "specimen.target_height=0.05"]


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    need_yade()
    base = tmp_path_factory.mktemp("handover")
    runs = {}
    for name, extra in (("plain", []), ("device", ["--set", "numerics.scaled_deposit_handover=true"])):
        out = str(base / name)
        res = launch("specimen", *SMALL_SMOKE, *extra, "--out", out)
        assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
        runs[name] = read_meta(out)
    return runs


def test_device_quenches_from_the_skeleton_rule_to_the_plain_criterion(pair):
    plain, device = pair["plain"], pair["device"]
    handover = device["deposit_handover"]
    assert "deposit_handover" not in plain
    assert handover["skeleton_kinetic_energy_ratio_max"] == plain["deposit_equilibrium"]["kinetic_energy_ratio_max"]
    assert handover["kinetic_energy_ratio_max"] == 100 * plain["deposit_equilibrium"]["kinetic_energy_ratio_max"]
    assert handover["unbalanced_force_max"] == 10 * plain["deposit_equilibrium"]["unbalanced_force_max"]
    # the deposit itself ends on the plain criterion in both
    assert device["deposit_equilibrium"]["criterion"] == plain["deposit_equilibrium"]["criterion"]
    assert handover["met"] and device["deposit_equilibrium"]["met"] and plain["deposit_equilibrium"]["met"]
    assert handover["step"] <= plain["deposit_equilibrium"]["step"]
    assert handover["step"] <= device["deposit_equilibrium"]["step"]


def test_device_still_unloads_and_meets_the_full_criterion_at_the_end(pair):
    for name, meta in pair.items():
        eq = meta["equilibrium"]     # smoke's final stage: the plain criterion, no factor
        assert eq["met"] is True and eq["kinetic_energy_ratio"] < eq["kinetic_energy_ratio_max"] == 1e-5, name
        assert "specimen unload" in meta["performance"]["stages"], name
    assert pair["device"]["params"]["numerics"]["scaled_deposit_handover"] is True
    assert pair["plain"]["n_spheres"] == pair["device"]["n_spheres"]


def _checkpointed(out):
    return [SYSTEM_PYTHON, LAUNCH, "specimen", *SMALL_SMOKE, "--out", str(out),
            "--set", "run.checkpoint_interval_s=1.0", "--set", "density_scaling=30"]


def test_a_killed_deposit_resumes_with_the_device_switched_on(tmp_path):
    """The device key is one a resumed run may change (checkpoint.RESUME_KEYS): a long build can
    take it up from its checkpoint instead of starting afresh."""
    need_yade()
    out = tmp_path / "switch"
    kill_after_first_checkpoint(_checkpointed(out), out)
    res = subprocess.run(_checkpointed(out) + ["--set", "numerics.scaled_deposit_handover=true"],
                         capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    assert "resuming from checkpoint" in res.stdout
    assert "changed: numerics.scaled_deposit_handover False -> True" in res.stdout
    assert not (out / ".checkpoint.other-params").exists()
    assert read_meta(out)["params"]["numerics"]["scaled_deposit_handover"] is True


def test_other_params_start_afresh_and_keep_the_old_checkpoint(tmp_path):
    need_yade()
    out = tmp_path / "other"
    kill_after_first_checkpoint(_checkpointed(out), out)
    with open(out / ".checkpoint" / "state.json") as fh:
        killed = fh.read()
    res = subprocess.run(_checkpointed(out) + ["--set", "numerics.damping=0.3"],
                         capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    assert "resuming from checkpoint" not in res.stdout
    assert "made with other params (numerics.damping 0.2 -> 0.3): starting afresh" in res.stdout
    kept = out / ".checkpoint.other-params"
    assert (kept / "scene.yade.gz").is_file() and (kept / "state.json").read_text() == killed
    assert read_meta(out)["params"]["numerics"]["damping"] == 0.3
