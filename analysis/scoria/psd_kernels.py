"""Optional compiled (numba) kernels of the exact pore size distribution (:mod:`scoria.psd_opening`).

The numpy code in :mod:`scoria.psd_opening` is the reference and the fallback; these kernels
compute the same thing point by point (one loop per point instead of arrays over all points):

* the search for the ball through x (B): the 48-direction coarse search, the active-set
  polish (pool of 6 terms, singles / pairs / triples in closed form, 3 rounds) and the
  covering certificate of the global minimum of H (:func:`local_search`,
  :func:`certify_global`, :func:`uncovered_direction`);
* the skip test (:func:`caps_cover`);
* the swap step of the Apollonius enumeration (:func:`swap_balls`);
* the exact distance to the solid rho near the packing (:class:`GridSolid`: cell grids per
  radius class instead of k-d trees; the same value bitwise) and the vertex-ball
  containment query (:class:`GridBalls`: one grid cell per query);
* the k nearest spheres of the point loop (:meth:`GridSolid.nearest`, the k-d trees'
  neighbours in their order); the build's stay with scipy's k-d trees (not faster there).

Same formulas, same order of candidates, same tolerances, and the same rounding where it
decides anything: the sums are taken in numpy's einsum order and the H of the candidates
as OpenBLAS's matmul rounds them (fma), because near a sphere the candidate formulas are
ill-conditioned and the terms tied at a candidate are ranked by rounding (see _dot3,
_hmax). What still differs from the numpy path: ties broken by the lower index (numpy's
quicksort breaks ties in no fixed order), and the covering test of one point uses only its own caps
(numpy pads a block of points to the block's largest number of caps with terms that are
covered or capless, which change nothing but rounding). So results agree to rounding, not
bitwise in general (measured on 2x10^4 benchmark points: equal to 2e-15 Dmin; see
tests/test_psd_kernels.py and docs/psd.md, "Benchmark, third round").

One place decides which path runs: :func:`enabled` (numba importable, and the environment
variable ``SCORIA_NO_NUMBA`` not set to a non-empty value other than "0"; an explicit
argument overrides). Without numba this module imports fine and :data:`AVAILABLE` is False.
"""
import math
import os

import numpy as np

from .psd_solid import SolidDistance

try:
    import numba
    AVAILABLE = True
except ImportError:                                   # Debian's python3: numpy fallback
    numba = None
    AVAILABLE = False


def enabled(requested=None):
    """Whether the compiled kernels are used: ``requested`` (True / False) if given (True
    without numba is an error), else numba importable and ``SCORIA_NO_NUMBA`` unset / "0"."""
    if requested is not None:
        if requested and not AVAILABLE:
            raise RuntimeError("numba is not installed (pip install .[fast]); use numba=False")
        return bool(requested)
    return AVAILABLE and os.environ.get("SCORIA_NO_NUMBA", "0") in ("", "0")


if AVAILABLE:
    from llvmlite import ir
    from numba.core import cgutils, types
    from numba.extending import intrinsic

    @intrinsic
    def _fma(typingctx, x, y, z):
        """x * y + z rounded once (llvm.fma), as OpenBLAS's dot kernels round."""
        sig = types.float64(types.float64, types.float64, types.float64)

        def codegen(context, builder, signature, args):
            d = ir.DoubleType()
            fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(d, [d, d, d]),
                                                "llvm.fma.f64")
            return builder.call(fn, args)
        return sig, codegen
else:
    def _fma(x, y, z):
        return x * y + z


def _jit(fn):
    if not AVAILABLE:
        return fn
    # error_model="numpy": division by zero gives inf / NaN as in the numpy path
    return numba.njit(cache=True, nogil=True, error_model="numpy")(fn)


@_jit
def _dot3(x0, x1, x2, y0, y1, y2):
    """x . y summed in numpy's einsum order for 3-vectors ((0 + 2) + 1, measured): the
    candidate formulas are ill-conditioned near a sphere (|b| ~ 1e7 H), so the kernels
    round exactly as the numpy path does."""
    return (x0 * y0 + x2 * y2) + x1 * y1


@_jit
def _norm3(x0, x1, x2):
    """|x| as np.linalg.norm(axis=-1) rounds it (sqrt of (0 + 1) + 2)."""
    return math.sqrt((x0 * x0 + x1 * x1) + x2 * x2)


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


@_jit
def _cross3(x0, x1, x2, y0, y1, y2):
    return x1 * y2 - x2 * y1, x2 * y0 - x0 * y2, x0 * y1 - x1 * y0


@_jit
def _polish_one(a, b, support, u, Hu, T, n_near, n_rounds, n_best):
    """Active-set polish of one point (numpy: psd_opening._polish): u (3,) updated in place;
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
        # pool: the support's terms, then the nearest spheres, first occurrences, up to T
        nv = 0
        for c in range(n_sup + nn):
            t = sup[c] if c < n_sup else c - n_sup
            dup = False
            for q in range(nv):
                if pool[q] == t:
                    dup = True
                    break
            if not dup and nv < T:
                pool[nv] = t
                nv += 1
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


@_jit
def local_search(a, b, dirs, T, n_near, n_rounds, n_best):
    """Coarse search over ``dirs`` (M, 3) + polish for every point (numpy:
    psd_opening._through_point with certify=False): u (n, 3), Hu (n,)."""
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


@_jit
def _uncovered_one(a, b, level, slack, v):
    """A direction v (3,) (written in place) with H(v) <= level if the caps
    {b_k . u >= level - a_k} leave one (numpy: psd_opening._uncovered_direction); returns H(v)
    (inf where no candidate passes: the caps cover the sphere)."""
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
    keep = np.empty(K, np.int64)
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
    v[0] = v[1] = v[2] = np.nan
    if Ka == 0:
        return np.inf
    # biggest cap first (stable insertion sort by cap_cos)
    for s in range(1, Ka):
        t = keep[s]
        j = s - 1
        while j >= 0 and cap[keep[j]] > cap[t]:
            keep[j + 1] = keep[j]
            j -= 1
        keep[j + 1] = t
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
def uncovered_direction(a, b, level, slack):
    """numpy: psd_opening._uncovered_direction, for n points: v (n, 3), Hv (n,)."""
    n = a.shape[0]
    v = np.empty((n, 3))
    Hv = np.empty(n)
    for i in range(n):
        Hv[i] = _uncovered_one(a[i], b[i], level[i], slack, v[i])
    return v, Hv


@_jit
def certify_global(a, b, u, Hu, global_tol, n_cert_rounds, T, n_near, n_rounds, n_best):
    """numpy: psd_opening._certify_global; u (n, 3), Hu (n,) updated in place."""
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


@_jit
def caps_cover(a, b, level, slack):
    """numpy: psd_opening.caps_cover (same arguments, bool (n,))."""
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


@_jit
def _tangent_pair(C, R, i0, i1, i2, i3, out):
    """Both balls externally tangent to spheres i0..i3 (numpy: psd_opening.tangent_balls with
    both=True, same formulas): out = (x1, y1, z1, r1, x2, y2, z2, r2), NaN radius where none."""
    c0x, c0y, c0z, r0 = C[i0, 0], C[i0, 1], C[i0, 2], R[i0]
    d0x, d0y, d0z = C[i1, 0] - c0x, C[i1, 1] - c0y, C[i1, 2] - c0z
    d1x, d1y, d1z = C[i2, 0] - c0x, C[i2, 1] - c0y, C[i2, 2] - c0z
    d2x, d2y, d2z = C[i3, 0] - c0x, C[i3, 1] - c0y, C[i3, 2] - c0z
    e0, e1, e2 = R[i1] - r0, R[i2] - r0, R[i3] - r0
    n0 = _dot3(d0x, d0y, d0z, d0x, d0y, d0z)
    n1 = _dot3(d1x, d1y, d1z, d1x, d1y, d1z)
    n2 = _dot3(d2x, d2y, d2z, d2x, d2y, d2z)
    b0 = 0.5 * (n0 - R[i1] ** 2 + r0 ** 2)
    b1 = 0.5 * (n1 - R[i2] ** 2 + r0 ** 2)
    b2 = 0.5 * (n2 - R[i3] ** 2 + r0 ** 2)
    f0x, f0y, f0z = _cross3(d1x, d1y, d1z, d2x, d2y, d2z)
    f1x, f1y, f1z = _cross3(d2x, d2y, d2z, d0x, d0y, d0z)
    f2x, f2y, f2z = _cross3(d0x, d0y, d0z, d1x, d1y, d1z)
    det = _dot3(d0x, d0y, d0z, f0x, f0y, f0z)
    scale = (n0 + n1 + n2) ** 1.5 + 1e-300
    ok = abs(det) > 1e-10 * scale
    inv = 1.0 / det if ok else 0.0
    # einsum("mj,mjd->md") sums over j in order ((0 + 1) + 2), measured
    px = ((b0 * f0x + b1 * f1x) + b2 * f2x) * inv
    py = ((b0 * f0y + b1 * f1y) + b2 * f2y) * inv
    pz = ((b0 * f0z + b1 * f1z) + b2 * f2z) * inv
    qx = ((e0 * f0x + e1 * f1x) + e2 * f2x) * inv
    qy = ((e0 * f0y + e1 * f1y) + e2 * f2y) * inv
    qz = ((e0 * f0z + e1 * f1z) + e2 * f2z) * inv
    qa = _dot3(qx, qy, qz, qx, qy, qz) - 1.0
    qb = -2.0 * (_dot3(px, py, pz, qx, qy, qz) + r0)
    qc = _dot3(px, py, pz, px, py, pz) - r0 ** 2
    dsc = qb * qb - 4 * qa * qc
    disc = math.sqrt(dsc) if dsc >= 0.0 else np.nan
    if abs(qa) < 1e-12:
        r1 = -qc / qb
        r2 = np.nan
    else:
        r1 = (-qb - disc) / (2 * qa)
        r2 = (-qb + disc) / (2 * qa)
    r1 = r1 if (ok and r1 > 0 and math.isfinite(r1)) else np.nan
    r2 = r2 if (ok and r2 > 0 and math.isfinite(r2)) else np.nan
    out[0], out[1], out[2], out[3] = c0x + px - r1 * qx, c0y + py - r1 * qy, c0z + pz - r1 * qz, r1
    out[4], out[5], out[6], out[7] = c0x + px - r2 * qx, c0y + py - r2 * qy, c0z + pz - r2 * qz, r2


@_jit
def swap_balls(C, R, c, q, nb, r_limit):
    """numpy: psd_opening._swap_step after its nearest-sphere query: for each vertex (centre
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


# ---------------------------------------------------------------------------------------
# Spatial queries: one uniform cell grid per radius class (the classes of SolidDistance)
# ---------------------------------------------------------------------------------------

@_jit
def _ring_bound(x, lo, h, dims, i0, s):
    """Lower bound of the distance from x to every cell of the grid outside the cube of
    Chebyshev radius s - 1 around cell i0 (inf when that cube covers the whole grid)."""
    lb = np.inf
    for a in range(3):
        if i0[a] - s + 1 > 0:                               # cells below the cube's face
            lb = min(lb, x[a] - (lo[a] + (i0[a] - s + 1) * h))
        if i0[a] + s < dims[a]:                             # cells above it
            lb = min(lb, (lo[a] + (i0[a] + s) * h) - x[a])
    # a centre filed by floor((c - lo) / h) may lie an ulp outside its cell
    return max(lb - 1e-9 * h, 0.0)


@_jit
def _home_cell(x, lo, h, dims, i0):
    for a in range(3):
        i = int(math.floor((x[a] - lo[a]) / h)) if math.isfinite(x[a]) else 0
        i0[a] = min(max(i, 0), dims[a] - 1)


#: Chebyshev reach (cells) of the sorted cell walk of the k-nearest search
KNN_REACH = 5


def _sorted_offsets(reach=KNN_REACH):
    """Cell offsets within ``reach`` (m, 3) and the lower bound (in cells) of the distance
    between a point of cell 0 and any point of each, ascending."""
    r = np.arange(-reach, reach + 1)
    off = np.stack(np.meshgrid(r, r, r, indexing="ij"), -1).reshape(-1, 3)
    lb = np.sqrt((np.maximum(np.abs(off) - 1, 0) ** 2).sum(axis=1).astype(float))
    order = np.argsort(lb, kind="stable")
    return np.ascontiguousarray(off[order]), lb[order]


@_jit
def _insert_sorted(vals, ids, n, cap, v, j):
    """Insert (v, j) into the ascending vals / ids holding n of at most cap entries (after
    equal values: stable), dropping the largest when full; returns the new count."""
    if n < cap:
        p = n
        n += 1
    elif v < vals[cap - 1]:
        p = cap - 1
    else:
        return n
    while p > 0 and vals[p - 1] > v:
        vals[p] = vals[p - 1]
        ids[p] = ids[p - 1]
        p -= 1
    vals[p] = v
    ids[p] = j
    return n


@_jit
def grid_nearest(points, k, Cs, Rs, lo, h, dims, cell_off, start, items, n_cls, r_hi, off,
                 off_lb, out, ok):
    """numpy: SolidDistance.nearest into out (n, k'): of the min(k, n_c) nearest centres of
    every class, the k' = min(k, sum) smallest surface distances, ascending (ties by class,
    then centre distance). Per class, the cells are walked in order of their distance bound
    (offsets ``off``, bounds ``off_lb`` in cells) until no cell left can hold a closer
    centre; after the first class, a class is searched only up to U + r_hi (U: the k'-th
    smallest surface distance so far, an upper bound of the answer's k'-th), as its members
    beyond cannot be in the answer. Cs, Rs: centres and radii in cell order (items: their
    ids). ok[i] = False where x is outside a class's grid or the walk ran out of offsets
    (the caller asks the k-d trees there)."""
    n = len(points)
    n_c = len(h)
    kout = out.shape[1]
    bd = np.empty(k)
    bj = np.empty(k, np.int64)
    td = np.empty(kout)
    tj = np.empty(kout, np.int64)
    i0 = np.empty(3, np.int64)
    for i in range(n):
        x = points[i]
        ok[i] = True
        nt = 0
        U = np.inf
        for c in range(n_c):
            kk = min(k, n_cls[c])
            st = start[cell_off[c]:cell_off[c + 1] + 1]
            limit = U + r_hi[c]
            for a in range(3):
                f = math.floor((x[a] - lo[c, a]) / h[c])
                if not (f >= 0 and f < dims[c, a]):
                    ok[i] = False
                    break
                i0[a] = int(f)
            if not ok[i]:
                break
            nf = 0
            complete = False
            for t in range(len(off_lb)):
                bound = limit if nf < kk else min(limit, bd[kk - 1])
                if off_lb[t] * h[c] - 1e-9 * h[c] > bound:
                    complete = True
                    break
                ia, ib, ic = i0[0] + off[t, 0], i0[1] + off[t, 1], i0[2] + off[t, 2]
                if ia < 0 or ib < 0 or ic < 0 or ia >= dims[c, 0] or ib >= dims[c, 1] or ic >= dims[c, 2]:
                    continue
                cell = (ia * dims[c, 1] + ib) * dims[c, 2] + ic
                for q in range(st[cell], st[cell + 1]):
                    dx, dy, dz = x[0] - Cs[q, 0], x[1] - Cs[q, 1], x[2] - Cs[q, 2]
                    nf = _insert_sorted(bd, bj, nf, kk, math.sqrt((dx * dx + dy * dy) + dz * dz), q)
            if not complete:
                bound = limit if nf < kk else min(limit, bd[kk - 1])
                if not (off_lb[-1] + 1) * h[c] - 1e-9 * h[c] > bound:
                    ok[i] = False                      # beyond the walk's reach
                    break
            for q in range(nf):                        # running k' smallest surface distances
                nt = _insert_sorted(td, tj, nt, kout, bd[q] - Rs[bj[q]], items[bj[q]])
            if nt == kout:
                U = td[kout - 1]
        if ok[i]:
            for q in range(kout):
                out[i, q] = tj[q]


@_jit
def grid_rho(points, C, R, lo, h, dims, cell_off, start, items, r_hi):
    """numpy: SolidDistance.rho (exact min_i |x - c_i| - r_i) and the nearest sphere."""
    n = len(points)
    best = np.empty(n)
    arg = np.zeros(n, np.int64)
    i0 = np.empty(3, np.int64)
    for i in range(n):
        x = points[i]
        b = np.inf
        bj = 0
        for c in range(len(h)):
            st = start[cell_off[c]:cell_off[c + 1] + 1]
            lo_c, h_c, dims_c = lo[c], h[c], dims[c]
            _home_cell(x, lo_c, h_c, dims_c, i0)
            s = 0
            while True:
                lb = _ring_bound(x, lo_c, h_c, dims_c, i0, s) if s > 0 else 0.0
                if lb - r_hi[c] >= b:
                    break
                ia0, ia1 = max(i0[0] - s, 0), min(i0[0] + s, dims_c[0] - 1)
                ib0, ib1 = max(i0[1] - s, 0), min(i0[1] + s, dims_c[1] - 1)
                ic0, ic1 = max(i0[2] - s, 0), min(i0[2] + s, dims_c[2] - 1)
                for ia in range(ia0, ia1 + 1):
                    ea = ia == i0[0] - s or ia == i0[0] + s
                    for ib in range(ib0, ib1 + 1):
                        eb = ea or ib == i0[1] - s or ib == i0[1] + s
                        for ic in range(ic0, ic1 + 1):
                            if not (eb or ic == i0[2] - s or ic == i0[2] + s):
                                continue
                            cell = (ia * dims_c[1] + ib) * dims_c[2] + ic
                            for t in range(st[cell], st[cell + 1]):
                                # C, R in cell order (contiguous reads)
                                dx, dy, dz = x[0] - C[t, 0], x[1] - C[t, 1], x[2] - C[t, 2]
                                d = math.sqrt((dx * dx + dy * dy) + dz * dz) - R[t]
                                if d < b:
                                    b = d
                                    bj = items[t]
                if lb == np.inf or (ia0 == 0 and ib0 == 0 and ic0 == 0 and ia1 == dims_c[0] - 1
                                    and ib1 == dims_c[1] - 1 and ic1 == dims_c[2] - 1):
                    break
                s += 1
        best[i] = b
        arg[i] = bj
    return best, arg


def _grid_arrays(centres, class_ids, per_cell=1.0):
    """Flat cell grids (CSR) of the sphere classes ``class_ids`` (list of id arrays)."""
    los, hs, dims, offs, starts, items, ns = [], [], [], [0], [], [], []
    for ids in class_ids:
        c = centres[ids]
        lo = c.min(axis=0)
        ext = np.maximum(c.max(axis=0) - lo, 1e-12)
        h = float((np.prod(ext) * per_cell / len(ids)) ** (1 / 3))
        h = max(h, float(ext.max()) / 250)                   # at most 251 cells per axis
        d = np.floor(ext / h).astype(np.int64) + 1
        cell = np.minimum(np.floor((c - lo) / h).astype(np.int64), d - 1)
        flat = (cell[:, 0] * d[1] + cell[:, 1]) * d[2] + cell[:, 2]
        order = np.argsort(flat, kind="stable")
        counts = np.bincount(flat, minlength=int(np.prod(d)))
        st = np.concatenate([[0], np.cumsum(counts)]) + sum(len(i) for i in items)
        los.append(lo)
        hs.append(h)
        dims.append(d)
        starts.append(st if not starts else st[1:])
        offs.append(offs[-1] + int(np.prod(d)))
        items.append(ids[order])
        ns.append(len(ids))
    return (np.array(los), np.array(hs), np.array(dims, np.int64), np.array(offs, np.int64),
            np.concatenate(starts).astype(np.int64), np.concatenate(items).astype(np.int64),
            np.array(ns, np.int64))


class GridSolid(SolidDistance):
    """:class:`scoria.psd_solid.SolidDistance` whose :meth:`rho` runs in the compiled
    kernels for points near the packing (one cell grid per radius class, searched in rings
    until no cell left can hold a closer sphere; the same exact value, bitwise on the
    benchmark's points, and 2.5x faster there). Points beyond the grids (where the rings
    would sweep whole grids) stay with the k-d trees. :meth:`nearest` (the point loop only,
    see ``compiled_nearest``) walks per class the cells in order of their distance bound,
    bounds every class after the first by the k-th surface distance found so far and merges
    into a running top k: the k-d trees' neighbours, in their order (on 2x10^4 benchmark
    points), 1.7x faster for 16, 2.7x for 32. Earlier grid versions without the bound and
    the running merge were no faster than the k-d trees."""

    def __init__(self, centres, radii, workers=1):
        super().__init__(centres, radii, workers=workers)
        self._add_grids()

    @classmethod
    def from_solid(cls, solid):
        """The same packing (and k-d trees) as ``solid``, with the compiled rho."""
        out = cls.__new__(cls)
        out.__dict__.update(solid.__dict__)
        out._add_grids()
        return out

    def _add_grids(self):
        self._grid = _grid_arrays(self.centres, [ids for ids, _, _ in self.classes], per_cell=1.0)
        self._r_hi = np.array([r for _, _, r in self.classes])
        items = self._grid[5]
        self._cs = np.ascontiguousarray(self.centres[items])   # in cell order
        self._rs = np.ascontiguousarray(self.radii[items])
        self._knn_grid = _grid_arrays(self.centres, [ids for ids, _, _ in self.classes], per_cell=2.0)
        self._knn_cs = np.ascontiguousarray(self.centres[self._knn_grid[5]])
        self._knn_rs = np.ascontiguousarray(self.radii[self._knn_grid[5]])
        self._off = _sorted_offsets()
        self._box = (self.centres.min(axis=0) - self.r_max, self.centres.max(axis=0) + self.r_max)

    #: False: the k-d tree rho of SolidDistance (the numpy path; see Opening.fast)
    compiled = True

    #: the compiled nearest() is used only when this is True (Opening sets it after its
    #: build, so the build's neighbours, whose ties order the enumeration, stay the k-d trees')
    compiled_nearest = False

    def nearest(self, points, k):
        if not (self.compiled and self.compiled_nearest):
            return super().nearest(points, k)
        pts = np.ascontiguousarray(points, dtype=float).reshape(-1, 3)
        lo, h, dims, off, start, items, n_cls = self._knn_grid
        kout = min(int(k), int(np.minimum(n_cls, int(k)).sum()))
        out = np.empty((len(pts), kout), np.int64)
        ok = np.empty(len(pts), np.bool_)
        grid_nearest(pts, int(k), self._knn_cs, self._knn_rs, lo, h, dims, off, start, items,
                     n_cls, self._r_hi, self._off[0], self._off[1], out, ok)
        if not ok.all():                                 # outside a grid, or far: k-d trees
            out[~ok] = super().nearest(pts[~ok], k)
        return out

    def rho(self, points, return_index=False):
        if not self.compiled:
            return super().rho(points, return_index=return_index)
        pts = np.ascontiguousarray(points, dtype=float).reshape(-1, 3)
        near = np.all((pts >= self._box[0]) & (pts <= self._box[1]), axis=1)
        if near.all():
            lo, h, dims, off, start, items, _ = self._grid
            best, arg = grid_rho(pts, self._cs, self._rs, lo, h, dims, off, start, items,
                                 self._r_hi)
        else:
            best = np.empty(len(pts))
            arg = np.empty(len(pts), np.int64)
            best[~near], arg[~near] = super().rho(pts[~near], return_index=True)
            if near.any():
                best[near], arg[near] = self.rho(pts[near], return_index=True)
        return (best, arg) if return_index else best


@_jit
def _fill_ball_grid(centres, radii, lo, h, dims, start, items, count_only):
    """Count (count_only: in start[cell + 1]) or file (in items, from start) the balls into
    every cell their bounding box meets (with 1e-9 of slack: the query's cell of a point in
    a ball, floor((x - lo) / h), is then always one of them)."""
    fill = start[:-1].copy()
    i_lo = np.empty(3, np.int64)
    i_hi = np.empty(3, np.int64)
    for b in range(len(radii)):
        rb = radii[b] * (1 + 1e-9)
        for a in range(3):
            i_lo[a] = min(max(int(math.floor((centres[b, a] - rb - lo[a]) / h - 1e-9)), 0), dims[a] - 1)
            i_hi[a] = min(max(int(math.floor((centres[b, a] + rb - lo[a]) / h + 1e-9)), 0), dims[a] - 1)
        for ia in range(i_lo[0], i_hi[0] + 1):
            for ib in range(i_lo[1], i_hi[1] + 1):
                for ic in range(i_lo[2], i_hi[2] + 1):
                    cell = (ia * dims[1] + ib) * dims[2] + ic
                    if count_only:
                        start[cell + 1] += 1
                    else:
                        items[fill[cell]] = b
                        fill[cell] += 1


@_jit
def ball_max_containing(points, centres, radii, values, lo, h, dims, start, items):
    """numpy: BallSet.max_containing over the filed balls: the largest value among those
    that contain each point (|x - c| <= r (1 + 1e-12)), -inf if none, and its index (-1)."""
    n = len(points)
    best = np.full(n, -np.inf)
    arg = np.full(n, -1, np.int64)
    for i in range(n):
        x = points[i]
        idx = 0
        for a in range(3):
            f = math.floor((x[a] - lo[a]) / h)
            if not (f >= 0 and f < dims[a]):
                idx = -1
                break
            idx = idx * dims[a] + int(f)
        if idx < 0:
            continue                            # outside every filed ball's bounding box
        for t in range(start[idx], start[idx + 1]):
            b = items[t]
            if not values[b] > best[i]:
                continue
            dx, dy, dz = x[0] - centres[b, 0], x[1] - centres[b, 1], x[2] - centres[b, 2]
            if math.sqrt((dx * dx + dy * dy) + dz * dz) <= radii[b] * (1 + 1e-12):
                best[i] = values[b]
                arg[i] = b
    return best, arg


class GridBalls:
    """:meth:`scoria.psd_opening.BallSet.max_containing` in the compiled kernels: the balls
    of radius <= ``big`` cells are filed in the cells of a grid that their bounding box
    meets (cell: twice the median radius), so a query reads one cell; the bigger ones stay in
    a BallSet (k-d tree classes), and the answer is the larger of the two. The containment
    test is the k-d path's (|x - c| <= r (1 + 1e-12)), so the values are the same; among
    balls of equal value another one may be returned."""

    def __init__(self, ballset, big=4.0):
        from .psd_opening import BallSet
        c, r, v = ballset.centres, ballset.radii, ballset.values
        ok = np.zeros(len(r), bool)
        ok[ballset.index] = True
        h = 2.0 * float(np.median(r[ok])) if ok.any() else 1.0
        small = ok & (r <= big * h)
        self.ids = np.nonzero(small)[0]
        cc, rr = np.ascontiguousarray(c[self.ids]), np.ascontiguousarray(r[self.ids])
        if len(rr):
            self.lo = (cc - rr[:, None]).min(axis=0)
            hi = (cc + rr[:, None]).max(axis=0)
        else:
            self.lo = hi = np.zeros(3)
        h = max(h, float((hi - self.lo).max()) / 400)          # at most ~400 cells per axis
        self.h = h
        self.dims = np.floor((hi - self.lo) / h).astype(np.int64) + 1
        start = np.zeros(int(np.prod(self.dims)) + 1, np.int64)
        _fill_ball_grid(cc, rr, self.lo, h, self.dims, start, np.zeros(0, np.int64), True)
        start = np.cumsum(start)
        self.items = np.empty(start[-1], np.int64)
        _fill_ball_grid(cc, rr, self.lo, h, self.dims, start, self.items, False)
        self.start = start
        self.cc, self.rr, self.vv = cc, rr, np.ascontiguousarray(v[self.ids])
        big_ids = np.nonzero(ok & ~small)[0]
        self.rest = BallSet(c[big_ids], r[big_ids], v[big_ids])
        self.rest_ids = big_ids

    def max_containing(self, points):
        pts = np.ascontiguousarray(points, float).reshape(-1, 3)
        best, arg = ball_max_containing(pts, self.cc, self.rr, self.vv, self.lo, self.h,
                                        self.dims, self.start, self.items)
        arg = np.where(arg >= 0, self.ids[np.maximum(arg, 0)], -1)
        if not len(self.rest_ids):
            return best, arg
        b2, a2 = self.rest.max_containing(pts)
        take = b2 > best
        best = np.where(take, b2, best)
        arg = np.where(take, self.rest_ids[np.maximum(a2, 0)], arg)
        return best, arg
