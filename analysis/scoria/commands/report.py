"""`scoria report ANALYSIS_DIR...`: draw several analysed runs (e.g. both samples) on the
same figures (Fig. 8, 9, 10, 11, 13) and print one comparison table."""
import json
import os
import sys

from ..errors import ScoriaInputError
from ..text import report_table


def register(sub):
    p = sub.add_parser(
        "report", help="overlay several analysis.json results (e.g. sample 1 and 2) on shared figures",
        description="Read OUT_DIR/analysis.json of each `scoria analyze` output folder given and draw "
                    "them together on Fig. 8, 9, 10, 11 and 13; print a side-by-side table.")
    p.add_argument("analysis_dirs", nargs="+", metavar="ANALYSIS_DIR",
                   help="folders holding analysis.json (or the analysis.json files themselves)")
    p.add_argument("--out", required=True, metavar="OUT_DIR",
                   help="folder for the combined figures; an existing one is replaced only if it is "
                        "an earlier 'scoria report' output")
    p.set_defaults(func=run)


def load_analysis(path):
    """The analysis dict of a folder (or file); ScoriaInputError naming the file otherwise."""
    f = os.path.join(path, "analysis.json") if os.path.isdir(path) else path
    if not os.path.isfile(f):
        raise ScoriaInputError(f"{f}: analysis.json not found (run `scoria analyze` first)")
    try:
        with open(f, encoding="utf-8") as fh:
            res = json.load(fh)
    except json.JSONDecodeError as exc:
        raise ScoriaInputError(f"{f}:{exc.lineno}: not valid JSON ({exc.msg})") from None
    except UnicodeDecodeError:
        raise ScoriaInputError(f"{f}: not a text file (expected the JSON of `scoria analyze`)") from None
    if not isinstance(res, dict):
        raise ScoriaInputError(f"{f}: not a JSON object: not a `scoria analyze` result")
    for key in ("name", "porosity", "gamma_alpha", "homogeneity"):
        if key not in res:
            raise ScoriaInputError(f"{f}: field '{key}' missing: not a `scoria analyze` result")
    # the figures index these: a wrong type would be a traceback deep inside matplotlib
    if not isinstance(res["porosity"], (int, float)) or isinstance(res["porosity"], bool):
        raise ScoriaInputError(f"{f}: field 'porosity' must be a number, got {res['porosity']!r}")
    for key, sub in (("gamma_alpha", ("alpha_deg", "gamma")), ("homogeneity", ())):
        if not isinstance(res[key], dict) or any(not isinstance(res[key].get(k), list) for k in sub):
            raise ScoriaInputError(f"{f}: field '{key}' must be a mapping"
                                   + (f" with lists {', '.join(sub)}" if sub else ""))
    return res


def run(args):
    from ..figures import draw_all
    from ..outputs import check_folder, staged_folder
    check_folder(args.out, "report", inputs=args.analysis_dirs)     # before any work
    results = [load_analysis(p) for p in args.analysis_dirs]
    with staged_folder(args.out, "report", inputs=args.analysis_dirs) as tmp:
        paths = draw_all(results, tmp)
    print(report_table(results))
    print(f"wrote {len(paths)} figures to {args.out}", file=sys.stderr)
    return 0
