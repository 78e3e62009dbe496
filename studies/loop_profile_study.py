#!/usr/bin/env python3
"""Study: which library effects at mid-range strength a profile detects with N seeds (issue 15 item 4).

The loop can only name an effect that moves the observables beyond their seed scatter. This study
runs the baseline (the paper's model, params/base.yaml) and each library effect the baseline lacks
at the middle of its documented range (``analysis/scoria/effects_library.json``: the effect's
diagnosis strength parameter, midpoint of its range; ``--strength EFFECT=VALUE`` overrides) at
seeds 1..N of one profile, then the fingerprint study (``studies/fingerprint_study.py``): per
effect the shift of every scalar observable over the pooled seed sd, the combined test's p (an
effect is detectable when p < 0.01) and the seeds per group its best observable would need.

Run (one simulation per core by default: -j 1 beside another job; finished runs reused, so a
killed study resumes):
    /usr/bin/python3 studies/loop_profile_study.py --profile smoke --seeds 12 \
        [--effects cohesion twisting_resistance wall_friction] [--strength wall_friction=0.35] \
        [--out runs/studies/loop_profile_smoke] [--results results/loop_profile_smoke/seeds12] [-j 2]
Writes OUT/runs/<effect>-seedS/ and, into --results, fingerprints.json and fingerprints.md.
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


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="smoke")
    ap.add_argument("--seeds", type=int, default=12, help="seeds 1..N per group (baseline and each effect)")
    ap.add_argument("--effects", nargs="+", default=list(DEFAULT_EFFECTS))
    ap.add_argument("--strength", action="append", default=[], metavar="EFFECT=VALUE")
    ap.add_argument("--out", default=None, help="work folder (default runs/studies/loop_profile_<profile>)")
    ap.add_argument("--results", default=None, help="fingerprints written here (default results/loop_profile_<profile>/seeds<N>)")
    ap.add_argument("-j", "--jobs", type=int, default=1, help="simulations at once (one core each)")
    a = ap.parse_args(argv)
    if not 2 <= a.seeds <= 200:
        ap.error(f"--seeds {a.seeds}: between 2 and 200")
    with open(LIBRARY) as fh:
        strengths = mid_strengths(json.load(fh), a.effects, parse_strengths(a.strength))
    out = os.path.abspath(a.out or os.path.join(loop.ROOT, "runs", "studies", f"loop_profile_{a.profile}"))
    results = os.path.abspath(a.results or os.path.join(loop.ROOT, "results", f"loop_profile_{a.profile}",
                                                        f"seeds{a.seeds}"))
    loop.JOBS = a.jobs
    seeds = range(1, a.seeds + 1)
    t0 = time.time()
    runs = os.path.join(out, "runs")
    base = loop.pool([(os.path.join(runs, f"baseline-seed{s}"), ["--seed", str(s)]) for s in seeds],
                     a.profile, progress=True)
    plan = []
    for e, (param, v) in strengths.items():
        plan += loop.pool([(os.path.join(runs, f"{e}-{v:g}-seed{s}"),
                            ["--seed", str(s), "--effect", e, "--set", f"{e}.{param}={v:g}"]) for s in seeds],
                          a.profile, progress=True)
    os.makedirs(results, exist_ok=True)
    # the default candidates (the library effects the baseline lacks) group the runs by effect;
    # each group's strength is read from its runs
    res = subprocess.run([sys.executable, os.path.join(HERE, "fingerprint_study.py"), "--baseline", *base,
                          "--runs", *plan, "--json", os.path.join(results, "fingerprints.json")],
                         capture_output=True, text=True)
    if res.returncode:
        raise SystemExit(f"fingerprint_study failed:\n{res.stderr[-2000:]}")
    head = (f"profile {a.profile}, seeds 1-{a.seeds} per group, effects at {strengths}; "
            f"{len(base) + len(plan)} simulations, {time.time() - t0:.0f} s wall this call "
            f"(-j {a.jobs}); command: {' '.join(sys.argv)}\n\n")
    with open(os.path.join(results, "fingerprints.md"), "w") as fh:
        fh.write(head + res.stdout)
    print(head + res.stdout)


if __name__ == "__main__":
    main()
