"""F3V / intrusion / CLI of the pore size distribution (scoria.psd, scoria psd)."""
import json
import os
import sys
from types import SimpleNamespace

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))
from packings import simple_cubic, write_run  # noqa: E402

from scoria.cli import main  # noqa: E402
from scoria.domain import Box  # noqa: E402
from scoria.errors import ScoriaInputError  # noqa: E402
from scoria.psd import analyze_psd, distribution  # noqa: E402

R = 1e-3


def sc_packing(n=7):
    c, r = simple_cubic(n, R)
    return SimpleNamespace(centres=c, radii=r, dmin=2 * R, dmax=2 * R, name="sc", sample=None, meta={})


@pytest.fixture(scope="module")
def sc_result():
    # cmc faces on planes of sphere centres (x = 3R, 11R): they cut the throats of the
    # boundary cells, never a cavity, so above the throat nothing is reachable from outside.
    return analyze_psd(sc_packing(), Box([3 * R] * 3, [11 * R] * 3), n_points=6000, seed=1,
                       progress=False)


def test_sc_distribution_limits(sc_result):
    p = np.asarray(sc_result["psd"]["p"])
    F = np.asarray(sc_result["psd"]["F3V"])
    assert p.max() == pytest.approx(2 * (np.sqrt(3) - 1) * R, rel=1e-6)
    assert F[-1] == 1.0 and F[0] == 0.0
    assert np.all(np.diff(F) >= 0)
    # porosity of SC = 1 - pi/6 (binomial 95 % interval)
    lo, hi = sc_result["psd_porosity_ci95"]
    assert lo < 1 - np.pi / 6 < hi
    lo, hi = sc_result["psd_mean_ci95"]
    assert lo <= sc_result["psd_mean"] <= hi
    assert sc_result["psd_mean_over_dmax"] == pytest.approx(sc_result["psd_mean"] / (2 * R))


def test_sc_intrusion_exact_below_throat_and_above_caps(sc_result):
    p = np.asarray(sc_result["intrusion"]["p"])
    V = np.asarray(sc_result["intrusion"]["volume_fraction"])
    acc = 1 - np.asarray(sc_result["psd"]["F3V"])
    assert np.all(V <= acc + 1e-12)                         # never above the accessible part
    throat = 2 * (np.sqrt(2) - 1) * R
    below = p < throat * (1 - 1e-6)
    assert np.array_equal(V[below], acc[below])             # every cavity connected
    # Above 2 * R/2 no ball centred outside the cmc crosses a face (rho(d) > d needs d < R/2):
    # the intruded fraction is exactly 0, the deficit exactly 1 - F3V.
    above = p > 1.0 * R * (1 + 1e-6)
    assert np.all(V[above] == 0.0) and np.any(acc[above] > 0.2)


def test_distribution_and_density():
    P = np.array([1.0, 2.0, 2.0, 4.0])
    F, f = distribution(P, np.array([0.0, 1.0, 2.0, 3.0, 4.0]))
    assert F.tolist() == [0.0, 0.25, 0.75, 0.75, 1.0]
    # f3V = dF3V/dp by central differences: its integral telescopes to F(4) - F(0) = 1
    assert np.sum(0.5 * (f[1:] + f[:-1])) == pytest.approx(1.0, abs=0.2)


def test_no_void_is_an_error():
    pk = SimpleNamespace(centres=np.zeros((1, 3)), radii=np.array([1.0]), dmin=2.0, dmax=2.0,
                         name="solid", sample=None, meta={})
    with pytest.raises(ScoriaInputError, match="porosity 0"):
        analyze_psd(pk, Box([-0.1] * 3, [0.1] * 3), n_points=100, progress=False)


def test_too_few_points_is_an_error():
    with pytest.raises(ScoriaInputError, match="at least"):
        analyze_psd(sc_packing(4), Box([3 * R] * 3, [5 * R] * 3), n_points=10, progress=False)


def test_overlap_warning():
    c, r = simple_cubic(4, R)
    c = c * 0.9                                             # 10 % overlap of the radius
    pk = SimpleNamespace(centres=c, radii=r, dmin=2 * R, dmax=2 * R, name="ov", sample=None, meta={})
    with pytest.warns(UserWarning, match="overlap"):
        res = analyze_psd(pk, Box([2.5 * R] * 3, [4.5 * R] * 3), n_points=200, progress=False)
    assert res["psd_max_overlap"] == pytest.approx(0.2, rel=1e-6)


def test_cli_writes_json_and_figures(tmp_path, capsys):
    c, r = simple_cubic(8, R)
    run = write_run(str(tmp_path / "sc"), c, r, meta={
        "name": "sc", "sample": "sample1",
        "gsd_target": {"sieve_mm": [1.0, 2.0, 4.0], "passing_percent": [0.0, 50.0, 100.0]}})
    out = tmp_path / "out"
    code = main(["psd", run, "--points", "3000", "--cmc-edge-m", str(4 * R), "--out", str(out), "--quiet"])
    assert code == 0
    res = json.loads((out / "analysis.json").read_text())
    for key in ("psd", "psd_mean_over_dmax", "psd_median_over_dmax", "intrusion"):
        assert key in res
    assert len(res["psd"]["p"]) == len(res["psd"]["F3V"]) == len(res["psd"]["f3V"])
    for name in ("psd_F3V.png", "psd_f3V.png", "psd_gsd.png"):
        assert (out / name).stat().st_size > 1000
    assert not [p for p in os.listdir(tmp_path) if p.endswith(".part")]


def test_cli_bad_input_exit_2(tmp_path, capsys):
    code = main(["psd", str(tmp_path / "missing"), "--out", str(tmp_path / "o")])
    assert code == 2
    assert "missing" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()
