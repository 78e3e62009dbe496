"""Model choices as candidates (scoria.candidates): params keys, categorical choices, context, and
one diagnosis across the specimen and the repose test, on synthetic run folders with a known answer."""
import json
import os

import numpy as np
import pytest

from scoria.candidates import candidates_of, model_diff, parse_candidate
from scoria.errors import ScoriaInputError
from scoria.measurements import save_measurements

from model_error_fixtures import make_run, plan_rows_resolved, run_scoria

PARAMS = {"material": {"Gs": 1.78, "mu_f": 0.7}, "walls": {"mu": 0.7},
          "preparation": {"method": "gravity", "fill_mu_f": 0.01, "fill_mu_r": 0.0}}


def _params(**over):
    """PARAMS with dotted overrides, e.g. _params(**{"material.mu_f": 0.4})."""
    p = json.loads(json.dumps(PARAMS))
    for key, v in over.items():
        sec, k = key.split(".")
        p[sec][k] = v
    return p


def _meas(tmp_path, entries):
    path = str(tmp_path / "meas.yaml")
    save_measurements(path, [{"units": "1", "kind": "synthetic", "source": "t", **e} for e in entries])
    return path


def _spec(name, value, sigma, test="specimen", units="1"):
    return {"test": test, "sample": "sample1", "name": name, "value": value, "sigma": sigma, "units": units}


def test_diff_matches_a_run_to_its_candidate():
    base = {"params": PARAMS, "profile": "smoke", "effects": {"rolling_resistance": {"mu_r": 0.6}}}
    fill = dict(base, params=_params(**{"preparation.method": "fill_then_switch", "preparation.fill_mu_f": 0.1}))
    assert model_diff(fill, base) == {"preparation.fill_mu_f": 0.1, "preparation.method": "fill_then_switch"}
    cands = (parse_candidate("preparation.method=fill_then_switch")
             + parse_candidate("preparation.fill_mu_f=0.1,0.3@preparation.method=fill_then_switch"))
    # the run sets the method AND the fill friction: it is the context candidate's, at 0.1
    assert [(c.name, s) for c, s in candidates_of(model_diff(fill, base), cands, base)] == [
        ("preparation.fill_mu_f@preparation.method=fill_then_switch", 0.1)]
    # the method alone, at the default fill friction: both the choice and the context candidate at 0.01
    only_method = dict(base, params=_params(**{"preparation.method": "fill_then_switch"}))
    assert [(c.kind, s) for c, s in candidates_of(model_diff(only_method, base), cands, base)] == [
        ("categorical", 1.0), ("numeric", 0.01)]
    # a run that changes two things no candidate names belongs to none
    two = dict(base, params=_params(**{"material.mu_f": 0.4, "walls.mu": 0.3}))
    assert candidates_of(model_diff(two, base), parse_candidate("material.mu_f=0.4,0.55"), base) == []
    # an effect the baseline lacks may bring its other parameters' defaults along
    twist = dict(base, effects={**base["effects"], "twisting_resistance": {"eta_twist": 0.25, "alpha_ktw": 2.0}})
    assert [(c.name, s) for c, s in candidates_of(model_diff(twist, base), parse_candidate("twisting_resistance"),
                                                   base)] == [("twisting_resistance", 0.25)]



def test_a_run_older_than_a_params_key_has_its_earlier_value():
    # material.alpha_ktw came after runs existed; they had CohFrictMat's twist spring, 2
    old = {"params": {"material": {"mu_f": 0.7}}, "profile": "smoke"}
    new = {"params": {"material": {"mu_f": 0.7, "alpha_ktw": 2.0}}, "profile": "smoke"}
    soft = {"params": {"material": {"mu_f": 0.7, "alpha_ktw": 0.25}}, "profile": "smoke"}
    assert model_diff(new, old) == {} and model_diff(old, new) == {}
    assert model_diff(soft, old) == {"material.alpha_ktw": 0.25}
    assert [(c.name, s) for c, s in candidates_of(model_diff(soft, old), parse_candidate("material.alpha_ktw=0.25,1"),
                                                   old)] == [("material.alpha_ktw", 0.25)]


def test_params_key_candidate_plan_and_collect(tmp_path):
    """material.mu_f as a candidate: the plan varies the key, collect fits its strength."""
    rng = np.random.default_rng(5)

    def run(name, mu_f, seed):       # a lower friction packs denser: porosity down, contacts up
        d = 0.7 - mu_f
        return make_run(tmp_path / "runs", name, seed=seed, params=_params(**{"material.mu_f": mu_f}),
                        values={"porosity": 0.45 - 0.1 * d + rng.normal(0, 0.002),
                                "coordination_number": 3.1 + 2.0 * d + rng.normal(0, 0.02)})
    baseline = [run(f"b{s}", 0.7, s) for s in (1, 2, 3, 4)]
    meas = _meas(tmp_path, [_spec("porosity", 0.45 - 0.1 * 0.2, 0.004),
                            _spec("coordination_number", 3.1 + 2.0 * 0.2, 0.04)])
    res = run_scoria("diagnose", meas, "--baseline", *baseline, "--plan", str(tmp_path / "plan"),
                     "--candidate", "material.mu_f=0.4,0.55", "--candidate", "preparation.method=fill_then_switch")
    assert res.returncode == 0, res.stderr
    rows = [ln.split() for ln in open(tmp_path / "plan" / "diagnose_specimen.table") if not ln.startswith("#")]
    assert rows[0] == ["description", "sample", "profile", "seed", "material.mu_f", "preparation.method"]
    assert ["material.mu_f-0.4-sample1-seed1", "'sample1'", "'smoke'", "1", "0.4", "*"] in rows
    assert ["preparation.method=fill_then_switch-sample1-seed2", "'sample1'", "'smoke'", "2", "*",
            "'fill_then_switch'"] in rows
    assert "costs 16 simulations" in res.stdout
    plan = [run(f"mu{m:g}-{s}", m, s) for m in (0.4, 0.55) for s in (1, 2, 3, 4)]
    out = str(tmp_path / "d.json")
    res = run_scoria("diagnose", meas, "--baseline", *baseline, "--runs", *plan, "--out", out,
                     "--candidate", "material.mu_f=0.4,0.55")
    assert res.returncode == 0, res.stderr
    assert "verdict: match: model change: material.mu_f at strength 0." in res.stdout
    top = json.load(open(out))["candidates"][0]
    assert top["kind"] == "numeric" and top["neutral"] == 0.7
    assert abs(top["strength"] - 0.5) < 3 * top["strength_sigma"] + 0.01


def test_categorical_choice_is_judged_at_its_level(tmp_path):
    rng = np.random.default_rng(6)

    def run(name, method, seed, n, c):
        return make_run(tmp_path / "runs", name, seed=seed, params=_params(**{"preparation.method": method}),
                        values={"porosity": n + rng.normal(0, 0.002), "coordination_number": c + rng.normal(0, 0.02)})
    baseline = [run(f"b{s}", "gravity", s, 0.45, 3.1) for s in (1, 2, 3, 4)]
    fill = [run(f"f{s}", "fill_then_switch", s, 0.39, 4.0) for s in (1, 2, 3, 4)]
    meas = _meas(tmp_path, [_spec("porosity", 0.39, 0.005), _spec("coordination_number", 4.0, 0.05)])
    out = str(tmp_path / "d.json")
    res = run_scoria("diagnose", meas, "--baseline", *baseline, "--runs", *fill, "--out", out,
                     "--candidate", "preparation.method=fill_then_switch")
    assert res.returncode == 0, res.stderr
    assert "verdict: match: model change: preparation.method=fill_then_switch (chi2/dof" in res.stdout
    assert "(a choice: judged at its level)" in res.stdout
    top = json.load(open(out))["candidates"][0]
    assert top["kind"] == "categorical" and top["level"] == "fill_then_switch" and top["strength"] == 1.0
    # the same choice against data it does not explain (half-way between): the baseline fails and
    # the choice overshoots, so no candidate is acceptable -- a choice is never fitted "half on"
    meas2 = _meas(tmp_path, [_spec("porosity", 0.42, 0.004), _spec("coordination_number", 3.55, 0.04)])
    res = run_scoria("diagnose", meas2, "--baseline", *baseline, "--runs", *fill, "--out", out,
                     "--candidate", "preparation.method=fill_then_switch")
    assert res.returncode == 0, res.stderr
    assert "verdict: not_in_library" in res.stdout


def test_context_candidate_fitted_to_its_own_runs(tmp_path):
    """fill friction with the fill method as context: the baseline (gravity) is not on its curve."""
    rng = np.random.default_rng(7)

    def run(name, seed, fill_mu_f=None):
        over = {} if fill_mu_f is None else {"preparation.method": "fill_then_switch", "preparation.fill_mu_f": fill_mu_f}
        n = 0.45 if fill_mu_f is None else 0.35 + 0.15 * fill_mu_f
        return make_run(tmp_path / "runs", name, seed=seed, params=_params(**over),
                        values={"porosity": n + rng.normal(0, 0.002)})
    baseline = [run(f"b{s}", s) for s in (1, 2, 3, 4)]
    plan = [run(f"f{m:g}-{s}", s, m) for m in (0.1, 0.3) for s in (1, 2, 3, 4)]
    meas = _meas(tmp_path, [_spec("porosity", 0.35 + 0.15 * 0.2, 0.004)])
    out = str(tmp_path / "d.json")
    cand = "preparation.fill_mu_f=0.1,0.3@preparation.method=fill_then_switch"
    res = run_scoria("diagnose", meas, "--baseline", *baseline, "--runs", *plan, "--out", out, "--candidate", cand)
    assert res.returncode == 0, res.stderr
    top = json.load(open(out))["candidates"][0]
    assert top["mode"] == "unanchored" and top["neutral"] is None
    assert abs(top["strength"] - 0.2) < 3 * top["strength_sigma"] + 0.01
    # one level only: refused with the reason
    res = run_scoria("diagnose", meas, "--baseline", *baseline, "--runs", *plan[:4], "--out", out,
                     "--candidate", cand)
    assert res.returncode == 2 and "at one level only" in res.stderr


def test_twisting_beside_rolling_resistance_is_fitted_to_its_own_runs(tmp_path):
    """A baseline with rolling resistance has YADE's uncapped twist spring (eta_twist = infinity):
    eta_twist 0 is not that baseline, so the twisting candidate is unanchored. Synthetic truth:
    porosity 0.42 + 0.04 eta_twist, the baseline 0.45 (the cap no longer binds); data at eta 0.35.
    Anchored at (0, 0.45) the curve would run through the wrong point."""
    rng = np.random.default_rng(11)
    rolling = {"rolling_resistance": {"mu_r": 0.6}}

    def run(name, seed, eta=None):
        fx = dict(rolling, **({} if eta is None else {"twisting_resistance": {"eta_twist": eta, "alpha_ktw": 2.0}}))
        n = 0.45 if eta is None else 0.42 + 0.04 * eta
        return make_run(tmp_path / "runs", name, seed=seed, params=PARAMS, effects=fx,
                        values={"porosity": n + rng.normal(0, 0.001)})
    baseline = [run(f"b{s}", s) for s in (1, 2, 3, 4)]
    plan = [run(f"t{e:g}-{s}", s, e) for e in (0.25, 0.5) for s in (1, 2, 3, 4)]
    meas = _meas(tmp_path, [_spec("porosity", 0.42 + 0.04 * 0.35, 0.002)])
    out = str(tmp_path / "d.json")
    res = run_scoria("diagnose", meas, "--baseline", *baseline, "--runs", *plan, "--out", out,
                     "--candidate", "twisting_resistance")
    assert res.returncode == 0, res.stderr
    top = json.load(open(out))["candidates"][0]
    assert top["candidate"] == "twisting_resistance" and top["mode"] == "unanchored" and top["neutral"] is None
    assert abs(top["strength"] - 0.35) < 3 * top["strength_sigma"] + 0.02
    assert "verdict: match: a cap on an effect the baseline has unbounded: twisting_resistance" in res.stdout
    # past the strongest level the response returns to the baseline's: no search beyond it
    assert top["interval_95"][1] <= 0.5 + 1e-12
    # the bare contact has no moment law: eta_twist 0 is its twist, the candidate anchored there
    bare = [make_run(tmp_path / "bare", f"b{s}", seed=s, params=PARAMS, effects={}, values={"porosity": 0.40})
            for s in (1, 2)]
    twist = [make_run(tmp_path / "bare", f"t{e:g}-{s}", seed=s, params=PARAMS,
                      effects={"twisting_resistance": {"eta_twist": e, "alpha_ktw": 2.0}},
                      values={"porosity": 0.40 + 0.04 * e}) for e in (0.25, 0.5) for s in (1, 2)]
    res = run_scoria("diagnose", meas, "--baseline", *bare, "--runs", *twist, "--out", out,
                     "--candidate", "twisting_resistance")
    assert res.returncode == 0, res.stderr
    assert json.load(open(out))["candidates"][0]["neutral"] == 0.0


def test_one_diagnosis_across_both_tests_says_which_test_carried_it(tmp_path):
    """Specimen porosity cannot tell cohesion from a lower friction; the repose angle can. With
    both tests in one measurements file the ranking uses both, and the evidence names the test."""
    rng = np.random.default_rng(8)

    def pair(name, seed, coh=0.0, mu_f=0.7):
        p = _params(**{"material.mu_f": mu_f})
        fx = {"rolling_resistance": {"mu_r": 0.6}, **({"cohesion": {"strength": coh}} if coh else {})}
        n = 0.45 + 0.02 * (coh / 1e4) + 0.02 * (0.7 - mu_f) / 0.3
        ar = 40.0 + 10.0 * coh / 1e4 - 12.0 * (0.7 - mu_f) / 0.3
        spec = make_run(tmp_path / "runs", f"{name}-spec", seed=seed, params=p, effects=fx,
                        values={"porosity": n + rng.normal(0, 0.002)})
        rep = make_run(tmp_path / "runs", f"{name}-rep", kind="repose", seed=seed, params=p, effects=fx,
                       values={"angle_of_repose_deg": ar + rng.normal(0, 0.5)})
        return [spec, rep]
    baseline = [d for s in (1, 2, 3, 4) for d in pair(f"b{s}", s)]
    plan = ([d for k in (5000.0, 15000.0) for s in (1, 2, 3, 4) for d in pair(f"c{k:g}-{s}", s, coh=k)]
            + [d for m in (0.4, 0.55) for s in (1, 2, 3, 4) for d in pair(f"m{m:g}-{s}", s, mu_f=m)])
    truth_n = 0.45 + 0.02 * 1.0                      # cohesion 10 kPa
    meas = _meas(tmp_path, [_spec("porosity", truth_n, 0.004),
                            _spec("angle_of_repose_deg", 50.0, 1.0, test="repose", units="deg")])
    res = run_scoria("diagnose", meas, "--baseline", *baseline, "--plan", str(tmp_path / "plan"),
                     "--candidate", "cohesion", "--candidate", "material.mu_f=0.4,0.55")
    assert res.returncode == 0, res.stderr
    assert os.path.isfile(tmp_path / "plan" / "diagnose_specimen.table")
    assert os.path.isfile(tmp_path / "plan" / "diagnose_repose.table")
    out = str(tmp_path / "d.json")
    res = run_scoria("diagnose", meas, "--baseline", *baseline, "--runs", *plan, "--out", out,
                     "--candidate", "cohesion", "--candidate", "material.mu_f=0.4,0.55")
    assert res.returncode == 0, res.stderr
    assert "verdict: match: missing effect: cohesion" in res.stdout
    assert "evidence by test" in res.stdout
    d = json.load(open(out))
    mu = [c for c in d["candidates"] if c["candidate"] == "material.mu_f"][0]
    coh = d["candidates"][0]
    assert {(e["test"], e["sample"]) for e in coh["evidence"]} == {("specimen", "sample1"), ("repose", "sample1")}
    # a lower friction raises the porosity as cohesion does, but lowers the angle: ruled out
    assert not mu["acceptable"]
    # the baseline misses the angle by 10 sigma and the porosity by 5: the repose test carried it
    assert coh["carried_by"] == "repose sample1"
    assert all(e["delta_chi2"] > 10 for e in coh["evidence"])


@pytest.mark.parametrize("candidate, needle", [
    ("material.mu_g=0.4,0.5", "'material.mu_g' is not a key of the baseline's params"),
    ("preparation.method=gravity", "the baseline already has preparation.method = gravity"),
    ("material.mu_f=slippery", "is a number in the baseline"),
    ("preparation.method=0.3,0.4", "the baseline's preparation.method is 'gravity', not a number"),
])
def test_candidates_the_baseline_cannot_take_are_refused(tmp_path, candidate, needle):
    base = [make_run(tmp_path / "runs", f"b{s}", seed=s, params=PARAMS, values={"porosity": 0.45}) for s in (1, 2)]
    meas = _meas(tmp_path, [_spec("porosity", 0.4, 0.01)])
    res = run_scoria("diagnose", meas, "--baseline", *base, "--plan", str(tmp_path / "plan"), "--candidate", candidate)
    assert res.returncode == 2 and needle in res.stderr, res.stderr
    assert not os.path.exists(tmp_path / "plan")


def test_parse_errors_name_the_text():
    for text, needle in [("preparation.method", "give the values"), ("cohesion=1,2", "give the parameter"),
                         ("material.mu_f=0.4,fast", "mix numbers and words"),
                         ("material.mu_f=0.4,0.5@walls.mu", "must be @KEY=VALUE")]:
        with pytest.raises(ScoriaInputError, match=needle):
            parse_candidate(text)


def test_plan_rows_of_model_choices_resolve_with_the_launchers_params(tmp_path):
    """Rows for params keys, choices and context are accepted by the yade side's resolver."""
    base = [make_run(tmp_path / "runs", f"b{s}", seed=s, params=PARAMS, values={"porosity": 0.45}) for s in (1, 2)]
    meas = _meas(tmp_path, [_spec("porosity", 0.4, 0.01)])
    res = run_scoria("diagnose", meas, "--baseline", *base, "--plan", str(tmp_path / "plan"),
                     "--candidate", "material.mu_f=0.4,0.55", "--candidate", "preparation.method=fill_then_switch",
                     "--candidate", "preparation.fill_mu_f=0.1,0.3@preparation.method=fill_then_switch",
                     "--candidate", "rolling_resistance.radius=pfc_effective",
                     "--candidate", "specimen.truncate_below_mm=4.75,6.3")
    assert res.returncode == 2 and "'specimen.truncate_below_mm' is not a key" in res.stderr
    res = run_scoria("diagnose", meas, "--baseline", *base, "--plan", str(tmp_path / "plan"),
                     "--candidate", "material.mu_f=0.4,0.55", "--candidate", "preparation.method=fill_then_switch",
                     "--candidate", "preparation.fill_mu_f=0.1,0.3@preparation.method=fill_then_switch",
                     "--candidate", "rolling_resistance.radius=pfc_effective")
    assert res.returncode == 0, res.stderr
    seen = [(p["material"]["mu_f"], p["preparation"]["method"], p["preparation"]["fill_mu_f"],
             p["effects"]["rolling_resistance"].get("radius", "yade_min"))
            for _, p in plan_rows_resolved(str(tmp_path / "plan" / "diagnose_specimen.table"))]
    assert (0.4, "gravity", 0.01, "yade_min") in seen
    assert (0.7, "fill_then_switch", 0.3, "yade_min") in seen
    assert (0.7, "fill_then_switch", 0.01, "yade_min") in seen
    assert (0.7, "gravity", 0.01, "pfc_effective") in seen
    assert len(seen) == 2 * (1 + 2 + 1 + 2 + 1)


def test_only_restricts_the_measurements_and_names_a_missing_one(tmp_path):
    """--only (compare, diagnose): a subset of the file's observables; a name it lacks: exit 2."""
    base = [make_run(tmp_path / "runs", f"b{s}", seed=s, params=PARAMS,
                     values={"porosity": 0.45 + 0.001 * s, "coordination_number": 3.1}) for s in (1, 2)]
    meas = _meas(tmp_path, [_spec("porosity", 0.45, 0.01), _spec("coordination_number", 4.0, 0.05)])
    res = run_scoria("compare", meas, *base, "--out", str(tmp_path / "cmp"), "--no-history", "--only", "porosity")
    assert res.returncode == 0, res.stderr
    rows = json.load(open(tmp_path / "cmp" / "compare.json"))["rows"]
    assert [r["name"] for r in rows] == ["porosity"]
    res = run_scoria("diagnose", meas, "--baseline", *base, "--plan", str(tmp_path / "plan"),
                     "--only", "porosity,angle_of_repose_deg")
    assert res.returncode == 2 and "--only angle_of_repose_deg" in res.stderr and str(meas) in res.stderr
    assert not os.path.exists(tmp_path / "plan")


def test_fitted_strength_stays_inside_the_physical_range(tmp_path):
    """Data beyond mu_r = 0 (the baseline's 0.6 weakened): the fit stops at 0, never below."""
    rng = np.random.default_rng(9)

    def run(name, mu_r, seed):
        return make_run(tmp_path / "runs", name, seed=seed, params=PARAMS,
                        effects={"rolling_resistance": {"mu_r": mu_r}},
                        values={"porosity": 0.40 + 0.05 * mu_r + rng.normal(0, 0.002)})
    base = [run(f"b{s}", 0.6, s) for s in (1, 2, 3, 4)]
    plan = [run(f"r{m:g}-{s}", m, s) for m in (0.1, 0.3) for s in (1, 2, 3, 4)]
    meas = _meas(tmp_path, [_spec("porosity", 0.40 - 0.05 * 0.2, 0.003)])    # as if mu_r = -0.2
    out = str(tmp_path / "d.json")
    res = run_scoria("diagnose", meas, "--baseline", *base, "--runs", *plan, "--out", out,
                     "--candidate", "rolling_resistance.mu_r=0.1,0.3")
    assert res.returncode == 0, res.stderr
    top = json.load(open(out))["candidates"][0]
    assert top["strength"] == 0.0 and top["at_edge"] and top["interval"][0] == 0.0


def test_history_names_a_preparation_change_as_a_model_change(tmp_path):
    """Two records with the same effects but another preparation: the history tells them apart."""
    hist = str(tmp_path / "h.jsonl")
    meas = _meas(tmp_path, [_spec("porosity", 0.39, 0.01)])
    for name, method in (("g", "gravity"), ("f", "fill_then_switch")):
        runs = [make_run(tmp_path / "runs", f"{name}{s}", seed=s, values={"porosity": 0.4},
                         params=_params(**{"preparation.method": method, "preparation.fill_mu_f": 0.15}))
                for s in (1, 2)]
        res = run_scoria("compare", meas, *runs, "--out", str(tmp_path / f"cmp_{name}"), "--history", hist)
        assert res.returncode == 0, res.stderr
    res = run_scoria("history", hist, "--figure", str(tmp_path / "h.png"))
    lines = [ln for ln in res.stdout.splitlines() if "chi2/dof" in ln]
    assert "preparation" not in lines[0]
    assert "+ preparation fill_then_switch(fill_mu_f=0.15, fill_mu_r=0)" in lines[1]


def test_diagnose_judges_the_baseline_as_compare_does_with_estimated_sigmas(tmp_path):
    """nothing_missing must mean the compare of the baseline passes: both take the baseline's seed
    scatter (n - 1 dof) and a measured sigma_dof as Student's t. A measured sigma on 1 dof then
    weighs its residual less, in the baseline's terms and in a candidate's fit."""
    from scoria.compare import compare
    from scoria.runs import load_all
    rng = np.random.default_rng(3)

    def run(name, mu_f, seed):
        d = 0.7 - mu_f
        return make_run(tmp_path / "runs", name, seed=seed, params=_params(**{"material.mu_f": mu_f}),
                        values={"porosity": 0.45 - 0.1 * d + rng.normal(0, 0.002),
                                "coordination_number": 3.1 + 2.0 * d + rng.normal(0, 0.02)})
    baseline = [run(f"b{s}", 0.7, s) for s in (1, 2, 3)]
    plan = [run(f"mu{m:g}-{s}", m, s) for m in (0.4, 0.55) for s in (1, 2)]
    chi2 = {}
    for dof in (None, 1):
        extra = {} if dof is None else {"sigma_dof": dof}
        meas = _meas(tmp_path, [{**_spec("porosity", 0.43, 0.004), **extra},
                                {**_spec("coordination_number", 3.5, 0.04), **extra}])
        out = str(tmp_path / f"d{dof}.json")
        res = run_scoria("diagnose", meas, "--baseline", *baseline, "--runs", *plan, "--out", out,
                         "--candidate", "material.mu_f=0.4,0.55")
        assert res.returncode == 0, res.stderr
        d = json.load(open(out))
        from scoria.measurements import load_measurements
        c = compare(load_measurements(meas), load_all(baseline))
        assert d["baseline"]["chi2"] == pytest.approx(c["chi2"], rel=1e-9)
        assert d["baseline"]["p_value"] == pytest.approx(c["p_value"], rel=1e-6)
        chi2[dof] = (d["baseline"]["chi2"], d["candidates"][0]["chi2"])
    assert chi2[1][0] < chi2[None][0] / 3      # r ~ 6-10 on t_1: a much weaker baseline misfit
    assert chi2[1][1] <= chi2[None][1] + 1e-12
