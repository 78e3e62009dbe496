"""Helpers shared by the commands (private: the commands re-use them, users do not).

The domain and cmc options of ``analyze`` and ``psd`` and the packing they select, the PSD point
count with its memory cap (JSON-safe conversion of results is scoria.atomic.jsonable).

>>> psd_points("1e5")
100000
"""
import os
import sys

from .. import options
from ..errors import ScoriaInputError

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

def add_only_argument(p):
    """``--only NAME,...``: use these observables of the measurements file (compare, diagnose)."""
    p.add_argument("--only", type=lambda t: [n.strip() for n in t.split(",") if n.strip()], default=None,
                   metavar="NAME,...", help="use only these observables of the measurements file, every "
                   "test and sample (e.g. porosity,coordination_number,angle_of_repose_deg)")


def measurements_of(args, path):
    """The measurements file's observables, restricted by ``--only`` when given."""
    from ..measurements import load_measurements, select
    obs = load_measurements(path)
    return select(obs, args.only, path) if args.only else obs
