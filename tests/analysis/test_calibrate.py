"""Calibration of (mu_f, mu_r) on synthetic sweeps whose angle is a known function of both."""
import json
import math
import os

import numpy as np
import pytest
import yaml

from scoria.calibrate import calibrate, collect, group_cells
from scoria.cli import main
from scoria.repose import synthetic_cone


def true_angle(mu_f, mu_r):
    """Known AR(mu_f, mu_r) (deg): 31 deg at the paper's (0.7, 0.6), degenerate along a line."""
    return 15.0 + 10.0 * mu_f + 15.0 * mu_r


def write_run(folder, c, r, mu_f, mu_r, seed):
    os.makedirs(folder, exist_ok=True)
    np.savetxt(os.path.join(folder, "spheres.txt"), np.column_stack([c, r]), header="format x_y_z_r", comments="#")
    meta = {"format_version": 1, "kind": "repose", "name": os.path.basename(folder), "sample": "sample1",
            "seed": seed, "params": {"material": {"mu_f": mu_f}},
            "effects": {"rolling_resistance": {"mu_r": mu_r}},
            "repose": {"floor_z": 0.0, "axis_xy": [0.0, 0.0]}}
    with open(os.path.join(folder, "meta.yaml"), "w") as fh:
        yaml.safe_dump(meta, fh)


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    root = tmp_path_factory.mktemp("sweep") / "repose_sweep"
    for mu_f in (0.4, 0.6, 0.8):
        for mu_r in (0.1, 0.5, 0.9):
            for seed in (1, 2):
                c, r = synthetic_cone(true_angle(mu_f, mu_r), 0.1, 0.0015, seed=seed)
                write_run(root / f"mu_f={mu_f}_mu_r={mu_r}_seed={seed}", c, r, mu_f, mu_r, seed)
    return root


def test_collect_groups_by_cell_with_seed_scatter(sweep):
    runs, excluded = collect(sweep)
    assert len(runs) == 18 and not excluded
    cells, pooled = group_cells(runs)
    assert len(cells) == 9 and all(c["n_seeds"] == 2 for c in cells)
    for c in cells:
        assert abs(c["angle_deg"] - true_angle(c["mu_f"], c["mu_r"])) < 1.0
    assert 0 < pooled < 1.0


def test_consistent_set_is_the_known_strip(sweep):
    cal = calibrate(sweep, target=31.0, sigma=1.0)
    tol = cal["tolerance_deg"]
    assert 1.0 <= tol < 2.0
    # Every consistent grid point truly has |AR - 31| within tol + the fit's small error,
    # and every point with a true AR within tol - margin is found.
    F, R, AR, ok = cal["_grid"]
    truth = true_angle(F, R)
    assert np.all(np.abs(truth[ok] - 31.0) <= tol + 1.0)
    assert np.all(ok[np.abs(truth - 31.0) <= tol - 1.0])
    # The strip spans the whole swept mu_f range: degenerate, stated plainly.
    assert cal["degenerate"]
    assert "cannot separate mu_f and mu_r" in cal["statement"]
    band = {round(b["mu_f"], 3): b for b in cal["consistent_band"]}
    for mu_f in (0.4, 0.6, 0.8):
        b = band[mu_f]
        on_line = (16.0 - 10.0 * mu_f) / 15.0
        assert b["mu_r_min"] - 0.05 <= on_line <= b["mu_r_max"] + 0.05
    # The paper's pair is on the level curve by construction.
    assert cal["paper_choice"]["consistent"]
    assert abs(cal["paper_choice"]["angle_deg"] - 31.0) < 1.0
    c = cal["closest_to_paper"]
    assert math.hypot(c["mu_f"] - 0.7, c["mu_r"] - 0.6) < 0.02
    assert c["dAR_dmu_r_deg"] == pytest.approx(15.0, abs=3.0)
    assert c["dAR_dmu_f_deg"] == pytest.approx(10.0, abs=3.0)


def test_target_outside_the_sweep_gives_no_pair(sweep):
    cal = calibrate(sweep, target=60.0, sigma=1.0)
    assert cal["closest_to_paper"] is None and not cal["consistent_band"]
    assert "outside the swept range" in cal["statement"]


def test_cli_writes_json_and_figures(sweep, tmp_path, capsys):
    out = tmp_path / "cal"
    assert main(["calibrate", str(sweep), "--target", "31", "--sigma", "1", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "cannot separate" in text and "deg" in text
    data = json.loads((out / "calibration.json").read_text())
    assert data["closest_to_paper"]["mu_r"] == pytest.approx(0.6, abs=0.05)
    for name in ("figure7_ar_vs_mu_r.png", "figure6_heaps.png", "calibration_map.png"):
        assert (out / name).stat().st_size > 10_000


def test_bad_sigma_and_missing_mu(sweep, tmp_path, capsys):
    assert main(["calibrate", str(sweep), "--sigma", "0", "--out", str(tmp_path / "o")]) == 2
    assert "--sigma" in capsys.readouterr().err
    bad = tmp_path / "bad_sweep"
    c, r = synthetic_cone(30.0, 0.1, 0.0015)
    write_run(bad / "run1", c, r, 0.5, 0.5, 1)
    meta = yaml.safe_load((bad / "run1" / "meta.yaml").read_text())
    del meta["params"]
    (bad / "run1" / "meta.yaml").write_text(yaml.safe_dump(meta))
    assert main(["calibrate", str(bad), "--out", str(tmp_path / "o2")]) == 2
    err = capsys.readouterr().err
    assert "run1/meta.yaml" in err and "mu_f" in err
    assert not (tmp_path / "o2").exists()
