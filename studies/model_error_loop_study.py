#!/usr/bin/env python3
"""The model-error loop end to end: hidden effect -> compare -> diagnose -> add the effect -> compare.

    python3 studies/model_error_loop_study.py --profile quick --out runs/model_error_loop_quick

Synthetic measurements are made by the suite's own specimen script with an effect the baseline
(the bare linear contact with sliding friction) lacks, rolling resistance mu_r 0.5, plus noise
(``scoria measurements from-runs --noise-from``); then the user's loop runs with the ``scoria``
CLI: ``compare`` (the model fails), ``diagnose --plan`` (a yade-batch table of fingerprint runs),
the table's rows, ``diagnose`` (collect: ranks the candidates), a rerun with the fitted effect,
``compare`` again and ``history``. Two controls reuse the plan's runs: data made by the baseline
itself (other seeds), and data made with cohesion diagnosed with cohesion left out of the
candidates (``outside_candidates``). Simulations run two at a time (the machine's two cores,
as ``yade-batch -j2``: one single-thread ``launch.py specimen`` job per core); each is then
analysed with ``scoria analyze``. Killed and restarted, finished runs (with analysis.json) are
reused, so the study resumes.

Writes into OUT: runs/, the measurement files, compare*/ (residual figures), diagnosis_*.json,
history.jsonl + history.png and summary.json (numbers, simulations used, wall time).
This driver runs under any Python 3 and never imports the analysis package (it calls the CLI).
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "yade_scripts"))

#: Observables the smoke and quick specimens give robustly (sample 1): the cmc porosity and the
#: coordination number of all spheres (the cmc of a smoke specimen holds ~100 spheres only, and
#: its fabric anisotropy has a 95 % interval of +-0.09: no information).
OBSERVABLES = "porosity,coordination_number,coordination_number_all"
NOISE = os.path.join(ROOT, "params", "measurements", "smoke_noise.yaml")
#: Per profile: the cmc (the largest that fits: reduced specimens are smaller than 12 Dmax + margins)
#: and the Monte Carlo points.
ANALYZE = {"smoke": ["--cmc-edge-fit", "--points", "200000"],
           "quick": ["--cmc-edge-fit", "--points", "1000000"],
           "paper": []}
#: Per profile: --set overrides of every run (none: the plain profiles).
PROFILE_SETS = {}
DEFAULTS = {
    # The baseline = the simplest model a user starts from: the bare linear contact with sliding
    # friction (the paper's rolling resistance switched off for every run that does not set it).
    "base_off": ["rolling_resistance"],
    "hidden": "rolling_resistance.mu_r=0.5",           # the paper's angularity proxy
    "candidates": ["rolling_resistance.mu_r=0.25,0.8", "cohesion.strength=5000,15000"],
    # control "not in the library": data made with cohesion, diagnosed with cohesion left out of the
    # candidates (a lower sliding friction, mu_f 0.7 -> 0.3, was tried first: cohesion mimics it on
    # these observables, both raise N_c; docs/model_error_loop.md)
    "outside": "cohesion.strength=15000",
    "outside_candidates": ["rolling_resistance.mu_r=0.25,0.8"],
    # four data seeds: with two, the data's sigma is a 1-dof sd, which compare takes as Student's t on
    # 1 dof; on one machine's trajectory (2026-12-25) it read chi2/dof 3.74 (p 0.011) where three
    # seed sets had given 6.3-21.9, and the CI test failed (docs/model_error_loop.md "The CI test")
    "model_seeds": [1, 2, 3, 4], "data_seeds": [11, 12, 15, 16], "control_seeds": [13, 14], "plan_seeds": [1],
}


def with_base(args, base_off):
    """Job arguments plus ``--no-effect E`` for every baseline-off effect E the job does not set
    (``--no-effect`` is applied after ``--set`` by the launcher, so it must be left out when a
    job adds that effect, e.g. a rolling-resistance plan run on the bare baseline)."""
    sets = sets_of(args)
    return list(args) + [a for e in base_off if not any(x.startswith(e + ".") for x in sets)
                         for a in ("--no-effect", e)]


def scoria(*args, check=True):
    """Run the scoria CLI (the analysis package's console command) and return its stdout."""
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "analysis"))
    py = os.path.join(ROOT, ".venv", "bin", "python")
    res = subprocess.run([py if os.path.exists(py) else sys.executable, "-m", "scoria", *args],
                         capture_output=True, text=True, env=env)
    if check and res.returncode != 0:
        raise RuntimeError(f"scoria {' '.join(args[:2])} failed ({res.returncode}): {res.stderr.strip()}")
    return res.stdout


def simulate(job, profile, sample="sample1", command="specimen"):
    """One run via ``launch.py COMMAND`` (specimen or repose), then ``scoria analyze`` (or ``scoria
    repose``); returns (out_dir, error text or ''). ``job`` is (out_dir, launcher arguments); a
    ``--sample S`` among them is the run's sample (default ``sample``). A run that already has its analysis JSON is
    reused (resume after a kill); a heap is measured again every time (a second), so the current
    ``scoria repose`` judges it (it refuses a plug jammed in the lifted vessel: NOT_A_HEAP)."""
    out, args = job
    if "--sample" in args:                   # a job may name its sample (a plan row of sample 2)
        k = args.index("--sample")
        sample, args = args[k + 1], args[:k] + args[k + 2:]
    analysis = os.path.join(out, "repose" if command == "repose" else "analysis", "analysis.json")
    if os.path.isfile(analysis) and command != "repose":
        return out, ""
    log = out + ".log"
    code = 0
    os.makedirs(os.path.dirname(out), exist_ok=True)
    if not os.path.isfile(os.path.join(out, "meta.yaml")):     # meta.yaml = a complete export
        with open(log, "w") as fh:
            code = subprocess.call(["/usr/bin/python3", os.path.join(ROOT, "yade_scripts", "launch.py"),
                                    command, "--sample", sample, "--profile", profile, "--out", out,
                                    *set_args(PROFILE_SETS.get(profile, [])),
                                    *args], stdout=fh, stderr=subprocess.STDOUT)
    if code == 0:
        try:
            if command == "repose":
                scoria("repose", out, "--out", os.path.dirname(analysis))
            else:
                scoria("analyze", out, *ANALYZE.get(profile, []), "--no-psd", "--no-sensitivity",
                       "--no-figures", "--quiet")
        except RuntimeError as exc:
            return out, str(exc)
    return out, "" if code == 0 else f"launch.py exit {code}: " + open(log).read()[-1500:]


#: Part of ``scoria repose``'s refusal of a run that left no heap: such a run is left out of the
#: pool's result (with a note), it is the test's outcome, not a failure of the study.
NOT_A_HEAP = "so this is not a heap"
JOBS = int(os.environ.get("SCORIA_LOOP_JOBS", "2"))    # simulations at a time (1 on a shared machine)


def pool(jobs, profile, progress=None, command="specimen"):
    """Run the jobs JOBS at a time (default 2 = both cores); raise with the logs of failed ones."""
    t0 = time.time()
    done = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=JOBS) as ex:
        for k, res in enumerate(ex.map(lambda j: simulate(j, profile, command=command), jobs), 1):
            done.append(res)
            if progress:
                el = time.time() - t0
                print(f"[loop] {k}/{len(jobs)} simulations, {el:.0f} s, ~{el / k * (len(jobs) - k):.0f} s left",
                      file=sys.stderr, flush=True)
    for out, err in done:
        if NOT_A_HEAP in err:
            print(f"[loop] left out {out}: {err.splitlines()[-1]}", file=sys.stderr, flush=True)
    bad = [f"{out}: {err}" for out, err in done if err and NOT_A_HEAP not in err]
    if bad:
        raise RuntimeError("simulation failed:\n" + "\n".join(bad))
    return [out for out, err in done if not err]


def table_jobs(path, folder):
    """Rows of a ``scoria diagnose --plan`` table as launch.py jobs (baseline rows skipped: the
    baseline runs exist); the same rows ``launch.py batch TABLE`` would hand to yade-batch."""
    from scene import table
    jobs = []
    for row in table.parse_table(path).values():
        if row["description"].startswith("baseline"):
            continue
        sets = [f"{k}={v}" for k, v in row.items()
                if k not in ("description", "sample", "profile", "seed") and v != "*"]
        jobs.append((os.path.join(folder, row["description"]),
                     ["--seed", str(row["seed"]), "--sample", str(row["sample"])] + set_args(sets)))
    return jobs


def both_tests(folder_of, sets, seeds, profile, repose_profile):
    """One model (``sets``: KEY=VALUE overrides) at ``seeds`` as specimens on ``profile`` and heaps
    on ``repose_profile``, each in ``folder_of(test, seed)`` (test "specimen" or "repose"):
    (specimen run folders, heap run folders)."""
    args = set_args(sets)
    spec = pool([(folder_of("specimen", s), ["--seed", str(s)] + args) for s in seeds], profile, progress=True)
    heaps = pool([(folder_of("repose", s), ["--seed", str(s)] + args) for s in seeds], repose_profile,
                 progress=True, command="repose")
    return spec, heaps


def set_args(sets):
    """``--set KEY=VALUE`` for each override: the launcher arguments of a list of overrides."""
    return [a for v in sets for a in ("--set", v)]


def sets_of(args):
    """The KEY=VALUE overrides of launcher arguments: the inverse of :func:`set_args`."""
    return [args[k + 1] for k in range(len(args) - 1) if args[k] == "--set"]


def candidate_args(names):
    """``--candidate NAME`` for each name: the diagnose arguments of a candidate list."""
    return [a for c in names for a in ("--candidate", c)]


def _cands(cfg, key="candidates"):
    return candidate_args(cfg[key])


def run_loop(work, profile="smoke", progress=True, **overrides):
    """The whole loop in folder ``work``; returns a summary dict (see the module docstring)."""
    cfg = dict(DEFAULTS, **overrides)
    t0 = time.time()
    runs = os.path.join(work, "runs")
    os.makedirs(runs, exist_ok=True)
    data_jobs = ([(os.path.join(runs, f"baseline-s{s}"), ["--seed", str(s)]) for s in cfg["model_seeds"]]
                 + [(os.path.join(runs, f"hidden-s{s}"), ["--seed", str(s), "--set", cfg["hidden"]])
                    for s in cfg["data_seeds"]]
                 + [(os.path.join(runs, f"null-s{s}"), ["--seed", str(s)]) for s in cfg["control_seeds"]]
                 + [(os.path.join(runs, f"outside-{cfg['outside']}-s{s}"), ["--seed", str(s), "--set", cfg["outside"]])
                    for s in cfg["control_seeds"]])
    off = cfg["base_off"]
    done = pool([(o, with_base(a, off)) for o, a in data_jobs], profile, progress)
    nm, nd, nc = len(cfg["model_seeds"]), len(cfg["data_seeds"]), len(cfg["control_seeds"])
    baseline, hidden = done[:nm], done[nm:nm + nd]
    null, outside = done[nm + nd:nm + nd + nc], done[nm + nd + nc:]
    meas = {}
    for name, dirs in (("hidden", hidden), ("null", null), ("outside", outside)):
        meas[name] = os.path.join(work, f"meas_{name}.yaml")
        scoria("measurements", "from-runs", *dirs, "--out", meas[name], "--observables", OBSERVABLES,
               "--noise-from", NOISE, "--seed", "5")
    hist = os.path.join(work, "history.jsonl")
    if os.path.exists(hist):
        os.remove(hist)                       # a resumed study rebuilds its history
    text = {"compare_baseline": scoria("compare", meas["hidden"], *baseline, "--out",
                                       os.path.join(work, "compare_baseline"), "--history", hist)}
    text["plan"] = scoria("diagnose", meas["hidden"], "--baseline", *baseline, "--plan",
                          os.path.join(work, "plan"), "--seeds", ",".join(map(str, cfg["plan_seeds"])),
                          *_cands(cfg))
    table_path = os.path.join(work, "plan", "diagnose_specimen.table")
    plan_runs = pool([(o, with_base(a, off)) for o, a in table_jobs(table_path, runs)], profile, progress)
    diag = {}
    for name in meas:
        out = os.path.join(work, f"diagnosis_{name}.json")
        text[f"diagnose_{name}"] = scoria("diagnose", meas[name], "--baseline", *baseline, "--runs",
                                          *plan_runs, "--out", out,
                                          *_cands(cfg, "outside_candidates" if name == "outside" else "candidates"))
        with open(out) as fh:
            diag[name] = json.load(fh)
    top = diag["hidden"]["candidates"][0]
    fit = f"{top['key']}={top['strength']:.6g}"
    if diag["hidden"]["verdict"] != "match":
        # the user adds an effect only on a confident match; otherwise the loop stops here
        summary = {"profile": profile, "config": cfg, "wall_time_s": round(time.time() - t0, 1),
                   "n_simulations": len(done) + len(plan_runs), "stopped": "no confident match",
                   "n_simulations_diagnosis": diag["hidden"]["n_simulations"],
                   "diagnosis": {n: {"verdict": d["verdict"], "message": d["message"]} for n, d in diag.items()},
                   "table": table_path, "work": work, "text": text}
        with open(os.path.join(work, "summary.json"), "w") as fh:
            json.dump(summary, fh, indent=2)
        return {"summary": summary, "diag": diag, "hist": hist,
                "first": json.load(open(os.path.join(work, "compare_baseline", "compare.json")))}
    fixed = pool([(os.path.join(runs, f"fixed-{top['candidate']}-{top['strength']:.6g}-s{s}"),
                   with_base(["--seed", str(s), "--set", fit], off))
                  for s in cfg["model_seeds"]], profile, progress)
    text["compare_fixed"] = scoria("compare", meas["hidden"], *fixed, "--out",
                                   os.path.join(work, "compare_fixed"), "--history", hist)
    text["history"] = scoria("history", hist, "--figure", os.path.join(work, "history.png"))
    with open(os.path.join(work, "compare_baseline", "compare.json")) as fh:
        first = json.load(fh)
    with open(os.path.join(work, "compare_fixed", "compare.json")) as fh:
        second = json.load(fh)
    summary = {"profile": profile, "config": cfg, "wall_time_s": round(time.time() - t0, 1),
               "n_simulations": len(done) + len(plan_runs) + len(fixed),
               "n_simulations_diagnosis": diag["hidden"]["n_simulations"],
               "baseline": {k: first[k] for k in ("chi2", "dof", "chi2_per_dof", "p_value")},
               "fixed": {k: second[k] for k in ("chi2", "dof", "chi2_per_dof", "p_value")},
               "fitted": fit, "diagnosis": {n: {"verdict": d["verdict"], "message": d["message"]}
                                            for n, d in diag.items()},
               "table": table_path, "work": work, "text": text}
    with open(os.path.join(work, "summary.json"), "w") as fh:
        json.dump(summary, fh, indent=2)
    return {"summary": summary, "first": first, "second": second, "diag": diag, "hist": hist}


SEED_KEYS = ("model_seeds", "data_seeds", "control_seeds", "plan_seeds")


def shifted_seeds(offset):
    """DEFAULTS' seed lists, every seed + ``offset``: another seed set for the same loop (the
    robustness study of tests/yade/test_hidden_effect_yade.py; another CPU follows other trajectories,
    which another seed set stands in for)."""
    return {k: [s + offset for s in DEFAULTS[k]] for k in SEED_KEYS}


def robustness_row(res):
    """The quantities tests/yade/test_hidden_effect_yade.py asserts, from one loop's result."""
    d = res["diag"]
    top = d["hidden"]["candidates"][0]
    row = {"baseline_chi2_per_dof": res["first"]["chi2_per_dof"], "baseline_fails": res["first"]["fails"],
           "hidden_verdict": d["hidden"]["verdict"], "hidden_top": top["candidate"],
           "hidden_strength": top["strength"], "hidden_interval_95": top.get("interval_95"),
           "null_verdict": d["null"]["verdict"], "outside_verdict": d["outside"]["verdict"]}
    if "second" in res:
        row["fixed_chi2_per_dof"] = res["second"]["chi2_per_dof"]
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--profile", default="quick")
    ap.add_argument("--out", default=None, help="work folder (default runs/model_error_loop_<profile>)")
    ap.add_argument("--seed-offsets", default=None, metavar="K1,K2,...",
                    help="run the loop once per offset (every seed + K) into OUT/offset-K and print the "
                         "tested quantities of each: the robustness study of the hidden-effect test")
    a = ap.parse_args()
    work = os.path.abspath(a.out or os.path.join(ROOT, "runs", f"model_error_loop_{a.profile}"))
    if a.seed_offsets:
        rows = {}
        for k in [int(x) for x in a.seed_offsets.split(",")]:
            res = run_loop(os.path.join(work, f"offset-{k}"), a.profile, **shifted_seeds(k))
            rows[k] = robustness_row(res)
            print(f"offset {k}: {json.dumps(rows[k])}", flush=True)
        with open(os.path.join(work, "robustness.json"), "w") as fh:
            json.dump(rows, fh, indent=1)
        return 0
    res = run_loop(work, a.profile)
    s = res["summary"]
    for key, text in s["text"].items():
        print(f"==== {key}\n{text}")
    if s.get("stopped"):
        print(f"loop stopped: {s['stopped']}")
    print(f"simulations: {s['n_simulations']} ({s['n_simulations_diagnosis']} for the diagnosis), "
          f"wall time {s['wall_time_s']:.0f} s; summary in {os.path.join(work, 'summary.json')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
