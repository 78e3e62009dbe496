"""Analytic sphere packings for tests (metres), and a writer of export folders.

* :func:`simple_cubic` - spacing 2r, porosity 1 - pi/6, coordination 6, normals on the axes;
* :func:`fcc` - cubic cell a = 2 sqrt(2) r, porosity 1 - pi/(3 sqrt 2), coordination 12,
  normals along <110> (elevations 0 and +-45 deg);
* :func:`single_sphere` - one sphere;
* :func:`random_polydisperse` - random sequential addition of non-overlapping spheres;
* :func:`write_run` - a folder in the export format (docs/contracts.md).

>>> c, r = simple_cubic(3, radius=1e-3)
>>> c.shape, r.shape
((27, 3), (27,))
"""
import os

import numpy as np


def simple_cubic(n, radius=1e-3, origin=(0.0, 0.0, 0.0)):
    """n x n x n simple cubic lattice of touching spheres; first centre at ``origin + r``."""
    idx = np.arange(n)
    g = np.stack(np.meshgrid(idx, idx, idx, indexing="ij"), axis=-1).reshape(-1, 3)
    centres = np.asarray(origin, dtype=float) + radius + 2.0 * radius * g
    return centres, np.full(len(centres), float(radius))


def fcc(n_cells, radius=1e-3, origin=(0.0, 0.0, 0.0)):
    """FCC lattice of touching spheres, ``n_cells`` cubic cells per axis (4 spheres/cell).

    Cell edge ``a = 2 sqrt(2) r``; centres at ``origin + a (i + basis)``; the spheres of the
    periodic lattice that lie in ``[origin, origin + n a)`` are returned (no boundary copies).
    """
    a = 2.0 * np.sqrt(2.0) * radius
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    idx = np.arange(n_cells)
    g = np.stack(np.meshgrid(idx, idx, idx, indexing="ij"), axis=-1).reshape(-1, 1, 3)
    centres = (g + basis[None]).reshape(-1, 3) * a + np.asarray(origin, dtype=float)
    return centres, np.full(len(centres), float(radius))


def single_sphere(centre=(0.0, 0.0, 0.0), radius=1e-3):
    return np.asarray([centre], dtype=float), np.array([float(radius)])


def random_polydisperse(n, box_lo, box_hi, r_min, r_max, seed=0, max_tries=200000):
    """Random sequential addition: up to ``n`` non-overlapping spheres inside the box.

    Radii uniform in [r_min, r_max], tried largest first; each sphere lies fully inside the
    box. Returns (centres, radii); fewer than n spheres if ``max_tries`` runs out.
    """
    rng = np.random.default_rng(seed)
    lo = np.asarray(box_lo, dtype=float)
    hi = np.asarray(box_hi, dtype=float)
    radii = np.sort(rng.uniform(r_min, r_max, n))[::-1]
    cs, rs = [], []
    tries = 0
    for r in radii:
        while tries < max_tries:
            tries += 1
            x = rng.uniform(lo + r, hi - r)
            if cs:
                d = np.linalg.norm(np.asarray(cs) - x, axis=1)
                if np.any(d < np.asarray(rs) + r):
                    continue
            cs.append(x)
            rs.append(r)
            break
    return np.asarray(cs).reshape(-1, 3), np.asarray(rs)


def write_run(folder, centres, radii, meta=None, contacts=None, wall_contacts=None):
    """Write an export folder: spheres.txt, and meta.yaml / contacts.csv when given.

    ``contacts`` is a list of rows ``(id1, id2, cx, cy, cz, nx, ny, nz, fn, fs)``;
    ``wall_contacts`` rows ``(id1, wall, cx, ...)``.
    """
    import yaml

    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "spheres.txt"), "w") as fh:
        fh.write("#format x_y_z_r\n")
        for (x, y, z), r in zip(np.asarray(centres), np.asarray(radii)):
            fh.write(f"{float(x)!r} {float(y)!r} {float(z)!r} {float(r)!r}\n")
    if meta is not None:
        with open(os.path.join(folder, "meta.yaml"), "w") as fh:
            yaml.safe_dump(meta, fh)
    if contacts is not None:
        with open(os.path.join(folder, "contacts.csv"), "w") as fh:
            fh.write("id1,id2,cx,cy,cz,nx,ny,nz,fn,fs\n")
            for row in contacts:
                fh.write(",".join(str(v) for v in row) + "\n")
    if wall_contacts is not None:
        with open(os.path.join(folder, "wall_contacts.csv"), "w") as fh:
            fh.write("id1,wall,cx,cy,cz,nx,ny,nz,fn,fs\n")
            for row in wall_contacts:
                fh.write(",".join(str(v) for v in row) + "\n")
    return folder


FINNEY = os.path.join(os.path.dirname(__file__), os.pardir, os.pardir, os.pardir, "shared", "data",
                      "finney", "spheres.txt")
if not os.path.isfile(FINNEY):
    FINNEY = "/work/shared/data/finney/spheres.txt"
