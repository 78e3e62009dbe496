"""scoria diagnose on synthetic fingerprints (linear response + seed noise) with a known answer."""

import numpy as np
import pytest

from scoria.diagnose import diagnose_arrays, parse_candidate
from scoria.measurements import save_measurements

from model_error_fixtures import make_run, plan_rows_resolved, run_scoria

J = 6                         # measured points
SEED_SD = 0.05                # one run's seed-to-seed scatter of every observable
SIGMA = np.full(J, 0.1)       # measurement sigma
LABELS = [f"obs{j}" for j in range(J)]


def _library(rng):
    """Four candidate fingerprints (response per unit strength), roughly orthogonal, plus an outsider."""
    q, _ = np.linalg.qr(rng.normal(size=(J, 5)))
    fp = {name: 1.5 * q[:, k] for k, name in enumerate(["cohesion", "twisting", "walls", "clumps"])}
    return fp, 1.5 * q[:, 4]


def _plan_runs(fp, rng, strengths=(1.0, 2.0), seeds=3):
    base = rng.normal(0, SEED_SD, (seeds, J))
    runs = {c: [(s, s * r + rng.normal(0, SEED_SD, J)) for s in strengths for _ in range(seeds)]
            for c, r in fp.items()}
    return base, runs


def _data(response, strength, rng):
    return strength * response + rng.normal(0, SIGMA)


def test_hidden_effect_ranked_first_and_strength_recovered():
    rng = np.random.default_rng(11)
    hits, covered, trials = 0, 0, 60
    for _ in range(trials):
        fp, _ = _library(rng)
        base, runs = _plan_runs(fp, rng)
        truth = rng.uniform(0.8, 2.2)
        res = diagnose_arrays(_data(fp["twisting"], truth, rng), SIGMA, LABELS, base, runs,
                              neutral={c: 0.0 for c in fp})
        top = res["candidates"][0]
        hits += res["verdict"] == "match" and top["candidate"] == "twisting"
        covered += abs(top["strength"] - truth) <= top["strength_sigma"]
    assert hits >= 0.9 * trials
    # the stated 1-sigma interval covers the truth about 68 % of the time (not 100 %: not inflated)
    assert 0.5 <= covered / trials <= 0.9


def test_baseline_itself_nothing_missing():
    rng = np.random.default_rng(12)
    verdicts = []
    for _ in range(40):
        fp, _ = _library(rng)
        base, runs = _plan_runs(fp, rng)
        res = diagnose_arrays(rng.normal(0, SIGMA), SIGMA, LABELS, base, runs, neutral={})
        verdicts.append(res["verdict"])
    assert verdicts.count("nothing_missing") >= 36


def test_effect_outside_the_library_no_confident_match():
    rng = np.random.default_rng(13)
    verdicts = []
    for _ in range(40):
        fp, outsider = _library(rng)
        base, runs = _plan_runs(fp, rng)
        res = diagnose_arrays(_data(outsider, 2.0, rng), SIGMA, LABELS, base, runs, neutral={})
        verdicts.append(res["verdict"])
        assert "not in the library" in res["message"] or res["verdict"] != "not_in_library"
    assert verdicts.count("not_in_library") >= 36 and "match" not in verdicts


def test_collinear_candidates_cannot_be_told_apart_and_the_separating_measurement_is_named():
    rng = np.random.default_rng(14)
    fp, _ = _library(rng)
    fp = {"cohesion": fp["cohesion"], "clumps": 0.8 * fp["cohesion"] + 0.02 * fp["walls"]}
    base, runs = _plan_runs(fp, rng)
    # an observable nobody measured on which the two differ strongly: clumps move it, cohesion not
    xlab = ["unmeasured_a", "unmeasured_b"]
    xbase = rng.normal(0, SEED_SD, (3, 2))
    xruns = {"cohesion": [(s, np.array([0.0, 0.0]) + rng.normal(0, SEED_SD, 2)) for s in (1.0, 2.0) for _ in range(3)],
             "clumps": [(s, np.array([0.0, 1.0 * s]) + rng.normal(0, SEED_SD, 2)) for s in (1.0, 2.0) for _ in range(3)]}
    res = diagnose_arrays(_data(fp["cohesion"], 1.5, rng), SIGMA, LABELS, base, runs, neutral={},
                          extra=(xlab, xbase, xruns))
    assert res["verdict"] == "cannot_tell_apart"
    assert {c["candidate"] for c in res["candidates"][:2]} == {"cohesion", "clumps"}
    assert res["cosine"] > 0.9
    assert res["separating"]["observable"].startswith("unmeasured_b")
    assert "unmeasured_b" in res["message"]
    # clumps needs 1/0.8 times the strength of cohesion for the same fingerprint
    s = {c["candidate"]: c["strength"] for c in res["candidates"]}
    assert s["clumps"] == pytest.approx(s["cohesion"] / 0.8, rel=0.15)


def test_quadratic_response_with_three_strengths():
    rng = np.random.default_rng(15)
    fp, _ = _library(rng)
    curve = {"cohesion": lambda s: 0.8 * s * fp["cohesion"] + 0.3 * s ** 2 * fp["walls"]}
    base = rng.normal(0, SEED_SD, (3, J))
    runs = {"cohesion": [(s, curve["cohesion"](s) + rng.normal(0, SEED_SD, J)) for s in (1.0, 2.0, 3.0)
                         for _ in range(3)]}
    res = diagnose_arrays(curve["cohesion"](2.5) + rng.normal(0, SIGMA), SIGMA, LABELS, base, runs, neutral={})
    top = res["candidates"][0]
    assert res["verdict"] == "match" and top["model"].degree == 2
    assert abs(top["strength"] - 2.5) < 3 * top["strength_sigma"] + 0.05


def test_parse_candidate_errors():
    assert parse_candidate("cohesion")[0].levels == [5000.0, 15000.0]
    from scoria.errors import ScoriaInputError
    with pytest.raises(ScoriaInputError, match="at least two"):
        parse_candidate("cohesion.strength=300")
    with pytest.raises(ScoriaInputError, match="not in the library"):
        parse_candidate("magnetism")


def _meas(tmp_path, n1, c1, sigma_n=0.005, sigma_c=0.05):
    path = str(tmp_path / "meas.yaml")
    base = {"test": "specimen", "sample": "sample1", "units": "1", "kind": "synthetic", "source": "t"}
    save_measurements(path, [{**base, "name": "porosity", "value": n1, "sigma": sigma_n},
                             {**base, "name": "coordination_number", "value": c1, "sigma": sigma_c}])
    return path


def _noisy_runs(tmp_path, rng):
    """run(name, effects, porosity, N_c, seed): a run folder with the seed noise of a small specimen."""
    def run(name, fx, n, c, seed):
        return make_run(tmp_path / "runs", name, values={"porosity": n + rng.normal(0, 0.002),
                        "coordination_number": c + rng.normal(0, 0.02)}, effects=fx, seed=seed)
    return run


def _cohesion_plan(tmp_path, seed):
    """(run, baseline effects, 2 baseline runs, plan runs of cohesion at 0.5 and 1 kPa, 2 seeds):
    a world where cohesion raises the porosity by 0.03 and lowers N_c by 0.4 per kPa."""
    rng = np.random.default_rng(seed)
    base_fx = {"rolling_resistance": {"mu_r": 0.6}}
    run = _noisy_runs(tmp_path, rng)
    baseline = [run(f"b{s}", base_fx, 0.40, 4.0, s) for s in (1, 2)]
    plan = [run(f"coh{k:g}-{s}", {**base_fx, "cohesion": {"strength": k}}, 0.40 + 0.03 * k / 1000,
                4.0 - 0.4 * k / 1000, s) for s in (1, 2) for k in (500.0, 1000.0)]
    return run, base_fx, baseline, plan


def test_plan_and_collect_from_run_folders(tmp_path):
    """The CLI on run folders: plan table rows, then collect runs whose effects differ by one."""
    rng = np.random.default_rng(3)
    base_fx = {"rolling_resistance": {"mu_r": 0.6}}

    run = _noisy_runs(tmp_path, rng)
    baseline = [run(f"b{s}", base_fx, 0.40, 4.0, s) for s in (1, 2)]
    plan = []
    for s in (1, 2):
        for k in (500.0, 1000.0):      # cohesion loosens the packing: porosity up, contacts down
            plan.append(run(f"coh{k:g}-{s}", {**base_fx, "cohesion": {"strength": k}},
                            0.40 + 0.03 * k / 1000, 4.0 - 0.4 * k / 1000, s))
        for w in (0.35, 0.0):          # wall friction changes porosity only a little
            plan.append(run(f"w{w:g}-{s}", {**base_fx, "wall_friction": {"mu_w": w}},
                            0.40 - 0.01 * (0.7 - w), 4.0, s))
    meas = _meas(tmp_path, 0.40 + 0.03 * 0.75, 4.0 - 0.4 * 0.75)
    res = run_scoria("diagnose", meas, "--baseline", *baseline, "--plan", str(tmp_path / "plan"),
                     "--candidate", "cohesion", "--candidate", "wall_friction")
    assert res.returncode == 0, res.stderr
    table = open(tmp_path / "plan" / "diagnose_specimen.table").read().splitlines()
    rows = [line.split() for line in table if not line.startswith("#")]
    assert rows[0] == ["description", "sample", "profile", "seed", "cohesion.strength", "wall_friction.mu_w"]
    assert len(rows) - 1 == 2 * (1 + 2 + 2)             # 2 seeds x (baseline + 2 + 2 strengths)
    assert "costs 10 simulations" in res.stdout
    out = str(tmp_path / "d.json")
    res = run_scoria("diagnose", meas, "--baseline", *baseline, "--runs", *plan, "--out", out)
    assert res.returncode == 0, res.stderr
    assert "verdict: match: missing effect: cohesion" in res.stdout
    import json
    d = json.load(open(out))
    top = d["candidates"][0]
    assert top["candidate"] == "cohesion" and abs(top["strength"] - 750) < 3 * top["strength_sigma"]
    walls = [c for c in d["candidates"] if c["candidate"] == "wall_friction"][0]
    assert walls["neutral"] == 0.7                      # from the baseline's params walls.mu
    assert d["n_simulations"] == 2 + len(plan)


def test_a_rerun_that_fails_turns_a_match_into_refine_with_the_level_to_add(tmp_path):
    """--rerun: the runs made at the fitted strength are judged against the measurements. A
    rerun that reproduces the data keeps the match; one that fails (a world whose response the
    plan's two levels missed) turns it into `refine` with a level splitting the plan segment
    the fit lies in (bad --rerun input: test_bad_inputs_analysis)."""
    import json
    run, base_fx, baseline, plan = _cohesion_plan(tmp_path, 5)
    meas = _meas(tmp_path, 0.40 + 0.03 * 0.75, 4.0 - 0.4 * 0.75)
    first = str(tmp_path / "first.json")
    assert run_scoria("diagnose", meas, "--baseline", *baseline, "--runs", *plan, "--out", first,
                      "--candidate", "cohesion").returncode == 0
    top = json.load(open(first))["candidates"][0]
    s_fit = round(top["strength"], 1)
    good = [run(f"fit-ok-{s}", {**base_fx, "cohesion": {"strength": s_fit}}, 0.40 + 0.03 * 0.75,
                4.0 - 0.4 * 0.75, 10 + s) for s in (1, 2, 3)]
    bad = [run(f"fit-bad-{s}", {**base_fx, "cohesion": {"strength": s_fit}}, 0.46, 3.5, 10 + s)
           for s in (1, 2, 3)]
    out = str(tmp_path / "d.json")
    args = ("diagnose", meas, "--baseline", *baseline, "--runs", *plan, "--candidate", "cohesion", "--out", out)
    res = run_scoria(*args, "--rerun", *good)
    assert res.returncode == 0, res.stderr
    d = json.load(open(out))
    assert d["verdict"] == "match" and not d["rerun"]["fails"] and "passes" in d["message"]
    res = run_scoria(*args, "--rerun", *bad)
    assert res.returncode == 0, res.stderr
    d = json.load(open(out))
    assert d["verdict"] == "refine" and d["rerun"]["fails"] and d["rerun"]["strength"] == pytest.approx(s_fit)
    assert d["next_level"] in (pytest.approx(0.5 * (500 + s_fit)), pytest.approx(0.5 * (s_fit + 1000)))
    assert "add a plan level at about" in res.stdout


def test_a_borderline_not_in_library_asks_for_a_rerun_and_refines_when_it_passes(tmp_path):
    """A world whose response the plan's two levels interpolate wrongly between them: the best
    candidate fits inside its plan but only at p 0.001-0.01, so the diagnosis says not_in_library
    with `rerun_advised`. A rerun that reproduces the data turns it into `refine` without a level
    (the rerun's runs are the level), and with them joined to the plan the diagnosis matches; a
    rerun that fails gives `refine` with the level splitting the plan segment, as after a match."""
    import json
    run, base_fx, baseline, plan = _cohesion_plan(tmp_path, 7)
    # the world: off the plan's line between its levels, across it (no strength trades the miss)
    off = 0.28                  # p 0.0035 (0.25: 0.0097, 0.30: 0.0021)
    world = (0.40 + 0.03 * 0.75 + 0.04 * off, 4.0 - 0.4 * 0.75 + 0.3 * off)
    meas = _meas(tmp_path, *world)
    out = str(tmp_path / "d.json")
    args = ("diagnose", meas, "--baseline", *baseline, "--candidate", "cohesion", "--out", out)
    res = run_scoria(*args, "--runs", *plan)
    assert res.returncode == 0, res.stderr
    d = json.load(open(out))
    top = d["candidates"][0]
    assert d["verdict"] == "not_in_library" and 1e-3 <= top["p_value"] < 1e-2, (d["verdict"], top["p_value"])
    assert d["rerun_advised"] == {"candidate": "cohesion", "strength": top["strength"]}
    assert "rerun the model at" in res.stdout
    s_fit = round(top["strength"], 1)
    good = [run(f"fit-ok-{s}", {**base_fx, "cohesion": {"strength": s_fit}}, *world, 10 + s) for s in (1, 2, 3)]
    bad = [run(f"fit-bad-{s}", {**base_fx, "cohesion": {"strength": s_fit}}, 0.46, 3.5, 10 + s) for s in (1, 2, 3)]
    res = run_scoria(*args, "--runs", *plan, "--rerun", *bad)
    assert res.returncode == 0, res.stderr
    d = json.load(open(out))
    assert d["verdict"] == "refine" and d["rerun"]["fails"] and "was borderline" in d["message"]
    assert d["next_level"] in (pytest.approx(0.5 * (500 + s_fit)), pytest.approx(0.5 * (s_fit + 1000)))
    res = run_scoria(*args, "--runs", *plan, "--rerun", *good)
    assert res.returncode == 0, res.stderr
    d = json.load(open(out))
    assert d["verdict"] == "refine" and d["next_level"] is None and not d["rerun"]["fails"]
    assert "join the rerun's runs" in res.stdout
    res = run_scoria(*args, "--runs", *plan, *good)
    assert res.returncode == 0, res.stderr
    d = json.load(open(out))
    assert d["verdict"] == "match" and d["candidates"][0]["candidate"] == "cohesion"


def test_warns_when_the_seed_scatter_rests_on_too_few_runs():
    rng = np.random.default_rng(16)
    fp, _ = _library(rng)
    base, runs = _plan_runs(fp, rng, seeds=1)                  # one run per strength: no scatter dof
    res = diagnose_arrays(_data(fp["cohesion"], 1.5, rng), SIGMA, LABELS, base, runs, neutral={})
    assert res["scatter_dof"] == 0 and "more baseline seeds" in res["warnings"][0]
    base, runs = _plan_runs(fp, rng, seeds=3)
    res = diagnose_arrays(_data(fp["cohesion"], 1.5, rng), SIGMA, LABELS, base, runs, neutral={})
    assert res["scatter_dof"] >= 3 and not res["warnings"]


def test_plan_table_rows_resolve_with_the_launchers_params(tmp_path):
    """Every row of a --plan table is accepted by launch.py batch's resolver (scene/params.py)."""
    base = [make_run(tmp_path / "runs", f"b{s}", values={"porosity": 0.4, "coordination_number": 4.0}, seed=s)
            for s in (1, 2)]
    meas = _meas(tmp_path, 0.41, 3.9)
    res = run_scoria("diagnose", meas, "--baseline", *base, "--plan", str(tmp_path / "plan"))
    assert res.returncode == 0, res.stderr
    seen = set()
    for line, p in plan_rows_resolved(str(tmp_path / "plan" / "diagnose_specimen.table")):
        extra = set(p["effects"]) - {"rolling_resistance"}
        assert len(extra) <= 1 and p["seed"] in (1, 2)
        seen |= extra
    assert seen == {"twisting_resistance", "cohesion", "wall_friction", "clumps"}


def test_saturating_response_keeps_the_truth_inside_its_intervals():
    """A response that saturates (1 - exp(-s / 0.25), as rolling resistance moves N_c and porosity
    on the smoke specimen), probed at 0 (4 seeds), 0.25 and 0.8 (one seed each), truth 0.5. A
    quadratic through the three level means overshoots between 0.25 and 0.8 (on the smoke loop it
    gave [0.71, 0.88] for 0.5). Measured with these seeds, 100 trials: the quadratic alone covers
    the truth 84 times with its 95 % interval and 22 times with its 1 sigma one; a straight line
    between the levels (with a shape variance) 99 and 51; the monotone band 100 and 92 (more than
    68: where the band makes chi2 flat the interval spans the stretch the data cannot resolve)."""
    rng = np.random.default_rng(16)
    fp, _ = _library(rng)

    def curve(s):
        return (1.0 - np.exp(-s / 0.25)) * 3 * fp["cohesion"]

    covered, covered_1s, trials = 0, 0, 100
    for _ in range(trials):
        base = rng.normal(0, SEED_SD, (4, J))
        runs = {"cohesion": [(s, curve(s) + rng.normal(0, SEED_SD, J)) for s in (0.25, 0.8)]}
        res = diagnose_arrays(curve(0.5) + rng.normal(0, SIGMA), SIGMA, LABELS, base, runs,
                              neutral={"cohesion": 0.0})
        top = res["candidates"][0]
        assert res["verdict"] == "match"
        lo, hi = top["interval_95"]
        covered += lo <= 0.5 <= hi
        covered_1s += top["interval"][0] <= 0.5 <= top["interval"][1]
    print(f"95 % interval covers the truth in {covered}/{trials}, 1 sigma in {covered_1s}/{trials}")
    assert covered >= 0.92 * trials and covered_1s >= 0.4 * trials, (covered, covered_1s)


def test_a_fit_past_the_plan_asks_for_a_level_beyond_it_not_a_strength():
    """Truth 2.65 with plan strengths 1 and 2: the search stops at 2.5 (25 % past the plan) and
    the best fit sits there, on no run: beyond_plan with a next level, never match. At a physical
    bound of the strength the same fit is a match (the bound is a fact, not a plan's choice).
    Far past it (truth 4) no fit is acceptable, and the message says where the best one stopped.
    Measured over generator seeds 21 / 1 / 2 (30 trials each): beyond_plan 24 / 23 / 25, match
    0 / 2 / 2 (noise pulls the best fit inside the range, a legitimate match), bounded match
    24 / 25 / 27; pure numpy, so seed 21's draw is the same on every CPU."""
    rng = np.random.default_rng(21)
    verdicts, bounded = [], []
    for _ in range(30):
        fp, _ = _library(rng)
        base, runs = _plan_runs(fp, rng)
        data = _data(fp["twisting"], 2.65, rng)
        res = diagnose_arrays(data, SIGMA, LABELS, base, runs, neutral={c: 0.0 for c in fp})
        verdicts.append(res["verdict"])
        if res["verdict"] == "beyond_plan":
            assert res["candidates"][0]["candidate"] == "twisting" and res["next_level"] == pytest.approx(3.0)
            assert "add a plan level at about 3" in res["message"]
        bounded.append(diagnose_arrays(data, SIGMA, LABELS, base, runs, neutral={c: 0.0 for c in fp},
                                       bounds={c: (0.0, 2.5) for c in fp})["verdict"])
    assert "match" not in verdicts and verdicts.count("beyond_plan") >= 20
    assert "beyond_plan" not in bounded and bounded.count("match") >= 20
    far = diagnose_arrays(_data(fp["twisting"], 4.0, rng), SIGMA, LABELS, base, runs, neutral={c: 0.0 for c in fp})
    assert far["verdict"] == "not_in_library" and "past the plan" in far["message"]


def test_a_threshold_response_keeps_the_truth_inside_its_intervals(monkeypatch):
    """A step (logistic at 0.75, width 0.06, on a slow rise: a cohesive column that stands from
    some strength on), probed at 0 (4 seeds), 0.5, 1.0, 1.5 (2 seeds each), truth 0.8 inside the
    step. The quadratic through four level means cannot follow it; the level means refute it
    (Akaike) and the step's observables get the band between the two levels. Measured over
    generator seeds 16 / 1 / 2 (100 trials, truth 0.8 and 0.9): the band's 95 % interval covers
    the truth 100 / 100 / 100 times (1 sigma 96-100), the quadratic's 0 times; a straight line
    between the level means instead of the band covered it 0-1 times. Pure numpy: the same draw
    on every CPU."""
    import scoria.diagnose as dg
    fp, _ = _library(np.random.default_rng(16))

    def curve(s):
        return (3.0 / (1.0 + np.exp(-(s - 0.75) / 0.06)) + 0.3 * s) * fp["cohesion"]

    def trials(n=30):
        rng = np.random.default_rng(16)
        covered, shapes = 0, set()
        for _ in range(n):
            base = rng.normal(0, SEED_SD, (4, J)) + curve(0.0)
            runs = {"cohesion": [(s, curve(s) + rng.normal(0, SEED_SD, J)) for s in (0.5, 1.0, 1.5) for _ in range(2)]}
            res = diagnose_arrays(curve(0.8) + rng.normal(0, SIGMA), SIGMA, LABELS, base, runs,
                                  neutral={"cohesion": 0.0})
            top = res["candidates"][0]
            assert res["verdict"] == "match" and top["levels"] == [0.0, 0.5, 1.0, 1.5]
            covered += top["interval_95"][0] <= 0.8 <= top["interval_95"][1]
            shapes |= set(top["response_shape"].values())
        return covered, shapes

    covered, shapes = trials()
    assert covered >= 27 and "between levels" in shapes, (covered, shapes)
    init = dg.ResponseModel.__init__

    def quadratic_only(self, *args, **kwargs):
        init(self, *args, **kwargs)
        self.piecewise[:] = False

    monkeypatch.setattr(dg.ResponseModel, "__init__", quadratic_only)
    covered_q, shapes_q = trials()
    assert covered_q <= 3 and "between levels" not in shapes_q, covered_q


def test_a_step_between_three_levels_keeps_the_truth_inside_its_95_interval(monkeypatch):
    """The logistic step of the test above, probed at 0 (4 seeds), 0.5 and 1.5 (2 seeds each):
    three levels, which a quadratic always passes through, and the monotone band's one curvature
    sign is broken by the step, so both put the truth 0.8 outside the 95 % interval. The curved
    response (P_CURVED) makes the interval the envelope with every point "between levels", and
    the match names the level that would test the shape. Measured over generator seeds 16 / 1 / 2
    (30 trials each): covered 30 / 30 / 30 with the rule, 0 / 0 / 0 without; shape_level 30 each.
    Pure numpy: the same draw on every CPU."""
    import scoria.diagnose as dg
    fp, _ = _library(np.random.default_rng(16))

    def curve(s):
        return (3.0 / (1.0 + np.exp(-(s - 0.75) / 0.06)) + 0.3 * s) * fp["cohesion"]

    def trials(n=30):
        rng = np.random.default_rng(16)
        covered, levels = 0, 0
        for _ in range(n):
            base = rng.normal(0, SEED_SD, (4, J)) + curve(0.0)
            runs = {"cohesion": [(s, curve(s) + rng.normal(0, SEED_SD, J)) for s in (0.5, 1.5) for _ in range(2)]}
            res = diagnose_arrays(curve(0.8) + rng.normal(0, SIGMA), SIGMA, LABELS, base, runs,
                                  neutral={"cohesion": 0.0})
            top = res["candidates"][0]
            assert res["verdict"] == "match" and top["levels"] == [0.0, 0.5, 1.5]
            covered += top["interval_95"][0] <= 0.8 <= top["interval_95"][1]
            levels += res.get("shape_level") is not None and 0.5 < res["shape_level"] < 1.5
        return covered, levels

    covered, levels = trials()
    assert covered >= 27 and levels >= 27, (covered, levels)
    monkeypatch.setattr(dg, "P_CURVED", 0.0)          # the quadratic and the bands alone
    assert trials()[0] <= 3


def test_straight_responses_are_rarely_called_curved():
    """The 3-level curvature test must not widen the intervals of responses that are straight
    (the linear library of the first test, strengths 0, 1, 2): it is one joint F test per
    candidate at P_CURVED 0.01. Measured over generator seeds 11 / 1 / 2 (60 trials each): 1 / 1
    / 0 called curved (a chi^2 test ignoring that the scatter is estimated: 6 / 2 / 6)."""
    rng = np.random.default_rng(11)
    curved = 0
    for _ in range(60):
        fp, _ = _library(rng)
        base, runs = _plan_runs(fp, rng)
        res = diagnose_arrays(_data(fp["twisting"], rng.uniform(0.8, 2.2), rng), SIGMA, LABELS, base, runs,
                              neutral={c: 0.0 for c in fp})
        curved += res["candidates"][0]["shape_untested"]
    assert curved <= 4, curved


def test_candidate_terms_count_the_dof_of_their_prediction_variance():
    """A candidate's prediction variance scales with the plan's pooled seed scatter, estimated on
    (runs - levels) dof: its terms are compare's t-calibrated ones on that dof (as the baseline's
    are on n - 1), never the plain chi^2 terms that take the scatter as exact."""
    from scoria.compare import t_calibrated
    rng = np.random.default_rng(21)
    fp, _ = _library(rng)
    base, runs = _plan_runs(fp, rng, seeds=2)
    meas = _data(fp["cohesion"], 1.5, rng)
    res = diagnose_arrays(meas, SIGMA, LABELS, base, runs, neutral={})
    for c in res["candidates"]:
        m = c["model"]
        assert m.var_dof == m.scatter_dof == 3      # (2 - 1) at the baseline + 2 levels x (2 - 1)
        pred, var = np.asarray(c["prediction"]), np.asarray(c["prediction_var"])
        r = (pred - meas) / np.sqrt(SIGMA ** 2 + var)
        z, _ = t_calibrated(r, SIGMA ** 2, np.inf, var, m.var_dof)
        assert np.allclose(c["terms"], z ** 2)
        assert c["chi2"] < ((pred - meas) ** 2 / (SIGMA ** 2 + var)).sum()   # t: softer than exact
