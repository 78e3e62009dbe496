"""The launcher refuses bad input before any yade process starts (no yade needed for these)."""
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LAUNCH = os.path.join(ROOT, "yade_scripts", "launch.py")


def _launch(*args, env=None):
    # a yade that must never be called: the refusal has to come first
    return subprocess.run([sys.executable, LAUNCH, *args], capture_output=True, text=True,
                          env=dict(os.environ, **(env or {})), timeout=60)


def test_repose_table_with_zero_lift_speed_is_refused_naming_the_row(tmp_path):
    table = tmp_path / "repose_bad.table"
    table.write_text("# script: repose\n"
                     "description sample profile mu_r repose.lift_speed\n"
                     "ok 'sample1' 'smoke' 0.3 0.1\n"
                     "stopped 'sample1' 'smoke' 0.3 0.0\n")
    res = _launch("batch", str(table), "--yade-batch", "/nonexistent/yade-batch",
                  env={"SCORIA_RUNS": str(tmp_path / "runs")})
    assert res.returncode == 2, res.stderr
    assert f"{table}:4" in res.stderr and "lift_speed" in res.stderr
    assert not (tmp_path / "runs").exists() or not any((tmp_path / "runs").rglob("*"))


def test_single_repose_run_with_zero_lift_speed_is_refused_and_writes_nothing(tmp_path):
    out = tmp_path / "heap"
    res = _launch("repose", "--profile", "smoke", "--out", str(out), "--set", "repose.lift_speed=0",
                  "--yade", "/nonexistent/yade")
    assert res.returncode == 2
    assert "lift_speed" in res.stderr and len(res.stderr.strip().splitlines()) == 1
    assert not out.exists()


def test_repose_defaults_to_sample1_but_specimen_needs_a_sample(tmp_path):
    # repose: the sample defaults to sample 1 (the calibration sample); the run then fails only
    # because the fake yade is missing, after validation passed
    res = _launch("repose", "--profile", "smoke", "--out", str(tmp_path / "r"), "--yade", "/nonexistent/yade")
    assert res.returncode == 2 and "not found on PATH" in res.stderr
    res = _launch("specimen", "--profile", "smoke", "--out", str(tmp_path / "s"))
    assert res.returncode == 2 and "--sample" in res.stderr
