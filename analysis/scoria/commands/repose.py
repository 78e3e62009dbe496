"""`scoria repose RUN_DIR [--out OUT]`: angle of repose of an exported heap.

Writes ``OUT/analysis.json`` and ``OUT/heap.png`` (side view with the measured profile and
the reported cone; default ``OUT = RUN_DIR/repose``, its own folder: the
``scoria analyze`` result in ``RUN_DIR/analysis`` is never touched) with the contract fields
``angle_of_repose_deg``, ``angle_of_repose_ci95``, ``angle_of_repose_methods``,
``heap_height``, ``heap_base_diameter`` and the per-sector angles (see :mod:`scoria.repose`),
and prints a table with uncertainties and units. A run whose meta.yaml says ``kind: specimen``
is refused (exit 2): a box of grains has no angle of repose.
"""
import os

from ..atomic import write_json
from ..options import bounded_whole
from ..text import repose_table

#: Most azimuthal sectors: more than one per degree leaves the cells empty.
MAX_SECTORS = 360


def register(sub):
    p = sub.add_parser("repose", help="angle of repose of a heap (cone fit, atan(2H/D), sectors)",
                       description=__doc__.split("\n\n")[1] if __doc__ else None)
    p.add_argument("run_dir", help="export folder of a repose run (spheres.txt, meta.yaml with kind: repose)")
    p.add_argument("--out", help="output folder (default RUN_DIR/repose); an existing one is replaced only "
                                 "if it is an earlier 'scoria repose' output")
    p.add_argument("--sectors", type=bounded_whole(1, MAX_SECTORS), default=8,
                   help=f"azimuthal sectors, 1..{MAX_SECTORS} (default 8)")
    p.set_defaults(func=run)


def run(args):
    from ..io import read_meta
    from ..outputs import check_folder, default_output, staged_folder
    from ..repose import check_heap, measure_run
    out = args.out or default_output("repose", args.run_dir)
    check_folder(out, "repose", inputs=[args.run_dir])                 # before any work
    meta_path = os.path.join(args.run_dir, "meta.yaml")
    check_heap(read_meta(meta_path), meta_path)
    from ..io import read_spheres
    from ..repose import plot_heap
    centres, radii = read_spheres(os.path.join(args.run_dir, "spheres.txt"))    # once: angle and figure
    res = measure_run(args.run_dir, n_sectors=args.sectors, spheres=(centres, radii))
    with staged_folder(out, "repose", inputs=[args.run_dir]) as tmp:
        write_json(os.path.join(tmp, "analysis.json"), res)
        plot_heap(centres, radii, res, os.path.join(tmp, "heap.png"),
                  title=f"{res['name']}: sample {res.get('sample')}, {res['n_grains']} grains, angle of "
                        f"repose {res['angle_of_repose_deg']:.1f} deg; side view")
    print(repose_table(res))
    print(f"wrote {os.path.join(out, 'analysis.json')} and heap.png")
    return 0
