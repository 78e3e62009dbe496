"""Measurements files: the shipped paper.yaml, validation messages, from-runs statistics."""
import os

import numpy as np
import pytest
import yaml

from scoria.errors import ScoriaInputError
from scoria.measurements import (from_runs, load_measurements, parse_noise, save_measurements, sd_ratio_range,
                                 validate)

from model_error_fixtures import make_run, run_scoria as _scoria

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PAPER = os.path.join(ROOT, "params", "measurements", "paper.yaml")


def test_paper_file_holds_what_the_paper_reports():
    obs = {(o["name"], o["test"], o["sample"]): o for o in load_measurements(PAPER)}
    ar = obs[("angle_of_repose_deg", "repose", "sample1")]
    assert (ar["value"], ar["kind"]) == (31.0, "laboratory") and 1.0 <= ar["sigma"] <= 2.0
    assert obs[("Gs", "specimen", "sample1")]["value"] == 1.78
    for sample, nc, psd in (("sample1", 3.83, 0.15), ("sample2", 4.27, 0.012)):
        assert obs[("porosity", "specimen", sample)]["value"] == 0.39
        assert obs[("coordination_number", "specimen", sample)]["value"] == nc
        assert obs[("psd_mean_over_dmax", "specimen", sample)]["value"] == psd
        assert obs[("porosity", "specimen", sample)]["kind"] == "reference_simulation"
        assert all(len(str(o["source"])) > 20 for o in obs.values())   # every sigma is argued


@pytest.mark.parametrize("sample", ["sample1", "sample2"])
def test_paper_gsd_is_the_params_sieve_curve(sample):
    path = os.path.join(ROOT, "params", "samples", f"{sample}.yaml")
    if not os.path.exists(path):
        pytest.skip("params/samples not committed yet")
    gsd = yaml.safe_load(open(path))["gsd"]
    obs = [o for o in load_measurements(PAPER) if o["name"] == "gsd" and o["sample"] == sample][0]
    assert obs["x"] == pytest.approx(gsd["sieve_mm"]) and obs["y"] == pytest.approx(gsd["passing_percent"])


def _write(tmp_path, text):
    p = tmp_path / "m.yaml"
    p.write_text(text)
    return str(p)


GOOD = """format_version: 1
observables:
  - {name: porosity, test: specimen, sample: sample1, value: 0.4, sigma: 0.01, units: "1", kind: laboratory, source: x}
"""


@pytest.mark.parametrize("edit, expect", [
    (("sigma: 0.01", "sigma: -1"), ["observables[1] (porosity)", "(line 4)", "'sigma'"]),
    (("units: \"1\", ", ""), ["observables[1] (porosity)", "field 'units' is missing"]),
    (("name: porosity", "name: porosty"), ["observables[1]", "'name'", "porosty", "known:"]),
    (("test: specimen", "test: triaxial"), ["'test'", "triaxial"]),
    (("value: 0.4", "value: high"), ["'value'", "not a finite number"]),
    (("kind: laboratory", "kind: guess"), ["'kind'", "guess"]),
])
def test_validation_names_file_line_entry_and_field(tmp_path, edit, expect):
    text = GOOD + GOOD.split("\n", 2)[2].replace("sample1", "sample2").replace(*edit)
    path = _write(tmp_path, text)
    with pytest.raises(ScoriaInputError) as exc:
        load_measurements(path)
    msg = str(exc.value)
    assert path in msg
    for part in expect:
        assert part in msg


def test_curve_and_duplicate_errors(tmp_path):
    bad_curve = GOOD + "  - {name: gamma_alpha, test: specimen, sample: s, x: [0, 1, 2], y: [1, 2], " \
                       "sigma: 0.1, units: 1/sr, kind: laboratory, source: x}\n"
    with pytest.raises(ScoriaInputError, match=r"observables\[1\] \(gamma_alpha\).*'y'.*2 points.*3"):
        load_measurements(_write(tmp_path, bad_curve))
    with pytest.raises(ScoriaInputError, match="duplicate of observables\\[0\\]"):
        load_measurements(_write(tmp_path, GOOD + GOOD.split("\n", 2)[2]))
    with pytest.raises(ScoriaInputError, match=r"\(line \d+\): not valid YAML"):
        load_measurements(_write(tmp_path, GOOD + "  - {name: [unclosed\n"))


def test_cli_bad_file_one_line_exit_2(tmp_path):
    path = _write(tmp_path, GOOD.replace("sigma: 0.01", "sigma: 0"))
    res = _scoria("measurements", "check", path)
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "sigma" in lines[0] and path in lines[0]


def _runs(tmp_path, porosities, nc=None, ci=None):
    dirs = []
    for k, n in enumerate(porosities):
        v = {"porosity": n, "coordination_number": 4.0 + 0.1 * k,
             "gamma_alpha": {"alpha_deg": [-90, 0, 90], "gamma": [0.1, 0.2 + 0.01 * k, 0.1]}}
        if ci:
            v["porosity_ci95"] = [n - ci, n + ci]
        dirs.append(make_run(tmp_path, f"r{k}", values=v, seed=k))
    return dirs


def test_from_runs_mean_and_seed_scatter(tmp_path):
    ns = [0.40, 0.42, 0.47]
    skipped = []
    obs = {o["name"]: o for o in from_runs(_runs(tmp_path, ns), skipped=skipped)}
    assert obs["porosity"]["value"] == pytest.approx(np.mean(ns))
    assert obs["porosity"]["sigma"] == pytest.approx(np.std(ns, ddof=1))
    assert obs["coordination_number"]["sigma"] == pytest.approx(0.1)
    # the gamma curve's ends are identical in every run: no scatter, so it is left out and said so
    assert "gamma_alpha" not in obs and any("gamma_alpha" in s for s in skipped)
    with pytest.raises(ScoriaInputError, match="gamma_alpha.*no uncertainty"):
        from_runs(_runs(tmp_path, ns), names=["gamma_alpha"])
    g = from_runs(_runs(tmp_path, ns), names=["gamma_alpha"], noise=parse_noise("0.1"))[0]
    assert g["sigma"][1] == pytest.approx(np.hypot(0.01, 0.1 * g["y"][1] * 0 + 0.1 * 0.21), rel=1e-6)
    out = str(tmp_path / "synthetic.yaml")
    save_measurements(out, list(obs.values()))
    assert load_measurements(out)[0]["value"] == pytest.approx(np.mean(ns))


def test_from_runs_single_run_uses_mc_interval_else_refuses(tmp_path):
    one = _runs(tmp_path / "a", [0.4], ci=0.0196)
    o = from_runs(one, names=["porosity"])[0]
    assert o["sigma"] == pytest.approx(0.01, rel=1e-3)
    with pytest.raises(ScoriaInputError, match="coordination_number.*no uncertainty.*--noise-from"):
        from_runs(one, names=["coordination_number"])


def test_noise_has_the_requested_size_and_is_seeded(tmp_path):
    dirs = _runs(tmp_path, [0.40, 0.41])
    draws = np.array([from_runs(dirs, noise=parse_noise("0.05"), seed=s, names=["porosity"])[0]["value"]
                      for s in range(300)])
    assert abs(draws.mean() - 0.405) < 4 * 0.05 * 0.405 / np.sqrt(300)
    assert np.std(draws) == pytest.approx(0.05 * 0.405, rel=0.15)
    again = from_runs(dirs, noise=parse_noise("0.05"), seed=7, names=["porosity"])[0]["value"]
    assert again == draws[7]
    ref = from_runs(dirs, noise=parse_noise(PAPER), seed=1, names=["porosity"])[0]
    assert ref["sigma"] == pytest.approx(np.hypot(0.01, np.std([0.40, 0.41], ddof=1)))


def test_cli_from_runs_roundtrip(tmp_path):
    dirs = _runs(tmp_path, [0.40, 0.42, 0.44])
    out = str(tmp_path / "syn.yaml")
    res = _scoria("measurements", "from-runs", *dirs, "--out", out, "--observables",
                  "porosity,coordination_number", "--noise-from", "0.02", "--seed", "3")
    assert res.returncode == 0, res.stderr
    obs = load_measurements(out)
    assert {o["name"] for o in obs} == {"porosity", "coordination_number"}
    assert all(o["kind"] == "synthetic" for o in obs)
    assert validate(yaml.safe_load(open(out)), out)
    # three runs: the sd has 2 dof, and the command says how loose that is (chi^2 quantiles)
    lo, hi = sd_ratio_range(3)
    assert f"seed sd of 3 runs (2 dof): 90 % of such sds lie within {lo:.2f}-{hi:.2f} x" in res.stdout
    assert all("seed sd of 3 runs" in o["source"] for o in obs)


def test_sd_ratio_range_is_the_spread_of_sample_sds(tmp_path):
    rng = np.random.default_rng(3)
    for n in (2, 4):
        ratio = rng.normal(0, 1, (20000, n)).std(axis=1, ddof=1)
        lo, hi = sd_ratio_range(n)
        assert np.mean((ratio >= lo) & (ratio <= hi)) == pytest.approx(0.90, abs=0.01)
    notes = []
    from_runs(_runs(tmp_path, [0.40, 0.42, 0.44, 0.41]), names=["porosity"], notes=notes)
    assert notes == []
