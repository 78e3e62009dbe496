"""Small, real inputs of ``scoria report``: two analysed specimens, a calibrated sweep, a comparison.

``report_inputs(root)`` builds, in ``root`` (about 15 s):

* ``runs/sample1``, ``runs/sample2``: random polydisperse packings (:mod:`packings`) written as
  smoke-profile run folders and analysed by ``scoria analyze`` (sample 1 with a small PSD);
* ``sweep/``: four synthetic heaps (2 mu_f x 2 mu_r, the calibration tests' cone) calibrated by
  ``scoria calibrate`` into ``sweep/calibration``;
* ``compare/`` and ``history.jsonl``: ``scoria compare params/measurements/paper.yaml`` of both runs.

Returns a dict of those paths. The numbers are whatever the synthetic packings give: tests check
structure and provenance, never values.
"""
import os

import numpy as np
import yaml

from model_error_fixtures import run_scoria
from packings import random_polydisperse, write_run

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PAPER_YAML = os.path.join(ROOT, "params", "measurements", "paper.yaml")
ANALYZE_FAST = ["--points", "5000", "--sensitivity-points", "1000", "--quiet"]


def _specimen(root, sample, radius, psd):
    c, r = random_polydisperse(400, [0, 0, 0], [0.03, 0.03, 0.03], 0.6 * radius, 1.4 * radius, seed=1)
    meta = {"format_version": 1, "name": f"{sample}_fixture", "sample": sample, "kind": "specimen",
            "profile": "smoke", "seed": 1, "n_spheres": len(r),
            "params": {"specimen": {"box_side": 0.03, "truncate_below_mm": 1.0}, "material": {"Gs": 1.78}},
            "time_saving": {"density_scaling": 300.0, "unloaded_to_real_density": True},
            "effects": {"rolling_resistance": {"mu_r": 0.6}},
            "domain": {"min": [0.0, 0.0, 0.0], "max": [0.03, 0.03, 0.03]},
            "gsd_target": {"sieve_mm": [1.0, 2.0, 3.0], "passing_percent": [0.0, 50.0, 100.0]}}
    d = write_run(os.path.join(root, "runs", sample), c, r, meta=meta)
    extra = ["--psd-points", "200"] if psd else ["--no-psd"]
    res = run_scoria("analyze", d, "--cmc-edge-fit", "--out", os.path.join(d, "analysis"), *ANALYZE_FAST, *extra)
    assert res.returncode == 0, res.stderr
    return d


def _sweep(root):
    from scoria.repose import synthetic_cone
    sweep = os.path.join(root, "sweep")
    for mu_f in (0.5, 0.8):
        for mu_r in (0.2, 0.8):
            c, r = synthetic_cone(15.0 + 10.0 * mu_f + 15.0 * mu_r, 0.06, 0.002, seed=1)
            folder = os.path.join(sweep, f"mu_f={mu_f}_mu_r={mu_r}")
            os.makedirs(folder)
            np.savetxt(os.path.join(folder, "spheres.txt"), np.column_stack([c, r]), header="format x_y_z_r",
                       comments="#")
            meta = {"format_version": 1, "kind": "repose", "name": os.path.basename(folder), "sample": "sample1",
                    "profile": "smoke", "seed": 1, "params": {"material": {"mu_f": mu_f}},
                    "effects": {"rolling_resistance": {"mu_r": mu_r}}, "repose": {"floor_z": 0.0, "axis_xy": [0.0, 0.0]}}
            with open(os.path.join(folder, "meta.yaml"), "w") as fh:
                yaml.safe_dump(meta, fh)
    res = run_scoria("calibrate", sweep, "--target", "31", "--sigma", "1.5")
    assert res.returncode == 0, res.stderr
    return os.path.join(sweep, "calibration")


def report_inputs(root):
    """Build the inputs (module docstring) under ``root``; returns their paths."""
    root = os.fspath(root)
    s1 = _specimen(root, "sample1", 1.0e-3, psd=True)
    s2 = _specimen(root, "sample2", 0.7e-3, psd=False)
    cal = _sweep(root)
    history = os.path.join(root, "history.jsonl")
    res = run_scoria("compare", PAPER_YAML, s1, s2, "--out", os.path.join(root, "compare"), "--history", history)
    assert res.returncode == 0, res.stderr
    return {"sample1": s1, "sample2": s2, "calibration": cal, "compare": os.path.join(root, "compare"),
            "history": history}
