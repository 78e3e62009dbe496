#!/usr/bin/env python3
"""Benchmark: where the time of a paper-scale specimen goes, and what threads and devices give.

Copies the checkpoint of RUN_DIR (a paper specimen, running or killed) once into OUT/run (so
every block starts from the same state while the run goes on), then alternates blocks of --steps
steps of each variant (yade_scripts/profile_checkpoint.py), --rounds times, so that a noisy shared
machine affects every variant alike. A variant is ``jN`` (yade -jN) followed by options of
profile_checkpoint.py joined with '+': ``j2``, ``j1+verlet=-0.1``, ``j2+cloud_window=100``.
Prints per block the steps/s, particle-steps/s and each engine's share, and the speed ratio of
every variant over the first as the median of the per-round ratios (with their range): the
ratio, not the absolute rate, is what a noisy machine lets one compare. Results:
OUT/blocks.json and OUT/summary.json.

Run (under any Python; yade on PATH):
    /usr/bin/python3 studies/profile_paper.py runs/paper_build/sample1_seed1 --out runs/studies/profile_deposit
        [--steps 300] [--rounds 3] [--variants j1 j2 j2+cloud_window=100]   (--threads 1 2 = j1 j2)
"""
import re
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PROFILE = os.path.join(os.path.dirname(HERE), "yade_scripts", "profile_checkpoint.py")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--out", required=True, help="study folder (new or an earlier one of this study)")
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--threads", type=int, nargs="+", help="shorthand for --variants j1 j2 ...")
    ap.add_argument("--variants", nargs="+", help="jN[+option=value...] (default j1 j2)")
    a = ap.parse_args(argv)
    variants = a.variants or [f"j{t}" for t in (a.threads or [1, 2])]
    bad = [v for v in variants if not re.fullmatch(r"j[1-9][0-9]*(\+[A-Za-z_][A-Za-z0-9_.]*=[-+.0-9e]+)*", v)]
    if bad or len(set(variants)) != len(variants):
        print(f"error: --variants: {bad[0] if bad else 'a variant twice'!r} (jN[+option=value...])",
              file=sys.stderr)
        return 2
    src = os.path.join(a.run_dir, ".checkpoint")
    if not os.path.isfile(os.path.join(src, "scene.yade.gz")):
        print(f"error: {a.run_dir}: no checkpoint ({src}/scene.yade.gz)", file=sys.stderr)
        return 2
    if a.steps < 1 or a.rounds < 1:
        print("error: --steps and --rounds must be >= 1", file=sys.stderr)
        return 2
    if os.path.exists(a.out) and not os.path.isfile(os.path.join(a.out, "blocks.json")) and os.listdir(a.out):
        print(f"error: --out {a.out}: exists and is no folder of this study (no blocks.json)", file=sys.stderr)
        return 2
    frozen = os.path.join(a.out, "run")
    if not os.path.isdir(os.path.join(frozen, ".checkpoint")):
        os.makedirs(frozen, exist_ok=True)
        shutil.copytree(src, os.path.join(frozen, ".checkpoint.part"))
        os.replace(os.path.join(frozen, ".checkpoint.part"), os.path.join(frozen, ".checkpoint"))
    blocks = []
    for rnd in range(a.rounds):
        for v in variants:
            threads, *opts = v.split("+")
            out = os.path.join(a.out, f"round{rnd}_{v.replace('=', '').replace('+', '_')}.json")
            if not os.path.isfile(out):
                cmd = ["yade", f"-{threads}", "-n", "-x", PROFILE, frozen, str(a.steps), out, *opts]
                res = subprocess.run(cmd, capture_output=True, text=True)
                if res.returncode != 0:
                    print(res.stdout[-2000:], res.stderr[-2000:], file=sys.stderr)
                    return 1
            with open(out) as fh:
                b = json.load(fh)
            b["round"], b["variant"] = rnd, v
            blocks.append(b)
            shares = ", ".join(f"{e['label'] or e['engine']} {100 * e['share']:.0f} %"
                               for e in b["engines"] if e["share"] >= 0.01)
            print(f"round {rnd} {v}: {b['steps_per_s']:.2f} steps/s, {b['particle_steps_per_s']:.3g} "
                  f"particle-steps/s ({b['n_spheres']} spheres, {b['real_interactions']} real of "
                  f"{b['interactions']} interactions, stage {b['stage']}); {shares}", flush=True)
    base = variants[0]
    summary = {"run_dir": os.path.abspath(a.run_dir), "from_step": blocks[0]["from_step"],
               "stage": blocks[0]["stage"], "steps_per_block": a.steps, "speedup": {}}

    def rate(r, v):
        return next(b for b in blocks if b["round"] == r and b["variant"] == v)["steps_per_s"]
    for v in variants[1:]:
        ratios = [rate(r, v) / rate(r, base) for r in range(a.rounds)]
        summary["speedup"][f"{v}_over_{base}"] = {"median": statistics.median(ratios),
                                                   "min": min(ratios), "max": max(ratios)}
        print(f"speed ratio {v} over {base}: median {statistics.median(ratios):.2f} "
              f"(range {min(ratios):.2f}-{max(ratios):.2f} over {a.rounds} rounds)")
    with open(os.path.join(a.out, "blocks.json"), "w") as fh:
        json.dump(blocks, fh, indent=1)
    with open(os.path.join(a.out, "summary.json"), "w") as fh:
        json.dump(summary, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
