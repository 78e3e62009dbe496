"""GSD check: passing by mass, D10/D30/D60, Cu, Cc, deviation."""
import numpy as np
import pytest

from scoria.errors import ScoriaInputError
from scoria.gsd import characteristic_sizes, gsd_check, passing_percent


def test_passing_percent_by_mass():
    d = np.array([1.0, 2.0, 2.0, 4.0])                       # masses 1, 8, 8, 64
    assert passing_percent(d, [1.0, 1.5, 3.0, 5.0]).tolist() == pytest.approx(
        [0.0, 100 / 81, 1700 / 81, 100.0])


def test_characteristic_sizes_loglinear():
    sieves = [1, 2, 4, 8, 16]
    passing = [5, 15, 40, 80, 100]
    cs = characteristic_sizes(sieves, passing)
    # D10 between 1 (5 %) and 2 (15 %): halfway in log -> sqrt(2)
    assert cs["D10"] == pytest.approx(np.sqrt(2))
    assert cs["D30"] == pytest.approx(2 * 2 ** (15 / 25))
    assert cs["D60"] == pytest.approx(4 * 2 ** 0.5)
    assert cs["Cu"] == pytest.approx(cs["D60"] / cs["D10"])
    assert cs["Cc"] == pytest.approx(cs["D30"] ** 2 / (cs["D10"] * cs["D60"]))
    assert characteristic_sizes([2, 4], [50, 100])["D10"] is None      # below the finest sieve


def test_gsd_check_against_target_from_itself():
    rng = np.random.default_rng(0)
    radii = np.exp(rng.uniform(np.log(1e-3), np.log(9e-3), 20000))
    sieves = [2, 4, 6, 9, 12, 15, 19]
    target = passing_percent(2000 * radii, sieves)
    res = gsd_check(radii, {"sieve_mm": sieves, "passing_percent": target.tolist()}, n_boot=50)
    assert res["max_deviation_percent"] < 1e-9
    assert res["Cu"] == pytest.approx(res["Cu_target"]) and res["Cc"] == pytest.approx(res["Cc_target"])
    lo, hi = np.asarray(res["passing_sim_ci95"])
    assert np.all(lo <= np.asarray(res["passing_sim"]) + 1e-9) and np.all(hi >= np.asarray(res["passing_sim"]) - 1e-9)
    shifted = gsd_check(radii * 1.2, {"sieve_mm": sieves, "passing_percent": target.tolist()}, n_boot=0)
    assert shifted["max_deviation_percent"] > 5 and shifted["sim"]["D60_mm"] > res["sim"]["D60_mm"]


def test_gsd_skip_and_bad_target():
    assert "skipped" in gsd_check([1e-3], None)
    with pytest.raises(ScoriaInputError, match="gsd_target"):
        gsd_check([1e-3], {"sieve_mm": [1, 2], "passing_percent": [50]})


def test_cu_interval_covers_the_population_value():
    """Cu of a finite sample scatters; its bootstrap interval should cover the value of a
    much larger sample from the same distribution."""
    rng = np.random.default_rng(5)
    sieves = [1, 2, 3, 4, 6, 8, 10, 14, 19]
    population = np.exp(rng.uniform(np.log(0.5e-3), np.log(9.5e-3), 400000))
    target = passing_percent(2000 * population, sieves).tolist()
    res = gsd_check(population[:3000], {"sieve_mm": sieves, "passing_percent": target}, n_boot=200)
    lo, hi = res["Cu_ci95"]
    assert lo <= res["Cu_target"] <= hi and hi > lo
