"""The optional numba kernels (the compiled twins in scoria.psd's modules) against the numpy
reference path.

Both paths run the same search; they may differ only by rounding, so every P(x) must agree
to 1e-9 Dmin (relative) and the builds must find the same vertices. Skipped without numba
(Debian's python3); the fallback itself is checked by running the numpy path in a process
where numba is switched off.
"""
import os
import subprocess
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))
from packings import FINNEY, fcc, simple_cubic  # noqa: E402
from test_psd_opening import cap_terms, power_law_rsa, random_void_points, rsa_packing  # noqa: E402

from scoria.psd import BallSet, Opening, SolidDistance, _numba, apollonius_vertices, caps_cover  # noqa: E402
from scoria.psd._balls import GridBalls  # noqa: E402
from scoria.psd._solid import GridSolid  # noqa: E402
from scoria.psd._through import _uncovered_direction, _uncovered_direction_jit  # noqa: E402

needs_numba = pytest.mark.skipif(not _numba.AVAILABLE, reason="numba not installed")
TOL_DMIN = 1e-9


def both_paths(c, r, x, skip_through=True):
    """P(x) of the numpy and the numba path (each with its own build), and Dmin."""
    P = []
    for fast in (False, True):
        op = Opening(c, r, numba=fast, skip_through=skip_through)
        assert op.fast is fast
        P.append(op.diameters(x)[0])
    return P[0], P[1], 2 * r.min()


def near_surface_points(op, c, r, lo, hi, n, seed):
    """Void points at 1e-6 to 0.1 radii from the surfaces of spheres centred in [lo, hi]:
    there H is the small difference of terms ~1e7 times bigger, the candidate formulas are
    ill-conditioned and which of the tied terms of a candidate is the maximum is decided by
    rounding (a kernel that rounds differently from the numpy path differs at 25 of 6,000
    such points of the ratio-22 packing, by up to 3.6e-6 Dmin, and at none of 2,000 random
    ones)."""
    rng = np.random.default_rng(seed)
    inner = np.nonzero(np.all((c > lo) & (c < hi), axis=1))[0]
    i = rng.choice(inner, 4 * n)
    u = rng.normal(size=(len(i), 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    x = c[i] + (r[i] * (1 + 10 ** rng.uniform(-6, -1, len(i))))[:, None] * u
    return x[op.solid.rho(x) > 0][:n]


def assert_same(P0, P1, dmin):
    d = np.abs(P1 - P0) / dmin
    assert d.max() <= TOL_DMIN, (int(np.sum(d > TOL_DMIN)), float(d.max()))


@needs_numba
@pytest.mark.parametrize("skip_through", [True, False])
def test_simple_cubic_and_fcc_agree(skip_through):
    c, r = simple_cubic(5, 1.0)
    x = np.concatenate([[[4.0, 4, 4], [4.0, 4, 3.0], [4.3, 3.8, 4.1]],
                        random_void_points(Opening(c, r, numba=False), [2.5] * 3, [7.5] * 3, 400, 1)])
    P0, P1, dmin = both_paths(c, r, x, skip_through)
    assert P1[0] / 2 == pytest.approx(np.sqrt(3) - 1, abs=1e-9)
    assert P1[1] / 2 == pytest.approx(0.5, abs=1e-9)
    assert_same(P0, P1, dmin)
    c, r = fcc(4, 1.0)
    a = 2 * np.sqrt(2)
    x = np.concatenate([np.array([[1.5, 1.5, 1.5], [1.75, 1.75, 1.75]]) * a,
                        random_void_points(Opening(c, r, numba=False), [a] * 3, [3 * a] * 3, 400, 2)])
    P0, P1, dmin = both_paths(c, r, x, skip_through)
    assert P1[0] / 2 == pytest.approx(np.sqrt(2) - 1, abs=1e-9)
    assert P1[1] / 2 == pytest.approx(np.sqrt(1.5) - 1, abs=1e-9)
    assert_same(P0, P1, dmin)


@needs_numba
def test_spherical_cavity_agrees():
    c, r = simple_cubic(5, 1.0)
    mid = np.all(c == 5.0, axis=1)
    c, r = c[~mid], r[~mid]
    x = random_void_points(Opening(c, r, numba=False), [3.0] * 3, [7.0] * 3, 400, seed=4)
    P0, P1, dmin = both_paths(c, r, x)
    assert P1.max() == pytest.approx(2.0, abs=1e-9)
    assert_same(P0, P1, dmin)


@needs_numba
@pytest.mark.parametrize("skip_through", [True, False])
def test_ratio_22_polydisperse_agrees(skip_through):
    """The benchmark's radius law (ratio 22): many points need the certificate's re-polish,
    some the 32 / 96 neighbour retries; without the skip, B runs on every point."""
    c, r = power_law_rsa(1500, 75.0, 0.425, 9.5, 5)
    lo, hi = c.min(axis=0) + 0.25 * np.ptp(c, axis=0), c.max(axis=0) - 0.25 * np.ptp(c, axis=0)
    op = Opening(c, r, numba=False)
    x = np.concatenate([random_void_points(op, lo, hi, 2000, seed=5),
                        near_surface_points(op, c, r, lo, hi, 6000, seed=3)])
    P0, P1, dmin = both_paths(c, r, x, skip_through)
    assert_same(P0, P1, dmin)


@needs_numba
def test_small_uniform_polydisperse_agrees():
    c, r = rsa_packing(320, 10.0, 0.4, 1.4, 1)
    x = random_void_points(Opening(c, r, numba=False), [2.5] * 3, [7.5] * 3, 600, seed=1)
    P0, P1, dmin = both_paths(c, r, x)
    assert_same(P0, P1, dmin)


@needs_numba
@pytest.mark.skipif(not os.path.isfile(FINNEY), reason="Finney data set not available")
def test_finney_packing_agrees():
    from scoria.io import read_spheres
    c, r = read_spheres(FINNEY)
    c = c - c.mean(axis=0)
    rng = np.random.default_rng(7)
    x = rng.uniform(-0.008, 0.008, (6000, 3))
    x = x[SolidDistance(c, r).rho(x) > 0][:2000]
    op = Opening(c, r, numba=False)
    x = np.concatenate([x, near_surface_points(op, c, r, [-0.008] * 3, [0.008] * 3, 2000, seed=7)])
    P0, P1, dmin = both_paths(c, r, x)
    assert_same(P0, P1, dmin)


@needs_numba
def test_apollonius_build_agrees():
    """Same vertices (to rounding), same local maxima, in the same order."""
    c, r = power_law_rsa(1500, 75.0, 0.425, 9.5, 6)
    solid = SolidDistance(c, r)
    C0, R0, M0 = apollonius_vertices(solid)
    C1, R1, M1 = apollonius_vertices(solid, fast=True)
    assert len(R0) == len(R1) and np.array_equal(M0, M1)
    assert np.abs(C1 - C0).max() <= 1e-9 * r.min() and np.abs(R1 - R0).max() <= 1e-9 * r.min()


@needs_numba
def test_cap_kernels_agree():
    """caps_cover and the uncovered direction, at levels around the minimum of H (where the
    answer flips), on the terms of random points of a ratio-22 packing."""
    a, b, c, r, x = cap_terms(400, 16)
    op = Opening(c, r, numba=False)
    s = op.diameters(x)[0] / 2
    for f in (0.9, 0.99, 0.999999, 1.000001, 1.01):
        level = f * 0.5 / s
        assert np.array_equal(caps_cover(a, b, level), caps_cover(a, b, level, fast=True)), f
        _, H0 = _uncovered_direction(a, b, level)
        _, H1 = _uncovered_direction_jit(a, b, level, 1e-12)
        found0, found1 = H0 <= level * (1 + 1e-12), H1 <= level * (1 + 1e-12)
        assert np.array_equal(found0, found1), f


def test_switch(monkeypatch):
    monkeypatch.setenv("SCORIA_NO_NUMBA", "1")
    assert _numba.enabled() is False
    assert Opening(*simple_cubic(3, 1.0)).fast is False
    monkeypatch.setenv("SCORIA_NO_NUMBA", "0")
    assert _numba.enabled() is _numba.AVAILABLE
    assert _numba.enabled(False) is False
    monkeypatch.setattr(_numba, "AVAILABLE", False)
    assert _numba.enabled() is False
    with pytest.raises(RuntimeError):
        _numba.enabled(True)


def test_numpy_fallback_without_numba(tmp_path):
    """With numba unimportable (as under Debian's python3) the package still computes P(x)."""
    (tmp_path / "numba.py").write_text("raise ImportError('no numba here')\n")
    analysis = os.path.join(os.path.dirname(__file__), os.pardir, os.pardir, "analysis")
    code = ("import numpy as np\n"
            "from scoria.psd import Opening, _numba\n"
            "assert not _numba.AVAILABLE\n"
            "c = np.array([[x, y, z] for x in (0, 2) for y in (0, 2) for z in (0, 2)], float)\n"
            "op = Opening(c, np.ones(8))\n"
            "assert not op.fast\n"
            "print(round(float(op.diameters(np.array([[1.0, 1.0, 1.0]]))[0][0]), 6))\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), analysis]))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "1.464102"


@needs_numba
def test_grid_queries_agree_with_the_k_d_trees():
    """The compiled rho (cell grids) gives the k-d trees' exact rho bitwise, near and far
    from the packing, and the compiled containment query the BallSet's values."""
    c, r = power_law_rsa(1500, 75.0, 0.425, 9.5, 6)
    kd, grid = SolidDistance(c, r), GridSolid(c, r)
    rng = np.random.default_rng(2)
    x = np.concatenate([rng.uniform(-40, 115, (3000, 3)), rng.uniform(20, 55, (3000, 3))])
    assert np.array_equal(kd.rho(x), grid.rho(x))
    grid.compiled_nearest = True                   # as in the point loop
    for k in (16, 32, 96):
        assert np.array_equal(kd.nearest(x, k), grid.nearest(x, k)), k
    op = Opening(c, r, numba=False)
    balls = op.vertices
    gb = GridBalls(balls)
    y = np.concatenate([x, op.vertex_centres + rng.normal(size=op.vertex_centres.shape) * 0.05])
    v0, i0 = balls.max_containing(y)
    v1, i1 = gb.max_containing(y)
    assert np.array_equal(v0, v1)
    hit = i1 >= 0
    assert np.all(np.linalg.norm(y[hit] - balls.centres[i1[hit]], axis=1)
                  <= balls.radii[i1[hit]] * (1 + 1e-12))
    # a set with balls bigger than the grid's limit (4 cells) goes partly to the k-d classes
    big = BallSet(np.concatenate([balls.centres, [[37.0, 37, 37]]]),
                  np.concatenate([balls.radii, [30.0]]))
    assert np.array_equal(big.max_containing(y)[0], GridBalls(big).max_containing(y)[0])
