"""Opening diameters P(x) against analytic holes and brute force over candidate centres.

Brute force (independent of scoria.psd): candidate centres g on a fine grid of
spacing h with exact rho(g). Every grid ball B(g, rho(g)) is a void ball, so
``lo(x) = max {rho(g) : |g - x| <= rho(g)}`` is a rigorous lower bound of P(x)/2; and the
grid node nearest to the optimal centre is within e = h sqrt(3)/2 of it, so
``hi(x) = max {rho(g) + e : |g - x| <= rho(g) + 2 e}`` is a rigorous upper bound.
"""
import os
import sys

import numpy as np
import pytest
from scipy.spatial import cKDTree

sys.path.insert(0, os.path.dirname(__file__))
from packings import fcc, simple_cubic  # noqa: E402

from scoria.psd import Opening, SolidDistance  # noqa: E402


def brute_force_bounds(centres, radii, x, lo_box, hi_box, h):
    solid = SolidDistance(centres, radii)
    axes = [np.arange(lo_box[i], hi_box[i] + h / 2, h) for i in range(3)]
    g = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)
    rg = np.maximum(np.min(np.linalg.norm(g[:, None] - centres[None], axis=2) - radii[None], axis=1), 0) \
        if len(centres) < 40 else np.maximum(solid.rho(g), 0)
    keep = rg > 0
    g, rg = g[keep], rg[keep]
    e = h * np.sqrt(3) / 2
    tree = cKDTree(g)
    lo = np.zeros(len(x))
    hi = np.zeros(len(x))
    for i, xi in enumerate(x):
        ii = tree.query_ball_point(xi, rg.max() + 2 * e)
        d = np.linalg.norm(g[ii] - xi, axis=1)
        r = rg[ii]
        lo[i] = r[d <= r].max(initial=0.0)
        hi[i] = (r[d <= r + 2 * e] + e).max(initial=0.0)
    return lo, hi


def random_void_points(op, lo, hi, n, seed=0):
    rng = np.random.default_rng(seed)
    x = rng.uniform(lo, hi, (20 * n, 3))
    return x[op.solid.rho(x) > 0][:n]


def test_simple_cubic_largest_hole_and_throat():
    c, r = simple_cubic(5, 1.0)
    op = Opening(c, r)
    P = op.diameters(np.array([[4.0, 4, 4], [4.0, 4, 3.0], [4.3, 3.8, 4.1]]))[0]
    assert P[0] / 2 == pytest.approx(np.sqrt(3) - 1, abs=1e-9)        # cube centre
    assert P[2] / 2 == pytest.approx(np.sqrt(3) - 1, abs=1e-9)        # inside the hole ball
    # the throat centre (face of the cell) is not inside the cavity ball (it reaches
    # 1 - (sqrt3 - 1) short): the best ball through it, centred 1/2 off the face, has r = 1/2
    assert P[1] / 2 == pytest.approx(0.5, abs=1e-9)


def test_simple_cubic_matches_brute_force():
    c, r = simple_cubic(4, 1.0)
    op = Opening(c, r)
    x = random_void_points(op, [2.0, 2, 2], [6.0, 6, 6], 150, seed=1)
    P = op.diameters(x)[0] / 2
    lo, hi = brute_force_bounds(c, r, x, [1.0] * 3, [7.0] * 3, 0.05)
    assert np.all(P >= lo - 1e-9), (lo - P).max()
    assert np.all(P <= hi + 1e-9), (P - hi).max()
    assert P.max() <= np.sqrt(3) - 1 + 1e-9


def test_fcc_octahedral_and_tetrahedral_holes():
    c, r = fcc(4, 1.0)
    op = Opening(c, r)
    a = 2 * np.sqrt(2)
    x = np.array([[1.5, 1.5, 1.5], [1.5, 1.0, 1.0], [1.75, 1.75, 1.75], [1.25, 1.25, 1.75]]) * a
    P = op.diameters(x)[0] / 2
    assert P[0] == pytest.approx(np.sqrt(2) - 1, abs=1e-9)           # octahedral (body centre)
    assert P[1] == pytest.approx(np.sqrt(2) - 1, abs=1e-9)           # octahedral (edge centre)
    assert P[2] == pytest.approx(np.sqrt(1.5) - 1, abs=1e-9)         # tetrahedral
    assert P[3] == pytest.approx(np.sqrt(1.5) - 1, abs=1e-9)


def test_single_spherical_cavity():
    """SC lattice with its middle sphere removed: a cavity ball of radius 2R - R = R."""
    c, r = simple_cubic(5, 1.0)
    mid = np.all(c == 5.0, axis=1)
    c, r = c[~mid], r[~mid]
    op = Opening(c, r)
    rng = np.random.default_rng(3)
    u = rng.normal(size=(200, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    inside = 5.0 + u * rng.uniform(0, 0.999, (200, 1))
    P_in = op.diameters(inside)[0]
    assert np.allclose(P_in, 2.0, atol=1e-9)
    x = random_void_points(op, [3.0] * 3, [7.0] * 3, 300, seed=4)
    P = op.diameters(x)[0]
    assert P.max() <= 2.0 + 1e-9
    assert np.all(P[np.linalg.norm(x - 5.0, axis=1) < 1.0] == pytest.approx(2.0))


def rsa_packing(n_target, edge, r_min, r_max, seed):
    rng = np.random.default_rng(seed)
    radii = np.sort(rng.uniform(r_min, r_max, n_target))[::-1]
    cs, rs = [], []
    for rad in radii:
        for _ in range(300):
            p = rng.uniform(0, edge, 3)
            if not cs or np.all(np.linalg.norm(np.asarray(cs) - p, axis=1) >= np.asarray(rs) + rad):
                cs.append(p)
                rs.append(rad)
                break
    return np.asarray(cs), np.asarray(rs)


@pytest.mark.parametrize("seed", [1, 2])
def test_random_polydisperse_matches_brute_force(seed):
    c, r = rsa_packing(320, 10.0, 0.4, 1.4, seed)
    op = Opening(c, r)
    x = random_void_points(op, [3.5] * 3, [6.5] * 3, 200, seed=seed)
    P = op.diameters(x)[0] / 2
    lo, hi = brute_force_bounds(c, r, x, [1.5] * 3, [8.5] * 3, 0.05)
    assert np.all(P >= lo - 1e-9), (lo - P).max()
    assert np.all(P <= hi + 1e-9), (P - hi).max()


def test_every_ball_is_certified():
    c, r = rsa_packing(200, 8.0, 0.3, 1.2, 5)
    op = Opening(c, r)
    x = random_void_points(op, [2.5] * 3, [5.5] * 3, 300, seed=5)
    P, centre, rad = op.diameters(x)
    exact = op.solid.rho(centre)
    assert np.all(exact >= rad * (1 - 1e-8))                          # void ball
    assert np.all(np.linalg.norm(centre - x, axis=1) <= rad * (1 + 1e-8))   # containing x
    assert np.all(P >= 2 * op.solid.rho(x) - 1e-12)


def test_tangent_balls_closed_form_touches_all_four():
    """Cramer's-rule tangent balls: both solutions externally tangent to the 4 spheres."""
    from scoria.psd import tangent_balls
    rng = np.random.default_rng(7)
    C = rng.uniform(0, 4, (500, 4, 3))
    R = rng.uniform(0.2, 1.5, (500, 4))
    c1, r1, c2, r2 = tangent_balls(C, R, both=True)
    n_found = 0
    for c, r in ((c1, r1), (c2, r2)):
        ok = np.isfinite(r)
        n_found += ok.sum()
        gap = np.linalg.norm(c[ok][:, None] - C[ok], axis=2) - R[ok] - r[ok][:, None]
        assert np.abs(gap).max() <= 1e-8 * (1 + r[ok].max())
    assert n_found > 300
    cs, rs = tangent_balls(C, R)                  # the smallest positive one
    both = np.where(np.isnan(r1), np.inf, r1), np.where(np.isnan(r2), np.inf, r2)
    want = np.minimum(*both)
    fin = np.isfinite(want)
    assert np.allclose(rs[fin], want[fin]) and np.all(np.isnan(rs[~fin]))


def test_hull_weights_are_barycentric():
    from scoria.psd._geometry import _hull_weights
    rng = np.random.default_rng(8)
    n = rng.normal(size=(400, 4, 3))
    n /= np.linalg.norm(n, axis=2, keepdims=True)
    lam, ok = _hull_weights(n)
    assert ok.all()
    assert np.allclose(lam.sum(axis=1), 1.0)
    assert np.allclose(np.einsum("mk,mkd->md", lam, n), 0.0, atol=1e-9)
    # origin inside <=> on the inner side of every face (independent test)
    inside = np.ones(len(n), bool)
    for k in range(4):
        f = np.delete(n, k, axis=1)
        nrm = np.cross(f[:, 1] - f[:, 0], f[:, 2] - f[:, 0])
        side_o = np.einsum("md,md->m", nrm, -f[:, 0])
        side_v = np.einsum("md,md->m", nrm, n[:, k] - f[:, 0])
        inside &= side_o * side_v > 0
    assert np.array_equal(inside, np.all(lam >= 0, axis=1))
    assert 0 < inside.sum() < len(n)


def test_ballset_matches_brute_force_with_huge_outside_balls():
    """Containment queries against all pairs, with the kind of balls a packing's hull makes
    (few, enormous, centred far outside) next to many small ones."""
    from scoria.psd import BallSet
    rng = np.random.default_rng(9)
    small_c = rng.uniform(0, 10, (3000, 3))
    small_r = rng.uniform(0.05, 1.5, 3000)
    far_dir = rng.normal(size=(40, 3))
    far_dir /= np.linalg.norm(far_dir, axis=1, keepdims=True)
    far_r = 10.0 ** rng.uniform(1, 4, 40)
    far_c = 5.0 + far_dir * (far_r + rng.uniform(-3, 1, 40))[:, None]   # some reach into the box
    c = np.concatenate([small_c, far_c])
    r = np.concatenate([small_r, far_r])
    balls = BallSet(c, r)
    for pts in (rng.uniform(2, 8, (700, 3)), rng.uniform(-2, 12, (700, 3))):
        best, arg = balls.max_containing(pts)
        d = np.linalg.norm(pts[:, None] - c[None], axis=2)
        want = np.where(d <= r * (1 + 1e-12), r, -np.inf).max(axis=1)
        assert np.array_equal(best, want)
        hit = arg >= 0
        assert np.all(np.linalg.norm(pts[hit] - c[arg[hit]], axis=1) <= r[arg[hit]] * (1 + 1e-12))
    assert np.any(best > 10)                                            # the far balls mattered


def test_two_threads_give_the_same_diameters():
    c, r = rsa_packing(200, 8.0, 0.3, 1.2, 6)
    op1 = Opening(c, r)
    op2 = Opening(c, r, workers=2)
    assert np.array_equal(op1.vertex_radii, op2.vertex_radii)
    x = random_void_points(op1, [2.5] * 3, [5.5] * 3, 300, seed=6)
    from scoria.psd import _opening
    chunk, _opening.CHUNK = _opening.CHUNK, 64                         # several chunks per thread
    try:
        assert np.array_equal(op1.diameters(x)[0], op2.diameters(x)[0])
    finally:
        _opening.CHUNK = chunk


def test_wide_polydisperse_power_law_matches_brute_force():
    """Radius ratio 10 with many small spheres (like the benchmark's n(r) ~ r^-2): vertex
    balls far from Delaunay duality, hull balls, the r_limit cut; against brute force."""
    rng = np.random.default_rng(11)
    u = rng.uniform(size=900)
    radii = np.sort(1.0 / (1.0 / 0.25 - u * (1.0 / 0.25 - 1.0 / 2.5)))[::-1]   # n(r) ~ r^-2
    cs, rs = [], []
    for rad in radii:
        for _ in range(200):
            p = rng.uniform(0, 10.0, 3)
            if not cs or np.all(np.linalg.norm(np.asarray(cs) - p, axis=1) >= np.asarray(rs) + rad):
                cs.append(p)
                rs.append(rad)
                break
    c, r = np.asarray(cs), np.asarray(rs)
    op = Opening(c, r)
    assert op.vertex_radii.max() <= np.linalg.norm(c.max(axis=0) - c.min(axis=0))
    x = random_void_points(op, [3.5] * 3, [6.5] * 3, 200, seed=11)
    P = op.diameters(x)[0] / 2
    lo, hi = brute_force_bounds(c, r, x, [1.5] * 3, [8.5] * 3, 0.05)
    assert np.all(P >= lo - 1e-9), (lo - P).max()
    assert np.all(P <= hi + 1e-9), (P - hi).max()


def test_cospherical_centres_eight_cube_corners():
    """Equal spheres whose centres are all on one sphere: the lifted points of the regular
    triangulation share a hyperplane (qhull's degenerate case)."""
    c = np.array([[x, y, z] for x in (0, 2) for y in (0, 2) for z in (0, 2)], float)
    op = Opening(c, np.ones(8))
    P = op.diameters(np.array([[1.0, 1.0, 1.0], [1.2, 0.9, 1.1]]))[0]
    assert P == pytest.approx(2 * (np.sqrt(3) - 1), abs=1e-9)




def dense_direction_lower_bound(solid, x, n_dirs=2000, k=24):
    """Independent rigorous lower bound of P(x)/2 by balls through x: for each of ``n_dirs``
    quasi-uniform directions u, the largest ball through x centred on the ray x + s u that
    avoids the ``k`` nearest spheres (s = 1 / (2 max_i (a_i + b_i . u)), inversion about x),
    kept only where the exact rho of the whole packing certifies it void."""
    i = np.arange(n_dirs) + 0.5
    z = 1.0 - 2.0 * i / n_dirs
    phi = np.pi * (1.0 + 5 ** 0.5) * i
    dirs = np.stack([np.sqrt(1 - z * z) * np.cos(phi), np.sqrt(1 - z * z) * np.sin(phi), z], 1)
    nb = solid.nearest(x, k)
    best = np.zeros(len(x))
    for s0 in range(0, len(x), 64):
        sl = slice(s0, s0 + 64)
        d = solid.centres[nb[sl]] - x[sl, None]
        rr = solid.radii[nb[sl]]
        p = np.einsum("nkd,nkd->nk", d, d) - rr * rr
        H = (rr / p)[:, None, :] + np.einsum("md,nkd->nmk", dirs, d / p[..., None])
        H = H.max(axis=2)
        for top in np.argsort(H, axis=1)[:, :3].T:             # the 3 best directions
            h = H[np.arange(len(H)), top]
            s = np.where(h > 0, 0.5 / np.maximum(h, 1e-300), 0.0)
            ok = solid.rho(x[sl] + s[:, None] * dirs[top]) >= s * (1 - 1e-9)
            best[sl] = np.maximum(best[sl], np.where(ok, s, 0.0))
    return best


def power_law_rsa(n, edge, r_min, r_max, seed, tries=60):
    """Random sequential addition, largest first, radii with n(r) ~ r^-2 (the benchmark's
    law): vectorised over the spheres placed so far."""
    rng = np.random.default_rng(seed)
    u = rng.uniform(size=n)
    radii = np.sort(1.0 / (1.0 / r_min - u * (1.0 / r_min - 1.0 / r_max)))[::-1]
    cs, rs = np.empty((0, 3)), np.empty(0)
    for rad in radii:
        p = rng.uniform(rad, edge - rad, (tries, 3))
        if len(cs):
            gap = np.linalg.norm(p[:, None] - cs[None], axis=2) - rs[None] - rad
            free = np.nonzero(gap.min(axis=1) >= 0)[0]
            if not free.size:
                continue
            p = p[free]
        cs = np.vstack([cs, p[:1]])
        rs = np.append(rs, rad)
    return cs, rs


@pytest.mark.parametrize("r_min,r_max,n,edge,seed", [(0.425, 9.5, 1500, 75.0, 5),   # ratio 22
                                                    (0.425, 9.5, 1500, 75.0, 6)])
def test_ball_through_point_is_globally_optimal(r_min, r_max, n, edge, seed):
    """No point's P(x) falls short of the best certified ball through x over 2,000
    directions (an independent lower bound): the direction search must find the global
    minimum of H, not a local one. Without the certification (commit 187b20a) 6 and 4 of
    the 1,500 points of the two ratio-22 packings fell short, by up to 0.49 Dmin."""
    c, r = power_law_rsa(n, edge, r_min, r_max, seed)
    op = Opening(c, r)
    lo, hi = c.min(axis=0) + 0.25 * np.ptp(c, axis=0), c.max(axis=0) - 0.25 * np.ptp(c, axis=0)
    x = random_void_points(op, lo, hi, 1500, seed=seed)
    P = op.diameters(x)[0] / 2
    ref = dense_direction_lower_bound(op.solid, x)
    short = (ref - P) / (2 * r.min())
    assert np.sum(short > 1e-9) == 0, (np.sum(short > 1e-9), short.max())


def cap_terms(n_points, k):
    """Terms a (n, k), b (n, k, 3) of H for random void points of a small ratio-22 packing
    (with the packing (c, r) and the points x)."""
    from scoria.psd._through import _inverted
    c, r = power_law_rsa(300, 30.0, 0.425, 9.5, 8)
    solid = SolidDistance(c, r)
    rng = np.random.default_rng(8)
    x = rng.uniform(8, 22, (4000, 3))
    x = x[solid.rho(x) > 0][:n_points]
    a, b = _inverted(solid, x, solid.nearest(x, k))
    return a, b, c, r, x


def test_caps_cover_against_dense_directions():
    """caps_cover(level) proves min_u H(u) >= level: it must say True below the minimum of H
    over 20,000 directions (minus the grid's error) and False above it."""
    from scoria.psd import caps_cover, fibonacci_directions
    a, b, _, _, x = cap_terms(300, 8)
    dirs = fibonacci_directions(20000)
    Hmin = np.array([(a[i][None] + dirs @ b[i].T).max(axis=1).min() for i in range(len(x))])
    # the grid's spacing (~0.025 rad) bounds how far below the grid minimum the true one is
    grid_err = 0.03 * np.sqrt(np.einsum("nkd,nkd->nk", b, b)).max(axis=1)
    below = caps_cover(a, b, Hmin - grid_err)
    above = caps_cover(a, b, Hmin * 1.001)
    assert not above.any()                         # never claims a cover the grid disproves
    assert below.mean() > 0.9, below.mean()        # and proves it where it holds


@pytest.mark.parametrize("seed", [5])
def test_skipping_the_ball_through_x_changes_nothing(seed):
    """The fast path (skip the search for the ball through x where the caps of the
    neighbours prove it cannot beat the best ball found) gives the same P as the full
    search on a ratio-22 packing, and does skip (else this test would test nothing). With
    the bound weakened by 3 % (level x 0.97) 114 of the 1,500 points change, by up to
    0.28 Dmin."""
    c, r = power_law_rsa(1500, 75.0, 0.425, 9.5, seed)
    op = Opening(c, r, skip_through=True)
    lo, hi = c.min(axis=0) + 0.25 * np.ptp(c, axis=0), c.max(axis=0) - 0.25 * np.ptp(c, axis=0)
    x = random_void_points(op, lo, hi, 1500, seed=seed)
    P_fast = op.diameters(x)[0]
    assert op.n_skipped > 0.1 * len(x), op.n_skipped
    op.skip_through = False
    P_full = op.diameters(x)[0]
    diff = np.abs(P_fast - P_full) / (2 * r.min())
    assert diff.max() <= 1e-9, (np.sum(diff > 1e-9), diff.max())


def test_apollonius_enumeration_returns_empty_local_maxima():
    """The enumeration of the Apollonius vertices returns empty local maxima of rho (brute
    force over all spheres of a ratio-22 packing: empty, tangent to >= 4, no uphill step);
    on the simple cubic lattice it finds the 4^3 cube centres of a 5^3 lattice, all of
    radius sqrt(3) - 1."""
    from scoria.psd import apollonius_vertices
    c, r = simple_cubic(5, 1.0)
    C, R, mx = apollonius_vertices(SolidDistance(c, r))
    assert mx.sum() == 64 and np.allclose(R[mx], np.sqrt(3) - 1)
    c, r = power_law_rsa(1500, 75.0, 0.425, 9.5, 5)
    op = Opening(c, r)
    assert op.skip_through
    vc, vr = op.vertex_centres, op.vertex_radii
    gap = np.linalg.norm(vc[:, None] - c[None], axis=2) - r[None]
    assert np.all(gap.min(axis=1) >= vr * (1 - 1e-9))
    assert np.all(np.sort(gap, axis=1)[:, 3] <= vr * (1 + 1e-9))
    rng = np.random.default_rng(1)
    for _ in range(30):
        step = rng.normal(size=vc.shape)
        step *= (1e-4 * vr / np.linalg.norm(step, axis=1))[:, None]
        moved = (np.linalg.norm(vc[:, None] + step[:, None] - c[None], axis=2) - r[None]).min(axis=1)
        assert np.all(moved <= vr * (1 + 1e-12))
