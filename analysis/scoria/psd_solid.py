"""Distance from a point to the solid of a sphere packing, exact, for millions of points.

Definition: for spheres (c_i, r_i) the distance-to-solid ("additively weighted distance")
is ``rho(x) = min_i (|x - c_i| - r_i)`` (m); ``rho > 0`` in the void, ``< 0`` inside a grain.
``B(c, rho(c))`` is the largest ball centred at ``c`` that lies in the void.

A k-d tree on the centres alone is not enough for polydisperse spheres (a big sphere far
away by centre can be the nearest by surface), so the spheres are split into radius
classes (ratio <= 2) with one tree each; a class is searched deeper until its k-th nearest
centre, minus the class's largest radius, is no closer than the best found: the result is
exact, not approximate (k-d tree queries bounded by the best distance so far + the class's largest radius).

>>> import numpy as np
>>> s = SolidDistance(np.array([[0.0, 0, 0], [3.0, 0, 0]]), np.array([1.0, 0.5]))
>>> s.rho(np.array([[1.5, 0, 0]])).round(6).tolist()
[0.5]
"""
import numpy as np
from scipy.spatial import cKDTree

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
