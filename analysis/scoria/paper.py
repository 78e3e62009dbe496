"""The paper's values, read from the three files that hold them (each value is written once).

Definition: :func:`load_paper` gathers

* the measurements and the paper's own DEM results of ``params/measurements/paper.yaml`` (read and
  validated by :func:`scoria.measurements.load_measurements`): ``scalars`` {(name, test, sample):
  entry} (``value``, ``sigma``, ``units``, ``source``) and ``curves`` (``x``, ``y``, ...);
* Table 1 from the GSD of ``params/samples/<sample>.yaml`` (``Dmin_mm``, ``Dmax_mm``, ``Cu``, ``Cc``;
  the model's input, which cites Table 1): ``table1`` {sample: {...}}, ``Dmax_over_Dmin`` derived;
* the rest (sphere counts, specimen size, cmc edge, expected grains per area, figure statements)
  from ``params/paper_reference.yaml``: ``reference``.

Outside the suite (no ``params/`` beside the package) the missing parts are empty and
``missing`` names them, so a report says where the paper's values would come from.

>>> p = load_paper()
>>> p["scalars"][("porosity", "specimen", "sample1")]["value"], p["table1"]["sample2"]["Cu"]
(0.39, 5.21)
>>> round(p["table1"]["sample1"]["Dmax_over_Dmin"], 3), ref_value(p, "samples", "sample1", "n_spheres")
(9.525, 70000)
"""
import os

import yaml

from .errors import ScoriaInputError
from .measurements import SAMPLES_DIR, load_measurements
from .observables import observable_key

PARAMS_DIR = os.path.dirname(SAMPLES_DIR)
#: Default files (inside the suite).
MEASUREMENTS = os.path.join(PARAMS_DIR, "measurements", "paper.yaml")
REFERENCE = os.path.join(PARAMS_DIR, "paper_reference.yaml")


def _read_yaml(path):
    try:
        with open(path, encoding="utf-8") as fh:
            doc = yaml.safe_load(fh)
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        raise ScoriaInputError(f"{path}: not a YAML file ({' '.join(str(exc).split())[:120]})") from None
    if not isinstance(doc, dict):
        raise ScoriaInputError(f"{path}: must be a YAML mapping")
    return doc


def load_paper(measurements=MEASUREMENTS, reference=REFERENCE, samples_dir=SAMPLES_DIR):
    """The paper's values (module docstring); files that do not exist are listed in ``missing``."""
    out = {"scalars": {}, "curves": {}, "table1": {}, "reference": {}, "missing": [],
           "files": {"measurements": measurements, "reference": reference, "samples": samples_dir}}
    if measurements and os.path.isfile(measurements):
        for entry in load_measurements(measurements):
            (out["curves"] if "x" in entry else out["scalars"])[observable_key(entry)] = entry
    else:
        out["missing"].append(f"measurements {measurements}")
    if reference and os.path.isfile(reference):
        out["reference"] = _read_yaml(reference)
    else:
        out["missing"].append(f"reference {reference}")
    if samples_dir and os.path.isdir(samples_dir):
        for f in sorted(os.listdir(samples_dir)):
            if f.endswith(".yaml"):
                path = os.path.join(samples_dir, f)
                g = _read_yaml(path).get("gsd") or {}
                row = {k: g.get(k) for k in ("Dmin_mm", "Dmax_mm", "Cu", "Cc")}
                if row["Dmin_mm"] and row["Dmax_mm"]:
                    row["Dmax_over_Dmin"] = row["Dmax_mm"] / row["Dmin_mm"]
                row["source"] = f"Table 1 (via params/samples/{f})"
                out["table1"][f[:-5]] = row
    else:
        out["missing"].append(f"samples {samples_dir}")
    return out


def ref_entry(paper, *path):
    """The entry of ``paper_reference.yaml`` at ``path`` (a dict with ``value``, ``source``), or None."""
    node = paper.get("reference") or {}
    for key in path:
        if not isinstance(node, dict) or key not in node:
            return None
        node = node[key]
    return node


def ref_value(paper, *path):
    """The ``value`` of :func:`ref_entry` (or the node itself when it is not an entry), or None."""
    node = ref_entry(paper, *path)
    return node.get("value") if isinstance(node, dict) and "value" in node else node


def scalar(paper, name, test, sample):
    """The paper's measurement entry of observable ``name`` for ``(test, sample)``, or None."""
    return paper["scalars"].get((name, test, sample))
