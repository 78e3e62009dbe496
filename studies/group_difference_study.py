#!/usr/bin/env python3
"""Study: mean +- seed sd of the specimen scalars per group of analysed runs, and each pair of groups'
difference in sd units with its Welch t (issue 18: do kept fines make the two samples differ?).

    python3 studies/group_difference_study.py --group NAME RUN... --group NAME RUN... \
        [--pairs A:B ...] [--json OUT.json]

RUN is an analysed specimen folder (RUN/analysis/analysis.json). Observables: porosity, N_c in the
cmc (with and without rattlers), N_c and rattler fraction over all spheres, the mean pore size over
Dmax (when the analysis has a PSD) and the spheres in the cmc. For each pair A:B (default: every
pair, in the order given) the difference B - A, its size over the pooled one-run sd and Welch's t
(|t| > ~2.4-3 for 3-4 runs a group is p < 0.05). Prints Markdown tables; reads the runs only.
Exit 2 (one line) on a group with fewer than 2 runs, a run without its analysis, an unknown group
in --pairs or an --json that is a folder, before anything is printed.
"""
import itertools
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "analysis"))

from scoria.cli import OneLineParser  # noqa: E402
from scoria.runs import observable_values  # noqa: E402

#: (column, catalogue observable read by scoria.runs.observable_values, or an analysis.json field)
COLUMNS = (
    ("n", "porosity"),
    ("N_c cmc", "coordination_number"),
    ("N_c cmc no rattlers", "coordination_number_no_rattlers"),
    ("N_c all", "coordination_number_all"),
    ("rattlers all", "rattler_fraction_all"),
    ("mean pore / Dmax", "psd_mean_over_dmax"),      # NaN when the analysis has no PSD
    ("spheres in cmc", "n_spheres_in_cmc"),          # a count, not an observable
)
OPTIONAL = {"psd_mean_over_dmax"}


def read_group(runs):
    """Rows of COLUMNS values, one per run; ValueError naming the run that cannot be read."""
    rows = []
    for r in runs:
        path = os.path.join(r, "analysis", "analysis.json")
        try:
            with open(path) as f:
                a = json.load(f)
            values = observable_values(a)[0]
            values["n_spheres_in_cmc"] = a["n_spheres_in_cmc"]
            rows.append([float(values.get(k, float("nan")) if k in OPTIONAL else values[k])
                         for _, k in COLUMNS])
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise ValueError(f"{path}: cannot read ({exc.__class__.__name__}: {exc})")
    return np.array(rows)


def welch(x, y):
    """(difference of means y - x, difference over the pooled sd, Welch t).

    >>> d, ds, t = welch(np.array([1.0, 2.0, 3.0]), np.array([3.0, 4.0, 5.0]))
    >>> d, ds, round(t, 3)
    (2.0, 2.0, 2.449)
    """
    d = float(y.mean() - x.mean())
    vx, vy = x.var(ddof=1), y.var(ddof=1)
    pooled = math.sqrt(((x.size - 1) * vx + (y.size - 1) * vy) / (x.size + y.size - 2))
    se = math.sqrt(vx / x.size + vy / y.size)
    return d, (d / pooled if pooled > 0 else float("nan")), (d / se if se > 0 else float("nan"))


def _fmt(v):
    return "-" if not math.isfinite(v) else f"{v:.4g}"


def main(argv=None):
    ap = OneLineParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--group", nargs="+", action="append", required=True, metavar="NAME RUN",
                    help="a group's name, then its analysed run folders")
    ap.add_argument("--pairs", nargs="+", default=None, metavar="A:B")
    ap.add_argument("--json", default=None)
    a = ap.parse_args(argv)
    try:
        groups = {}
        for g in a.group:
            if len(g) < 3:
                raise ValueError(f"--group {g[0]}: needs >= 2 runs for a seed sd")
            groups[g[0]] = read_group(g[1:])
        pairs = [p.split(":") for p in a.pairs] if a.pairs else list(itertools.combinations(groups, 2))
        for p in pairs:
            if len(p) != 2 or any(x not in groups for x in p):
                raise ValueError(f"--pairs {':'.join(p)}: groups are {', '.join(groups)}")
        if a.json and os.path.isdir(a.json):
            raise ValueError(f"--json {a.json}: is a folder")
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    names = [c for c, _ in COLUMNS]
    print("| group | runs | " + " | ".join(names) + " |")
    print("|---|---|" + "---|" * len(names))
    out = {"groups": {}, "pairs": {}}
    for g, x in groups.items():
        m, s = x.mean(axis=0), x.std(axis=0, ddof=1)
        out["groups"][g] = {"runs": int(x.shape[0]), "mean": dict(zip(names, m.tolist())),
                            "sd": dict(zip(names, s.tolist()))}
        print(f"| {g} | {x.shape[0]} | " + " | ".join(f"{_fmt(mi)} +- {_fmt(si)}" for mi, si in zip(m, s)) + " |")
    print()
    print("| B - A | " + " | ".join(names) + " |")
    print("|---|" + "---|" * len(names))
    for ga, gb in pairs:
        res = [welch(groups[ga][:, j], groups[gb][:, j]) for j in range(len(names))]
        out["pairs"][f"{gb} - {ga}"] = {n: {"difference": d, "over_pooled_sd": ds, "welch_t": t}
                                        for n, (d, ds, t) in zip(names, res)}
        print(f"| {gb} - {ga} | " + " | ".join(f"{_fmt(d)} ({_fmt(ds)} sd, t {_fmt(t)})" for d, ds, t in res) + " |")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
