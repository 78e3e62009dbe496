"""`scoria psd RUN_DIR`: pore size distribution F3V(p) and intrusion curve of a run.

Writes OUT_DIR/analysis.json (atomically) with the ``psd`` fields of docs/contracts.md and
the figures psd_F3V.png, psd_f3V.png, psd_gsd.png. The domain / cmc options mean the same
as in ``scoria analyze``. OUT_DIR follows the output-folder rules of :mod:`scoria.outputs`.
"""
import os
import sys

from .. import options
from ._shared import MAX_PSD_POINTS, psd_points

EPILOG = """\
P(x) is the diameter of the largest void ball containing the void point x (all spheres are
solid, also outside the cmc); F3V(p) = Prob(P <= p). Lengths in metres. Example:
  scoria psd runs/sample1_quick --points 1e5 --out runs/sample1_quick/psd
"""


def register(sub):
    import argparse
    from ._shared import add_domain_cmc_arguments
    p = sub.add_parser("psd", help="pore size distribution F3V(p), f3V(p) and mercury-intrusion curve",
                       description="Pore size distribution (paper 4.4) of an exported specimen in its cmc.",
                       epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run_dir", metavar="RUN_DIR", help="export folder (needs spheres.txt)")
    p.add_argument("--points", type=psd_points, default=100_000, metavar="N",
                   help=f"void points of the Monte Carlo sample (default 1e5; at most {MAX_PSD_POINTS:.0e} "
                        "and what the memory holds, ~1 kB a point)")
    p.add_argument("--seed", type=options.seed, default=0, metavar="S", help="random seed, >= 0 (default 0)")
    add_domain_cmc_arguments(p)
    p.add_argument("--out", default=None, metavar="OUT_DIR",
                   help="output folder (default RUN_DIR/psd); an existing one is replaced only if it "
                        "is an earlier 'scoria psd' output")
    p.add_argument("--no-figures", action="store_true", help="write analysis.json only")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    p.set_defaults(func=run)


def run(args):
    from ..atomic import write_json
    from ..psd import analyze_psd
    from ..outputs import check_folder, default_output, staged_folder
    from ..atomic import jsonable
    from ._shared import load_packing_and_cmc

    out_dir = args.out or default_output("psd", args.run_dir)
    check_folder(out_dir, "psd", inputs=[args.run_dir])            # before any work
    packing, cmc = load_packing_and_cmc(args)
    with staged_folder(out_dir, "psd", inputs=[args.run_dir]) as tmp:
        res = analyze_psd(packing, cmc, n_points=args.points, seed=args.seed,
                          out_dir=None if args.no_figures else tmp, progress=not args.quiet,
                          label=f"{packing.name}" + (f" ({packing.sample})" if packing.sample else ""))
        res.update({"run": packing.name, "sample": packing.sample, "cmc_edge": cmc.edge,
                    "cmc_centre": cmc.centre.tolist(), "cmc_edge_over_dmax": cmc.edge / packing.dmax,
                    "seed": args.seed})
        write_json(os.path.join(tmp, "analysis.json"), jsonable(res))
    lo, hi = res["psd_mean_over_dmax_ci95"]
    print(f"mean pore diameter   {res['psd_mean']:.4g} m = {res['psd_mean_over_dmax']:.3g} Dmax "
          f"(95 % CI {lo:.3g}..{hi:.3g})")
    lo, hi = res["psd_median_over_dmax_ci95"]
    print(f"median pore diameter {res['psd_median']:.4g} m = {res['psd_median_over_dmax']:.3g} Dmax "
          f"(95 % CI {lo:.3g}..{hi:.3g})")
    d = res["intrusion_max_deficit"]
    print(f"intrusion deficit    max (1 - F3V) - intrusion = {d['value']:.3g} at p = {d['p']:.4g} m")
    print(f"void points          {res['psd_n_void_points']} (porosity {res['psd_porosity']:.4f})")
    for w in res["psd_warnings"]:
        print(f"warning: {w}", file=sys.stderr)
    print(f"wrote {os.path.join(out_dir, 'analysis.json')}", file=sys.stderr)
    return 0
