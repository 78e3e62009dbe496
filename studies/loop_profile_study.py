#!/usr/bin/env python3
"""Study: which library effects at mid-range strength a profile detects with N seeds (issue 15 item 4).

The loop can only name an effect that moves the observables beyond their seed scatter. This study
runs the baseline (the paper's model, params/base.yaml) and each library effect the baseline lacks
at the middle of its documented range (``analysis/scoria/effects_library.json``: the effect's
diagnosis strength parameter, midpoint of its range; ``--strength EFFECT=VALUE`` overrides) at
seeds 1..N of one profile, then the fingerprint study (``studies/fingerprint_study.py``): per
effect the shift of every scalar observable over the pooled seed sd, the combined test's p (an
effect is detectable when p < 0.01) and the seeds per group its best observable would need.
With ``--heaps-at S`` every group also builds a heap per seed (params/repose/<profile>.yaml at
density scaling S) and the fingerprint study runs on the heaps too (angle, height, base
diameter): an effect the specimen does not load (wall friction: the floor under a run-out;
twisting resistance: grains spinning as they roll down) may show there. The two tests' chi2 add
up to the combined test a joint diagnosis makes (``combined.json``). ``--specimen-set KEY=VALUE``
changes every specimen of the study (e.g. the unscaled deposit, whose wall friction is not reset
by the device's unloading); give such a study its own ``--out`` and ``--results``.

Run (one simulation per core by default: -j 1 beside another job; finished runs reused, so a
killed study resumes):
    /usr/bin/python3 studies/loop_profile_study.py --profile smoke --seeds 12 \
        [--effects cohesion twisting_resistance wall_friction] [--strength wall_friction=0.35] \
        [--heaps-at 300] [--specimen-set numerics.density_scaling=1] [-j 2]
        [--out runs/studies/loop_profile_smoke] [--results results/loop_profile_smoke/seeds12]
Writes OUT/runs/<effect>-seedS/ (heaps: OUT/runs/<effect>-repose-s<S>-seedS/) and, into --results,
fingerprints.json and fingerprints.md (with heaps also fingerprints_heaps.json and combined.json).
"""
import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import model_error_loop_study as loop  # noqa: E402
from fingerprint_study import REPEATS  # noqa: E402

LIBRARY = os.path.join(loop.ROOT, "analysis", "scoria", "effects_library.json")
#: Effects the study leaves out by default: the baseline has rolling resistance already (its
#: strength is a model choice, not a missing effect), and a clump specimen takes 2-3 x longer.
DEFAULT_EFFECTS = ("cohesion", "twisting_resistance", "wall_friction")


def mid_strengths(library, effects, overrides):
    """{effect: (parameter, value)}: the diagnosis parameter at the middle of its range, or the
    override. Refuses (SystemExit, one line) an unknown effect or an override outside the range.

    >>> lib = {"cohesion": {"params": {"strength": {"range": [0.0, 20000.0]}},
    ...                     "diagnosis": {"strength": "strength"}}}
    >>> mid_strengths(lib, ["cohesion"], {})
    {'cohesion': ('strength', 10000.0)}
    >>> mid_strengths(lib, ["cohesion"], {"cohesion": 5000.0})
    {'cohesion': ('strength', 5000.0)}
    """
    out = {}
    for e in effects:
        if e not in library:
            raise SystemExit(f"--effects: '{e}' is not a library effect ({', '.join(sorted(library))})")
        param = library[e]["diagnosis"]["strength"]
        lo, hi = library[e]["params"][param]["range"]
        v = overrides.get(e, (lo + hi) / 2.0)
        if not lo <= v <= hi:
            raise SystemExit(f"--strength {e}={v:g}: outside the documented range [{lo:g}, {hi:g}] of {e}.{param}")
        out[e] = (param, float(v))
    return out


def parse_strengths(items):
    """``EFFECT=VALUE`` texts as {effect: float}; SystemExit (one line) on a malformed one."""
    out = {}
    for t in items:
        k, sep, v = t.partition("=")
        try:
            out[k] = float(v)
        except ValueError:
            raise SystemExit(f"--strength {t!r}: give EFFECT=NUMBER, e.g. wall_friction=0.35") from None
        if not sep or not k:
            raise SystemExit(f"--strength {t!r}: give EFFECT=NUMBER, e.g. wall_friction=0.35")
    return out


def fingerprint(base, plan, json_path):
    """The fingerprint study's table (Markdown) of the runs ``plan`` against ``base``; its rows go
    to ``json_path``."""
    res = subprocess.run([sys.executable, os.path.join(HERE, "fingerprint_study.py"), "--baseline", *base,
                          "--runs", *plan, "--json", json_path], capture_output=True, text=True)
    if res.returncode:
        raise SystemExit(f"fingerprint_study failed:\n{res.stderr[-2000:]}")
    return res.stdout


def combined(tables):
    """Per (candidate, level): the sum of the tests' chi2 and dof, its p and whether p < 0.01; the
    test a joint diagnosis of both would make (independence of the tests: separate simulations).

    >>> spec = {"rows": [{"candidate": "c", "level": 1.0, "chi2": 3.0, "d_over_sd": {"n": 0, "N": 0}}]}
    >>> heap = {"rows": [{"candidate": "c", "level": 1.0, "chi2": 9.0, "d_over_sd": {"a": 0}}]}
    >>> r = combined({"specimen": spec, "repose": heap})[0]
    >>> r["chi2"], r["dof"], r["detectable"], round(r["p"], 4)
    (12.0, 3, True, 0.0074)
    """
    from scipy import stats
    rows = {}
    for test, t in tables.items():
        for r in t["rows"]:
            k = (r["candidate"], r["level"])
            row = rows.setdefault(k, {"candidate": k[0], "level": k[1], "chi2": 0.0, "dof": 0, "tests": {}})
            dof = len([o for o in r["d_over_sd"] if o not in REPEATS]) or len(r["d_over_sd"])
            row["chi2"] += r["chi2"]
            row["dof"] += dof
            row["tests"][test] = {"chi2": r["chi2"], "dof": dof}
    for row in rows.values():
        row["p"] = float(stats.chi2.sf(row["chi2"], row["dof"]))
        row["detectable"] = row["p"] < 0.01
    return list(rows.values())


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="smoke")
    ap.add_argument("--seeds", type=int, default=12, help="seeds 1..N per group (baseline and each effect)")
    ap.add_argument("--effects", nargs="+", default=list(DEFAULT_EFFECTS))
    ap.add_argument("--strength", action="append", default=[], metavar="EFFECT=VALUE")
    ap.add_argument("--heaps-at", type=float, default=None, metavar="S",
                    help="also a heap per seed at density scaling S (repose profile of the same name)")
    ap.add_argument("--specimen-set", action="append", default=[], metavar="KEY=VALUE",
                    help="a params override of every specimen (not the heaps); needs its own --out")
    ap.add_argument("--out", default=None, help="work folder (default runs/studies/loop_profile_<profile>)")
    ap.add_argument("--results", default=None, help="fingerprints written here (default results/loop_profile_<profile>/seeds<N>)")
    ap.add_argument("-j", "--jobs", type=int, default=1, help="simulations at once (one core each)")
    a = ap.parse_args(argv)
    if not 2 <= a.seeds <= 200:
        ap.error(f"--seeds {a.seeds}: between 2 and 200")
    if a.specimen_set and not (a.out and a.results):
        ap.error("--specimen-set: give the study its own --out and --results (the runs differ from the default study's)")
    if any("=" not in t or t.startswith("=") for t in a.specimen_set):
        ap.error(f"--specimen-set {[t for t in a.specimen_set if '=' not in t or t.startswith('=')][0]!r}: give KEY=VALUE")
    if a.heaps_at is not None and not a.heaps_at >= 1:
        ap.error(f"--heaps-at {a.heaps_at:g}: a density scaling is >= 1 (1 = unscaled)")
    with open(LIBRARY) as fh:
        strengths = mid_strengths(json.load(fh), a.effects, parse_strengths(a.strength))
    out = os.path.abspath(a.out or os.path.join(loop.ROOT, "runs", "studies", f"loop_profile_{a.profile}"))
    results = os.path.abspath(a.results or os.path.join(loop.ROOT, "results", f"loop_profile_{a.profile}",
                                                        f"seeds{a.seeds}"))
    loop.JOBS = a.jobs
    seeds = range(1, a.seeds + 1)
    t0 = time.time()
    runs = os.path.join(out, "runs")
    groups = [("baseline", [])] + [(f"{e}-{v:g}", ["--effect", e, "--set", f"{e}.{param}={v:g}"])
                                   for e, (param, v) in strengths.items()]
    tests = [("specimen", "", loop.set_args(a.specimen_set))]
    if a.heaps_at is not None:
        tests.append(("repose", f"-repose-s{a.heaps_at:g}", ["--set", f"numerics.density_scaling={a.heaps_at:g}"]))
    tables, text, n_sims = {}, "", 0
    for test, tag, extra in tests:
        made = {name: loop.pool([(os.path.join(runs, f"{name}{tag}-seed{s}"), ["--seed", str(s)] + args + extra)
                                 for s in seeds], a.profile, progress=True, command=test)
                for name, args in groups}
        base, plan = made.pop("baseline"), [r for g in made.values() for r in g]
        n_sims += len(base) + len(plan)
        os.makedirs(results, exist_ok=True)
        # the default candidates (the library effects the baseline lacks) group the runs by effect;
        # each group's strength is read from its runs
        js = os.path.join(results, "fingerprints.json" if test == "specimen" else "fingerprints_heaps.json")
        text += (f"\n## {test}{f' (heaps at density scaling x {a.heaps_at:g})' if tag else ''}\n\n"
                 + fingerprint(base, plan, js))
        with open(js) as fh:
            tables[test] = json.load(fh)
    if len(tables) > 1:
        rows = combined(tables)
        with open(os.path.join(results, "combined.json"), "w") as fh:
            json.dump(rows, fh, indent=2)
        text += ("\n## Both tests (chi2 of the specimen and heap tables added)\n\n"
                 "| candidate | level | chi2 specimen (dof) | chi2 heap (dof) | chi2 (dof) | p | detectable (p < 0.01) |\n"
                 "|---|---|---|---|---|---|---|\n"
                 + "".join(f"| {r['candidate']} | {r['level']:g} | "
                           + " | ".join(f"{r['tests'][t]['chi2']:.1f} ({r['tests'][t]['dof']})" if t in r["tests"]
                                        else "-" for t in ("specimen", "repose"))
                           + f" | {r['chi2']:.1f} ({r['dof']}) | {r['p']:.2g} | {'yes' if r['detectable'] else 'no'} |\n"
                           for r in rows))
    head = (f"profile {a.profile}, seeds 1-{a.seeds} per group, effects at {strengths}; "
            f"{n_sims} simulations (finished ones reused), {time.time() - t0:.0f} s wall this call "
            f"(-j {a.jobs}); command: {' '.join(sys.argv)}\n")
    with open(os.path.join(results, "fingerprints.md"), "w") as fh:
        fh.write(head + text)
    print(head + text)

if __name__ == "__main__":
    main()
