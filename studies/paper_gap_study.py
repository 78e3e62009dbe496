#!/usr/bin/env python3
"""Study: the paper's own numbers through the model-error loop (issue 18).

Baseline: the paper's model as the paper states it (params/base.yaml: gravity deposition of a loose
cloud, mu_f 0.7, mu_r 0.6, kn = ks = 1e7 N/m), sample 1, seeds 1-4, on one profile (default smoke).
Measurements: params/measurements/paper.yaml with ``--only porosity,coordination_number`` (the
paper's Table 2 and section 4.3 DEM values; a truncated profile misses the sieve curves by
construction, and the angle of repose needs the repose test, left out here: the smoke heap is 4-6
grains tall). Candidates (:data:`CANDIDATES`, the loop's ``--candidate`` syntax): the
preparation (fill friction with the fill method as context; the fill method at the default fill
friction 0.01 as a choice), the rolling-radius convention, a weaker rolling resistance, the
deposit's damping, the GSD truncation, and the library effects cohesion, twisting resistance and
wall friction (clumps left out: their smoke runs take 2-3 x longer and they change the grain
shape, not a model choice the paper could have made silently).

The coordination-number definition is not a simulation: the paper's N_c is compared as each of the
suite's definitions (cmc sphere-sphere, without rattlers, with walls, all spheres) through a variant
of the measurements file per definition (OUT/meas_<definition>.yaml).

Then the loop's fix: the best candidate of the first N_c reading whose diagnosis is a confident
match, at its fitted strength (seeds 1-4), compared again; the history records both comparisons. Results for the reader (diagnoses, compares, history, figures,
the plan table, summary.json) are copied to --results.

Run (one simulation at a time by default: SCORIA_LOOP_JOBS=1; resumable, finished runs reused):
    /usr/bin/python3 studies/paper_gap_study.py [--profile smoke] [--out runs/paper_gap_smoke]
        [--results results/paper_gap/smoke]
This driver runs under any Python 3 and never imports the analysis package (it calls the CLI).
"""
import argparse
import json
import os
import shutil
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
os.environ.setdefault("SCORIA_LOOP_JOBS", "1")

from model_error_loop_study import ROOT, pool, scoria, table_jobs  # noqa: E402

PAPER = os.path.join(ROOT, "params", "measurements", "paper.yaml")
ONLY = "porosity,coordination_number"
SEEDS = (1, 2, 3, 4)
FILL = "@preparation.method=fill_then_switch"
#: What the plan runs (each candidate at each level and seed).
CANDIDATES = [
    "preparation.fill_mu_f=0.01,0.1,0.3,0.5" + FILL,   # the fill friction (fill mu_r 0)
    "rolling_resistance.radius=pfc_effective",          # PFC's rolling radius (docs/rolling_resistance.md)
    "rolling_resistance.mu_r=0.1,0.3",                  # the paper's mu_r, weaker in our convention?
    "numerics.damping=0.05,0.5",                        # the deposit's local damping (0.2)
    "specimen.truncate_below_mm=4.75,8",                # the GSD reduction (smoke cuts at 6.3 mm)
    "cohesion", "twisting_resistance", "wall_friction",  # the library effects (their plan strengths)
]
#: What collect ranks: the plan's candidates plus the fill method as a choice, whose runs are the
#: fill-friction candidate's at the default 0.01 (one run serves both).
COLLECT = CANDIDATES + ["preparation.method=fill_then_switch"]
#: The suite's coordination-number definitions the paper's N_c may mean (docs/analysis.md).
NC_DEFINITIONS = ("coordination_number", "coordination_number_no_rattlers",
                  "coordination_number_with_walls", "coordination_number_all")


def _cands(names):
    return [a for c in names for a in ("--candidate", c)]


def measurement_variants(out):
    """paper.yaml with its coordination numbers read as each definition: {definition: path}."""
    with open(PAPER) as fh:
        doc = yaml.safe_load(fh)
    paths = {}
    for name in NC_DEFINITIONS:
        var = dict(doc, description=f"{doc.get('description', '')} Variant: the paper's N_c read as "
                                    f"the suite's {name} (studies/paper_gap_study.py).")
        var["observables"] = []
        for o in doc["observables"]:
            if o["name"] == "coordination_number":
                o = dict(o, name=name, source=f"{o['source']} Read here as {name}.")
            var["observables"].append(o)
        paths[name] = os.path.join(out, f"meas_{name}.yaml")
        with open(paths[name] + ".tmp", "w") as fh:
            yaml.safe_dump(var, fh, sort_keys=False)
        os.replace(paths[name] + ".tmp", paths[name])
    return paths


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="smoke")
    ap.add_argument("--out", default=None, help="work folder (default runs/paper_gap_<profile>)")
    ap.add_argument("--results", default=None, help="results copied here (default results/paper_gap/<profile>)")
    a = ap.parse_args(argv)
    out = os.path.abspath(a.out or os.path.join(ROOT, "runs", f"paper_gap_{a.profile}"))
    results = os.path.abspath(a.results or os.path.join(ROOT, "results", "paper_gap", a.profile))
    runs = os.path.join(out, "runs")
    os.makedirs(runs, exist_ok=True)
    base = pool([(os.path.join(runs, f"baseline-sample1-seed{s}"), ["--seed", str(s)]) for s in SEEDS],
                a.profile, progress=True)
    meas = measurement_variants(out)
    scoria("diagnose", PAPER, "--only", ONLY, "--baseline", *base, "--plan", os.path.join(out, "plan"),
           "--plan-name", "paper_gap", *_cands(CANDIDATES))
    table = os.path.join(out, "plan", "paper_gap_specimen.table")
    plan = pool(table_jobs(table, runs), a.profile, progress=True)
    hist = os.path.join(out, "history.jsonl")
    if os.path.exists(hist):
        os.remove(hist)                       # a resumed study rebuilds its history
    text, diag = {}, {}
    for name, path in meas.items():
        dj = os.path.join(out, f"diagnosis_{name}.json")
        text[f"diagnose_{name}"] = scoria("diagnose", path, "--only", f"porosity,{name}", "--baseline", *base,
                                          "--runs", *plan, "--out", dj, *_cands(COLLECT))
        with open(dj) as fh:
            diag[name] = json.load(fh)
    # the loop's rule: a fix only on a confident match. The paper does not define its N_c, so the
    # first reading (in NC_DEFINITIONS order) whose diagnosis is a match gives the fix
    matched = [n for n in NC_DEFINITIONS if diag[n]["verdict"] == "match"]
    fix_from = matched[0] if matched else NC_DEFINITIONS[0]
    top = diag[fix_from]["candidates"][0]
    sets = [f"{k}={v}" for k, v in top["context"].items()]
    sets.append(f"{top['key']}={top['level'] if top['kind'] == 'categorical' else format(top['strength'], '.3g')}")
    fixed = pool([(os.path.join(runs, f"fixed-{'+'.join(sets)}-seed{s}"),
                   ["--seed", str(s)] + [x for v in sets for x in ("--set", v)]) for s in SEEDS],
                 a.profile, progress=True)
    # before and after, on the reading of N_c the fix came from (the same measurements both times)
    only = f"porosity,{fix_from}"
    for name, dirs in (("compare_baseline", base), ("compare_fixed", fixed)):
        text[name] = scoria("compare", meas[fix_from], "--only", only, *dirs, "--out",
                            os.path.join(out, name), "--history", hist)
    text["history"] = scoria("history", hist, "--figure", os.path.join(out, "history.png"))
    summary = {"profile": a.profile, "seeds": list(SEEDS), "only": ONLY, "candidates": CANDIDATES,
               "fix": sets, "fix_from": fix_from, "fix_verdict": diag[fix_from]["verdict"], "n_simulations": len(base) + len(plan) + len(fixed),
               "verdicts": {n: {"verdict": d["verdict"], "message": d["message"],
                                "baseline_chi2_per_dof": d["baseline"]["chi2_per_dof"],
                                "ranking": [(c["candidate"], round(c["chi2_per_dof"], 3), c["p_value"],
                                             c.get("level") or round(c["strength"], 4))
                                            for c in d["candidates"]]}
                            for n, d in diag.items()}}
    with open(os.path.join(out, "summary.json"), "w") as fh:
        json.dump(summary, fh, indent=2)
    os.makedirs(results, exist_ok=True)
    for f in ["summary.json", "history.jsonl", "history.png", *[os.path.basename(p) for p in meas.values()],
              *[f"diagnosis_{n}.json" for n in meas], os.path.join("plan", "paper_gap_specimen.table")]:
        dst = os.path.join(results, os.path.basename(f))
        shutil.copyfile(os.path.join(out, f), dst)
    for c in ("compare_baseline", "compare_fixed"):
        os.makedirs(os.path.join(results, c), exist_ok=True)
        for f in ("compare.json", "residuals.png"):
            src = os.path.join(out, c, f)
            if os.path.exists(src):
                shutil.copyfile(src, os.path.join(results, c, f))
    with open(os.path.join(results, "loop_output.txt"), "w") as fh:
        for k, v in text.items():
            fh.write(f"## {k}\n{v}\n")
    print("\n".join(f"## {k}\n{v}" for k, v in text.items()))
    print(f"results in {results}")


if __name__ == "__main__":
    main()
