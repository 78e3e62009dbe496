"""The deposit device of scene/bed_sleep.py: grains at rest sleep, their mutual contacts leave the loop.

What must hold for any trajectory: (1) the load a sleeper keeps is computed with YADE's own sign
convention (the sum of ``contact_load`` over a grain's contacts is what O.forces holds), (2) a
contact put to sleep comes back with every CohFrictPhys attribute it had and the sleepers'
mutual pairs really leave the container (that is the saving), (3) a deposit run with the device
ends with every grain awake, the device's record in meta.yaml, and no two grains overlapping
without a contact (a contact between an awake grain and a sleeper is never missed). Whether the
device changes the specimen is the validation study's question (docs/specimen.md), not a test's.
"""
import pytest

from conftest import ROOT, SPECIMEN_LIB, launch, need_yade, overlaps_without_contact, run_yade_probe

PROBE = SPECIMEN_LIB + r'''
from scene import bed_sleep
params = P.resolve("specimen", "sample1", "smoke", sets=["seed=3"])
state = lib["build"](params, spec_from_params(params))
O.run(8000, True)                       # a bed has formed, grains still move
out = {}
# (1) the contact loads against O.forces: one step of 1e-12 s, so that the positions the torque
# levers are taken at are the ones the forces were computed at (a real step moves them by v dt)
dt0 = O.dt
O.dt = 1e-12
O.run(1, True)
O.dt = dt0
err_f, err_t, scale = 0.0, 0.0, 0.0
for b in O.bodies:
    if not isinstance(b.shape, Sphere):
        continue
    f, t = bed_sleep._live_load(b.id)
    err_f = max(err_f, (f - O.forces.f(b.id)).norm())
    err_t = max(err_t, (t - O.forces.t(b.id)).norm() / b.shape.radius)
    scale = max(scale, O.forces.f(b.id).norm())
out.update(err_f=err_f, err_t=err_t, force_scale=scale)
# (2) everything asleep (a speed bound no grain reaches), then every grain awake again
before = {(i.id1, i.id2): {k: str(v) for k, v in i.phys.dict().items()} for i in O.interactions if i.isReal}
out["pairs_before"] = len(O.interactions)
params["numerics"]["bed_sleep_every"] = 100
params["numerics"]["bed_sleep_speed"] = 1e6
bed_sleep.install(params, state)
bed_sleep.step(state, 1e6)              # calm once
bed_sleep.step(state, 1e6)              # calm twice: asleep
spheres = sum(1 for b in O.bodies if isinstance(b.shape, Sphere))
out["asleep"] = state["bed_sleep"]["asleep"]
out["spheres"] = spheres
out["pairs_asleep"] = len(O.interactions)
out["real_asleep"] = sum(1 for i in O.interactions if i.isReal)
bed_sleep.wake_all()
after = {(i.id1, i.id2): {k: str(v) for k, v in i.phys.dict().items()} for i in O.interactions if i.isReal}
out["same_contacts"] = sorted(before) == sorted(after)
out["changed_attrs"] = sorted({k for key in before if key in after for k in before[key]
                               if before[key][k] != after[key][k]})
out["dynamic_after"] = sum(1 for b in O.bodies if isinstance(b.shape, Sphere) and b.dynamic)
bed_sleep.finish(state)
out["masks_after"] = sorted({b.groupMask for b in O.bodies})
print("PROBE_JSON " + json.dumps(out))
'''


@pytest.fixture(scope="module")
def probe(tmp_path_factory):
    return run_yade_probe(tmp_path_factory.mktemp("bed_sleep"), f"ROOT = {ROOT!r}\n", PROBE, timeout=600)


def test_a_sleepers_kept_load_uses_yades_sign_convention(probe):
    # measured on seed 3: 1.1e-14 N (force) and 4.6e-9 N (torque / R) with forces up to 325 N
    # (after a real step the torque's was 0.072 N: the levers had moved by v dt); a sign error on
    # the rolling moment would give ~mu_r x the forces
    assert probe["force_scale"] > 0
    assert probe["err_f"] < 1e-6 * probe["force_scale"]
    assert probe["err_t"] < 1e-6 * probe["force_scale"]


def test_sleeping_takes_the_pairs_out_and_waking_restores_every_contact_as_it_was(probe):
    assert probe["asleep"] == probe["spheres"], "every grain asleep under a speed bound none reaches"
    assert probe["real_asleep"] == 0, "no real contact left among sleepers and walls"
    assert probe["pairs_asleep"] < 0.05 * probe["pairs_before"], "the sleepers' pairs left the container"
    assert probe["same_contacts"], "the same contacts after waking"
    assert probe["changed_attrs"] == [], f"contact attributes changed: {probe['changed_attrs']}"
    assert probe["dynamic_after"] == probe["spheres"]
    assert probe["masks_after"] == [1], "finish gives every body YADE's default mask back"


def test_a_smoke_specimen_built_with_the_device_ends_awake_without_a_missed_contact(tmp_path):
    need_yade()
    out = tmp_path / "asleep"
    res = launch("specimen", "--sample", "sample1", "--profile", "smoke", "--out", str(out), "--seed", "4",
                 "--set", "numerics.bed_sleep_every=200")
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    assert "with grains asleep: all awake, checking again" in res.stdout
    missed = overlaps_without_contact(out)
    assert not missed, f"overlaps without a contact: {sorted(missed)[:5]}"
    import yaml
    rec = yaml.safe_load((out / "meta.yaml").read_text())["time_saving"]["bed_sleep"]
    assert rec["done"] is True and rec["asleep"] == 0 and rec["slept"] > 0


def test_the_device_is_refused_with_clumps_before_any_work(tmp_path):
    out = tmp_path / "clumps"
    res = launch("specimen", "--sample", "sample1", "--profile", "smoke", "--out", str(out),
                 "--effect", "clumps", "--set", "numerics.bed_sleep_every=200")
    assert res.returncode == 2
    assert "numerics.bed_sleep_every" in res.stderr and len(res.stderr.strip().splitlines()) == 1
    assert not out.exists()


SMALL_SMOKE = ["--sample", "sample1", "--profile", "smoke", "--seed", "2", "--set", "specimen.box_side=0.05",
               "--set", "specimen.target_height=0.05", "--set", "run.checkpoint_interval_s=0.3"]


@pytest.mark.parametrize("before,after", [(0, 200), (200, 0)])
def test_a_killed_deposit_resumes_with_the_device_switched_on_or_off(tmp_path, before, after):
    """checkpoint.RESUME_KEYS lets a long deposit take the device up or drop it: the checkpoint (all
    grains awake, saved so) is resumed, and the record says from which step the device ran."""
    import json
    import subprocess
    from conftest import LAUNCH, SYSTEM_PYTHON, kill_after_first_checkpoint, read_meta
    need_yade()
    out = tmp_path / "switch"

    def cmd(k):
        return [SYSTEM_PYTHON, LAUNCH, "specimen", *SMALL_SMOKE, "--out", str(out),
                "--set", f"numerics.bed_sleep_every={k}"]
    kill_after_first_checkpoint(cmd(before), out)
    state = json.loads((out / ".checkpoint" / "state.json").read_text())
    if state.get("stage") != "deposit":
        pytest.skip(f"the first checkpoint came after the deposit (stage {state.get('stage')})")
    res = subprocess.run(cmd(after), capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    assert "resuming from checkpoint" in res.stdout and "starting afresh" not in res.stdout
    assert f"numerics.bed_sleep_every {before} -> {after}" in res.stdout.replace("'", "")
    rec = read_meta(out)["time_saving"]["bed_sleep"]
    assert rec["done"] is True
    if after:
        assert rec["installed_at_step"] > 0, "installed when resumed, not at the start"
    else:
        assert rec.get("switched_off_on_resume") is True and rec["installed_at_step"] == 0
    assert not overlaps_without_contact(out)
