"""The run folder, read from the analysis side: discovering, loading and grouping runs.

Definition (docs/contracts.md): a run folder holds ``meta.yaml`` and the export (``spheres.txt``,
contacts), and after ``scoria analyze`` / ``scoria repose`` their analysis JSON
(:data:`ANALYSIS_FILES`). Two readers, one name each:

* :func:`scoria.io.load_packing` -- the spheres and contacts of one folder (the geometry);
* :func:`load_observables` -- meta.yaml plus the analysis JSON of one folder, as the observables
  a comparison uses (``values``, ``sigmas``); :func:`load_all` for several, :func:`group_by_test`
  to group them by ``(kind, sample)``;
* :func:`find_run_folders` -- every export folder below a sweep folder.

>>> group_by_test([{"kind": "specimen", "sample": "sample1"}])
{('specimen', 'sample1'): [{'kind': 'specimen', 'sample': 'sample1'}]}
"""
import json
import os

from .errors import ScoriaInputError
from .io import read_meta
from .observables import CURVES, SCALARS, is_finite_number

#: Where a run folder's analysis JSON files are looked for (merged in this order):
#: ``scoria analyze`` writes analysis/, ``scoria repose`` repose/ (analysis/ before it had its own).
ANALYSIS_FILES = ("analysis/analysis.json", "analysis.json", "analysis/repose.json", "repose.json",
                  "repose/analysis.json")


def _sigma_from(analysis, key):
    """One-sigma uncertainty of ``key`` from its ``<key>_sigma`` or ``<key>_ci95`` sibling (0 if none)."""
    if isinstance(analysis.get(key + "_sigma"), (int, float)):
        return float(analysis[key + "_sigma"])
    ci_key = SCALARS.get(key, (None, None))[1] or key + "_ci95"
    ci = analysis.get(ci_key)
    if isinstance(ci, (list, tuple)) and len(ci) == 2 and all(isinstance(v, (int, float)) for v in ci):
        return abs(ci[1] - ci[0]) / (2 * 1.959964)
    return 0.0


def _read_json(path):
    try:
        with open(path, encoding="utf-8") as fh:
            doc = json.load(fh)
    except json.JSONDecodeError as exc:
        raise ScoriaInputError(f"{path}: line {exc.lineno}: not valid JSON ({exc.msg})")
    except UnicodeDecodeError:
        raise ScoriaInputError(f"{path}: not a text file (expected an analysis JSON)") from None
    if not isinstance(doc, dict):
        raise ScoriaInputError(f"{path}: must be a JSON object")
    _check_observables(doc, path)
    return doc


def _check_observables(doc, path):
    """The observables of an analysis JSON must be finite numbers (null = not measured).

    JSON written by scoria has no NaN (it writes null); a NaN or Infinity, a string or a
    curve of unequal lengths was put there by hand and would give a wrong chi^2.
    """
    for key in SCALARS:
        v = doc.get(key)
        if v is not None and not is_finite_number(v):
            raise ScoriaInputError(f"{path}: field '{key}': {v!r} is not a finite number")
    for key, (xk, yk, _, _) in CURVES.items():
        c = doc.get(key)
        if not isinstance(c, dict) or c.get(xk) is None or c.get(yk) is None:
            continue
        x, y = c[xk], c[yk]
        for name, arr in ((xk, x), (yk, y)):
            # null is what scoria writes for a point it could not measure; NaN, inf or text is not
            if not isinstance(arr, list) or not all(v is None or is_finite_number(v) for v in arr):
                raise ScoriaInputError(f"{path}: field '{key}.{name}' must be a list of finite numbers")
        if len(x) != len(y):
            raise ScoriaInputError(f"{path}: field '{key}': {len(x)} {xk} but {len(y)} {yk}")


def observable_values(analysis):
    """``(values, sigmas)`` of the catalogue's observables an analysis JSON dict holds: values
    {name: scalar or (x list, y list)}, sigmas {scalar name: one-sigma Monte Carlo uncertainty,
    0 without one}. ``coordination_number_all`` comes from the ``coordination_all`` block.

    >>> observable_values({"porosity": 0.4, "porosity_ci95": [0.39, 0.41], "n_spheres": 9})[0]
    {'porosity': 0.4}
    """
    values, sigmas = {}, {}
    whole = analysis.get("coordination_all")
    if isinstance(whole, dict) and isinstance(whole.get("coordination_number"), (int, float)):
        values["coordination_number_all"] = float(whole["coordination_number"])
        sigmas["coordination_number_all"] = _sigma_from(whole, "coordination_number")
    for key, val in analysis.items():
        if key in CURVES and isinstance(val, dict):
            xk, yk = CURVES[key][:2]
            if isinstance(val.get(xk), list) and isinstance(val.get(yk), list) and val[xk]:
                values[key] = (val[xk], val[yk])
        elif is_finite_number(val) and key in SCALARS:
            values[key] = float(val)
            sigmas[key] = _sigma_from(analysis, key)
    return values, sigmas


def load_observables(run_dir):
    """Observables of one run folder: a dict with ``id``, ``dir``, ``kind``, ``sample``, ``seed``,
    ``effects``, ``params``, ``values`` {name: scalar or (x, y)}, ``sigmas`` {name: MC sigma}.

    Reads ``meta.yaml`` and the analysis JSON (``analysis/analysis.json``, ``repose/analysis.json``;
    see ``ANALYSIS_FILES``) written by ``scoria analyze`` / ``scoria repose``.
    """
    meta_path = os.path.join(run_dir, "meta.yaml")
    if not os.path.isfile(meta_path):
        raise ScoriaInputError(f"{run_dir}: not a run folder (no meta.yaml)")
    meta = read_meta(meta_path)
    for field in ("kind", "sample"):
        if field not in meta:
            raise ScoriaInputError(f"{meta_path}: field '{field}' is missing")
    analysis = {}
    for rel in ANALYSIS_FILES:
        path = os.path.join(run_dir, rel)
        if os.path.isfile(path):
            analysis.update(_read_json(path))
    if not analysis:
        raise ScoriaInputError(
            f"{run_dir}: no analysis JSON ({', '.join(ANALYSIS_FILES)}); run "
            f"'scoria {'repose' if meta['kind'] == 'repose' else 'analyze'} {run_dir}' first")
    values, sigmas = observable_values(analysis)
    params = meta.get("params") or {}
    material = (params.get("material") or {}) if isinstance(params, dict) else {}
    gs = material.get("Gs", material["density"] / 1000.0 if isinstance(material.get("density"), (int, float)) else None)
    if isinstance(gs, (int, float)):
        values["Gs"] = float(gs)          # the model's input grain specific gravity
        sigmas["Gs"] = 0.0
    return {"id": str(meta.get("name") or os.path.basename(os.path.normpath(run_dir))),
            "dir": os.path.abspath(run_dir), "kind": meta["kind"], "sample": meta["sample"],
            "seed": meta.get("seed"), "profile": meta.get("profile"),
            "effects": meta.get("effects") or {}, "params": params,
            "values": values, "sigmas": sigmas}


def load_all(run_dirs):
    """:func:`load_observables` for each folder (error if none given)."""
    if not run_dirs:
        raise ScoriaInputError("no run folders given")
    return [load_observables(d) for d in run_dirs]


def group_by_test(runs):
    """Runs grouped by ``(kind, sample)``, i.e. by the test and sample an observable refers to."""
    groups = {}
    for r in runs:
        groups.setdefault((r["kind"], r["sample"]), []).append(r)
    return groups


def find_run_folders(sweep_dir):
    """Export folders (holding spheres.txt and meta.yaml) under ``sweep_dir``, sorted."""
    sweep_dir = os.fspath(sweep_dir)
    if not os.path.isdir(sweep_dir):
        raise ScoriaInputError(f"{sweep_dir}: sweep folder not found")
    runs = []
    for root, dirs, files in os.walk(sweep_dir):
        dirs[:] = sorted(d for d in dirs if d != "analysis" and not d.startswith("."))
        if "spheres.txt" in files and "meta.yaml" in files:
            runs.append(root)
    if not runs:
        raise ScoriaInputError(f"{sweep_dir}: no run folders (with spheres.txt and meta.yaml) in it")
    return runs
