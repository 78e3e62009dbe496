"""The Apollonius vertices of a sphere packing: the local maxima of rho (branch A of the opening).

Definition
----------
A vertex of the additively weighted (Apollonius) Voronoi diagram of the spheres is an empty
ball tangent to 4 spheres: centre c, radius ``r = rho(c)`` (m), ``rho(c) = min_i |c - c_i| -
r_i``. Every local maximum of rho is a vertex, and a vertex is a local maximum iff its
centre lies in the hull of its contact directions. :func:`apollonius_vertices` returns the
vertices, their exact radii and which of them are local maxima; the largest local-maximum
ball containing x gives P_A(x) of the opening.

Algorithm
---------
Start from the empty tangent balls of the tetrahedra of the regular (power-weighted)
triangulation of the spheres (:func:`regular_simplices`; the Apollonius 4-sphere tangency
problem in closed form, :func:`scoria.psd._geometry.tangent_balls`). Two vertices joined by
an edge of the diagram share 3 spheres, so from every new vertex every 3 of its 4 spheres
with each of its ``N_SWAP`` (12) nearest other spheres gives two tangent balls
(:func:`_swap_step`, compiled twin :func:`swap_balls`); the exactly empty ones not seen yet
are the next front, until none is new. The diagram's vertex graph is connected, so this
ends with every vertex whose neighbours' 4th sphere is among the 12 nearest. No ball above
the bounding-box diagonal of the centres is kept (no local maximum is bigger: it lies in the
hull of its 4 centres).

For polydisperse packings the Apollonius diagram is dual to neither triangulation, so the
tetrahedra alone miss vertices: on the 90k benchmark packing the enumeration finds 497,863
vertices, 165,269 local maxima, in 11 rounds; with the 16 nearest spheres instead of 12 it
finds 6 more local maxima (3.6e-5 of them), the remaining gap. The earlier seeds build
(``Opening(vertex_method="seeds")``: tetrahedron seeds climbed to local maxima, exploration
from known vertices and a per-point refinement) was removed; main at commit ea91933 still
has it (against it, on 5x10^4 benchmark points, the enumeration's P was higher at 24 points,
by up to 0.52 Dmin, and lower at 1, by 0.025 Dmin).

>>> import numpy as np
>>> from scoria.psd._solid import SolidDistance
>>> g = np.arange(3) * 2.0                                  # 3^3 unit spheres, spacing 2
>>> c = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
>>> C, R, is_max = apollonius_vertices(SolidDistance(c, np.ones(len(c))))
>>> int(is_max.sum()), bool(np.allclose(R[is_max], 3 ** 0.5 - 1))   # the 8 cube centres
(8, True)
"""
import itertools
import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from scipy.spatial import ConvexHull, Delaunay, QhullError

from ..progress import Progress
from ._geometry import _hull_weights, _tangent_pair, tangent_balls
from ._numba import _dot3, _jit

#: the 4 triples of a quadruple
_TRIPLES = np.array(list(itertools.combinations(range(4), 3)))
#: spheres nearest to a vertex that may replace one of its 4 (see apollonius_vertices)
N_SWAP = 12
#: vertices per vectorised step of the enumeration (bounds its temporaries, ~25 kB per vertex)
BFS_CHUNK = 4000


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
        return swap_balls(solid.centres, solid.radii, c, q, nb, r_limit)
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


@_jit
def swap_balls(C, R, c, q, nb, r_limit):
    """numpy: :func:`_swap_step` after its nearest-sphere query: for each vertex (centre
    c (m, 3), spheres q (m, 4)) and each 3 of its 4 spheres with each of its nearest spheres
    nb (m, K) not among the 4, both tangent balls of radius <= r_limit that are empty over nb
    (to 1e-9 relative). Returns centres (k, 3), radii (k,) and sorted quadruples (k, 4), in
    the numpy path's order (all first solutions, then all second ones)."""
    m, K = nb.shape
    n_all = m * 4 * K
    keep = np.zeros(2 * n_all, np.bool_)
    cc = np.empty((2 * n_all, 3))
    rr = np.empty(2 * n_all)
    qq = np.empty((2 * n_all, 4), np.int64)
    tb = np.empty(8)
    tri = np.array([[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]])
    idx = 0
    for v in range(m):
        for t in range(4):
            i0, i1, i2 = q[v, tri[t, 0]], q[v, tri[t, 1]], q[v, tri[t, 2]]
            for k in range(K):
                j = nb[v, k]
                if j == q[v, 0] or j == q[v, 1] or j == q[v, 2] or j == q[v, 3]:
                    continue
                _tangent_pair(C, R, i0, i1, i2, j, tb)
                for s in range(2):
                    r = tb[4 * s + 3]
                    if not r <= r_limit:                    # NaN too
                        continue
                    x, y, z = tb[4 * s], tb[4 * s + 1], tb[4 * s + 2]
                    dmin = np.inf
                    for kk in range(K):
                        jj = nb[v, kk]
                        dx, dy, dz = x - C[jj, 0], y - C[jj, 1], z - C[jj, 2]
                        dd = math.sqrt(_dot3(dx, dy, dz, dx, dy, dz)) - R[jj]
                        if dd < dmin:
                            dmin = dd
                    if dmin >= r * (1 - 1e-9):
                        o = s * n_all + idx
                        keep[o] = True
                        cc[o, 0], cc[o, 1], cc[o, 2], rr[o] = x, y, z, r
                        # sorted quadruple
                        a0, a1, a2, a3 = i0, i1, i2, j
                        if a0 > a1:
                            a0, a1 = a1, a0
                        if a2 > a3:
                            a2, a3 = a3, a2
                        if a0 > a2:
                            a0, a2 = a2, a0
                        if a1 > a3:
                            a1, a3 = a3, a1
                        if a1 > a2:
                            a1, a2 = a2, a1
                        qq[o, 0], qq[o, 1], qq[o, 2], qq[o, 3] = a0, a1, a2, a3
                idx += 1
    n = 0
    for o in range(2 * n_all):
        if keep[o]:
            n += 1
    oc = np.empty((n, 3))
    orr = np.empty(n)
    oq = np.empty((n, 4), np.int64)
    w = 0
    for o in range(2 * n_all):
        if keep[o]:
            oc[w] = cc[o]
            orr[w] = rr[o]
            oq[w] = qq[o]
            w += 1
    return oc, orr, oq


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

    ``fast``: the compiled swap step (:func:`swap_balls`).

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
