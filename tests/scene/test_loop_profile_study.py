"""The loop-profile study (studies/loop_profile_study.py) puts each library effect at the middle of
its documented range and refuses bad strengths before any simulation."""
import doctest
import json
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "studies"))
sys.path.insert(0, os.path.join(ROOT, "yade_scripts"))

import loop_profile_study as study  # noqa: E402


def _library():
    with open(study.LIBRARY) as fh:
        return json.load(fh)


def test_mid_range_strengths_come_from_the_library():
    lib = _library()
    got = study.mid_strengths(lib, ["cohesion", "twisting_resistance", "wall_friction"], {})
    for e, (param, v) in got.items():
        lo, hi = lib[e]["params"][param]["range"]
        assert param == lib[e]["diagnosis"]["strength"]
        assert v == pytest.approx((lo + hi) / 2)
    assert study.mid_strengths(lib, ["wall_friction"], {"wall_friction": 0.35})["wall_friction"][1] == 0.35


@pytest.mark.parametrize("effects, strengths, words", [
    (["friction_of_the_moon"], [], "not a library effect"),
    (["wall_friction"], ["wall_friction=2"], "outside the documented range"),
    (["cohesion"], ["cohesion"], "EFFECT=NUMBER"),
    (["cohesion"], ["cohesion=lots"], "EFFECT=NUMBER"),
])
def test_bad_strengths_are_refused_in_one_line_before_any_run(tmp_path, effects, strengths, words):
    args = ["--out", str(tmp_path / "w"), "--results", str(tmp_path / "r"), "--effects", *effects]
    for s in strengths:
        args += ["--strength", s]
    with pytest.raises(SystemExit) as exc:
        study.main(args)
    assert words in str(exc.value) and "\n" not in str(exc.value)
    assert not (tmp_path / "w").exists() and not (tmp_path / "r").exists()


@pytest.mark.parametrize("extra, words", [
    (["--specimen-set", "numerics.density_scaling=1"], "its own --out and --results"),
    (["--specimen-set", "numerics.density_scaling", "--out", "o", "--results", "r"], "KEY=VALUE"),
    (["--heaps-at", "0.5"], "density scaling is >= 1"),
])
def test_bad_study_options_are_refused_before_any_run(tmp_path, monkeypatch, capsys, extra, words):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exc:
        study.main(extra)
    assert exc.value.code == 2
    assert words in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_docstring_examples():
    assert doctest.testmod(study).failed == 0
