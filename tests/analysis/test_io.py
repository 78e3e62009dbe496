"""Reader of export folders and the cmc placement (scoria.io, scoria.domain)."""
import os

import numpy as np
import pytest

from packings import FINNEY, simple_cubic, write_run
from scoria.domain import Box, central_cube
from scoria.errors import ScoriaInputError
from scoria.io import load_packing, read_spheres


def test_read_spheres_roundtrip(tmp_path):
    c, r = simple_cubic(3, radius=1.5e-3)
    write_run(tmp_path / "run", c, r)
    c2, r2 = read_spheres(tmp_path / "run" / "spheres.txt")
    assert np.array_equal(c, c2) and np.array_equal(r, r2)


@pytest.mark.parametrize("body, lineno, what", [
    ("0 0 0 0.001\n0 0 x 0.001\n", 3, "not a number"),
    ("0 0 0 0.001\n0 0 0\n", 3, "expected 4 numbers"),
    ("0 0 0 nan\n", 2, "non-finite"),
    ("0 0 0 0.001\n\n1 1 1 -0.002\n", 4, "radius must be > 0"),
    ("0 0 0 0\n", 2, "radius must be > 0"),
])
def test_read_spheres_bad_line_names_file_and_line(tmp_path, body, lineno, what):
    f = tmp_path / "spheres.txt"
    f.write_text("#format x_y_z_r\n" + body)
    with pytest.raises(ScoriaInputError) as exc:
        read_spheres(f)
    assert f"{f}:{lineno}:" in str(exc.value) and what in str(exc.value)


def test_missing_file_and_empty(tmp_path):
    with pytest.raises(ScoriaInputError, match="not found"):
        read_spheres(tmp_path / "nope.txt")
    (tmp_path / "e.txt").write_text("#format x_y_z_r\n")
    with pytest.raises(ScoriaInputError, match="no spheres"):
        read_spheres(tmp_path / "e.txt")
    with pytest.raises(ScoriaInputError, match="run folder not found"):
        load_packing(tmp_path / "missing")


def test_load_run_only_spheres_infers_contacts_and_bbox(tmp_path):
    c, r = simple_cubic(3, radius=1e-3)
    p = load_packing(write_run(tmp_path / "sc", c, r))
    assert p.contacts_inferred and p.meta == {} and p.wall_contacts is None
    # 3x3x3 simple cubic: 3 axes * 3*3 rows * 2 bonds = 54 contacts
    assert len(p.contacts) == 54
    assert np.all(p.contacts.id1 < p.contacts.id2)
    assert np.allclose(np.abs(p.contacts.normal).max(axis=1), 1.0)
    assert np.all(np.isnan(p.contacts.fn))
    assert np.allclose(p.domain.lo, 0.0) and np.allclose(p.domain.hi, 6e-3)
    assert p.dmin == pytest.approx(2e-3) and p.dmax == pytest.approx(2e-3)
    assert p.name == "sc"


def test_load_run_meta_contacts_walls(tmp_path):
    c = np.array([[0.0, 0.0, 0.001], [0.002, 0.0, 0.001]])
    r = np.array([0.001, 0.001])
    meta = {"name": "demo", "sample": "sample1",
            "domain": {"min": [-0.01, -0.01, 0.0], "max": [0.01, 0.01, 0.02]}}
    write_run(tmp_path / "m", c, r, meta=meta,
              contacts=[(0, 1, 0.001, 0, 0.001, 2.0, 0, 0, 5.0, 1.0)],
              wall_contacts=[(0, "zmin", 0, 0, 0, 0, 0, -1, 3.0, 0.5),
                             (1, "floor", 0.002, 0, 0, 0, 0, -1, 3.0, 0.5)])
    p = load_packing(tmp_path / "m")
    assert not p.contacts_inferred and p.name == "demo" and p.sample == "sample1"
    assert p.contacts.normal[0].tolist() == [1.0, 0.0, 0.0]      # re-normalised
    assert p.contacts.fn.tolist() == [5.0]
    assert p.wall_contacts.id2.tolist() == [-1, -1]
    assert p.wall_contacts.wall.tolist() == ["zmin", "floor"]
    assert p.domain.hi.tolist() == [0.01, 0.01, 0.02]
    # meta.yaml's domain wins over the given one
    p2 = load_packing(tmp_path / "m", domain=Box([0, 0, 0], [1, 1, 1]))
    assert p2.domain.hi.tolist() == [0.01, 0.01, 0.02]


def test_contacts_naming_unknown_ids_rejected(tmp_path):
    c, r = simple_cubic(2)
    write_run(tmp_path / "bad", c, r, contacts=[(0, 1, 0, 0, 0, 1, 0, 0, 1, 0),
                                                (3, 8, 0, 0, 0, 1, 0, 0, 1, 0)])
    with pytest.raises(ScoriaInputError) as exc:
        load_packing(tmp_path / "bad")
    assert "contacts.csv:3:" in str(exc.value) and "id2 = 8" in str(exc.value)


def test_bad_meta_domain(tmp_path):
    c, r = simple_cubic(2)
    write_run(tmp_path / "bm", c, r, meta={"domain": {"min": [0, 0, 0], "max": [1, -1, 1]}})
    with pytest.raises(ScoriaInputError, match="meta.yaml: field 'domain'"):
        load_packing(tmp_path / "bm")


def test_central_cube_margin_and_error(tmp_path):
    c, r = simple_cubic(10, radius=1e-3)          # domain 0..20 mm, Dmin = Dmax = 2 mm
    p = load_packing(write_run(tmp_path / "sc10", c, r))
    cmc = central_cube(p, edge_over_dmax=6)       # 12 mm, centred at 10 mm, margin 4 mm
    assert cmc.edge == pytest.approx(0.012) and np.allclose(cmc.centre, 0.01)
    fits = central_cube(p, edge=0.012 - 1e-12)
    assert fits.volume == pytest.approx(0.012 ** 3)
    with pytest.raises(ScoriaInputError, match=r"largest cube that fits there is 0.012 m"):
        central_cube(p, edge=0.0125)
    with pytest.raises(ScoriaInputError, match="no cube fits"):
        central_cube(p, edge=0.001, centre=[0.001, 0.01, 0.01])
    assert central_cube(p, edge=0.004, centre=[0.006, 0.006, 0.006]).lo.tolist() == pytest.approx([0.004] * 3)


def test_box():
    b = Box([0, 0, 0], [1, 2, 3])
    assert b.volume == 6.0 and not b.is_cube
    with pytest.raises(ValueError):
        b.edge
    with pytest.raises(ValueError):
        Box([0, 0, 0], [1, 0, 1])


@pytest.mark.skipif(not os.path.isfile(FINNEY), reason="Finney data not present")
def test_finney_reads(tmp_path):
    c, r = read_spheres(FINNEY)
    assert c.shape == (4021, 3) and np.all(r == 1e-3)
    # A roughly spherical cluster ~37 radii across, centred near the origin.
    extent = c.max(axis=0) - c.min(axis=0)
    assert np.all((extent > 30e-3) & (extent < 45e-3))
    assert np.linalg.norm(c.mean(axis=0)) < 3e-3
