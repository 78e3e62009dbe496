#!/usr/bin/env python3
"""Study (issue 14): does ending the final stage at numerics.final_rattler_ke_factor F change the specimen?

Reads specimens made with ``run.snapshot_final_ke_factor`` (runs/queue_s8.sh and queue_s8b.sh,
docs/running.md): each run folder holds the plain end of its final stage and, per factor F,
``early_stop_fF/`` (``early_stop/`` from the first code, one factor), the same trajectory
exported where the looser criterion of F first held; F is read from the snapshot's meta.yaml. Analyses every folder that is
exported (``scoria analyze --cmc-edge-fit``, POINTS Monte Carlo points, no PSD, no cmc-size
study, no figures; an existing analysis with the same settings is reused) and compares:

1. paired, per run and factor: snapshot minus end, the same trajectory, so no seed scatter enters;
2. groups, per factor: the accelerated specimens (the --device runs' snapshots) against the plain
   ends of the --reference runs (unscaled, unaccelerated: the issue's reference), mean +- sd over
   seeds, ``within`` = |difference| <= 2 se of the difference.

Tolerance, stated before measuring (issue 14): coordination number (cmc) within 1 % of the
reference's, cmc porosity within 0.002; Gamma(alpha), the porosity and N_c depth profiles, the
rattler fraction and the floor load within the seed scatter. Steps saved are printed per run.
Runs not exported yet are listed as pending, not guessed at.

3. model changes (``--device`` runs without snapshots, e.g. both contact springs at 0.25): each
   run's plain end against the reference's plain end of the same seed (the same cloud), paired,
   and as groups; with the steps of each stage, device over reference.

4. forks (``--forks``; ``launch.py specimen --fork RUN``): each fork's end against the plain end of
   the run it was forked from (found among --device/--reference by folder name), i.e. the same
   deposit and unloading with one final-stage setting changed; its final-stage steps over the
   source's.

A folder may also be an archived one (``--archive``): meta.yaml and analysis/analysis.json without
the packing; its analysis is read as it is. Sessions may start on a new machine without runs/, so
each session archives what it finished under results/ and the next one adds its own runs.

Run (any Python with the project's venv built):
    python3 studies/final_stage_study.py --device runs/studies/final_ke_factor_quick/sample1_seed*
        --reference runs/studies/final_ke_factor_quick/sample1_reference_seed* [--forks RUN ...]
        --out DIR [--points 1e6] [--archive results/final_stage_quick]
Writes DIR/summary.json (and with --archive, per folder meta.yaml and analysis/analysis.json).
"""
import argparse
import glob
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from density_scaling_study import stats  # noqa: E402
from model_error_loop_study import scoria  # noqa: E402

EARLY = "early_stop"
SCALARS = ("coordination_number", "coordination_number_all", "porosity", "rattler_fraction",
           "floor_load_fraction", "porosity_lower_half")
PROFILES = ("porosity_profile", "coordination_profile", "gamma_alpha")
#: the issue's tolerances on the mean difference, set before measuring
TOLERANCE = {"coordination_number": ("relative", 0.01), "porosity": ("absolute", 0.002)}


def analyse(folder, points):
    """analysis.json of ``folder`` (analysed now unless it already was with these settings)."""
    out = os.path.join(folder, "analysis")
    path = os.path.join(out, "analysis.json")
    if os.path.isfile(path):
        with open(path) as fh:
            a = json.load(fh)
        if a.get("porosity_n_points") == int(float(points)) or not has_packing(folder):
            return a        # an archived folder is read as it was analysed (its points are in it)
    scoria("analyze", folder, "--cmc-edge-fit", "--points", str(points), "--no-psd",
           "--no-sensitivity", "--no-figures", "--quiet", "--out", out)
    with open(path) as fh:
        return json.load(fh)


def values(a, meta_steps):
    """The study's quantities of one analysis: scalars and curves."""
    v = {k: a.get(k) for k in SCALARS if k in a}
    v["coordination_number_all"] = a["coordination_all"]["coordination_number"]
    v["porosity_profile"] = a["porosity_profile"]["porosity"]
    v["coordination_profile"] = a["coordination_profile"]["coordination_number"]
    v["gamma_alpha"] = a["gamma_alpha"]["gamma"]
    v["steps"] = meta_steps
    return v


def meta_of(folder):
    import yaml
    with open(os.path.join(folder, "meta.yaml")) as fh:
        return yaml.safe_load(fh)


def steps_of(folder):
    return int(meta_of(folder)["steps"])


def scaled_but_marked_unscaled(early):
    """The density scaling s when ``early`` (an early_stop export, always taken in the final stage
    at the real density) says it was not unloaded: the code of the first validation queues
    (7dae5ce, 2026-12-17) wrote that flag wrong for snapshots, so scoria weighed their grains s x
    too heavy and the floor load came out s x too small; else None."""
    meta = meta_of(early)
    s = float(meta["params"]["numerics"].get("density_scaling", 1.0))
    return s if s > 1.0 and not (meta.get("time_saving") or {}).get("unloaded_to_real_density") else None


def factor_of(early, folder):
    """F of a snapshot: its criterion's kinetic-energy bound over the run's own."""
    loose = meta_of(early)["equilibrium"]["kinetic_energy_ratio_max"]
    return round(loose / meta_of(folder)["equilibrium"]["kinetic_energy_ratio_max"], 6)


def has_packing(folder):
    return os.path.isfile(os.path.join(folder, "spheres.txt"))


def exported(folder):
    """A run folder with its export, or an archived one (meta.yaml and its analysis)."""
    return os.path.isfile(os.path.join(folder, "meta.yaml")) and (
        has_packing(folder) or os.path.isfile(os.path.join(folder, "analysis", "analysis.json")))


def archive(folder, dest):
    """Copy ``folder``'s meta.yaml and analysis/analysis.json to ``dest`` (its own two files only)."""
    import shutil
    os.makedirs(os.path.join(dest, "analysis"), exist_ok=True)
    for rel in ("meta.yaml", os.path.join("analysis", "analysis.json")):
        src, dst = os.path.join(folder, rel), os.path.join(dest, rel)
        if os.path.abspath(src) != os.path.abspath(dst):
            shutil.copyfile(src, dst + ".part")
            os.replace(dst + ".part", dst)


def final_stage_steps(folder):
    """Steps of the final stage (meta.yaml time_saving.final_stage_started_at_step, code of
    2026-12-17 or later), else None."""
    meta = meta_of(folder)
    start = (meta.get("time_saving") or {}).get("final_stage_started_at_step")
    return None if start is None else int(meta["steps"]) - int(start)


def curve_gap(a, b):
    """Largest |a_i - b_i| over the common length of two curves."""
    n = min(len(a), len(b))
    return max(abs(a[i] - b[i]) for i in range(n)) if n else float("nan")


def paired(end, early):
    """snapshot minus end for one run."""
    d = {k: early[k] - end[k] for k in SCALARS if end.get(k) is not None and early.get(k) is not None}
    d.update({f"{k}_max_gap": curve_gap(end[k], early[k]) for k in PROFILES})
    d["steps_saved"] = end["steps"] - early["steps"]
    d["steps_fraction_kept"] = early["steps"] / end["steps"]
    return d


def within_tolerance(q, diff, ref_mean):
    kind, tol = TOLERANCE[q]
    return abs(diff) <= (tol * abs(ref_mean) if kind == "relative" else tol)


def group_comparison(acc, ref):
    """{quantity: means, sds, difference, 2 se, within (scatter), within_tolerance (if stated)}."""
    out = {}
    for q in SCALARS:
        xa = [r[q] for r in acc if r.get(q) is not None]
        xr = [r[q] for r in ref if r.get(q) is not None]
        if not xa or not xr:
            continue
        ma, sa = stats(xa)
        mr, sr = stats(xr)
        sa = sr if math.isnan(sa) else sa
        sr = sa if math.isnan(sr) else sr
        se2 = 2 * math.sqrt(sa ** 2 / len(xa) + sr ** 2 / len(xr)) if not math.isnan(sa) else float("nan")
        row = {"accelerated_mean": ma, "accelerated_sd": sa, "n_accelerated": len(xa),
               "reference_mean": mr, "reference_sd": sr, "n_reference": len(xr),
               "difference": ma - mr, "two_se": se2, "within_scatter": abs(ma - mr) <= se2}
        if q in TOLERANCE:
            row["within_tolerance"] = within_tolerance(q, ma - mr, mr)
        out[q] = row
    return out


def paired_group(diffs, ref_means, null=None):
    """Mean +- sd over seeds of paired differences (``diffs``: list of {quantity: value}); per
    quantity also ``within_tolerance`` (stated tolerances, against the mean of ``ref_means``) and,
    given the null group's differences (forks that changed nothing: the noise floor of a paired
    comparison), ``beyond_null`` = |mean - null mean| > 2 se of that difference."""
    out = {}
    for q in SCALARS + ("steps_fraction_kept", "final_stage_steps_ratio"):
        x = [d[q] for d in diffs if d.get(q) is not None]
        if not x:
            continue
        m, sd = stats(x)
        row = {"mean": m, "sd": sd, "n": len(x)}
        if q in TOLERANCE and ref_means.get(q):
            row["within_tolerance"] = within_tolerance(q, m, ref_means[q])
        xn = [d[q] for d in (null or []) if d.get(q) is not None]
        if len(xn) >= 2 and len(x) >= 2 and q in SCALARS:     # a scatter needs two seeds each
            mn, sn = stats(xn)
            var = (0.0 if math.isnan(sd) else sd ** 2 / len(x)) + (0.0 if math.isnan(sn) else sn ** 2 / len(xn))
            row["beyond_null"] = abs(m - mn) > 2.0 * math.sqrt(var) if var > 0 else abs(m - mn) > 0
        out[q] = row
    return out


def stage_steps(folder, what="steps"):
    """{stage name: steps} (or ``what="wall_s"``: wall s) of a run (meta.yaml performance.stages),
    {} for older runs."""
    stages = (meta_of(folder).get("performance") or {}).get("stages") or {}
    return {k: (int if what == "steps" else float)(v[what]) for k, v in stages.items() if v.get(what) is not None}


def archive_name(folder):
    """The folder name a run is archived under: run_label with "/" as "_" (a snapshot is
    parent_early_stop_fF, so the snapshots of several runs do not land in one folder)."""
    return run_label(folder).replace("/", "_")


def archive_plan(folders, forks, root):
    """[(folder, destination)] of --archive: each run of ``folders`` under ``root``/archive_name,
    its exported snapshots inside it, each fork beside it. ValueError (one line) when two folders
    would share a destination: checked before any analysis or copy."""
    plan = []
    for folder in folders:
        dest = os.path.join(root, archive_name(folder))
        plan.append((folder, dest))
        plan += [(snap, os.path.join(dest, os.path.basename(snap)))
                 for snap in sorted(glob.glob(os.path.join(folder, EARLY + "*"))) if exported(snap)]
    plan += [(folder, os.path.join(root, archive_name(folder))) for folder in forks]
    seen = {}
    for folder, dest in plan:
        if dest in seen:
            raise ValueError(f"--archive: {seen[dest]} and {folder} would both be archived as {dest}")
        seen[dest] = folder
    return plan


def run_label(folder):
    """A folder's name in the tables: its own, or parent/own for a snapshot (early_stop_fF)."""
    parts = os.path.normpath(folder).split(os.sep)
    return "/".join(parts[-2:]) if parts[-1].startswith(EARLY) and len(parts) > 1 else parts[-1]


def model_change_pairs(runs):
    """Device runs without snapshots (a model change, not an early stop) paired with the reference
    run of the same seed: {device folder: {"reference", "paired" (device minus reference),
    "steps_ratio", "stage_steps_ratio" and "stage_wall_ratio" {stage: ratio}}} (wall: a device that
    makes steps cheaper, e.g. numerics.bed_sleep_every, shows there; noisy on a shared machine)."""
    refs = {meta_of(f).get("seed"): f for f, r in runs.items() if r["role"] == "reference"}
    out = {}
    for f, r in runs.items():
        if r["role"] != "device" or r["snapshots"]:
            continue
        ref = refs.get(meta_of(f).get("seed"))
        if ref is None:
            continue
        d = paired(runs[ref]["end"], r["end"])
        sd, sr = stage_steps(f), stage_steps(ref)
        wd, wr = stage_steps(f, "wall_s"), stage_steps(ref, "wall_s")
        out[f] = {"reference": ref, "paired": d, "steps_ratio": d["steps_fraction_kept"],
                  "stage_steps_ratio": {k: sd[k] / sr[k] for k in sd if sr.get(k)},
                  "stage_wall_ratio": {k: wd[k] / wr[k] for k in wd if wr.get(k)},
                  "stage_steps": sd, "reference_stage_steps": sr}
    return out


def lever_of(changes):
    """A fork's lever as text: its changed keys except run.* (bookkeeping); 'none' for a null fork."""
    return ", ".join(f"{k}={v[1]}" for k, v in sorted(changes.items()) if not k.startswith("run.")) or "none"


def print_comparison(cmp_):
    """One line per quantity of :func:`group_comparison`: means, sds, difference, verdicts."""
    for q, c in cmp_.items():
        tol = ("" if "within_tolerance" not in c else
               f"  tolerance {'met' if c['within_tolerance'] else 'NOT met'}")
        print(f"{q:26s} {c['accelerated_mean']:8.4f} +- {c['accelerated_sd']:<7.2g} {c['reference_mean']:8.4f} +- "
              f"{c['reference_sd']:<7.2g} diff {c['difference']:+8.4f} (2 se {c['two_se']:.3g}: "
              f"{'within' if c['within_scatter'] else 'NOT within'}){tol}")


def diff_cells(p):
    """The differences of a :func:`paired` dict as the tables' columns (N_c, porosity, rattlers,
    floor load, profile and Gamma gaps)."""
    return (f"{p.get('coordination_number', float('nan')):9.4f}"
            f" {p.get('coordination_number_all', float('nan')):9.4f} {p.get('porosity', float('nan')):8.4f}"
            f" {p.get('rattler_fraction', float('nan')):8.4f} {p.get('floor_load_fraction', float('nan')):8.4f}"
            f" {p['porosity_profile_max_gap']:7.4f} {p['coordination_profile_max_gap']:7.3f}"
            f" {p['gamma_alpha_max_gap']:7.3f}")


def print_groups(title, groups):
    print(f"\n{title}")
    for name, g in groups.items():
        cells = []
        for q in ("coordination_number", "coordination_number_all", "porosity", "rattler_fraction",
                  "floor_load_fraction", "steps_fraction_kept", "final_stage_steps_ratio"):
            if q in g:
                flag = "" if g[q].get("within_tolerance", True) else " (tolerance NOT met)"
                flag += " (beyond null)" if g[q].get("beyond_null") else ""
                cells.append(f"{q} {g[q]['mean']:+.4f} +- {g[q]['sd']:.2g}{flag}")
        n = max((v["n"] for v in g.values()), default=0)
        print(f"  {name} ({n} seeds): " + "; ".join(cells))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--device", nargs="+", required=True, help="run folders of the device protocol")
    ap.add_argument("--reference", nargs="*", default=[], help="run folders of the unscaled references")
    ap.add_argument("--out", required=True)
    ap.add_argument("--forks", nargs="*", default=[],
                    help="run folders forked (launch.py specimen --fork) from --device/--reference runs")
    ap.add_argument("--points", default="1e6")
    ap.add_argument("--archive", metavar="DIR",
                    help="copy every analysed folder's meta.yaml and analysis.json to DIR/<run>/ "
                         "(the committed record a later session adds to)")
    a = ap.parse_args(argv)
    for folder in a.device + a.reference + a.forks:
        if os.path.exists(folder) and not os.path.isdir(folder):
            print(f"error: {folder}: not a run folder", file=sys.stderr)
            return 2
    if os.path.exists(a.out) and not os.path.isdir(a.out):
        print(f"error: --out {a.out}: exists and is no folder", file=sys.stderr)
        return 2
    plan = []
    if a.archive:
        try:
            plan = archive_plan(a.device + a.reference, a.forks, a.archive)
        except ValueError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
    runs, pending = {}, []
    for role, folders in (("device", a.device), ("reference", a.reference)):
        for folder in folders:
            snaps = [x for x in sorted(glob.glob(os.path.join(folder, EARLY + "*"))) if exported(x)]
            if not exported(folder):
                pending.append(folder)
                continue
            end_v = values(analyse(folder, a.points), steps_of(folder))
            runs[folder] = {"role": role, "end": end_v, "snapshots": {}}
            for early in snaps:
                early_v = values(analyse(early, a.points), steps_of(early))
                s = scaled_but_marked_unscaled(early)
                if s and early_v.get("floor_load_fraction") is not None:
                    early_v["floor_load_fraction"] *= s
                runs[folder]["snapshots"][f"{factor_of(early, folder):g}"] = {
                    "folder": early, "values": early_v, "paired": paired(end_v, early_v)}
    forks = {}
    by_name = {os.path.basename(os.path.normpath(f)): f for f in runs}
    for folder in a.forks:
        if not exported(folder):
            pending.append(folder)
            continue
        meta = meta_of(folder)
        source = by_name.get(os.path.basename(os.path.normpath((meta.get("forked_from") or {}).get("run", ""))))
        if source is None:
            print(f"error: {folder}: not a fork of any --device/--reference run given "
                  f"(meta.yaml forked_from: {meta.get('forked_from')})", file=sys.stderr)
            return 2
        v = values(analyse(folder, a.points), steps_of(folder))
        fs, fs_src = final_stage_steps(folder), final_stage_steps(source)
        forks[folder] = {"source": source, "changes": meta["forked_from"]["changes"], "values": v,
                         "paired": paired(runs[source]["end"], v),
                         "final_stage_steps": fs, "source_final_stage_steps": fs_src,
                         "final_stage_steps_ratio": fs / fs_src if fs and fs_src else None}
    summary = {"points": a.points, "tolerance": TOLERANCE, "pending": pending, "runs": runs, "forks": forks}
    print(f"{len(runs)} runs analysed, {len(pending)} pending: {', '.join(os.path.basename(p) for p in pending) or '-'}")
    print(f"{'run, factor':36s} {'dN_c cmc':>9s} {'dN_c all':>9s} {'dn cmc':>8s} {'d rattl':>8s} {'d floor':>8s}"
          f" {'n prof':>7s} {'Nc prof':>7s} {'Gamma':>7s} {'steps kept':>10s}")
    for folder, r in runs.items():
        for f, snap in r["snapshots"].items():
            p = snap["paired"]
            name = f"{os.path.basename(folder)} ({r['role']}), F {f}"
            print(f"{name:36s} {diff_cells(p)} {p['steps_fraction_kept']:10.2f}")
    ref = [r["end"] for r in runs.values() if r["role"] == "reference"]
    factors = sorted({f for r in runs.values() if r["role"] == "device" for f in r["snapshots"]}, key=float)
    summary["accelerated_vs_reference"] = {}
    for f in factors:
        acc = [r["snapshots"][f]["values"] for r in runs.values() if r["role"] == "device" and f in r["snapshots"]]
        if not acc or not ref:
            continue
        cmp_ = group_comparison(acc, ref)
        summary["accelerated_vs_reference"][f] = cmp_
        print(f"\naccelerated (device runs stopped at F {f}; {len(acc)} seeds) against the reference "
              f"(plain end; {len(ref)} seeds)")
        print_comparison(cmp_)
    ends = [r["end"] for r in runs.values() if r["role"] == "device" and not r["snapshots"]]
    if ends and ref:
        cmp_ = group_comparison(ends, ref)
        pairs = model_change_pairs(runs)
        summary["model_change"] = {"groups": cmp_, "pairs": pairs}
        print(f"\nmodel change (device runs' plain ends; {len(ends)} seeds) against the reference "
              f"(plain ends; {len(ref)} seeds)")
        print_comparison(cmp_)
        if pairs:
            print(f"{'pair (device minus reference)':36s} {'dN_c cmc':>9s} {'dN_c all':>9s} {'dn cmc':>8s} "
                  f"{'d rattl':>8s} {'d floor':>8s} {'n prof':>7s} {'Nc prof':>7s} {'Gamma':>7s} {'steps':>6s}  per stage")
            for f, pr in pairs.items():
                p = pr["paired"]
                st = ", ".join(f"{k.replace('specimen ', '')} {v:.2f}" for k, v in pr["stage_steps_ratio"].items())
                wall = ", ".join(f"{k.replace('specimen ', '')} {v:.2f}" for k, v in pr["stage_wall_ratio"].items())
                print(f"{run_label(f)[-36:]:36s} {diff_cells(p)} {pr['steps_ratio']:6.2f}  {st}"
                      + (f"; wall {wall}" if wall else ""))
            summary["model_change"]["paired"] = paired_group([pr["paired"] for pr in pairs.values()], {
                q: stats([r[q] for r in ref if r.get(q) is not None])[0] for q in TOLERANCE})
            print_groups("model change, paired by seed", {"device minus reference": summary["model_change"]["paired"]})
    if forks:
        print("\nforks (fork minus the plain end of its source: same deposit and unloading)")
        print(f"{'fork':30s} {'changed':34s} {'dN_c cmc':>9s} {'dN_c all':>9s} {'dn cmc':>8s} "
              f"{'d rattl':>8s} {'d floor':>8s} {'final steps':>11s}")
        for folder, f in forks.items():
            p = f["paired"]
            ch = ", ".join(f"{k.split('.')[-1]} {v[1]}" for k, v in f["changes"].items() if not k.startswith("run."))
            ratio = f["final_stage_steps_ratio"]
            print(f"{os.path.basename(folder):30s} {ch:34s} {p.get('coordination_number', float('nan')):9.4f}"
                  f" {p.get('coordination_number_all', float('nan')):9.4f} {p.get('porosity', float('nan')):8.4f}"
                  f" {p.get('rattler_fraction', float('nan')):8.4f} {p.get('floor_load_fraction', float('nan')):8.4f}"
                  f" {'-' if ratio is None else f'{ratio:.2f} x':>11s}")
    ref_means = {q: stats([r["end"][q] for r in runs.values() if r["end"].get(q) is not None])[0]
                 for q in TOLERANCE if any(r["end"].get(q) is not None for r in runs.values())}
    by_factor = {}
    for r in runs.values():
        for f, snap in r["snapshots"].items():
            by_factor.setdefault(f, []).append(snap["paired"])
    summary["paired_by_factor"] = {f: paired_group(d, ref_means) for f, d in sorted(by_factor.items(), key=lambda x: float(x[0]))}
    if by_factor:
        print_groups("snapshots, per factor (snapshot minus the plain end of the same trajectory)",
                     {f"F {f}": g for f, g in summary["paired_by_factor"].items()})
    by_lever = {}
    for f in forks.values():
        d = dict(f["paired"], final_stage_steps_ratio=f["final_stage_steps_ratio"])
        by_lever.setdefault(lever_of(f["changes"]), []).append(d)
    null = by_lever.get("none")
    summary["paired_by_lever"] = {k: paired_group(d, ref_means, null) for k, d in sorted(by_lever.items())}
    if by_lever:
        print_groups("forks, per lever (fork minus its source's plain end; 'none' = null forks, the noise floor)",
                     summary["paired_by_lever"])
    if a.archive:
        analysed = set(runs) | set(forks) | {snap["folder"] for r in runs.values() for snap in r["snapshots"].values()}
        for folder, dest in plan:
            if folder in analysed:          # the plan checked before any work, less what is pending
                archive(folder, dest)
        print(f"archived {len(runs) + len(forks)} runs (meta.yaml, analysis.json) in {a.archive}")
    write_summary(a.out, summary)
    return 0


def write_summary(out, summary):
    """OUT/summary.json, whole or not at all (written beside it, then renamed), and say so."""
    os.makedirs(out, exist_ok=True)
    tmp = os.path.join(out, "summary.json.part")
    with open(tmp, "w") as fh:
        json.dump(summary, fh, indent=1)
    os.replace(tmp, os.path.join(out, "summary.json"))
    print(f"written {os.path.join(out, 'summary.json')}")


if __name__ == "__main__":
    sys.exit(main())
