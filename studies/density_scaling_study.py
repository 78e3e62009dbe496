#!/usr/bin/env python3
"""Study: does the time-saving device change porosity or coordination number?

Device: deposit with density scaling x s (grain mass and weight x s, i.e. kn / s for the
dynamics; dt x sqrt(s)) and dt = 0.6 PWaveTimeStep, then unload gradually to the real density (s
halved every --unload-steps steps, walls frictionless for the first numerics.unload_release_steps
of each halving) and settle again at the real density (the final stage). Reference: no scaling
(s = 1), dt = 0.4 PWaveTimeStep (base.yaml), handed over to the same final stage once its skeleton
is at rest. Default profile smoke (6 cm cube, GSD truncated below 6.3 mm, ~290 spheres), so that
the unscaled runs finish in minutes; several seeds each.

For each group: mean and sample standard deviation over seeds of the domain porosity, the core
porosity (inset 2 Dmin, Monte Carlo), the coordination number, the mean sphere-sphere normal
contact force (N) and the wall loads over the grains' weight (floor, side walls); the device
passes for a quantity when |mean_device - mean_reference| <= 2 * sqrt(sd_dev^2/n_dev +
sd_ref^2/n_ref) (the 95 % scatter of a difference of means) -- printed with the numbers. Also
prints the particle-steps/s and wall time.

Run (one yade at a time; resumable: finished runs are reused):
    /usr/bin/python3 studies/density_scaling_study.py [--seeds 1 2 3 4 5]
        [--scalings 300] [--unload-steps 5000 0] [--sample sample1]
Results: runs/studies/density_scaling/summary.json and the printed table.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "yade_scripts"))

from scene import packing  # noqa: E402
from scene.params import ROOT  # noqa: E402

# smoke's hard limits raised for its (17 x more steps) unscaled runs; quick's own (2e6 steps, 20 s)
# are enough, so a quick device run is the same run as the main job's or a launch.py specimen run
SMALL = {"smoke": ["equilibrium.max_steps=3000000", "equilibrium.max_simulated_time=10.0"]}
REFERENCE = ["density_scaling=1", "numerics.dt_safety=0.4"]


def device(scaling, unload_steps):
    """The device: density scaling x ``scaling``, dt = 0.6 PWaveTimeStep, unloading."""
    return [f"density_scaling={scaling:g}", "numerics.dt_safety=0.6",
            f"numerics.unload_steps={unload_steps}"]


def run_one(sample, group, sets, seed, out_root, profile="smoke", extra=()):
    out = os.path.join(out_root, f"{sample}_{group}_seed{seed}")
    if os.path.isfile(os.path.join(out, "meta.yaml")):
        return out
    cmd = [sys.executable, os.path.join(ROOT, "yade_scripts", "launch.py"), "specimen",
           "--sample", sample, "--profile", profile, "--out", out, "--seed", str(seed)]
    for s in SMALL.get(profile, []) + list(extra) + sets:
        cmd += ["--set", s]
    t0 = time.time()
    print(f"[study] {group} seed {seed}: " + " ".join(cmd), flush=True)
    with open(out + ".log", "w") as log:
        rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT)
    if rc != 0:
        raise SystemExit(f"[study] run failed (exit {rc}), see {out}.log")
    print(f"[study] {group} seed {seed} done in {time.time() - t0:.0f} s", flush=True)
    return out


def stats(values):
    n = len(values)
    mean = sum(values) / n
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1)) if n > 1 else float("nan")
    return mean, sd


SPECIMEN_QUANTITIES = ("domain_porosity", "core_porosity", "coordination_number", "mean_contact_fn",
                       "floor_load_over_weight", "side_walls_load_over_weight", "max_rel_overlap",
                       "wall_time_s", "particle_steps_per_s")


def compare(rows_dev, rows_ref, quantities=SPECIMEN_QUANTITIES):
    """{quantity: means, sds, n, difference, 2 se of the difference, within_scatter} for every
    quantity of ``quantities`` that all rows have (default: porosities, coordination number,
    mean contact normal force, wall loads / weight, overlap, cost).

    Each group's own number of seeds is used; a group with a single seed has no sd of its own,
    and then the other group's sd stands in for it (``sd_borrowed``: a stated assumption that the
    seed scatter is the same with and without the device)."""
    out = {}
    nd, nr = len(rows_dev), len(rows_ref)
    for q in quantities:
        if not all(q in r for r in rows_dev + rows_ref):
            continue                  # rows measured before the quantity existed
        md, sd_d = stats([r[q] for r in rows_dev])
        mr, sd_r = stats([r[q] for r in rows_ref])
        borrowed = None
        if math.isnan(sd_r) and not math.isnan(sd_d):
            sd_r, borrowed = sd_d, "reference"
        elif math.isnan(sd_d) and not math.isnan(sd_r):
            sd_d, borrowed = sd_r, "device"
        se2 = 2 * math.sqrt(sd_d ** 2 / nd + sd_r ** 2 / nr)
        out[q] = {"device_mean": md, "device_sd": sd_d, "device_n": nd, "reference_mean": mr,
                  "reference_sd": sd_r, "reference_n": nr, "sd_borrowed": borrowed,
                  "difference": md - mr, "two_se_of_difference": se2,
                  "within_scatter": abs(md - mr) <= se2}
    return out


def measure(folder, seed):
    run = packing.read_run(folder)
    dmin = 2 * run["spheres"][:, 3].min()
    core, ci = packing.core_porosity(run, inset=2 * dmin)
    perf = run["meta"].get("performance", {})
    loads = packing.wall_loads(run)
    return {"seed": seed, "n_spheres": len(run["spheres"]),
            "domain_porosity": packing.domain_porosity(run),
            "core_porosity": core, "core_porosity_ci95": ci,
            "coordination_number": packing.coordination_number(run),
            "max_rel_overlap": float(packing.relative_overlaps(run).max()),
            "mean_contact_fn": float(run["contacts"][:, 8].mean()),
            "floor_load_over_weight": loads.get("floor", 0.0),
            "side_walls_load_over_weight": sum(v for k, v in loads.items() if k != "floor"),
            "steps": run["meta"]["steps"], "simulated_time_s": run["meta"]["simulated_time"],
            "wall_time_s": run["meta"]["wall_time"],
            "particle_steps_per_s": perf.get("particle_steps_per_s")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--scalings", type=float, nargs="+", default=[300.0],
                    help="density-scaling factors of the device groups")
    ap.add_argument("--unload-steps", type=int, nargs="+", default=[5000],
                    help="steps per halving of the scaling when unloading (0 = no unloading)")
    ap.add_argument("--sample", default="sample1")
    ap.add_argument("--profile", default="smoke",
                    help="specimen profile of every group (quick: the reference takes ~1.5 h per seed)")
    ap.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE",
                    help="extra override for every group, e.g. specimen.truncate_below_mm=4.2")
    ap.add_argument("--groups", nargs="+", default=None,
                    help="run only these groups (e.g. to add device seeds while a reference runs)")
    ap.add_argument("--reference-seeds", type=int, nargs="+", default=None,
                    help="seeds of the unscaled reference (default: --seeds)")
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "studies", "density_scaling"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    groups = {"reference": REFERENCE}
    for s in a.scalings:
        for u in a.unload_steps:
            groups[f"device_s{s:g}_unload{u}"] = device(s, u)
    rows = {g: [] for g in groups}
    ref_seeds = a.reference_seeds or a.seeds
    jobs = [(seed, group) for seed in sorted(set(a.seeds) | set(ref_seeds)) for group in groups
            if (not a.groups or group in a.groups)
            and seed in (ref_seeds if group == "reference" else a.seeds)]
    total = len(jobs)
    done = 0
    t0 = time.time()
    for seed, group in jobs:
        out = run_one(a.sample, group, groups[group], seed, a.out, a.profile, a.sets)
        rows[group].append(measure(out, seed))
        done += 1
        el = time.time() - t0
        print(f"[study] {done}/{total} runs, {el:.0f} s elapsed, ~{el / done * (total - done):.0f} s "
              f"left (mean so far)", flush=True)
    summary = {"sample": a.sample, "profile": a.profile, "extra_overrides": a.sets, "seeds": a.seeds,
               "reference_seeds": ref_seeds,
               "small_profile": SMALL.get(a.profile, []), "groups": groups,
               "runs": rows, "comparison": {}}
    for group, sets in groups.items():
        if group == "reference" or not rows[group] or not rows["reference"]:
            continue
        cmp_ = compare(rows[group], rows["reference"])
        summary["comparison"][group] = cmp_
        print(f"\nsample {a.sample}, profile {a.profile} {' '.join(a.sets)}: {len(rows[group])} device / "
              f"{len(rows['reference'])} reference seeds, mean +- sd over seeds: {' '.join(sets)} "
              f"vs reference {' '.join(REFERENCE)}")
        print(f"{'quantity':22s} {'device':>20s} {'reference':>20s} {'diff':>9s} {'2 se(diff)':>10s}"
              f"  within scatter")
        for q, c in cmp_.items():
            if c["sd_borrowed"] and q == "domain_porosity":
                print(f"  (one {c['sd_borrowed']} seed: its sd is borrowed from the other group)")
            print(f"{q:22s} {c['device_mean']:12.4g} +- {c['device_sd']:<7.2g}{c['reference_mean']:12.4g}"
                  f" +- {c['reference_sd']:<7.2g}{c['difference']:9.3g} {c['two_se_of_difference']:10.3g}  "
                  f"{'yes' if c['within_scatter'] else 'NO'}")
    tmp = os.path.join(a.out, "summary.json.tmp")
    with open(tmp, "w") as fh:
        json.dump(summary, fh, indent=2)
    os.replace(tmp, os.path.join(a.out, "summary.json"))
    print(f"\nwritten {os.path.join(a.out, 'summary.json')}")


if __name__ == "__main__":
    main()
