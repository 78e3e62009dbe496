"""The hidden-effect library study (studies/hidden_effect_library_study.py): CI's cheap version.

The study itself takes ~1.5 h of smoke runs on both cores (docs/model_error_loop.md); here, without
yade, what decides its table: every case is a valid model change whose truth is one of the
diagnosis candidates (or none for the outside ones), the verdict rule of the issue (right effect,
truth inside the 95 % interval, chi2/dof < 2 after the rerun; no match for an outside change), and
a bad option is refused before any folder is made.
"""
import doctest
import json
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "studies"))
sys.path.insert(0, os.path.join(ROOT, "analysis"))

import hidden_effect_library_study as study  # noqa: E402
from scoria import candidates  # noqa: E402
from scoria.diagnose import judge_rerun  # noqa: E402


def _diag(verdict, name=None, key=None, strength=None, interval=None):
    cands = [] if name is None else [{"candidate": name, "key": key, "strength": strength,
                                      "interval_95": interval, "carried_by": "repose sample1"}]
    return {"verdict": verdict, "message": verdict, "baseline": {"chi2_per_dof": 7.0}, "candidates": cands}


def _told_of_its_rerun(out, last, chi2_per_dof, strength):
    """What ``scoria diagnose ... --rerun`` writes: the last diagnosis judged by its rerun (the
    real scoria.diagnose.judge_rerun; fails as scoria compare's p < 0.01 at 8 points)."""
    from scoria.compare import p_value
    with open(last) as fh:
        d = json.load(fh)
    p = p_value(8 * chi2_per_dof, 8)
    judge_rerun(d, {"chi2_per_dof": chi2_per_dof, "p_value": p, "fails": p < 0.01, "runs": ["r"]}, strength)
    with open(out, "w") as fh:
        json.dump(d, fh)


def _drive(tmp_path, monkeypatch, case, diagnoses, reruns):
    """run_case without yade: each plain diagnosis writes the next dict of ``diagnoses`` (its top
    candidate's strength is what the rerun is made at), each compare the next chi2/dof of
    ``reruns``, each --rerun diagnosis the last one judged by that rerun (_told_of_its_rerun).
    Returns (summary row, the scoria calls, the (sets, seeds) of the runs made)."""
    calls, made, last = [], [], [None, None, None]

    def fake_scoria(cmd, *args):
        out = args[args.index("--out") + 1]
        calls.append((cmd, args))
        if cmd == "diagnose" and "--rerun" in args:
            _told_of_its_rerun(out, last[0], last[1], last[2])
        elif cmd == "diagnose":
            d = next(diagnoses)
            with open(out, "w") as fh:
                json.dump(d, fh)
            last[:] = [out, None, d["candidates"][0]["strength"]]
        elif cmd == "compare":
            os.makedirs(out, exist_ok=True)
            last[1] = next(reruns)
            with open(os.path.join(out, "compare.json"), "w") as fh:
                json.dump({"chi2_per_dof": last[1]}, fh)

    def fake_both(folder_of, sets, seeds, profile, repose_profile):
        made.append((sets, tuple(seeds)))
        return [folder_of("specimen", s) for s in seeds], [folder_of("repose", s) for s in seeds]

    monkeypatch.setattr(study, "scoria", fake_scoria)
    monkeypatch.setattr(study, "both_tests", fake_both)
    monkeypatch.setattr(study, "run_data_only", lambda *a: str(tmp_path / "meas.yaml"))
    row = study.run_case(case, str(tmp_path), ["b1"], ["p1"], "smoke", "smoke")
    return row, calls, made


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


def test_a_failed_rerun_refines_the_plan_and_diagnoses_again(tmp_path, monkeypatch):
    """The round driver without yade: round 1 matches cohesion at 14.95 kPa (plan levels 0, 5,
    15 kPa) and its rerun fails (chi2/dof 3.3), so the rerun's runs and a level splitting the
    segment the fit lies in (5 to 14.95 kPa: 9.975 kPa, plan seeds) join the plan; round 2
    matches 10.2 kPa and its rerun passes: two rounds, the case judged on the last one."""
    diagnoses = []
    for s, interval, levels in [(14950.0, [14550.0, 15330.0], [0.0, 5000.0, 15000.0]),
                                (10200.0, [9000.0, 11500.0], [0.0, 5000.0, 10000.0, 14950.0, 15000.0])]:
        d = _diag("match", "cohesion", "cohesion.strength", s, [interval[0] - 500, interval[1] + 500])
        d["candidates"][0].update(interval=interval, levels=levels)
        diagnoses.append(d)
    row, calls, made = _drive(tmp_path, monkeypatch, "cohesion", iter(diagnoses), iter([3.3, 1.1]))
    assert [x["round"] for x in row["rounds"]] == [1, 2] and row["ok"]
    assert row["rounds"][0]["added_level"] == "cohesion.strength=9975" and row["rounds"][1]["added_level"] is None
    assert made == [(["cohesion.strength=1.495e+04"], study.MODEL_SEEDS), (["cohesion.strength=9975"], (1, 2)),
                    (["cohesion.strength=1.02e+04"], study.MODEL_SEEDS)]
    diagnoses = [a for c, a in calls if c == "diagnose"]
    assert ["--rerun" in a for a in diagnoses] == [False, True, False, True]   # each match told of its rerun
    second = diagnoses[2]
    assert any("refine" in a and "cohesion-9975-repose-seed2" in a for a in second)
    assert any("fixed-cohesion-cohesion.strength=1.495e+04-specimen-s4" in a for a in second)


def test_a_refit_at_the_same_strength_does_not_count_its_runs_twice(tmp_path, monkeypatch):
    """Rounds 1 and 2 both match 14.95 kPa and fail their reruns: the rerun's folders are the
    same, and they enter the third diagnosis once."""
    fit = (14950.0, [14550.0, 15330.0], [0.0, 5000.0, 15000.0])
    seen = []

    last = [None]

    def fake_scoria(cmd, *args):
        out = args[args.index("--out") + 1]
        if cmd == "diagnose" and "--rerun" in args:
            _told_of_its_rerun(out, last[0], 3.0, fit[0])
        elif cmd == "diagnose":
            last[0] = out
            seen.append(args[args.index("--runs") + 1:args.index("--out")])
            d = _diag("match", "cohesion", "cohesion.strength", fit[0], fit[1])
            d["candidates"][0].update(interval=fit[1], levels=fit[2])
            with open(out, "w") as fh:
                json.dump(d, fh)
        elif cmd == "compare":
            os.makedirs(out, exist_ok=True)
            with open(os.path.join(out, "compare.json"), "w") as fh:
                json.dump({"chi2_per_dof": 3.0}, fh)

    monkeypatch.setattr(study, "scoria", fake_scoria)
    monkeypatch.setattr(study, "both_tests", lambda f, sets, seeds, p, rp: ([f("specimen", s) for s in seeds],
                                                                           [f("repose", s) for s in seeds]))
    monkeypatch.setattr(study, "run_data_only", lambda *a: str(tmp_path / "meas.yaml"))
    row = study.run_case("cohesion", str(tmp_path), ["b1"], ["p1"], "smoke", "smoke")
    assert len(row["rounds"]) >= 3 and not row["ok"]
    for runs in seen:
        assert len(runs) == len(set(runs))


def test_a_borderline_not_in_library_is_rerun_and_its_runs_join_the_plan(tmp_path, monkeypatch):
    """The clumps case's path: round 1 is not_in_library with its best candidate borderline
    (clumps 0.838 inside the plan, p 0.002: `rerun_advised`); the rerun there passes, so the
    diagnosis says refine without a level and round 2 runs with the rerun's runs in the plan (no
    new plan-seed level: the rerun's runs are it); round 2 matches 0.85 and its rerun passes."""
    diagnoses = []
    for verdict, s, p in [("not_in_library", 0.838, 0.002), ("match", 0.85, 0.2)]:
        d = _diag(verdict, "clumps", "clumps.sphericity", s, [s - 0.02, s + 0.02])
        d["candidates"][0].update(interval=[s - 0.01, s + 0.01], levels=[0.81, 0.9, 1.0], p_value=p)
        if verdict == "not_in_library":
            d["rerun_advised"] = {"candidate": "clumps", "strength": s}
        diagnoses.append(d)
    row, calls, made = _drive(tmp_path, monkeypatch, "clumps", iter(diagnoses), iter([1.3, 1.1]))
    assert [x["verdict"] for x in row["rounds"]] == ["not_in_library", "match"]
    assert [x["verdict_after_rerun"] for x in row["rounds"]] == ["refine", "match"]
    assert row["ok"] and row["rounds"][0]["added_level"] is None
    assert made == [(["clumps.sphericity=0.838"], study.MODEL_SEEDS), (["clumps.sphericity=0.85"], study.MODEL_SEEDS)]
    second = [a for c, a in calls if c == "diagnose" and "--rerun" not in a][1]
    assert any("fixed-clumps-clumps.sphericity=0.838-repose-s4" in a for a in second)


def test_a_match_with_an_untested_shape_gets_the_level_that_tests_it(tmp_path, monkeypatch):
    """The 4-data-seed clumps path: round 1 matches 0.836 on a 3-level plan with a curved response
    (`shape_level` 0.868) and its rerun passes (chi2/dof 1.5, p 0.15), so the study adds the level
    0.868 at the plan seeds and diagnoses again with the rerun's runs; round 2 (5 levels, no
    shape_level) matches 0.845 and its rerun passes: done."""
    diagnoses = []
    for s, shape in [(0.836, 0.868), (0.845, None)]:
        d = _diag("match", "clumps", "clumps.sphericity", s, [s - 0.02, s + 0.03])
        d["candidates"][0].update(interval=[s - 0.01, s + 0.01], levels=[0.81, 0.9, 1.0], p_value=0.2)
        if shape is not None:
            d["shape_level"] = shape
        diagnoses.append(d)
    row, calls, made = _drive(tmp_path, monkeypatch, "clumps", iter(diagnoses), iter([1.5, 1.1]))
    assert [x["verdict_after_rerun"] for x in row["rounds"]] == ["match", "match"]
    assert row["rounds"][0]["added_level"] == "clumps.sphericity=0.868" and row["rounds"][1]["added_level"] is None
    plan_seeds = tuple(int(s) for s in study.PLAN_SEEDS.split(","))
    assert made == [(["clumps.sphericity=0.836"], study.MODEL_SEEDS), (["clumps.sphericity=0.868"], plan_seeds),
                    (["clumps.sphericity=0.845"], study.MODEL_SEEDS)]
    second = [a for c, a in calls if c == "diagnose" and "--rerun" not in a][1]
    assert any("fixed-clumps-clumps.sphericity=0.836-repose-s4" in a for a in second)
    assert row["ok"]
