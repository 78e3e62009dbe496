"""`scoria analyze` end to end on synthetic folders: JSON contract, figures, bad input."""
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from packings import simple_cubic, write_run
from scoria import cli

REQUIRED = ["porosity", "porosity_ci95", "porosity_exact", "S3", "sigma_n_formula",
            "sigma_n_empirical", "cmc_edge", "cmc_centre", "cmc_edge_over_dmax",
            "coordination_number", "coordination_number_no_rattlers",
            "coordination_number_with_walls", "gamma_alpha", "fabric_anisotropy",
            "homogeneity", "gsd", "n_spheres", "n_contacts"]
FAST = ["--points", "20000", "--sensitivity-points", "2000", "--no-psd", "--quiet"]


@pytest.fixture(scope="module")
def lattice_run(tmp_path_factory):
    c, r = simple_cubic(12, radius=1e-3)                  # 24 mm cube, Dmin = Dmax = 2 mm
    meta = {"name": "sc12", "sample": "lattice", "kind": "specimen",
            "domain": {"min": [0.0, 0.0, 0.0], "max": [0.024, 0.024, 0.024]},
            "gsd_target": {"sieve_mm": [1.5, 2.0, 2.5], "passing_percent": [0.0, 50.0, 100.0]}}
    return write_run(tmp_path_factory.mktemp("runs") / "sc12", c, r, meta=meta)


def test_analyze_lattice_json_and_figures(lattice_run, tmp_path, capsys):
    out = tmp_path / "out"
    assert cli.main(["analyze", str(lattice_run), "--cmc-edge", "4", "--out", str(out)] + FAST) == 0
    res = json.loads((out / "analysis.json").read_text())
    for key in REQUIRED:
        assert key in res, key
    # cmc = 8 mm centred at 12 mm: four whole lattice cells
    assert res["cmc_edge"] == pytest.approx(0.008) and res["cmc_centre"] == pytest.approx([0.012] * 3)
    assert res["porosity_exact"] == pytest.approx(1 - math.pi / 6, rel=1e-10)
    lo, hi = res["porosity_ci95"]
    assert lo < res["porosity"] < hi and hi - lo < 0.015
    assert abs(res["porosity"] - (1 - math.pi / 6)) < 4 * res["porosity_sigma"]
    assert res["S3"] == pytest.approx(3000.0)
    assert res["coordination_number"] == 6.0 and res["coordination_number_no_rattlers"] == 6.0
    assert res["coordination_all"]["coordination_number"] == pytest.approx(2 * res["n_contacts"] / res["n_spheres"])
    g = res["gamma_alpha"]
    edges = np.radians(g["alpha_edges_deg"])
    assert np.sum(np.asarray(g["gamma"]) * np.diff(np.sin(edges))) == pytest.approx(1.0, abs=1e-9)
    nonzero = [a for a, v in zip(g["alpha_deg"], g["gamma"]) if v > 0]
    assert nonzero == pytest.approx([-85.0, -5.0, 5.0, 85.0])      # axes only
    assert res["gsd"]["passing_sim"] == [0.0, 0.0, 100.0]         # all D = 2 mm: pass 2.5 only
    assert res["gsd"]["max_deviation_percent"] == pytest.approx(50.0)
    # sub-cubes of 8 mm tiling the 16 mm usable region: 8 cubes, lattice-aligned? (offset 4 mm)
    assert res["sigma_n_empirical_n_cubes"] == 8
    sens = res["cmc_sensitivity"]
    assert sens["a_over_dmax"] == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]
    assert sens["porosity_exact"][1] == pytest.approx(1 - math.pi / 6)      # 4 mm: whole cells
    assert res["homogeneity"]["expected_grains_per_area"] == pytest.approx(1 / 4e-6, rel=0.02)
    for f in ["fig08_gsd.png", "fig09_porosity_vs_cmc.png", "fig10_sigma_n_vs_cmc.png",
              "fig11_homogeneity.png", "fig13_gamma_alpha.png"]:
        assert (out / f).stat().st_size > 10000, f
    table = capsys.readouterr().out
    assert "porosity n (MC)" in table and "95 % CI" in table and "1/m" in table
    assert not [p for p in os.listdir(tmp_path) if p.endswith(".part")]


def test_cmc_too_large_is_one_clear_error(lattice_run, tmp_path, capsys):
    out = tmp_path / "o"
    assert cli.main(["analyze", str(lattice_run), "--out", str(out)] + FAST) == 2   # 12 Dmax = 24 mm
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "largest cube that fits there is 0.016 m" in err[0]
    assert not out.exists()


@pytest.mark.parametrize("bad, message", [
    ("spheres", "spheres.txt:3: not a number"),
    ("nan", "spheres.txt:2: non-finite"),
    ("contacts", "contacts.csv:2: id2 = 99 names no sphere"),
    ("missing", "run folder not found"),
])
def test_bad_input_exit_2_no_output(tmp_path, capsys, bad, message):
    run = tmp_path / "bad"
    c, r = simple_cubic(3)
    if bad == "spheres":
        write_run(run, c, r)
        lines = (run / "spheres.txt").read_text().splitlines()
        lines[2] = "0.001 oops 0.001 0.001"
        (run / "spheres.txt").write_text("\n".join(lines) + "\n")
    elif bad == "nan":
        write_run(run, c, r)
        (run / "spheres.txt").write_text("#format x_y_z_r\n0 0 0 nan\n")
    elif bad == "contacts":
        write_run(run, c, r, contacts=[(0, 99, 0, 0, 0, 1, 0, 0, 1, 0)])
    out = tmp_path / "out"
    assert cli.main(["analyze", str(run), "--out", str(out)] + FAST) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err
    assert not out.exists()


def test_interrupt_leaves_nothing(lattice_run, tmp_path, monkeypatch):
    import scoria.analyze as an

    def boom(*a, **k):
        raise KeyboardInterrupt
    monkeypatch.setattr(an, "grains_per_area", boom)         # interrupt mid-analysis
    out = tmp_path / "out"
    assert cli.main(["analyze", str(lattice_run), "--cmc-edge", "4", "--out", str(out)] + FAST) == 130
    assert not out.exists() and os.listdir(tmp_path) == []


def test_existing_output_replaced_only_when_complete(lattice_run, tmp_path, monkeypatch):
    out = tmp_path / "out"
    out.mkdir()
    (out / "analysis.json").write_text('{"old": true}')
    import scoria.analyze as an
    monkeypatch.setattr(an, "grains_per_area", lambda *a, **k: (_ for _ in ()).throw(KeyboardInterrupt))
    cli.main(["analyze", str(lattice_run), "--cmc-edge", "4", "--out", str(out)] + FAST)
    assert json.loads((out / "analysis.json").read_text()) == {"old": True}


def test_psd_is_called_or_reported(lattice_run, tmp_path):
    out = tmp_path / "out"
    args = ["analyze", str(lattice_run), "--cmc-edge", "4", "--out", str(out), "--points", "5000",
            "--no-sensitivity", "--no-figures", "--psd-points", "2000", "--quiet"]
    assert cli.main(args) == 0
    res = json.loads((out / "analysis.json").read_text())
    try:
        import scoria.psd  # noqa: F401
    except ImportError:
        assert "psd_skipped" in res
    else:
        assert "psd" in res and "psd_mean_over_dmax" in res


def test_help_explains_every_option():
    out = subprocess.run([sys.executable, "-m", "scoria", "analyze", "--help"],
                         capture_output=True, text=True, check=True).stdout
    for opt in ["--points", "--seed", "--cmc-edge", "--cmc-edge-m", "--cmc-centre", "--domain",
                "--contact-tolerance", "--out", "--no-psd", "--psd-points", "--no-figures"]:
        assert opt in out


def _report(argv):
    """`scoria report` through its own parser, returning the error message instead of printing it."""
    import argparse

    from scoria.commands import report
    from scoria.errors import ScoriaInputError
    parser = argparse.ArgumentParser()
    report.register(parser.add_subparsers())
    args = parser.parse_args(["report"] + argv)
    try:
        return args.func(args)
    except ScoriaInputError as exc:
        return str(exc)


def test_report_overlays_two_runs(lattice_run, tmp_path, capsys):
    c, r = simple_cubic(12, radius=0.5e-3)
    other = write_run(tmp_path / "small", c, r, meta={"name": "sc_small", "sample": "sample2",
                      "domain": {"min": [0, 0, 0], "max": [0.012, 0.012, 0.012]}})
    a1, a2 = tmp_path / "a1", tmp_path / "a2"
    assert cli.main(["analyze", str(lattice_run), "--cmc-edge", "4", "--out", str(a1)] + FAST) == 0
    assert cli.main(["analyze", str(other), "--cmc-edge", "4", "--out", str(a2)] + FAST) == 0
    capsys.readouterr()
    assert _report([str(a1), str(a2), "--out", str(tmp_path / "rep")]) == 0
    out = capsys.readouterr().out
    assert "sc12" in out and "sc_small" in out and "porosity n (95 % CI)" in out
    assert len(list((tmp_path / "rep").glob("fig*.png"))) == 5
    (tmp_path / "broken").mkdir()
    (tmp_path / "broken" / "analysis.json").write_text("{\n  oops")
    msg = _report([str(tmp_path / "broken"), "--out", str(tmp_path / "rep2")])
    assert "analysis.json:2: not valid JSON" in msg and not (tmp_path / "rep2").exists()


def test_representative_size_criterion():
    from scoria.analyze import representative_size
    rows = {"a_over_dmax": [2, 4, 6, 8, 10, 12],
            "porosity": [0.45, 0.41, 0.395, 0.392, 0.389, 0.390],
            "sigma_n_formula": [0.02, 0.008, 0.004, 0.003, 0.002, 0.001]}
    # |n - 0.390| <= 0.01 from a = 6 on, sigma <= 0.005 from 6 on
    assert representative_size(rows) == 6
    rows["porosity"][3] = 0.41                                   # a late excursion resets it
    assert representative_size(rows) == 10
    rows["sigma_n_formula"][4] = 0.006
    assert representative_size(rows) == 12


def test_default_study_sizes():
    from scoria.analyze import default_sizes
    assert default_sizes(2.2) == [0.5, 1.0, 1.5, 2.0]
    assert default_sizes(9.9) == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
    big = default_sizes(40.0)
    assert len(big) == 16 and big[0] == 1.0 and big[-1] == 40.0


def test_cmc_edge_fit_takes_the_largest_cube_keeping_the_margin(lattice_run, tmp_path, capsys):
    # 24 mm domain, Dmin = Dmax = 2 mm: 12 Dmax does not fit; the largest cube keeping
    # l = 2 Dmin = 4 mm from every face is 24 - 2 * 4 = 16 mm.
    assert cli.main(["analyze", str(lattice_run), "--out", str(tmp_path / "a")] + FAST) == 2
    assert "does not fit" in capsys.readouterr().err and not (tmp_path / "a").exists()
    out = tmp_path / "fit"
    assert cli.main(["analyze", str(lattice_run), "--cmc-edge-fit", "--out", str(out)] + FAST) == 0
    res = json.loads((out / "analysis.json").read_text())
    assert res["cmc_edge"] == pytest.approx(0.016, rel=1e-12)
    assert res["cmc_centre"] == pytest.approx([0.012] * 3)


def test_report_draws_fig14_when_the_runs_have_a_psd(lattice_run, tmp_path, capsys):
    fast_with_psd = [a for a in FAST if a != "--no-psd"] + ["--psd-points", "300"]
    a1 = tmp_path / "a1"
    assert cli.main(["analyze", str(lattice_run), "--cmc-edge", "4", "--out", str(a1)] + fast_with_psd) == 0
    assert cli.main(["report", str(a1), "--out", str(tmp_path / "rep")]) == 0
    assert (tmp_path / "rep" / "fig14_psd.png").stat().st_size > 10_000
