"""`scoria calibrate SWEEP_DIR --target 31 --sigma 1 [--out OUT]`: calibrate (mu_f, mu_r).

Measures every heap of the sweep, groups the runs by (mu_f, mu_r) with their seed scatter,
fits AR(mu_f, mu_r), and writes to OUT (default SWEEP_DIR/calibration): calibration.json,
figure7_ar_vs_mu_r.png, figure6_heaps.png and calibration_map.png (the consistent strip).
OUT follows the output-folder rules of :mod:`scoria.outputs`.
"""
import argparse
import os

from .. import options
from ..atomic import write_json


def _angle(text):
    """An angle of repose in degrees: a finite number in [0, 90]."""
    v = options.real(text)
    if not 0.0 <= v <= 90.0:
        raise argparse.ArgumentTypeError(f"must be an angle in [0, 90] deg, got {text!r}")
    return v


def register(sub):
    p = sub.add_parser("calibrate", help="fit AR(mu_f, mu_r) to a repose sweep and find the pairs matching a target angle")
    p.add_argument("sweep_dir", help="folder of repose run folders (e.g. runs/repose_sweep)")
    p.add_argument("--target", type=_angle, default=31.0, help="measured angle of repose, deg (default 31, sample 1)")
    p.add_argument("--sigma", type=options.positive, default=1.0, help="its standard uncertainty, deg, > 0 (default 1)")
    p.add_argument("--out", help="output folder (default SWEEP_DIR/calibration); an existing one is replaced "
                                 "only if it is an earlier 'scoria calibrate' output")
    p.set_defaults(func=run)


def format_report(cal):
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


def run(args):
    from ..calibrate import calibrate, plot_figure6, plot_figure7, plot_map, public
    from ..outputs import check_folder, staged_folder
    out = args.out or os.path.join(args.sweep_dir, "calibration")
    check_folder(out, "calibrate", inputs=[args.sweep_dir])            # before any work
    cal = calibrate(args.sweep_dir, args.target, args.sigma)
    name = os.path.basename(os.path.normpath(os.path.abspath(args.sweep_dir)))
    samples = ", ".join(sorted({str(r.get("sample")) for r in cal["runs"]}))
    which = f"sweep {name}, {samples}, {len(cal['runs'])} runs"
    with staged_folder(out, "calibrate", inputs=[args.sweep_dir]) as tmp:
        plot_figure7(cal, os.path.join(tmp, "figure7_ar_vs_mu_r.png"),
                     title=f"Figure 7 ({which}):\nAR vs mu_r, mean of seeds +- 95 %; lines: fitted surface")
        plot_map(cal, os.path.join(tmp, "calibration_map.png"),
                 title=f"fitted AR(mu_f, mu_r) (deg), {which}\n"
                       f"consistent set = a strip, not a point: AR alone cannot separate mu_f and mu_r")
        plot_figure6(cal, os.path.join(tmp, "figure6_heaps.png"),
                     title=f"Figure 6 ({which}):\nheaps, side view of the exported spheres (first seed per cell)")
        write_json(os.path.join(tmp, "calibration.json"), public(cal))
    print(format_report(cal))
    print(f"wrote {out}/calibration.json, figure7_ar_vs_mu_r.png, figure6_heaps.png, calibration_map.png")
    return 0
