"""`scoria compare MEASUREMENTS RUN_DIR...`: residuals, chi^2/dof, residual figure, history record.

OUT (default ./compare) follows the output-folder rules of :mod:`scoria.outputs`; the history
file is only ever appended to, and only when it is a history file already (or new).
"""
import os

from ..atomic import write_json
from ..compare import append_history, compare, history_record, residual_figure
from ..text import comparison_lines
from ..readings import parse_reading, read_run
from ..runs import load_all
from ..errors import ScoriaInputError
from ._shared import add_only_argument, measurements_of
from ..outputs import check_file, check_folder, default_output, staged_folder


def register(sub):
    p = sub.add_parser("compare", help="compare runs with measurements: residuals, chi2/dof, history")
    p.add_argument("measurements", help="measurements YAML (see scoria.measurements)")
    p.add_argument("run_dirs", nargs="+", metavar="RUN_DIR")
    p.add_argument("--out", default=default_output("compare"),
                   help="folder for compare.json and residuals.png (default ./compare); an existing one "
                        "is replaced only if it is an earlier 'scoria compare' output")
    p.add_argument("--history", default="model_error_history.jsonl",
                   help="history file to append to (default ./model_error_history.jsonl)")
    p.add_argument("--no-history", action="store_true", help="do not append a history record")
    p.add_argument("--reading", type=parse_reading_arg, default=None, metavar="KEY=VALUE",
                   help="read the specimen runs another way before comparing (scoria.readings), e.g. "
                        "reading.contact_tolerance=0.006: contacts counted within that relative gap")
    add_only_argument(p)
    p.set_defaults(func=run)


def parse_reading_arg(text):
    """argparse type of --reading: exit 2 with the one-line reason."""
    import argparse
    try:
        return parse_reading(text)
    except ScoriaInputError as exc:
        raise argparse.ArgumentTypeError(str(exc).split(": ", 1)[-1]) from None


def check_history(path, inputs):
    """Refuse, before any work, a --history that is not a history file (appending would corrupt it)."""
    from ..history import load_history
    check_file(path, inputs, option="--history", owned=lambda p: True, what="history file")
    if os.path.isfile(path) and os.path.getsize(path) > 0:
        load_history(path)          # one line naming the file and line when it is not one


def run(args):
    inputs = [args.measurements, *args.run_dirs]
    check_folder(args.out, "compare", inputs=inputs)                 # before any work
    if not args.no_history:
        check_history(args.history, inputs)
        if os.path.realpath(args.history).startswith(os.path.realpath(args.out) + os.sep):
            raise ScoriaInputError(f"--history {args.history}: lies inside --out {args.out}, "
                                   "which is replaced whole: keep the history outside it")
    obs = measurements_of(args, args.measurements)
    runs = load_all(args.run_dirs)
    if args.reading:
        cache = {}
        runs = [read_run(r, *args.reading, cache) for r in runs]
    result = compare(obs, runs)
    record = history_record(result, runs, args.measurements)
    if args.only:
        record["only"] = args.only             # a selection's chi2 is not the whole file's
    if args.reading:
        record["reading"] = {args.reading[0]: args.reading[1]}
    with staged_folder(args.out, "compare", inputs=inputs) as tmp:
        write_json(os.path.join(tmp, "compare.json"), {**record, "rows": result["rows"],
                   "missing_reasons": result["missing"], "unmeasured": result["unmeasured"],
                   "notes": result["notes"], "localisation": result["localisation"], "fails": result["fails"]})
        if result["rows"]:
            residual_figure(result, os.path.join(tmp, "residuals.png"),
                            title=f"{os.path.basename(args.measurements)} vs simulation")
    for line in comparison_lines(result, args.measurements):
        print(line)
    if not args.no_history:
        append_history(args.history, record)
        print(f"history: appended record to {args.history}")
    print(f"wrote {os.path.join(args.out, 'compare.json')}")
    return 0
