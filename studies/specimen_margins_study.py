#!/usr/bin/env python3
"""The margins of tests/yade/test_specimen_yade.py over many seeds: what a smoke specimen gives.

    python3 studies/specimen_margins_study.py runs/studies/settling/runs/paper-*

For each exported smoke run (folders with meta.yaml) the quantities test_specimen_yade asserts on
simulated outcomes: core porosity (inset 2 Dmin), floor load over the real weight, largest
deviation of the mass GSD from the target (percentage points), largest relative overlap, the
coordination number. Prints per sample the min / mean / max and the test's bound, so the test's
docstring can say how much room each bound leaves on trajectories other than this CPU's. Runs
under any Python 3 with numpy (scene.packing, scene.gsd are pure Python).
"""
import glob
import json
import os
import statistics
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "yade_scripts"))

from scene import gsd, packing  # noqa: E402

#: (quantity, lower bound, upper bound) as asserted in tests/yade/test_specimen_yade.py
BOUNDS = {"core_porosity": (0.38, 0.53), "floor_load": (0.85, 1.2), "gsd_max_dev_pp": (None, 3.0),
          "max_relative_overlap": (None, 0.01), "coordination_number": (0.0, None)}


def measure(folder):
    run = packing.read_run(folder)
    meta = run["meta"]
    r = run["spheres"][:, 3]
    sieve, passing = meta["gsd_target"]["sieve_mm"], meta["gsd_target"]["passing_percent"]
    sim = gsd.mass_passing(2 * r / meta["size_scale"], sieve)
    n, _ = packing.core_porosity(run, inset=2 * 2 * r.min())
    return {"sample": meta["sample"], "seed": meta["seed"], "core_porosity": float(n),
            "floor_load": float(packing.wall_loads(run)["floor"]),
            "gsd_max_dev_pp": float(np.max(np.abs(sim - np.array(passing)))),
            "max_relative_overlap": float(packing.relative_overlaps(run).max()),
            "coordination_number": float(packing.coordination_number(run))}


def main(argv):
    import argparse
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folders", nargs="+", help="exported smoke run folders (globs allowed)")
    argv = ap.parse_args(argv).folders
    folders = [f for a in argv for f in sorted(glob.glob(a)) if os.path.isfile(os.path.join(f, "meta.yaml"))]
    if not folders:
        print("error: no exported run folders (with meta.yaml) given", file=sys.stderr)
        return 2
    rows = [measure(f) for f in folders]
    out = {}
    for sample in sorted({r["sample"] for r in rows}):
        rs = [r for r in rows if r["sample"] == sample]
        out[sample] = {"n_runs": len(rs), "seeds": sorted(r["seed"] for r in rs)}
        for q, (lo, hi) in BOUNDS.items():
            v = [r[q] for r in rs]
            out[sample][q] = {"min": min(v), "mean": statistics.mean(v), "max": max(v),
                              "sd": statistics.stdev(v) if len(v) > 1 else None, "bound": [lo, hi]}
            print(f"{sample} {q:22s} min {min(v):.4g} mean {statistics.mean(v):.4g} max {max(v):.4g} "
                  f"(n = {len(v)}; test bound [{lo}, {hi}])")
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
