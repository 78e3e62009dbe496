"""`scoria report ANALYSIS_DIR...`: draw several analysed runs (e.g. both samples) on the
same figures (Fig. 8, 9, 10, 11, 13) and print one comparison table."""
import json
import os
import sys

from ..errors import ScoriaInputError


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


def _fmt(v, ci=None, digits=4):
    if v is None:
        return "n/a"
    s = f"{v:.{digits}g}"
    return s + (f" [{ci[0]:.{digits}g}, {ci[1]:.{digits}g}]" if ci else "")


def table(results):
    rows = [("run", lambda r: r["name"]), ("sample", lambda r: str(r.get("sample") or "-")),
            ("porosity n (95 % CI)", lambda r: _fmt(r["porosity"], r.get("porosity_ci95"))),
            ("porosity exact", lambda r: _fmt(r.get("porosity_exact"))),
            ("S3 (1/m)", lambda r: _fmt(r.get("S3"))),
            ("sigma_n eq. 3", lambda r: _fmt(r.get("sigma_n_formula"), digits=3)),
            ("N_c cmc (+- s.e.)", lambda r: _fmt(r.get("coordination_number"), digits=4)
             + (f" +- {r['coordination_number_sigma']:.2g}" if r.get("coordination_number_sigma") else "")),
            ("N_c no rattlers", lambda r: _fmt(r.get("coordination_number_no_rattlers"))),
            ("fabric anisotropy (95 % CI)", lambda r: _fmt(r.get("fabric_anisotropy"),
                                                         r.get("fabric_anisotropy_ci95"), 3)),
            ("grains/area expected (1/m^2)", lambda r: _fmt(r["homogeneity"].get("expected_grains_per_area"), digits=3)),
            ("bottom/top ratio (95 % CI)", lambda r: _fmt(r["homogeneity"].get("bottom_top_ratio"),
                                                        r["homogeneity"].get("bottom_top_ratio_ci95"), 3))]
    width = max(len(n) for n, _ in rows)
    return "\n".join(f"{name:<{width}}  " + "  |  ".join(get(r) for r in results) for name, get in rows)


def run(args):
    from ..figures import draw_all
    from ..outputs import check_folder, staged_folder
    check_folder(args.out, "report", inputs=args.analysis_dirs)     # before any work
    results = [load_analysis(p) for p in args.analysis_dirs]
    with staged_folder(args.out, "report", inputs=args.analysis_dirs) as tmp:
        paths = draw_all(results, tmp)
    print(table(results))
    print(f"wrote {len(paths)} figures to {args.out}", file=sys.stderr)
    return 0
