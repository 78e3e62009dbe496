"""Porosity (MC and exact), S3 and sigma_n against analytic cases."""
import math

import numpy as np
import pytest
from scipy import integrate

from packings import fcc, random_polydisperse, simple_cubic, single_sphere
from scoria.domain import Box
from scoria.porosity import (SphereCover, disc_rect_area, lens_volume, porosity_exact,
                             porosity_mc, sigma_n_empirical, sigma_n_formula,
                             specific_surface, sphere_box_volumes, tile_cubes, wilson_interval)


def _brute_sphere_box(c, r, box):
    """Reference: nested adaptive quadrature of the chord length (slow, independent)."""
    def area(z):
        rho2 = r * r - (z - c[2]) ** 2
        if rho2 <= 0:
            return 0.0

        def chord(x):
            h = math.sqrt(max(rho2 - (x - c[0]) ** 2, 0.0))
            return max(0.0, min(box.hi[1], c[1] + h) - max(box.lo[1], c[1] - h))
        rho = math.sqrt(rho2)
        a, b = max(box.lo[0], c[0] - rho), min(box.hi[0], c[0] + rho)
        return integrate.quad(chord, a, b, epsabs=1e-14, epsrel=1e-11, limit=100)[0] if b > a else 0.0
    za, zb = max(box.lo[2], c[2] - r), min(box.hi[2], c[2] + r)
    return integrate.quad(area, za, zb, epsabs=1e-14, epsrel=1e-11, limit=100)[0]


def test_sphere_box_closed_forms():
    r = 1.0
    big = Box([-5, -5, -5], [5, 5, 5])
    assert sphere_box_volumes([[0, 0, 0]], [r], big)[0] == pytest.approx(4 / 3 * math.pi, rel=1e-13)
    octant = sphere_box_volumes([[0, 0, 0]], [r], Box([0, 0, 0], [2, 2, 2]))[0]
    assert octant == pytest.approx(math.pi / 6, rel=1e-12)
    quarter = sphere_box_volumes([[0, 0, 0]], [r], Box([0, 0, -2], [2, 2, 2]))[0]
    assert quarter == pytest.approx(math.pi / 3, rel=1e-12)
    for h in (0.05, 0.3, 1.0, 1.7):                       # spherical caps, cut along each axis
        cap = math.pi * h * h * (3 * r - h) / 3
        for axis in range(3):
            lo = np.full(3, -2.0)
            lo[axis] = r - h
            assert sphere_box_volumes([[0, 0, 0]], [r], Box(lo, [2, 2, 2]))[0] == pytest.approx(cap, rel=1e-11)
    assert sphere_box_volumes([[5, 5, 5]], [r], Box([0, 0, 0], [1, 1, 1]))[0] == 0.0


@pytest.mark.parametrize("seed", range(4))
def test_sphere_box_against_quadrature(seed):
    rng = np.random.default_rng(seed)
    box = Box([0, 0, 0], [1.0, 0.8, 0.6])
    c = rng.uniform(-0.2, 1.0, 3)
    r = rng.uniform(0.2, 0.6)
    v = sphere_box_volumes([c], [r], box)[0]
    assert v == pytest.approx(_brute_sphere_box(c, r, box), rel=1e-9, abs=1e-15)


def test_disc_rect_area():
    assert disc_rect_area(-2, 2, -2, 2, 1.0) == pytest.approx(math.pi)
    assert disc_rect_area(0, 2, -2, 2, 1.0) == pytest.approx(math.pi / 2)
    assert disc_rect_area(-0.5, 0.5, -0.5, 0.5, 1.0) == pytest.approx(1.0)   # square inside disc
    assert disc_rect_area(1.5, 2, -2, 2, 1.0) == 0.0


def test_lattice_porosity_exact():
    c, r = simple_cubic(6, radius=1e-3)                    # 12 mm cube, spacing 2 mm
    cube = Box([2e-3] * 3, [10e-3] * 3)                    # 4 whole unit cells, aligned
    assert porosity_exact(c, r, cube) == pytest.approx(1 - math.pi / 6, rel=1e-11)
    shifted = Box([2.7e-3] * 3, [8.7e-3] * 3)              # spheres cut by the faces
    assert porosity_exact(c, r, shifted) == pytest.approx(1 - math.pi / 6, rel=1e-11)
    c, r = fcc(4, radius=1e-3)
    a = 2 * math.sqrt(2) * 1e-3
    cube = Box([a] * 3, [3 * a] * 3)
    assert porosity_exact(c, r, cube) == pytest.approx(1 - math.pi / (3 * math.sqrt(2)), rel=1e-11)


def test_single_sphere_in_cube():
    c, r = single_sphere((0.5, 0.5, 0.5), 0.3)
    box = Box([0, 0, 0], [1, 1, 1])
    exact = 1 - 4 / 3 * math.pi * 0.027
    assert porosity_exact(c, r, box) == pytest.approx(exact, rel=1e-13)
    res = porosity_mc(c, r, box, 400_000, seed=3, progress=False)
    lo, hi = res["porosity_ci95"]
    assert lo < exact < hi and hi - lo < 0.004


def test_mc_matches_pointwise_bruteforce_polydisperse():
    """SphereCover must be exact for polydisperse spheres, including the case where the
    nearest centre is not the covering sphere."""
    rng = np.random.default_rng(7)
    c = rng.uniform(0, 1, (300, 3))
    r = np.exp(rng.uniform(np.log(0.01), np.log(0.15), 300))
    box = Box([0.1] * 3, [0.9] * 3)
    pts = box.lo + rng.random((20000, 3)) * box.size
    d2 = ((pts[:, None, :] - c[None]) ** 2).sum(-1)
    truth = np.any(d2 < r * r, axis=1)
    nearest = d2.argmin(axis=1)
    by_nearest = d2[np.arange(len(pts)), nearest] < r[nearest] ** 2
    nearest_not_cover = np.any(truth & ~by_nearest)
    assert nearest_not_cover                             # the trap is present in the data
    for cell in (None, 0.02, 0.3):
        assert np.array_equal(SphereCover(c, r, box, cell=cell).covered(pts), truth)


def test_mc_coverage_200_repetitions():
    """The 95 % interval must contain the exact value in >= 90 % of 200 seeded runs."""
    c, r = random_polydisperse(60, [0, 0, 0], [1, 1, 1], 0.05, 0.15, seed=2)
    box = Box([0.15] * 3, [0.85] * 3)
    exact = porosity_exact(c, r, box)                     # no overlaps: exact = union
    cover = SphereCover(c, r, box)
    inside = 0
    for seed in range(200):
        lo, hi = porosity_mc(c, r, box, 2000, seed=seed, progress=False, cover=cover)["porosity_ci95"]
        inside += lo <= exact <= hi
    assert inside >= 180, inside


def test_mc_seed_reproducible_and_progress(capsys):
    c, r = simple_cubic(4)
    box = Box([1e-3] * 3, [7e-3] * 3)
    a = porosity_mc(c, r, box, 30000, seed=5, chunk=7000, progress=True)
    b = porosity_mc(c, r, box, 30000, seed=5, chunk=7000, progress=False)
    assert a == b
    assert "porosity (Monte Carlo): done" in capsys.readouterr().err


def test_overlap_correction_matches_mc():
    """Two overlapping spheres: exact minus lens volume = union = MC."""
    c = np.array([[0.4, 0.5, 0.5], [0.6, 0.5, 0.5]])
    r = np.array([0.15, 0.15])
    box = Box([0, 0, 0], [1, 1, 1])
    lens = lens_volume(0.15, 0.15, 0.2)
    h = 0.1                                               # two caps of height 0.05
    assert lens == pytest.approx(2 * math.pi * (h / 2) ** 2 * (3 * 0.15 - h / 2) / 3, rel=1e-12)
    plain = porosity_exact(c, r, box)
    corrected = porosity_exact(c, r, box, overlap_pairs=([0], [1]))
    assert corrected - plain == pytest.approx(lens, rel=1e-12)
    mc = porosity_mc(c, r, box, 1_000_000, seed=0, progress=False)
    assert abs(mc["porosity"] - corrected) < 4 * mc["porosity_sigma"]      # 4 sigma: not flaky
    assert abs(mc["porosity"] - plain) > 8 * mc["porosity_sigma"]          # the overlap is seen


def test_wilson_interval():
    lo, hi = wilson_interval(50, 100)
    assert lo == pytest.approx(0.4038, abs=1e-4) and hi == pytest.approx(0.5962, abs=1e-4)


def test_specific_surface_and_sigma_formula():
    assert specific_surface([1e-3, 1e-3]) == pytest.approx(3000.0)
    assert specific_surface([1e-3, 2e-3]) == pytest.approx(3 * 5e-6 / 9e-9)
    # hand computation: n = 0.4, S3 = 3000 /m (D = 2 mm), a = 24 mm
    # a S3 / (4 n (1-n)) = 72 / 0.96 = 75; 75^-1.5 = 1.5396e-3; 1.4 sqrt(0.24) = 0.68586
    assert sigma_n_formula(0.4, 3000.0, 0.024) == pytest.approx(0.68586 * 1.5396e-3, rel=1e-4)
    assert sigma_n_formula(0.4, 3000.0, 0.048) < sigma_n_formula(0.4, 3000.0, 0.024)


def test_tiling_and_sigma_empirical_lattice():
    c, r = simple_cubic(10, radius=1e-3)                    # 20 mm
    region = Box([1e-3] * 3, [19e-3] * 3)
    cubes = tile_cubes(region, 4e-3)
    assert len(cubes) == 64
    # cubes of two whole lattice cells aligned with the lattice: every porosity is 1 - pi/6
    res = sigma_n_empirical(c, r, Box([2e-3] * 3, [18e-3] * 3), 4e-3)
    assert res["n_cubes"] == 64 and res["sigma_n"] < 1e-10
    assert res["mean"] == pytest.approx(1 - math.pi / 6, rel=1e-10)
    # off-lattice cube edge: the porosities scatter
    assert sigma_n_empirical(c, r, region, 3.3e-3)["sigma_n"] > 1e-3
    assert sigma_n_empirical(c, r, region, 15e-3)["sigma_n"] is None      # only one fits


def test_benchmark_script_small_run(capsys):
    """The benchmark runs and its three classifiers agree point by point (small sizes)."""
    import importlib.util
    import os
    path = os.path.join(os.path.dirname(__file__), os.pardir, os.pardir, "analysis", "benchmarks", "bench_porosity.py")
    spec = importlib.util.spec_from_file_location("bench_porosity", path)
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    assert bench.main(["--points", "1e5", "--spheres", "3000", "--baseline-points", "3000"]) == 0
    out = capsys.readouterr().out
    assert "identical classification of 3000 points: yes" in out and "points/s" in out
