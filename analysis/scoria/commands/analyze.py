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
from ..errors import ScoriaInputError
from ..outputs import check_folder, staged_folder

EPILOG = """\
headline values are measured in the central measurement cube (cmc): porosity of the cube,
S3 and coordination of the spheres whose centres lie in it, Gamma(alpha) of the contacts
whose contact point lies in it. Lengths in metres. Example:
  scoria analyze runs/sample1_quick --points 1e7 --seed 1
  scoria analyze finney/ --cmc-centre 0 0 0 --cmc-edge-m 0.02 --no-psd
"""


#: Most pore-size (PSD) points (1e6 take ~1 min on 2 cores; 1e8 would take hours).
MAX_PSD_POINTS = 10 ** 8
#: Peak memory per PSD point: 1.0 kB measured (peak RSS of `scoria psd` at 2e4 and 2e5 points
#: differ by 184 MB), so a request beyond the machine's memory is refused instead of swapping.
PSD_BYTES_PER_POINT = 1000


def psd_points(text):
    """``--psd-points`` / ``scoria psd --points``: a whole number in [1, MAX_PSD_POINTS] whose
    arrays fit in this machine's memory (refused before any work, one line)."""
    import argparse
    n = options.whole(text, 1, MAX_PSD_POINTS)
    mem = _physical_memory()
    if mem and n * PSD_BYTES_PER_POINT > mem:
        raise argparse.ArgumentTypeError(
            f"{text} points need ~{n * PSD_BYTES_PER_POINT / 2**30:.3g} GiB of memory, this machine has "
            f"{mem / 2**30:.3g} GiB: use at most {mem // PSD_BYTES_PER_POINT:.3g}")
    return n


def _physical_memory():
    """Bytes of RAM (None when the platform does not say)."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):
        return None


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



def add_domain_cmc_arguments(p):
    """The domain and cmc options shared by ``scoria analyze`` and ``scoria psd``."""
    size = p.add_mutually_exclusive_group()
    size.add_argument("--cmc-edge", type=options.positive, default=12.0, metavar="A_OVER_DMAX",
                      help="cmc edge in units of Dmax (default 12, as the paper)")
    size.add_argument("--cmc-edge-m", type=options.positive, default=None, metavar="A",
                      help="cmc edge in metres (instead of --cmc-edge)")
    size.add_argument("--cmc-edge-fit", action="store_true",
                      help="the largest cmc that keeps the l = 2 Dmin margin inside the domain "
                           "(for reduced specimens smaller than the paper's 12 Dmax cube)")
    p.add_argument("--cmc-centre", type=options.real, nargs=3, default=None, metavar=("X", "Y", "Z"),
                   help="cmc centre (m); default the centre of the specimen domain")
    p.add_argument("--domain", type=options.real, nargs=6, default=None,
                   metavar=("XMIN", "YMIN", "ZMIN", "XMAX", "YMAX", "ZMAX"),
                   help="specimen domain (m) when meta.yaml has none (default: the spheres' bounding box)")


def load_packing_and_cmc(args, contact_tolerance=None):
    """The packing of ``args.run_dir`` and its cmc from the options of :func:`add_domain_cmc_arguments`."""
    from ..domain import Box, central_cube
    from ..io import check_box, load_packing

    domain = None
    if args.domain is not None:
        try:
            domain = Box(args.domain[:3], args.domain[3:])
        except ValueError as exc:
            raise ScoriaInputError(f"--domain: {exc}") from None
        check_box(domain, "--domain")
    packing = load_packing(args.run_dir, domain=domain, contact_tolerance=contact_tolerance)
    if args.cmc_edge_fit:
        cmc = central_cube(packing, edge="fit", centre=args.cmc_centre)
        if not getattr(args, "quiet", False):
            print(f"cmc edge: largest that fits = {cmc.edge:.4g} m = {cmc.edge / packing.dmax:.3g} Dmax"
                  + (" (below the paper's 12 Dmax: check the cmc-size study, Fig. 9/10)"
                     if cmc.edge < 12 * packing.dmax else ""), file=sys.stderr)
    elif args.cmc_edge_m is not None:
        cmc = central_cube(packing, edge=args.cmc_edge_m, centre=args.cmc_centre)
    else:
        if not args.cmc_edge > 0:
            raise ScoriaInputError(f"--cmc-edge must be > 0, got {args.cmc_edge}")
        cmc = central_cube(packing, edge_over_dmax=args.cmc_edge, centre=args.cmc_centre)
    return packing, cmc

def run(args):
    from ..analyze import analyze, summary_table

    out_dir = args.out or os.path.join(args.run_dir, "analysis")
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
        write_json(os.path.join(tmp, "analysis.json"), _jsonable(res))
    print(summary_table(res))
    print(f"wrote {os.path.join(out_dir, 'analysis.json')}", file=sys.stderr)
    return 0


def _jsonable(obj):
    """NaN / inf -> None and numpy scalars -> Python (JSON has no NaN)."""
    import math

    import numpy as np
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj
