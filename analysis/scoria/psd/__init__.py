"""Pore size distribution of a sphere packing: opening diameters P(x), F3V(p), intrusion.

Definitions (lengths in m)
--------------------------
* ``rho(x) = min_i (|x - c_i| - r_i)``: the distance from x to the solid (every sphere is
  solid, also those outside the cmc); x is a void point where ``rho(x) > 0``.
* ``P(x)``: for a void point x, the diameter of the largest ball in the void that contains
  x, exact for the sphere geometry (no voxels).
* ``F3V(p) = Prob(P(x) <= p)`` over void points x uniform in the cmc, ``f3V = dF3V/dp``
  (1/m); the intrusion (Purcell) curve ``V(p) <= 1 - F3V(p)``.

Modules
-------
Private, one concept each; what callers use is re-exported here (``__all__``).

* ``_distribution``: :func:`analyze_psd` (the entry point of ``scoria psd`` and ``scoria
  analyze``), :func:`distribution`, the bootstrap, the void points;
* ``_opening``: :class:`Opening`, P(x) per point, which combines
* ``_solid`` (:class:`SolidDistance`, exact rho and nearest spheres),
  ``_enumeration`` (the Apollonius vertices: local maxima of rho),
  ``_balls`` (:class:`BallSet`: the largest vertex ball containing x) and
  ``_through`` (the largest void ball through x, its certificate, the skip test),
  on the closed-form ``_geometry`` (tangent balls);
* ``_intrusion``: :class:`Intrusion`; ``_voxel``: :class:`VoxelOpening` (an independent
  local-thickness check); ``_figures``: :func:`draw_psd_figures`;
* ``_numba``: whether the optional compiled kernels run (extra ``fast``); each kernel sits
  in the module of its numpy reference.

>>> import numpy as np
>>> F, f = distribution(np.array([1.0, 2.0, 2.0, 4.0]), np.array([0.0, 2.0, 4.0]))
>>> F.tolist()                                  # F3V(p): the fraction of P <= p
[0.0, 0.75, 1.0]
"""
from ._balls import BallSet
from ._distribution import (MIN_VOID_POINTS, N_BOOT, OVERLAP_WARN, analyze_psd, bootstrap, distribution,
                            overlap_check, sample_void_points)
from ._enumeration import apollonius_vertices, regular_simplices
from ._figures import draw_psd_figures
from ._geometry import fibonacci_directions, tangent_balls
from ._intrusion import Intrusion
from ._opening import Opening
from ._solid import SolidDistance
from ._through import CERT_TOL, GLOBAL_TOL, ball_through, caps_cover
from ._voxel import VoxelOpening

__all__ = [
    "analyze_psd", "distribution", "bootstrap", "sample_void_points", "overlap_check",
    "MIN_VOID_POINTS", "OVERLAP_WARN", "N_BOOT",
    "Opening", "SolidDistance", "BallSet", "Intrusion", "VoxelOpening", "draw_psd_figures",
    "apollonius_vertices", "regular_simplices", "tangent_balls", "fibonacci_directions",
    "ball_through", "caps_cover", "CERT_TOL", "GLOBAL_TOL",
]
