#!/usr/bin/env python3
"""Benchmark of the cylinder-lift repose test: one quick run, then the reduced sweep on 2 cores.

Runs under /usr/bin/python3 (never imports yade; it drives the launcher):

    python3 studies/bench_repose.py [--skip-single] [--skip-sweep] [--out FILE]

Measures (written to FILE, default runs/bench/bench_repose.json, and printed):
  * one ``quick`` run (sample 1, mu_f 0.7, mu_r 0.6): wall time (s), grains, steps, simulated
    time, particle-steps per second (grains x steps / wall time of the YADE run);
  * the reduced sweep ``params/batch/repose_sweep_reduced.table`` through yade-batch -j2 (both
    cores): total wall time, jobs, sum of the jobs' own wall times, the parallel speed-up
    (sum / total), and the aggregate particle-steps per second.
No pass/fail: timings on this shared machine are noisy; compare ratios from one invocation.
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import time

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LAUNCH = os.path.join(ROOT, "yade_scripts", "launch.py")
TABLE = os.path.join(ROOT, "params", "batch", "repose_sweep_reduced.table")


def _meta(run):
    with open(os.path.join(run, "meta.yaml")) as fh:
        return yaml.safe_load(fh)


def single(out_dir):
    t0 = time.time()
    rc = subprocess.call([sys.executable, LAUNCH, "repose", "--sample", "sample1", "--profile", "quick",
                          "--out", out_dir, "--set", "mu_f=0.7", "--set", "mu_r=0.6"])
    wall = time.time() - t0
    if rc != 0:
        return {"exit_status": rc, "wall_time_s": wall}
    m = _meta(out_dir)
    return {"exit_status": 0, "wall_time_s": wall, "n_grains": m["n_spheres"], "steps": m["steps"],
            "simulated_time_s": m["simulated_time"], "yade_run_wall_time_s": m["wall_time"],
            "particle_steps_per_s": m["performance"]["particle_steps_per_s"], "dt_s": m["time_saving"]["dt"]}


def sweep():
    t0 = time.time()
    rc = subprocess.call([sys.executable, LAUNCH, "batch", TABLE, "--jobs", "2"])
    wall = time.time() - t0
    runs = [os.path.dirname(p) for p in glob.glob(os.path.join(ROOT, "runs", "repose_sweep_reduced", "*", "meta.yaml"))]
    metas = [_meta(r) for r in runs]
    job_wall = sum(m["wall_time"] for m in metas)
    ps = sum(m["n_spheres"] * m["steps"] for m in metas)
    return {"exit_status": rc, "wall_time_s": wall, "jobs_done": len(metas), "sum_job_wall_time_s": job_wall,
            "parallel_speedup": job_wall / wall if wall > 0 else None,
            "aggregate_particle_steps_per_s": ps / wall if wall > 0 else None}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--skip-single", action="store_true")
    ap.add_argument("--skip-sweep", action="store_true")
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "bench", "bench_repose.json"))
    a = ap.parse_args()
    res = {"machine_cores": os.cpu_count()}
    if not a.skip_single:
        res["quick_run"] = single(os.path.join(ROOT, "runs", "bench", "repose_quick"))
    if not a.skip_sweep:
        res["reduced_sweep"] = sweep()
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    tmp = a.out + ".part"
    with open(tmp, "w") as fh:
        json.dump(res, fh, indent=2)
    os.replace(tmp, a.out)
    print(json.dumps(res, indent=2))
    return 0 if all(v.get("exit_status", 0) == 0 for v in res.values() if isinstance(v, dict)) else 1


if __name__ == "__main__":
    sys.exit(main())
