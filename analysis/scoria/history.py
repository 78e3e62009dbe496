"""The model-error history: one JSON line per ``scoria compare``, plotted record by record.

Each record (written by :func:`scoria.compare.append_history`) holds the date, the effect set
and its parameters, chi^2, dof, chi^2/dof, the per-observable normalised residuals and the run ids.
``history_figure`` plots chi^2/dof and the residuals of every observable against the record
number, labelled by the effect set, so the user watches the error fall as effects are added.

>>> import json, os, tempfile
>>> path = os.path.join(tempfile.mkdtemp(), "h.jsonl")
>>> _ = open(path, "w").write(json.dumps({"label": "bare", "chi2_per_dof": 9.0, "dof": 2,
...     "residuals": {"porosity [specimen s1]": 3.0}}) + "\\n")
>>> load_history(path)[0]["chi2_per_dof"]
9.0
"""
import json

import numpy as np

from .errors import ScoriaInputError
from .observables import is_finite_number


def load_history(path):
    """Read a history file (JSON lines); errors name the file and line."""
    try:
        with open(path, encoding="utf-8") as fh:
            lines = fh.readlines()
    except OSError as exc:
        raise ScoriaInputError(f"{path}: cannot read the history file ({exc.strerror})")
    except UnicodeDecodeError:
        raise ScoriaInputError(f"{path}: not a text file (a history is JSON lines written by "
                               "'scoria compare')") from None
    records = []
    for i, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            rec = json.loads(line)
        except json.JSONDecodeError as exc:
            raise ScoriaInputError(f"{path}: line {i}: not a JSON record ({exc.msg})")
        if not isinstance(rec, dict):
            raise ScoriaInputError(f"{path}: line {i}: a record must be a JSON object")
        for field in ("chi2_per_dof", "residuals"):
            if field not in rec:
                raise ScoriaInputError(f"{path}: line {i}: field '{field}' is missing")
        c = rec["chi2_per_dof"]
        if c is not None and not is_finite_number(c):
            raise ScoriaInputError(f"{path}: line {i}: field 'chi2_per_dof': {c!r} is not a finite number")
        if not isinstance(rec["residuals"], dict):
            raise ScoriaInputError(f"{path}: line {i}: field 'residuals' must be a mapping")
        for name, r in rec["residuals"].items():
            values = r if isinstance(r, list) else [r]
            if not values or not all(is_finite_number(v) for v in values):
                raise ScoriaInputError(f"{path}: line {i}: field 'residuals.{name}' must be a finite "
                                       "number or a list of them")
        records.append(rec)
    if not records:
        raise ScoriaInputError(f"{path}: the history file has no records")
    return records


def rms(residual):
    """Root-mean-square of a residual (scalar or curve), so curves plot as one number per record."""
    r = np.atleast_1d(np.asarray(residual, float))
    return float(np.sqrt(np.mean(r ** 2)))


def _tick(i, record):
    """Tick label of record ``i``: its model (effects and, from its params, the preparation),
    one part per line, each wrapped to ~18 characters so neighbouring labels do not overlap (24
    overlapped with three records of long effect names)."""
    import textwrap
    from .compare import record_label
    label = record_label(record)
    parts = [textwrap.fill(p, 18) for p in label.split(" + ")]
    return f"{i}: " + "\n+ ".join(parts)


def history_figure(records, path, title=""):
    """Two panels: chi^2/dof per record (log scale) and |residual| (rms for curves) per observable."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from .atomic import save_figure
    from .figures import legend_outside
    n = len(records)
    x = np.arange(1, n + 1)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(max(6.0, 1.2 * n + 3), 7), sharex=True)
    chi = np.array([np.nan if r["chi2_per_dof"] is None else r["chi2_per_dof"] for r in records], float)
    a1.semilogy(x, chi, "ko-")
    a1.axhline(1.0, color="g", ls="--", lw=1, label="χ²/dof = 1 (fit within errors)")
    a1.axhline(2.0, color="orange", ls=":", lw=1, label="χ²/dof = 2")
    a1.set_ylabel("χ² per degree of freedom [1]")
    legend_outside(a1)
    names = list(dict.fromkeys(k for r in records for k in r["residuals"]))
    for name in names:
        ys = [rms(r["residuals"][name]) if name in r["residuals"] else np.nan for r in records]
        a2.plot(x, ys, "o-", ms=4, label=name)
    a2.axhspan(0, 1, color="0.85", label="|r| < 1σ")
    a2.axhline(2.0, color="0.5", ls=":", lw=1)
    a2.set_ylabel("|normalised residual| (rms over a curve) [σ]")
    a2.set_xlabel("history record (model: effects, preparation)")
    a2.set_xticks(x)
    a2.set_xticklabels([_tick(i, r) for i, r in zip(x, records)], fontsize=7, rotation=0)
    legend_outside(a2, fontsize=6)
    a2.set_xlim(0.5, n + 0.5)
    a1.set_title(title or "model error record by record", fontsize=9)
    fig.tight_layout()
    save_figure(fig, path, dpi=120, bbox_inches="tight")
    plt.close(fig)
