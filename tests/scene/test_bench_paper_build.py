"""The build benchmark (studies/bench_paper_build.py) reads a finished run's or a checkpoint's
per-stage record, and refuses a folder with neither in one line before printing anything."""
import doctest
import json
import os
import sys

import pytest
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "studies"))

import bench_paper_build as bench  # noqa: E402

STAGES = {"specimen deposit": {"steps": 90000, "wall_s": 7200.0},
          "specimen unload": {"steps": 54000, "wall_s": 3600.0},
          "specimen at real density": {"steps": 200000, "wall_s": 10800.0}}


def _exported(folder, stages=STAGES):
    folder.mkdir()
    perf = {"steps": 344000, "run_wall_time": 21600.0}
    if stages is not None:
        perf["stages"] = stages
    (folder / "meta.yaml").write_text(yaml.safe_dump({"n_spheres": 72595, "performance": perf}))
    return str(folder)


def test_exported_run_per_stage_table(tmp_path, capsys):
    bench.main([_exported(tmp_path / "a")])
    out = capsys.readouterr().out
    assert "exported; 72595 spheres" in out
    assert "| specimen deposit | 90,000 | 2.00 | 9.07e+05 | 33% |" in out
    assert "| total | 344,000 | 6.00 | | |" in out
    assert "6.0 x the 60-min target" in out


def test_running_build_reads_the_checkpoint(tmp_path, capsys):
    ck = tmp_path / "b" / ".checkpoint"
    ck.mkdir(parents=True)
    (ck / "state.json").write_text(json.dumps({"stage": "unload", "stages": dict(list(STAGES.items())[:2])}))
    bench.main([str(tmp_path / "b")])
    out = capsys.readouterr().out
    assert "running or killed, in stage unload" in out and "| specimen unload | 54,000 | 1.00 | - | 33% |" in out


@pytest.mark.parametrize("make, words", [
    (lambda p: str(p), "neither meta.yaml nor .checkpoint/state.json"),
    (lambda p: _exported(p / "old", stages=None), "no performance.stages"),
])
def test_a_folder_without_a_record_is_refused_before_any_output(tmp_path, capsys, make, words):
    good = _exported(tmp_path / "good")
    assert bench.main([good, make(tmp_path)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and words in err and err.count("\n") == 1


def test_docstring_examples():
    assert doctest.testmod(bench).failed == 0
