"""Readings: how a measured number is read off a packing, as a candidate of the diagnosis.

A measurement reports a coordination number without always saying what a contact is. A DEM code
counts the pairs that overlap (YADE's interactions, our ``contacts.csv``); a CT scan or a
post-processing script counts the pairs closer than some gap, near contacts included. Such a
choice is no model change and needs no simulation: the same packings, read another way. A
*reading* is one params-like key ``reading.<name>`` with a numeric strength; its runs are the
baseline's own runs read at that strength (:func:`read_run`), so a diagnosis can weigh "the paper
counted contacts differently" against the model changes with the same chi^2, and a pair of a
reading and a model change is fitted like any other pair.

Readings (:data:`READINGS`):

* ``reading.contact_tolerance`` = T (dimensionless, relative gap): spheres i and j are in contact
  when ``|x_i - x_j| <= (1 + T)(r_i + r_j)`` (:func:`scoria.contacts.infer_contacts`). T = 0 is
  the DEM's own count (the overlapping pairs; equal to contacts.csv on the quick specimens,
  ``docs/model_error_loop.md`` "What a contact is"), so 0 is the neutral strength every run
  without the key has. The wall contacts stay the DEM's (``wall_contacts.csv``); every
  observable that depends on the sphere contacts is recomputed with the analysis's own code
  (:func:`scoria.analyze.contact_measures`: the coordination numbers in the cmc the run's analysis
  used and over all spheres, rattler fractions, the coordination profile, Gamma(alpha), the
  fabric anisotropy); every other observable (porosity, floor load, heap) is the run's own.

A run read at a strength is *derived*: its ``dir`` names the source and the reading
(``<dir>#reading.contact_tolerance=0.006``), ``derived_from`` the source folder, and it is no
simulation (a diagnosis does not count it as one). Its seed scatter is the source runs' own, and
its differences from the baseline are paired (the same packings), so the fingerprint of a reading
is far less noisy than a model change's.

>>> sorted(READINGS)
['reading.contact_tolerance']
>>> READINGS["reading.contact_tolerance"]["neutral"], READINGS["reading.contact_tolerance"]["range"]
(0.0, (0.0, 0.1))
"""
import copy
import json
import os

from .atomic import jsonable
from .domain import Box
from .errors import ScoriaInputError

#: The catalogue's observables that depend on the sphere contacts (what a contact reading
#: recomputes, :func:`scoria.analyze.contact_measures`); a run's other observables are kept.
CONTACT_OBSERVABLES = ("coordination_number", "coordination_number_no_rattlers",
                       "coordination_number_with_walls", "coordination_number_all", "rattler_fraction",
                       "rattler_fraction_all", "fabric_anisotropy", "gamma_alpha", "coordination_profile")

#: key -> neutral strength (what every run without the key has), range, units, meaning
READINGS = {
    "reading.contact_tolerance": {
        "neutral": 0.0, "range": (0.0, 0.1), "units": "1",
        "meaning": "sphere contacts counted within a relative gap T: |x_i - x_j| <= (1 + T)(r_i + r_j) "
                   "(0 = the DEM's overlapping pairs)"},
}


def is_reading(key):
    """True for a key of the readings section (``reading.*``), known or not."""
    return key.split(".", 1)[0] == "reading"


def check_reading(key, levels, where):
    """Refuse an unknown reading or a strength outside its range (one line, before any work);
    ``where`` names the option and its text (``--candidate reading.x=1,2``)."""
    if key not in READINGS:
        raise ScoriaInputError(f"{where}: '{key}' is not a reading (known: {', '.join(READINGS)})")
    lo, hi = READINGS[key]["range"]
    bad = [v for v in levels if not (isinstance(v, (int, float)) and not isinstance(v, bool) and lo <= v <= hi)]
    if bad:
        raise ScoriaInputError(f"{where}: {key} = {bad[0]!r} is outside its range [{lo:g}, {hi:g}]")


def parse_reading(text):
    """``--reading KEY=VALUE`` (``scoria compare``): ``(key, value)``, refused in one line.

    >>> parse_reading("reading.contact_tolerance=0.006")
    ('reading.contact_tolerance', 0.006)
    """
    key, eq, val = text.partition("=")
    try:
        value = float(val)
    except ValueError:
        value = None
    if not eq or value is None:
        raise ScoriaInputError(f"--reading {text}: expected KEY=VALUE, e.g. reading.contact_tolerance=0.006")
    check_reading(key.strip(), [value], f"--reading {text}")
    return key.strip(), value


def check_readable(folder, where=None):
    """Refuse, in one line, a specimen folder a contact reading cannot read: it needs the packing
    (spheres.txt) and the analysis whose cmc it recounts in (analysis/analysis.json). ``where``
    prefixes the message (the option that asked for the reading). Returns the analysis path."""
    for rel in ("spheres.txt", os.path.join("analysis", "analysis.json")):
        if not os.path.isfile(os.path.join(folder, rel)):
            raise ScoriaInputError(f"{where + ': ' if where else ''}{folder} has no {rel} (a reading reads "
                                   "the packing in the cmc of its analysis, 'scoria analyze')")
    return os.path.join(folder, "analysis", "analysis.json")


def _contact_values(run, tolerance, cache):
    """The contact observables of a specimen run with contacts inferred at ``tolerance``."""
    from .analyze import contact_measures
    from .io import load_packing
    from .runs import observable_values
    folder = run.get("derived_from", run["dir"])        # a derived run is read from its source
    key = (folder, float(tolerance))
    if key not in cache:
        with open(check_readable(folder), encoding="utf-8") as fh:
            analysis = json.load(fh)
        cmc = analysis.get("cmc")
        if not (isinstance(cmc, dict) and "min" in cmc and "max" in cmc):
            raise ScoriaInputError(f"{folder}/analysis/analysis.json: field 'cmc' is missing (an "
                                   "analysis older than the cmc record: run 'scoria analyze' again)")
        packing = load_packing(folder, contact_tolerance=tolerance, infer=True)
        bins = len((analysis.get("gamma_alpha") or {}).get("alpha_deg") or []) or 18
        measures = contact_measures(packing, Box(cmc["min"], cmc["max"]),
                                    seed=int(analysis.get("seed") or 0), gamma_bins=bins)
        cache[key] = observable_values(jsonable(measures))
    return cache[key]


def read_run(run, key, level, cache=None):
    """The run ``run`` (as :func:`scoria.runs.load_observables` gives it) read with reading
    ``key`` at strength ``level``: a derived run (see the module docstring). A repose run keeps
    its observables (no reading of a heap depends on the contacts) and takes the key, so a
    diagnosis with both tests pairs it with the specimens. ``cache``: a dict reused across calls
    (one packing read per run and strength)."""
    if key not in READINGS:
        raise ScoriaInputError(f"'{key}' is not a reading (known: {', '.join(READINGS)})")
    cache = {} if cache is None else cache
    out = copy.deepcopy(run)
    out["params"] = {**(run.get("params") or {}),
                     "reading": {**((run.get("params") or {}).get("reading") or {}), key.split(".", 1)[1]: float(level)}}
    out["dir"] = f"{run['dir']}#{key}={float(level):g}"
    out["id"] = f"{run['id']}#{key}={float(level):g}"
    out["derived_from"] = run.get("derived_from", run["dir"])
    if run["kind"] == "specimen" and key == "reading.contact_tolerance":
        values, sigmas = _contact_values(run, level, cache)
        for name in CONTACT_OBSERVABLES:    # one undefined at this reading is not the run's old one
            out["values"].pop(name, None)
            out["sigmas"].pop(name, None)
        out["values"].update(values)
        out["sigmas"].update(sigmas)
    return out


def reading_runs(runs, candidate, cache=None):
    """Every run of ``runs`` read at every level of the reading ``candidate``."""
    cache = {} if cache is None else cache
    return [read_run(r, candidate.key, level, cache) for level in candidate.levels for r in runs]
