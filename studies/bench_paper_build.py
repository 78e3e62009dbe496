#!/usr/bin/env python3
"""Benchmark: where the wall time of a specimen build went, stage by stage (issue 14).

Reads each RUN's per-stage record (meta.yaml ``performance.stages`` of a finished run, or the
checkpoint's ``state.json`` ``stages`` of one still running or killed; docs/contracts.md) and
prints per stage the steps, the wall time of its ``O.run`` chunks (h), the particle-steps per s
and the share of the run, then the total against the issue's target of 60 min per paper-scale
specimen. A running build also shows its stage now. What it cannot give is the ratio against
another protocol: that needs both on the same checkpoint, ``studies/profile_paper.py``.

Run (any Python 3 with pyyaml):
    python3 studies/bench_paper_build.py runs/specimens_paper/sample1_paper [RUN...] [--target-min 60]
Exit 2 (one line on stderr, nothing on stdout) when a RUN has neither record.

>>> rows = stage_rows({"specimen deposit": {"steps": 100, "wall_s": 3600.0},
...                    "specimen unload": {"steps": 50, "wall_s": 1800.0}}, 1000)
>>> [(r["stage"], r["steps"], r["wall_h"], r["particle_steps_per_s"], r["share"]) for r in rows]
[('specimen deposit', 100, 1.0, 27.8, 0.667), ('specimen unload', 50, 0.5, 27.8, 0.333)]
"""
import argparse
import json
import os
import sys

import yaml


class NoRecord(Exception):
    """A run folder without a per-stage record (the message names the file)."""


def read_stages(run):
    """(stages dict, spheres, state text) of a run folder: the export's record, else the checkpoint's.
    :class:`NoRecord` when the folder has neither."""
    meta = os.path.join(run, "meta.yaml")
    if os.path.isfile(meta):
        with open(meta) as fh:
            m = yaml.safe_load(fh)
        stages = (m.get("performance") or {}).get("stages")
        if stages is None:
            raise NoRecord(f"{meta}: no performance.stages (a run of code before def4692)")
        return stages, int(m["n_spheres"]), "exported"
    state = os.path.join(run, ".checkpoint", "state.json")
    if os.path.isfile(state):
        with open(state) as fh:
            st = json.load(fh)
        if "stages" not in st:
            raise NoRecord(f"{state}: no stages record (a run of code before def4692)")
        n = st.get("n_spheres") or st.get("n_grains")
        return st["stages"], int(n) if n else None, f"running or killed, in stage {st.get('stage', '?')}"
    raise NoRecord(f"{run}: neither meta.yaml nor .checkpoint/state.json (not a specimen or repose run)")


def stage_rows(stages, n_spheres):
    """One row per stage: steps, wall h, particle-steps/s (None without a sphere count), share of
    the wall time."""
    total = sum(v["wall_s"] for v in stages.values()) or 1.0
    return [{"stage": k, "steps": int(v["steps"]), "wall_h": round(v["wall_s"] / 3600.0, 3),
             "particle_steps_per_s": (round(n_spheres * v["steps"] / v["wall_s"], 1)
                                      if n_spheres and v["wall_s"] > 0 else None),
             "share": round(v["wall_s"] / total, 3)} for k, v in stages.items()]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--target-min", type=float, default=60.0, help="the issue's wall time per specimen (min)")
    a = ap.parse_args(argv)
    try:
        read = [(r, *read_stages(r)) for r in a.runs]       # every input checked before any output
    except (NoRecord, OSError, yaml.YAMLError, ValueError, KeyError) as exc:
        print(f"error: {exc}".replace("\n", " "), file=sys.stderr)
        return 2
    for run, stages, n, what in read:
        rows = stage_rows(stages, n)
        wall_h = sum(r["wall_h"] for r in rows)
        print(f"{run}: {what}; {n or '?'} spheres")
        print("| stage | steps | wall (h) | particle-steps/s | share |\n|---|---|---|---|---|")
        for r in rows:
            rate = "-" if r["particle_steps_per_s"] is None else f"{r['particle_steps_per_s']:.3g}"
            print(f"| {r['stage']} | {r['steps']:,} | {r['wall_h']:.2f} | {rate} | {r['share']:.0%} |")
        print(f"| total | {sum(r['steps'] for r in rows):,} | {wall_h:.2f} | | |")
        print(f"{wall_h * 60 / a.target_min:.1f} x the {a.target_min:g}-min target so far\n")


if __name__ == "__main__":
    sys.exit(main())
