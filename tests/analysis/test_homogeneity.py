"""Homogeneity: grains per unit area on horizontal planes, expected value, segregation."""
import numpy as np
import pytest

from packings import simple_cubic
from scoria.domain import Box
from scoria.homogeneity import grains_per_area


def test_simple_cubic_counts_and_expected_value():
    r = 1e-3
    c, rad = simple_cubic(10, radius=r)                     # layers at z = 1, 3, ..., 19 mm
    window = Box([0, 0, 0], [20e-3, 20e-3, 20e-3])
    z = np.array([0.5e-3, 1e-3, 4.3e-3, 10.9e-3])           # never on a layer boundary
    h = grains_per_area(c, rad, window, z=z)
    assert h["grains_per_area"] == pytest.approx([100 / 4e-4] * 4)      # one layer of 10 x 10
    h = grains_per_area(c, rad, window, n_planes=400)
    # N_V * mean(D) = 1 / (2r)^3 * 2r = 1 / (4 r^2), as the mean over the planes
    assert h["expected_grains_per_area"] == pytest.approx(1 / (4 * r * r), rel=0.03)
    assert h["mean_grains_per_area"] == pytest.approx(h["expected_grains_per_area"], rel=0.03)
    assert h["z_over_dmin"][0] == 0.0 and h["z_over_dmin"][-1] == pytest.approx(10.0)
    assert abs(h["segregation_slope"]) < 1e-3                           # lattice: flat


def test_window_restricts_grains():
    c, rad = simple_cubic(10, radius=1e-3)
    window = Box([0, 0, 0], [10e-3, 20e-3, 20e-3])           # half the columns, half the area
    h = grains_per_area(c, rad, window, z=[5.5e-3])
    assert h["grains_per_area"] == pytest.approx([50 / 2e-4]) and h["n_grains"] == 500


def _uniform(n, seed, bottom_heavy=False):
    rng = np.random.default_rng(seed)
    c = rng.uniform(0, 1, (n, 3))
    if bottom_heavy:
        c[:, 2] = 1 - np.sqrt(rng.uniform(0, 1, n))           # density 2 (1 - z)
    return c, np.full(n, 0.01)


def test_segregation_index_detects_gradient_and_not_noise():
    window = Box([0, 0, 0], [1, 1, 1])
    c, r = _uniform(20000, 1)
    h = grains_per_area(c, r, window, n_planes=300)
    assert abs(h["segregation_slope"]) < 4 * h["segregation_slope_sigma"]
    lo, hi = h["bottom_top_ratio_ci95"]
    assert lo < 1.0 < hi
    c, r = _uniform(20000, 2, bottom_heavy=True)
    h = grains_per_area(c, r, window, n_planes=300)
    assert h["segregation_slope"] < -10 * h["segregation_slope_sigma"]
    # density 2(1 - z): bottom third (z~0.04..0.35) vs top third (z~0.65..0.96) ~ 1.61/0.39
    assert h["bottom_top_ratio_ci95"][0] > 3.0


def test_slope_sigma_matches_seed_scatter():
    """The grain-resampling sigma must match the scatter over independent specimens."""
    window = Box([0, 0, 0], [1, 1, 1])
    slopes, sigmas = [], []
    for seed in range(30):
        c, r = _uniform(3000, 100 + seed)
        h = grains_per_area(c, r, window, n_planes=150, n_boot=0)
        slopes.append(h["segregation_slope"])
        sigmas.append(h["segregation_slope_sigma"])
    ratio = np.std(slopes, ddof=1) / np.mean(sigmas)
    assert 0.6 < ratio < 1.5, ratio


def test_expected_value_sigma_matches_seed_scatter():
    window = Box([0, 0, 0], [1, 1, 1])
    vals, sig = [], []
    for seed in range(30):
        rng = np.random.default_rng(200 + seed)
        n = rng.poisson(2000)
        c = rng.uniform(0, 1, (n, 3))
        r = rng.uniform(0.005, 0.02, n)
        h = grains_per_area(c, r, window, n_planes=20, n_boot=0)
        vals.append(h["expected_grains_per_area"])
        sig.append(h["expected_grains_per_area_sigma"])
    assert 0.6 < np.std(vals, ddof=1) / np.mean(sig) < 1.5
