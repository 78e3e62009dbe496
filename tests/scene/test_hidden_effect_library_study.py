"""The hidden-effect library study (studies/hidden_effect_library_study.py): CI's cheap version.

The study itself takes ~1.5 h of smoke runs on both cores (docs/model_error_loop.md); here, without
yade, what decides its table: every case is a valid model change whose truth is one of the
diagnosis candidates (or none for the outside ones), the verdict rule of the issue (right effect,
truth inside the 95 % interval, chi2/dof < 2 after the rerun; no match for an outside change), and
a bad option is refused before any folder is made.
"""
import doctest
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "studies"))
sys.path.insert(0, os.path.join(ROOT, "analysis"))

import hidden_effect_library_study as study  # noqa: E402
from scoria import candidates  # noqa: E402


def _diag(verdict, name=None, key=None, strength=None, interval=None):
    cands = [] if name is None else [{"candidate": name, "key": key, "strength": strength,
                                      "interval_95": interval, "carried_by": "repose sample1"}]
    return {"verdict": verdict, "baseline": {"chi2_per_dof": 7.0}, "candidates": cands}


def test_docstring_examples():
    assert doctest.testmod(study).failed == 0


def test_every_library_case_is_one_of_the_candidates_and_a_valid_change():
    names = {c.name: c.key for text in study.CANDIDATES for c in candidates.parse_candidate(text)}
    lib = [c for c, (_, truth) in study.CASES.items() if truth is not None]
    assert len(lib) >= 5 and len(study.CASES) - len(lib) == 2  # the issue: whole library + two outside
    for case, (hidden, truth) in study.CASES.items():
        key, value = hidden.split("=", 1)
        float(value)
        if truth is not None:
            assert names[truth] == key, case  # the data change the parameter the candidate fits


@pytest.mark.parametrize("case, diag, fixed, ok", [
    ("cohesion", _diag("match", "cohesion", "cohesion.strength", 9e3, [6e3, 14e3]), 1.2, True),
    ("cohesion", _diag("match", "cohesion", "cohesion.strength", 9e3, [6e3, 14e3]), 3.0, False),
    ("cohesion", _diag("match", "cohesion", "cohesion.strength", 2e4, [1.5e4, 3e4]), 1.2, False),
    ("cohesion", _diag("match", "clumps", "clumps.sphericity", 0.9, [0.85, 0.95]), 1.2, False),
    ("cohesion", _diag("cannot_tell_apart", "cohesion", "cohesion.strength", 9e3, [6e3, 14e3]), None, False),
    ("wall_friction", _diag("nothing_missing"), None, False),
    ("outside_mu_f_halved", _diag("not_in_library", "cohesion", "cohesion.strength", 2e4, [1e4, 3e4]), None, True),
    ("outside_gsd_cut", _diag("nothing_missing"), None, True),
    ("outside_gsd_cut", _diag("match", "cohesion", "cohesion.strength", 2e4, [1e4, 3e4]), 1.0, False),
])
def test_the_verdict_rule_of_the_issue(case, diag, fixed, ok):
    row = study.judge(case, diag, fixed)
    assert row["ok"] is ok
    assert row["verdict"] == diag["verdict"]


def test_a_bad_case_is_refused_before_any_folder(tmp_path, capsys):
    out = tmp_path / "w"
    with pytest.raises(SystemExit) as exc:
        study.main(["--cases", "gravity_off", "--out", str(out)])
    assert exc.value.code == 2
    assert "gravity_off" in capsys.readouterr().err.strip().splitlines()[-1]
    assert not out.exists()
