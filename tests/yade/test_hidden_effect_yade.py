"""The hidden-effect test: the user's model-error loop on synthetic data made by the suite's own
YADE scripts (smoke profile: 6 cm cube, ~290 spheres, sample 1), with an effect the baseline lacks.

Baseline = the simplest model a user starts from: the bare linear contact with sliding friction
(``--no-effect rolling_resistance``), 4 seeds (the seed scatter must rest on >= 3 dof). Hidden
effect = rolling resistance mu_r = HIDDEN_MU_R (the paper's angularity proxy): measured on this
profile it lowers N_c (all spheres) by ~0.9 and raises the cmc porosity by ~0.035, far above the
seed scatter (docs/model_error_loop.md). Observables: cmc porosity, cmc and all-sphere
coordination numbers. Synthetic measurements = four runs with the hidden effect (seeds 11, 12,
15, 16, not the model's) + noise (params/measurements/smoke_noise.yaml) via ``scoria measurements
from-runs``. Candidates: rolling resistance (mu_r 0.25, 0.8) and cohesion (5, 15 kPa), one plan
seed (wall friction, twisting resistance and clumps are left out: each costs two more runs, and
the last two settle too slowly for CI). The loop: compare (must fail), diagnose --plan (its
yade-batch table's rows run through launch.py, two at a time = both cores), diagnose collect (must
rank rolling resistance first and recover mu_r within its stated uncertainty), rerun with the
fitted mu_r (4 seeds), compare (chi2/dof < 2). Controls: data made by the baseline itself (seeds
13, 14; diagnose: nothing missing) and data made with an effect that is not among the candidates:
cohesion (15 kPa, seeds 13, 14) diagnosed with rolling resistance as the only candidate (diagnose:
no confident match).

Robust to other trajectories (issue 19): another CPU follows another trajectory, which another
seed set stands in for. With two hidden-data seeds (until 2026-12-25) the data's sigma was a 1-dof
sd, and compare's Student's t on 1 dof left the baseline's misfit at chi2/dof 6.3-21.9 over three
seed sets (2026-12-24) but at 3.74 (p 0.011: passing) on the CPU of 2026-12-25's CI check, which
failed. With four: ``python3 studies/model_error_loop_study.py --profile smoke --out
runs/studies/loop_d4 --seed-offsets 0,100,200`` (every seed + 0, 100, 200; that machine, code
5069569 plus the four seeds) gave, for the quantities asserted below: baseline chi2/dof 9.77 /
12.3 / 13.7, p 2e-6 / 5e-8 / 6e-9 (bound: fails and > 3); hidden data: verdict match, rolling
resistance first, mu_r 0.71 / 0.35 / 0.84 with 95 % intervals [0.20, 1.0] / [0.20, 1.0] / [0.26,
1.0] (all hold the truth 0.5); after adding the fitted effect chi2/dof 0.16 / 0.60 / 0.30 (bound <
2); null control nothing_missing x 3; outside control nothing_missing x 3, its baseline at p 0.11
/ 0.054 / 0.024 (bound: not a match).

Cost: 20 smoke simulations (4 baseline + 4 hidden data + 2 + 2 controls + 4 plan + 4 rerun), 8 of
them for the diagnosis, run two at a time by studies/model_error_loop_study.py: 272-323 s per seed
set on that machine, nothing else running (docs/model_error_loop.md).
"""
import os
import shutil
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "studies"))
pytestmark = [pytest.mark.yade, pytest.mark.slow]

HIDDEN_MU_R = 0.5                # the study's default hidden effect rolling_resistance.mu_r=0.5


@pytest.fixture(scope="module")
def loop(tmp_path_factory):
    if shutil.which("yade") is None:
        pytest.skip("yade is not on PATH")
    import model_error_loop_study as study
    assert study.DEFAULTS["hidden"] == f"rolling_resistance.mu_r={HIDDEN_MU_R:g}"
    res = study.run_loop(str(tmp_path_factory.mktemp("hidden_effect")), "smoke")
    s = res["summary"]
    print(f"\nhidden-effect loop (smoke): {s['n_simulations']} simulations, {s['wall_time_s']} s")
    for key, text in s["text"].items():
        print(f"==== {key}\n{text}")
    res["w"] = s["work"]
    return res


def test_compare_reports_the_failure(loop):
    c = loop["first"]
    assert c["fails"] and c["chi2_per_dof"] > 3, c
    assert c["effects"] == {}, c["effects"]          # the baseline is the bare linear contact
    assert "FAILS" in loop["summary"]["text"]["compare_baseline"]


def test_diagnose_ranks_the_hidden_effect_first(loop):
    d, text = loop["diag"]["hidden"], loop["summary"]["text"]["diagnose_hidden"]
    assert d["verdict"] == "match", text
    assert {c["candidate"] for c in d["candidates"]} == {"rolling_resistance", "cohesion"}, text
    top = d["candidates"][0]
    assert top["candidate"] == "rolling_resistance", text
    assert top["strength"] > 0, top
    assert d["n_simulations"] == 4 + 2 * 2 * 1    # baseline seeds + 2 candidates x 2 strengths x 1 seed


def test_diagnose_recovers_the_hidden_strength_within_its_stated_uncertainty(loop):
    top = loop["diag"]["hidden"]["candidates"][0]
    # The response saturates above mu_r ~ 0.25, so the data cannot tell 0.5 from 0.8: the honest
    # answer is a wide interval. The 95 % interval (Delta chi2 = 4 envelope) must hold the truth;
    # a 1 sigma interval misses it a third of the time by definition, so one realisation of the
    # data cannot test it (tests/analysis/test_diagnose.py checks its coverage over many). Until
    # 2026-12-13 the quadratic response overshot between the plan's strengths and stated
    # [0.71, 0.88] for the truth 0.5.
    lo, hi = top["interval_95"]
    assert lo <= HIDDEN_MU_R <= hi, top


def test_adding_the_fitted_effect_brings_chi2_per_dof_below_2(loop):
    assert "second" in loop, f"the loop stopped: {loop['summary'].get('stopped')}"
    second = loop["second"]
    assert second["chi2_per_dof"] < 2 and not second["fails"], second
    assert second["effects"]["rolling_resistance"]["mu_r"] > 0
    from scoria.history import load_history
    recs = load_history(loop["hist"])
    assert len(recs) == 2 and recs[1]["chi2_per_dof"] < recs[0]["chi2_per_dof"]
    assert os.path.getsize(os.path.join(loop["w"], "history.png")) > 5000


def test_control_data_from_the_baseline_finds_nothing_missing(loop):
    d, text = loop["diag"]["null"], loop["summary"]["text"]["diagnose_null"]
    assert d["verdict"] == "nothing_missing", text


def test_control_effect_outside_the_library_no_confident_match(loop):
    d, text = loop["diag"]["outside"], loop["summary"]["text"]["diagnose_outside"]
    # no confident match: cohesion raises N_c on the bare contact, rolling resistance lowers it
    assert [c["candidate"] for c in d["candidates"]] == ["rolling_resistance"], text
    assert d["verdict"] != "match", text
