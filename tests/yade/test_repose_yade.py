"""The cylinder-lift repose test in YADE: bad input refused before any scene, and a smoke trend.

The trend runs three smoke heaps (~30-45 s each) at low sliding friction (mu_f = 0.3) and
mu_r = 0, 0.3, 0.9: the mu_r = 0 heap must spread to a low angle and the angle must rise with
mu_r beyond the measurement intervals. Each heap must be at rest when measured (meta.yaml).
"""
import json
import os
import shutil
import subprocess
import sys

import pytest
import yaml

from scoria.repose import measure_run

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LAUNCH = os.path.join(ROOT, "yade_scripts", "launch.py")
SCRIPT = os.path.join(ROOT, "yade_scripts", "repose.py")
YADE_PY = "/usr/bin/python3"          # the launcher runs under YADE's Python

sys.path.insert(0, os.path.join(ROOT, "yade_scripts"))
from scene import cylinder  # noqa: E402  (pure-Python part)


def need_yade():
    if shutil.which("yade") is None:
        pytest.skip("yade is not on PATH")


def launch(*args, env=None, timeout=300):
    return subprocess.run([YADE_PY, LAUNCH, *args], capture_output=True, text=True, timeout=timeout,
                          env=env, cwd=ROOT)


# ------------------------------------------------------------------ bad input, no yade needed

def _rep(**over):
    rep = {"cylinder_radius": 0.04, "fill_height": 0.07, "lift_speed": 0.1, "segments": 24,
           "floor_half_size": 0.15, "max_settle_time": 3.0, "stiffness_model": "constant"}
    rep.update(over)
    return {"repose": rep}


@pytest.mark.parametrize("key,value,msg", [
    ("lift_speed", 0.0, "repose.lift_speed = 0.0 must be > 0 m/s"),
    ("lift_speed", -0.1, "repose.lift_speed = -0.1 must be > 0"),
    ("cylinder_radius", float("nan"), "repose.cylinder_radius must be a finite number"),
    ("segments", 3, "repose.segments = 3 must be > 4"),
    ("stiffness_model", "hertz", "repose.stiffness_model must be one of constant, young"),
    ("floor_half_size", 0.03, "must exceed repose.cylinder_radius"),
])
def test_validate_repose_names_the_field(key, value, msg):
    with pytest.raises(cylinder.ReposeParamsError, match=msg.replace("(", r"\(").replace(".", r"\.")):
        cylinder.validate_repose(_rep(**{key: value}), where="row 7")
    with pytest.raises(cylinder.ReposeParamsError, match="^row 7: "):
        cylinder.validate_repose(_rep(**{key: value}), where="row 7")


def test_validate_repose_accepts_the_profiles():
    from scene import params as P
    for profile in ("smoke", "quick", "tall", "paper"):
        p = P.resolve("repose", "sample1", profile)
        assert cylinder.validate_repose(p)["lift_speed"] > 0


def _table(tmp_path, header, row):
    path = tmp_path / "repose_bad.table"
    path.write_text(f"# script: repose\ndescription sample profile {header}\nbad 'sample1' 'smoke' {row}\n")
    return str(path)


@pytest.mark.parametrize("header,row,msg", [
    ("mu_r", "-0.2", "mu_r"),
    ("lift_velocity", "0.1", "unknown parameter 'lift_velocity'"),
])
def test_bad_table_row_refused_before_any_job(tmp_path, header, row, msg):
    table = _table(tmp_path, header, row)
    # --yade-batch names a program that must never run: the row is refused first.
    res = launch("batch", table, "--yade-batch", "/nonexistent/yade-batch")
    assert res.returncode == 2
    assert f"{table}:3" in res.stderr and msg in res.stderr
    assert "nonexistent" not in res.stderr


@pytest.mark.yade
def test_zero_lift_speed_row_exits_2_before_the_scene(tmp_path):
    need_yade()
    table = _table(tmp_path, "repose.lift_speed", "0.0")
    # Run exactly as a yade-batch job of that row would run.
    env = dict(os.environ, YADE_BATCH=f"{table}:3")
    res = subprocess.run(["yade", "-n", "-x", SCRIPT], capture_output=True, text=True, timeout=120,
                         env=env, cwd=str(tmp_path))
    assert res.returncode == 2, res.stdout[-2000:] + res.stderr[-2000:]
    out = res.stdout + res.stderr
    assert f"{table}:3: repose.lift_speed = 0.0 must be > 0 m/s" in out
    assert "[repose fill]" not in out and "grains, D" not in out        # no scene was built
    assert not os.path.exists(os.path.join(ROOT, "runs", "repose_bad", "bad", "meta.yaml"))


@pytest.mark.yade
def test_zero_lift_speed_on_the_command_line(tmp_path):
    need_yade()
    out = tmp_path / "run"
    res = launch("repose", "--sample", "sample1", "--profile", "smoke", "--out", str(out),
                 "--set", "repose.lift_speed=0")
    assert res.returncode == 2
    assert "repose.lift_speed = 0.0 must be > 0 m/s" in res.stdout + res.stderr
    assert not out.exists()


# ------------------------------------------------------------------ the smoke trend (3 heaps)

MU_F_LOW = 0.3
MU_RS = (0.0, 0.3, 0.9)


@pytest.fixture(scope="module")
def trio(tmp_path_factory):
    """The three smoke heaps (seed 1). The trend assertions below hold for other trajectories:
    ``python3 studies/repose_trend_study.py --seeds 2 3 4`` (2026-12-16, this code) gave angle at
    mu_r 0 13.4 / 14.3 / 14.3 deg (bound < 20), its base diameter 0.19 / 0.19 / 0.20 m (bound
    > 0.12), a(0.9) - a(0) 27.6 / 18.1 / 24.0 deg against combined 95 % half-widths 8.7 / 10.2 /
    11.1 (bound: larger), the middle heap inside the trend by >= 18.9 deg and the
    height-diameter ordering by >= 15 deg."""
    need_yade()
    root = tmp_path_factory.mktemp("repose_trio")
    out = {}
    for mu_r in MU_RS:
        run = root / f"mu_r_{mu_r}"
        res = launch("repose", "--sample", "sample1", "--profile", "smoke", "--out", str(run),
                     "--set", f"mu_r={mu_r}", "--set", f"mu_f={MU_F_LOW}", timeout=240)
        assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
        TRIO_LOGS[mu_r] = res.stdout
        out[mu_r] = (run, measure_run(run))
    return out


TRIO_LOGS = {}


@pytest.mark.yade
def test_heaps_are_at_rest_and_exported_per_contract(trio):
    for mu_r, (run, res) in trio.items():
        meta = yaml.safe_load((run / "meta.yaml").read_text())
        eq = meta["equilibrium"]
        assert eq["met"] is True
        assert eq["kinetic_energy_ratio"] < eq["kinetic_energy_ratio_max"]
        assert eq["unbalanced_force"] < eq["unbalanced_force_max"]
        assert meta["kind"] == "repose" and meta["repose"]["at_rest"] is True
        assert meta["repose"]["lift_speed"] > 0 and meta["repose"]["stiffness_model"] == "constant"
        assert meta["repose"]["mu_r"] == pytest.approx(mu_r)
        assert meta["params"]["material"]["mu_f"] == pytest.approx(MU_F_LOW)
        # The cylinder was lifted clear of the fill, and at most a few grains ran off the floor.
        assert meta["repose"]["lift_distance"] > meta["repose"]["fill_top"]
        assert meta["repose"]["lost_grains"]["mass_fraction"] < 0.1
        for name in ("spheres.txt", "contacts.csv", "wall_contacts.csv", "specimen.vtu"):
            assert (run / name).stat().st_size > 0, name
        assert not (run / "heap.png").exists()       # drawn by `scoria repose`, not by the export
        assert res["run"]["mu_r"] == pytest.approx(mu_r)
        # the grains pull the rising vessel down (wall friction), by less than their weight (more
        # would have lifted the column with it); measured 0.17-0.34 over 16 smoke heaps at x 300
        # (seeds 1-8, walls 0.7 and 0.5) and 0.25 at x 3000 (seed 1): a physical bound, not a path
        assert 0.0 < res["cylinder_drag_fraction"] < 1.0


@pytest.mark.yade
def test_mu_r_zero_low_friction_heap_spreads_low(trio):
    res = trio[0.0][1]
    assert res["angle_of_repose_deg"] < 20.0
    assert res["heap_base_diameter"] > 2.0 * 0.04 * 1.5        # well beyond the vessel's diameter


@pytest.mark.yade
def test_angle_rises_with_rolling_resistance(trio):
    a = {mu_r: trio[mu_r][1]["angle_of_repose_deg"] for mu_r in MU_RS}
    half = {mu_r: 0.5 * (trio[mu_r][1]["angle_of_repose_ci95"][1] - trio[mu_r][1]["angle_of_repose_ci95"][0])
            for mu_r in MU_RS}
    # Lowest vs highest: separated by more than the combined 95 % half-widths.
    assert a[0.9] - a[0.0] > (half[0.0] ** 2 + half[0.9] ** 2) ** 0.5, (a, half)
    # The middle value lies in the trend within its own interval (seed scatter allowed).
    assert a[0.3] + half[0.3] > a[0.0], (a, half)
    assert a[0.3] - half[0.3] < a[0.9] + half[0.9], (a, half)
    # Both methods agree on the ordering of the extremes.
    hd = {mu_r: trio[mu_r][1]["angle_of_repose_methods"]["height_diameter"] for mu_r in MU_RS}
    assert hd[0.9] > hd[0.0]


@pytest.mark.yade
def test_scoria_repose_cli_on_a_real_heap(trio, tmp_path):
    run = trio[0.9][0]
    res = subprocess.run([sys.executable, "-m", "scoria", "repose", str(run), "--out", str(tmp_path / "a")],
                         capture_output=True, text=True, cwd=ROOT)
    assert res.returncode == 0, res.stderr
    data = json.loads((tmp_path / "a" / "analysis.json").read_text())
    assert data["angle_of_repose_ci95"][0] < data["angle_of_repose_deg"] < data["angle_of_repose_ci95"][1]
    assert 0 < data["heap_height"] < data["heap_base_diameter"]


TWIST_QUENCH_LINE = "[repose] twist quench on"


@pytest.mark.yade
def test_twist_free_heap_is_quenched_and_settles(trio, tmp_path):
    """eta_twist = 0 (the twist-free contact of PFC's rolling model): nothing stops a grain
    spinning on its one contact, so the heap needs the specimen's twist quench. Without it the
    smoke heap of seed 1 at x 300 hit the hard limit (301,350 steps, Ek ratio 1.5e-4, 3 grains at
    8-24 rad/s about their floor contact's normal); with it the same heap settled at 116,550
    steps and this one (x 3000) at 36,750. The trio's heaps have a twist spring: no quench."""
    run = tmp_path / "twist_free"
    res = launch("repose", "--sample", "sample1", "--profile", "smoke", "--out", str(run),
                 "--set", "twisting_resistance.eta_twist=0", timeout=300)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    assert TWIST_QUENCH_LINE in res.stdout
    meta = yaml.safe_load((run / "meta.yaml").read_text())
    assert meta["equilibrium"]["met"] is True and meta["repose"]["at_rest"] is True
    assert meta["effects"]["twisting_resistance"]["eta_twist"] == 0.0
    assert all(TWIST_QUENCH_LINE not in log for log in TRIO_LOGS.values()) and len(TRIO_LOGS) == len(MU_RS)
