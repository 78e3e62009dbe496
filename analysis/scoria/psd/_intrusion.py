"""Mercury-intrusion (Purcell) variant of the pore size distribution.

Definition: a ball of diameter p intrudes the cmc where its centre can travel from outside
the cmc through the admissible set ``{c : rho(c) >= p/2}`` (rho: distance to the solid);
the intruded fraction ``V(p)`` is the fraction of the void of the cmc covered by such
reachable balls. Since every reachable ball is a void ball, ``V(p) <= 1 - F3V(p)``.

Algorithm
---------
The void is partitioned by the Delaunay tetrahedra of the sphere centres (cells). A cell's
capacity is the largest vertex ball (local maximum of rho) centred in it or passing one of
its faces; a face's throat is the ball tangent to its 3 spheres with its centre in their
plane (radius = exact rho there). A ball of radius r passes from cell to cell through a
face iff r <= throat. Cells whose ball centre lies outside the cmc (or on the hull of the
packing) are reached from outside. The reach level of each cell - the largest r at which it
is connected to the outside - is the bottleneck (widest-path) value, computed exactly on the
graph with a maximum spanning tree (``scipy.sparse.csgraph``) and one pass down the tree
(this is the union-find percolation "from large p to small" in one step).

Per void point x, the intrusion diameter is ``I(x) = 2 max min(r_B, reach(cell of B))`` over
the candidate balls B containing x: its own best ball (the one giving P(x)), every vertex
ball and every throat ball. ``V(p) = Prob(I(x) > p)``. Limitation (stated, tested): balls
that poke through a throat into the next cell without being centred on a vertex, a throat
or the point's best ball are not candidates, so V is a lower bound of the exact curve by at
most the volume of those caps.

>>> import numpy as np
>>> from scoria.domain import Box
>>> from scoria.psd import Opening
>>> g = np.arange(4) * 2.0                                  # 4^3 unit spheres, spacing 2
>>> c = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
>>> op = Opening(c, np.ones(len(c)))
>>> x = np.array([[3.0, 3.0, 3.0]])                         # centre of the middle cell
>>> P, centre, r = op.diameters(x)
>>> I = Intrusion(op, Box([2, 2, 2], [4, 4, 4])).diameters(x, centre, r)
>>> round(float(P[0]), 6), round(float(I[0]), 6)            # 2 (sqrt 3 - 1), 2 (sqrt 2 - 1): its throat
(1.464102, 0.828427)

The simple cubic lattice check over the whole curve: tests/analysis/test_psd.py
(``test_sc_intrusion_exact_below_throat_and_above_caps``).
"""
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import breadth_first_order, minimum_spanning_tree

from ._balls import BallSet
from ._geometry import tangent_balls


class Intrusion:
    """Reach levels of the Delaunay cells of an :class:`scoria.psd.Opening`.

    Parameters
    ----------
    opening : Opening (its Delaunay triangulation, vertex balls and solid).
    cmc : Box (m): the sample into which mercury intrudes from outside.
    """

    def __init__(self, opening, cmc):
        tri = opening.tri
        solid = opening.solid
        nt = len(tri.simplices)
        # Capacity of a cell: the largest vertex ball whose centre lies in it.
        vc, vr = opening.vertex_centres, opening.vertex_radii
        owner = tri.find_simplex(vc)
        cap = np.zeros(nt)
        okv = owner >= 0
        np.maximum.at(cap, owner[okv], vr[okv])
        cap_centre_out = np.zeros(nt, bool)
        # A cell is a source if its best ball centre lies outside the cmc.
        order = np.argsort(vr[okv])
        best_idx = np.full(nt, -1)
        best_idx[owner[okv][order]] = np.nonzero(okv)[0][order]
        has = best_idx >= 0
        cap_centre_out[has] = ~cmc.contains(vc[best_idx[has]])
        cap_centre_out |= np.any(tri.neighbors < 0, axis=1)
        # Faces between cells: the three shared spheres.
        t_idx, f_idx = np.nonzero(tri.neighbors >= 0)
        nb = tri.neighbors[t_idx, f_idx]
        keep = t_idx < nb
        t_idx, f_idx, nb = t_idx[keep], f_idx[keep], nb[keep]
        S = tri.simplices[t_idx]
        mask = np.ones((len(t_idx), 4), bool)
        mask[np.arange(len(t_idx)), f_idx] = False
        tri3 = S[mask].reshape(-1, 3)
        fc, fr = tangent_balls(solid.centres[tri3], solid.radii[tri3], plane=True)
        bad = ~np.isfinite(fr)
        fc[bad] = solid.centres[tri3[bad]].mean(axis=1)
        throat = np.maximum(solid.rho(fc), 0.0)
        # A cell holds at least the balls that pass its faces (degenerate lattices put a
        # vertex ball on the boundary of many tetrahedra, owned by only one of them).
        np.maximum.at(cap, t_idx, throat)
        np.maximum.at(cap, nb, throat)
        # Widest path from the outside: maximum spanning tree on weights w (as MST of big - w).
        src = np.nonzero(cap_centre_out)[0]
        n = nt + 1
        rows = np.concatenate([t_idx, np.full(len(src), nt)])
        cols = np.concatenate([nb, src])
        w = np.concatenate([throat, cap[src]])
        big = float(w.max(initial=0.0)) * 2.0 + 1.0
        g = coo_matrix((big - w, (rows, cols)), shape=(n, n)).tocsr()
        mst = minimum_spanning_tree(g)
        mst = mst + mst.T
        order, pred = breadth_first_order(mst, nt, directed=False, return_predecessors=True)
        reach = np.zeros(n)
        reach[nt] = np.inf
        kids = order[1:]
        wpred = big - np.asarray(mst.tocsr()[pred[kids], kids]).ravel()
        reach_l = reach.tolist()
        pred_l = pred.tolist()
        for node, wp in zip(kids.tolist(), wpred.tolist()):  # parents come first in BFS order
            reach_l[node] = min(reach_l[pred_l[node]], wp)
        reach = np.asarray(reach_l)
        self.reach = reach[:nt]
        self.tri = tri
        self.throat_centres, self.throat_radii = fc, throat
        self.throat_reach = np.maximum(self.reach[t_idx], self.reach[nb])
        vreach = np.where(okv, self.reach[np.maximum(owner, 0)], 0.0)
        self.balls = BallSet(np.concatenate([vc, fc]), np.concatenate([vr, throat]),
                             np.concatenate([np.minimum(vr, vreach),
                                             np.minimum(throat, self.throat_reach)]))

    def diameters(self, points, best_centres, best_radii):
        """Intrusion diameters I(x) (m) of void points, given their best balls (P = 2 r)."""
        cell = self.tri.find_simplex(best_centres)
        own = np.where(cell >= 0, np.minimum(best_radii, self.reach[np.maximum(cell, 0)]), best_radii)
        other, _ = self.balls.max_containing(points)
        return 2.0 * np.maximum(own, np.maximum(other, 0.0))
