"""`scoria report INPUT... --out OUT`: the paper's tables and figures beside ours, as one page.

Reads run folders, analysis folders or analysis.json files (both samples, specimens and heaps),
and optionally a `scoria calibrate` folder, a `scoria compare` output, a `scoria diagnose` JSON
and a history file; draws the shared figures (Fig. 8, 9, 10, 11, 13, 14 with the paper's values
as reference marks), writes OUT/report.html (self-contained: inline style, images beside it) and
OUT/report.md (the same content), and prints the side-by-side table. Every input is checked
before anything is written (one line naming a bad one, exit 2); OUT follows the output-folder
rules of :mod:`scoria.outputs`.
"""
import os
import shutil
import sys

from ..paper import MEASUREMENTS, REFERENCE
from ..text import report_table

#: Figures of a `scoria calibrate` folder and their names in the report.
CALIBRATION_FIGURES = {"figure6_heaps.png": "calibration_figure6_heaps.png",
                       "figure7_ar_vs_mu_r.png": "calibration_figure7_ar_vs_mu_r.png",
                       "calibration_map.png": "calibration_map.png"}
TITLE = "scoria report: the paper beside our runs"


def register(sub):
    p = sub.add_parser(
        "report", help="one HTML + Markdown page: the paper's tables and figures beside ours, from run and analysis folders",
        description="Read the analysis of each INPUT (run folder, analysis folder or analysis.json) and the "
                    "optional calibration, comparison, diagnosis and history; draw them together on the paper's "
                    "figures and write OUT/report.html and OUT/report.md in the paper's order, every number "
                    "labelled with the run and profile it came from; print a side-by-side table.")
    p.add_argument("inputs", nargs="+", metavar="INPUT",
                   help="run folders (meta.yaml + analysis/), analysis folders or analysis.json files")
    p.add_argument("--out", required=True, metavar="OUT_DIR",
                   help="folder for the page and its figures; an existing one is replaced only if it is "
                        "an earlier 'scoria report' output")
    p.add_argument("--calibration", metavar="DIR", help="a 'scoria calibrate' output folder (Figures 6, 7)")
    p.add_argument("--compare", metavar="DIR", help="a 'scoria compare' output folder or its compare.json")
    p.add_argument("--diagnose", metavar="FILE", help="a 'scoria diagnose --out' JSON")
    p.add_argument("--history", metavar="FILE", help="a model-error history file (JSON lines of 'scoria compare')")
    p.add_argument("--paper-values", default=MEASUREMENTS, metavar="YAML",
                   help="the paper's measurements file (default params/measurements/paper.yaml)")
    p.add_argument("--paper-reference", default=REFERENCE, metavar="YAML",
                   help="the paper's other values and figure statements (default params/paper_reference.yaml)")
    p.set_defaults(func=run)


def _check_given(path, option):
    from ..errors import ScoriaInputError
    if not os.path.exists(path):
        raise ScoriaInputError(f"{option} {path}: not found")


def run(args):
    from ..atomic import write_text
    from ..compare import residual_figure
    from ..document import to_html, to_markdown
    from ..figures import draw_all
    from ..history import history_figure, load_history
    from ..outputs import check_folder, staged_folder
    from ..paper import load_paper
    from ..report import build_document, load_calibration, load_compare, load_diagnosis, load_input
    optional = {"--calibration": args.calibration, "--compare": args.compare, "--diagnose": args.diagnose,
                "--history": args.history}
    inputs = list(args.inputs) + [v for v in optional.values() if v]
    check_folder(args.out, "report", inputs=inputs)                 # before any work
    for option, path in optional.items():
        if path:
            _check_given(path, option)
    for option, path, default in (("--paper-values", args.paper_values, MEASUREMENTS),
                                  ("--paper-reference", args.paper_reference, REFERENCE)):
        if path != default:
            _check_given(path, option)
    entries = [load_input(p) for p in args.inputs]
    paper = load_paper(args.paper_values, args.paper_reference)
    cal = load_calibration(args.calibration) if args.calibration else None
    cmp_ = load_compare(args.compare) if args.compare else None
    diag = load_diagnosis(args.diagnose) if args.diagnose else None
    history = load_history(args.history) if args.history else None
    results = [e["analysis"] for e in entries if e["kind"] == "specimen" and e["analysis"]]
    with staged_folder(args.out, "report", inputs=inputs) as tmp:
        paths = draw_all(results, tmp, paper=paper) if results else []
        if cal:
            for src, dst in CALIBRATION_FIGURES.items():
                if os.path.isfile(os.path.join(cal["_dir"], src)):
                    shutil.copyfile(os.path.join(cal["_dir"], src), os.path.join(tmp, dst))
        if cmp_ and cmp_["rows"]:
            residual_figure({"effects": cmp_.get("effects") or {}, "p_value": cmp_.get("p_value", float("nan")),
                             **cmp_}, os.path.join(tmp, "residuals.png"),
                            title=f"{os.path.basename(str(cmp_.get('measurements') or '?'))} vs simulation")
        if history:
            history_figure(history, os.path.join(tmp, "history.png"))
        command = "scoria report " + " ".join(sys.argv[2:]) if sys.argv[1:2] == ["report"] else ""
        blocks = build_document(entries, paper, set(os.listdir(tmp)), cal, cmp_, diag, history, command)
        write_text(os.path.join(tmp, "report.html"), to_html(blocks, TITLE))
        write_text(os.path.join(tmp, "report.md"), to_markdown(blocks))
    if results:
        print(report_table(results))
    print(f"wrote {len(paths)} figures, report.html and report.md to {args.out}", file=sys.stderr)
    print(os.path.join(args.out, "report.html"))
    return 0
