"""`scoria analyze RUN_DIR`: every fabric measure of one specimen -> analysis.json + figures.

Output goes to a temporary folder next to OUT_DIR, renamed onto OUT_DIR only when complete,
so an interrupted or failing run leaves no partial output. An existing OUT_DIR is replaced only
when it is a previous ``scoria analyze`` output (see :mod:`scoria.outputs`); that is checked,
with every option, before anything is loaded.
"""
import os
import sys

from .. import options
from ..atomic import write_json
from ..outputs import check_folder, default_output, staged_folder
from ..atomic import jsonable
from ._shared import MAX_PSD_POINTS, PSD_BYTES_PER_POINT, add_domain_cmc_arguments, load_packing_and_cmc, psd_points  # noqa: F401

EPILOG = """\
headline values are measured in the central measurement cube (cmc): porosity of the cube,
S3 and coordination of the spheres whose centres lie in it, Gamma(alpha) of the contacts
whose contact point lies in it. Lengths in metres. Example:
  scoria analyze runs/sample1_quick --points 1e7 --seed 1
  scoria analyze finney/ --cmc-centre 0 0 0 --cmc-edge-m 0.02 --no-psd
"""


def register(sub):
    import argparse
    p = sub.add_parser(
        "analyze", help="porosity, S3, sigma_n, homogeneity, coordination, Gamma(alpha), GSD of a run",
        description="Analyse an exported specimen folder (spheres.txt, optionally contacts.csv, "
                    "wall_contacts.csv, meta.yaml) and write OUT_DIR/analysis.json and the figures "
                    "(Fig. 8, 9, 10, 11, 13 of the paper).",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run_dir", metavar="RUN_DIR", help="export folder (needs spheres.txt)")
    p.add_argument("--points", type=options.count, default=10_000_000, metavar="N",
                   help="Monte Carlo points for the cmc porosity (default 1e7, as the paper; "
                        f"at most {options.MAX_MC_POINTS:.0e})")
    p.add_argument("--seed", type=options.seed, default=0, metavar="S",
                   help="random seed (>= 0) of every Monte Carlo step (default 0)")
    add_domain_cmc_arguments(p)
    p.add_argument("--contact-tolerance", type=options.non_negative, default=None, metavar="T",
                   help="relative gap tolerance for inferring contacts when there is no contacts.csv: "
                        "touching if distance <= (1+T)(r1+r2) (default 0.01)")
    p.add_argument("--out", default=None, metavar="OUT_DIR",
                   help="output folder (default RUN_DIR/analysis); an existing one is replaced only "
                        "if it is an earlier 'scoria analyze' output (docs/contracts.md)")
    p.add_argument("--no-psd", action="store_true", help="skip the pore size distribution (scoria.psd)")
    p.add_argument("--psd-points", type=psd_points, default=100_000, metavar="N",
                   help=f"Monte Carlo points of the pore size distribution (default 1e5, at most "
                        f"{MAX_PSD_POINTS:.0e} and what the memory holds)")
    p.add_argument("--sensitivity-points", type=options.count, default=1_000_000, metavar="N",
                   help="Monte Carlo points per cube size in the cmc-size study of Fig. 9/10 (default 1e6)")
    p.add_argument("--no-sensitivity", action="store_true", help="skip the cmc-size study (Fig. 9/10)")
    p.add_argument("--no-figures", action="store_true", help="write analysis.json only")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    p.set_defaults(func=run)



def run(args):
    from ..analyze import analyze
    from ..text import analysis_summary

    out_dir = args.out or default_output("analyze", args.run_dir)
    check_folder(out_dir, "analyze", inputs=[args.run_dir])       # before any work
    packing, cmc = load_packing_and_cmc(args, contact_tolerance=args.contact_tolerance)
    with staged_folder(out_dir, "analyze", inputs=[args.run_dir]) as tmp:
        res = analyze(packing, cmc, n_points=args.points, seed=args.seed, progress=not args.quiet,
                      sensitivity=not args.no_sensitivity, sensitivity_points=args.sensitivity_points,
                      psd=not args.no_psd, psd_points=args.psd_points, out_dir=tmp)
        res["seed"] = args.seed
        if not args.no_figures:
            from ..figures import draw_all
            res["figures"] = [os.path.basename(p) for p in draw_all([res], tmp)]
        write_json(os.path.join(tmp, "analysis.json"), jsonable(res))
    print(analysis_summary(res))
    print(f"wrote {os.path.join(out_dir, 'analysis.json')}", file=sys.stderr)
    return 0


