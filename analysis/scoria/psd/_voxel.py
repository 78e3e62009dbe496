"""Independent voxel estimate of the opening diameter (local thickness), for validation.

Definition (the classic image method, e.g. PoreSpy's local thickness): voxelise the packing
at spacing h (a voxel is solid if its centre lies in a sphere), take the Euclidean distance
transform ``dt`` of the void (``scipy.ndimage.distance_transform_edt``, distance to the
nearest solid voxel centre), then for radii r from large to small mark every voxel within r
of a voxel with ``dt >= r`` (a second distance transform of those seeds): the opening
diameter of a voxel is ``2 r`` for the largest r that marks it. Resolution: about h in P.

>>> import numpy as np
>>> g = np.arange(4) * 2.0 + 1
>>> c = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
>>> vo = VoxelOpening(c, np.ones(len(c)), [2, 2, 2], [6, 6, 6], h=0.1, pad=1.0)
>>> bool(abs(vo.diameters(np.array([[4.0, 4.0, 4.0]]))[0] / 2 - (3 ** 0.5 - 1)) < 0.1)   # ~h
True
"""
import numpy as np
from scipy import ndimage

from ._solid import SolidDistance


class VoxelOpening:
    """Local-thickness opening on a grid of spacing ``h`` (m) covering [lo - pad, hi + pad].

    Parameters
    ----------
    centres (N, 3), radii (N,) : spheres (m).  lo, hi : box of interest (m).
    h : voxel edge (m).  pad : margin (m) around the box so balls centred outside it count
        (use at least the largest pore radius).  n_levels : number of radii tried (default:
        one per h/2 step up to the largest distance).
    """

    def __init__(self, centres, radii, lo, hi, h, pad, n_levels=None):
        self.h = float(h)
        self.origin = np.asarray(lo, float) - pad
        top = np.asarray(hi, float) + pad
        shape = np.ceil((top - self.origin) / self.h).astype(int)
        axes = [self.origin[i] + self.h * (np.arange(shape[i]) + 0.5) for i in range(3)]
        g = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)
        solid = SolidDistance(centres, radii).rho(g).reshape(tuple(shape)) < 0
        dt = ndimage.distance_transform_edt(~solid) * self.h
        rmax = float(dt.max())
        levels = np.arange(rmax, 0.0, -0.5 * self.h) if n_levels is None else np.linspace(rmax, 0, n_levels, endpoint=False)
        thick = np.zeros(dt.shape)
        for r in levels:
            seeds = dt >= r
            if not seeds.any():
                continue
            reach = ndimage.distance_transform_edt(~seeds) * self.h <= r
            thick = np.where(reach & (thick == 0) & ~solid, r, thick)
        self.thickness = thick
        self.n_voxels = int(np.prod(shape))

    def diameters(self, points):
        """Opening diameter (m) of the voxel holding each point (n, 3)."""
        idx = np.floor((np.asarray(points, float) - self.origin) / self.h).astype(int)
        idx = np.clip(idx, 0, np.array(self.thickness.shape) - 1)
        return 2.0 * self.thickness[idx[:, 0], idx[:, 1], idx[:, 2]]
