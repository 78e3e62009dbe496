"""Closed-form geometry of the pore size distribution: tangent balls, hull weights, directions.

Definitions (lengths in m)
--------------------------
* A ball (c, r) is externally tangent to the sphere (c_i, r_i) iff ``|c - c_i| = r + r_i``.
  :func:`tangent_balls` solves this for 4 spheres (the Apollonius problem: none, one or two
  positive solutions), or for 3 with the centre in their plane (a throat): the differences
  of the squared equations are 3 linear equations in c, affine in r (Cramer's rule), and
  the first equation is then a quadratic in r. :func:`_tangent_pair` is its compiled twin
  for one quadruple (both solutions, the same formulas and rounding).
* :func:`_hull_weights`: barycentric weights of the origin in a tetrahedron of unit vectors;
  all >= 0 iff the origin lies in their convex hull (a tangent ball is a local maximum of
  rho iff its centre lies in the hull of its contact directions).
* :func:`fibonacci_directions`: n quasi-uniform unit vectors on the sphere.

>>> import numpy as np
>>> C = np.array([[[0.0, 0, 0], [2, 0, 0], [0, 2, 0], [0, 0, 2]]])   # 4 corners of a cube
>>> c, r = tangent_balls(C, np.ones((1, 4)))
>>> c.round(6).tolist(), round(float(r[0]), 6)                     # its centre, sqrt(3) - 1
([[1.0, 1.0, 1.0]], 0.732051)
"""
import math

import numpy as np

from ._numba import _cross3, _dot3, _jit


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


@_jit
def _tangent_pair(C, R, i0, i1, i2, i3, out):
    """Both balls externally tangent to spheres i0..i3 (numpy: :func:`tangent_balls` with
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


def _cross(x, y):
    """x cross y over the last axis (np.cross is several times slower on small stacks)."""
    x0, x1, x2 = x[..., 0], x[..., 1], x[..., 2]
    y0, y1, y2 = y[..., 0], y[..., 1], y[..., 2]
    return np.stack([x1 * y2 - x2 * y1, x2 * y0 - x0 * y2, x0 * y1 - x1 * y0], axis=-1)


def _dot(x, y):
    """x . y over the last axis."""
    return np.einsum("...d,...d->...", x, y)
