"""scoria compare / history: residuals and chi^2 against hand-computed values, localisation, CLI."""
import json
import os

import numpy as np
import pytest

from scoria.compare import compare
from scoria.runs import load_all
from scoria.history import load_history
from scoria.measurements import save_measurements, validate

from model_error_fixtures import make_run, run_scoria as _scoria

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ALPHA = list(range(-90, 91, 15))


def _obs(**kw):
    base = {"test": "specimen", "sample": "sample1", "units": "1", "kind": "synthetic", "source": "test"}
    return {**base, **kw}


def test_residual_and_chi2_by_hand(tmp_path):
    dirs = [make_run(tmp_path, f"r{k}", values={"porosity": n, "coordination_number": 4.0}, seed=k)
            for k, n in enumerate([0.41, 0.43])]
    obs = validate({"observables": [_obs(name="porosity", value=0.39, sigma=0.01),
                                    _obs(name="coordination_number", value=4.1, sigma=0.05)]})
    res = compare(obs, load_all(dirs))
    # porosity: mean 0.42, seed sd 0.01414, standard error 0.01 -> r = 0.03 / sqrt(0.01^2 + 0.01^2);
    # the standard error is an estimate on 1 dof, the measured sigma exact: Welch-Satterthwaite
    # nu = (1e-4 + 1e-4)^2 / (1e-4^2 / 1) = 4, and r is reported as the normal deviate of t_4's tail
    from scipy import stats
    raw_n = 0.03 / np.hypot(0.01, np.std([0.41, 0.43], ddof=1) / np.sqrt(2))
    r_n = stats.norm.isf(stats.t.sf(raw_n, 4))
    r_c = (4.0 - 4.1) / 0.05          # identical runs: no scatter, nothing estimated
    rows = {r["name"]: r for r in res["rows"]}
    assert rows["porosity"]["residual_raw"] == pytest.approx(raw_n)
    assert rows["porosity"]["residual_dof"] == pytest.approx(4.0)
    assert rows["porosity"]["residual"] == pytest.approx(r_n) and 1.5 < r_n < raw_n
    assert rows["coordination_number"]["residual"] == pytest.approx(r_c)
    assert rows["coordination_number"]["residual_dof"] is None
    assert res["chi2"] == pytest.approx(r_n ** 2 + r_c ** 2) and res["dof"] == 2
    assert res["p_value"] == pytest.approx(np.exp(-(r_n ** 2 + r_c ** 2) / 2))   # chi2_2 survival


def test_few_runs_are_said_to_make_loose_sigmas(tmp_path):
    from scoria.measurements import sd_ratio_range
    obs = validate({"observables": [_obs(name="porosity", value=0.39, sigma=0.01)]})

    def notes(n):
        dirs = [make_run(tmp_path / f"n{n}", f"r{k}", values={"porosity": 0.40 + 0.01 * k}, seed=k) for k in range(n)]
        return [x for x in compare(obs, load_all(dirs))["notes"] if "seed scatter of" in x]
    lo, hi = sd_ratio_range(3)
    assert notes(3) == [f"specimen sample1: the simulated sigmas are the seed scatter of 3 runs (2 dof; 90 % of "
                        f"such sds lie within {lo:.2f}-{hi:.2f} x the true one): the residuals are taken as Student's t "
                        "(residual_dof), so a misfit must be larger to show: give 4 or more seeds"]
    assert notes(4) == []


def test_single_run_uses_the_monte_carlo_interval(tmp_path):
    d = make_run(tmp_path, "one", values={"porosity": 0.40, "porosity_ci95": [0.40 - 0.0392, 0.40 + 0.0392]})
    res = compare(validate({"observables": [_obs(name="porosity", value=0.39, sigma=0.02)]}), load_all([d]))
    assert res["rows"][0]["sigma_sim"] == pytest.approx(0.02, rel=1e-4)
    assert res["rows"][0]["residual"] == pytest.approx(0.01 / np.hypot(0.02, 0.02), rel=1e-4)
    assert "Monte Carlo" in res["rows"][0]["sim_sigma_source"]


def test_curve_misfit_is_localised_and_missing_observables_listed(tmp_path):
    truth = np.cos(np.radians(ALPHA)) ** 2 + 0.1
    sim = truth.copy()
    sim[np.abs(ALPHA) > 60] -= 0.2          # under-predicted at the poles only
    d = make_run(tmp_path, "g", values={"gamma_alpha": {"alpha_deg": ALPHA, "gamma": sim.tolist()}})
    obs = validate({"observables": [
        _obs(name="gamma_alpha", x=ALPHA, y=truth.tolist(), sigma=0.02, units="1/sr"),
        _obs(name="angle_of_repose_deg", test="repose", value=31.0, sigma=1.5, units="deg")]})
    res = compare(obs, load_all([d]))
    loc = res["localisation"]
    assert len(loc) == 2 and all("under-predicted" in s for s in loc)
    assert "[-90, -75]" in loc[0] and "[75, 90]" in loc[1]
    assert res["missing"] == [{"observable": "angle_of_repose_deg [repose sample1]",
                               "reason": "no repose run of sample1"}]


def test_p_value_calibration_on_consistent_data():
    """Data drawn from the model with the stated sigmas fail at the nominal 1 % rate."""
    rng = np.random.default_rng(5)
    runs = [{"id": "m", "kind": "specimen", "sample": "sample1", "values": {"porosity": 0.4,
             "coordination_number": 4.0, "psd_mean_over_dmax": 0.1}, "sigmas": {}, "effects": {}}]
    fails = 0
    for _ in range(3000):
        obs = [_obs(name="porosity", value=0.4 + rng.normal(0, 0.01), sigma=0.01),
               _obs(name="coordination_number", value=4.0 + rng.normal(0, 0.1), sigma=0.1),
               _obs(name="psd_mean_over_dmax", value=0.1 + rng.normal(0, 0.02), sigma=0.02)]
        fails += compare(obs, runs)["fails"]
    assert 0.004 < fails / 3000 < 0.02


def _few_run_nulls(rng, trials, n_sim, n_meas, give_dof):
    """Fail rates of a consistent model: each measurement one draw with the sd of ``n_meas`` other
    draws as its sigma (``sigma_dof`` n_meas - 1 when ``give_dof``), the model ``n_sim`` runs of
    the same law; returns (rate of compare's fails, rate with the raw plug-in residuals)."""
    from scipy import stats
    laws = {"porosity": (0.4, 0.01), "coordination_number": (4.0, 0.1), "psd_mean_over_dmax": (0.1, 0.02)}
    fails = raw_fails = 0
    for _ in range(trials):
        runs = [{"id": f"m{k}", "kind": "specimen", "sample": "sample1", "sigmas": {}, "effects": {},
                 "values": {n: float(rng.normal(mu, s)) for n, (mu, s) in laws.items()}} for k in range(n_sim)]
        obs = []
        for n, (mu, s) in laws.items():
            o = _obs(name=n, value=float(rng.normal(mu, s)), sigma=float(rng.normal(mu, s, n_meas).std(ddof=1)))
            obs.append({**o, "sigma_dof": n_meas - 1} if give_dof else o)
        res = compare(obs, runs)
        fails += res["fails"]
        raw_fails += stats.chi2.sf(sum(r["residual_raw"] ** 2 for r in res["rows"]), 3) < 0.01
    return fails / trials, raw_fails / trials


def test_estimated_sigmas_keep_the_nominal_fail_rate():
    """Sigmas estimated from few runs, plugged in as exact, fail a consistent model far more often
    than 1 %; taken as Student's t (Welch-Satterthwaite dof) they do not. Measured (3000 trials,
    generator seeds 1-3): 2 model runs and measured sigmas from 4 runs fail 0.37-0.47 % (raw plug-in
    11-12.6 %; without sigma_dof 6.3-7.8 %); 4 runs 0.8 % (raw 9.7 %); 8 and 8 runs 1.2 % (raw 4.8 %)."""
    rng = np.random.default_rng(7)
    rate, raw = _few_run_nulls(rng, 1500, n_sim=2, n_meas=4, give_dof=True)
    assert 0.0015 < rate < 0.02 and raw > 0.06
    rate_no_dof, _ = _few_run_nulls(rng, 1500, n_sim=2, n_meas=4, give_dof=False)
    assert rate_no_dof > 0.03        # the measured sigma's own dof matters too


def test_sigma_dof_is_validated_and_written_by_from_runs(tmp_path):
    from scoria.errors import ScoriaInputError
    assert validate({"observables": [_obs(name="porosity", value=0.39, sigma=0.01, sigma_dof=3)]})[0]["sigma_dof"] == 3
    for bad, word in ((0.5, ">= 1"), ("x", "finite"), ([1, 2], "expected 1")):
        with pytest.raises(ScoriaInputError, match="sigma_dof"):
            validate({"observables": [_obs(name="porosity", value=0.39, sigma=0.01, sigma_dof=bad)]})
    from scoria.measurements import from_runs
    dirs = [make_run(tmp_path, f"r{k}", values={"porosity": 0.40 + 0.01 * k}, seed=k) for k in range(3)]
    (o,) = from_runs(dirs, names=["porosity"])
    assert o["sigma_dof"] == 2.0
    (o,) = from_runs(dirs, names=["porosity"], noise=("fraction", 0.01 / 0.41))
    # exact noise of sigma s_e added to a 2-dof sd s: dof 2 (s^2 + s_e^2)^2 / s^4 (Satterthwaite)
    s = np.std([0.40, 0.41, 0.42], ddof=1)
    tot2 = s ** 2 + 0.01 ** 2
    assert o["sigma_dof"] == pytest.approx(2 * tot2 ** 2 / s ** 4, rel=1e-6)


def test_cli_compare_history_watch_the_error_fall(tmp_path):
    meas = str(tmp_path / "m.yaml")
    save_measurements(meas, [_obs(name="porosity", value=0.39, sigma=0.01),
                             _obs(name="gamma_alpha", x=ALPHA, y=[0.2] * len(ALPHA), sigma=0.02, units="1/sr")])
    bad = make_run(tmp_path, "bad", values={"porosity": 0.45, "gamma_alpha": {"alpha_deg": ALPHA, "gamma": [0.3] * 13}},
                   effects={})
    good = make_run(tmp_path, "good", values={"porosity": 0.392, "gamma_alpha": {"alpha_deg": ALPHA, "gamma": [0.2] * 13}},
                    effects={"cohesion": {"strength": 500.0}})
    hist = str(tmp_path / "h.jsonl")
    for run in (bad, good):
        res = _scoria("compare", meas, run, "--out", str(tmp_path / os.path.basename(run) / "cmp"),
                      "--history", hist, cwd=str(tmp_path))
        assert res.returncode == 0, res.stderr
    assert "FAILS" in _scoria("compare", meas, bad, "--out", str(tmp_path / "x"), "--no-history",
                              cwd=str(tmp_path)).stdout
    recs = load_history(hist)
    assert [r["label"] for r in recs] == ["bare linear contact", "cohesion(strength=500)"]
    assert recs[0]["chi2_per_dof"] > 10 > 2 > recs[1]["chi2_per_dof"]
    assert recs[1]["effects"] == {"cohesion": {"strength": 500.0}} and recs[1]["runs"] == ["good"]
    assert os.path.getsize(tmp_path / "good" / "cmp" / "residuals.png") > 5000
    out = json.load(open(tmp_path / "good" / "cmp" / "compare.json"))
    assert out["dof"] == 1 + len(ALPHA)
    res = _scoria("history", hist, "--figure", str(tmp_path / "h.png"), cwd=str(tmp_path))
    assert res.returncode == 0 and os.path.getsize(tmp_path / "h.png") > 5000
    with open(hist, "a") as fh:
        fh.write("{not json\n")
    res = _scoria("history", hist, cwd=str(tmp_path))
    assert res.returncode == 2 and "line 3" in res.stderr


def test_bad_run_folder_is_named(tmp_path):
    meas = str(tmp_path / "m.yaml")
    save_measurements(meas, [_obs(name="porosity", value=0.39, sigma=0.01)])
    os.makedirs(tmp_path / "empty")
    res = _scoria("compare", meas, str(tmp_path / "empty"), "--out", str(tmp_path / "o"), cwd=str(tmp_path))
    assert res.returncode == 2 and "empty" in res.stderr and "meta.yaml" in res.stderr
    assert not os.path.exists(tmp_path / "o") and not os.path.exists(tmp_path / "model_error_history.jsonl")


def test_whole_specimen_coordination_is_read_from_coordination_all(tmp_path):
    d = make_run(tmp_path, "w", values={"coordination_number": 3.5, "coordination_all": {
        "coordination_number": 2.9, "coordination_number_sigma": 0.05}})
    run = load_all([d])[0]
    assert run["values"]["coordination_number_all"] == 2.9 and run["sigmas"]["coordination_number_all"] == 0.05
    assert run["values"]["Gs"] == 1.78          # the model input from meta.yaml params material.Gs
