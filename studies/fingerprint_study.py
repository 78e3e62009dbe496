#!/usr/bin/env python3
"""Study: fingerprints of candidates on every scalar observable, over the seed scatter (issue 15).

For each candidate level (runs grouped by scoria.candidates, as ``scoria diagnose`` does) and each
scalar observable of the catalogue the runs have: the shift of the mean from the baseline's,
d = mean_c - mean_b, in units of the pooled one-run seed sd (s, pooled over every group with >= 2
runs), and the two-sample z = d / (s sqrt(1/n_b + 1/n_c)). A candidate is *detectable* on this
profile when the combined test over the observables, chi2 = sum z^2 with dof = the number of
observables (one per kind, :data:`REPEATS` left out; independence assumed, optimistic where the
kinds are correlated), gives p < 0.01, and ``seeds_needed`` is the number of seeds per group (paired with
as many baseline seeds) that would bring the single best observable to |z| = 2.58 (p < 0.01,
two-sided): n = 2 (2.58 / (d/s))^2.

Run (reads analysed run folders; no simulation):
    .venv/bin/python studies/fingerprint_study.py --baseline RUN... --runs RUN... \
        [--candidate TEXT ...] [--json OUT.json]
Prints a Markdown table (one row per candidate level).
"""
import argparse
import json
import math
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "analysis"))

from scipy import stats  # noqa: E402

from scoria.candidates import candidates_of, default_candidates, model_diff, parse_candidate  # noqa: E402
from scoria.observables import SCALARS  # noqa: E402
from scoria.runs import load_all  # noqa: E402

Z99 = 2.5758     # two-sided p = 0.01
#: Not observables of the packing (geometry of the analysis, a model input).
NOT_OBSERVED = ("Gs", "cmc_edge_over_dmax", "S3")
#: The combined test uses one observable per kind: the cmc coordination numbers (with or without
#: rattlers, with walls) and the cmc rattler fraction repeat N_c_all and rattler_all on fewer
#: spheres, so they are shown but left out of chi2 (they would count one signal several times).
REPEATS = ("coordination_number", "coordination_number_no_rattlers", "coordination_number_with_walls",
           "rattler_fraction")


def fingerprints(baseline, plan, candidates):
    """{(candidate name, strength): {observable: (d, d_over_s, z)}}, pooled seed sd per observable,
    and the observables used."""
    groups = {}
    for r in plan:
        for c, s in candidates_of(model_diff(r, baseline[0]), candidates, baseline[0]):
            groups.setdefault((c.name, s), []).append(r)
    names = [n for n in SCALARS if n not in NOT_OBSERVED and all(n in r["values"] for r in baseline)
             and all(n in r["values"] for g in groups.values() for r in g)]
    every = [baseline] + list(groups.values())
    sd = {}
    for n in names:
        resid = [np.array([r["values"][n] for r in g]) for g in every if len(g) >= 2]
        dof = sum(len(v) - 1 for v in resid)
        sd[n] = math.sqrt(sum(((v - v.mean()) ** 2).sum() for v in resid) / dof) if dof else float("nan")
    out = {}
    nb = len(baseline)
    for key, g in sorted(groups.items()):
        row = {}
        for n in names:
            d = float(np.mean([r["values"][n] for r in g]) - np.mean([r["values"][n] for r in baseline]))
            row[n] = (d, d / sd[n] if sd[n] > 0 else float("inf"),
                      d / (sd[n] * math.sqrt(1 / nb + 1 / len(g))) if sd[n] > 0 else float("inf"))
        out[key] = (row, len(g))
    return out, sd, names


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", nargs="+", required=True)
    ap.add_argument("--runs", nargs="+", required=True)
    ap.add_argument("--candidate", action="append", default=[])
    ap.add_argument("--json", default=None)
    a = ap.parse_args(argv)
    baseline, plan = load_all(a.baseline), load_all(a.runs)
    cands = ([c for t in a.candidate for c in parse_candidate(t)] if a.candidate
             else default_candidates(baseline[0]["effects"]))
    fp, sd, names = fingerprints(baseline, plan, cands)
    short = {n: n.replace("coordination_number", "N_c").replace("porosity", "n").replace("_fraction", "")
             for n in names}
    print(f"baseline: {len(baseline)} runs; pooled one-run seed sd: "
          + ", ".join(f"{short[n]} {sd[n]:.3g}" for n in names))
    print("| candidate | level | runs | " + " | ".join(short[n] for n in names)
          + " | chi2 (dof) | p | detectable (p < 0.01) | seeds needed (best observable) |")
    print("|---" * (len(names) + 7) + "|")
    table = []
    for (name, s), (row, n) in fp.items():
        used = [o for o in names if o not in REPEATS] or names
        chi2 = sum(row[o][2] ** 2 for o in used)
        p = float(stats.chi2.sf(chi2, len(used)))
        best = max(abs(row[o][1]) for o in names)
        need = math.ceil(2 * (Z99 / best) ** 2) if best > 0 else None
        table.append({"candidate": name, "level": s, "runs": n, "p": p, "chi2": chi2, "seeds_needed": need,
                      "d_over_sd": {o: row[o][1] for o in names}, "shift": {o: row[o][0] for o in names}})
        print(f"| {name} | {s:g} | {n} | " + " | ".join(f"{row[o][1]:+.2f}" for o in names)
              + f" | {chi2:.1f} ({len(used)}) | {p:.2g} | {'yes' if p < 0.01 else 'no'} | {need} |")
    if a.json:
        with open(a.json, "w") as fh:
            json.dump({"seed_sd": sd, "observables": names, "rows": table}, fh, indent=2)


if __name__ == "__main__":
    main()
