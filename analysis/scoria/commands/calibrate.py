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
from ..text import calibration_report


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


def run(args):
    from ..calibrate import calibrate, plot_figure6, plot_figure7, plot_map, public
    from ..outputs import check_folder, default_output, staged_folder
    out = args.out or default_output("calibrate", args.sweep_dir)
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
    print(calibration_report(cal))
    print(f"wrote {out}/calibration.json, figure7_ar_vs_mu_r.png, figure6_heaps.png, calibration_map.png")
    return 0
