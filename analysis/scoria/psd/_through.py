"""The largest void ball through a point x (branch B of the opening), its certificate of
global optimality, and the test that proves the search unnecessary.

Definition
----------
``P_B(x) / 2 = max { s : B(x + s u, s) lies in the void, |u| = 1 }`` (m): the radius of the
largest void ball whose boundary passes through the void point x. Invert space about x
(``y = (c - x)/|c - x|^2``): balls through x become half-spaces, sphere i becomes the ball of
centre ``b_i = d_i/p_i`` and radius ``a_i = r_i/p_i`` (``d_i = c_i - x``, ``p_i = |d_i|^2 -
r_i^2`` the power of x; :func:`_inverted`), and the ball through x with centre ``x + s u``
lies in the void iff ``1/(2s) >= H(u) = max_i (a_i + b_i . u)`` (1/m). Hence
``P_B(x) = 1 / min_{|u|=1} H(u)``: a closed-form search over directions.

Algorithm
---------
Local search (:func:`_through_point`): minimise H over a fixed set of 48 directions, then
polish with the exact active set (:func:`_polish`): among a pool of 6 spheres (those maximal
at the 6 best directions, then the 3 nearest) every single (``u = -b_i/|b_i|``), pair
(minimum of a linear function on a circle) and triple (intersection of two planes with the
unit sphere) candidate is solved in closed form and kept if it lowers H over all neighbours;
three rounds. H has one local minimum per face of the hull of the inverted spheres, so this
local search can stop in the wrong one (near ties, faces narrower than the coarse grid).

Certificate of the global minimum (:func:`_certify_global`, to ``GLOBAL_TOL`` relative): a
direction with ``H < L`` exists iff the caps ``{b_k . u >= L - a_k}`` do not cover the sphere;
the uncovered region's boundary is made of cap circles, so it contains a crossing of two
circles or a whole circle (:func:`_uncovered_direction`): testing the 2 crossings of every
pair of circles and one point of every circle at ``L = H_best (1 - GLOBAL_TOL)`` either
proves ``H_best`` the global minimum over the neighbours or yields a better direction, from
which the polish restarts (up to ``N_CERT_ROUNDS`` times). Only balls the local search found
void are certified (the others are redone with more neighbours first).

Verification (:func:`ball_through`): the neighbours are the 16 spheres nearest to x by
surface; every ball found is re-verified with the exact rho of the whole packing (spheres
outside the cmc included), redone with 32, then 96 neighbours if it fails (98.6 % of the
benchmark's retries certify with 32), and otherwise shrunk along its ray by bisection
(``rho(x + s u) - s`` is non-increasing in s) until it is a void ball (the largest void ball
seen on the way is kept if bigger): a void ball to ``CERT_TOL`` relative. P_B is the global
maximum over balls through x (to ``GLOBAL_TOL``) whenever a ball found with some neighbour
set certified void (not for the rare bisected ones) within ``N_CERT_ROUNDS`` re-polishes (the
minimum of H over a subset of the spheres is <= the true one, and the certified ball attains
it).

Skip test (:func:`caps_cover`): the same cap test over the 16 neighbours at the level
``1/(2 r)``, with r the best ball found without B, proves ``min H >= 1/(2 r)`` where the caps
cover the sphere (H over a subset is lower), so no ball through x beats r and B need not be
searched (candidates within ``SKIP_SLACK`` of the level count as uncovered, so rounding can
only cancel a skip). Skipped: ~40 % of the benchmark's points, 33 % of Finney's.

Compiled twins (numba, :mod:`scoria.psd._numba`), one loop per point over the same
candidates in the same order: :func:`_local_search_jit` (coarse search + :func:`_polish_one`,
itself :func:`_pool_one` + :func:`_candidates_one` per round), :func:`_uncovered_direction_jit`
(:func:`_uncovered_one` after :func:`_open_caps_one`), :func:`_certify_global_jit`,
:func:`_caps_cover_jit`.

>>> import numpy as np
>>> from scoria.psd._solid import SolidDistance
>>> c = np.array([[x, y, z] for x in (0, 2) for y in (0, 2) for z in (0, 2)], float)
>>> solid, x = SolidDistance(c, np.ones(8)), np.array([[1.0, 1.0, 1.0]])
>>> a, b = _inverted(solid, x, solid.nearest(x, 8))
>>> caps_cover(a, b, 0.5 / (solid.rho(x) - 1e-6))   # no ball through the centre beats its hole
array([ True])
"""
import functools
import itertools
import math

import numpy as np

from ._geometry import _cross, _dot, fibonacci_directions
from ._numba import _cross3, _dot3, _fma, _jit, _norm3

#: relative tolerance of the void-ball certification
CERT_TOL = 1e-9
#: neighbours of the retries where the ball over the 16 nearest is cut by a sphere beyond them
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


#: the coarse directions of the local search
_DIRS = fibonacci_directions(48)


def _inverted(solid, x, nb):
    """Terms of H for points x (n, 3) and neighbours nb (n, K): a (n, K), b (n, K, 3)."""
    d = solid.centres[nb] - x[:, None]
    r = solid.radii[nb]
    p = np.einsum("nkd,nkd->nk", d, d) - r * r
    p = np.maximum(p, 1e-300)
    return r / p, d / p[..., None]


def _radius(Hu):
    with np.errstate(divide="ignore"):
        return np.where(Hu > 0, 0.5 / Hu, np.inf)


@_jit
def _hmax(a, b, u0, u1, u2, K):
    """max_k (a_k + b_k . u) over the first K terms and its first argmax, rounded as numpy's
    matmul (OpenBLAS: fma(x2, y2, fma(x1, y1, x0 y0)), measured): the H of the candidates
    of a pair or a triple tie in exact arithmetic, so which term is the argmax (the next
    pool) is decided by rounding."""
    best = -np.inf
    arg = 0
    for k in range(K):
        h = a[k] + _fma(b[k, 2], u2, _fma(b[k, 1], u1, b[k, 0] * u0))
        if h > best:
            best = h
            arg = k
    return best, arg


@_jit
def _hmax_e(a, b, u0, u1, u2, K):
    """:func:`_hmax` rounded as einsum (the numpy path's choice where it uses einsum)."""
    best = -np.inf
    arg = 0
    for k in range(K):
        h = a[k] + _dot3(u0, u1, u2, b[k, 0], b[k, 1], b[k, 2])
        if h > best:
            best = h
            arg = k
    return best, arg


@_jit
def _smallest(vals, m, out):
    """Indices of the m smallest of vals, ascending, ties by the lower index (stable)."""
    n = len(vals)
    taken = np.zeros(n, np.bool_)
    for t in range(m):
        j = -1
        for i in range(n):
            if not taken[i] and (j < 0 or vals[i] < vals[j]):
                j = i
        taken[j] = True
        out[t] = j


def _through_point(solid, x, nb, certify=True, fast=False):
    """Largest void ball through x (closed-form inversion search) over neighbours ``nb``.

    Returns s (n,) radius (m; inf when unbounded) and u (n, 3) unit direction to its centre
    (``certify``: the global minimum of H over the neighbours, see :func:`_certify_global`;
    otherwise the best local minimum the coarse search and polish found). ``fast``: the
    compiled kernels (:func:`_local_search_jit`), same search point by point.
    """
    a, b = _inverted(solid, x, nb)
    if fast:
        u, Hu = _local_search_jit(a, b, _DIRS, N_POOL, N_NEAREST, N_POLISH_ROUNDS, N_COARSE_BEST)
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


@_jit
def _local_search_jit(a, b, dirs, T, n_near, n_rounds, n_best):
    """Coarse search over ``dirs`` (M, 3) + polish for every point (numpy:
    :func:`_through_point` with certify=False): u (n, 3), Hu (n,)."""
    n, K = a.shape
    M = len(dirs)
    u = np.empty((n, 3))
    Hu = np.empty(n)
    H = np.empty(M)
    arg = np.empty(M, np.int64)
    best = np.empty(n_best, np.int64)
    support = np.empty(n_best, np.int64)
    for i in range(n):
        ai, bi = a[i], b[i]
        for m in range(M):
            H[m], arg[m] = _hmax(ai, bi, dirs[m, 0], dirs[m, 1], dirs[m, 2], K)
        _smallest(H, n_best, best)
        for q in range(n_best):
            support[q] = arg[best[q]]
        u[i, 0], u[i, 1], u[i, 2] = dirs[best[0], 0], dirs[best[0], 1], dirs[best[0], 2]
        Hu[i] = _polish_one(ai, bi, support, u[i], H[best[0]], T, n_near, n_rounds, n_best)
    return u, Hu


@functools.lru_cache(maxsize=None)
def _combos(T):
    pairs = np.array(list(itertools.combinations(range(T), 2)), dtype=np.int64).reshape(-1, 2)
    triples = np.array(list(itertools.combinations(range(T), 3)), dtype=np.int64).reshape(-1, 3)
    return pairs, triples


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


@_jit
def _candidates_one(a, b, pool, nv, T, cand):
    """The closed-form candidates of the pool of one point (numpy: :func:`_active_candidates`)
    into cand: every single, pair, then triple (+, then -) of the T slots, NaN where a slot
    is at or beyond nv (no term)."""
    ci = 0
    for i in range(T):                                  # singles
        if i < nv:
            p = pool[i]
            bn = _norm3(b[p, 0], b[p, 1], b[p, 2])
            cand[ci, 0] = -b[p, 0] / bn
            cand[ci, 1] = -b[p, 1] / bn
            cand[ci, 2] = -b[p, 2] / bn
        else:
            cand[ci, :] = np.nan
        ci += 1
    for i in range(T):                                  # pairs
        for j in range(i + 1, T):
            if j < nv:
                pi, pj = pool[i], pool[j]
                g0 = b[pi, 0] - b[pj, 0]
                g1 = b[pi, 1] - b[pj, 1]
                g2 = b[pi, 2] - b[pj, 2]
                rhs = a[pj] - a[pi]
                gg = _dot3(g0, g1, g2, g0, g1, g2)
                f = rhs / gg
                u00, u01, u02 = g0 * f, g1 * f, g2 * f
                uu = 1.0 - _dot3(u00, u01, u02, u00, u01, u02)
                rad = math.sqrt(uu) if uu >= 0.0 else np.nan
                f2 = _dot3(b[pi, 0], b[pi, 1], b[pi, 2], g0, g1, g2) / gg
                bp0 = b[pi, 0] - g0 * f2
                bp1 = b[pi, 1] - g1 * f2
                bp2 = b[pi, 2] - g2 * f2
                nb = _norm3(bp0, bp1, bp2)
                cand[ci, 0] = u00 - rad * (bp0 / nb)
                cand[ci, 1] = u01 - rad * (bp1 / nb)
                cand[ci, 2] = u02 - rad * (bp2 / nb)
            else:
                cand[ci, :] = np.nan
            ci += 1
    n_tri = T * (T - 1) * (T - 2) // 6
    tq = 0
    for i in range(T):                                  # triples: + then -
        for j in range(i + 1, T):
            for k in range(j + 1, T):
                c_p, c_m = ci + tq, ci + n_tri + tq
                tq += 1
                if k >= nv:
                    cand[c_p, :] = np.nan
                    cand[c_m, :] = np.nan
                    continue
                pi, pj, pk = pool[i], pool[j], pool[k]
                g0 = b[pi, 0] - b[pj, 0]
                g1 = b[pi, 1] - b[pj, 1]
                g2 = b[pi, 2] - b[pj, 2]
                h0 = b[pi, 0] - b[pk, 0]
                h1 = b[pi, 1] - b[pk, 1]
                h2 = b[pi, 2] - b[pk, 2]
                rhs = a[pj] - a[pi]
                rhs2 = a[pk] - a[pi]
                w0, w1, w2 = _cross3(g0, g1, g2, h0, h1, h2)
                ww = _dot3(w0, w1, w2, w0, w1, w2)
                x0, x1, x2 = _cross3(h0, h1, h2, w0, w1, w2)
                y0, y1, y2 = _cross3(w0, w1, w2, g0, g1, g2)
                u00 = (rhs * x0 + rhs2 * y0) / ww
                u01 = (rhs * x1 + rhs2 * y1) / ww
                u02 = (rhs * x2 + rhs2 * y2) / ww
                arg = (1.0 - _dot3(u00, u01, u02, u00, u01, u02)) / ww
                t = math.sqrt(arg) if arg >= 0.0 else np.nan
                cand[c_p, 0] = u00 + t * w0
                cand[c_p, 1] = u01 + t * w1
                cand[c_p, 2] = u02 + t * w2
                cand[c_m, 0] = u00 - t * w0
                cand[c_m, 1] = u01 - t * w1
                cand[c_m, 2] = u02 - t * w2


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


@_jit
def _pool_one(sup, n_sup, n_near, T, pool):
    """The pool of one point (numpy: :func:`_pool`) into pool (T,): the n_sup terms of sup,
    then the n_near nearest spheres, first occurrences, up to T; returns how many (nv)."""
    nv = 0
    for c in range(n_sup + n_near):
        t = sup[c] if c < n_sup else c - n_sup
        dup = False
        for q in range(nv):
            if pool[q] == t:
                dup = True
                break
        if not dup and nv < T:
            pool[nv] = t
            nv += 1
    return nv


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


@_jit
def _polish_one(a, b, support, u, Hu, T, n_near, n_rounds, n_best):
    """Active-set polish of one point (numpy: :func:`_polish`): u (3,) updated in place;
    returns the new Hu."""
    K = len(a)
    pool = np.empty(T, np.int64)
    cand = np.empty((T + T * (T - 1) // 2 + 2 * (T * (T - 1) * (T - 2) // 6), 3))
    nc = len(cand)
    Hc = np.empty(nc)
    argc = np.zeros(nc, np.int64)
    order = np.empty(n_best, np.int64)
    sup = support.copy()
    n_sup = len(sup)
    nn = min(n_near, K)
    for _ in range(n_rounds):
        nv = _pool_one(sup, n_sup, nn, T, pool)
        _candidates_one(a, b, pool, nv, T, cand)
        m = -1
        for c in range(nc):
            c0, c1, c2 = cand[c, 0], cand[c, 1], cand[c, 2]
            if math.isfinite(c0) and math.isfinite(c1) and math.isfinite(c2):
                Hc[c], argc[c] = _hmax(a, b, c0, c1, c2, K)
            else:
                Hc[c], argc[c] = np.inf, 0
            if m < 0 or Hc[c] < Hc[m]:
                m = c
        if Hc[m] < Hu:
            u[0], u[1], u[2] = cand[m, 0], cand[m, 1], cand[m, 2]
            Hu = Hc[m]
        # next pool: the terms maximal at the best candidates
        _smallest(Hc, n_best, order)
        if n_sup != n_best:
            sup = np.empty(n_best, np.int64)
            n_sup = n_best
        for q in range(n_best):
            sup[q] = argc[order[q]]
    return Hu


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


@_jit
def _open_caps_one(a, b, level, keep):
    """The caps {b_k . u >= level - a_k} of one point that can bound the uncovered region
    (numpy: the first part of :func:`_uncovered_direction`): their indices into keep (K,),
    the caps with a circle (cap_cos < 1) that lie inside no other cap, biggest first
    (stable); returns how many."""
    K = len(a)
    bn = np.empty(K)
    cap = np.empty(K)
    theta = np.empty(K)
    bh = np.empty((K, 3))
    for k in range(K):
        bn[k] = math.sqrt(_dot3(b[k, 0], b[k, 1], b[k, 2], b[k, 0], b[k, 1], b[k, 2]))
        bh[k, 0], bh[k, 1], bh[k, 2] = b[k, 0] / bn[k], b[k, 1] / bn[k], b[k, 2] / bn[k]
        cc = (level - a[k]) / bn[k]
        cap[k] = cc if cc < 1.0 else np.inf
        theta[k] = math.acos(max(cap[k], -1.0)) if cap[k] < np.inf else np.nan
    # a cap inside another one makes no candidate
    Ka = 0
    for k in range(K):
        if not cap[k] < np.inf:
            continue
        inside = False
        for i in range(K):
            if i == k or not cap[i] < np.inf:
                continue
            cg = _dot3(bh[i, 0], bh[i, 1], bh[i, 2], bh[k, 0], bh[k, 1], bh[k, 2])
            cg = min(1.0, max(-1.0, cg))
            if theta[i] - theta[k] - math.acos(cg) >= 1e-12:
                inside = True
                break
        if not inside:
            keep[Ka] = k
            Ka += 1
    # biggest cap first (stable insertion sort by cap_cos)
    for s in range(1, Ka):
        t = keep[s]
        j = s - 1
        while j >= 0 and cap[keep[j]] > cap[t]:
            keep[j + 1] = keep[j]
            j -= 1
        keep[j + 1] = t
    return Ka


@_jit
def _uncovered_one(a, b, level, slack, v):
    """A direction v (3,) (written in place) with H(v) <= level if the caps
    {b_k . u >= level - a_k} leave one (numpy: :func:`_uncovered_direction`); returns H(v)
    (inf where no candidate passes: the caps cover the sphere)."""
    K = len(a)
    keep = np.empty(K, np.int64)
    Ka = _open_caps_one(a, b, level, keep)
    v[0] = v[1] = v[2] = np.nan
    if Ka == 0:
        return np.inf
    A = np.empty(Ka)
    B = np.empty((Ka, 3))
    for s in range(Ka):
        A[s] = a[keep[s]]
        B[s, 0], B[s, 1], B[s, 2] = b[keep[s], 0], b[keep[s], 1], b[keep[s], 2]
    npre = min(4, Ka)
    lvl = level * (1 + slack)
    best = np.inf
    found = False
    n_pairs = Ka * (Ka - 1) // 2
    for c in range(2 * n_pairs + Ka):
        if c < 2 * n_pairs:
            sign = 1.0 if c < n_pairs else -1.0
            q = c if c < n_pairs else c - n_pairs
            # the q-th pair (p, r) in itertools.combinations order
            p = 0
            while q >= Ka - 1 - p:
                q -= Ka - 1 - p
                p += 1
            r = p + 1 + q
            w0, w1, w2 = _cross3(B[p, 0], B[p, 1], B[p, 2], B[r, 0], B[r, 1], B[r, 2])
            ww = _dot3(w0, w1, w2, w0, w1, w2)
            hp, hr = level - A[p], level - A[r]
            x0, x1, x2 = _cross3(B[r, 0], B[r, 1], B[r, 2], w0, w1, w2)
            y0, y1, y2 = _cross3(w0, w1, w2, B[p, 0], B[p, 1], B[p, 2])
            u0 = (hp * x0 + hr * y0) / ww
            u1 = (hp * x1 + hr * y1) / ww
            u2 = (hp * x2 + hr * y2) / ww
            arg = (1.0 - _dot3(u0, u1, u2, u0, u1, u2)) / ww
            if not arg >= 0.0:
                continue
            t = sign * math.sqrt(arg)
            c0, c1, c2 = u0 + t * w0, u1 + t * w1, u2 + t * w2
        else:
            p = c - 2 * n_pairs
            nrm = math.sqrt(_dot3(B[p, 0], B[p, 1], B[p, 2], B[p, 0], B[p, 1], B[p, 2]))
            h0, h1, h2 = B[p, 0] / nrm, B[p, 1] / nrm, B[p, 2] / nrm
            cth = (level - A[p]) / nrm
            if not 1.0 - cth * cth >= 0.0:
                continue
            if abs(h0) < 0.9:
                e0, e1, e2 = 1.0, 0.0, 0.0
            else:
                e0, e1, e2 = 0.0, 1.0, 0.0
            q0, q1, q2 = _cross3(h0, h1, h2, e0, e1, e2)
            qn = math.sqrt(_dot3(q0, q1, q2, q0, q1, q2))
            s = math.sqrt(1.0 - cth * cth)
            c0 = cth * h0 + s * (q0 / qn)
            c1 = cth * h1 + s * (q1 / qn)
            c2 = cth * h2 + s * (q2 / qn)
        if not (math.isfinite(c0) and math.isfinite(c1) and math.isfinite(c2)):
            continue
        pre, _ = _hmax(A, B, c0, c1, c2, npre)
        if not pre <= lvl:
            continue
        Hc, _ = _hmax_e(A, B, c0, c1, c2, Ka)
        if not found or Hc < best:
            best = Hc
            found = True
            v[0], v[1], v[2] = c0, c1, c2
    if not found:
        return np.inf
    Hv, _ = _hmax_e(a, b, v[0], v[1], v[2], K)
    return Hv


@_jit
def _uncovered_direction_jit(a, b, level, slack):
    """numpy: :func:`_uncovered_direction`, for n points: v (n, 3), Hv (n,)."""
    n = a.shape[0]
    v = np.empty((n, 3))
    Hv = np.empty(n)
    for i in range(n):
        Hv[i] = _uncovered_one(a[i], b[i], level[i], slack, v[i])
    return v, Hv


def _certify_global(a, b, u, Hu, fast=False):
    """Make (u, Hu) the global minimum of H on the sphere to GLOBAL_TOL relative: while a
    direction with H <= Hu (1 - GLOBAL_TOL) exists (:func:`_uncovered_direction`), polish
    again from it (at most N_CERT_ROUNDS times; each round lowers Hu). ``fast``: the
    compiled kernel (u and Hu are updated in place)."""
    if fast:
        return _certify_global_jit(a, b, u, Hu, GLOBAL_TOL, N_CERT_ROUNDS, N_POOL, N_NEAREST, N_POLISH_ROUNDS,
                                   N_COARSE_BEST)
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


@_jit
def _certify_global_jit(a, b, u, Hu, global_tol, n_cert_rounds, T, n_near, n_rounds, n_best):
    """numpy: :func:`_certify_global`; u (n, 3), Hu (n,) updated in place."""
    n, K = a.shape
    v = np.empty(3)
    hv = np.empty(K)
    support = np.empty(n_best, np.int64)
    for i in range(n):
        if not (math.isfinite(Hu[i]) and Hu[i] > 0):
            continue                                 # Hu <= 0: unbounded ball
        ai, bi = a[i], b[i]
        for _ in range(n_cert_rounds):
            level = Hu[i] * (1 - global_tol)
            Hv = _uncovered_one(ai, bi, level, 1e-12, v)
            if not Hv <= level * (1 + 1e-12):
                break
            for k in range(K):                       # the terms largest at v first
                hv[k] = -(ai[k] + _dot3(v[0], v[1], v[2], bi[k, 0], bi[k, 1], bi[k, 2]))
            _smallest(hv, min(n_best, K), support)
            Ht = _polish_one(ai, bi, support[:min(n_best, K)], v, Hv, T, n_near, n_rounds, n_best)
            if not Ht < Hu[i]:
                break
            u[i, 0], u[i, 1], u[i, 2] = v[0], v[1], v[2]
            Hu[i] = Ht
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
        return _caps_cover_jit(a, b, np.asarray(level, float), slack)
    has_cap = np.any(a + np.sqrt(_dot(b, b)) > level[:, None], axis=1)
    out = np.zeros(len(a), bool)
    i = np.nonzero(has_cap & np.isfinite(level) & (level > 0))[0]
    if i.size:
        _, Hv = _uncovered_direction(a[i], b[i], level[i], slack=slack)
        out[i] = ~(Hv <= level[i] * (1 + slack))
    return out


@_jit
def _caps_cover_jit(a, b, level, slack):
    """numpy: :func:`caps_cover` (same arguments, bool (n,))."""
    n, K = a.shape
    out = np.zeros(n, np.bool_)
    v = np.empty(3)
    for i in range(n):
        L = level[i]
        if not (math.isfinite(L) and L > 0):
            continue
        has_cap = False
        for k in range(K):
            if a[i, k] + math.sqrt(_dot3(b[i, k, 0], b[i, k, 1], b[i, k, 2],
                                         b[i, k, 0], b[i, k, 1], b[i, k, 2])) > L:
                has_cap = True
                break
        if has_cap:
            Hv = _uncovered_one(a[i], b[i], L, slack, v)
            out[i] = not Hv <= L * (1 + slack)
    return out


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


def ball_through(solid, x, nb, cap, fast=False):
    """Largest certified void ball through each point x (n, 3), first over its neighbours nb
    (n, K), then over more of them where a sphere beyond cuts the ball: radii (n,) m (at most
    ``cap``, the radius given to an unbounded ball) and centres (n, 3) (see
    :func:`_void_ball_through`). ``fast``: the compiled kernels."""
    s, u, void, fb_s, fb_u = _void_ball_through(solid, x, nb, cap, fast)
    still = np.nonzero(~void)[0]
    # A sphere beyond the neighbours cuts the ball: redo with more of them (98.6 % of
    # the benchmark's retries certify with 32, all with 48), then shrink along the ray;
    # the largest void ball seen on the way is kept if bigger.
    for k in N_NEIGHBOURS_RETRY:
        if not still.size:
            break
        s2, u2, ok2, f2, fu2 = _void_ball_through(solid, x[still], solid.nearest(x[still], k), cap, fast)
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
