"""Readings (scoria.readings): the baseline's packings read with another contact definition, as a
candidate of the diagnosis, checked against a brute-force pair count written independently of
scoria.contacts."""
import json
import os

import numpy as np
import pytest

from scoria.candidates import parse_candidate, plan_tables
from scoria.errors import ScoriaInputError
from scoria.measurements import save_measurements
from scoria.observables import OBSERVABLES
from scoria.readings import CONTACT_OBSERVABLES, read_run
from scoria.runs import load_observables

from model_error_fixtures import run_scoria
from packings import write_run

EDGE = 0.0206        # m, the box around the lattice below


def _pairs_within(c, r, factor):
    """All pairs (i < j) with |x_i - x_j| <= factor (r_i + r_j), by brute force."""
    d = np.linalg.norm(c[:, None, :] - c[None, :, :], axis=2)
    i, j = np.nonzero(np.triu(d <= factor * (r[:, None] + r[None, :]), k=1))
    return i, j


def _packing(seed):
    """A jittered simple cubic lattice (9^3 spheres, spacing 2.2 mm, radii 0.95-1.15 mm, jitter
    +-0.15 mm): some neighbours overlap (the DEM's contacts), many more are within a few % of
    touching, so the count rises smoothly with the tolerance."""
    rng = np.random.default_rng(seed)
    g = np.stack(np.meshgrid(*[np.arange(9)] * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    c = 1.5e-3 + 2.2e-3 * g + rng.uniform(-0.15e-3, 0.15e-3, g.shape)
    return c, rng.uniform(0.95e-3, 1.15e-3, len(g))


def _specimen(root, name, seed):
    """A specimen run folder: spheres, the overlapping pairs as contacts.csv, meta, analysis."""
    c, r = _packing(seed)
    i, j = _pairs_within(c, r, 1.0)
    rows = []
    for a, b in zip(i, j):
        d = np.linalg.norm(c[b] - c[a])
        n = (c[b] - c[a]) / d
        p = c[a] + n * (r[a] + 0.5 * (d - r[a] - r[b]))     # YADE's: the middle of the overlap
        rows.append((a, b, *p, *n, 1.0, 0.0))
    meta = {"format_version": 1, "kind": "specimen", "name": name, "sample": "sample1",
            "profile": "smoke", "seed": seed, "n_spheres": int(len(r)),
            "domain": {"min": [0.0, 0.0, 0.0], "max": [EDGE] * 3},
            "params": {"material": {"Gs": 1.78, "mu_f": 0.7}}, "effects": {}}
    d = write_run(os.path.join(str(root), name), c, r, meta=meta, contacts=rows)
    res = run_scoria("analyze", d, "--points", "20000", "--no-psd", "--no-sensitivity", "--no-figures",
                     "--quiet", "--cmc-edge-fit")
    assert res.returncode == 0, res.stderr
    return d


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("readings")
    return root, [_specimen(root, f"b{s}", s) for s in (1, 2, 3)]


def test_reading_at_zero_is_the_dem_count_and_at_t_the_brute_force_count(runs):
    _, dirs = runs
    run = load_observables(dirs[0])
    at0 = read_run(run, "reading.contact_tolerance", 0.0)
    for key in ("coordination_number", "coordination_number_all", "rattler_fraction", "fabric_anisotropy"):
        assert at0["values"][key] == pytest.approx(run["values"][key], abs=1e-12), key
    c, r = _packing(1)
    at = read_run(run, "reading.contact_tolerance", 0.04)
    i, j = _pairs_within(c, r, 1.04)
    assert at["values"]["coordination_number_all"] == pytest.approx(2 * len(i) / len(r), abs=1e-12)
    assert at["values"]["coordination_number_all"] > 1.5 * run["values"]["coordination_number_all"]
    assert at["values"]["porosity"] == run["values"]["porosity"]        # not a contact measure
    assert at["params"]["reading"] == {"contact_tolerance": 0.04} and at["derived_from"] == run["dir"]
    assert "reading" not in run["params"]                                # the source is untouched
    assert set(CONTACT_OBSERVABLES) <= set(OBSERVABLES)
    stale = {**run, "values": {**run["values"], "coordination_number_no_rattlers": 99.0}}
    fresh = read_run(stale, "reading.contact_tolerance", 0.04)["values"].get("coordination_number_no_rattlers")
    assert fresh != 99.0                       # recomputed or absent, never the source's stale value
    heap = {**run, "kind": "repose", "values": {"angle_of_repose_deg": 33.0}}
    assert read_run(heap, "reading.contact_tolerance", 0.04)["values"] == {"angle_of_repose_deg": 33.0}


def test_reading_candidates_parse_and_refuse_bad_input():
    c = parse_candidate("reading.contact_tolerance=0.004,0.008")[0]
    assert (c.kind, c.levels, c.anchored) == ("reading", [0.004, 0.008], True)
    for text, msg in (("reading.contact_gap=0.1,0.2", "not a reading"),
                      ("reading.contact_tolerance=0.004,0.5", "outside its range"),
                      ("reading.contact_tolerance=0.004", "two or more"),
                      ("reading.contact_tolerance=0.004,0.008@material.mu_f=0.3", "no context")):
        with pytest.raises(ScoriaInputError, match=msg):
            parse_candidate(text)


def _measurements(path, n_c):
    base = {"test": "specimen", "sample": "sample1", "units": "1", "kind": "synthetic", "source": "t"}
    save_measurements(path, [{**base, "name": "coordination_number_all", "value": n_c, "sigma": 0.03}])
    return path


def test_diagnose_finds_the_contact_tolerance_of_the_data_without_simulations(runs, tmp_path):
    """Data = the same kind of packing at fresh seeds counted within T = 0.03: the reading is the
    match, its 95 % interval holds 0.03, no plan row is written for it and no run simulated."""
    root, dirs = runs
    truth = 0.03
    data = []
    for s in (11, 12, 13):
        c, r = _packing(s)
        data.append(2 * len(_pairs_within(c, r, 1 + truth)[0]) / len(r))
    meas = _measurements(str(tmp_path / "meas.yaml"), float(np.mean(data)))
    cand = "reading.contact_tolerance=0.02,0.05"
    res = run_scoria("diagnose", meas, "--baseline", *dirs, "--plan", str(tmp_path / "plan"),
                     "--candidate", cand)
    assert res.returncode == 0, res.stderr
    assert "costs 3 simulations" in res.stdout and "read from the baseline's packings" in res.stdout
    rows = [r for r in open(tmp_path / "plan" / "diagnose_specimen.table").read().splitlines()
            if r and not r.startswith("#")]
    assert len(rows) == 1 + 3 and all(r.split()[0].startswith(("description", "baseline")) for r in rows)
    out = str(tmp_path / "d.json")
    res = run_scoria("diagnose", meas, "--baseline", *dirs, "--candidate", cand, "--out", out)  # no --runs
    assert res.returncode == 0, res.stderr
    d = json.load(open(out))
    assert d["verdict"] == "match", d["message"]
    assert "another reading of the measurement: reading.contact_tolerance" in d["message"]
    top = d["candidates"][0]
    assert top["kind"] == "reading" and top["interval_95"][0] <= truth <= top["interval_95"][1]
    assert d["n_simulations"] == 3 and d["n_read"] == 6


def test_diagnose_rerun_of_a_reading_reads_fresh_runs(runs, tmp_path):
    """--rerun after a reading's match: fresh runs of the baseline's model, read at the fitted
    strength, judged against the measurements (they pass: same world, same truth)."""
    root, dirs = runs
    c, r = _packing(21)
    meas = _measurements(str(tmp_path / "meas.yaml"), 2 * len(_pairs_within(c, r, 1.03)[0]) / len(r))
    fresh = [_specimen(tmp_path, f"f{s}", s) for s in (31, 32)]
    res = run_scoria("diagnose", meas, "--baseline", *dirs, "--runs", *dirs, "--candidate",
                     "reading.contact_tolerance=0.02,0.05", "--rerun", *fresh, "--out", str(tmp_path / "d.json"))
    assert res.returncode == 0, res.stderr
    d = json.load(open(tmp_path / "d.json"))
    assert d["rerun"]["fails"] is False and len(d["rerun"]["runs"]) == 2, d["message"]


def test_a_reading_without_the_packing_exits_2_before_work(runs, tmp_path):
    _, dirs = runs
    lonely = tmp_path / "lonely"
    os.makedirs(lonely / "analysis")
    for rel in ("meta.yaml", "analysis/analysis.json"):
        with open(os.path.join(dirs[0], rel)) as src, open(lonely / rel, "w") as dst:
            dst.write(src.read())
    meas = _measurements(str(tmp_path / "meas.yaml"), 3.0)
    res = run_scoria("diagnose", meas, "--baseline", str(lonely), "--runs", str(lonely),
                     "--candidate", "reading.contact_tolerance=0.02,0.05", "--out", str(tmp_path / "d.json"))
    assert res.returncode == 2 and "has no spheres.txt" in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1 and not os.path.exists(tmp_path / "d.json")


def test_plan_tables_leave_readings_out():
    base = [{"kind": "specimen", "sample": "sample1", "seed": 1, "profile": "smoke", "params": {}, "effects": {}}]
    obs = [{"test": "specimen", "sample": "sample1"}]
    tables, total = plan_tables(obs, base, parse_candidate("reading.contact_tolerance=0.01,0.02"))
    assert total == 1 and "reading" not in tables["specimen"]


def test_compare_reads_the_runs_at_a_reading(runs, tmp_path):
    """compare --reading: the runs read at the data's tolerance pass, the DEM count fails; a bad
    --reading exits 2 in one line before any output."""
    _, dirs = runs
    c, r = _packing(41)
    meas = _measurements(str(tmp_path / "meas.yaml"), 2 * len(_pairs_within(c, r, 1.03)[0]) / len(r))
    hist = str(tmp_path / "h.jsonl")
    plain = run_scoria("compare", meas, *dirs, "--out", str(tmp_path / "c0"), "--history", hist)
    read = run_scoria("compare", meas, *dirs, "--out", str(tmp_path / "c1"), "--history", hist,
                      "--reading", "reading.contact_tolerance=0.03")
    assert plain.returncode == 0 and read.returncode == 0, plain.stderr + read.stderr
    c0, c1 = (json.load(open(tmp_path / n / "compare.json")) for n in ("c0", "c1"))
    assert c0["fails"] and not c1["fails"] and c1["chi2"] < c0["chi2"]
    assert json.loads(open(hist).read().splitlines()[1])["reading"] == {"reading.contact_tolerance": 0.03}
    bad = run_scoria("compare", meas, *dirs, "--out", str(tmp_path / "c2"), "--no-history",
                     "--reading", "reading.contact_tolerance=0.3")
    assert bad.returncode == 2 and "outside its range" in bad.stderr and not os.path.exists(tmp_path / "c2")


def test_a_readings_paired_levels_count_as_its_packings_not_as_more_runs():
    """The levels of a reading are the baseline's packings again: an observable the reading leaves
    alone (porosity) must get the baseline's own term, not a smaller variance from counting the
    same 4 packings 5 times (which made the smoke reading 'worsen' the porosity: 12.4 -> 16.3)."""
    from scoria.diagnose import diagnose_arrays
    rng = np.random.default_rng(5)
    base = np.column_stack([0.444 + rng.normal(0, 0.016, 4), 3.08 + rng.normal(0, 0.2, 4)])
    levels = (0.0025, 0.005, 0.01, 0.02)
    pts = [(t, row + np.array([0.0, 60 * t])) for t in levels for row in base]
    meas, sigma = np.array([0.39, 3.83]), np.array([0.01, 0.1])
    terms = {}
    for replicated in ((), {"reading.contact_tolerance"}):
        res = diagnose_arrays(meas, sigma, ["porosity", "N_c"], base, {"reading.contact_tolerance": pts},
                              {"reading.contact_tolerance": 0.0}, replicated=replicated)
        terms[bool(replicated)] = (res["baseline"]["terms"][0], res["candidates"][0]["terms"][0],
                                   res["candidates"][0]["worsens"])
    b, paired, worsens = terms[True]
    assert paired == pytest.approx(b, rel=0.05) and worsens == []
    assert terms[False][1] > 1.1 * terms[False][0]         # what counting 20 runs did
