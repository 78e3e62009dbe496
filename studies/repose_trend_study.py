#!/usr/bin/env python3
"""The margins of tests/yade/test_repose_yade.py's smoke trend over other seeds.

    python3 studies/repose_trend_study.py --seeds 2 3 4 --out runs/studies/repose_trend

For each seed, the test's three smoke heaps (sample 1, mu_f 0.3, mu_r 0, 0.3, 0.9) via
``launch.py repose``, measured with ``scoria repose``; prints per seed the quantities the test
asserts: angle at mu_r 0 (bound < 20 deg), base diameter at mu_r 0 (bound > 0.12 m), the
separation a(0.9) - a(0) against the combined 95 % half-widths, the middle heap's place in the
trend, and the height-diameter ordering. Another seed stands in for another CPU's trajectory.
Finished runs are reused (resume). Runs under any Python 3; never imports scoria.
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LAUNCH = os.path.join(ROOT, "yade_scripts", "launch.py")
YADE_PY = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
MU_F_LOW, MU_RS = 0.3, (0.0, 0.3, 0.9)        # as tests/yade/test_repose_yade.py


def heap(out, seed, mu_r):
    run = os.path.join(out, f"s{seed}-mu_r_{mu_r}")
    if not os.path.isfile(os.path.join(run, "meta.yaml")):
        p = subprocess.run([YADE_PY, LAUNCH, "repose", "--sample", "sample1", "--profile", "smoke",
                            "--seed", str(seed), "--set", f"mu_r={mu_r}", "--set", f"mu_f={MU_F_LOW}",
                            "--out", run], capture_output=True, text=True, cwd=ROOT)
        if p.returncode != 0:
            return run, {"error": f"launch.py exit {p.returncode}: {p.stderr.strip()[-500:]}"}
    py = os.path.join(ROOT, ".venv", "bin", "python")
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "analysis"))
    ana = os.path.join(run, "repose")
    p = subprocess.run([py if os.path.exists(py) else sys.executable, "-m", "scoria", "repose", run,
                        "--out", ana], capture_output=True, text=True, env=env)
    if p.returncode != 0:
        return run, {"error": f"scoria repose exit {p.returncode}: {p.stderr.strip()}"}
    with open(os.path.join(ana, "analysis.json")) as fh:
        return run, json.load(fh)


def margins(res):
    a = {m: res[m]["angle_of_repose_deg"] for m in MU_RS}
    half = {m: 0.5 * (res[m]["angle_of_repose_ci95"][1] - res[m]["angle_of_repose_ci95"][0]) for m in MU_RS}
    hd = {m: res[m]["angle_of_repose_methods"]["height_diameter"] for m in MU_RS}
    return {"angle_mu_r_0": a[0.0], "base_diameter_mu_r_0": res[0.0]["heap_base_diameter"],
            "separation": a[0.9] - a[0.0], "combined_half_width": (half[0.0] ** 2 + half[0.9] ** 2) ** 0.5,
            "middle_above_low": a[0.3] + half[0.3] - a[0.0], "middle_below_high": a[0.9] + half[0.9] - (a[0.3] - half[0.3]),
            "hd_order": hd[0.9] - hd[0.0], "angles": a}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[2, 3, 4])
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "studies", "repose_trend"))
    ap.add_argument("-j", type=int, default=2)
    a = ap.parse_args(argv)
    jobs = [(s, m) for s in a.seeds for m in MU_RS]
    with concurrent.futures.ThreadPoolExecutor(a.j) as pool:
        done = dict(zip(jobs, pool.map(lambda j: heap(a.out, *j), jobs)))
    rows = {}
    for s in a.seeds:
        res = {m: done[(s, m)][1] for m in MU_RS}
        bad = [f"{done[(s, m)][0]}: {r['error']}" for m, r in res.items() if "error" in r]
        rows[s] = {"errors": bad} if bad else margins(res)
        print(f"seed {s}: {json.dumps(rows[s])}", flush=True)
    with open(os.path.join(a.out, "margins.json"), "w") as fh:
        json.dump(rows, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
