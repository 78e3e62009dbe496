#!/usr/bin/env python3
"""Study (issue 18): what the paper's sphere counts and its expected grains per area say about
how it reduced its grain size distributions. No simulation; seconds.

    python3 studies/paper_reduction_study.py [--cuts 0,1.18,1.7,2.36,3.35,4.2,4.75] [--out DIR]

The paper builds a 30 cm cube of 70,000 (sample 1) and 90,000 (sample 2) spheres, far fewer than
the full sieve curves need, without saying how it reduced them; it also gives the expected number
of grains a horizontal plane cuts per unit area, 6.93e4 and 2.05e5 (section 4.2, Figure 11). For
each sample and each cut size (0 = the full curve) this prints, at the paper's porosity 0.39:
the curve's Cu, the spheres a 30 cm cube holds, and its expected intercepts per area N_A = N_V
E[D] (``scene.gsd.intercepts_per_area``). Then the bound no reduction can beat: N spheres no
larger than Dmax in a volume V cut at most (N / V) Dmax grains per unit area of a plane, so the
paper's N_A can come from its 70,000 / 90,000-sphere specimens only if it is below that bound.

Reads params/samples/sample{1,2}.yaml, params/paper_reference.yaml and the paper's porosity in
params/measurements/paper.yaml; writes OUT/summary.json (and nothing else) with --out. Exit 2
(one line) on a bad --cuts list or an --out that is a file.
"""
import argparse
import json
import os
import sys

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "yade_scripts"))
sys.path.insert(0, os.path.join(ROOT, "analysis"))

from scene import gsd  # noqa: E402
from scoria.cli import OneLineParser  # noqa: E402

SAMPLES = ("sample1", "sample2")
EDGE_M = 0.30   # the paper's cube (paper_reference.yaml specimen.edge_m)


def _load(rel):
    with open(os.path.join(ROOT, rel)) as f:
        return yaml.safe_load(f)


def paper_values():
    """The paper's sphere counts, N_A and porosity per sample, from the params files."""
    ref = _load("params/paper_reference.yaml")
    meas = _load("params/measurements/paper.yaml")["observables"]
    out = {}
    for s in SAMPLES:
        n = [o["value"] for o in meas if o["name"] == "porosity" and o.get("sample") == s]
        out[s] = {"n_spheres": ref["samples"][s]["n_spheres"]["value"],
                  "intercepts_per_area": ref["samples"][s]["expected_grains_per_area"]["value"],
                  "porosity": n[0]}
    return out


def curve_row(sizes, passing, cut_mm, porosity, edge_m=EDGE_M):
    """Cu, spheres in a cube of ``edge_m`` and N_A (1/m^2) of the curve cut below ``cut_mm``."""
    sizes, passing = gsd.truncate_below(sizes, passing, cut_mm)     # unchanged at cut <= Dmin
    c = gsd.coefficients(sizes, passing)
    n_cube = gsd.spheres_per_solid_volume(sizes, passing) * (1.0 - porosity) * edge_m ** 3
    return {"cut_mm": cut_mm, "Dmin_mm": c["Dmin"], "Cu": c["Cu"], "Cc": c["Cc"],
            "spheres_in_cube": n_cube,
            "intercepts_per_area": gsd.intercepts_per_area(sizes, passing, porosity)}


def bound(n_spheres, dmax_m, edge_m=EDGE_M):
    """Largest N_A (1/m^2) of any packing of ``n_spheres`` no larger than ``dmax_m`` in the cube.

    N_A = N_V E[D] <= (N / V) Dmax.

    >>> round(bound(70000, 0.01905))
    49389
    """
    return n_spheres / edge_m ** 3 * dmax_m


def _cuts(text):
    try:
        cuts = [float(c) for c in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"--cuts {text!r}: comma-separated sizes in mm")
    if not cuts or any(c < 0 or c >= 19.05 for c in cuts):
        raise argparse.ArgumentTypeError(f"--cuts {text!r}: each size in [0, 19.05) mm")
    return cuts


def main(argv=None):
    ap = OneLineParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cuts", type=_cuts, default=_cuts("0,1.18,1.7,2.36,3.35,4.2,4.75"))
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)
    if a.out and os.path.exists(a.out) and not os.path.isdir(a.out):
        print(f"error: --out {a.out}: is a file", file=sys.stderr)
        return 2
    paper = paper_values()
    summary = {"edge_m": EDGE_M, "samples": {}}
    for s in SAMPLES:
        g = _load(f"params/samples/{s}.yaml")["gsd"]
        p = paper[s]
        rows = [curve_row(g["sieve_mm"], g["passing_percent"], c, p["porosity"]) for c in a.cuts]
        b = bound(p["n_spheres"], g["sieve_mm"][-1] * 1e-3)
        summary["samples"][s] = {"paper": p, "bound_intercepts_per_area": b, "curves": rows}
        print(f"{s}: paper {p['n_spheres']:,} spheres, N_A {p['intercepts_per_area']:.3g} /m^2, "
              f"n {p['porosity']}")
        print("  cut (mm) | Dmin (mm) | Cu   | spheres in a 30 cm cube | N_A (1/m^2)")
        for r in rows:
            print(f"  {r['cut_mm']:8.2f} | {r['Dmin_mm']:9.2f} | {r['Cu']:.2f} | "
                  f"{r['spheres_in_cube']:23,.0f} | {r['intercepts_per_area']:.3g}")
        print(f"  bound for {p['n_spheres']:,} spheres <= Dmax in the cube: N_A <= {b:.3g} /m^2; "
              f"the paper's {p['intercepts_per_area']:.3g} is "
              f"{p['intercepts_per_area'] / b:.2f} x the bound")
    if a.out:
        os.makedirs(a.out, exist_ok=True)
        with open(os.path.join(a.out, "summary.json"), "w") as f:
            json.dump(summary, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
