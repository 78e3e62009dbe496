"""The report: the paper's tables and figures beside ours, in the paper's order, as one document.

Inputs (:func:`load_input`, each checked before anything is written):

* a **run folder** (``meta.yaml``): a specimen's ``analysis/analysis.json`` (``scoria analyze``;
  the PSD fields of ``psd/analysis.json`` are added when the analysis has none) or a repose run's
  ``repose/analysis.json`` (``scoria repose``); a run not analysed yet is listed with the command
  that analyses it;
* an **analysis folder** (``analysis.json``; its run's ``meta.yaml`` is read from the parent folder
  when there is one) or the ``analysis.json`` file itself;
* optional: a ``scoria calibrate`` folder (``calibration.json`` and its figures), a ``scoria
  compare`` folder or ``compare.json``, a ``scoria diagnose`` JSON, a history file.

Anything else is refused with one line naming it. Every number of ours carries the run it came
from and that run's **profile** badge (meta.yaml ``profile``; size, GSD reduction and time-saving
device in the runs table, from ``params.specimen``, ``time_saving``, ``preparation`` and
``scaling``), so a quick-profile value is never read as a paper-scale one; without a
paper-scale run a warning banner says so. The paper's values come from :mod:`scoria.paper`.

>>> provenance({"profile": "quick", "params": {"specimen": {"box_side": 0.12, "truncate_below_mm": 4.2}},
...             "time_saving": {"density_scaling": 200.0, "unloaded_to_real_density": True}}, "s1")["reduction"]
'12 cm cube; GSD truncated below 4.2 mm'
>>> fmt_ci(0.3544, [0.3535, 0.3554])
'0.3544 [0.3535, 0.3554] (95 % CI)'
"""
import datetime
import json
import os

import numpy as np

from .compare import record_label
from .document import Badge
from .errors import ScoriaInputError
from .io import read_meta
from .paper import ref_entry, ref_value, scalar

#: Where a run folder keeps each command's analysis JSON.
SPECIMEN_JSON, PSD_JSON, REPOSE_JSON = "analysis/analysis.json", "psd/analysis.json", "repose/analysis.json"
#: The paper's order: (anchor, heading).
SECTIONS = [("runs", "Runs and profiles"), ("table1", "Table 1 / Figures 1 and 8: grain size distribution"),
            ("repose", "Figures 6-7: angle of repose and the (mu_f, mu_r) calibration"),
            ("table2", "Table 2 / Figures 9-11: porosity, sigma_n, homogeneity"),
            ("contacts", "Section 4.3 / Figure 13: coordination number and Gamma(alpha)"),
            ("psd", "Section 4.4 / Figure 14: pore size distribution"),
            ("loop", "Model-error loop: comparison with the measurements, residuals, history")]


# ----------------------------------------------------------------------------- number formats

def fmt(v, digits=4, units=""):
    """``v`` with ``digits`` significant digits and its units; 'n/a' for None."""
    if v is None:
        return "n/a"
    if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
        return f"{int(v):,}" + (f" {units}" if units else "")
    return f"{v:.{digits}g}" + (f" {units}" if units else "")


def fmt_ci(v, ci=None, digits=4, units=""):
    """``v [lo, hi] (95 % CI)``; the interval is left out when there is none."""
    if v is None:
        return "n/a"
    s = f"{v:.{digits}g}"
    if ci and None not in ci:
        s += f" [{ci[0]:.{digits}g}, {ci[1]:.{digits}g}] (95 % CI)"
    return s + (f" {units}" if units else "")


def fmt_pm(v, s=None, digits=4, units="", what="1 s.e."):
    """``v ± s (what)``; just ``v`` when there is no ``s``."""
    if v is None:
        return "n/a"
    out = f"{v:.{digits}g}" + (f" ± {s:.2g} ({what})" if s else "")
    return out + (f" {units}" if units else "")


def paper_cell(entry, digits=4, units=""):
    """A paper entry (``value``, optional ``sigma``, ``source``) as text with its source."""
    if not entry:
        return "not given in the paper"
    v = entry.get("value")
    text = ", ".join(fmt(x, digits) for x in v) if isinstance(v, list) else (
        fmt(v, digits) if isinstance(v, (int, float)) else str(v))
    if entry.get("sigma"):
        text += f" ± {entry['sigma']:.2g} (1 sd, ours)"
    u = units or (entry.get("units") if entry.get("units") not in (None, "1") else "")
    return text + (f" {u}" if u else "") + f" ({_short(entry.get('source', ''))})"


def _short(text, n=90):
    """``text`` on one line, cut after ``n`` characters (the full source is in the paper's files)."""
    t = " ".join(str(text).split())
    return t if len(t) <= n else t[:n].rsplit(" ", 1)[0] + " ..."


# ----------------------------------------------------------------------------- inputs

def load_json(path, what):
    """A JSON object from ``path``; ScoriaInputError naming the file otherwise."""
    try:
        with open(path, encoding="utf-8") as fh:
            doc = json.load(fh)
    except json.JSONDecodeError as exc:
        raise ScoriaInputError(f"{path}:{exc.lineno}: not valid JSON ({exc.msg})") from None
    except UnicodeDecodeError:
        raise ScoriaInputError(f"{path}: not a text file (expected the JSON of {what})") from None
    if not isinstance(doc, dict):
        raise ScoriaInputError(f"{path}: not a JSON object: not {what}")
    return doc


def load_output(path, main_file, command, keys, where=None):
    """The JSON ``main_file`` of a ``scoria COMMAND`` output folder (or the file itself), which must
    hold ``keys``; returns (file, dict). ``where`` (e.g. ``--compare DIR``) names a missing file."""
    f = os.path.join(path, main_file) if os.path.isdir(path) else path
    if not os.path.isfile(f):
        raise ScoriaInputError(f"{where}: no {main_file} (not a `scoria {command}` folder)" if where else
                               f"{f}: {main_file} not found (run `scoria {command}` first)")
    doc = load_json(f, f"`scoria {command}`")
    for key in keys:
        if key not in doc:
            raise ScoriaInputError(f"{f}: field '{key}' missing: not a `scoria {command}` result")
    return f, doc


def load_analysis(path):
    """The analysis dict of a folder (or file); ScoriaInputError naming the file otherwise."""
    f, res = load_output(path, "analysis.json", "analyze", ("name", "porosity", "gamma_alpha", "homogeneity"))
    # the figures index these: a wrong type would be a traceback deep inside matplotlib
    if not isinstance(res["porosity"], (int, float)) or isinstance(res["porosity"], bool):
        raise ScoriaInputError(f"{f}: field 'porosity' must be a number, got {res['porosity']!r}")
    for key, sub in (("gamma_alpha", ("alpha_deg", "gamma")), ("homogeneity", ())):
        if not isinstance(res[key], dict) or any(not isinstance(res[key].get(k), list) for k in sub):
            raise ScoriaInputError(f"{f}: field '{key}' must be a mapping"
                                   + (f" with lists {', '.join(sub)}" if sub else ""))
    return res


def _load_repose(path):
    res = load_json(path, "`scoria repose`")
    if not isinstance(res.get("angle_of_repose_deg"), (int, float)):
        raise ScoriaInputError(f"{path}: field 'angle_of_repose_deg' missing: not a `scoria repose` result")
    return res


def load_input(path):
    """One input of the report as an entry: ``path``, ``kind`` (specimen | repose), ``analysis``
    (dict or None), ``meta`` ({} when unknown), ``name``, ``missing`` (the command producing
    the absent analysis, or None). Refuses (ScoriaInputError, one line) anything else."""
    p = os.fspath(path)
    if os.path.isfile(p):
        if not p.endswith(".json"):
            raise ScoriaInputError(f"{p}: not a run folder, an analysis folder or an analysis.json")
        folder = os.path.dirname(os.path.abspath(p))
        doc = load_json(p, "`scoria analyze` or `scoria repose`")
        kind = "repose" if "angle_of_repose_deg" in doc else "specimen"
        res = _load_repose(p) if kind == "repose" else load_analysis(p)
        meta = read_meta(os.path.join(os.path.dirname(folder), "meta.yaml"))
        return _entry(p, kind, res, meta)
    if not os.path.isdir(p):
        raise ScoriaInputError(f"{p}: not found (give run folders, analysis folders or analysis.json files)")
    if os.path.isfile(os.path.join(p, "meta.yaml")):
        meta = read_meta(os.path.join(p, "meta.yaml"))
        if meta.get("kind") == "repose":
            f = os.path.join(p, REPOSE_JSON)
            return _entry(p, "repose", _load_repose(f) if os.path.isfile(f) else None, meta,
                          None if os.path.isfile(f) else f"scoria repose {p}")
        f = os.path.join(p, SPECIMEN_JSON)
        if not os.path.isfile(f):
            return _entry(p, "specimen", None, meta, f"scoria analyze {p} --cmc-edge-fit")
        res = load_analysis(f)
        psd = os.path.join(p, PSD_JSON)
        if "psd" not in res and os.path.isfile(psd):
            extra = load_json(psd, "`scoria psd`")
            res = {**res, **{k: v for k, v in extra.items() if k.startswith(("psd", "intrusion"))}}
        return _entry(p, "specimen", res, meta)
    if os.path.isfile(os.path.join(p, "analysis.json")):
        return load_input(os.path.join(p, "analysis.json"))
    raise ScoriaInputError(f"{p}: not a run folder (no meta.yaml) nor an analysis folder (no analysis.json)")


def _entry(path, kind, res, meta, missing=None):
    name = (res or {}).get("name") or meta.get("name") or os.path.basename(os.path.normpath(path))
    if res is not None and not res.get("sample") and meta.get("sample"):
        res = {**res, "sample": meta["sample"]}
    return {"path": os.fspath(path), "kind": kind, "analysis": res, "meta": meta, "name": str(name),
            "sample": (res or {}).get("sample") or meta.get("sample"), "missing": missing,
            "prov": provenance(meta, str(name))}


def provenance(meta, name):
    """What a run's numbers stand for: ``profile``, ``reduction`` (size and GSD truncation),
    ``device`` (time-saving), ``preparation``, ``n_spheres``, ``scaling`` (meta.yaml text)."""
    params = meta.get("params") or {}
    spec = params.get("specimen") or {}
    ts = meta.get("time_saving") or {}
    prep = meta.get("preparation") or {}
    size = []
    if isinstance(spec.get("box_side"), (int, float)):
        size.append(f"{100 * spec['box_side']:g} cm cube")
    rep = params.get("repose") or {}
    if meta.get("kind") == "repose" and isinstance(rep.get("cylinder_radius"), (int, float)):
        size.append(f"cylinder radius {100 * rep['cylinder_radius']:g} cm")
    cut = spec.get("truncate_below_mm")
    size.append(f"GSD truncated below {cut:g} mm" if isinstance(cut, (int, float)) and cut > 0 else
                ("full GSD" if spec else "size and GSD not recorded"))
    if isinstance(spec.get("size_scale"), (int, float)) and spec["size_scale"] != 1:
        size.append(f"sizes x {spec['size_scale']:g}")
    ds = ts.get("density_scaling")
    device = "none recorded" if not ts else (
        f"density scaling x {ds:g}" + (", unloaded to real density" if ts.get("unloaded_to_real_density") else "")
        if isinstance(ds, (int, float)) and ds != 1 else "none (real density)")
    method = prep.get("method")
    if method == "fill_then_switch":
        method += f" (fill mu_f {prep.get('fill_mu_f')}, mu_r {prep.get('fill_mu_r')})"
    return {"run": name, "profile": meta.get("profile") or "unknown", "sample": meta.get("sample"),
            "seed": meta.get("seed"), "n_spheres": meta.get("n_spheres"), "reduction": "; ".join(size),
            "device": device, "preparation": method or ("gravity" if meta.get("kind") == "specimen" else "-"),
            "scaling": " ".join(str(meta.get("scaling") or "").split())}


def load_calibration(path):
    """``calibration.json`` of a ``scoria calibrate`` folder, with ``_dir`` and run profiles."""
    f, cal = load_output(path, "calibration.json", "calibrate",
                         ("cells", "runs", "paper_choice", "target_deg", "tolerance_deg"), f"--calibration {path}")
    for r in cal["runs"]:
        if not r.get("profile"):
            r["profile"] = read_meta(os.path.join(str(r.get("run_dir", "")), "meta.yaml")).get("profile")
    cal["_dir"] = os.path.dirname(os.path.abspath(f))
    return cal


def load_compare(path):
    """``compare.json`` of a ``scoria compare`` folder (or the file), with run profiles."""
    _, doc = load_output(path, "compare.json", "compare", ("rows", "chi2", "dof", "runs"), f"--compare {path}")
    prof = doc.get("profiles") or {}
    for rid, d in zip(doc["runs"], doc.get("run_dirs") or []):
        prof.setdefault(rid, read_meta(os.path.join(str(d), "meta.yaml")).get("profile"))
    doc["profiles"] = prof
    return doc


def load_diagnosis(path):
    """A ``scoria diagnose --out`` JSON (``verdict``, ``candidates``)."""
    if not os.path.isfile(path):
        raise ScoriaInputError(f"--diagnose {path}: not a file")
    doc = load_json(path, "`scoria diagnose`")
    if "verdict" not in doc or not isinstance(doc.get("candidates"), list):
        raise ScoriaInputError(f"{path}: fields 'verdict', 'candidates' missing: not a `scoria diagnose` result")
    return doc


# ----------------------------------------------------------------------------- the document

def _fig(blocks, figures, name, caption, missing_text, command):
    if name in figures:
        blocks.append(("figure", name, caption))
    else:
        blocks.append(("missing", missing_text, command))


def _runs_section(entries, extra_profiles):
    rows = [[e["name"], e["kind"], e["sample"] or "-", Badge(e["prov"]["profile"]),
             fmt(e["prov"]["n_spheres"]), e["prov"]["reduction"], e["prov"]["device"],
             e["prov"]["preparation"], e["path"]] for e in entries]
    blocks = [("p", "Every number of ours below names its run and carries that run's profile badge: "
                    "paper = the paper's 30 cm specimen; quick and smoke are reduced specimens (smaller "
                    "cube, fines removed, density scaling) whose numbers are not the paper's scale."),
              ("table", "runs-table", ["run", "kind", "sample", "profile", "spheres", "size and GSD reduction",
                                       "time-saving device", "preparation", "folder"], rows)]
    blocks += [("missing", f"{e['name']}: not analysed yet.", e["missing"]) for e in entries if e["missing"]]
    scal = [(e["name"], e["prov"]["scaling"]) for e in entries if e["prov"]["scaling"]]
    if scal:
        blocks.append(("list", [f"{n}: {s}" for n, s in scal]))
    if extra_profiles:
        blocks.append(("p", "Other inputs: " + "; ".join(f"{k}: {', '.join(sorted(v))}"
                                                         for k, v in extra_profiles.items())))
    return blocks


def _by_sample(paper, specimens):
    samples = sorted(set(paper["table1"]) | {str(e["sample"]) for e in specimens if e["sample"]})
    return [(s, [e for e in specimens if str(e["sample"]) == s]) for s in samples]


def _table1(paper, specimens, figures):
    rows = []
    for sample, group in _by_sample(paper, specimens):
        t1 = paper["table1"].get(sample, {})
        src = t1.get("source", "")
        n_ref = ref_entry(paper, "samples", sample, "n_spheres")
        edge = ref_entry(paper, "specimen", "edge_m")
        red = ref_entry(paper, "specimen", "reduction")
        if not group:
            rows.append([sample, "all", "see below", "no run of this sample given", "", "-", Badge("none")])
        for e in group:
            a, g = e["analysis"], e["analysis"]["gsd"]
            run, badge = e["name"], Badge(e["prov"]["profile"])
            tgt, sim = (g.get("target") or {}), (g.get("sim") or {})

            def row(q, pv, target, ours):
                rows.append([sample, q, pv, target, ours, run, badge])
            dmin, dmax = a.get("dmin"), a.get("dmax")
            row("Dmin (mm)", fmt(t1.get("Dmin_mm"), 3) + f" ({src})", "-",
                fmt(dmin * 1e3, 3) + " (smallest sphere)" if dmin else "n/a")
            row("Dmax (mm)", fmt(t1.get("Dmax_mm"), 4), "-", fmt(dmax * 1e3, 4) + " (largest sphere)" if dmax else "n/a")
            row("Dmax / Dmin (-)", fmt(t1.get("Dmax_over_Dmin"), 4), "-", fmt(dmax / dmin, 4) if dmin and dmax else "n/a")
            if "skipped" in g:
                row("GSD", "-", g["skipped"], "-")
                continue
            row("Cu (-)", fmt(t1.get("Cu"), 3), fmt(g.get("Cu_target"), 3), fmt_ci(g.get("Cu"), g.get("Cu_ci95"), 3))
            row("Cc (-)", fmt(t1.get("Cc"), 3), fmt(g.get("Cc_target"), 3), fmt_ci(g.get("Cc"), g.get("Cc_ci95"), 3))
            for d in ("D10", "D30", "D60"):
                row(f"{d} (mm)", "not printed (params/samples reconstructs the curve)",
                    fmt(tgt.get(f"{d}_mm"), 3), fmt(sim.get(f"{d}_mm"), 3))
            row("largest deviation from the target (% passing)", "-", "-",
                f"{fmt(g.get('max_deviation_percent'), 2)} at {fmt(g.get('max_deviation_sieve_mm'), 3)} mm")
            row("spheres (-)", paper_cell(n_ref), "-", fmt(a.get("n_spheres")))
            row("specimen", paper_cell(edge), "-", e["prov"]["reduction"])
            row("reduction applied", paper_cell(red), e["prov"]["reduction"], e["prov"]["device"])
    blocks = [("p", (ref_value(paper, "figures", "fig1") or "") + " " + (ref_value(paper, "figures", "fig8") or "")),
              ("table", "table1-table", ["sample", "quantity", "paper (Table 1, section 4)",
                                         "ours: target after the profile's reduction", "ours: specimen",
                                         "run", "profile"], rows)]
    _fig(blocks, figures, "fig08_gsd.png", "Figure 8 (ours): percent passing by mass against sieve opening "
         "(mm), specimen with its 95 % grain-bootstrap band, the reduced target, and the paper's sieve curve "
         "(black dash-dot).", "Figure 8 needs a specimen analysis.", "scoria analyze RUN --cmc-edge-fit")
    return blocks


def _repose(paper, reposes, cal, figures):
    ar = scalar(paper, "angle_of_repose_deg", "repose", "sample1")
    pf, pr = ref_entry(paper, "repose", "sweep_mu_f"), ref_entry(paper, "repose", "sweep_mu_r")
    blocks = [("p", " ".join(filter(None, [ref_value(paper, "figures", "fig6"), ref_value(paper, "figures", "fig7")])))]
    from .calibrate import PAPER_CHOICE
    rows = [["measured angle of repose (sample 1)", paper_cell(ar, units="deg"),
             fmt_pm(cal["target_deg"], cal.get("target_sigma_deg"), 3, "deg", "1 sd, the target used")
             if cal else "-", "calibration target", Badge("-")]]
    if cal:
        profiles = sorted({str(r.get("profile") or "unknown") for r in cal["runs"]})
        badge = Badge("+".join(profiles))
        which = f"{len(cal['runs'])} heaps"
        pc = cal["paper_choice"]
        rows.append([f"AR at the paper's (mu_f, mu_r) = {PAPER_CHOICE}", "matches the measured angle (the paper's choice)",
                     f"{fmt(pc['angle_deg'], 3)} ± {1.96 * pc['angle_sd']:.2g} deg (95 %), "
                     + ("consistent" if pc["consistent"] else "NOT consistent") + " with the target", which, badge])
        sw = cal.get("swept") or {}
        rows.append(["swept mu_f / mu_r", f"{paper_cell(pf)} / {paper_cell(pr)}",
                     f"{fmt(min(sw['mu_f']), 2)}-{fmt(max(sw['mu_f']), 2)} / {fmt(min(sw['mu_r']), 2)}-"
                     f"{fmt(max(sw['mu_r']), 2)}" if sw.get("mu_f") else "n/a", which, badge])
        c = cal.get("closest_to_paper")
        rows.append(["closest consistent pair to the paper's", f"{PAPER_CHOICE}",
                     f"mu_f = {c['mu_f']:.2f}, mu_r = {c['mu_r']:.2f}, AR = {c['angle_deg']:.1f} ± "
                     f"{1.96 * c['angle_sd']:.1f} deg (95 %)" if c else "none in the swept range", which, badge])
        rows.append(["tolerance sqrt(sigma^2 + model_sigma^2)", "-", fmt(cal["tolerance_deg"], 3, "deg"), which, badge])
    for e in reposes:
        a = e["analysis"]
        rows.append([f"heap {e['name']}", "-", fmt_ci(a["angle_of_repose_deg"], a.get("angle_of_repose_ci95"), 3, "deg")
                     if a else "not measured", e["name"], Badge(e["prov"]["profile"])])
    blocks.append(("table", "repose-table", ["quantity", "paper", "ours", "runs", "profile"], rows))
    cmd = ("./run_all.sh batch params/batch/repose_sweep_reduced.table && scoria calibrate "
           "runs/repose_sweep_reduced --target 31 --sigma 1.5 --out runs/report/calibration; then "
           "scoria report ... --calibration runs/report/calibration")
    if not cal:
        blocks.append(("missing", "No calibration folder was given: Figures 6, 7 and the calibration map are missing.", cmd))
        return blocks
    blocks.append(("p", str(cal.get("statement", ""))))
    for name, caption in (("calibration_figure6_heaps.png", "Figure 6 (ours): heaps, side view of the exported spheres (m)."),
                          ("calibration_figure7_ar_vs_mu_r.png", "Figure 7 (ours): angle of repose (deg) against mu_r (-), "
                           "mean of seeds with 95 % intervals; grey band: the target and its tolerance."),
                          ("calibration_map.png", "Calibration map (ours): fitted AR(mu_f, mu_r) (deg), the target "
                           "contour (red), the consistent strip (orange), the paper's pair (red star).")):
        _fig(blocks, figures, name, caption, f"{name[12:]} is not in the calibration folder.", cmd)
    return blocks


def _table2(paper, specimens, figures):
    rows = []
    a_ref = ref_entry(paper, "specimen", "cmc_edge_over_dmax")
    for sample, group in _by_sample(paper, specimens):
        t1 = paper["table1"].get(sample, {})
        n_p, nc_p = scalar(paper, "porosity", "specimen", sample), scalar(paper, "coordination_number", "specimen", sample)
        if not group:
            rows.append([sample, fmt(t1.get("Dmax_over_Dmin"), 4), "n/a", fmt(t1.get("Cu"), 3), "n/a",
                         paper_cell(n_p, 2), "no run", paper_cell(nc_p, 3), "no run", paper_cell(a_ref), "n/a", "-",
                         Badge("none")])
        for e in group:
            a = e["analysis"]
            g = a.get("gsd", {})
            rows.append([sample, fmt(t1.get("Dmax_over_Dmin"), 4),
                         fmt(a["dmax"] / a["dmin"], 4) if a.get("dmin") and a.get("dmax") else "n/a",
                         fmt(t1.get("Cu"), 3), fmt(g.get("Cu"), 3) if "skipped" not in g else "n/a",
                         paper_cell(n_p, 2), fmt_ci(a["porosity"], a.get("porosity_ci95"), 4),
                         paper_cell(nc_p, 3), fmt_pm(a.get("coordination_number"), a.get("coordination_number_sigma"), 4),
                         paper_cell(a_ref), fmt(a.get("cmc_edge_over_dmax"), 3), e["name"], Badge(e["prov"]["profile"])])
    blocks = [("p", ref_value(paper, "figures", "table2") or ""),
              ("table", "table2-table", ["sample", "Dmax/Dmin paper", "Dmax/Dmin ours", "Cu paper", "Cu ours",
                                         "n paper", "n ours (MC in the cmc)", "N_c paper", "N_c ours (cmc)",
                                         "cmc a/Dmax paper", "cmc a/Dmax ours", "run", "profile"], rows)]
    sig_ref = ref_entry(paper, "specimen", "sigma_n_negligible_above_over_dmax")
    srows = [[e["name"], fmt(e["analysis"].get("cmc_edge_over_dmax"), 3), fmt(e["analysis"].get("sigma_n_formula"), 3),
              fmt_ci(e["analysis"].get("sigma_n_empirical"), e["analysis"].get("sigma_n_empirical_ci95"), 3)
              + f" ({e['analysis'].get('sigma_n_empirical_n_cubes', 0)} sub-cubes)",
              fmt(e["analysis"].get("representative_a_over_dmax"), 3), paper_cell(sig_ref), Badge(e["prov"]["profile"])]
             for e in specimens]
    blocks += [("p", " ".join(filter(None, [ref_value(paper, "figures", "fig9"), ref_value(paper, "figures", "fig10")]))),
               ("table", "sigma-table", ["run", "cmc a/Dmax", "sigma_n eq. (3) (-)", "sigma_n empirical (-)",
                                         "representative a/Dmax (ours)", "paper", "profile"], srows)]
    cmd = "scoria analyze RUN --cmc-edge-fit (the cmc-size study runs unless --no-sensitivity)"
    _fig(blocks, figures, "fig09_porosity_vs_cmc.png", "Figure 9 (ours): porosity n (-) against cmc edge a / Dmax (-), "
         "Monte Carlo 95 % CI and exact; black: the paper's n and its 12 Dmax cmc.",
         "Figure 9 needs the cmc-size study in the analysis.", cmd)
    _fig(blocks, figures, "fig10_sigma_n_vs_cmc.png", "Figure 10 (ours): sigma_n (-) against a / Dmax (-), eq. (3) "
         "and sub-cube scatter (95 % CI); black: the paper's 10 Dmax.", "Figure 10 needs the cmc-size study.", cmd)
    hrows = []
    for e in specimens:
        h = e["analysis"]["homogeneity"]
        hrows.append([e["name"], fmt_pm(h.get("expected_grains_per_area"), h.get("expected_grains_per_area_sigma"), 3, "1/m^2"),
                      paper_cell(ref_entry(paper, "samples", str(e["sample"]), "expected_grains_per_area"), 3),
                      fmt(h.get("mean_grains_per_area"), 3, "1/m^2"),
                      fmt_pm(h.get("segregation_slope"), h.get("segregation_slope_sigma"), 2, "per Dmin"),
                      fmt_ci(h.get("bottom_top_ratio"), h.get("bottom_top_ratio_ci95"), 3), Badge(e["prov"]["profile"])])
    blocks += [("p", ref_value(paper, "figures", "fig11") or ""),
               ("table", "homogeneity-table", ["run", "expected grains per area (ours)", "paper", "mean intercepted",
                                               "segregation slope", "bottom / top ratio", "profile"], hrows)]
    _fig(blocks, figures, "fig11_homogeneity.png", "Figure 11 (ours): grains intercepted per unit area (1/m^2) "
         "against height z / Dmin (-); dashed: our expected value; black: the paper's (full GSD).",
         "Figure 11 needs a specimen analysis.", "scoria analyze RUN --cmc-edge-fit")
    return blocks


NC_DEFINITIONS = [("coordination_number", "cmc, sphere-sphere contacts"),
                  ("coordination_number_no_rattlers", "cmc, rattlers removed"),
                  ("coordination_number_with_walls", "cmc, with wall contacts"),
                  ("coordination_number_with_walls_no_rattlers", "cmc, with walls, rattlers removed")]


def _gamma_band(g, lo, hi):
    a, v = np.asarray(g["alpha_deg"], float), np.asarray(g["gamma"], float)
    sel = (np.abs(a) >= lo) & (np.abs(a) <= hi)
    return float(v[sel].mean()) if sel.any() else None


def _contacts(paper, specimens, figures):
    rows = []
    for e in specimens:
        a = e["analysis"]
        nc_p = paper_cell(scalar(paper, "coordination_number", "specimen", str(e["sample"])), 3)
        for key, label in NC_DEFINITIONS:
            rows.append([e["name"], label, fmt_pm(a.get(key), a.get(key + "_sigma"), 4), nc_p + " (definition not stated)",
                         Badge(e["prov"]["profile"])])
        whole = a.get("coordination_all") or {}
        rows.append([e["name"], "all spheres", fmt(whole.get("coordination_number"), 4), nc_p, Badge(e["prov"]["profile"])])
        rows.append([e["name"], "rattler fraction (cmc) (-)", fmt(a.get("rattler_fraction"), 3), "-", Badge(e["prov"]["profile"])])
    blocks = [("table", "nc-table", ["run", "N_c definition", "ours (contacts per sphere, ± 1 s.e.)", "paper (Table 2)",
                                     "profile"], rows)]
    iso = ref_entry(paper, "gamma_alpha_isotropic")
    grows = []
    for e in specimens:
        a, g = e["analysis"], e["analysis"]["gamma_alpha"]
        bi = a.get("beta_independence") or {}
        grows.append([e["name"], fmt(_gamma_band(g, 60, 90), 3), fmt(_gamma_band(g, 0, 30), 3), paper_cell(iso),
                      fmt(a.get("vertical_excess"), 3), fmt_ci(a.get("fabric_anisotropy"), a.get("fabric_anisotropy_ci95"), 3),
                      fmt(bi.get("p_value"), 3), fmt(g.get("n_contacts")), Badge(e["prov"]["profile"])])
    blocks += [("p", ref_value(paper, "figures", "fig13") or ""),
               ("table", "gamma-table", ["run", "Gamma, |alpha| 60-90 deg (poles)", "Gamma, |alpha| 0-30 deg",
                                         "isotropic (paper)", "vertical excess", "fabric anisotropy",
                                         "beta-independence p", "contacts", "profile"], grows)]
    _fig(blocks, figures, "fig13_gamma_alpha.png", "Figure 13 (ours): Gamma(alpha) (-) against the contact normal "
         "elevation alpha (deg), ± 1 s.e.; black: isotropic 1/2.", "Figure 13 needs a specimen analysis.",
         "scoria analyze RUN --cmc-edge-fit")
    return blocks


def _psd(paper, specimens, figures):
    rows = []
    for e in specimens:
        a = e["analysis"]
        s = str(e["sample"])
        if "psd_mean_over_dmax" not in a:
            rows.append([e["name"], "not measured", paper_cell(scalar(paper, "psd_mean_over_dmax", "specimen", s), 3),
                         "not measured", "-", "-", Badge(e["prov"]["profile"])])
            continue
        deficit = a.get("intrusion_max_deficit") or {}
        rows.append([e["name"], fmt_ci(a["psd_mean_over_dmax"], a.get("psd_mean_over_dmax_ci95"), 3),
                     paper_cell(scalar(paper, "psd_mean_over_dmax", "specimen", s), 3),
                     fmt_ci(a.get("psd_median_over_dmax"), a.get("psd_median_over_dmax_ci95"), 3),
                     f"{fmt(deficit.get('value'), 3)} at p = {fmt(deficit.get('p'), 3, 'm')}" if deficit else "n/a",
                     fmt(a.get("psd_n_void_points")), Badge(e["prov"]["profile"])])
    blocks = [("p", ref_value(paper, "figures", "fig14") or ""),
              ("table", "psd-table", ["run", "mean pore size / Dmax (ours)", "paper (section 4.4)",
                                      "median pore size / Dmax (ours; the paper gives none)",
                                      "largest (1 - F3V) - intrusion", "void points", "profile"], rows)]
    cmd = "scoria analyze RUN --cmc-edge-fit (PSD on unless --no-psd) or scoria psd RUN --cmc-edge-fit"
    _fig(blocks, figures, "fig14_psd.png", "Figure 14 (ours): F3V(p) (-) against p / Dmax (-), bootstrap band; "
         "dotted: our mean; black: the paper's mean pore sizes.", "Figure 14 needs a PSD in the analysis.", cmd)
    _fig(blocks, figures, "fig14b_intrusion.png", "Intrusion curve (ours): void volume fraction (-) reached from "
         "outside by a sphere of diameter p, against 1 - F3V(p).", "The intrusion curve needs a PSD.", cmd)
    return blocks


def _loop(paper, cmp_, diag, history, figures):
    blocks = []
    cmd = ("scoria compare params/measurements/paper.yaml RUN... --out runs/report/compare --history "
           "runs/report/model_error_history.jsonl")
    if not cmp_:
        blocks.append(("missing", "No comparison was given (--compare).", cmd))
    else:
        meas = str(cmp_.get("measurements") or "")
        against = os.path.basename(meas) or "?"
        is_paper = os.path.abspath(meas) == os.path.abspath(paper["files"]["measurements"] or "") or against == "paper.yaml"
        prof = cmp_.get("profiles") or {}
        verdict = "FAILS" if cmp_.get("fails") else "is consistent with"
        chi = cmp_.get("chi2_per_dof")
        blocks.append(("p", f"Against {against}" + ("" if is_paper else " (NOT the paper's values file)")
                       + f": chi2 = {fmt(cmp_['chi2'], 3)} for {cmp_['dof']} points, chi2/dof = {fmt(chi, 3)}, "
                         f"p = {fmt(cmp_.get('p_value'), 2)}: the model ({cmp_.get('label', '')}) {verdict} "
                         f"the measurements (fails when p < 0.01). Date {cmp_.get('date', '?')}."))
        rows = []
        for r in cmp_["rows"]:
            badges = Badge("+".join(sorted({str(prof.get(x) or "unknown") for x in r.get("runs", [])})) or "unknown")
            if "x" in r:
                res = np.asarray(r["residual"], float)
                w = int(np.argmax(np.abs(res))) if res.size else 0
                rows.append([r["observable"], f"curve, {r['n_points']} points ({r.get('kind') or '-'})",
                             f"chi2 {fmt(r['chi2'], 3)}", f"worst {res[w]:+.2f} at {r['x'][w]:g} {r.get('x_units', '')}"
                             if res.size else "-", ", ".join(r.get("runs", [])), badges])
            else:
                u = r.get("units") if r.get("units") not in ("", "1", None) else ""
                rows.append([r["observable"], fmt_pm(r["measured"], r["sigma_meas"], 4, u, "1 sd") + f" ({r.get('kind') or '-'})",
                             fmt_pm(r["simulated"], r["sigma_sim"], 4, u, "1 sd"), f"{r['residual']:+.2f}",
                             ", ".join(r.get("runs", [])), badges])
        blocks.append(("table", "compare-table", ["observable [test sample]", "measured", "simulated",
                                                  "residual (sigma)", "runs", "profile"], rows))
        for m in cmp_.get("missing_reasons") or []:
            blocks.append(("p", f"not compared: {m['observable']} ({m['reason']})"))
        _fig(blocks, figures, "residuals.png", "Normalised residuals (sim - meas)/sigma (1) of every compared point "
             "against the ±1 and ±2 sigma bands.", "No residual figure (no compared point).", cmd)
    if diag:
        b = diag.get("baseline") or {}
        blocks.append(("p", f"Diagnosis: verdict {diag['verdict']}: {diag.get('message', '')} (baseline chi2/dof "
                            f"{fmt(b.get('chi2_per_dof'), 3)}, p = {fmt(b.get('p_value'), 2)})"))
        rows = [[c["candidate"], f"{c.get('param', '')} = {fmt_pm(c.get('strength'), c.get('strength_sigma'), 4, what='1 sigma')}",
                 "[{:.3g}, {:.3g}]".format(*c["interval"]) if c.get("interval") else "-",
                 "[{:.3g}, {:.3g}]".format(*c["interval_95"]) if c.get("interval_95") else "-",
                 fmt(c.get("chi2_per_dof"), 3), fmt(c.get("p_value"), 2), ", ".join(c.get("fixes", [])) or "-",
                 ", ".join(c.get("worsens", [])) or "-"] for c in diag["candidates"]]
        blocks.append(("table", "diagnosis-table", ["candidate", "fitted strength", "Delta chi2 = 1 interval",
                                                    "95 % interval", "chi2/dof", "p", "fixes", "worsens"], rows))
    else:
        blocks.append(("missing", "No diagnosis was given (--diagnose).",
                       "scoria diagnose MEASUREMENTS --plan DIR ... then scoria diagnose MEASUREMENTS --runs ... --out diagnosis.json"))
    if history:
        rows = [[str(i), rec.get("date", ""), record_label(rec), fmt(rec.get("chi2_per_dof"), 3), str(rec.get("dof", "?")),
                 Badge("+".join(sorted({str(v or "unknown") for v in (rec.get("profiles") or {}).values()})) or "unknown")]
                for i, rec in enumerate(history, 1)]
        blocks.append(("table", "history-table", ["record", "date", "effect set", "chi2/dof", "dof", "profile"], rows))
        _fig(blocks, figures, "history.png", "History (ours): chi2/dof (log) and |normalised residual| (sigma) per "
             "record.", "No history figure.", cmd)
    else:
        blocks.append(("missing", "No history file was given (--history).", cmd))
    return blocks


def build_document(entries, paper, figures, calibration=None, compare=None, diagnosis=None, history=None,
                   command=""):
    """The report as document blocks (:mod:`scoria.document`), in the paper's order."""
    from . import __version__
    specimens = [e for e in entries if e["kind"] == "specimen" and e["analysis"]]
    reposes = [e for e in entries if e["kind"] == "repose"]
    extra = {}
    if calibration:
        extra["calibration heaps"] = {str(r.get("profile") or "unknown") for r in calibration["runs"]}
    if compare:
        extra["comparison runs"] = {str(v or "unknown") for v in compare["profiles"].values()}
    profiles = {e["prov"]["profile"] for e in entries}.union(*extra.values())
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    blocks = [("h", 1, "Discrete modeling of the internal fabric of volcanic scoria: the paper beside our runs", "top"),
              ("p", f"Written by scoria {__version__} on {now}" + (f" with: {command}" if command else "") + ". "
                    "Paper: /work/shared/paper.txt; its values: " + ", ".join(
                        str(v) for v in paper["files"].values() if v) + "."),
              ("nav", SECTIONS)]
    if "paper" not in profiles:
        blocks.append(("banner", "no paper-scale run is included. Every number of ours below comes from the "
                                 f"reduced profile(s) {', '.join(sorted(profiles)) or 'none'} (smaller cube, fines "
                                 "removed, density scaling): compare trends, not values, with the paper."))
    if paper["missing"]:
        blocks.append(("banner", "the paper's values were not all found: " + "; ".join(paper["missing"])))
    builders = {"runs": lambda: _runs_section(entries, extra), "table1": lambda: _table1(paper, specimens, figures),
                "repose": lambda: _repose(paper, reposes, calibration, figures),
                "table2": lambda: _table2(paper, specimens, figures),
                "contacts": lambda: _contacts(paper, specimens, figures),
                "psd": lambda: _psd(paper, specimens, figures),
                "loop": lambda: _loop(paper, compare, diagnosis, history, figures)}
    for anchor, title in SECTIONS:
        blocks.append(("h", 2, title, anchor))
        if anchor not in ("runs", "repose", "loop") and not specimens:
            blocks.append(("missing", "No specimen analysis was given.",
                           "./run_all.sh specimen --sample sample1 --profile quick --out runs/s1 && "
                           "scoria analyze runs/s1 --cmc-edge-fit"))
            continue
        blocks.extend(builders[anchor]())
    return blocks
