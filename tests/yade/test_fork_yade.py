"""Forks at the start of the final stage (``launch.py specimen --fork RUN``, scene/checkpoint.py).

A checkpointed smoke specimen keeps RUN/.stage_final/ after its export. A fork with another final
damping shares its deposit and unloading exactly (same deposit steps, same deposit residuals),
records what it changed in meta.yaml ``forked_from``, and applies the change (the final stage's
description). Refused before any work, one line, exit 2, nothing written: a fork changing a
deposit key, a fork of a run without the copy, a fork into its own source folder.
"""
import json
import os
import subprocess
import sys

import pytest

from conftest import ROOT, launch, need_yade, read_meta

pytestmark = [pytest.mark.yade]

SMOKE = ["--sample", "sample1", "--profile", "smoke", "--set", "run.checkpoint_interval_s=60",
         "--set", "specimen.box_side=0.05", "--set", "specimen.target_height=0.05"]


@pytest.fixture(scope="module")
def source(tmp_path_factory):
    need_yade()
    out = str(tmp_path_factory.mktemp("fork") / "source")
    res = launch("specimen", *SMOKE, "--out", out)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    return out


def test_source_keeps_its_final_stage_copy(source):
    stage = os.path.join(source, ".stage_final")
    for name in ("params.yaml", "scene.yade.gz", "state.json"):
        assert os.path.isfile(os.path.join(stage, name)), name
    assert not os.path.exists(os.path.join(source, ".checkpoint")), "the export removed the checkpoint"


def test_fork_shares_the_deposit_and_applies_the_change(source, tmp_path):
    out = str(tmp_path / "fork_damping")
    res = launch("specimen", *SMOKE, "--set", "numerics.final_damping=0.5", "--fork", source, "--out", out)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    assert "fork of" in res.stderr and "numerics.final_damping 0.7 -> 0.5" in res.stderr
    src, fork = read_meta(source), read_meta(out)
    assert fork["forked_from"]["run"] == os.path.abspath(source)
    assert fork["forked_from"]["changes"] == {"numerics.final_damping": [0.7, 0.5]}
    ts_src, ts_fork = src["time_saving"], fork["time_saving"]
    assert ts_fork["deposit_steps"] == ts_src["deposit_steps"]
    assert fork["deposit_equilibrium"] == src["deposit_equilibrium"]
    assert "local damping 0.5" in ts_fork["final_stage"] and "local damping 0.7" in ts_src["final_stage"]
    assert fork["equilibrium"]["met"] is True
    assert ts_fork["final_stage_started_at_step"] == ts_src["final_stage_started_at_step"] > 0
    # the same command again: exported with these params, nothing to do
    again = launch("specimen", *SMOKE, "--set", "numerics.final_damping=0.5", "--fork", source, "--out", out)
    assert again.returncode == 0 and "already exported with these params" in again.stdout
    # the study pairs the fork with its source's plain end, archives both, and reads the archive
    # (meta.yaml and analysis.json, no packing) to the same numbers
    study = [sys.executable, os.path.join(ROOT, "studies", "final_stage_study.py"), "--points", "2e5"]
    arch = tmp_path / "archive"
    res = subprocess.run(study + ["--device", source, "--forks", out, "--out", str(tmp_path / "s1"),
                                  "--archive", str(arch)], capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    summary = json.loads((tmp_path / "s1" / "summary.json").read_text())
    first = summary["forks"][out]
    lever = summary["paired_by_lever"]["numerics.final_damping=0.5"]
    assert lever["final_stage_steps_ratio"]["n"] == 1 and "beyond_null" not in lever["porosity"]
    assert first["changes"] == {"numerics.final_damping": [0.7, 0.5]}
    assert first["final_stage_steps"] == fork["steps"] - ts_fork["final_stage_started_at_step"]
    assert first["final_stage_steps_ratio"] > 0
    assert not (arch / "source" / "spheres.txt").exists() and (arch / "source" / "analysis" / "analysis.json").exists()
    res = subprocess.run(study + ["--device", str(arch / "source"), "--forks", str(arch / "fork_damping"),
                                  "--out", str(tmp_path / "s2")], capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    second = json.loads((tmp_path / "s2" / "summary.json").read_text())["forks"][str(arch / "fork_damping")]
    assert second["paired"] == first["paired"]


@pytest.mark.parametrize("extra, says", [
    (["--set", "mu_f=0.5"], "material.mu_f differs from the source run's (0.7 -> 0.5)"),
    (["--seed", "2"], "seed differs from the source run's (1 -> 2)"),
])
def test_fork_changing_what_acts_before_the_final_stage_is_refused(source, tmp_path, extra, says):
    out = tmp_path / "refused"
    res = launch("specimen", *SMOKE, *extra, "--fork", source, "--out", str(out))
    assert res.returncode == 2, res.stdout[-2000:] + res.stderr[-2000:]
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and says in lines[0], res.stderr
    assert not out.exists()


def test_fork_without_a_final_stage_copy_or_into_itself_is_refused(source, tmp_path):
    bare = tmp_path / "bare"
    bare.mkdir()
    res = launch("specimen", *SMOKE, "--fork", str(bare), "--out", str(tmp_path / "f"))
    assert res.returncode == 2 and "no final-stage copy (.stage_final/)" in res.stderr, res.stderr
    assert not (tmp_path / "f").exists()
    res = launch("specimen", *SMOKE, "--fork", source, "--out", source)
    assert res.returncode == 2 and "the same folder as --out" in res.stderr, res.stderr
