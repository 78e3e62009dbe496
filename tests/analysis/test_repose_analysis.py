"""Angle-of-repose measurement (scoria.repose) on heaps of known angle."""
import json
import math
import os
import sys

import numpy as np
import pytest
import yaml

from scoria.cli import main
from scoria.errors import ScoriaInputError
from scoria.repose import angle_of_repose, measure_run, synthetic_cone

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.mark.parametrize("angle", [25.0, 31.0, 40.0])
@pytest.mark.parametrize("seed", [0, 1])
def test_cone_fit_recovers_synthetic_cone(angle, seed):
    # 16-30 grains tall: the surface is resolved finely enough for a 1 degree answer.
    c, r = synthetic_cone(angle, base_radius=0.1, grain_radius=0.0015, seed=seed)
    res = angle_of_repose(c, r, floor_z=0.0, axis_xy=(0.0, 0.0))
    assert abs(res["angle_of_repose_deg"] - angle) < 1.0
    lo, hi = res["angle_of_repose_ci95"]
    assert lo < res["angle_of_repose_deg"] < hi and hi - lo < 3.0
    # The independent height/diameter method agrees within its coarser resolution.
    assert abs(res["angle_of_repose_methods"]["height_diameter"] - angle) < 2.0
    assert res["heap_height"] == pytest.approx(0.1 * math.tan(math.radians(angle)), rel=0.1)


def test_axis_found_without_being_given_and_floor_offset():
    c, r = synthetic_cone(31.0, 0.1, 0.0015, seed=3, floor_z=0.25)
    c[:, :2] += [0.3, -0.2]
    res = angle_of_repose(c, r, floor_z=0.25)
    assert res["axis_xy"] == pytest.approx([0.3, -0.2], abs=0.003)
    assert abs(res["angle_of_repose_deg"] - 31.0) < 1.0


def test_sectors_show_an_asymmetric_heap():
    # Half 25 deg (x < 0), half 40 deg (x > 0): the sector angles must split accordingly
    # and the sector scatter must widen the interval.
    c25, r25 = synthetic_cone(25.0, 0.1, 0.0015, seed=4)
    c40, r40 = synthetic_cone(40.0, 0.1, 0.0015, seed=5)
    c = np.vstack([c25[c25[:, 0] < 0], c40[c40[:, 0] >= 0]])
    r = np.concatenate([r25[c25[:, 0] < 0], r40[c40[:, 0] >= 0]])
    res = angle_of_repose(c, r, 0.0, (0.0, 0.0), n_sectors=8)
    by_sector = {s["sector"]: s["angle_deg"] for s in res["sectors"]}
    # sectors 0..7 span azimuth -180..180: 0, 7 (x < 0, |az| > 135) and 3, 4 (x > 0, |az| < 45)
    assert by_sector[0] < 28 and by_sector[7] < 28
    assert by_sector[3] > 36 and by_sector[4] > 36
    assert res["sector_scatter_sd_deg"] > 4
    sym = angle_of_repose(c40, r40, 0.0, (0.0, 0.0))
    width = lambda x: x["angle_of_repose_ci95"][1] - x["angle_of_repose_ci95"][0]
    assert width(res) > 3 * width(sym)


def test_flat_layer_is_refused():
    rng = np.random.default_rng(0)
    c = np.column_stack([rng.uniform(-0.1, 0.1, 500), rng.uniform(-0.1, 0.1, 500), np.full(500, 0.002)])
    from scoria.errors import ScoriaInputError
    with pytest.raises(ScoriaInputError, match="flatter than one grain layer"):
        angle_of_repose(c, np.full(500, 0.002), 0.0)


def _write_run(folder, c, r, meta):
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "spheres.txt"), "w") as fh:
        fh.write("#format x_y_z_r\n")
        for (x, y, z), rad in zip(c, r):
            fh.write(f"{float(x)!r} {float(y)!r} {float(z)!r} {float(rad)!r}\n")
    with open(os.path.join(folder, "meta.yaml"), "w") as fh:
        yaml.safe_dump(meta, fh)


def test_cli_writes_contract_json(tmp_path, capsys):
    c, r = synthetic_cone(31.0, 0.1, 0.0015, seed=6, floor_z=0.01)
    run = tmp_path / "heap"
    _write_run(run, c, r, {"format_version": 1, "kind": "repose", "name": "heap", "sample": "sample1",
                           "repose": {"floor_z": 0.01, "axis_xy": [0.0, 0.0]}})
    assert main(["repose", str(run)]) == 0
    out = capsys.readouterr().out
    assert "deg" in out and "mm" in out and "95 %" in out
    # its own default folder: RUN/analysis belongs to `scoria analyze` (issue 12)
    assert not (run / "analysis").exists()
    data = json.loads((run / "repose" / "analysis.json").read_text())
    for key in ("angle_of_repose_deg", "angle_of_repose_ci95", "angle_of_repose_methods",
                "heap_height", "heap_base_diameter", "sectors"):
        assert key in data
    assert abs(data["angle_of_repose_deg"] - 31.0) < 1.0
    assert set(data["angle_of_repose_methods"]) >= {"cone_fit", "height_diameter"}
    # the side view is the analysis' figure (the yade side only exports spheres): a real PNG
    png = (run / "repose" / "heap.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5000


def test_plug_carried_up_by_the_vessel_is_not_a_heap(tmp_path, capsys):
    """A dense column can jam in the lifted cylinder (a smoke heap of the joint paper-gap study,
    seed 3, left a plug at 0.12-0.18 m over a 0.087 m column and read as 83 deg)."""
    c, r = synthetic_cone(31.0, 0.1, 0.0015, seed=6, floor_z=0.0)
    meta = {"format_version": 1, "kind": "repose", "name": "heap", "sample": "sample1",
            "repose": {"floor_z": 0.0, "axis_xy": [0.0, 0.0], "fill_top": 0.09}}
    _write_run(tmp_path / "heap", c, r, meta)
    assert main(["repose", str(tmp_path / "heap")]) == 0          # every grain below the top: a heap
    plug = np.column_stack([np.zeros(5), np.zeros(5), 0.14 + 0.004 * np.arange(5)])
    _write_run(tmp_path / "plug", np.vstack([c, plug]), np.concatenate([r, np.full(5, 0.0015)]), meta)
    capsys.readouterr()
    assert main(["repose", str(tmp_path / "plug")]) == 2
    err = capsys.readouterr().err
    assert "5 of" in err and "carried up by the lifted vessel" in err
    assert not (tmp_path / "plug" / "repose").exists()
    # the studies' pools leave such a run out by this phrase (they never import scoria)
    sys.path.insert(0, os.path.join(ROOT, "studies"))
    from model_error_loop_study import NOT_A_HEAP
    assert NOT_A_HEAP in err


def test_cli_bad_input_exit_2_nothing_written(tmp_path, capsys):
    run = tmp_path / "broken"
    os.makedirs(run)
    (run / "spheres.txt").write_text("#format x_y_z_r\n0 0 0.001 0.001\n0 0 abc 0.001\n")
    assert main(["repose", str(run), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "spheres.txt:3" in err
    assert not (tmp_path / "out").exists()


from packings import FINNEY  # noqa: E402  (../shared beside the repo, as in CI)


@pytest.mark.parametrize("angle", [25.0, 31.0, 40.0])
@pytest.mark.parametrize("floor_z", [-0.012, -0.010])
def test_cone_carved_from_finney_packing_lies_in_its_ci(angle, floor_z):
    # A real random close packing (Finney, 1 mm spheres) carved into a small cone (~5 grains tall):
    # too coarse for 1 degree, but the reported 95 % interval must contain the true angle.
    if not os.path.isfile(FINNEY):
        pytest.skip("Finney data set not available")
    from scoria.io import read_spheres
    c, r = read_spheres(FINNEY)
    c = c - c.mean(axis=0)
    rc = np.hypot(c[:, 0], c[:, 1])
    t = math.tan(math.radians(angle))
    keep = ((c[:, 2] - r >= floor_z - 1e-4) & (c[:, 2] + r <= floor_z + (0.016 - rc) * t)
            & (np.linalg.norm(c, axis=1) < 0.0175))
    res = angle_of_repose(c[keep], r[keep], floor_z=floor_z - 1e-4, axis_xy=(0.0, 0.0))
    lo, hi = res["angle_of_repose_ci95"]
    assert lo < angle < hi
    assert hi - lo < 30.0


def test_a_column_that_stood_is_flagged_not_read_as_a_heap(tmp_path, capsys):
    """A cohesive column can stand after the lift (the smoke column at 10-15 kPa kept 93-99 % of
    its height; its cone fit read 1.4 or 48 deg). A cone from a column twice its height slumped;
    a cylinder of grains as tall as the column stood."""
    c, r = synthetic_cone(31.0, 0.1, 0.0015, seed=6, floor_z=0.0)
    height = float(np.max(c[:, 2] + r))
    meta = {"format_version": 1, "kind": "repose", "name": "heap", "sample": "sample1",
            "repose": {"floor_z": 0.0, "axis_xy": [0.0, 0.0], "fill_top": 2 * height}}
    _write_run(tmp_path / "heap", c, r, meta)
    assert main(["repose", str(tmp_path / "heap")]) == 0
    heap = json.loads((tmp_path / "heap" / "repose" / "analysis.json").read_text())
    assert heap["column_stood"] is False and 0.4 < heap["height_retained"] < 0.6
    g = 0.003                                            # grain diameter
    xy = [(x, y) for x in np.arange(-0.04, 0.0401, g) for y in np.arange(-0.04, 0.0401, g) if x * x + y * y <= 0.04 ** 2]
    col = np.array([(x, y, z) for z in np.arange(g / 2, 0.15, g) for x, y in xy])
    meta["repose"]["fill_top"] = 0.15
    _write_run(tmp_path / "column", col, np.full(len(col), g / 2), meta)
    capsys.readouterr()
    assert main(["repose", str(tmp_path / "column")]) == 0
    assert "column STOOD" in capsys.readouterr().out
    stood = json.loads((tmp_path / "column" / "repose" / "analysis.json").read_text())
    assert stood["column_stood"] is True and stood["height_retained"] > 0.95


def test_the_vessels_drag_is_read_from_meta_and_a_bad_record_is_refused(tmp_path):
    """meta.yaml repose.lift_drag (the lift's force samples per tenth of its distance) gives
    cylinder_drag_fraction, the mean over the first 30 % over the weight; a run without it (older
    code) has none; a record of the wrong length is refused naming the field."""
    c, r = synthetic_cone(31.0, 0.1, 0.0015, seed=6, floor_z=0.0)
    meta = {"format_version": 1, "kind": "repose", "name": "heap", "sample": "sample1",
            "repose": {"floor_z": 0.0, "axis_xy": [0.0, 0.0]}}
    _write_run(tmp_path / "old", c, r, meta)
    assert main(["repose", str(tmp_path / "old")]) == 0
    assert "cylinder_drag_fraction" not in json.loads((tmp_path / "old" / "repose" / "analysis.json").read_text())
    meta["repose"]["lift_drag"] = {"bins": 10, "weight_n": 4.0, "samples": [3] * 10,
                                   "sum_n": [3.0, 2.4, 1.2] + [0.0] * 7}
    _write_run(tmp_path / "new", c, r, meta)
    assert main(["repose", str(tmp_path / "new")]) == 0
    res = json.loads((tmp_path / "new" / "repose" / "analysis.json").read_text())
    assert res["cylinder_drag_fraction"] == pytest.approx((3.0 + 2.4 + 1.2) / 9 / 4.0)
    assert res["lift_drag_profile"][0] == pytest.approx(0.25) and len(res["lift_drag_profile"]) == 10
    meta["repose"]["lift_drag"]["sum_n"] = [1.0, 2.0]
    _write_run(tmp_path / "bad", c, r, meta)
    with pytest.raises(ScoriaInputError, match="repose.lift_drag"):
        measure_run(str(tmp_path / "bad"))
