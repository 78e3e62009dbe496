#!/usr/bin/env python3
"""Study: what the specimen preparation does to porosity, coordination and wall loads (issue 18).

For each preparation (params ``preparation``; scene/preparation.py) and seed, a specimen of the
paper's model (``launch.py specimen``, the profile's own device), then the same measures as the
density-scaling study (scene/packing.py: domain and core porosity (inset 2 Dmin, Monte Carlo),
coordination number over all spheres, floor and side-wall loads over the weight). Prints per group
the mean and sample sd over seeds and each group's difference from the first group with twice the
standard error of the difference (the density-scaling study's rule).

Preparations (--groups, default all): gravity (the suite's default), fill001 (fill_then_switch
with fill mu_f 0.01, mu_r 0: the values of Itasca's rolling-resistance repose example), fill01
(fill mu_f 0.1, mu_r 0), fill03 (fill mu_f 0.3, mu_r 0).

Run (one yade at a time; resumable, finished runs are reused):
    /usr/bin/python3 studies/preparation_study.py --profile smoke --seeds 1 2 3 4
        [--sample sample1] [--out runs/studies/preparation_smoke]
Results: OUT/summary.json and the printed table.
"""
import argparse
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from density_scaling_study import compare, measure, run_one, stats  # noqa: E402

GROUPS = {
    "gravity": [],
    "fill001": ["preparation.method=fill_then_switch", "preparation.fill_mu_f=0.01", "preparation.fill_mu_r=0"],
    "fill01": ["preparation.method=fill_then_switch", "preparation.fill_mu_f=0.1", "preparation.fill_mu_r=0"],
    "fill03": ["preparation.method=fill_then_switch", "preparation.fill_mu_f=0.3", "preparation.fill_mu_r=0"],
}
QUANTITIES = ("core_porosity", "domain_porosity", "coordination_number", "floor_load_over_weight",
              "side_walls_load_over_weight", "wall_time_s")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4])
    ap.add_argument("--sample", default="sample1")
    ap.add_argument("--profile", default="smoke")
    ap.add_argument("--groups", nargs="+", default=list(GROUPS), choices=list(GROUPS))
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)
    out = a.out or os.path.join(os.path.dirname(HERE), "runs", "studies", f"preparation_{a.profile}")
    os.makedirs(out, exist_ok=True)
    rows = {}
    for group in a.groups:
        rows[group] = [measure(run_one(a.sample, group, GROUPS[group], seed, out, profile=a.profile), seed)
                       for seed in a.seeds]
    summary = {"sample": a.sample, "profile": a.profile, "seeds": a.seeds, "groups": {}}
    first = a.groups[0]
    print(f"{'group':<10}" + "".join(f"{q:>30}" for q in QUANTITIES))
    for group in a.groups:
        means = {q: stats([r[q] for r in rows[group]]) for q in QUANTITIES}
        summary["groups"][group] = {"rows": rows[group], "mean_sd": means,
                                    "against_" + first: compare(rows[group], rows[first]) if group != first else None}
        print(f"{group:<10}" + "".join(f"{m:>20.4g} +- {s:<7.2g}" for m, s in means.values()))
    for group in a.groups[1:]:
        diff = summary["groups"][group]["against_" + first]
        print(f"{group} - {first}: " + ", ".join(
            f"{q} {d['difference']:+.4g} (2 se {d['two_se_of_difference']:.2g})" for q, d in diff.items()
            if q in QUANTITIES))
    with open(os.path.join(out, "summary.json"), "w") as fh:
        json.dump(summary, fh, indent=1, default=str)
    return 0


if __name__ == "__main__":
    sys.exit(main())
