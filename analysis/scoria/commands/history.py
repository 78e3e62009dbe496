"""`scoria history HISTORY_FILE [--figure PNG]`: chi^2/dof and residuals record by record.

The figure (default HISTORY_FILE with .png) is never the history file itself, and an existing
figure is replaced only when it is a figure scoria saved (:func:`scoria.outputs.matplotlib_figure`).
"""
import os

from ..history import history_figure, load_history
from ..text import history_summary
from ..outputs import check_file, matplotlib_figure

FIGURE_TYPES = (".png", ".svg", ".pdf")


def register(sub):
    p = sub.add_parser("history", help="plot chi2/dof and per-observable residuals of a compare history")
    p.add_argument("history_file", help="JSON-lines file appended by 'scoria compare'")
    p.add_argument("--figure", help="output figure, .png, .svg or .pdf (default: HISTORY_FILE with .png)")
    p.set_defaults(func=run)


def run(args):
    from ..errors import ScoriaInputError
    fig = args.figure or os.path.splitext(args.history_file)[0] + ".png"
    if not fig.lower().endswith(FIGURE_TYPES):
        raise ScoriaInputError(f"--figure {fig}: give a .png, .svg or .pdf file name")
    check_file(fig, [args.history_file], option="--figure", owned=matplotlib_figure, what="figure")
    records = load_history(args.history_file)
    for line in history_summary(records):
        print(line)
    history_figure(records, fig, title=f"model error history: {os.path.basename(args.history_file)}")
    print(f"figure: {fig}")
    return 0
