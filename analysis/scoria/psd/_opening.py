"""Per-point opening diameter P(x) of the void of a sphere packing (Matheron's F3V):
:class:`Opening`.

Definition
----------
For a void point x, ``P(x)`` (m) is the diameter of the largest ball that lies in the void
(the complement of the union of ALL spheres) and contains x::

    P(x) / 2 = max { rho(c) : |c - x| <= rho(c) },   rho(c) = min_i |c - c_i| - r_i.

Algorithm (exact for the sphere geometry, no voxels)
----------------------------------------------------
The admissible set of centres ``{c : |c - x| <= rho(c)}`` is star-shaped about x, and the
best ball is one of two kinds:

A. x lies strictly inside it: then c is a local maximum of rho, a vertex of the additively
   weighted (Apollonius) Voronoi diagram. The vertices are enumerated once for the whole
   packing (:mod:`scoria.psd._enumeration`), and ``P_A(x)`` is the largest vertex ball
   containing x (:mod:`scoria.psd._balls`: k-d trees per radius class).
B. x lies on its boundary: ``P_B(x)``, the largest void ball through x, by inversion about x
   and a closed-form search over directions, certified globally optimal over the neighbours
   (:mod:`scoria.psd._through`).

``P(x) = 2 max(rho(x), P_A/2, P_B/2)``, with rho (exact) from :mod:`scoria.psd._solid`. B is
searched only where the cap test over the 16 neighbours cannot prove that no ball through x
beats the best ball found without it (``skip_through``; the result is the same as without
skipping). So every P(x) reported is certified: a void ball of that diameter containing x
exists (to ``CERT_TOL`` relative, against the exact rho of all spheres). P_B is the global
maximum over balls through x to ``GLOBAL_TOL`` (except for the rare balls bisected along
their ray, see :mod:`scoria.psd._through`); P_A relies on the enumeration reaching every
vertex.

Compiled path: with numba installed (extra ``fast``) the search for the ball through x, its
certificate, the skip test, the enumeration's swap step, rho near the packing, the
vertex-ball containment and the point loop's k nearest spheres run compiled kernels, each
beside its numpy reference (same algorithm, neighbours and tolerances, rounded as numpy
rounds; ``Opening(numba=False)`` or ``SCORIA_NO_NUMBA=1``: the numpy code, the reference;
see :mod:`scoria.psd._numba`). The build's k nearest spheres are scipy's k-d tree queries on
both paths.

The tests check against brute force over fine grids of candidate centres (simple cubic
lattice, random polydisperse packings), certified balls through x over 2,000 directions
(radius ratio 22), the analytic FCC hole sizes and a voxel method.

>>> import numpy as np
>>> c = np.array([[x, y, z] for x in (0, 2) for y in (0, 2) for z in (0, 2)], float)
>>> op = Opening(c, np.ones(8))
>>> round(float(op.diameters(np.array([[1.0, 1.0, 1.0]]))[0][0]), 6)   # 2 (sqrt 3 - 1)
1.464102
"""
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from scipy.spatial import Delaunay

from ._balls import BallSet, GridBalls
from ._enumeration import apollonius_vertices
from ._numba import enabled
from ._solid import GridSolid, SolidDistance
from ._through import _inverted, ball_through, caps_cover

#: spheres nearest to x (by surface) over which the ball through x is searched and skipped
N_NEIGHBOURS = 16
#: points per chunk of the point loop (a thread's unit of work)
CHUNK = 4096


class Opening:
    """Opening diameters P(x) of a sphere packing (see the module docstring).

    Parameters
    ----------
    centres : (N, 3) m, radii : (N,) m: ALL spheres (those outside the cmc included).
    cap : float, m, optional: radius used for a ball that is unbounded (point outside the
        packing's hull); default the packing's bounding-box diagonal.
    progress_stream : text stream for the build's progress lines (None: none).
    skip_through : skip the search for the ball through x where it provably cannot beat
        the best ball already found (:func:`caps_cover`). Default on; the results do not
        depend on it (the attribute may be changed later, to compare).
    workers : threads (1 = single core): the k-d tree queries of the build use ``workers``
        threads (scipy), :meth:`diameters` runs ``workers`` chunks of points at once
        (numpy and scipy release the GIL in their loops). Results do not depend on it.
    numba : use the compiled kernels (True / False); default
        :func:`scoria.psd._numba.enabled` (numba installed and ``SCORIA_NO_NUMBA`` unset).
        Same search, results equal to rounding. The attribute ``fast`` may be changed later.
    """

    def __init__(self, centres, radii, cap=None, progress_stream=None, workers=1, skip_through=True,
                 numba=None):
        fast = enabled(numba)
        self.skip_through = bool(skip_through)
        #: points whose search for a ball through x was skipped / all points, so far
        self.n_skipped = 0
        self.n_points = 0
        self._count_lock = threading.Lock()
        self.workers = max(1, int(workers))
        self.solid = (GridSolid if fast else SolidDistance)(centres, radii, workers=self.workers)
        self.fast = fast
        if len(self.solid.radii) < 5:
            raise ValueError("the opening needs at least 5 spheres (one Delaunay tetrahedron)")
        self._tri = None
        t0 = time.monotonic()
        ac, ar, amax = apollonius_vertices(self.solid, progress_stream=progress_stream, fast=self.fast)
        vc, vr = ac[amax], ar[amax]
        #: build timings (s) and counts
        self.build_info = {"enumeration_s": time.monotonic() - t0, "n_apollonius": len(ar)}
        # the point loop parallelises over chunks instead of inside each query
        self.solid.workers = 1
        if isinstance(self.solid, GridSolid):
            # the compiled k nearest for the point loop (the build kept the k-d trees': its
            # tied neighbours order the enumeration, so it stays bitwise the numpy build)
            self.solid.compiled_nearest = True
        self.vertex_centres, self.vertex_radii = vc, vr
        self.vertices = BallSet(vc, vr)
        self._grid_balls = None
        if self.fast:
            self._grid_balls = GridBalls(self.vertices)
        ext = self.solid.centres.max(axis=0) - self.solid.centres.min(axis=0)
        self.cap = float(np.linalg.norm(ext) + 2 * self.solid.r_max) if cap is None else float(cap)

    @property
    def fast(self):
        """Whether the compiled kernels run (:mod:`scoria.psd._numba`; may be switched to
        compare the paths on one build: False runs the numpy reference path)."""
        return self._fast

    @fast.setter
    def fast(self, value):
        self._fast = enabled(bool(value))
        if self._fast and not isinstance(self.solid, GridSolid):
            self.solid = GridSolid.from_solid(self.solid)
            self.solid.compiled_nearest = True
        if isinstance(self.solid, GridSolid):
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
        """P(x) (m) and the best balls' centres of one chunk of points: the largest of the
        ball centred at x, the vertex balls containing x (A) and the ball through x (B)."""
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
                self._grid_balls = GridBalls(self.vertices)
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
            rs, cs = ball_through(solid, x[search], nb[search], self.cap, self.fast)
            better = rs > r[search]
            r[search[better]] = rs[better]
            cen[search[better]] = cs[better]
        return 2.0 * r, cen
