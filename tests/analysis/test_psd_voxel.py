"""The exact opening agrees with an independent voxel method within its resolution."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from test_psd_opening import random_void_points, rsa_packing  # noqa: E402

from scoria.psd import Opening, VoxelOpening, distribution  # noqa: E402


def test_f3v_agrees_with_voxel_local_thickness():
    c, r = rsa_packing(320, 10.0, 0.4, 1.4, seed=3)
    op = Opening(c, r)
    x = random_void_points(op, [3.5] * 3, [6.5] * 3, 3000, seed=3)
    P = op.diameters(x)[0]
    h = 0.06
    vo = VoxelOpening(c, r, [3.5] * 3, [6.5] * 3, h=h, pad=2.0)
    Pv = vo.diameters(x)
    grid = np.linspace(0, P.max(), 60)
    F, _ = distribution(P, grid)
    Fv, _ = distribution(Pv[Pv > 0], grid)
    # Within the resolution: the voxel curve lies between the exact one shifted by +-3 h in p
    # (EDT to voxel centres, the voxel holding x, the discrete radii), up to sampling noise.
    F_lo, _ = distribution(P, grid - 3 * h)
    F_hi, _ = distribution(P, grid + 3 * h)
    assert np.all(Fv >= F_lo - 0.02) and np.all(Fv <= F_hi + 0.02)
    # and the per-point medians agree to a voxel
    assert abs(np.median(Pv) - np.median(P)) < 2 * h
    # the voxel method is not trivially equal: it does differ at the voxel scale
    assert np.mean(np.abs(Pv - P)) > 1e-3
