"""ParaView files of a real smoke specimen, written by YADE's own ``yade.export.VTKExporter``.

The export (scene/export.py) writes ``specimen-spheres-00000000.vtk`` (points with radius, YADE
body id, velocity, angular velocity) and ``specimen-intrs-00000000.vtk`` (one line cell per
sphere-sphere contact with normal and shear force vectors and magnitudes) into the staging
folder with the rest of the export. Checked against spheres.txt and contacts.csv of the same
export, so nothing here depends on the trajectory.
"""
import os

import numpy as np
import pytest

from scene.outdir import OWN_FILES, VTK_INTERACTIONS, VTK_SPHERES

pytestmark = pytest.mark.yade


def read_legacy_vtk(path):
    """A legacy ASCII POLYDATA file as {'points': (n, 3), 'lines': (m, 2), 'point': {name: array},
    'cell': {name: array}} (SCALARS as (n,), VECTORS as (n, 3)); VTK's "Simple Legacy" format."""
    tokens = open(path).read().split()
    out = {"points": None, "lines": None, "point": {}, "cell": {}}
    k, section, count = 0, None, 0
    while k < len(tokens):
        t = tokens[k]
        if t == "POINTS":
            n = int(tokens[k + 1])
            out["points"] = np.array(tokens[k + 3:k + 3 + 3 * n], float).reshape(n, 3)
            k += 3 + 3 * n
        elif t == "LINES":
            m = int(tokens[k + 1])
            out["lines"] = np.array(tokens[k + 3:k + 3 + 3 * m], int).reshape(m, 3)[:, 1:]
            k += 3 + 3 * m
        elif t in ("POINT_DATA", "CELL_DATA"):
            section, count = ("point" if t == "POINT_DATA" else "cell"), int(tokens[k + 1])
            k += 2
        elif t == "SCALARS":
            name = tokens[k + 1]
            start = k + 4 + (2 if tokens[k + 4] == "LOOKUP_TABLE" else 0)
            out[section][name] = np.array(tokens[start:start + count], float)
            k = start + count
        elif t == "VECTORS":
            name = tokens[k + 1]
            out[section][name] = np.array(tokens[k + 3:k + 3 + 3 * count], float).reshape(count, 3)
            k += 3 + 3 * count
        else:
            k += 1
    return out


def test_vtk_exporter_files_hold_the_spheres_and_contact_forces(smoke_specimen):
    folder = smoke_specimen("sample1")
    assert VTK_SPHERES in OWN_FILES and VTK_INTERACTIONS in OWN_FILES
    spheres = np.loadtxt(os.path.join(folder, "spheres.txt"), skiprows=1)
    contacts = np.loadtxt(os.path.join(folder, "contacts.csv"), delimiter=",", skiprows=1, ndmin=2)
    sph = read_legacy_vtk(os.path.join(folder, VTK_SPHERES))
    assert sph["points"].shape == (len(spheres), 3)
    assert set(sph["point"]) == {"radius", "id", "velocity", "angular_velocity"}
    # VTKExporter writes %g (6 significant digits); spheres.txt is in body-id order too
    np.testing.assert_allclose(sph["points"], spheres[:, :3], rtol=1e-5, atol=1e-8)
    np.testing.assert_allclose(sph["point"]["radius"], spheres[:, 3], rtol=1e-5)
    ids = sph["point"]["id"]
    assert np.all(np.diff(ids) > 0) and ids.dtype == float and np.all(ids == np.round(ids))
    for name in ("velocity", "angular_velocity"):
        assert sph["point"][name].shape == (len(spheres), 3) and np.isfinite(sph["point"][name]).all()

    intr = read_legacy_vtk(os.path.join(folder, VTK_INTERACTIONS))
    m = len(contacts)
    assert m > 0 and intr["points"].shape == (2 * m, 3) and intr["lines"].shape == (m, 2)
    assert set(intr["cell"]) == {"normal_force", "shear_force", "fn", "fs"}
    # the same contacts as contacts.csv: magnitudes agree (both exports read i.phys)
    np.testing.assert_allclose(np.sort(intr["cell"]["fn"]), np.sort(contacts[:, 8]), rtol=1e-5, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(intr["cell"]["normal_force"], axis=1), intr["cell"]["fn"],
                               rtol=1e-4, atol=1e-12)
    np.testing.assert_allclose(np.sort(intr["cell"]["fs"]), np.sort(contacts[:, 9]), rtol=1e-5, atol=1e-12)
    # line ends are sphere centres of the export
    gap = np.linalg.norm(intr["points"][:, None, :] - sph["points"][None, :, :], axis=2).min(axis=1)
    assert gap.max() < 1e-6
    assert not os.path.exists(os.path.join(folder, ".export.part"))
