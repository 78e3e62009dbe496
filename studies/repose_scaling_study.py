#!/usr/bin/env python3
"""Study: does the repose profiles' density scaling change the heap?

Every repose profile scales the grain density (x 3000 smoke/quick/tall, x 1000 paper) for the
whole test: grain mass and weight x s, which for the dynamics is kn / s with the real mass, and a
time step sqrt(s) x longer. Unlike the specimens, the heap is never unloaded to the real density.
This study builds the same heaps (same seed = same initial cloud) with the profile's scaling and
unscaled (s = 1; the same dt_safety, so dt is sqrt(s) x shorter), measures both with
``scoria repose`` and applies the specimens' rule (studies/density_scaling_study.py): a quantity
passes when |mean_scaled - mean_unscaled| <= 2 sqrt(sd_s^2 / n_s + sd_u^2 / n_u), the 95 % scatter
of a difference of means over seeds. It also prints the paired differences (same cloud), which
the unpaired rule does not use.

Tolerance stated before measuring (issue 18): the angle of repose (cone fit and height-diameter),
the heap height and base diameter within that scatter, and the mean paired angle difference
within 2 deg.

Run (one yade at a time per -j; finished runs are reused, so a study grows over sessions):
    /usr/bin/python3 studies/repose_scaling_study.py [--profile smoke] [--seeds 1 2 3]
        [--scalings 3000 1] [--out runs/studies/repose_scaling_smoke] [--archive DIR]
Results: OUT/summary_s<DEVICE>_vs_s<REFERENCE>.json and the printed table (docs/repose.md "Density
scaling").
"""
import argparse
import concurrent.futures
import json
import math
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)

from density_scaling_study import compare, stats  # noqa: E402

LAUNCH = os.path.join(ROOT, "yade_scripts", "launch.py")
YADE_PY = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
# the unscaled heap takes sqrt(s) x more steps: limits every group shares (so the groups differ
# by the scaling only), checkpoints so that a killed unscaled heap resumes
COMMON = ["equilibrium.max_steps=20000000", "equilibrium.max_simulated_time=20",
          "run.checkpoint_interval_s=120"]
QUANTITIES = ("angle_cone_fit_deg", "angle_height_diameter_deg", "heap_height_m",
              "heap_base_diameter_m", "lost_mass_fraction", "steps", "wall_time_s")
PAIRED_ANGLE_TOLERANCE_DEG = 2.0


def heap(out, sample, profile, seed, scaling, sets):
    """Run (or reuse) one heap and measure it: (run folder, row dict or {'error': ...})."""
    run = os.path.join(out, f"s{scaling:g}_seed{seed}")
    if not os.path.isfile(os.path.join(run, "meta.yaml")):
        cmd = [YADE_PY, LAUNCH, "repose", "--sample", sample, "--profile", profile, "--seed",
               str(seed), "--out", run]
        for s in [f"numerics.density_scaling={scaling:g}"] + COMMON + list(sets):
            cmd += ["--set", s]
        with open(run + ".log", "a") as log:
            rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT)
        if rc != 0:
            return run, {"error": f"launch.py exit {rc}, see {run}.log"}
    return run, measure(run, seed, scaling)


def measure(run, seed, scaling):
    """The heap's row: angles (deg), height and base diameter (m), lost mass, cost."""
    ana = os.path.join(run, "repose")
    if not os.path.isfile(os.path.join(ana, "analysis.json")):
        py = os.path.join(ROOT, ".venv", "bin", "python")
        env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "analysis"))
        p = subprocess.run([py if os.path.exists(py) else sys.executable, "-m", "scoria", "repose",
                            run, "--out", ana], capture_output=True, text=True, env=env)
        if p.returncode != 0:
            return {"error": f"scoria repose exit {p.returncode}: {p.stderr.strip()[-300:]}"}
    with open(os.path.join(ana, "analysis.json")) as fh:
        res = json.load(fh)
    import yaml
    with open(os.path.join(run, "meta.yaml")) as fh:
        meta = yaml.safe_load(fh)
    return {"seed": seed, "scaling": scaling, "run": run,
            "angle_cone_fit_deg": res["angle_of_repose_deg"],
            "angle_cone_fit_ci95": res["angle_of_repose_ci95"],
            "angle_height_diameter_deg": res["angle_of_repose_methods"]["height_diameter"],
            "heap_height_m": res["heap_height"], "heap_base_diameter_m": res["heap_base_diameter"],
            "n_grains": res["n_grains"],
            "lost_mass_fraction": meta["repose"]["lost_grains"]["mass_fraction"],
            "steps": meta["steps"], "simulated_time_s": meta["simulated_time"],
            "wall_time_s": meta["wall_time"]}


def paired(rows_a, rows_b, q):
    """Mean and 2 se of the per-seed difference a - b of quantity q (seeds in both groups)."""
    b = {r["seed"]: r[q] for r in rows_b}
    d = [r[q] - b[r["seed"]] for r in rows_a if r["seed"] in b]
    if len(d) < 2:
        return {"n": len(d), "mean": d[0] if d else float("nan"), "two_se": float("nan")}
    m, sd = stats(d)
    return {"n": len(d), "mean": m, "two_se": 2 * sd / math.sqrt(len(d))}


TREND_QUANTITIES = ("angle_cone_fit_deg", "angle_height_diameter_deg", "heap_height_m", "heap_base_diameter_m")


def trend(groups, quantity, s_device):
    """Weighted straight line of a heap quantity against log10(s) over every scaling measured.

    ``groups``: {s: [rows]} (rows from :func:`measure`, one heap each; two or more heaps per
    scaling). Each scaling's mean is weighted by n / sd_pooled^2 (sd pooled over all groups: the
    heaps' seed scatter does not depend on s as far as measured). Returns the slope per decade of
    s and its standard error, and the line's difference between ``s_device`` and s = 1 (the bias
    of the device: fit(s_device) - fit(1)) with its standard error. A trend over several scalings
    uses every heap, where one device-against-reference pair rests on its two groups only.

    >>> rows = lambda vals: [{"seed": k, "a": v} for k, v in enumerate(vals)]
    >>> t = trend({1: rows([40, 42, 41]), 100: rows([38, 36, 37]), 3000: rows([35, 36, 34.5])}, "a", 3000)
    >>> round(t["slope_per_decade"], 2), t["n_heaps"], t["bias_at_device"] < -4
    (-1.7, 9, True)
    """
    levels = sorted(groups)
    x = [math.log10(v) for v in levels]
    vals = [[r[quantity] for r in groups[v]] for v in levels]
    n = [len(v) for v in vals]
    means = [sum(v) / len(v) for v in vals]
    dof = sum(k - 1 for k in n)
    if len(levels) < 2 or dof < 1:
        raise ValueError("trend: two or more scalings and a repeated one are needed")
    sd = math.sqrt(sum((a - m) ** 2 for v, m in zip(vals, means) for a in v) / dof)
    w = [k / sd ** 2 for k in n]
    sw = sum(w)
    xm = sum(wi * xi for wi, xi in zip(w, x)) / sw
    ym = sum(wi * yi for wi, yi in zip(w, means)) / sw
    sxx = sum(wi * (xi - xm) ** 2 for wi, xi in zip(w, x))
    slope = sum(wi * (xi - xm) * (yi - ym) for wi, xi, yi in zip(w, x, means)) / sxx
    se_slope = math.sqrt(1.0 / sxx)
    d = math.log10(s_device)
    return {"quantity": quantity, "scalings": levels, "n_per_scaling": n, "means": means,
            "sd_pooled": sd, "sd_dof": dof, "slope_per_decade": slope, "slope_se": se_slope,
            "bias_at_device": slope * d, "bias_se": se_slope * d, "n_heaps": sum(n)}


def trend_report(out, s_device):
    """Every heap of the study folder grouped by scaling, and the trend of each quantity."""
    groups = {}
    for name in sorted(os.listdir(out)):
        run = os.path.join(out, name)
        if name.startswith("s") and "_seed" in name and os.path.isfile(os.path.join(run, "meta.yaml")):
            scaling, seed = name[1:].split("_seed")
            row = measure(run, int(seed), float(scaling))
            if "error" not in row:
                groups.setdefault(float(scaling), []).append(row)
    return groups, {q: trend(groups, q, s_device) for q in TREND_QUANTITIES}


def archive(rows, dest):
    """Copy what the summary needs of each run (meta.yaml, repose/analysis.json, heap.png)."""
    for r in rows:
        to = os.path.join(dest, os.path.basename(r["run"]))
        os.makedirs(os.path.join(to, "repose"), exist_ok=True)
        shutil.copy2(os.path.join(r["run"], "meta.yaml"), to)
        for f in ("analysis.json", "heap.png"):
            src = os.path.join(r["run"], "repose", f)
            if os.path.isfile(src):
                shutil.copy2(src, os.path.join(to, "repose"))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="smoke")
    ap.add_argument("--sample", default="sample1")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--scalings", type=float, nargs=2, default=[3000.0, 1.0],
                    metavar=("DEVICE", "REFERENCE"), help="the profile's scaling and the reference's")
    ap.add_argument("--reference-seeds", type=int, nargs="+", default=None,
                    help="seeds of the unscaled heaps (default: --seeds; they take sqrt(s) x longer)")
    ap.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE",
                    help="extra override for every heap (e.g. mu_r=0.3)")
    ap.add_argument("-j", type=int, default=1, help="heaps at a time (one per core)")
    ap.add_argument("--out", default=None, help="default runs/studies/repose_scaling_PROFILE")
    ap.add_argument("--archive", default=None,
                    help="also copy each run's meta.yaml and repose/ analysis here (for results/)")
    ap.add_argument("--trend", action="store_true",
                    help="no runs: every heap of OUT by scaling, each quantity's line against log10(s) and the "
                         "bias it implies at the first --scalings value (OUT/trend.json)")
    a = ap.parse_args(argv)
    out = a.out or os.path.join(ROOT, "runs", "studies", f"repose_scaling_{a.profile}")
    os.makedirs(out, exist_ok=True)
    if a.trend:
        return _print_trend(out, a)
    ref_seeds = a.reference_seeds or a.seeds
    jobs = [(seed, a.scalings[0]) for seed in a.seeds] + [(seed, a.scalings[1]) for seed in ref_seeds]
    with concurrent.futures.ThreadPoolExecutor(a.j) as pool:
        done = list(pool.map(lambda j: heap(out, a.sample, a.profile, j[0], j[1], a.sets), jobs))
    errors = [f"{run}: {r['error']}" for run, r in done if "error" in r]
    for e in errors:
        print(f"[study] {e}", flush=True)
    dev = [r for (seed, s), (_, r) in zip(jobs, done) if s == a.scalings[0] and "error" not in r]
    ref = [r for (seed, s), (_, r) in zip(jobs, done) if s == a.scalings[1] and "error" not in r]
    summary = {"profile": a.profile, "sample": a.sample, "seeds": a.seeds, "reference_seeds": ref_seeds,
               "scalings": a.scalings,
               "common_overrides": COMMON + a.sets, "runs": {"device": dev, "reference": ref},
               "errors": errors, "comparison": {}, "paired": {}}
    if dev and ref:
        summary["comparison"] = compare(dev, ref, QUANTITIES)
        summary["paired"] = {q: paired(dev, ref, q) for q in QUANTITIES}
        pa = summary["paired"]["angle_cone_fit_deg"]
        summary["verdict"] = {
            "within_scatter": {q: c["within_scatter"] for q, c in summary["comparison"].items()
                               if q in QUANTITIES[:4]},
            "paired_angle_within_2_deg": abs(pa["mean"]) <= PAIRED_ANGLE_TOLERANCE_DEG}
        print(f"\n{a.profile} heaps, sample {a.sample}, {len(dev)} seeds at s = {a.scalings[0]:g} / "
              f"{len(ref)} at s = {a.scalings[1]:g} (mean +- sd over seeds; rule: |diff| <= 2 se)")
        print(f"{'quantity':28s} {'scaled':>18s} {'unscaled':>18s} {'diff':>9s} {'2 se':>8s}  ok"
              f"   paired diff +- 2 se")
        for q, c in summary["comparison"].items():
            p = summary["paired"][q]
            print(f"{q:28s} {c['device_mean']:10.4g} +- {c['device_sd']:<6.2g}"
                  f"{c['reference_mean']:10.4g} +- {c['reference_sd']:<6.2g}{c['difference']:9.3g}"
                  f" {c['two_se_of_difference']:8.3g}  {'yes' if c['within_scatter'] else 'NO '}"
                  f"  {p['mean']:9.3g} +- {p['two_se']:.3g} (n {p['n']})")
        print(f"verdict: {json.dumps(summary['verdict'])}")
    # one summary per pair of scalings: a study grows over several device scalings
    name = f"summary_s{a.scalings[0]:g}_vs_s{a.scalings[1]:g}.json"
    tmp = os.path.join(out, name + ".tmp")
    with open(tmp, "w") as fh:
        json.dump(summary, fh, indent=2)
    os.replace(tmp, os.path.join(out, name))
    if a.archive:
        archive(dev + ref, a.archive)
        shutil.copy2(os.path.join(out, name), a.archive)
    print(f"written {os.path.join(out, name)}")
    return 1 if errors else 0


def _print_trend(out, a):
    try:
        groups, fits = trend_report(out, a.scalings[0])
    except ValueError as exc:
        print(f"error: {out}: {exc}", file=sys.stderr)
        return 2
    print(f"{a.profile} heaps by density scaling (mean +- sd over seeds):")
    print(f"{'s':>7} {'n':>3} " + " ".join(f"{q:>26}" for q in TREND_QUANTITIES))
    for v in sorted(groups):
        cols = []
        for q in TREND_QUANTITIES:
            m, sd = stats([r[q] for r in groups[v]])
            cols.append(f"{m:>16.4g} +- {sd:<6.2g}")
        print(f"{v:>7g} {len(groups[v]):>3} " + " ".join(cols))
    for q, t in fits.items():
        print(f"{q}: slope {t['slope_per_decade']:.3g} +- {t['slope_se']:.2g} per decade of s; bias at s = "
              f"{a.scalings[0]:g}: {t['bias_at_device']:.3g} +- {t['bias_se']:.2g} (1 se; {t['n_heaps']} heaps, "
              f"pooled seed sd {t['sd_pooled']:.3g} on {t['sd_dof']} dof)")
    doc = {"profile": a.profile, "device_scaling": a.scalings[0],
           "groups": {f"{v:g}": groups[v] for v in sorted(groups)}, "trend": fits}
    tmp = os.path.join(out, "trend.json.tmp")
    with open(tmp, "w") as fh:
        json.dump(doc, fh, indent=2)
    os.replace(tmp, os.path.join(out, "trend.json"))
    if a.archive:
        shutil.copy2(os.path.join(out, "trend.json"), a.archive)
    print(f"written {os.path.join(out, 'trend.json')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
