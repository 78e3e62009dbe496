#!/usr/bin/env python3
"""Does every shipped model settle? Smoke specimens of both samples over many seeds, per model.

    python3 studies/settling_study.py --out runs/studies/settling [--seeds 20] [--effect-seeds 4]

Models: the paper's (params/base.yaml as shipped), the bare linear contact (``--no-effect
rolling_resistance``), and every library effect (yade_scripts/effects/) on the paper's model at
its default and at both ends of each parameter's documented range (``PARAMS[..]["range"]``).
The paper's model and the bare contact get ``--seeds`` seeds per sample (cheap, and the ones the
CI tests use), each effect variant ``--effect-seeds`` (the matrix is ~16 variants). Two runs at a
time (one single-thread YADE job per core). Per run: exit status (0 exported, 3 not settled),
steps, wall time, and for a run that hit the hard limit the grains that held its kinetic energy
(the NotSettled line names them, scene/equilibrium.py). Killed and restarted, finished runs are
reused (OUT/results/<job>.json). Writes OUT/summary.json and OUT/summary.md (the table in
docs/specimen.md). Runs under any Python 3; never imports scoria.
"""
import argparse
import concurrent.futures
import json
import os
import re
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "yade_scripts"))
LAUNCH = os.path.join(ROOT, "yade_scripts", "launch.py")
YADE_PY = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable


def models():
    """[(name, launch args, is_main)]: the paper's model, the bare contact, each effect variant."""
    import effects
    out = [("paper", [], True), ("bare", ["--no-effect", "rolling_resistance"], True)]
    for name, mod in sorted(effects.available().items()):
        variants = [(f"{name}(default)", ["--effect", name])] if name != "rolling_resistance" else []
        for pname, meta in mod.PARAMS.items():
            if meta.get("range") is None:
                continue
            for end in meta["range"]:
                if name == "rolling_resistance" and end == meta["default"]:
                    continue
                variants.append((f"{name}.{pname}={end:g}", ["--set", f"{name}.{pname}={end!r}"]))
        out += [(n, a, False) for n, a in variants]
    return out


def run_one(out, name, args, sample, seed):
    job = f"{re.sub(r'[^A-Za-z0-9_.=-]', '_', name)}-{sample}-s{seed}"
    res_file = os.path.join(out, "results", job + ".json")
    if os.path.isfile(res_file):
        with open(res_file) as fh:
            return json.load(fh)
    run_dir = os.path.join(out, "runs", job)
    cmd = [YADE_PY, LAUNCH, "specimen", "--sample", sample, "--profile", "smoke", "--seed", str(seed),
           *args, "--out", run_dir]
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    wall = time.time() - t0
    text = p.stdout + p.stderr
    steps = re.findall(r"exported \d+ spheres to .*?: top [^,]+, (\d+) steps", text)
    hit = re.findall(r"NOT settled within the hard limit \((\d+) steps", text)
    holders = re.findall(r"Most kinetic energy: (.*)$", text, re.M)
    rec = {"model": name, "sample": sample, "seed": seed, "rc": p.returncode,
           "steps": int(steps[-1]) if steps else (int(hit[-1]) if hit else None),
           "wall_s": round(wall, 1), "kinetic_energy_holders": holders[-1] if holders else None,
           "error": [x for x in text.splitlines() if x.startswith("error:") or "Error" in x][-3:]
           if p.returncode else []}
    os.makedirs(os.path.dirname(res_file), exist_ok=True)
    with open(res_file + ".part", "w") as fh:
        json.dump(rec, fh, indent=1)
    os.replace(res_file + ".part", res_file)
    print(f"[settling] {job}: exit {p.returncode}, {rec['steps']} steps, {wall:.0f} s"
          + (f"; {rec['kinetic_energy_holders']}" if rec["kinetic_energy_holders"] else ""), flush=True)
    return rec


def summarise(records):
    rows = {}
    for r in records:
        rows.setdefault(r["model"], []).append(r)
    table = []
    for name, rs in rows.items():
        ok = [r for r in rs if r["rc"] == 0]
        steps = sorted(r["steps"] for r in ok if r["steps"] is not None)
        table.append({"model": name, "runs": len(rs), "settled": len(ok),
                      "seeds": sorted({r["seed"] for r in rs}),
                      "steps_min": steps[0] if steps else None,
                      "steps_median": int(statistics.median(steps)) if steps else None,
                      "steps_max": steps[-1] if steps else None,
                      "wall_median_s": round(statistics.median(r["wall_s"] for r in ok), 1) if ok else None,
                      "failures": [{k: r[k] for k in ("sample", "seed", "rc", "kinetic_energy_holders", "error")}
                                   for r in rs if r["rc"] != 0]})
    return table


def markdown(table):
    lines = ["| model (smoke, both samples) | runs | settled | steps min / median / max | wall median (s) |",
             "|---|---|---|---|---|"]
    for t in table:
        lines.append(f"| {t['model']} | {t['runs']} | {t['settled']} | {t['steps_min']} / "
                     f"{t['steps_median']} / {t['steps_max']} | {t['wall_median_s']} |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "studies", "settling"))
    ap.add_argument("--seeds", type=int, default=20, help="seeds per sample, paper's model and bare contact")
    ap.add_argument("--effect-seeds", type=int, default=4, help="seeds per sample, each effect variant")
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--only", default=None, help="comma list of model names (default all)")
    ap.add_argument("-j", type=int, default=2, help="simulations at once (default 2 = the cores)")
    a = ap.parse_args(argv)
    jobs = []
    only = set(a.only.split(",")) if a.only else None
    for name, args, main_model in models():
        if only and name not in only:
            continue
        n = a.seeds if main_model else a.effect_seeds
        for seed in range(a.first_seed, a.first_seed + n):
            for sample in ("sample1", "sample2"):
                jobs.append((name, args, sample, seed))
    print(f"[settling] {len(jobs)} smoke runs, {a.j} at a time -> {a.out}", flush=True)
    t0 = time.time()
    with concurrent.futures.ThreadPoolExecutor(a.j) as pool:
        records = list(pool.map(lambda j: run_one(a.out, *j), jobs))
    table = summarise(records)
    with open(os.path.join(a.out, "summary.json"), "w") as fh:
        json.dump({"table": table, "records": records, "wall_s": round(time.time() - t0)}, fh, indent=1)
    md = markdown(table)
    with open(os.path.join(a.out, "summary.md"), "w") as fh:
        fh.write(md)
    print(md)
    bad = sum(t["runs"] - t["settled"] for t in table)
    print(f"[settling] {bad} of {len(records)} runs did not settle", flush=True)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
