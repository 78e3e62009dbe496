#!/usr/bin/env python3
"""Study: does the model-error loop name every effect of its library? (issue 15 item 5)

    /usr/bin/python3 studies/hidden_effect_library_study.py [--profile smoke] [--repose-profile smoke]
        [--cases cohesion twisting_resistance ...] [--out runs/hidden_library_smoke]

The user's situation: the shipped model (the paper's: rolling resistance mu_r 0.6) is the
baseline, and the data come from a world that has one more effect. For each case of
:data:`CASES` (every library effect the baseline lacks, at the middle of its documented range,
the baseline's own rolling resistance too weak, and two changes outside the library) the suite's
own scripts make the data at seeds the model never uses (:data:`DATA_SEEDS`, a specimen and a
heap per seed, plus the noise of ``params/measurements/smoke_noise.yaml``); then ``scoria
diagnose`` ranks the default candidates (the library minus the baseline's effects, plus the
baseline's mu_r) on every observable of :data:`OBSERVABLES` of both tests at once. On a ``match``
the model is rerun with the fitted strength and compared again. One plan serves all cases: the
baseline and its candidates do not depend on the data. A case the first plan does not resolve
gets up to :data:`ROUNDS` rounds, as a user would run them (:func:`next_level`): a
``beyond_plan`` fit adds the level the diagnosis asks for; after a ``match`` the diagnosis is
told about its rerun (``scoria diagnose --rerun``, ``diagnosis_<case>_rerun.json``) and, if the
rerun fails (``refine``), the rerun's runs join the plan with the level that splits the plan
segment the fit lies in; then the case is diagnosed again (``diagnosis_<case>_round<r>.json``).
A match whose rerun passes but whose 3-level plan cannot test the response's shape
(``shape_level``) gets that level and is diagnosed again the same way.
A borderline ``not_in_library`` (``rerun_advised``) is rerun the same way; if its rerun passes
(``refine`` without a level) the rerun's runs join the plan and the case is diagnosed again.

Target (issue 15): ``match`` with the right effect in every library case, no ``match`` for the
outside cases, the truth inside the stated 95 % interval, chi2/dof < 2 after the rerun. Prints
one table row per case (also OUT/summary.json). Simulations run SCORIA_LOOP_JOBS at a time
(default 2); finished runs are reused (resume). Runs under any Python 3; calls the scoria CLI.
"""
import argparse
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from model_error_loop_study import ROOT, both_tests, candidate_args, pool, scoria, table_jobs  # noqa: E402

NOISE = os.path.join(ROOT, "params", "measurements", "smoke_noise.yaml")
#: What a laboratory (specimen: bulk and lower-half porosity, N_c of all spheres by CT, rattlers,
#: the floor's share of the weight; heap: angle, height, base diameter, and the vessel's drag on
#: the lifting rod's load cell) gives. The drag is the one observable that saw wall friction at
#: mid-range (-1.53 seed sd with 8 heaps a group, docs/model_error_loop.md "A tall column, and the
#: vessel's drag").
OBSERVABLES = ("porosity,porosity_lower_half,coordination_number_all,rattler_fraction_all,"
               "floor_load_fraction,angle_of_repose_deg,heap_height,heap_base_diameter,"
               "cylinder_drag_fraction")
#: Four data seeds (a specimen and a heap each): with two, the clump heaps' angle sd was 0.15 deg
#: (1 dof) where four reruns at the same sphericity gave 2.1 deg, and that understated sigma
#: failed every rerun near the truth (docs/model_error_loop.md, the clumps row).
MODEL_SEEDS, DATA_SEEDS, PLAN_SEEDS = (1, 2, 3, 4), (11, 12, 13, 14), "1,2"
#: Diagnoses per case at most (the first plan's and up to three refinements).
ROUNDS = 4
#: A rerun at the fitted strength passes below this chi2/dof (the issue's target).
RERUN_PASS = 2.0
#: Default candidates of the shipped baseline plus its own rolling resistance's strength.
#: Wall friction not at its plan level 0: a heap on a frictionless floor never comes to rest.
CANDIDATES = ["clumps", "cohesion", "twisting_resistance", "wall_friction.mu_w=0.35,0.5",
              "rolling_resistance.mu_r=0.3,0.9"]
#: case -> (the --set that makes the data, candidate name that should match or None = outside).
#: Library strengths: the middle of each parameter's documented range (effects_library.json).
CASES = {
    "cohesion": ("cohesion.strength=10000", "cohesion"),
    "twisting_resistance": ("twisting_resistance.eta_twist=0.75", "twisting_resistance"),
    # on the paper's model the twist spring is uncapped (the axis' far end), so 0.75 above only
    # caps it, within seed scatter; the twist-free contact (PFC's) is the change that moves data
    "twisting_removed": ("twisting_resistance.eta_twist=0", "twisting_resistance"),
    "wall_friction": ("wall_friction.mu_w=0.5", "wall_friction"),
    "clumps": ("clumps.sphericity=0.86", "clumps"),
    "rolling_resistance_weaker": ("rolling_resistance.mu_r=0.3", "rolling_resistance"),
    "outside_mu_f_halved": ("material.mu_f=0.35", None),
    "outside_gsd_cut": ("specimen.truncate_below_mm=8", None),
}


def _named(runs, name):
    """Run folders RUNS/NAME-specimen-sS and RUNS/NAME-repose-sS."""
    return lambda test, seed: os.path.join(runs, f"{name}-{test}-s{seed}")


def run_case(case, out, base, plan_runs, profile, repose_profile):
    """Data, diagnosis, rerun and compare of one case, refined for up to ROUNDS rounds: its summary
    row (``rounds``: each round's verdict, fit, rerun chi2/dof and the level it added)."""
    runs = os.path.join(out, "runs")
    meas = run_data_only(case, out, profile, repose_profile)
    added, rounds = [], []
    for r in range(1, ROUNDS + 1):
        tag = case if r == 1 else f"{case}_round{r}"
        dj = os.path.join(out, f"diagnosis_{tag}.json")
        scoria("diagnose", meas, "--baseline", *base, "--runs", *plan_runs, *added, "--out", dj,
               *candidate_args(CANDIDATES))
        with open(dj) as fh:
            diag = json.load(fh)
        row = judge(case, diag)
        # a match, or a borderline not_in_library (its best candidate fits inside the plan at
        # p >= 0.001, scoria.diagnose.P_BORDERLINE): the user reruns the model there
        if (row["verdict"] == "match" or diag.get("rerun_advised")) and row["top"]:
            fit = f"{row['key']}={row['fitted']:.4g}"
            fixed = both_tests(_named(runs, f"fixed-{case}-{fit}"), [fit], MODEL_SEEDS, profile, repose_profile)
            cj = os.path.join(out, f"compare_fixed_{tag}")
            scoria("compare", meas, *fixed[0], *fixed[1], "--out", cj, "--history",
                   os.path.join(out, "history.jsonl"))
            with open(os.path.join(cj, "compare.json")) as fh:
                row = judge(case, diag, json.load(fh)["chi2_per_dof"])
            # the user's next step: the same diagnosis told about its rerun (match -> refine with
            # the level to add when the rerun fails, scoria.diagnose.judge_rerun)
            dj = os.path.join(out, f"diagnosis_{tag}_rerun.json")
            scoria("diagnose", meas, "--baseline", *base, "--runs", *plan_runs, *added, "--out", dj,
                   "--rerun", *fixed[0], *fixed[1], *candidate_args(CANDIDATES))
            with open(dj) as fh:
                diag = json.load(fh)
            # runs at the fitted strength: a plan level for free (once: a refit at the same
            # strength names the same folders, and a run counted twice would weigh double)
            added = list(dict.fromkeys(added + fixed[0] + fixed[1]))
        level = next_level(diag)
        # refine without a level (a borderline fit whose rerun passed): the rerun's runs, joined
        # above, are the level, and the case is diagnosed again with them
        again = level is not None or diag["verdict"] == "refine"
        rounds.append({"round": r, "verdict": row["verdict"], "top": row["top"], "fitted": row["fitted"],
                       "interval_95": row["interval_95"], "rerun_chi2_per_dof": row.get("fixed_chi2_per_dof"),
                       "verdict_after_rerun": diag["verdict"] if "rerun" in diag else None,
                       "added_level": level and f"{level[0]}={level[1]:.6g}"})
        if not again or r == ROUNDS:
            break
        if level is None:
            continue
        name = f"{row['top']}-{level[1]:.6g}"
        more = both_tests(lambda test, s, name=name: os.path.join(runs, "refine", f"{name}-{test}-seed{s}"),
                          [f"{level[0]}={level[1]:.6g}"], [int(s) for s in PLAN_SEEDS.split(",")],
                          profile, repose_profile)
        added = list(dict.fromkeys(added + more[0] + more[1]))
    row["rounds"] = rounds
    return row


def next_level(diag):
    """(key, strength) of the plan level a user adds after this diagnosis, or None (done, or
    nothing a new level can help: match whose rerun passed, nothing_missing, not_in_library,
    cannot_tell_apart): the ``next_level`` of a ``beyond_plan`` (past the plan) or a ``refine``
    (a match whose rerun failed, ``scoria diagnose --rerun``: the level that splits the plan
    segment the fit lies in, scoria.diagnose.refine_level).

    >>> next_level({"verdict": "refine", "next_level": 9975.0, "candidates": [{"key": "cohesion.strength"}]})
    ('cohesion.strength', 9975.0)
    >>> next_level({"verdict": "match", "candidates": [{"key": "cohesion.strength"}]}) is None
    True
    >>> next_level({"verdict": "match", "shape_level": 9988.0, "rerun": {"fails": False},
    ...             "candidates": [{"key": "cohesion.strength"}]})
    ('cohesion.strength', 9988.0)

    A match whose rerun passed but whose 3-level plan left the response's shape untested
    (``shape_level``, scoria.diagnose) gets that level too: its interval allows a step anywhere
    between two levels, and a fourth level lets the level means test the quadratic.
    """
    top = diag["candidates"][0] if diag.get("candidates") else {}
    if diag["verdict"] in ("beyond_plan", "refine") and diag.get("next_level") is not None:
        return top["key"], float(diag["next_level"])
    if (diag["verdict"] == "match" and diag.get("shape_level") is not None
            and "rerun" in diag and not diag["rerun"]["fails"]):
        return top["key"], float(diag["shape_level"])
    return None


def judge(case, diag, fixed_chi2_per_dof=None):
    """The summary row of one case from its diagnosis (and the rerun's chi2/dof, once made).

    ``ok`` is the issue's target: for a library case the right effect named (``match``), the
    true strength inside the stated 95 % interval and, after the rerun, chi2/dof < 2; for an
    outside case, no ``match`` at all.

    >>> d = {"verdict": "match", "baseline": {"chi2_per_dof": 9.0}, "candidates": [{"candidate":
    ...      "cohesion", "key": "cohesion.strength", "strength": 9e3, "interval_95": [6e3, 14e3]}]}
    >>> r = judge("cohesion", d); r["right_effect_named"], r["truth_inside_95"], r["ok"]
    (True, True, False)
    >>> judge("cohesion", d, 1.1)["ok"], judge("cohesion", d, 2.5)["ok"], judge("outside_mu_f_halved", d)["ok"]
    (True, False, False)
    """
    hidden, truth = CASES[case]
    top = diag["candidates"][0] if diag["candidates"] else {}
    true_value = float(hidden.split("=", 1)[1])
    interval = top.get("interval_95")
    named = diag["verdict"] == "match" and top.get("candidate") == truth
    row = {"case": case, "hidden": hidden, "truth": truth, "verdict": diag["verdict"],
           "baseline_chi2_per_dof": diag["baseline"]["chi2_per_dof"],
           "top": top.get("candidate"), "key": top.get("key"), "fitted": top.get("strength"),
           "interval_95": interval, "carried_by": top.get("carried_by"),
           "right_effect_named": bool(named),
           "truth_inside_95": bool(named and interval and interval[0] <= true_value <= interval[1])}
    if truth is None:
        row["ok"] = diag["verdict"] != "match"
    else:
        row["ok"] = row["truth_inside_95"] and fixed_chi2_per_dof is not None and fixed_chi2_per_dof < 2
    if fixed_chi2_per_dof is not None:
        row["fixed_chi2_per_dof"] = fixed_chi2_per_dof
    return row


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="smoke", help="the specimens' profile")
    ap.add_argument("--repose-profile", default="smoke", help="the heaps' profile")
    ap.add_argument("--cases", nargs="+", default=list(CASES), choices=list(CASES))
    ap.add_argument("--out", default=None, help="work folder (default runs/hidden_library_<profile>)")
    a = ap.parse_args(argv)
    out = os.path.abspath(a.out or os.path.join(ROOT, "runs", f"hidden_library_{a.profile}"))
    runs = os.path.join(out, "runs")
    os.makedirs(runs, exist_ok=True)
    base = both_tests(_named(runs, "baseline"), [], MODEL_SEEDS, a.profile, a.repose_profile)
    # the plan needs a measurements file naming every observable and test: the first case's data
    first = run_data_only(a.cases[0], out, a.profile, a.repose_profile)
    scoria("diagnose", first, "--baseline", *base[0], *base[1], "--plan", os.path.join(out, "plan"),
           "--plan-name", "hidden_library", "--seeds", PLAN_SEEDS, *candidate_args(CANDIDATES))
    plan_runs = []
    for test, prof, cmd in (("specimen", a.profile, "specimen"), ("repose", a.repose_profile, "repose")):
        table = os.path.join(out, "plan", f"hidden_library_{test}.table")
        # one folder per test: the two tables name their rows alike
        plan_runs += pool(table_jobs(table, os.path.join(runs, test)), prof, progress=True, command=cmd)
    rows = [run_case(c, out, base[0] + base[1], plan_runs, a.profile, a.repose_profile) for c in a.cases]
    summary = {"profile": a.profile, "repose_profile": a.repose_profile, "observables": OBSERVABLES,
               "candidates": CANDIDATES, "model_seeds": MODEL_SEEDS, "data_seeds": DATA_SEEDS,
               "plan_seeds": PLAN_SEEDS, "rows": rows, "all_ok": all(r["ok"] for r in rows)}
    with open(os.path.join(out, "summary.json.tmp"), "w") as fh:
        json.dump(summary, fh, indent=2)
    os.replace(os.path.join(out, "summary.json.tmp"), os.path.join(out, "summary.json"))
    print("| case | hidden | baseline chi2/dof | verdict | top (fitted, 95 %) | carried by | rerun chi2/dof | "
          "rounds (levels added) | ok |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        fit = "" if r["fitted"] is None else f"{r['fitted']:.3g} {r['interval_95']}"
        added = ", ".join(x["added_level"] for x in r["rounds"] if x["added_level"]) or "-"
        print(f"| {r['case']} | {r['hidden']} | {r['baseline_chi2_per_dof']:.2f} | {r['verdict']} | "
              f"{r['top']} {fit} | {r['carried_by']} | {r.get('fixed_chi2_per_dof', '-')} | "
              f"{len(r['rounds'])} ({added}) | {'yes' if r['ok'] else 'NO'} |")
    return 0


def run_data_only(case, out, profile, repose_profile):
    """The measurements file of one case (its data runs made): what --plan reads its tests from."""
    hidden, _ = CASES[case]
    data = both_tests(_named(os.path.join(out, "runs"), f"data-{case}"), [hidden], DATA_SEEDS, profile, repose_profile)
    meas = os.path.join(out, f"meas_{case}.yaml")
    scoria("measurements", "from-runs", *data[0], *data[1], "--out", meas, "--observables", OBSERVABLES,
           "--noise-from", NOISE, "--seed", "5")
    return meas


if __name__ == "__main__":
    sys.exit(main())
