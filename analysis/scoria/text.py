"""Text renderings of the analysis results for the terminal: one layer for every command.

The library modules compute and return plain dicts (the contract fields of docs/contracts.md);
the commands print what these functions make of them. Each takes a result dict (or a list of
them) and returns a string or a list of lines; none reads or writes a file.

>>> history_summary([{'chi2_per_dof': 1.5, 'dof': 2, 'label': 'paper'}])[0].split()[:4]
['1', 'chi2/dof', '=', '1.5']
"""
import numpy as np

from .compare import P_FAIL, effects_label
from .compare import record_label
from .diagnose import P_ACCEPT


def _value_pm(v, s, units):
    u = "" if units in ("", "1") else f" {units}"
    return f"{v:.4g} ± {s:.2g}{u}"


def _value_ci(v, ci=None, digits=4):
    if v is None:
        return "n/a"
    s = f"{v:.{digits}g}"
    return s + (f" [{ci[0]:.{digits}g}, {ci[1]:.{digits}g}]" if ci else "")


def analysis_summary(res):
    """A short text table of the headline values with uncertainties and units."""
    def ci(key):
        v = res.get(key + "_ci95")
        return f" [{v[0]:.4f}, {v[1]:.4f}]" if v else ""

    lines = [f"sample {res.get('sample') or '-'}  run {res['name']}: {res['n_spheres']} spheres, "
             f"{res['n_contacts']} contacts{' (inferred, tol %g)' % res['contact_tolerance'] if res['contacts_inferred'] else ''}",
             f"  cmc edge a            {res['cmc_edge']:.4g} m = {res['cmc_edge_over_dmax']:.3g} Dmax "
             f"({res['n_spheres_in_cmc']} sphere centres)",
             f"  porosity n (MC)       {res['porosity']:.4f} +- {res['porosity_sigma']:.4f} (95 % CI{ci('porosity')}, "
             f"{res['porosity_n_points']:.3g} points)",
             f"  porosity n (exact)    {res['porosity_exact']:.4f}  (overlap-corrected "
             f"{res['porosity_exact_overlap_corrected']:.4f})",
             f"  S3                    {res['S3']:.4g} 1/m"]
    if res.get("sigma_n_formula") is not None:
        lines.append(f"  sigma_n (eq. 3)       {res['sigma_n_formula']:.3g}")
    if res.get("sigma_n_empirical") is not None:
        lo, hi = res["sigma_n_empirical_ci95"]
        lines.append(f"  sigma_n (sub-cubes)   {res['sigma_n_empirical']:.3g} (95 % CI [{lo:.3g}, {hi:.3g}], "
                     f"{res['sigma_n_empirical_n_cubes']} cubes)")
    else:
        lines.append(f"  sigma_n (sub-cubes)   n/a ({res['sigma_n_empirical_n_cubes']} cube(s) fit)")

    def nc(key, label):
        v, s = res.get(key), res.get(key + "_sigma")
        if v is not None:
            lines.append(f"  {label:<21} {v:.3f}" + (f" +- {s:.3f}" if s else "") + " contacts/sphere")
    nc("coordination_number", "N_c (cmc)")
    nc("coordination_number_no_rattlers", "N_c no rattlers")
    if res.get("n_wall_contacts"):
        nc("coordination_number_with_walls", "N_c with walls")
        nc("coordination_number_with_walls_no_rattlers", "N_c walls, no rattl.")
    lines.append(f"  N_c all spheres       {res['coordination_all']['coordination_number']:.3f}")
    lo, hi = res.get("fabric_anisotropy_ci95") or (float("nan"), float("nan"))
    lines.append(f"  fabric anisotropy     {res['fabric_anisotropy']:.3f} (95 % CI [{lo:.3f}, {hi:.3f}]), "
                 f"vertical excess {res['vertical_excess']:+.3f}")
    bi = res["beta_independence"]
    if bi.get("p_value") is not None:
        lines.append(f"  beta-independence     chi2 = {bi['chi2']:.1f} (dof {bi['dof']}), p = {bi['p_value']:.3g}")
    h = res["homogeneity"]
    if h.get("expected_grains_per_area") is not None:
        sig = h.get("expected_grains_per_area_sigma")
        lines.append(f"  grains per area       expected {h['expected_grains_per_area']:.3g}"
                     + (f" +- {sig:.2g}" if sig else "") + " 1/m^2")
    if h.get("segregation_slope") is not None:
        lines.append(f"  segregation slope     {h['segregation_slope']:+.2e} +- {h['segregation_slope_sigma']:.1e} per Dmin")
    if h.get("bottom_top_ratio") is not None:
        ci95 = h.get("bottom_top_ratio_ci95") or [float("nan")] * 2
        lines.append(f"  bottom/top ratio      {h['bottom_top_ratio']:.3f} (95 % CI [{ci95[0]:.3f}, {ci95[1]:.3f}])")
    g = res["gsd"]
    if "skipped" in g:
        lines.append(f"  GSD                   {g['skipped']}")
    else:
        cu_ci = g.get("Cu_ci95") or [float("nan")] * 2
        lines.append(f"  GSD                   Cu {g['Cu'] or float('nan'):.2f} [{cu_ci[0]:.2f}, {cu_ci[1]:.2f}] "
                     f"(target {g['Cu_target'] or float('nan'):.2f}), "
                     f"Cc {g['Cc'] or float('nan'):.2f} (target {g['Cc_target'] or float('nan'):.2f}), "
                     f"max deviation {g['max_deviation_percent']:.1f} % at {g['max_deviation_sieve_mm']:g} mm")
    if res.get("representative_a_over_dmax") is not None:
        lines.append(f"  representative cmc    a >= {res['representative_a_over_dmax']:g} Dmax")
    if "psd_mean_over_dmax" in res:
        lines.append(f"  mean pore size        {res['psd_mean_over_dmax']:.3g} Dmax")
    return "\n".join(lines)


def comparison_lines(result, measurements_path=""):
    """The comparison as text lines for the terminal."""
    lines = [f"model: {effects_label(result['effects'])}; runs: {', '.join(result['runs'])}",
             f"{'observable':<44} {'measured':>22} {'simulated':>22} {'residual':>9}"]
    for r in result["rows"]:
        if "x" in r:
            rr = np.asarray(r["residual"])
            worst = int(np.argmax(np.abs(rr)))
            lines.append(f"{r['observable']:<44} {'curve, ' + str(r['n_points']) + ' points':>22} "
                         f"{'chi2 ' + format(r['chi2'], '.3g'):>22} {rr[worst]:>+9.2f}  "
                         f"(worst at {r['x'][worst]:g} {r['x_units']})")
            lines.extend("    " + s for s in r["localisation"])
        else:
            lines.append(f"{r['observable']:<44} {_value_pm(r['measured'], r['sigma_meas'], r['units']):>22} "
                         f"{_value_pm(r['simulated'], r['sigma_sim'], r['units']):>22} {r['residual']:>+9.2f}")
        if r["n_runs"] >= 1:
            lines.append(f"    simulated sigma: {r['sim_sigma_source']} ({r['n_runs']} run(s))")
    for m in result["missing"]:
        lines.append(f"no simulation counterpart: {m['observable']} ({m['reason']})")
    if result["unmeasured"]:
        lines.append("simulated but not measured: " + ", ".join(result["unmeasured"]))
    lines.extend("note: " + n for n in result["notes"])
    verdict = ("the model FAILS to reproduce the measurements" if result["fails"]
               else "the model is consistent with the measurements")
    lines.append(f"chi2 = {result['chi2']:.3g} for {result['dof']} points, chi2/dof = "
                 f"{result['chi2_per_dof']:.3g}, p = {result['p_value']:.2g}: {verdict} "
                 f"(fails when p < {P_FAIL})" + (f" [{measurements_path}]" if measurements_path else ""))
    return lines


def diagnosis_lines(result):
    """The diagnosis as a table for the terminal."""
    b = result["baseline"]
    lines = [f"baseline: chi2 = {b['chi2']:.3g} for {b['dof']} points, chi2/dof = {b['chi2_per_dof']:.3g},"
             f" p = {b['p_value']:.2g} ({'acceptable' if b['acceptable'] else 'FAILS'}; threshold p >= {P_ACCEPT})",
             f"{'candidate':<22} {'best chi2/dof':>13} {'p':>8} {'explained':>9} {'fitted strength (1 sigma)':>34}"
             f" {'95 % interval':>16}  fixes / worsens"]
    for r in result["candidates"]:
        edge = (" (edge of the searched range)" if r["at_edge"] else "") + (
            " (extrapolated beyond the plan's strengths)" if r.get("extrapolated") else "") + (
            " (Delta chi2 = 1 set not connected: envelope)" if r.get("disjoint") else "")
        if r.get("kind") == "categorical":
            fitted = f"{'(a choice: judged at its level)':>34} {'-':>16}"
        else:
            fitted = (f"{r['strength']:>14.4g} ± {r['strength_sigma']:<8.2g}"
                      f"[{r['interval'][0]:.3g}, {r['interval'][1]:.3g}]{edge} "
                      + (f"[{r['interval_95'][0]:.3g}, {r['interval_95'][1]:.3g}]"
                         + (" (edge)" if r.get("at_edge_95") else "") if "interval_95" in r else ""))
        lines.append(f"{r['candidate']:<22} {r['chi2_per_dof']:>13.3g} {r['p_value']:>8.2g} "
                     f"{100 * r['explained']:>8.0f}% " + fitted
                     + f"  fixes: {', '.join(r['fixes']) or '-'}; worsens: {', '.join(r['worsens']) or '-'}")
        if len(r.get("evidence") or []) > 1:
            lines.append("    evidence by test (chi2 baseline -> candidate): " + "; ".join(
                f"{e['test']} {e['sample']} {e['chi2_baseline']:.3g} -> {e['chi2_candidate']:.3g}"
                for e in r["evidence"]) + (f"; carried by {r['carried_by']}" if r.get("carried_by") else ""))
    lines.extend(f"warning: {w}" for w in result.get("warnings", []))
    lines.append(f"verdict: {result['verdict']}: {result['message']}")
    pairs = result.get("pairs") or []
    if pairs:
        lines.append(f"two changes together (additive, scoria.pairs; dof {pairs[0]['dof']}), best {min(3, len(pairs))} "
                     f"of {len(pairs)}:")
        for r in pairs[:3]:
            lines.append(f"  {' + '.join(r['candidates']):<60} chi2/dof {r['chi2_per_dof']:>7.3g}  p {r['p_value']:>7.2g}"
                         "  strengths " + ", ".join(f"{s:.4g} [{iv[0]:.3g}, {iv[1]:.3g}]"
                                                    for s, iv in zip(r["strengths"], r["interval_95"])))
        lines.append(f"pair verdict: {result['pair_verdict']}: {result['pair_message']}")
    return lines


def history_summary(records):
    """One text line per record: number, date, effect set, chi^2/dof."""
    out = []
    for i, rec in enumerate(records, 1):
        c = rec["chi2_per_dof"]
        out.append(f"{i:>3}  {rec.get('date', ''):<25} chi2/dof = "
                   f"{'n/a' if c is None else format(c, '.3g'):>8} (dof {rec.get('dof', '?')})  "
                   f"{record_label(rec)}  runs: {', '.join(rec.get('runs', [])[:4])}")
    return out


def calibration_report(cal):
    lines = [f"{'mu_f':>5} {'mu_r':>5} {'seeds':>5} {'AR (deg)':>9} {'+-95%':>6} {'resid':>6}"]
    for c in cal["cells"]:
        lines.append(f"{c['mu_f']:5.2f} {c['mu_r']:5.2f} {c['n_seeds']:5d} {c['angle_deg']:9.2f} "
                     f"{1.96 * c['angle_sigma']:6.2f} {c['surface_residual_deg']:6.2f}")
    s = cal["surface"]
    lines.append(f"surface: {s['kind']}: {s['formula']} (deg); residual standard error "
                 f"{s['residual_standard_error_deg']:.2f} deg, dof {s['dof']}")
    lines.append(f"target {cal['target_deg']:g} +- {cal['target_sigma_deg']:g} deg; tolerance "
                 f"sqrt(sigma^2 + model_sigma^2) = {cal['tolerance_deg']:.2f} deg")
    p = cal["paper_choice"]
    lines.append(f"paper's pair (0.7, 0.6): AR = {p['angle_deg']:.1f} +- {1.96 * p['angle_sd']:.1f} deg "
                 f"(95 %), {'consistent' if p['consistent'] else 'NOT consistent'} with the target")
    c = cal["closest_to_paper"]
    if c:
        lines.append(f"closest consistent pair to (0.7, 0.6): mu_f = {c['mu_f']:.2f}, mu_r = {c['mu_r']:.2f} "
                     f"(AR = {c['angle_deg']:.1f} +- {1.96 * c['angle_sd']:.1f} deg; dAR/dmu_f = "
                     f"{c['dAR_dmu_f_deg']:.1f}, dAR/dmu_r = {c['dAR_dmu_r_deg']:.1f} deg per unit)")
    for b in cal["consistent_band"][::max(1, len(cal["consistent_band"]) // 8)]:
        lines.append(f"  consistent: mu_f = {b['mu_f']:.2f}: mu_r in [{b['mu_r_min']:.2f}, {b['mu_r_max']:.2f}]")
    lines.append(cal["statement"])
    for e in cal["excluded"]:
        lines.append(f"excluded {e['run_dir']}: {e['reason']}")
    return "\n".join(lines)


def report_table(results):
    rows = [("run", lambda r: r["name"]), ("sample", lambda r: str(r.get("sample") or "-")),
            ("porosity n (95 % CI)", lambda r: _value_ci(r["porosity"], r.get("porosity_ci95"))),
            ("porosity exact", lambda r: _value_ci(r.get("porosity_exact"))),
            ("S3 (1/m)", lambda r: _value_ci(r.get("S3"))),
            ("sigma_n eq. 3", lambda r: _value_ci(r.get("sigma_n_formula"), digits=3)),
            ("N_c cmc (+- s.e.)", lambda r: _value_ci(r.get("coordination_number"), digits=4)
             + (f" +- {r['coordination_number_sigma']:.2g}" if r.get("coordination_number_sigma") else "")),
            ("N_c no rattlers", lambda r: _value_ci(r.get("coordination_number_no_rattlers"))),
            ("fabric anisotropy (95 % CI)", lambda r: _value_ci(r.get("fabric_anisotropy"),
                                                         r.get("fabric_anisotropy_ci95"), 3)),
            ("grains/area expected (1/m^2)", lambda r: _value_ci(r["homogeneity"].get("expected_grains_per_area"), digits=3)),
            ("bottom/top ratio (95 % CI)", lambda r: _value_ci(r["homogeneity"].get("bottom_top_ratio"),
                                                        r["homogeneity"].get("bottom_top_ratio_ci95"), 3))]
    width = max(len(n) for n, _ in rows)
    return "\n".join(f"{name:<{width}}  " + "  |  ".join(get(r) for r in results) for name, get in rows)


def repose_table(res):
    """Human-readable table of a :func:`scoria.repose.angle_of_repose` result."""
    m, ci = res["angle_of_repose_methods"], res["angle_of_repose_methods_ci95"]
    lines = [f"angle of repose of {res.get('name', '?')} (sample {res.get('sample')}, "
             f"{res['n_grains']} grains, {res['n_surface_points']} surface points in the fit)"]
    lines.append(f"  {'method':<18}{'angle (deg)':>12}   95 % interval (deg)")
    for key, label in (("cone_fit", "cone fit (a)"), ("height_diameter", "atan(2H/D) (b)"),
                       ("sector_mean", "sector mean")):
        v, c = m.get(key), ci.get(key)
        iv = f"[{c[0]:.1f}, {c[1]:.1f}]" if c else "-"
        lines.append(f"  {label:<18}{'-' if v is None else format(v, '.1f'):>12}   {iv}")
    lines.append(f"  reported: {res['angle_of_repose_deg']:.1f} deg, 95 % CI "
                 f"[{res['angle_of_repose_ci95'][0]:.1f}, {res['angle_of_repose_ci95'][1]:.1f}] deg "
                 f"(fit +- {res['cone_fit']['ci95_half_width_fit']:.2f}, sectors +- "
                 f"{res['cone_fit']['ci95_half_width_sectors']:.2f}, in quadrature)")
    lines.append(f"  heap height H = {1e3 * res['heap_height']:.1f} +- {0.5e3 * res['ring_width']:.1f} mm, "
                 f"base diameter D = {1e3 * res['heap_base_diameter']:.1f} +- {1e3 * res['ring_width']:.1f} mm "
                 f"(D at {1e3 * res['reference_height']:.1f} mm above the floor)")
    if "height_retained" in res:
        lines.append(f"  height retained H / fill height = {res['height_retained']:.3f} "
                     f"(fill {1e3 * res['fill_height']:.1f} mm)")
    if res.get("column_stood"):
        lines.append("  the column STOOD after the lift (it kept >= 90 % of its height): no heap formed, "
                     "so the cone fit above is not an angle of repose; height_retained is the observable")
    secs = [s for s in res["sectors"] if s["angle_deg"] is not None]
    if secs:
        lines.append("  per sector (azimuth deg: angle deg): " + ", ".join(
            f"{s['azimuth_deg'][0]:.0f}..{s['azimuth_deg'][1]:.0f}: {s['angle_deg']:.1f}" for s in secs))
        if res.get("sector_scatter_sd_deg") is not None:
            lines.append(f"  sector scatter sd = {res['sector_scatter_sd_deg']:.2f} deg")
    return "\n".join(lines)
