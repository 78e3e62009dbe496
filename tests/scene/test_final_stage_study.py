"""studies/final_stage_study.py on archived runs (meta.yaml + analysis.json, no packing): a model
change (device runs without snapshots) is paired with the reference run of the same seed, and its
tolerance verdicts and step ratios per stage follow the numbers it was given."""
import json
import os
import shutil
import subprocess
import sys

import pytest
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ARCHIVE = os.path.join(ROOT, "results", "final_stage_quick")


def _copy(src, dst, shift=None, steps_factor=1.0, wall_factor=1.0):
    """An archived run, its analysis shifted (porosity by +shift[0], N_c cmc by x shift[1]) and its
    stages' steps and wall time scaled, as a model change that did exactly that would leave it."""
    os.makedirs(os.path.join(dst, "analysis"))
    meta = yaml.safe_load(open(os.path.join(src, "meta.yaml")))
    for st in meta["performance"]["stages"].values():
        st["steps"] = int(round(st["steps"] * steps_factor))
        st["wall_s"] = st["wall_s"] * wall_factor
    meta["steps"] = sum(st["steps"] for st in meta["performance"]["stages"].values())
    yaml.safe_dump(meta, open(os.path.join(dst, "meta.yaml"), "w"))
    a = json.load(open(os.path.join(src, "analysis", "analysis.json")))
    if shift:
        a["porosity"] += shift[0]
        a["coordination_number"] *= shift[1]
    json.dump(a, open(os.path.join(dst, "analysis", "analysis.json"), "w"))
    return dst


@pytest.mark.skipif(not os.path.isdir(os.path.join(ARCHIVE, "sample1_seed1")), reason="no archived runs")
def test_model_change_is_paired_by_seed_and_judged_on_the_stated_tolerance(tmp_path):
    seeds = (1, 2, 3)
    ref = [_copy(os.path.join(ARCHIVE, f"sample1_seed{s}"), str(tmp_path / f"ref{s}")) for s in seeds]
    dev = [_copy(os.path.join(ARCHIVE, f"sample1_seed{s}"), str(tmp_path / f"dev{s}"), (0.001, 1.02), 0.5, 0.25)
           for s in seeds]
    res = subprocess.run([sys.executable, os.path.join(ROOT, "studies", "final_stage_study.py"),
                          "--device", *dev, "--reference", *ref, "--out", str(tmp_path / "out")],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout + res.stderr
    mc = json.load(open(tmp_path / "out" / "summary.json"))["model_change"]
    assert set(mc["pairs"]) == set(dev)
    for d, s in zip(dev, seeds):
        p = mc["pairs"][d]
        assert p["reference"] == str(tmp_path / f"ref{s}")
        assert p["paired"]["porosity"] == pytest.approx(0.001, abs=1e-12)
        assert p["steps_ratio"] == pytest.approx(0.5, rel=1e-3)
        assert set(p["stage_steps_ratio"]) == {"specimen deposit", "specimen unload", "specimen at real density"}
        assert all(r == pytest.approx(0.25) for r in p["stage_wall_ratio"].values()) and p["stage_wall_ratio"]
    g = mc["groups"]
    assert g["porosity"]["within_tolerance"] and not g["coordination_number"]["within_tolerance"]
    assert mc["paired"]["coordination_number"]["within_tolerance"] is False    # +2 % > 1 %
    assert mc["paired"]["porosity"]["within_tolerance"] is True                 # 0.001 <= 0.002
    assert "model change (device runs' plain ends; 3 seeds)" in res.stdout
    shutil.rmtree(tmp_path / "out")


def _snapshot_run(src, dst):
    """An archived run with one exported-looking F = 3 snapshot inside (meta.yaml, spheres.txt)."""
    _copy(src, dst)
    snap = os.path.join(dst, "early_stop_f3")
    _copy(src, snap)
    open(os.path.join(snap, "spheres.txt"), "w").close()
    return dst


@pytest.mark.skipif(not os.path.isdir(os.path.join(ARCHIVE, "sample1_seed1")), reason="no archived runs")
def test_archive_names_snapshots_by_their_parent_and_refuses_a_shared_destination(tmp_path):
    sys.path.insert(0, os.path.join(ROOT, "studies"))
    import final_stage_study as fs
    runs = [_snapshot_run(os.path.join(ARCHIVE, f"sample1_seed{s}"), str(tmp_path / "refs" / f"seed{s}"))
            for s in (1, 2)]
    plan = dict((os.path.relpath(d, tmp_path), f) for f, d in fs.archive_plan(runs, [], str(tmp_path / "arch")))
    assert set(plan) == {"arch/seed1", "arch/seed1/early_stop_f3", "arch/seed2", "arch/seed2/early_stop_f3"}
    # a snapshot given as a run: parent_early_stop_f3, not early_stop_f3 for every parent
    snaps = [os.path.join(r, "early_stop_f3") for r in runs]
    assert [os.path.basename(d) for _, d in fs.archive_plan(snaps, [], "A")] == \
        ["seed1_early_stop_f3", "seed2_early_stop_f3"]
    other = _copy(os.path.join(ARCHIVE, "sample1_seed1"), str(tmp_path / "other" / "seed1"))
    with pytest.raises(ValueError, match="would both be archived"):
        fs.archive_plan([runs[0], other], [], "A")
    arch = tmp_path / "arch2"
    res = subprocess.run([sys.executable, os.path.join(ROOT, "studies", "final_stage_study.py"),
                          "--device", runs[0], "--reference", other, "--out", str(tmp_path / "out"),
                          "--archive", str(arch)], capture_output=True, text=True, timeout=300)
    assert res.returncode == 2 and res.stderr.count("\n") == 1 and "would both be archived" in res.stderr
    assert not arch.exists() and not (tmp_path / "out").exists()     # refused before any work
