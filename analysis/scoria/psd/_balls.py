"""The largest of a set of balls that contains a point: the containment query of the opening.

Definition: for balls with centres c_j, radii r_j (m) and values v_j (m; v_j <= r_j, by
default r_j), a point x gets ``max {v_j : |x - c_j| <= r_j (1 + 1e-12)}`` (``-inf`` where
no ball contains it) and the index of that ball (:meth:`BallSet.max_containing`). Over the
Apollonius vertex balls this is P_A(x) / 2 of the opening; the intrusion runs it over vertex
and throat balls valued by their reach.

:class:`BallSet`: k-d trees per radius class (ratio 1.25), largest radii first; a class with
no ball reaching the points' bounding box is skipped (the huge balls outside the packing's
hull would saturate every query) and one with at most ``BRUTE_BALLS`` such balls is checked
by brute force. :class:`GridBalls`: its compiled twin (numba), a cell grid read at one cell
per query, with the same values.

>>> import numpy as np
>>> b = BallSet(np.array([[0.0, 0, 0], [0.5, 0, 0]]), np.array([1.0, 2.0]))
>>> b.max_containing(np.array([[0.9, 0, 0], [5.0, 0, 0]]))[0].tolist()
[2.0, -inf]
"""
import math

import numpy as np
from scipy.spatial import cKDTree

from ._numba import _jit

#: classes with at most this many balls near the query points are checked by brute force
BRUTE_BALLS = 32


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
    """:meth:`BallSet.max_containing` in the compiled kernels: the balls
    of radius <= ``big`` cells are filed in the cells of a grid that their bounding box
    meets (cell: twice the median radius), so a query reads one cell; the bigger ones stay in
    a BallSet (k-d tree classes), and the answer is the larger of the two. The containment
    test is the k-d path's (|x - c| <= r (1 + 1e-12)), so the values are the same; among
    balls of equal value another one may be returned."""

    def __init__(self, ballset, big=4.0):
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
