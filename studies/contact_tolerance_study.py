#!/usr/bin/env python3
"""Study (issue 18): how far does the contact definition move N_c? Contacts inferred from the
geometry with a gap tolerance, against the DEM's own contacts, on finished specimens.

    python3 studies/contact_tolerance_study.py RUN_DIR... --out DIR [--tolerances 0,0.005,0.01,...]
        [--target 3.83]

The paper reports N_c 3.83 / 4.27 without saying what a contact is. A DEM code counts the pairs
whose spheres overlap (YADE's real interactions, our contacts.csv); an image of a packing (a CT
scan) or a post-processing script counts pairs closer than some gap, which also counts near
contacts. For each RUN_DIR (an export: spheres.txt and meta.yaml) this copies only those two
files into OUT/packings/<run>/ (so ``scoria analyze`` infers the contacts: touching if the centre
distance <= (1 + T)(r1 + r2)) and analyses each tolerance T (``--contact-tolerance T --no-psd
--cmc-edge-fit``, 2e5 Monte Carlo points: the porosity is not what is studied); the reference is
the run's own analysis (RUN_DIR/analysis/analysis.json, from its contacts.csv), or, if it has
none, one made the same way into OUT/analyses/<run>/dem.

Prints, per tolerance, each N_c definition's mean +- sd over the runs and the tolerance at which
each run's N_c reaches ``--target`` (linear interpolation between the two tolerances around it,
mean +- sd over the runs); writes OUT/summary.json. Exit 2 (one line) on a folder that is no
export with its DEM contacts (spheres.txt, meta.yaml, contacts.csv), two runs with one name
(a snapshot is named parent_early_stop_fF), a bad tolerance list or an --out that is a file, before any analysis. The run folders
are only read. Runs under any Python 3 and calls the scoria CLI (model_error_loop_study.scoria).
"""
import argparse
import json
import os
import shutil
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from density_scaling_study import stats  # noqa: E402
from final_stage_study import archive_name, write_summary  # noqa: E402
from model_error_loop_study import scoria  # noqa: E402

#: N_c definitions compared (analysis.json keys; "all." = the coordination_all block)
DEFINITIONS = ("coordination_number", "coordination_number_no_rattlers", "all.coordination_number",
               "all.coordination_number_no_rattlers")
ANALYZE = ["--no-psd", "--cmc-edge-fit", "--points", "200000"]


def value(a, key):
    """One N_c definition of an analysis.json dict (``all.`` = the whole-specimen block)."""
    if key.startswith("all."):
        return a["coordination_all"][key[4:]]
    return a[key]


def crossing(ts, ys, target):
    """The tolerance at which the curve (ts, ys), rising with t, first reaches ``target`` (linear
    between the two tolerances around it); None if it never does within ``ts``.

    >>> crossing([0.0, 0.01, 0.02], [3.0, 3.5, 4.0], 3.75)
    0.015
    >>> crossing([0.0, 0.01], [3.0, 3.5], 4.0) is None
    True
    >>> crossing([0.0, 0.01, 0.02], [None, 3.0, 4.0], 3.5)
    0.015
    """
    for (t0, y0), (t1, y1) in zip(zip(ts, ys), zip(ts[1:], ys[1:])):
        if y0 is None or y1 is None:          # undefined there (e.g. every sphere a rattler)
            continue
        if y0 <= target <= y1 and y1 > y0:
            return t0 + (t1 - t0) * (target - y0) / (y1 - y0)
    return None


def mean_sd(xs):
    """(mean, sd, n) of the values that are not None (sd None for a single one)."""
    xs = [x for x in xs if x is not None]
    if not xs:
        return None, None, 0
    m, sd = stats(xs)
    return m, (sd if len(xs) > 1 else None), len(xs)


def fmt(m, s):
    return "-" if m is None else f"{m:.3f}" + ("" if s is None else f" +- {s:.3f}")


def tolerances(text):
    try:
        ts = sorted({float(x) for x in text.split(",")})
    except ValueError:
        raise argparse.ArgumentTypeError(f"a comma-separated list of numbers >= 0, got {text!r}") from None
    if not ts or ts[0] < 0:
        raise argparse.ArgumentTypeError(f"tolerances must be >= 0, got {text!r}")
    return ts


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR")
    ap.add_argument("--out", required=True)
    ap.add_argument("--tolerances", type=tolerances, default=tolerances("0,0.005,0.01,0.02,0.03,0.05,0.1"))
    ap.add_argument("--target", type=float, default=3.83, help="the N_c to reach (default the paper's 3.83)")
    a = ap.parse_args(argv)
    for run in a.runs:
        if not all(os.path.isfile(os.path.join(run, f)) for f in ("spheres.txt", "meta.yaml", "contacts.csv")):
            print(f"error: {run}: no export with its DEM contacts (spheres.txt, meta.yaml, contacts.csv)",
                  file=sys.stderr)
            return 2
    if os.path.exists(a.out) and not os.path.isdir(a.out):
        print(f"error: --out {a.out}: exists and is no folder", file=sys.stderr)
        return 2
    names = [archive_name(r) for r in a.runs]      # a snapshot is parent_early_stop_fF
    for k, name in enumerate(names):
        if name in names[:k]:
            print(f"error: {a.runs[names.index(name)]} and {a.runs[k]} would share OUT/packings/{name}",
                  file=sys.stderr)
            return 2
    rows = {}
    for run, name in zip(a.runs, names):
        ref_path = os.path.join(run, "analysis", "analysis.json")
        if not os.path.isfile(ref_path):          # the run folder is only read
            ref_path = os.path.join(a.out, "analyses", name, "dem", "analysis.json")
            if not os.path.isfile(ref_path):
                scoria("analyze", run, *ANALYZE, "--out", os.path.dirname(ref_path))
        ref = json.load(open(ref_path))
        pk = os.path.join(a.out, "packings", name)
        os.makedirs(pk, exist_ok=True)
        for f in ("spheres.txt", "meta.yaml"):
            shutil.copyfile(os.path.join(run, f), os.path.join(pk, f))
        per_t = {}
        for t in a.tolerances:
            out = os.path.join(a.out, "analyses", name, f"t{t:g}")
            path = os.path.join(out, "analysis.json")
            if not os.path.isfile(path):
                scoria("analyze", pk, *ANALYZE, "--contact-tolerance", f"{t:g}", "--out", out)
            an = json.load(open(path))
            per_t[f"{t:g}"] = {d: value(an, d) for d in DEFINITIONS}
        rows[name] = {"run": os.path.abspath(run), "dem_contacts": {d: value(ref, d) for d in DEFINITIONS},
                      "porosity": ref["porosity"], "inferred": per_t}
    summary = {"tolerances": a.tolerances, "target": a.target, "runs": rows, "definitions": {}}
    print(f"N_c over {len(rows)} runs (mean +- sd); contacts inferred at gap tolerance T, "
          f"touching if d <= (1 + T)(r1 + r2)")
    print(f"{'definition':40s} {'DEM contacts':>16s} " + " ".join(f"{'T=' + format(t, 'g'):>16s}" for t in a.tolerances)
          + f" {'T at ' + format(a.target, 'g'):>18s}")
    for d in DEFINITIONS:
        dem = mean_sd([r["dem_contacts"][d] for r in rows.values()])
        curve = [mean_sd([r["inferred"][f"{t:g}"][d] for r in rows.values()]) for t in a.tolerances]
        cross = mean_sd([crossing(a.tolerances, [r["inferred"][f"{t:g}"][d] for t in a.tolerances], a.target)
                         for r in rows.values()])
        summary["definitions"][d] = {"dem_contacts": dem[:2], "inferred": [c[:2] for c in curve],
                                     "tolerance_at_target": cross[:2], "runs_reaching_target": cross[2]}
        print(f"{d:40s} {fmt(*dem[:2]):>16s} " + " ".join(f"{fmt(*c[:2]):>16s}" for c in curve)
              + f" {fmt(*cross[:2]):>14s} ({cross[2]}/{len(rows)})")
    n = mean_sd([r["porosity"] for r in rows.values()])
    print(f"cmc porosity of the runs: {fmt(*n[:2])}")
    write_summary(a.out, summary)
    return 0


if __name__ == "__main__":
    sys.exit(main())
