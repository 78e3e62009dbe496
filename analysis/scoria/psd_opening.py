"""Per-point opening diameter P(x) of the void of a sphere packing (Matheron's F3V).

Definition
----------
For a void point x, ``P(x)`` (m) is the diameter of the largest ball that lies in the void
(the complement of the union of ALL spheres) and contains x::

    P(x) / 2 = max { rho(c) : |c - x| <= rho(c) },   rho(c) = min_i |c - c_i| - r_i.

Algorithm (exact for the sphere geometry, no voxels)
----------------------------------------------------
The admissible set of centres ``{c : |c - x| <= rho(c)}`` is star-shaped about x, and the
best ball is one of two kinds:

A. x lies strictly inside it: then c is a local maximum of rho, i.e. a vertex of the
   additively weighted (Apollonius) Voronoi diagram, a ball tangent to 4 spheres. The
   vertices are computed once for the whole packing by enumerating the diagram
   (:func:`apollonius_vertices`, the default): start from the empty tangent balls of the
   tetrahedra of the regular (power-weighted) triangulation of the spheres (the Apollonius
   4-sphere tangency problem, closed form: 3 linear equations by Cramer's rule and a
   quadratic); two vertices joined by an edge of the diagram share 3 spheres, so from
   every new vertex every 3 of its 4 spheres with each of its 12 nearest other spheres
   gives two tangent balls, and the exactly empty ones not seen yet are the next front,
   until none is new. The local maxima among the vertices are those whose centre lies in
   the hull of their contact directions. No ball above the bounding-box diagonal of the
   centres is kept (no local maximum is bigger: it lies in the hull of its 4 centres).
   For polydisperse packings the Apollonius diagram is dual to neither triangulation, so
   the tetrahedra alone miss vertices: on the 90k benchmark packing the enumeration finds
   497,863 vertices, 165,269 local maxima, in 11 rounds. The earlier seeds build
   (``Opening(vertex_method="seeds")``: tetrahedron seeds climbed to local maxima,
   exploration from known vertices and a per-point refinement) was removed; main at commit
   ea91933 still has it (against it, on 5x10^4 benchmark points, the enumeration's P was
   higher at 24 points, by up to 0.52 Dmin, and lower at 1, by 0.025 Dmin).
   ``P_A(x)`` = largest vertex ball containing x (k-d trees per radius class; classes
   with no ball reaching the points' bounding box are skipped).

B. x lies on its boundary. Invert space about x (``y = (c - x)/|c - x|^2``): balls through
   x become half-spaces, sphere i becomes the ball of centre ``b_i = d_i/p_i`` and radius
   ``a_i = r_i/p_i`` (``d_i = c_i - x``, ``p_i = |d_i|^2 - r_i^2`` the power of x), and the
   ball through x with centre ``x + s u`` lies in the void iff
   ``1/(2s) >= H(u) = max_i (a_i + b_i . u)``. Hence ``P_B(x) = 1 / min_{|u|=1} H(u)``: a
   closed-form search over directions. We minimise H over a fixed set of 48 directions,
   then polish with the exact active set: among a pool of 6 spheres (those maximal at the 6
   best directions, then the 3 nearest) every single (``u = -b_i/|b_i|``), pair (minimum of a
   linear function on a circle) and triple (intersection of two planes with the unit sphere)
   candidate is solved in closed form and kept if it lowers H over all neighbours; three
   rounds. H has one local minimum per face of the hull of the inverted spheres, so this
   local search can stop in the wrong one (near ties, faces narrower than the coarse grid).
   Certification of the global minimum (to ``GLOBAL_TOL`` relative): a direction with
   ``H < L`` exists iff the caps ``{b_k . u >= L - a_k}`` do not cover the sphere; the
   uncovered region's boundary is made of cap circles, so it contains a crossing of two
   circles or a whole circle: testing the 2 crossings of every pair of circles and one point
   of every circle at ``L = H_best (1 - GLOBAL_TOL)`` either proves ``H_best`` the global
   minimum over the neighbours or yields a better direction, from which the polish restarts
   (up to ``N_CERT_ROUNDS`` times). Only balls the local search found void are certified
   (the others are redone with more neighbours first).

Skipping B: the same cap test over the 16 neighbours at the level ``1/(2 r)``, with r the
best ball found without B (rho(x), A), proves ``min H >= 1/(2 r)`` where the caps cover the
sphere (H over a subset is lower), so no ball through x beats r and B is not searched
(:func:`caps_cover`; candidates within 1e-9 of the level count as uncovered, so rounding can
only cancel a skip). Skipped: ~40 % of the benchmark's points, 33 % of Finney's; the result
is the same as without skipping (on by default).

``P(x) = 2 max(rho(x), P_A/2, P_B/2)``. The neighbours used in B are the 16 spheres
nearest to x by surface; every ball found in B is re-verified with the exact rho of the
whole packing (spheres outside the cmc included), redone with 32, then 96 neighbours if it fails,
and otherwise shrunk along its ray by bisection (``rho(x + s u) - s`` is non-increasing in
s) until it is a void ball (the largest void ball seen on the way is kept if bigger). So
every P(x) reported is certified: a void ball of that diameter containing x exists (to
``CERT_TOL`` relative). P_B is the global maximum over balls through x (to ``GLOBAL_TOL``)
whenever a ball found with some neighbour set certified void (not for the rare bisected
ones) within ``N_CERT_ROUNDS`` re-polishes (the minimum of H over a subset of the spheres is <= the
true one, and the certified ball attains it); P_A relies on the enumeration reaching every
vertex (a vertex whose neighbours' 4th sphere is not among the 12
nearest would stop it: with the 16 nearest the benchmark packing has 6 more local maxima,
3.6e-5 of them).
Compiled path: with numba installed (extra ``fast``) the search for the ball through x,
its certificate, the skip test, the enumeration's swap step, rho near the packing, the
vertex-ball containment and the point loop's k nearest spheres run in
:mod:`scoria.psd_kernels` (same algorithm, neighbours and tolerances, rounded as numpy
rounds; ``Opening(numba=False)`` or ``SCORIA_NO_NUMBA=1``: this numpy code, the reference).
The build's k nearest spheres are scipy's k-d tree queries on both paths.
The tests check against brute force over fine grids of candidate centres
(simple cubic lattice, random polydisperse packings), certified balls through x over 2,000
directions (radius ratio 22), the analytic FCC hole sizes and a voxel method.

>>> import numpy as np
>>> from scoria.psd_solid import SolidDistance
>>> c = np.array([[x, y, z] for x in (0, 2) for y in (0, 2) for z in (0, 2)], float)
>>> op = Opening(c, np.ones(8))
>>> round(float(op.diameters(np.array([[1.0, 1.0, 1.0]]))[0][0]), 6)   # 2 (sqrt 3 - 1)
1.464102
"""
import functools
import itertools
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from scipy.spatial import ConvexHull, Delaunay, QhullError, cKDTree

from . import psd_kernels
from .progress import Progress
from .psd_solid import SolidDistance

#: relative tolerance of the void-ball certification
CERT_TOL = 1e-9
N_NEIGHBOURS = 16
N_NEIGHBOURS_RETRY = (32, 96)
N_NEAREST = 3
N_POOL = 6
N_COARSE_BEST = 6
N_POLISH_ROUNDS = 3
#: relative tolerance of the global minimum of H (the radius of the best ball through x)
GLOBAL_TOL = 1e-7
#: at most this many re-polishes from a better direction per point
N_CERT_ROUNDS = 40
#: points per vectorised certification block (bounds its (n, K^2, K) temporaries)
CERT_CHUNK = 128
#: caps every certification candidate is tested against before all the others
N_PREFILTER = 4
#: relative slack of the skip test (:func:`caps_cover`): near-ties are searched, not skipped
SKIP_SLACK = 1e-9
CHUNK = 4096
#: classes with at most this many balls near the query points are checked by brute force
BRUTE_BALLS = 32


def fibonacci_directions(n):
    """``n`` quasi-uniform unit vectors (n, 3) on the sphere (Fibonacci lattice)."""
    i = np.arange(n) + 0.5
    z = 1.0 - 2.0 * i / n
    phi = np.pi * (1.0 + 5 ** 0.5) * i
    s = np.sqrt(1.0 - z * z)
    return np.stack([s * np.cos(phi), s * np.sin(phi), z], axis=1)


def tangent_balls(C, R, plane=False, both=False):
    """Ball externally tangent to 4 spheres (or to 3 with its centre in their plane).

    C : (m, 4, 3) or (m, 3, 3) centres (m); R : matching radii (m).
    Returns centres (m, 3) and radii (m,) of the smallest positive solution; NaN where none
    (``both=True``: the two solutions, as (c1, r1, c2, r2), NaN where not positive).
    """
    C = np.asarray(C, float)
    R = np.asarray(R, float)
    c0 = C[:, 0]
    D = C[:, 1:] - c0[:, None]
    dr = R[:, 1:] - R[:, :1]
    b = 0.5 * (np.einsum("mij,mij->mi", D, D) - R[:, 1:] ** 2 + R[:, :1] ** 2)
    if plane:
        n = _cross(D[:, 0], D[:, 1])
        D = np.concatenate([D, n[:, None]], axis=1)
        b = np.concatenate([b, np.zeros((len(b), 1))], axis=1)
        dr = np.concatenate([dr, np.zeros((len(dr), 1))], axis=1)
    # Cramer's rule (rows d_i): x = sum_j b_j (d_k x d_l) / det -- far cheaper than
    # batched np.linalg.solve on millions of 3x3 systems.
    cof = np.stack([_cross(D[:, 1], D[:, 2]), _cross(D[:, 2], D[:, 0]),
                    _cross(D[:, 0], D[:, 1])], axis=1)
    det = np.einsum("mi,mi->m", D[:, 0], cof[:, 0])
    scale = np.einsum("mij,mij->m", D, D) ** 1.5 + 1e-300
    ok = np.abs(det) > 1e-10 * scale
    inv_det = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    p = np.einsum("mj,mjd->md", b, cof) * inv_det[:, None]
    q = np.einsum("mj,mjd->md", dr, cof) * inv_det[:, None]
    # c' = p - r q ; |c'|^2 = (r + R0)^2
    r0 = R[:, 0]
    qa = np.einsum("mi,mi->m", q, q) - 1.0
    qb = -2.0 * (np.einsum("mi,mi->m", p, q) + r0)
    qc = np.einsum("mi,mi->m", p, p) - r0 ** 2
    with np.errstate(invalid="ignore", divide="ignore"):
        disc = np.sqrt(qb * qb - 4 * qa * qc)
        lin = np.abs(qa) < 1e-12
        r1 = np.where(lin, -qc / qb, (-qb - disc) / (2 * qa))
        r2 = np.where(lin, np.nan, (-qb + disc) / (2 * qa))
    r1 = np.where(r1 > 0, r1, np.inf)
    r2 = np.where(r2 > 0, r2, np.inf)
    if both:
        r1 = np.where(ok & np.isfinite(r1), r1, np.nan)
        r2 = np.where(ok & np.isfinite(r2), r2, np.nan)
        return c0 + p - r1[:, None] * q, r1, c0 + p - r2[:, None] * q, r2
    r = np.minimum(r1, r2)
    r = np.where(ok & np.isfinite(r), r, np.nan)
    cen = c0 + p - r[:, None] * q
    return cen, r


class BallSet:
    """Balls (centres (m, 3), radii (m,), values (m,) <= radii) queried by containment.

    :meth:`max_containing` returns, for each point, the largest value among the balls that
    contain it (``-inf`` if none), and the index of that ball.
    """

    def __init__(self, centres, radii, values=None):
        self.centres = np.asarray(centres, float).reshape(-1, 3)
        self.radii = np.asarray(radii, float).reshape(-1)
        self.values = self.radii if values is None else np.asarray(values, float).reshape(-1)
        keep = np.isfinite(self.radii) & (self.radii > 0) & np.all(np.isfinite(self.centres), axis=1)
        self.index = np.nonzero(keep)[0]
        r = self.radii[self.index]
        self.classes = []
        if r.size:
            cls = np.floor(np.log(r.max() / r) / np.log(1.25)).astype(int)
            for k in np.unique(cls):
                ids = self.index[cls == k]
                self.classes.append((ids, cKDTree(self.centres[ids]), float(self.radii[ids].max())))

    def max_containing(self, points, k=16, workers=1):
        pts = np.asarray(points, float).reshape(-1, 3)
        best = np.full(len(pts), -np.inf)
        arg = np.full(len(pts), -1, dtype=np.int64)
        if not len(pts):
            return best, arg
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        for ids, tree, r_hi in self.classes:  # largest radii first
            todo = np.nonzero(best < r_hi)[0]
            if not todo.size:
                continue
            # Only balls reaching the points' bounding box can contain one: this skips the
            # huge balls outside the packing's hull (their classes hold few, far-apart balls
            # within r_hi of every point, which would saturate every k-d tree query).
            c, r = self.centres[ids], self.radii[ids]
            gap = np.linalg.norm(np.maximum(0.0, np.maximum(lo - c, c - hi)), axis=1)
            near = gap <= r * (1 + 1e-12)
            if not near.any():
                continue
            if near.sum() <= BRUTE_BALLS:
                g = ids[near]
                for s0 in range(0, todo.size, 4096):
                    t = todo[s0:s0 + 4096]
                    d2 = np.einsum("nmd,nmd->nm", *(pts[t][:, None] - self.centres[g][None],) * 2)
                    val = np.where(d2 <= (self.radii[g] * (1 + 1e-12)) ** 2, self.values[g], -np.inf)
                    m = val.argmax(axis=1)
                    v = val[np.arange(len(t)), m]
                    better = v > best[t]
                    best[t[better]] = v[better]
                    arg[t[better]] = g[m][better]
                continue
            kk = min(k, len(ids))
            while todo.size:
                d, j = tree.query(pts[todo], k=kk, distance_upper_bound=r_hi * (1 + 1e-12),
                                  workers=workers)
                if kk == 1:
                    d, j = d[:, None], j[:, None]
                found = np.isfinite(d)
                g = ids[np.where(found, j, 0)]
                inside = found & (d <= self.radii[g] * (1 + 1e-12))
                val = np.where(inside, self.values[g], -np.inf)
                m = val.argmax(axis=1)
                v = val[np.arange(len(todo)), m]
                better = v > best[todo]
                best[todo[better]] = v[better]
                arg[todo[better]] = g[np.arange(len(todo)), m][better]
                if kk >= len(ids):
                    break
                # saturated: more centres within r_hi than asked for, look deeper
                todo = todo[found[:, -1]]
                kk = min(4 * kk, len(ids))
        return best, arg


def regular_simplices(solid):
    """Tetrahedra (m, 4) of the regular (power-weighted Delaunay) triangulation of the
    spheres: the lower convex hull of the centres lifted to ``|c|^2 - r^2`` (qhull).

    Its empty tangent balls are Apollonius vertices far more often than those of the plain
    Delaunay triangulation of the centres when the radii differ (measured on the benchmark
    packing: 1.7x as many)."""
    c = solid.centres - solid.centres.mean(axis=0)
    w = np.einsum("ij,ij->i", c, c) - solid.radii ** 2
    # One extra point high above (qhull's Qz for Delaunay): keeps the hull full-dimensional
    # when all lifted points share a hyperplane (equal spheres with cospherical centres).
    top = np.array([[0.0, 0.0, 0.0, w.max() + 1.0 + np.ptp(w) + float(np.einsum("ij,ij->", c, c))]])
    try:
        hull = ConvexHull(np.concatenate([np.concatenate([c, w[:, None]], axis=1), top]),
                          qhull_options="Qt Qc")
    except QhullError:
        return Delaunay(solid.centres).simplices
    S = hull.simplices[hull.equations[:, 3] < 0]
    return S[np.all(S < len(c), axis=1)]


#: the 4 triples of a quadruple
_TRIPLES = np.array(list(itertools.combinations(range(4), 3)))
#: spheres nearest to a vertex that may replace one of its 4 (see apollonius_vertices)
N_SWAP = 12
#: vertices per vectorised step of the enumeration (bounds its temporaries, ~25 kB per vertex)
BFS_CHUNK = 4000


def _rows_key(a):
    """One hashable-by-numpy key per row of the integer array a (n, m)."""
    a = np.ascontiguousarray(a)
    return a.view(np.dtype((np.void, a.dtype.itemsize * a.shape[1]))).reshape(-1)


def _swap_step(solid, c, q, r_limit, fast=False):
    """Empty balls tangent to 3 of the 4 spheres q (m, 4) of each vertex (centres c (m, 3))
    and to one of its N_SWAP nearest other spheres, empty over those nearest (the exact test
    follows): centres (k, 3), radii (k,), sorted quadruples (k, 4). ``fast``: the compiled
    kernel after the nearest-sphere query (same balls in the same order)."""
    m = len(c)
    nb = solid.nearest(c, N_SWAP)                                        # (m, K)
    if fast:
        return psd_kernels.swap_balls(solid.centres, solid.radii, c, q, nb, r_limit)
    K = nb.shape[1]
    tri = np.repeat(q[:, _TRIPLES][:, :, None, :], K, axis=2)            # (m, 4, K, 3)
    quad = np.concatenate([tri, np.broadcast_to(nb[:, None, :, None], (m, 4, K, 1))], axis=3)
    other = ~np.any(q[:, None, None, :] == nb[:, None, :, None], axis=3)  # (m, 1->4, K)
    other = np.broadcast_to(other, (m, 4, K))
    quad = quad[other]                                                   # (k, 4)
    owner = np.broadcast_to(np.arange(m)[:, None, None], (m, 4, K))[other]
    c1, r1, c2, r2 = tangent_balls(solid.centres[quad], solid.radii[quad], both=True)
    cc = np.concatenate([c1, c2])
    rr = np.concatenate([r1, r2])
    qq = np.concatenate([quad, quad])
    own = np.concatenate([owner, owner])
    ok = np.isfinite(rr) & (rr <= r_limit)
    cc, rr, qq, own = cc[ok], rr[ok], qq[ok], own[ok]
    nbo = nb[own]
    diff = cc[:, None, :] - solid.centres[nbo]
    dd = np.sqrt(np.einsum("mkd,mkd->mk", diff, diff)) - solid.radii[nbo]
    ok = dd.min(axis=1) >= rr * (1 - 1e-9)
    return cc[ok], rr[ok], np.sort(qq[ok], axis=1)


def apollonius_vertices(solid, simplices=None, max_rounds=200, progress_stream=None, fast=False):
    """All vertices of the Apollonius (additively weighted Voronoi) diagram reachable from
    the regular triangulation: empty balls tangent to 4 spheres, and which are local maxima
    of rho.

    Start: the empty tangent balls of the tetrahedra of ``simplices`` (default
    :func:`regular_simplices`). Step: two vertices joined by an edge of the diagram share 3
    spheres, so from every new vertex, every 3 of its 4 spheres with every one of its
    N_SWAP nearest other spheres gives both tangent balls; the exactly empty ones not seen
    yet are the next front. The diagram's vertex graph is connected, so this ends with all
    of them whose neighbours' 4th sphere is among the N_SWAP nearest (measured on the 90k
    benchmark packing: 11 rounds, 497,846 vertices).
    A vertex is a local maximum iff the origin is in the hull of its contact directions
    (by Caratheodory, of some 4 of them: all 4-subsets of up to 8 contacts are tried for
    balls touching more than 4 spheres, as in lattices).

    ``fast``: the compiled swap step (:func:`scoria.psd_kernels.swap_balls`).

    Returns centres (m, 3), exact radii (m,) m, and the local-maximum mask (m,).
    """
    S = regular_simplices(solid) if simplices is None else np.asarray(simplices)
    r_limit = _radius_limit(solid)
    scale = 1e-7 * solid.radii.min()
    q = np.sort(S, axis=1)
    c1, r1, c2, r2 = tangent_balls(solid.centres[q], solid.radii[q], both=True)
    C, R, Q = np.concatenate([c1, c2]), np.concatenate([r1, r2]), np.concatenate([q, q])
    ok = np.isfinite(R) & (R <= r_limit) & _may_be_below(solid, C, r_limit)
    C, R, Q = C[ok], R[ok], Q[ok]
    seen = np.zeros(0, dtype=_rows_key(np.zeros((1, 3), np.int64)).dtype)
    out_c, out_r, out_q = [], [], []
    # The total is not known in advance: the line counts the vertices stepped from, out of
    # an estimate updated every round (found so far + 1.4 x the current front).
    prog = Progress(len(C), "psd: Apollonius vertices", unit="vertices", stream=progress_stream)

    def step(sl):
        out = _swap_step(solid, C[sl], Q[sl], r_limit, fast)
        prog.update(sl.stop - sl.start)
        return out

    for _ in range(max_rounds):
        if not len(C):
            break
        exact = solid.rho(C)
        ok = exact >= R * (1 - 1e-9)
        C, R, Q = C[ok], exact[ok], Q[ok]
        key = _rows_key(np.round(C / scale).astype(np.int64))
        key, first = np.unique(key, return_index=True)
        fresh = ~np.isin(key, seen)
        first = first[fresh]
        C, R, Q = C[first], R[first], Q[first]
        seen = np.union1d(seen, key[fresh])
        if not len(C):
            break
        out_c.append(C)
        out_r.append(R)
        out_q.append(Q)
        prog.total = float(len(seen)) + 1.4 * len(C)
        parts = _map_chunks(step, len(C), BFS_CHUNK, solid)
        C = np.concatenate([p[0] for p in parts])
        R = np.concatenate([p[1] for p in parts])
        Q = np.concatenate([p[2] for p in parts])
        key = _rows_key(np.round(C / scale).astype(np.int64))
        keep = ~np.isin(key, seen)
        C, R, Q = C[keep], R[keep], Q[keep]
    if progress_stream is not None:
        prog.done()
    if not out_c:
        return np.zeros((0, 3)), np.zeros(0), np.zeros(0, bool)
    C, R, Q = np.concatenate(out_c), np.concatenate(out_r), np.concatenate(out_q)
    return C, R, _local_max_any(solid, C, R, Q)


def _local_max_any(solid, C, R, Q):
    """Local-maximum test of tangent balls (centres C, radii R, one quadruple Q each) that
    also handles balls touching more than 4 spheres (all 4-subsets of up to 8 contacts)."""
    mx = _is_local_max(solid, C, Q)
    nb = solid.nearest(C, 8)
    diff = C[:, None, :] - solid.centres[nb]
    dd = np.sqrt(np.einsum("mkd,mkd->mk", diff, diff)) - solid.radii[nb]
    contact = dd <= R[:, None] * (1 + 1e-9) + 1e-12 * solid.radii.min()
    multi = np.nonzero(~mx & (contact.sum(axis=1) > 4))[0]
    for sub in itertools.combinations(range(8), 4):
        if not multi.size:
            break
        sub = list(sub)
        usable = contact[multi][:, sub].all(axis=1)
        i = multi[usable]
        hit = _is_local_max(solid, C[i], nb[i][:, sub])
        mx[i[hit]] = True
        multi = np.setdiff1d(multi, i[hit])
    return mx


def _radius_limit(solid):
    """Upper bound (m) of the radius of any local maximum of rho: the diagonal of the
    bounding box of the sphere centres."""
    return float(np.linalg.norm(solid.centres.max(axis=0) - solid.centres.min(axis=0)))


def _may_be_below(solid, cen, r_limit):
    """False where rho(cen) > r_limit for sure: rho >= distance to the centres' bounding box
    minus the largest radius (spares the exact query far outside the packing)."""
    lo, hi = solid.centres.min(axis=0), solid.centres.max(axis=0)
    with np.errstate(invalid="ignore"):
        gap = np.linalg.norm(np.maximum(0.0, np.maximum(lo - cen, cen - hi)), axis=1)
        return ~(gap - solid.r_max > r_limit)


def _hull_weights(nrm):
    """Barycentric weights (m, 4) of the origin in the tetrahedra of unit vectors ``nrm``
    (m, 4, 3), and whether each tetrahedron is non-degenerate (Cramer's rule).

    The origin is in the convex hull of the 4 directions iff all weights are >= 0."""
    E = nrm[:, 1:] - nrm[:, :1]                               # columns e_1..e_3 of n_0 + E mu
    cof = np.stack([_cross(E[:, 1], E[:, 2]), _cross(E[:, 2], E[:, 0]),
                    _cross(E[:, 0], E[:, 1])], axis=1)
    det = np.einsum("mi,mi->m", E[:, 0], cof[:, 0])
    ok = np.abs(det) > 1e-12
    inv_det = np.where(ok, 1.0 / np.where(ok, det, 1.0), np.nan)
    mu = -np.einsum("md,mjd->mj", nrm[:, 0], cof) * inv_det[:, None]
    return np.concatenate([1.0 - mu.sum(axis=1, keepdims=True), mu], axis=1), ok


def _unit_directions(solid, cen, Q):
    vec = solid.centres[Q] - cen[:, None]
    return vec / np.sqrt(np.einsum("mkd,mkd->mk", vec, vec))[..., None]


def _is_local_max(solid, cen, Q):
    """Whether 0 is in the convex hull of the unit directions from ``cen`` to spheres ``Q``."""
    lam, ok = _hull_weights(_unit_directions(solid, cen, Q))
    return ok & np.all(lam >= -1e-9, axis=1)


def _map_chunks(fn, n, chunk, solid):
    """``[fn(slice) for each chunk of range(n)]``, in order; on ``solid.workers`` threads
    (numpy and scipy release the GIL in their loops), each chunk's k-d queries then on one."""
    slices = [slice(s0, min(n, s0 + chunk)) for s0 in range(0, n, chunk)]
    workers = solid.workers
    if workers <= 1 or len(slices) < 2:
        return [fn(sl) for sl in slices]
    solid.workers = 1
    try:
        with ThreadPoolExecutor(workers) as pool:
            return list(pool.map(fn, slices))
    finally:
        solid.workers = workers


@functools.lru_cache(maxsize=None)
def _combos(T):
    pairs = np.array(list(itertools.combinations(range(T), 2)), dtype=np.int64).reshape(-1, 2)
    triples = np.array(list(itertools.combinations(range(T), 3)), dtype=np.int64).reshape(-1, 3)
    return pairs, triples


def _cross(x, y):
    """x cross y over the last axis (np.cross is several times slower on small stacks)."""
    x0, x1, x2 = x[..., 0], x[..., 1], x[..., 2]
    y0, y1, y2 = y[..., 0], y[..., 1], y[..., 2]
    return np.stack([x1 * y2 - x2 * y1, x2 * y0 - x0 * y2, x0 * y1 - x1 * y0], axis=-1)


def _dot(x, y):
    return np.einsum("...d,...d->...", x, y)


def _active_candidates(A, B, valid):
    """Closed-form candidates for min_{|u|=1} max_i (A_i + B_i . u) over a pool of terms.

    A (n, T), B (n, T, 3): the pool; valid (n, T) bool (False for padding / duplicates).
    Returns directions (n, m, 3), NaN where undefined: for every single term the direction
    -B_i/|B_i|; for every pair the minimum of A_i + B_i . u on the circle where the two terms
    are equal; for every triple the two points of the unit sphere where all three are equal.
    """
    T = A.shape[1]
    pairs, triples = _combos(T)
    with np.errstate(invalid="ignore", divide="ignore"):
        single = -B / np.linalg.norm(B, axis=2, keepdims=True)
        single[~valid] = np.nan
        i, j = pairs[:, 0], pairs[:, 1]
        g = B[:, i] - B[:, j]                               # g . u = A_j - A_i
        rhs = A[:, j] - A[:, i]
        gg = _dot(g, g)
        u0 = g * (rhs / gg)[..., None]
        rad = np.sqrt(1.0 - _dot(u0, u0))
        bp = B[:, i] - g * (_dot(B[:, i], g) / gg)[..., None]
        bp /= np.linalg.norm(bp, axis=2, keepdims=True)
        pair = u0 - rad[..., None] * bp
        pair[~(valid[:, i] & valid[:, j])] = np.nan
        i, j, k = triples[:, 0], triples[:, 1], triples[:, 2]
        g = B[:, i] - B[:, j]
        g2 = B[:, i] - B[:, k]
        rhs = (A[:, j] - A[:, i])[..., None]
        rhs2 = (A[:, k] - A[:, i])[..., None]
        w = _cross(g, g2)
        ww = _dot(w, w)
        # min-norm solution of [g; g2] u = [rhs; rhs2], then the two unit vectors along w
        u0 = (rhs * _cross(g2, w) + rhs2 * _cross(w, g)) / ww[..., None]
        t = np.sqrt((1.0 - _dot(u0, u0)) / ww)[..., None]
        ok = (valid[:, i] & valid[:, j] & valid[:, k])[..., None]
        tp = np.where(ok, u0 + t * w, np.nan)
        tm = np.where(ok, u0 - t * w, np.nan)
    return np.concatenate([single, pair, tp, tm], axis=1)


def _pool(h_best, nb_count, T):
    """Pool of term indices (n, T) and validity: the terms that are maximal at the best
    coarse directions (``h_best`` (n, m) argmax indices), then the nearest spheres."""
    n = h_best.shape[0]
    near = np.broadcast_to(np.arange(min(N_NEAREST, nb_count)), (n, min(N_NEAREST, nb_count)))
    cand = np.concatenate([h_best, near], axis=1)
    srt = np.sort(cand, axis=1)
    dup = np.zeros_like(srt, dtype=bool)
    dup[:, 1:] = srt[:, 1:] == srt[:, :-1]
    # keep first-occurrence order of priority: rank unique entries by their first position
    first_pos = np.full(srt.shape, 10 ** 6)
    for col in range(cand.shape[1]):
        first_pos = np.where((srt == cand[:, col:col + 1]) & (first_pos == 10 ** 6), col, first_pos)
    key = np.where(dup, 10 ** 7, first_pos)
    order = np.argsort(key, axis=1, kind="stable")[:, :T]
    pool = np.take_along_axis(srt, order, axis=1)
    valid = np.take_along_axis(~dup, order, axis=1)
    if pool.shape[1] < T:
        pad = T - pool.shape[1]
        pool = np.concatenate([pool, np.zeros((n, pad), pool.dtype)], axis=1)
        valid = np.concatenate([valid, np.zeros((n, pad), bool)], axis=1)
    return pool, valid


def _inverted(solid, x, nb):
    """Terms of H for points x (n, 3) and neighbours nb (n, K): a (n, K), b (n, K, 3)."""
    d = solid.centres[nb] - x[:, None]
    r = solid.radii[nb]
    p = np.einsum("nkd,nkd->nk", d, d) - r * r
    p = np.maximum(p, 1e-300)
    return r / p, d / p[..., None]


def _through_point(solid, x, nb, certify=True, fast=False):
    """Largest void ball through x (closed-form inversion search) over neighbours ``nb``.

    Returns s (n,) radius (m; inf when unbounded) and u (n, 3) unit direction to its centre
    (``certify``: the global minimum of H over the neighbours, see :func:`_certify_global`;
    otherwise the best local minimum the coarse search and polish found). ``fast``: the
    compiled kernels (:mod:`scoria.psd_kernels`), same search point by point.
    """
    a, b = _inverted(solid, x, nb)
    if fast:
        u, Hu = psd_kernels.local_search(a, b, _DIRS, N_POOL, N_NEAREST, N_POLISH_ROUNDS,
                                         N_COARSE_BEST)
        if certify:
            u, Hu = _certify_global(a, b, u, Hu, fast=True)
        return _radius(Hu), u
    rows = np.arange(len(x))[:, None]
    Hall = a[:, None, :] + (b @ _DIRS.T).transpose(0, 2, 1)       # (n, M, K); matmul >> einsum
    arg = Hall.argmax(axis=2)
    H = np.take_along_axis(Hall, arg[..., None], axis=2)[..., 0]
    best_dirs = np.argsort(H, axis=1)[:, :N_COARSE_BEST]
    u = _DIRS[best_dirs[:, 0]]
    Hu = H[rows[:, 0], best_dirs[:, 0]]
    support = np.take_along_axis(arg, best_dirs, axis=1)            # maximal terms there
    u, Hu = _polish(a, b, support, u, Hu, N_POOL)
    if certify:
        u, Hu = _certify_global(a, b, u, Hu)
    return _radius(Hu), u


def _radius(Hu):
    with np.errstate(divide="ignore"):
        return np.where(Hu > 0, 0.5 / Hu, np.inf)


def _void_ball_through(solid, x, nb, cap, fast=False):
    """Best ball through x over neighbours nb (n, K), certified against the whole packing.

    The local search runs first; only the balls it finds void (rho of the centre >= the
    radius) are then made globally optimal over the neighbours (:func:`_certify_global`):
    the others are redone with more neighbours anyway. Returns s (n,) m, u (n, 3), whether
    (s, u) is void, and the largest void ball seen (s (n,), 0 where none, and its u).
    ``fast``: the compiled kernels.
    """
    s, u = _through_point(solid, x, nb, certify=False, fast=fast)
    s = np.minimum(s, cap)
    local_centre = x + s[:, None] * u
    void = solid.rho(local_centre) >= s * (1 - CERT_TOL)
    fb_s = np.where(void, s, 0.0)
    fb_u = u.copy()
    v = np.nonzero(void & (s < cap))[0]
    if v.size:
        a, b = _inverted(solid, x[v], nb[v])
        Hu = 0.5 / s[v]
        u2, Hu2 = _certify_global(a, b, u[v].copy(), Hu.copy(), fast=fast)
        grew = np.nonzero(Hu2 < Hu)[0]
        if grew.size:
            g = v[grew]
            s2 = np.minimum(_radius(Hu2[grew]), cap)
            s[g], u[g] = s2, u2[grew]
            void[g] = solid.rho(x[g] + s2[:, None] * u2[grew]) >= s2 * (1 - CERT_TOL)
            fb_s[g] = np.where(void[g], s2, fb_s[g])
            fb_u[g] = np.where(void[g][:, None], u2[grew], fb_u[g])
    return s, u, void, fb_s, fb_u


def _polish(a, b, support, u, Hu, T):
    """Active-set polish of min_{|u|=1} H(u) (H over the terms a (n, K), b (n, K, 3)): pool
    of T terms (``support`` (n, m) first, then the nearest), every closed-form candidate,
    N_POLISH_ROUNDS rounds; keeps (u, Hu) where no candidate is lower."""
    rows = np.arange(len(a))[:, None]
    for _ in range(N_POLISH_ROUNDS):
        pool, valid = _pool(support, a.shape[1], T)
        cand = _active_candidates(a[rows, pool], b[rows, pool], valid)
        Hc_all = a[:, None, :] + cand @ b.transpose(0, 2, 1)
        argc = Hc_all.argmax(axis=2)
        Hc = np.take_along_axis(Hc_all, argc[..., None], axis=2)[..., 0]
        Hc = np.where(np.all(np.isfinite(cand), axis=2), Hc, np.inf)
        m = Hc.argmin(axis=1)
        better = Hc[rows[:, 0], m] < Hu
        u = np.where(better[:, None], cand[rows[:, 0], m], u)
        Hu = np.where(better, Hc[rows[:, 0], m], Hu)
        # next pool: what bounds the best candidates (the terms they violate are the news)
        order = np.argsort(Hc, axis=1)[:, :N_COARSE_BEST]
        support = np.take_along_axis(argc, order, axis=1)
    return u, Hu


def _uncovered_direction(a, b, level, slack=1e-12):
    """A direction v with H(v) = max_k (a_k + b_k . v) <= ``level`` (n,), if one exists.

    {H < level} is the sphere minus the caps {b_k . u >= level - a_k}. If it is not empty
    (and not the whole sphere), its boundary consists of arcs of the cap circles, so its
    closure holds a point where two circles cross or, if its boundary is one whole circle,
    every point of that circle: the candidates are the 2 crossings of every pair of circles
    and one point of every circle. Returns the best candidate v (n, 3) and H(v) (n,); where
    H(v) > level no direction beats ``level`` (up to rounding), which certifies a minimum.
    """
    n, K = a.shape
    v = np.full((n, 3), np.nan)
    Hv = np.full(n, np.inf)
    with np.errstate(invalid="ignore", divide="ignore"):
        cap_cos = (level[:, None] - a) / np.sqrt(_dot(b, b))
    # A term with no cap (a_k + |b_k| < level) is below the level everywhere: it neither
    # makes candidates nor rejects them. The others go biggest cap first (they reject most
    # candidates: each is first tested against the N_PREFILTER biggest caps only), and the
    # points in blocks of similar numbers of caps (the pairs grow as their square).
    cap_cos = np.where(cap_cos < 1.0, cap_cos, np.inf)
    # a cap inside another one has its whole circle covered: it makes no candidate either
    with np.errstate(invalid="ignore"):
        theta = np.arccos(np.where(np.isfinite(cap_cos), np.maximum(cap_cos, -1.0), 2.0))
        bh = b / np.sqrt(_dot(b, b))[..., None]
        gap = np.arccos(np.clip(np.einsum("nid,nkd->nik", bh, bh), -1.0, 1.0))
        inner = theta[:, :, None] - theta[:, None, :] - gap >= 1e-12   # cap k inside cap i
    inner[:, np.arange(K), np.arange(K)] = False
    cap_cos = np.where(inner.any(axis=1), np.inf, cap_cos)
    order = np.argsort(cap_cos, axis=1)
    a = np.take_along_axis(a, order, axis=1)
    b = np.take_along_axis(b, order[..., None], axis=1)
    n_caps = np.isfinite(cap_cos).sum(axis=1)
    by_caps = np.argsort(n_caps, kind="stable")
    for s0 in range(0, n, CERT_CHUNK):
        blk = by_caps[s0:s0 + CERT_CHUNK]
        Ka = int(n_caps[blk].max())
        if Ka == 0:
            continue
        pairs = _combos(Ka)[0]
        npre = min(N_PREFILTER, Ka)
        A, B = a[blk, :Ka], b[blk, :Ka]
        h = level[blk, None] - A
        with np.errstate(invalid="ignore", divide="ignore"):
            bi, bj = B[:, pairs[:, 0]], B[:, pairs[:, 1]]
            w = _cross(bi, bj)
            ww = _dot(w, w)
            u0 = (h[:, pairs[:, 0], None] * _cross(bj, w) +
                  h[:, pairs[:, 1], None] * _cross(w, bi)) / ww[..., None]
            t = np.sqrt((1.0 - _dot(u0, u0)) / ww)[..., None]
            bn = np.sqrt(_dot(B, B))
            bh = B / bn[..., None]
            cth = h / bn
            e = np.where(np.abs(bh[..., :1]) < 0.9, np.array([1.0, 0, 0]), np.array([0, 1.0, 0]))
            perp = _cross(bh, e)
            perp /= np.sqrt(_dot(perp, perp))[..., None]
            circ = cth[..., None] * bh + np.sqrt(1.0 - cth * cth)[..., None] * perp
            cand = np.concatenate([u0 + t * w, u0 - t * w, circ], axis=1)
            pre = (A[:, None, :npre] + cand @ B[:, :npre].transpose(0, 2, 1)).max(axis=2)
        lvl = level[blk, None] * (1 + slack)
        i, q = np.nonzero((pre <= lvl) & np.all(np.isfinite(cand), axis=2))
        if not i.size:
            continue
        Hc = (A[i] + np.einsum("md,mkd->mk", cand[i, q], B[i])).max(axis=1)
        # lowest candidate per point
        srt = np.lexsort((Hc, i))
        i, q, Hc = i[srt], q[srt], Hc[srt]
        first = np.ones(len(i), bool)
        first[1:] = i[1:] != i[:-1]
        rows = blk[i[first]]
        v[rows] = cand[i[first], q[first]]
    # H at the candidates over all terms (the capless ones included)
    fin = np.all(np.isfinite(v), axis=1)
    Hv[fin] = (a[fin] + np.einsum("nd,nkd->nk", v[fin], b[fin])).max(axis=1)
    return v, Hv


def _certify_global(a, b, u, Hu, fast=False):
    """Make (u, Hu) the global minimum of H on the sphere to GLOBAL_TOL relative: while a
    direction with H <= Hu (1 - GLOBAL_TOL) exists (:func:`_uncovered_direction`), polish
    again from it (at most N_CERT_ROUNDS times; each round lowers Hu). ``fast``: the
    compiled kernel (u and Hu are updated in place)."""
    if fast:
        return psd_kernels.certify_global(a, b, u, Hu, GLOBAL_TOL, N_CERT_ROUNDS, N_POOL,
                                          N_NEAREST, N_POLISH_ROUNDS, N_COARSE_BEST)
    todo = np.nonzero(np.isfinite(Hu) & (Hu > 0))[0]   # Hu <= 0: unbounded ball
    for _ in range(N_CERT_ROUNDS):
        if not todo.size:
            break
        level = Hu[todo] * (1 - GLOBAL_TOL)
        v, Hv = _uncovered_direction(a[todo], b[todo], level)
        found = Hv <= level * (1 + 1e-12)
        todo, v, Hv = todo[found], v[found], Hv[found]
        if not todo.size:
            break
        at, bt = a[todo], b[todo]
        support = np.argsort(-(at + np.einsum("nd,nkd->nk", v, bt)), axis=1)[:, :N_COARSE_BEST]
        ut, Ht = _polish(at, bt, support, v, Hv, N_POOL)
        better = Ht < Hu[todo]
        u[todo[better]], Hu[todo[better]] = ut[better], Ht[better]
        todo = todo[better]
    return u, Hu


def caps_cover(a, b, level, slack=SKIP_SLACK, fast=False):
    """Whether ``min_{|u|=1} max_k (a_k + b_k . u) >= level`` (n,) is proven, for terms a
    (n, K), b (n, K, 3): the caps ``{b_k . u >= level - a_k}`` cover the sphere.

    A subset of the spheres has a lower H than all of them, so where this holds for the
    neighbours of x, no void ball through x has a radius above 1/(2 level). Test of
    :func:`_uncovered_direction` (crossings of two cap circles, one point per circle), with
    every candidate within ``slack`` (relative) of the level counted as uncovered: rounding
    can only make it answer False. No cap at all: False. ``fast``: the compiled kernel.
    """
    if fast:
        return psd_kernels.caps_cover(a, b, np.asarray(level, float), slack)
    has_cap = np.any(a + np.sqrt(_dot(b, b)) > level[:, None], axis=1)
    out = np.zeros(len(a), bool)
    i = np.nonzero(has_cap & np.isfinite(level) & (level > 0))[0]
    if i.size:
        _, Hv = _uncovered_direction(a[i], b[i], level[i], slack=slack)
        out[i] = ~(Hv <= level[i] * (1 + slack))
    return out


_DIRS = fibonacci_directions(48)


class Opening:
    """Opening diameters P(x) of a sphere packing (see the module docstring).

    Parameters
    ----------
    centres : (N, 3) m, radii : (N,) m: ALL spheres (those outside the cmc included).
    cap : float, m, optional: radius used for a ball that is unbounded (point outside the
        packing's hull); default the packing's bounding-box diagonal.
    skip_through : skip the search for the ball through x where it provably cannot beat
        the best ball already found (:func:`caps_cover`). Default on; the results do not
        depend on it (the attribute may be changed later, to compare).
    workers : threads (1 = single core): the k-d tree queries of the build use ``workers``
        threads (scipy), :meth:`diameters` runs ``workers`` chunks of points at once
        (numpy and scipy release the GIL in their loops). Results do not depend on it.
    numba : use the compiled kernels of :mod:`scoria.psd_kernels` (True / False); default
        :func:`scoria.psd_kernels.enabled` (numba installed and ``SCORIA_NO_NUMBA`` unset).
        Same search, results equal to rounding. The attribute ``fast`` may be changed later.
    """

    def __init__(self, centres, radii, cap=None, progress_stream=None, workers=1, skip_through=True,
                 numba=None):
        fast = psd_kernels.enabled(numba)
        self.skip_through = bool(skip_through)
        #: points whose search for a ball through x was skipped / all points, so far
        self.n_skipped = 0
        self.n_points = 0
        self._count_lock = threading.Lock()
        self.workers = max(1, int(workers))
        self.solid = (psd_kernels.GridSolid if fast else SolidDistance)(centres, radii,
                                                                        workers=self.workers)
        self.fast = fast
        if len(self.solid.radii) < 5:
            raise ValueError("the opening needs at least 5 spheres (one Delaunay tetrahedron)")
        self._tri = None
        t0 = time.monotonic()
        #: build timings (s) and counts
        ac, ar, amax = apollonius_vertices(self.solid, progress_stream=progress_stream, fast=self.fast)
        vc, vr = ac[amax], ar[amax]
        self.build_info = {"enumeration_s": time.monotonic() - t0, "n_apollonius": len(ar)}
        # the point loop parallelises over chunks instead of inside each query
        self.solid.workers = 1
        if isinstance(self.solid, psd_kernels.GridSolid):
            # the compiled k nearest for the point loop (the build kept the k-d trees': its
            # tied neighbours order the enumeration, so it stays bitwise the numpy build)
            self.solid.compiled_nearest = True
        self.vertex_centres, self.vertex_radii = vc, vr
        self.vertices = BallSet(vc, vr)
        self._grid_balls = None
        if self.fast:
            self._grid_balls = psd_kernels.GridBalls(self.vertices)
        ext = self.solid.centres.max(axis=0) - self.solid.centres.min(axis=0)
        self.cap = float(np.linalg.norm(ext) + 2 * self.solid.r_max) if cap is None else float(cap)

    @property
    def fast(self):
        """Whether the compiled kernels run (:mod:`scoria.psd_kernels`; may be switched to
        compare the paths on one build: False runs the numpy reference path)."""
        return self._fast

    @fast.setter
    def fast(self, value):
        self._fast = psd_kernels.enabled(bool(value))
        if self._fast and not isinstance(self.solid, psd_kernels.GridSolid):
            self.solid = psd_kernels.GridSolid.from_solid(self.solid)
            self.solid.compiled_nearest = True
        if isinstance(self.solid, psd_kernels.GridSolid):
            self.solid.compiled = self._fast

    def __getstate__(self):
        state = self.__dict__.copy()
        del state["_count_lock"]                      # locks do not pickle
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)
        self._count_lock = threading.Lock()

    @property
    def tri(self):
        """Delaunay triangulation of the sphere centres (scipy), built on first use (the
        intrusion's cell graph)."""
        if self._tri is None:
            self._tri = Delaunay(self.solid.centres)
        return self._tri

    def diameters(self, points, progress=None):
        """P(x) (m) for void points (n, 3); also the best ball: centres (n, 3), radii (n,)."""
        x = np.asarray(points, float).reshape(-1, 3)
        n = len(x)
        P = np.empty(n)
        bc = np.empty((n, 3))
        chunks = [slice(s0, min(n, s0 + CHUNK)) for s0 in range(0, n, CHUNK)]
        if self.workers == 1 or len(chunks) < 2:
            results = (self._chunk(x[sl]) for sl in chunks)
            pool = None
        else:
            pool = ThreadPoolExecutor(self.workers)
            results = pool.map(lambda sl: self._chunk(x[sl]), chunks)
        try:
            for sl, (p, c) in zip(chunks, results):
                P[sl], bc[sl] = p, c
                if progress is not None:
                    progress.update(sl.stop - sl.start)
        finally:
            if pool is not None:
                # Ctrl-C: drop the queued chunks instead of finishing them
                pool.shutdown(wait=True, cancel_futures=True)
        return P, bc, 0.5 * P

    def _chunk(self, x):
        solid = self.solid
        n = len(x)
        with self._count_lock:
            self.n_points += n
        rho_x = solid.rho(x)
        nb = solid.nearest(x, N_NEIGHBOURS)
        # the ball centred at x, then the largest vertex ball containing x (A)
        r = rho_x.copy()
        cen = x.copy()
        if self.fast:
            if getattr(self, "_grid_balls", None) is None:      # switched on after the build
                self._grid_balls = psd_kernels.GridBalls(self.vertices)
            a_val, a_arg = self._grid_balls.max_containing(x)
        else:
            a_val, a_arg = self.vertices.max_containing(x)
        use_a = a_val > r
        r = np.where(use_a, a_val, r)
        cen = np.where(use_a[:, None], self.vertex_centres[np.maximum(a_arg, 0)], cen)
        search = np.arange(n)
        if self.skip_through:
            # No ball through x can beat r where the caps of the 16 neighbours cover the
            # sphere at the level 1/(2r) (their H alone is >= 1/(2r) in every direction).
            a, b = _inverted(solid, x, nb)
            skip = caps_cover(a, b, 0.5 / r, fast=self.fast)
            search = np.nonzero(~skip)[0]
            with self._count_lock:
                self.n_skipped += int(skip.sum())
        if search.size:
            rs, cs = self._through(x[search], nb[search])
            better = rs > r[search]
            r[search[better]] = rs[better]
            cen[search[better]] = cs[better]
        return 2.0 * r, cen

    def _through(self, x, nb):
        """Largest certified void ball through each point x (n, 3): radii (n,) m and centres
        (n, 3) (see :func:`_void_ball_through`)."""
        solid = self.solid
        s, u, void, fb_s, fb_u = _void_ball_through(solid, x, nb, self.cap, self.fast)
        still = np.nonzero(~void)[0]
        # A sphere beyond the neighbours cuts the ball: redo with more of them (98.6 % of
        # the benchmark's retries certify with 32, all with 48), then shrink along the ray;
        # the largest void ball seen on the way is kept if bigger.
        for k in N_NEIGHBOURS_RETRY:
            if not still.size:
                break
            s2, u2, ok2, f2, fu2 = _void_ball_through(solid, x[still], solid.nearest(x[still], k),
                                                         self.cap, self.fast)
            s[still], u[still] = s2, u2
            up = f2 > fb_s[still]
            fb_s[still[up]], fb_u[still[up]] = f2[up], fu2[up]
            still = still[~ok2]
        if still.size:
            s[still] = _bisect_ray(solid, x[still], u[still], s[still])
            back = fb_s[still] > s[still]
            s[still[back]], u[still[back]] = fb_s[still[back]], fb_u[still[back]]
        return s, x + s[:, None] * u

def _bisect_ray(solid, x, u, s_hi, iters=60):
    """Largest s with rho(x + s u) >= s (f(s) = rho(x + s u) - s is non-increasing)."""
    lo = np.zeros(len(x))
    hi = s_hi.copy()
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        ok = solid.rho(x + mid[:, None] * u) >= mid
        lo = np.where(ok, mid, lo)
        hi = np.where(ok, hi, mid)
    return lo
