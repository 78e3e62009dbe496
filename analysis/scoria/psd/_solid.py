"""Distance from a point to the solid of a sphere packing, exact, for millions of points.

Definition: for spheres (c_i, r_i) the distance-to-solid ("additively weighted distance")
is ``rho(x) = min_i (|x - c_i| - r_i)`` (m); ``rho > 0`` in the void, ``< 0`` inside a grain.
``B(c, rho(c))`` is the largest ball centred at ``c`` that lies in the void.

:class:`SolidDistance`: a k-d tree on the centres alone is not enough for polydisperse
spheres (a big sphere far away by centre can be the nearest by surface), so the spheres are
split into radius classes (ratio <= 2) with one tree each; a class is searched deeper until
its k-th nearest centre, minus the class's largest radius, is no closer than the best found:
the result is exact, not approximate (k-d tree queries bounded by the best distance so far +
the class's largest radius). Its :meth:`~SolidDistance.nearest` gives the k spheres nearest
by surface.

:class:`GridSolid`: the same queries in the compiled kernels (numba, see
:mod:`scoria.psd._numba`): one uniform cell grid per radius class instead of the k-d trees,
for points near the packing; the same values bitwise, and the k-d trees' neighbours in their
order.

>>> import numpy as np
>>> s = SolidDistance(np.array([[0.0, 0, 0], [3.0, 0, 0]]), np.array([1.0, 0.5]))
>>> s.rho(np.array([[1.5, 0, 0]])).round(6).tolist()
[0.5]
"""
import math

import numpy as np
from scipy.spatial import cKDTree

from ._numba import _jit

#: radius ratio between the largest and smallest sphere of one k-d tree class
CLASS_RATIO = 2.0


class SolidDistance:
    """Exact ``rho(x)`` and nearest spheres (by surface distance) of a sphere packing.

    Parameters
    ----------
    centres : (N, 3) m.  radii : (N,) m, > 0.
    workers : threads of each k-d tree query (scipy ``workers``; 1 = single core).
    """

    def __init__(self, centres, radii, workers=1):
        self.workers = int(workers)
        self.centres = np.ascontiguousarray(centres, dtype=float).reshape(-1, 3)
        self.radii = np.ascontiguousarray(radii, dtype=float).reshape(-1)
        self.r_max = float(self.radii.max())
        lr = np.log(self.radii / self.radii.min()) / np.log(CLASS_RATIO)
        cls = np.floor(lr + 1e-12).astype(int)
        self.classes = []
        for k in np.unique(cls):
            ids = np.nonzero(cls == k)[0]
            self.classes.append((ids, cKDTree(self.centres[ids]), float(self.radii[ids].max())))

    def _class_query(self, tree, ids, pts, k):
        k = min(k, len(ids))
        d, j = tree.query(pts, k=k, workers=self.workers)
        if k == 1:
            d, j = d[:, None], j[:, None]
        return d, ids[j]

    def rho(self, points, return_index=False):
        """Exact distance-to-solid (m) of ``points`` (n, 3); optionally the nearest sphere id."""
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        n = len(pts)
        best = np.full(n, np.inf)
        arg = np.zeros(n, dtype=np.int64)
        # First guess: the nearest centre of every class.
        for ids, tree, _ in self.classes:
            d, j = tree.query(pts, k=1, workers=self.workers)
            val = d - self.radii[ids[j]]
            better = val < best
            best[better] = val[better]
            arg[better] = ids[j][better]
        # Exact: only centres closer than best + r_hi can beat the guess (bounded queries).
        # scipy's bound is a scalar: query groups of points with similar best distance.
        order = np.argsort(best)
        groups = np.array_split(order, max(1, min(16, n // 256)))
        for ids, tree, r_hi in self.classes:
            for grp in groups:
                self._refine(pts, best, arg, ids, tree, r_hi, grp)
        return (best, arg) if return_index else best

    def _refine(self, pts, best, arg, ids, tree, r_hi, todo):
        k = min(8, len(ids))
        while todo.size:
            bound = float(best[todo].max()) + r_hi
            d, j = tree.query(pts[todo], k=k, distance_upper_bound=bound, workers=self.workers)
            if k == 1:
                d, j = d[:, None], j[:, None]
            found = np.isfinite(d)
            jj = ids[np.where(found, j, 0)]
            add = np.where(found, d - self.radii[jj], np.inf)
            m = add.argmin(axis=1)
            val = add[np.arange(len(todo)), m]
            better = val < best[todo]
            best[todo[better]] = val[better]
            arg[todo[better]] = jj[np.arange(len(todo)), m][better]
            if k >= len(ids):
                break
            # look deeper only where the k-th centre could still beat this point's best
            todo = todo[found[:, -1] & (d[:, -1] - r_hi < best[todo])]
            k = min(4 * k, len(ids))

    def nearest(self, points, k):
        """Ids (n, k) of ``k`` spheres nearest by surface to each point, nearest first.

        Per class, the k nearest by centre are candidates; this is the exact answer for
        monodisperse classes and a superset-based good guess otherwise (callers verify
        their results with :meth:`rho`, which is exact).
        """
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        cand_d, cand_j = [], []
        for ids, tree, _ in self.classes:
            d, j = self._class_query(tree, ids, pts, k)
            cand_d.append(d - self.radii[j])
            cand_j.append(j)
        d = np.concatenate(cand_d, axis=1)
        j = np.concatenate(cand_j, axis=1)
        k = min(k, d.shape[1])
        part = np.argpartition(d, k - 1, axis=1)[:, :k] if d.shape[1] > k else np.argsort(d, axis=1)
        dd = np.take_along_axis(d, part, axis=1)
        order = np.argsort(dd, axis=1)
        return np.take_along_axis(np.take_along_axis(j, part, axis=1), order, axis=1)


# ---------------------------------------------------------------------------------------
# Compiled queries: one uniform cell grid per radius class (the classes of SolidDistance)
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
    """:class:`SolidDistance` whose :meth:`rho` runs in the compiled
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
