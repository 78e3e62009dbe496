#!/usr/bin/env python3
"""Study: the paper's own numbers through the model-error loop (issue 18).

Baseline: the paper's model as the paper states it (params/base.yaml: gravity deposition of a loose
cloud, mu_f 0.7, mu_r 0.6, kn = ks = 1e7 N/m), sample 1, seeds 1-4, on one profile (default smoke).
Measurements: params/measurements/paper.yaml with ``--only porosity,coordination_number`` (the
paper's Table 2 and section 4.3 DEM values; a truncated profile misses the sieve curves by
construction; the angle of repose needs the repose test: ``--joint`` adds it, see :func:`joint`).
Candidates (:data:`CANDIDATES`, the loop's ``--candidate`` syntax): the
preparation (fill friction with the fill method as context; the fill method at the default fill
friction 0.01 as a choice), the rolling-radius convention, a weaker rolling resistance, the
deposit's damping, the GSD truncation, and the library effects cohesion, twisting resistance and
wall friction (clumps left out: their smoke runs take 2-3 x longer and they change the grain
shape, not a model choice the paper could have made silently).

The coordination-number definition is not a simulation: the paper's N_c is compared as each of the
suite's definitions (cmc sphere-sphere, without rattlers, with walls, all spheres) through a variant
of the measurements file per definition (OUT/meas_<definition>.yaml).

Then the loop's fix: the best candidate of the first N_c reading whose diagnosis is a confident
match, at its fitted strength (seeds 1-4), compared again; the history records both comparisons. Results for the reader (diagnoses, compares, history, figures,
the plan table, summary.json) are copied to --results.

Run (one simulation at a time by default: SCORIA_LOOP_JOBS=1; resumable, finished runs reused):
    /usr/bin/python3 studies/paper_gap_study.py [--profile smoke] [--out runs/paper_gap_smoke]
        [--results results/paper_gap/smoke]
    /usr/bin/python3 studies/paper_gap_study.py --joint [--repose-profile smoke]   # both tests, 2 rounds
        # + the pair round: round 1's best pair of changes (scoria.pairs) rerun with both at once
    /usr/bin/python3 studies/paper_gap_study.py --joint --heaps-at 300   # the compared models, heaps at x 300
        [--next-round]                    # then round 3 on the pair model, heaps at x 300 (ROUND3)
    /usr/bin/python3 studies/paper_gap_study.py --reading [--samples sample1 sample2]
        # the contact tolerance beside the fill, pairs; compares read at the fitted tolerance
        # -> results/paper_gap/<profile>_reading (both samples: <profile>_reading_both)
    /usr/bin/python3 studies/paper_gap_study.py --transfer --profile quick --repose-profile quick \
        [--transfer-tests repose] [--transfer-seeds 1 2]   # the smoke fit and the paper's model, larger
The joint plan's heaps use the repose profile's own density scaling (smoke: x 3000, which reads the
angle 5-6 deg low, docs/repose.md "Density scaling"); --heaps-at rebuilds the compared models'
heaps in their own folders (runs_joint/heaps_s<S>/), so no x 3000 run is reused for them.
This driver runs under any Python 3 and never imports the analysis package (it calls the CLI).
"""
import argparse
import json
import os
import shutil
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
os.environ.setdefault("SCORIA_LOOP_JOBS", "1")

from model_error_loop_study import ROOT, both_tests, candidate_args, pool, scoria, set_args, sets_of, table_jobs  # noqa: E402

PAPER = os.path.join(ROOT, "params", "measurements", "paper.yaml")
ONLY = "porosity,coordination_number"
SEEDS = (1, 2, 3, 4)
FILL = "@preparation.method=fill_then_switch"
#: What the plan runs (each candidate at each level and seed).
CANDIDATES = [
    "preparation.fill_mu_f=0.01,0.1,0.3,0.5" + FILL,   # the fill friction (fill mu_r 0)
    "rolling_resistance.radius=pfc_effective",          # PFC's rolling radius (docs/rolling_resistance.md)
    "rolling_resistance.mu_r=0.1,0.3",                  # the paper's mu_r, weaker in our convention?
    "numerics.damping=0.05,0.5",                        # the deposit's local damping (0.2)
    "specimen.truncate_below_mm=4.75,8",                # the GSD reduction (smoke cuts at 6.3 mm)
    "cohesion", "twisting_resistance", "wall_friction",  # the library effects (their plan strengths)
]
#: What collect ranks: the plan's candidates plus the fill method as a choice, whose runs are the
#: fill-friction candidate's at the default 0.01 (one run serves both).
COLLECT = CANDIDATES + ["preparation.method=fill_then_switch"]
#: The suite's coordination-number definitions the paper's N_c may mean (docs/analysis.md).
NC_DEFINITIONS = ("coordination_number", "coordination_number_no_rattlers",
                  "coordination_number_with_walls", "coordination_number_all")


#: The cross-test diagnosis (``--joint``): the specimen's n and N_c and the heap's angle of repose
#: (the paper's 31 deg, sample 1) in one chi^2, each candidate run in both tests. The GSD cut is
#: left out (the smoke specimen and heap cut at different sizes, so "the baseline's cut" is two
#: values), cohesion too (it raises n and the angle: both the wrong way, chi2/dof >= 11 above).
JOINT = [
    "preparation.fill_mu_f=0.1,0.3" + FILL,         # the fill friction (the specimen-only fix: 0.153)
    "rolling_resistance.mu_r=0.1,0.3",              # a weaker rolling resistance
    "rolling_resistance.radius=pfc_effective",      # PFC's rolling radius
    "material.alpha_kr=0.5,8",                      # the rolling stiffness kr = alpha_kr ks R1 R2 (2)
    "numerics.damping=0.05,0.5",                    # the local damping (fill, lift and run-out)
    "twisting_resistance",                          # library effects at their plan strengths;
    # wall friction (floor and vessel of the heap) not at the library's plan level 0: on a
    # frictionless floor a heap never comes to rest (smoke: exit 3 at the time limit, the last
    # grains sliding on the floor with one contact), so at 0.35 and 0.5
    "wall_friction.mu_w=0.35,0.5",
]
#: ``--reading``: the contact definition (scoria.readings: the baseline's packings recounted within
#: a relative gap T, no simulations) beside the fill friction, the change that fixed the smoke
#: porosity; one plan, the pair of the two fitted from the one-at-a-time runs.
READING = ["preparation.fill_mu_f=0.01,0.1,0.3,0.5" + FILL, "reading.contact_tolerance=0.0025,0.005,0.01,0.02"]
#: Judged on the specimen only: relax_in_box prepares a closed box, which the heap's column is not.
SPECIMEN_ONLY = ["preparation.method=relax_in_box"]
JOINT_ONLY = ONLY + ",angle_of_repose_deg"
JOINT_PLAN_SEEDS = "1,2"
#: Round 2 of the joint loop: the model with round 1's fix is the baseline; what could lower the
#: heap's angle without undoing the specimen's fit (measured in round 1's plan: the local
#: damping moves the smoke heap's angle by -12 / +21 deg at 0.05 / 0.5, mu_r and PFC's radius less).
ROUND2 = ["numerics.damping=0.05,0.1", "rolling_resistance.mu_r=0.3,0.45", "rolling_resistance.radius=pfc_effective"]
#: Round 3 (``--heaps-at S --next-round``): the pair model (fill 0.28, mu_r 0; its heaps at S give
#: the measured angle) is the baseline, and what is left is the specimen's N_c (3.35 against 3.83).
#: What could raise it: a lower fill friction (the specimen alone wanted ~0.15-0.18), a little
#: rolling resistance back (the angle's other lever), the damping (the fill's and the heap's).
ROUND3 = ["preparation.fill_mu_f=0.15,0.22", "rolling_resistance.mu_r=0.1,0.2", "numerics.damping=0.1,0.3"]


def measurement_variants(out):
    """paper.yaml with its coordination numbers read as each definition: {definition: path}."""
    with open(PAPER) as fh:
        doc = yaml.safe_load(fh)
    paths = {}
    for name in NC_DEFINITIONS:
        var = dict(doc, description=f"{doc.get('description', '')} Variant: the paper's N_c read as "
                                    f"the suite's {name} (studies/paper_gap_study.py).")
        var["observables"] = []
        for o in doc["observables"]:
            if o["name"] == "coordination_number":
                o = dict(o, name=name, source=f"{o['source']} Read here as {name}.")
            var["observables"].append(o)
        paths[name] = os.path.join(out, f"meas_{name}.yaml")
        with open(paths[name] + ".tmp", "w") as fh:
            yaml.safe_dump(var, fh, sort_keys=False)
        os.replace(paths[name] + ".tmp", paths[name])
    return paths


def _fix_sets(top):
    sets = [f"{k}={v}" for k, v in top["context"].items()]
    sets.append(f"{top['key']}={top['level'] if top['kind'] == 'categorical' else format(top['strength'], '.3g')}")
    return sets


def _summary_of(diag):
    return {n: {"verdict": d["verdict"], "message": d["message"],
                "baseline_chi2_per_dof": d["baseline"]["chi2_per_dof"],
                "ranking": [(c["candidate"], round(c["chi2_per_dof"], 3), c["p_value"],
                             c.get("level") or round(c["strength"], 4), c.get("carried_by"))
                            for c in d["candidates"]]}
            for n, d in diag.items()}


def _publish(out, results, files, compares, text, log_name):
    """Copy ``files`` (paths under ``out``) flat into ``results``, each compare folder's JSON and
    residual figure, and the CLI outputs ``text`` into ``results/log_name``; print the outputs."""
    os.makedirs(results, exist_ok=True)
    for f in files:
        shutil.copyfile(os.path.join(out, f), os.path.join(results, os.path.basename(f)))
    for c in compares:
        os.makedirs(os.path.join(results, c), exist_ok=True)
        for f in ("compare.json", "residuals.png"):
            src = os.path.join(out, c, f)
            if os.path.exists(src):
                shutil.copyfile(src, os.path.join(results, c, f))
    with open(os.path.join(results, log_name), "w") as fh:
        for k, v in text.items():
            fh.write(f"## {k}\n{v}\n")
    print("\n".join(f"## {k}\n{v}" for k, v in text.items()))
    print(f"results in {results}")


def _fixed_folder(folder, sets):
    """Run folder of the model with ``sets`` per (test, seed): FOLDER/fixed[-repose]-TAG-seedS."""
    tag = "+".join(sets)
    return lambda test, s: os.path.join(folder, f"fixed-{'repose-' if test == 'repose' else ''}{tag}-seed{s}")


def _rerun_both(a, folder, sets):
    """The model with ``sets`` at every seed, both tests (:func:`_fixed_folder`)."""
    return both_tests(_fixed_folder(folder, sets), sets, SEEDS, a.profile, a.repose_profile)


def _on_model(jobs, sets):
    """Plan jobs on a model with ``sets``: each job's own ``--set`` keys win (a candidate may
    change a key of the model, e.g. the fill friction), the model's others are appended."""
    out = []
    for folder, args in jobs:
        own = {x.split("=", 1)[0] for x in sets_of(args)}
        out.append((folder, list(args) + set_args([x for x in sets if x.split("=", 1)[0] not in own])))
    return out


def _merged(sets, more):
    """``sets`` with ``more`` (KEY=VALUE lists) applied: a key of ``more`` replaces the same key."""
    keys = {x.split("=", 1)[0] for x in more}
    return [x for x in sets if x.split("=", 1)[0] not in keys] + list(more)


def _at_scaling(sets, scaling):
    """``sets`` plus the heaps' density scaling ``scaling`` (the specimens take no such override:
    they are unloaded to the real density anyway)."""
    return list(sets) + [f"numerics.density_scaling={scaling:g}"]


def _heaps_at_scaling(a, runs, name, sets, scaling):
    """The heaps of the model ``sets`` at seeds SEEDS, rebuilt at density scaling ``scaling`` in
    RUNS/heaps_s<S>/NAME-seedS (their own folders: no heap of another scaling is reused)."""
    return pool([(os.path.join(runs, f"heaps_s{scaling:g}", f"{name}-seed{s}"),
                  ["--seed", str(s)] + set_args(_at_scaling(sets, scaling))) for s in SEEDS],
                a.repose_profile, progress=True, command="repose")


def next_round(a, out, runs, meas, only, model, spec, heaps, scaling, hist, text):
    """Round 3 on the pair model (sets ``model``; its specimens ``spec``, heaps ``heaps`` at
    ``scaling``): plan :data:`ROUND3` (specimens as they are, heaps at ``scaling``), diagnose,
    rerun the best candidate at every seed and compare it into ``hist``. Returns what the summary
    records and the names of the files and compare folders to publish."""
    tag_s = f"s{scaling:g}"
    r3, plan = os.path.join(runs, f"round3_{tag_s}"), os.path.join(out, f"plan_joint3_{tag_s}")
    scoria("diagnose", meas, "--only", only, "--baseline", *spec, *heaps, "--plan", plan,
           "--plan-name", "paper_gap_joint3", "--seeds", JOINT_PLAN_SEEDS, *candidate_args(ROUND3))
    spec3 = pool(_on_model(table_jobs(os.path.join(plan, "paper_gap_joint3_specimen.table"),
                                      os.path.join(r3, "specimen")), model), a.profile, progress=True)
    rep3 = pool(_on_model(table_jobs(os.path.join(plan, "paper_gap_joint3_repose.table"),
                                     os.path.join(r3, "repose")), _at_scaling(model, scaling)),
                a.repose_profile, progress=True, command="repose")
    dj = f"diagnosis_joint3_{tag_s}.json"
    text[f"diagnose_joint3_{tag_s}"] = scoria("diagnose", meas, "--only", only, "--baseline", *spec, *heaps,
                                              "--runs", *spec3, *rep3, "--out", os.path.join(out, dj),
                                              *candidate_args(ROUND3))
    with open(os.path.join(out, dj)) as fh:
        diag = json.load(fh)
    # the loop's rule as in rounds 1 and 2: the best candidate is applied (a match or not, marked so)
    sets3 = _merged(model, _fix_sets(diag["candidates"][0]))
    fixed = _fixed_folder(r3, sets3)
    spec_f = pool([(fixed("specimen", s), ["--seed", str(s)] + set_args(sets3)) for s in SEEDS], a.profile,
                  progress=True)
    heaps_f = _heaps_at_scaling(a, runs, "fixed3", sets3, scaling)
    c = f"compare_joint_fixed3_{tag_s}"
    text[c] = scoria("compare", meas, "--only", only, *spec_f, *heaps_f, "--out", os.path.join(out, c),
                     "--history", hist)
    record = {"round3_candidates": ROUND3, "baseline": model, "fix3": sets3, "fix3_verdict": diag["verdict"],
              "pair_verdict": diag.get("pair_verdict"), "ranking": _summary_of({"joint3": diag})["joint3"]["ranking"],
              "n_simulations": {"specimens": len(spec3) + len(spec_f), "heaps": len(rep3) + len(heaps_f)}}
    files = [dj, os.path.join(os.path.basename(plan), "paper_gap_joint3_specimen.table"),
             os.path.join(os.path.basename(plan), "paper_gap_joint3_repose.table")]
    return record, files, [c]


def heaps_at(a, out, results, base, scaling):
    """The joint loop's compared models (baseline, round 1's and round 2's fixes, the pair) once
    more, their heaps rebuilt at density scaling ``scaling`` (the specimens reused: they are
    unloaded to the real density anyway), each compared again (history_joint_s<S>.jsonl). Needs a
    finished ``--joint`` (its summary_joint.json names the fixes)."""
    with open(os.path.join(out, "summary_joint.json")) as fh:
        summary = json.load(fh)
    runs = os.path.join(out, "runs_joint")
    models = [("baseline", [], None), ("fixed", summary["fix"], runs),
              ("fixed2", summary["fix2"], os.path.join(runs, "round2"))]
    if summary.get("pair"):
        models.append(("pair", summary["pair"], os.path.join(runs, "pair")))
    meas = measurement_variants(out)[summary["fix_from"]]
    only = f"porosity,{summary['fix_from']},angle_of_repose_deg"
    tag_s = f"s{scaling:g}"
    hist = os.path.join(out, f"history_joint_{tag_s}.jsonl")
    if os.path.exists(hist):
        os.remove(hist)                       # rebuilt from the compares below
    text, compares = {}, []
    for name, sets, folder in models:
        spec = base if folder is None else [_fixed_folder(folder, sets)("specimen", s) for s in SEEDS]
        heaps = _heaps_at_scaling(a, runs, name, sets, scaling)
        c = f"compare_joint_{name}_{tag_s}"
        text[c] = scoria("compare", meas, "--only", only, *spec, *heaps, "--out", os.path.join(out, c),
                         "--history", hist)
        compares.append(c)
    files = [f"history_joint_{tag_s}.jsonl", f"history_joint_{tag_s}.png"]
    if a.next_round:                          # main() checked that the last model is the pair
        record, more, more_c = next_round(a, out, runs, meas, only, sets, spec, heaps, scaling, hist, text)
        compares += more_c
        files += more + [f"summary_joint3_{tag_s}.json"]
        with open(os.path.join(out, f"summary_joint3_{tag_s}.json"), "w") as fh:
            json.dump(dict(record, profile=a.profile, repose_profile=a.repose_profile, heaps_at=scaling,
                           seeds=list(SEEDS), plan_seeds=JOINT_PLAN_SEEDS, fix_from=summary["fix_from"]),
                      fh, indent=2)
    text[f"history_joint_{tag_s}"] = scoria("history", hist, "--figure",
                                            os.path.join(out, f"history_joint_{tag_s}.png"))
    _publish(out, results, files, compares, text, f"loop_output_joint_{tag_s}.txt")


def transfer(a, out, results):
    """Does a fit made on one profile hold on another? The paper's model and the model the joint
    loop fitted (``--transfer-from``: a committed summary_joint3_*.json, its ``fix3``) at seeds
    ``--transfer-seeds``, in the tests ``--transfer-tests`` (specimens on ``--profile``, heaps on
    ``--repose-profile`` at its own density scaling), each compared with the paper on the
    observables those tests give (the N_c reading the fit came from) into
    history_transfer.jsonl."""
    with open(a.transfer_from) as fh:
        fit = json.load(fh)
    meas = measurement_variants(out)[fit["fix_from"]]
    only = ",".join((["porosity", fit["fix_from"]] if "specimen" in a.transfer_tests else [])
                    + (["angle_of_repose_deg"] if "repose" in a.transfer_tests else []))
    hist = os.path.join(out, "history_transfer.jsonl")
    if os.path.exists(hist):
        os.remove(hist)                       # rebuilt from the compares below
    text, compares = {}, []
    for name, sets in (("paper_model", []), ("fit3", fit["fix3"])):
        folder = lambda test, s, name=name: os.path.join(out, "runs_transfer", f"{name}-{test}-seed{s}")  # noqa: E731
        runs = []
        if "specimen" in a.transfer_tests:
            runs += pool([(folder("specimen", s), ["--seed", str(s)] + set_args(sets)) for s in a.transfer_seeds],
                         a.profile, progress=True)
        if "repose" in a.transfer_tests:
            runs += pool([(folder("repose", s), ["--seed", str(s)] + set_args(sets)) for s in a.transfer_seeds],
                         a.repose_profile, progress=True, command="repose")
        c = f"compare_transfer_{name}"
        text[c] = scoria("compare", meas, "--only", only, *runs, "--out", os.path.join(out, c), "--history", hist)
        compares.append(c)
    text["history_transfer"] = scoria("history", hist, "--figure", os.path.join(out, "history_transfer.png"))
    with open(os.path.join(out, "summary_transfer.json"), "w") as fh:
        json.dump({"fit_from": os.path.relpath(a.transfer_from, ROOT), "fit": fit["fix3"], "profile": a.profile,
                   "repose_profile": a.repose_profile, "tests": a.transfer_tests, "seeds": a.transfer_seeds,
                   "only": only}, fh, indent=2)
    _publish(out, results, ["history_transfer.jsonl", "history_transfer.png", "summary_transfer.json"],
             compares, text, "loop_output_transfer.txt")


def joint(a, out, results, base):
    """The cross-test diagnosis: specimens on ``a.profile``, heaps on ``a.repose_profile``."""
    runs = os.path.join(out, "runs_joint")
    os.makedirs(runs, exist_ok=True)
    heaps = pool([(os.path.join(runs, f"baseline-repose-sample1-seed{s}"), ["--seed", str(s)]) for s in SEEDS],
                 a.repose_profile, progress=True, command="repose")
    text, diag = {}, {}
    scoria("diagnose", PAPER, "--only", JOINT_ONLY, "--baseline", *base, *heaps, "--plan",
           os.path.join(out, "plan_joint"), "--plan-name", "paper_gap_joint", "--seeds", JOINT_PLAN_SEEDS,
           *candidate_args(JOINT))
    scoria("diagnose", PAPER, "--only", ONLY, "--baseline", *base, "--plan", os.path.join(out, "plan_relax"),
           "--plan-name", "paper_gap_relax", "--seeds", JOINT_PLAN_SEEDS, *candidate_args(SPECIMEN_ONLY))
    # one folder per test: the two tables name their rows alike
    spec = pool(table_jobs(os.path.join(out, "plan_joint", "paper_gap_joint_specimen.table"),
                           os.path.join(runs, "specimen")), a.profile, progress=True)
    rep = pool(table_jobs(os.path.join(out, "plan_joint", "paper_gap_joint_repose.table"),
                          os.path.join(runs, "repose")), a.repose_profile, progress=True, command="repose")
    relax = pool(table_jobs(os.path.join(out, "plan_relax", "paper_gap_relax_specimen.table"),
                            os.path.join(runs, "specimen")), a.profile, progress=True)
    meas = measurement_variants(out)
    for name, path in meas.items():
        dj = os.path.join(out, f"diagnosis_joint_{name}.json")
        text[f"diagnose_joint_{name}"] = scoria(
            "diagnose", path, "--only", f"porosity,{name},angle_of_repose_deg", "--baseline", *base, *heaps,
            "--runs", *spec, *rep, "--out", dj, *candidate_args(JOINT))
        with open(dj) as fh:
            diag[f"joint_{name}"] = json.load(fh)
        dj = os.path.join(out, f"diagnosis_specimen_{name}.json")
        text[f"diagnose_specimen_{name}"] = scoria(
            "diagnose", path, "--only", f"porosity,{name}", "--baseline", *base, "--runs", *spec, *relax,
            "--out", dj, *candidate_args(JOINT + SPECIMEN_ONLY))
        with open(dj) as fh:
            diag[f"specimen_{name}"] = json.load(fh)
    # the loop's rule: a fix on a confident match; the first N_c reading whose joint diagnosis is a
    # match gives it. Without a match anywhere, the best joint candidate of the all-spheres reading
    # is applied anyway, marked so, to show what the rest of the misfit is
    matched = [n for n in NC_DEFINITIONS if diag[f"joint_{n}"]["verdict"] == "match"]
    fix_from = matched[0] if matched else NC_DEFINITIONS[-1]
    sets = _fix_sets(diag[f"joint_{fix_from}"]["candidates"][0])
    setargs = set_args(sets)
    fixed, fixed_heaps = _rerun_both(a, runs, sets)
    hist = os.path.join(out, "history_joint.jsonl")
    if os.path.exists(hist):
        os.remove(hist)
    only = f"porosity,{fix_from},angle_of_repose_deg"
    for name, dirs in (("compare_joint_baseline", base + heaps), ("compare_joint_fixed", fixed + fixed_heaps)):
        text[name] = scoria("compare", meas[fix_from], "--only", only, *dirs, "--out",
                            os.path.join(out, name), "--history", hist)
    # round 2: the fixed model is the baseline; every run carries round 1's fix
    r2 = os.path.join(runs, "round2")
    scoria("diagnose", meas[fix_from], "--only", only, "--baseline", *fixed, *fixed_heaps, "--plan",
           os.path.join(out, "plan_joint2"), "--plan-name", "paper_gap_joint2", "--seeds", JOINT_PLAN_SEEDS,
           *candidate_args(ROUND2))
    spec2 = pool([(o, x + setargs) for o, x in table_jobs(
        os.path.join(out, "plan_joint2", "paper_gap_joint2_specimen.table"), os.path.join(r2, "specimen"))],
        a.profile, progress=True)
    rep2 = pool([(o, x + setargs) for o, x in table_jobs(
        os.path.join(out, "plan_joint2", "paper_gap_joint2_repose.table"), os.path.join(r2, "repose"))],
        a.repose_profile, progress=True, command="repose")
    dj = os.path.join(out, "diagnosis_joint2.json")
    text["diagnose_joint2"] = scoria("diagnose", meas[fix_from], "--only", only, "--baseline", *fixed,
                                     *fixed_heaps, "--runs", *spec2, *rep2, "--out", dj, *candidate_args(ROUND2))
    with open(dj) as fh:
        diag["joint2"] = json.load(fh)
    sets2 = sets + _fix_sets(diag["joint2"]["candidates"][0])
    fixed2, fixed2_heaps = _rerun_both(a, r2, sets2)
    text["compare_joint_fixed2"] = scoria("compare", meas[fix_from], "--only", only, *fixed2, *fixed2_heaps,
                                          "--out", os.path.join(out, "compare_joint_fixed2"), "--history", hist)
    # the pair round: round 1's best pair of changes (scoria.pairs: additive, from one-at-a-time
    # runs) rerun with both at once on the round-1 baseline; its compare judges the additivity
    pair_sets, d1 = None, diag[f"joint_{fix_from}"]
    if d1.get("pair_verdict") in ("pair", "pairs_cannot_tell_apart"):
        top = d1["pairs"][0]
        by_name = {c["candidate"]: c for c in d1["candidates"]}
        pair_sets = [x for n, v in zip(top["candidates"], top["strengths"])
                     for x in _fix_sets({**by_name[n], "strength": v})]
        fixedp, fixedp_heaps = _rerun_both(a, os.path.join(runs, "pair"), pair_sets)
        text["compare_joint_pair"] = scoria("compare", meas[fix_from], "--only", only, *fixedp, *fixedp_heaps,
                                            "--out", os.path.join(out, "compare_joint_pair"), "--history", hist)
    text["history_joint"] = scoria("history", hist, "--figure", os.path.join(out, "history_joint.png"))
    summary = {"profile": a.profile, "repose_profile": a.repose_profile, "seeds": list(SEEDS),
               "plan_seeds": JOINT_PLAN_SEEDS, "only": JOINT_ONLY, "candidates": JOINT,
               "specimen_only_candidates": SPECIMEN_ONLY, "fix": sets, "fix_from": fix_from,
               "fix_verdict": diag[f"joint_{fix_from}"]["verdict"], "round2_candidates": ROUND2,
               "fix2": sets2, "fix2_verdict": diag["joint2"]["verdict"],
               "pair": pair_sets, "pair_verdict": d1.get("pair_verdict"),
               "n_simulations": {"specimens": len(base) + len(spec) + len(relax) + len(fixed) + len(spec2)
                                 + len(fixed2) + (len(SEEDS) if pair_sets else 0),
                                 "heaps": len(heaps) + len(rep) + len(fixed_heaps) + len(rep2) + len(fixed2_heaps)
                                 + (len(SEEDS) if pair_sets else 0)},
               "verdicts": _summary_of(diag)}
    with open(os.path.join(out, "summary_joint.json"), "w") as fh:
        json.dump(summary, fh, indent=2)
    files = ["summary_joint.json", "history_joint.jsonl", "history_joint.png",
             *[f"diagnosis_{k}.json" for k in diag],
             os.path.join("plan_joint", "paper_gap_joint_specimen.table"),
             os.path.join("plan_joint", "paper_gap_joint_repose.table"),
             os.path.join("plan_relax", "paper_gap_relax_specimen.table"),
             os.path.join("plan_joint2", "paper_gap_joint2_specimen.table"),
             os.path.join("plan_joint2", "paper_gap_joint2_repose.table")]
    _publish(out, results, files, ("compare_joint_baseline", "compare_joint_fixed", "compare_joint_fixed2")
             + (("compare_joint_pair",) if pair_sets else ()), text, "loop_output_joint.txt")


def reading_round(a, out, results, base):
    """``--reading``: the paper's n and N_c (cmc and all-spheres readings) diagnosed with the fill
    friction and the contact tolerance (:data:`READING`), pairs included; then the loop's fix:
    the best pair when its verdict is ``pair`` (else the best single change), the fill rerun at
    its strength and both models compared read at the fitted tolerance (``compare --reading``)."""
    runs = os.path.join(out, "runs")
    scoria("diagnose", PAPER, "--only", ONLY, "--baseline", *base, "--plan", os.path.join(out, "plan_reading"),
           "--plan-name", "paper_gap_reading", *candidate_args(READING))
    plan = pool(table_jobs(os.path.join(out, "plan_reading", "paper_gap_reading_specimen.table"), runs),
                a.profile, progress=True)
    meas = {n: p for n, p in measurement_variants(out).items()
            if n in ("coordination_number", "coordination_number_all")}
    text, diag = {}, {}
    for name, path in meas.items():
        dj = os.path.join(out, f"diagnosis_reading_{name}.json")
        text[f"diagnose_reading_{name}"] = scoria("diagnose", path, "--only", f"porosity,{name}", "--baseline",
                                                  *base, "--runs", *plan, "--out", dj, *candidate_args(READING))
        with open(dj) as fh:
            diag[name] = json.load(fh)
    fixes = {}
    for name, d in diag.items():             # one history per N_c reading: its own measurements
        hist = os.path.join(out, f"history_reading_{name}.jsonl")
        if os.path.exists(hist):
            os.remove(hist)                   # a resumed study rebuilds its history
        by_name = {c["candidate"]: c for c in d["candidates"]}
        chosen = ([{**by_name[n], "strength": v} for n, v in zip(d["pairs"][0]["candidates"], d["pairs"][0]["strengths"])]
                  if d.get("pair_verdict") == "pair" else d["candidates"][:1])
        model = [x for c in chosen if c["kind"] != "reading" for x in _fix_sets(c)]
        tol = [c["strength"] for c in chosen if c["kind"] == "reading"]
        fixed = pool([(os.path.join(runs, f"fixed-{'+'.join(model)}-{sample}-seed{s}"),
                       ["--seed", str(s), "--sample", sample] + set_args(model))
                      for sample in a.samples for s in SEEDS], a.profile, progress=True) if model else base
        reading = ["--reading", f"reading.contact_tolerance={tol[0]:.4g}"] if tol else []
        for tag, dirs, extra in (("baseline", base, []), ("fixed", fixed, reading)):
            text[f"compare_reading_{name}_{tag}"] = scoria(
                "compare", meas[name], "--only", f"porosity,{name}", *dirs, *extra,
                "--out", os.path.join(out, f"compare_reading_{name}_{tag}"), "--history", hist)
        fixes[name] = {"sets": model, "contact_tolerance": tol[0] if tol else None,
                       "from": "pair" if d.get("pair_verdict") == "pair" else d["verdict"]}
        text[f"history_reading_{name}"] = scoria("history", hist, "--figure",
                                                 os.path.join(out, f"history_reading_{name}.png"))
    summary = {"profile": a.profile, "samples": a.samples, "seeds": list(SEEDS), "only": ONLY,
               "candidates": READING, "fixes": fixes,
               "pair_verdicts": {n: d.get("pair_verdict") for n, d in diag.items()},
               "pairs": {n: (d["pairs"][0] if d.get("pairs") else None) for n, d in diag.items()},
               "verdicts": _summary_of(diag)}
    with open(os.path.join(out, "summary_reading.json"), "w") as fh:
        json.dump(summary, fh, indent=2)
    files = ["summary_reading.json", *[f"history_reading_{n}.{e}" for n in diag for e in ("jsonl", "png")],
             *[f"diagnosis_reading_{n}.json" for n in diag],
             os.path.join("plan_reading", "paper_gap_reading_specimen.table")]
    _publish(out, results, files, [f"compare_reading_{n}_{t}" for n in diag for t in ("baseline", "fixed")],
             text, "loop_output_reading.txt")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="smoke")
    ap.add_argument("--joint", action="store_true",
                    help="the cross-test diagnosis (specimen n, N_c and the heap's angle; JOINT) instead")
    ap.add_argument("--repose-profile", default="smoke", help="the heaps' profile with --joint")
    ap.add_argument("--heaps-at", type=float, default=None, metavar="S",
                    help="with --joint, after it: the compared models once more with their heaps at density "
                         "scaling S (docs/repose.md 'Density scaling')")
    ap.add_argument("--next-round", action="store_true",
                    help="with --heaps-at: then round 3 on the pair model at that scaling (ROUND3)")
    ap.add_argument("--samples", nargs="+", default=["sample1"], choices=["sample1", "sample2"],
                    help="with --reading: the samples measured (both: the paper's n and N_c of each, "
                         "4 points, so a pair of changes keeps dof to be judged)")
    ap.add_argument("--reading", action="store_true",
                    help="the contact tolerance as a candidate beside the fill friction, pairs included (READING)")
    ap.add_argument("--transfer", action="store_true",
                    help="the paper's model and the smoke fit (--transfer-from) on --profile / --repose-profile")
    ap.add_argument("--transfer-from", default=os.path.join(ROOT, "results", "paper_gap", "smoke_joint",
                                                            "summary_joint3_s300.json"))
    ap.add_argument("--transfer-tests", nargs="+", default=["specimen", "repose"], choices=["specimen", "repose"])
    ap.add_argument("--transfer-seeds", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--out", default=None, help="work folder (default runs/paper_gap_<profile>)")
    ap.add_argument("--results", default=None, help="results copied here (default results/paper_gap/<profile>)")
    a = ap.parse_args(argv)
    out = os.path.abspath(a.out or os.path.join(ROOT, "runs", f"paper_gap_{a.profile}"))
    if a.next_round and a.heaps_at is None:
        ap.error("--next-round: only with --heaps-at S")
    if a.reading and (a.joint or a.transfer):
        ap.error("--reading: a specimen-only round of its own (not with --joint or --transfer)")
    a.samples = list(dict.fromkeys(a.samples))
    if a.samples != ["sample1"] and not a.reading:
        ap.error("--samples: only with --reading (the other rounds measure sample 1)")
    if a.heaps_at is not None:               # before any run: it rebuilds a finished --joint's heaps
        if not a.joint:
            ap.error("--heaps-at: only with --joint")
        if not 1.0 <= a.heaps_at <= 1.0e6:
            ap.error(f"--heaps-at {a.heaps_at:g}: a density scaling in [1, 1e6]")
        if not os.path.isfile(os.path.join(out, "summary_joint.json")):
            ap.error(f"--heaps-at: {os.path.join(out, 'summary_joint.json')} missing (run --joint first)")
        with open(os.path.join(out, "summary_joint.json")) as fh:
            if a.next_round and not json.load(fh).get("pair"):
                ap.error(f"--next-round: {os.path.join(out, 'summary_joint.json')} names no pair to start "
                         "round 3 from (the joint study's pair round found none)")
    if a.transfer:                           # before the baseline below (quick: ~1.5 h per gravity specimen)
        if a.joint or a.heaps_at is not None:
            ap.error("--transfer: not with --joint or --heaps-at (it reruns a finished fit)")
        try:
            with open(a.transfer_from) as fh:
                if "fix3" not in json.load(fh):
                    ap.error(f"--transfer-from {a.transfer_from}: names no fix3 (a summary_joint3_*.json)")
        except (OSError, ValueError) as exc:
            ap.error(f"--transfer-from {a.transfer_from}: {exc}")
        os.makedirs(out, exist_ok=True)
        return transfer(a, out, os.path.abspath(a.results or os.path.join(ROOT, "results", "paper_gap",
                                                                         f"{a.profile}_transfer")))
    results = os.path.abspath(a.results or os.path.join(ROOT, "results", "paper_gap", a.profile))
    runs = os.path.join(out, "runs")
    os.makedirs(runs, exist_ok=True)
    base = pool([(os.path.join(runs, f"baseline-{sample}-seed{s}"), ["--seed", str(s), "--sample", sample])
                 for sample in a.samples for s in SEEDS], a.profile, progress=True)
    if a.reading:
        both = "_both" if len(a.samples) > 1 else ""
        return reading_round(a, out, os.path.abspath(a.results or os.path.join(
            ROOT, "results", "paper_gap", f"{a.profile}_reading{both}")), base)
    if a.joint:
        results = os.path.abspath(a.results or os.path.join(ROOT, "results", "paper_gap", f"{a.profile}_joint"))
        if a.heaps_at is not None:
            return heaps_at(a, out, results, base, a.heaps_at)
        return joint(a, out, results, base)
    meas = measurement_variants(out)
    scoria("diagnose", PAPER, "--only", ONLY, "--baseline", *base, "--plan", os.path.join(out, "plan"),
           "--plan-name", "paper_gap", *candidate_args(CANDIDATES))
    table = os.path.join(out, "plan", "paper_gap_specimen.table")
    plan = pool(table_jobs(table, runs), a.profile, progress=True)
    hist = os.path.join(out, "history.jsonl")
    if os.path.exists(hist):
        os.remove(hist)                       # a resumed study rebuilds its history
    text, diag = {}, {}
    for name, path in meas.items():
        dj = os.path.join(out, f"diagnosis_{name}.json")
        text[f"diagnose_{name}"] = scoria("diagnose", path, "--only", f"porosity,{name}", "--baseline", *base,
                                          "--runs", *plan, "--out", dj, *candidate_args(COLLECT))
        with open(dj) as fh:
            diag[name] = json.load(fh)
    # the loop's rule: a fix only on a confident match. The paper does not define its N_c, so the
    # first reading (in NC_DEFINITIONS order) whose diagnosis is a match gives the fix
    matched = [n for n in NC_DEFINITIONS if diag[n]["verdict"] == "match"]
    fix_from = matched[0] if matched else NC_DEFINITIONS[0]
    top = diag[fix_from]["candidates"][0]
    sets = _fix_sets(top)
    fixed = pool([(os.path.join(runs, f"fixed-{'+'.join(sets)}-seed{s}"),
                   ["--seed", str(s)] + set_args(sets)) for s in SEEDS],
                 a.profile, progress=True)
    # before and after, on the reading of N_c the fix came from (the same measurements both times)
    only = f"porosity,{fix_from}"
    for name, dirs in (("compare_baseline", base), ("compare_fixed", fixed)):
        text[name] = scoria("compare", meas[fix_from], "--only", only, *dirs, "--out",
                            os.path.join(out, name), "--history", hist)
    text["history"] = scoria("history", hist, "--figure", os.path.join(out, "history.png"))
    summary = {"profile": a.profile, "seeds": list(SEEDS), "only": ONLY, "candidates": CANDIDATES,
               "fix": sets, "fix_from": fix_from, "fix_verdict": diag[fix_from]["verdict"], "n_simulations": len(base) + len(plan) + len(fixed),
               "verdicts": _summary_of(diag)}
    with open(os.path.join(out, "summary.json"), "w") as fh:
        json.dump(summary, fh, indent=2)
    files = ["summary.json", "history.jsonl", "history.png", *[os.path.basename(p) for p in meas.values()],
             *[f"diagnosis_{n}.json" for n in meas], os.path.join("plan", "paper_gap_specimen.table")]
    _publish(out, results, files, ("compare_baseline", "compare_fixed"), text, "loop_output.txt")


if __name__ == "__main__":
    main()
