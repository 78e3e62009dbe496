"""scoria.pairs: two changes at once, fitted additively from one-at-a-time fingerprints, on
synthetic linear responses with a known answer (the library of tests/analysis/test_diagnose.py)."""
import json

import numpy as np

from scoria.diagnose import as_json, diagnose_arrays

from test_diagnose import LABELS, SIGMA, _data, _library, _plan_runs


def test_two_hidden_changes_are_found_together_with_their_strengths():
    rng = np.random.default_rng(21)
    found, covered, trials = 0, 0, 40
    for _ in range(trials):
        fp, _ = _library(rng)
        base, runs = _plan_runs(fp, rng)
        truth = rng.uniform(1.0, 2.0, 2)
        meas = _data(fp["cohesion"], truth[0], rng) + truth[1] * fp["walls"]
        res = diagnose_arrays(meas, SIGMA, LABELS, base, runs, neutral={c: 0.0 for c in fp})
        assert res["verdict"] != "match" or res["candidates"][0]["chi2_per_dof"] > 0   # singles still ranked
        best = res["pairs"][0]
        hit = res["pair_verdict"] == "pair" and sorted(best["candidates"]) == ["cohesion", "walls"]
        found += hit
        if hit:
            s = dict(zip(best["candidates"], best["strengths"]))
            iv = dict(zip(best["candidates"], best["interval_95"]))
            covered += all(iv[c][0] <= t <= iv[c][1] for c, t in zip(("cohesion", "walls"), truth))
            assert all(abs(s[c] - t) < 0.6 for c, t in zip(("cohesion", "walls"), truth))
    assert found >= 0.9 * trials
    assert covered >= 0.85 * found          # 95 % intervals: not much less than 95 % coverage


def test_one_hidden_change_gives_no_pair():
    rng = np.random.default_rng(22)
    verdicts = []
    for _ in range(30):
        fp, _ = _library(rng)
        base, runs = _plan_runs(fp, rng)
        res = diagnose_arrays(_data(fp["twisting"], 1.5, rng), SIGMA, LABELS, base, runs,
                              neutral={c: 0.0 for c in fp})
        verdicts.append((res["verdict"], res["pair_verdict"]))
    # a second strength that buys less than Delta chi2 = 4 is not proposed
    assert sum(v == ("match", "no_pair") for v in verdicts) >= 26


def test_no_pairs_when_the_baseline_fits_or_too_few_points():
    rng = np.random.default_rng(23)
    fp, _ = _library(rng)
    base, runs = _plan_runs(fp, rng)
    res = diagnose_arrays(rng.normal(0, SIGMA), SIGMA, LABELS, base, runs, neutral={c: 0.0 for c in fp})
    assert res["verdict"] == "nothing_missing" and res["pairs"] == [] and res["pair_verdict"] is None
    two = {c: [(s, y[:2]) for s, y in pts] for c, pts in runs.items()}
    res = diagnose_arrays(3 * fp["cohesion"][:2] + 2 * fp["walls"][:2], SIGMA[:2], LABELS[:2], base[:, :2], two,
                          neutral={c: 0.0 for c in fp})
    assert res["baseline"]["acceptable"] is False
    assert res["pairs"] == [] and res["pair_verdict"] is None     # two strengths, two points: no test


def test_a_categorical_change_pairs_with_a_strength_and_the_result_is_json():
    rng = np.random.default_rng(24)
    fp, _ = _library(rng)
    base, runs = _plan_runs(fp, rng)
    runs["switch"] = [(1.0, fp["clumps"] + rng.normal(0, 0.05, len(LABELS))) for _ in range(3)]
    meas = _data(fp["clumps"], 1.0, rng) + 1.5 * fp["cohesion"]
    res = diagnose_arrays(meas, SIGMA, LABELS, base, {k: runs[k] for k in ("cohesion", "walls", "switch")},
                          neutral={"cohesion": 0.0, "walls": 0.0, "switch": 0.0}, categorical={"switch"})
    best = res["pairs"][0]
    assert res["pair_verdict"] == "pair" and sorted(best["candidates"]) == ["cohesion", "switch"]
    assert best["strengths"][best["candidates"].index("switch")] == 1.0
    text = json.dumps(as_json(res))
    assert '"pair_verdict": "pair"' in text and json.loads(text)["pairs"][0]["dof"] == len(LABELS) - 2
