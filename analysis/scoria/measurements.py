"""Measurements file: what the model is compared against (schema, validation, load, save, from-runs).

A measurements file is YAML::

    format_version: 1
    description: "what these data are"
    observables:
      - name: porosity              # a field of the analysis JSON (see OBSERVABLES)
        test: specimen              # specimen | repose
        sample: sample1             # a GSD in params/samples/
        value: 0.39                 # scalars: value; curves: x and y arrays instead
        sigma: 0.01                 # one standard deviation, scalar or one per point
        sigma_dof: 3                # optional: sigma is an estimate on this many dof (absent: exact)
        units: "1"
        kind: reference_simulation  # laboratory | reference_simulation | synthetic
        source: "paper, Table 2"

Curves (``gamma_alpha``, ``gsd``, ``homogeneity``, ``psd``, ``intrusion``) give ``x`` (in
``x_units``) and ``y`` arrays of equal length; ``sigma`` is then a scalar or one per point.
Every problem is a :class:`scoria.errors.ScoriaInputError` naming the file, the line, the entry
index and name, and the field.

>>> doc = {"format_version": 1, "observables": [{"name": "porosity", "test": "specimen",
...        "sample": "sample1", "value": 0.39, "sigma": 0.01, "units": "1",
...        "kind": "laboratory", "source": "demo"}]}
>>> validate(doc, "demo.yaml")[0]["value"]
0.39
"""
import datetime
import os

import numpy as np
import yaml

from .atomic import write_text
from .errors import ScoriaInputError
from .observables import (CURVES, OBSERVABLES, SCALARS, VALUE_RANGES, expected_units, is_finite_number,  # noqa: F401
                          key_label, observable_key, simulated_statistic)

FORMAT_VERSION = 1
#: First line of every file :func:`save_measurements` writes (how an earlier output is recognised).
HEADER = "# scoria measurements file"
TESTS = ("specimen", "repose")
KINDS = ("laboratory", "reference_simulation", "synthetic")

_REQUIRED = ("name", "test", "sample", "sigma", "units", "kind", "source")

#: Where the sample names live: params/samples/<name>.yaml of the suite (beside analysis/).
SAMPLES_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                           "params", "samples")


def known_samples():
    """Sample names of ``params/samples/*.yaml``, or None when scoria runs outside the suite
    (installed elsewhere: it cannot know the samples and checks none)."""
    if not os.path.isdir(SAMPLES_DIR):
        return None
    return sorted(f[:-5] for f in os.listdir(SAMPLES_DIR) if f.endswith(".yaml"))


def _check_range(name, values, where, field):
    lo, hi = VALUE_RANGES.get(name, (None, None))
    for k, v in enumerate(values):
        if (lo is not None and v < lo) or (hi is not None and v > hi):
            at = f"[{k}]" if len(values) > 1 else ""
            span = f"[{lo:g}, {hi:g}]" if hi is not None else f">= {lo:g}"
            raise ScoriaInputError(f"{where}: field '{field}'{at}: {v:g} is outside the range of "
                                   f"{name} ({span} {expected_units(name)[0]})")


def _entry_lines(text):
    """Line numbers (1-based) of each item of the top-level ``observables`` list, best effort."""
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError:
        return []
    if not isinstance(root, yaml.MappingNode):
        return []
    for knode, vnode in root.value:
        if getattr(knode, "value", None) == "observables" and isinstance(vnode, yaml.SequenceNode):
            return [item.start_mark.line + 1 for item in vnode.value]
    return []


def _number_list(value, where, field):
    if not isinstance(value, (list, tuple)) or not value:
        raise ScoriaInputError(f"{where}: field '{field}': must be a non-empty list of numbers")
    out = []
    for k, v in enumerate(value):
        if not is_finite_number(v):
            raise ScoriaInputError(f"{where}: field '{field}'[{k}]: {v!r} is not a finite number")
        out.append(float(v))
    return out


def _number(value, where, field):
    if not is_finite_number(value):
        raise ScoriaInputError(f"{where}: field '{field}': {value!r} is not a finite number")
    return float(value)


def validate(doc, path="<measurements>", lines=None, require_version=False):
    """Check a parsed measurements document; return the list of normalised observable dicts.

    Parameters
    ----------
    doc : dict, the parsed YAML.
    path : str, file name used in error messages.
    lines : list of int, optional line number of each entry (for messages).
    require_version : bool, a missing ``format_version`` is an error (always so for files,
        :func:`load_measurements`; an in-memory document defaults to the current version).

    Every entry is checked against the catalogue: ``name`` an observable of SCALARS / CURVES,
    ``units`` (and a curve's ``x_units``) exactly that observable's units, the value inside its
    physical range (VALUE_RANGES), ``sample`` one of params/samples (:func:`known_samples`).
    Scalars get ``value`` and ``sigma`` as floats; curves get ``x``, ``y`` and ``sigma`` as lists
    of floats of equal length (a scalar sigma is broadcast).
    """
    if not isinstance(doc, dict):
        raise ScoriaInputError(f"{path}: the file must be a YAML mapping with an 'observables' list")
    if require_version and "format_version" not in doc:
        raise ScoriaInputError(f"{path}: field 'format_version' is missing (this scoria reads "
                               f"format_version: {FORMAT_VERSION})")
    version = doc.get("format_version", FORMAT_VERSION)
    if isinstance(version, bool) or version != FORMAT_VERSION:
        raise ScoriaInputError(f"{path}: field 'format_version': {version!r} is not supported "
                               f"(this scoria reads {FORMAT_VERSION})")
    entries = doc.get("observables")
    if not isinstance(entries, list) or not entries:
        raise ScoriaInputError(f"{path}: field 'observables': must be a non-empty list")
    lines = lines or []
    samples = known_samples()
    out, seen = [], {}
    for i, raw in enumerate(entries):
        line = f" (line {lines[i]})" if i < len(lines) else ""
        name = raw.get("name") if isinstance(raw, dict) else None
        where = f"{path}{line}: observables[{i}]" + (f" ({name})" if name else "")
        if not isinstance(raw, dict):
            raise ScoriaInputError(f"{where}: must be a mapping with fields {', '.join(_REQUIRED)}")
        for field in _REQUIRED:
            if field not in raw:
                raise ScoriaInputError(f"{where}: field '{field}' is missing")
        if name not in OBSERVABLES:
            raise ScoriaInputError(f"{where}: field 'name': {name!r} is not an observable; "
                                   f"known: {', '.join(OBSERVABLES)}")
        if raw["test"] not in TESTS:
            raise ScoriaInputError(f"{where}: field 'test': {raw['test']!r} is not one of {', '.join(TESTS)}")
        if raw["kind"] not in KINDS:
            raise ScoriaInputError(f"{where}: field 'kind': {raw['kind']!r} is not one of {', '.join(KINDS)}")
        if not isinstance(raw["sample"], str) or not raw["sample"]:
            raise ScoriaInputError(f"{where}: field 'sample': must be a sample name such as sample1")
        units, x_units = expected_units(name)
        if str(raw["units"]) != units:
            raise ScoriaInputError(f"{where}: field 'units': {raw['units']!r} is not the units of {name}: "
                                   f"give the value in {units!r} (scoria compares numbers in the "
                                   "catalogue's units, it does not convert)")
        if x_units is not None and "x_units" in raw and str(raw["x_units"]) != x_units:
            raise ScoriaInputError(f"{where}: field 'x_units': {raw['x_units']!r} is not the x units of "
                                   f"{name}: give x in {x_units!r}")
        entry = dict(raw)
        if name in CURVES:
            if "x" not in raw or "y" not in raw:
                raise ScoriaInputError(f"{where}: field 'x'/'y': a curve needs both x and y arrays")
            entry["x"] = _number_list(raw["x"], where, "x")
            entry["y"] = _number_list(raw["y"], where, "y")
            if len(entry["x"]) != len(entry["y"]):
                raise ScoriaInputError(f"{where}: field 'y': has {len(entry['y'])} points but x has {len(entry['x'])}")
            if isinstance(raw["sigma"], (list, tuple)):
                entry["sigma"] = _number_list(raw["sigma"], where, "sigma")
                if len(entry["sigma"]) != len(entry["x"]):
                    raise ScoriaInputError(f"{where}: field 'sigma': has {len(entry['sigma'])} values, "
                                           f"expected 1 or {len(entry['x'])}")
            else:
                entry["sigma"] = [_number(raw["sigma"], where, "sigma")] * len(entry["x"])
            if any(s <= 0 for s in entry["sigma"]):
                raise ScoriaInputError(f"{where}: field 'sigma': every sigma must be > 0")
            _check_range(name, entry["y"], where, "y")
            entry.setdefault("x_units", CURVES[name][2])
        else:
            if "value" not in raw:
                raise ScoriaInputError(f"{where}: field 'value' is missing (a scalar observable)")
            entry["value"] = _number(raw["value"], where, "value")
            entry["sigma"] = _number(raw["sigma"], where, "sigma")
            if entry["sigma"] <= 0:
                raise ScoriaInputError(f"{where}: field 'sigma': must be > 0 (got {entry['sigma']})")
            _check_range(name, [entry["value"]], where, "value")
        if "sigma_dof" in raw:
            n_pts = len(entry["x"]) if name in CURVES else 1
            dofs = (_number_list(raw["sigma_dof"], where, "sigma_dof")
                    if isinstance(raw["sigma_dof"], (list, tuple)) else [_number(raw["sigma_dof"], where, "sigma_dof")])
            if len(dofs) not in (1, n_pts):
                raise ScoriaInputError(f"{where}: field 'sigma_dof': has {len(dofs)} values, expected 1 or {n_pts}")
            if any(d < 1 for d in dofs):
                raise ScoriaInputError(f"{where}: field 'sigma_dof': the dof of an estimated sigma is >= 1 "
                                       f"(the sd of n runs has n - 1; leave it out for an exact sigma)")
            entry["sigma_dof"] = (dofs * n_pts if len(dofs) == 1 else dofs) if name in CURVES else dofs[0]
        if samples is not None and raw["sample"] not in samples:
            raise ScoriaInputError(f"{where}: field 'sample': {raw['sample']!r} is not a sample of "
                                   f"params/samples/ (known: {', '.join(samples)})")
        key = observable_key(entry)
        if key in seen:
            raise ScoriaInputError(f"{where}: duplicate of observables[{seen[key]}] ({key_label(key)})")
        seen[key] = i
        entry["index"] = i
        out.append(entry)
    return out


def load_measurements(path):
    """Read and validate a measurements file; return the list of observables (see :func:`validate`)."""
    try:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    except OSError as exc:
        raise ScoriaInputError(f"{path}: cannot read the measurements file ({exc.strerror})")
    except UnicodeDecodeError:
        raise ScoriaInputError(f"{path}: not a text file (expected a measurements YAML)") from None
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        at = f" (line {mark.line + 1})" if mark is not None else ""
        raise ScoriaInputError(f"{path}{at}: not valid YAML: {getattr(exc, 'problem', exc)}")
    return validate(doc, path, _entry_lines(text), require_version=True)


def select(observables, names, path):
    """The observables whose ``name`` is in ``names`` (every test and sample), in file order;
    a name the file does not hold is an error naming the file (``--only``).

    >>> obs = [{"name": "porosity"}, {"name": "gsd"}, {"name": "porosity"}]
    >>> len(select(obs, ["porosity"], "m.yaml"))
    2
    """
    have = {o["name"] for o in observables}
    missing = [n for n in names if n not in have]
    if missing:
        raise ScoriaInputError(f"--only {missing[0]}: {path} has no such observable "
                               f"(it has: {', '.join(sorted(have))})")
    return [o for o in observables if o["name"] in set(names)]


def _plain(entry):
    """An observable as it is written to file (no internal fields, plain floats)."""
    out = {}
    for k, v in entry.items():
        if k == "index":
            continue
        if isinstance(v, np.ndarray):
            v = v.tolist()
        elif isinstance(v, np.generic):
            v = v.item()
        out[k] = v
    return out


def save_measurements(path, observables, description=""):
    """Validate and atomically write a measurements file."""
    doc = {"format_version": FORMAT_VERSION, "description": description,
           "observables": [_plain(e) for e in observables]}
    validate(yaml.safe_load(yaml.safe_dump(doc)), path)
    write_text(path, HEADER + " (schema: scoria.measurements)\n"
               + yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=100))


def parse_noise(spec):
    """``--noise-from`` value: a float fraction (relative sigma) or a measurements file path.

    >>> parse_noise("0.05")
    ('fraction', 0.05)
    """
    try:
        frac = float(spec)
    except (TypeError, ValueError):
        return ("file", load_measurements(spec))
    if not (0 <= frac < 1):
        raise ScoriaInputError(f"--noise-from: fraction {spec} must be in [0, 1)")
    return ("fraction", frac)


def _noise_sigma(noise, key, x, value):
    """Per-point noise sigma for observable ``key`` (array like ``value``), or None if no noise."""
    if noise is None:
        return None
    mode, data = noise
    if mode == "fraction":
        return data * np.abs(value)
    for m in data:
        if observable_key(m) == key:
            if x is None:
                return np.full_like(value, m["sigma"]) if np.ndim(value) else m["sigma"]
            return np.interp(x, m["x"], m["sigma"])
    for m in data:   # same observable of another sample/test: its sigma is still a realistic size
        if m["name"] == key[0] and (x is None) == ("value" in m):
            return m["sigma"] if x is None else np.full(len(x), float(np.median(m["sigma"])))
    return None


#: Fewer runs than this in a group make its seed sd a loose estimate of the one-run scatter (2 runs:
#: 1 dof, the sd falls within 0.06-1.96 x the true one 90 % of the time); from-runs notes it. In
#: the hidden-effect study two clump heaps gave an angle sd of 0.15 deg where 4 reruns at the
#: same strength gave 2.1 deg, and that understated sigma failed every rerun near the truth.
MIN_SD_RUNS = 4


def satterthwaite_dof(var_a, dof_a, var_b, dof_b):
    """Welch-Satterthwaite dof of the variance sum var_a + var_b, each estimated on its dof
    (``inf``: exact); ``inf`` where neither part is estimated or the estimated ones are 0.
    Arrays broadcast.

    >>> float(satterthwaite_dof(1.0, 3, 1.0, float("inf")))     # an exact part adds dof: 3 x 2^2
    12.0
    """
    va, vb = np.asarray(var_a, float), np.asarray(var_b, float)
    da, db = np.asarray(dof_a, float), np.asarray(dof_b, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        den = np.where(np.isinf(da), 0.0, va ** 2 / da) + np.where(np.isinf(db), 0.0, vb ** 2 / db)
        return np.where(den > 0, (va + vb) ** 2 / np.where(den > 0, den, 1.0), np.inf)


def sd_ratio_range(n_runs, level=0.90):
    """Central ``level`` range of (sample sd / true sd) for ``n_runs`` normal draws: the sample
    variance times (n - 1) over the true one is chi^2 with n - 1 dof.

    >>> [round(v, 2) for v in sd_ratio_range(2)]
    [0.06, 1.96]
    >>> [round(v, 2) for v in sd_ratio_range(4)]
    [0.34, 1.61]
    """
    from scipy import stats
    dof = n_runs - 1
    tail = (1 - level) / 2
    return tuple(float(np.sqrt(stats.chi2.ppf(q, dof) / dof)) for q in (tail, 1 - tail))


def from_runs(run_dirs, noise=None, seed=0, names=None, sigma_floor=1e-9, skipped=None, notes=None):
    """Build observables from simulated runs (grouped by test and sample).

    Parameters
    ----------
    run_dirs : list of run folders (with meta.yaml and analysis JSON).
    noise : None or the result of :func:`parse_noise`; Gaussian noise of that sigma is added to
        the value and added in quadrature to the sigma.
    seed : int, seed of the noise.
    names : optional list of observable names to keep (default: every simulated observable;
        ``Gs``, a model input, only if named).
    skipped : optional list; observables left out because they have no uncertainty are appended
        (only when ``names`` is not given; a named one without uncertainty is an error).
    notes : optional list; one sentence is appended per test and sample whose sigmas are the sd
        of fewer than ``MIN_SD_RUNS`` runs (see :func:`sd_ratio_range`).

    The value is the mean over the runs of a group; sigma is the seed-to-seed standard deviation
    (the scatter of one specimen, what a laboratory repeat would show) or, for a single run, its
    Monte Carlo sigma; then noise is added. The source names the runs and how many the sd is of.
    """
    from .runs import group_by_test, load_all
    runs = load_all(run_dirs)
    rng = np.random.default_rng(seed)
    out = []
    for (test, sample), group in sorted(group_by_test(runs).items()):
        ids = ", ".join(r["id"] for r in group)
        if notes is not None and 2 <= len(group) < MIN_SD_RUNS:
            lo, hi = sd_ratio_range(len(group))
            notes.append(f"{test} {sample}: each sigma holds the seed sd of {len(group)} runs "
                         f"({len(group) - 1} dof): 90 % of such sds lie within {lo:.2f}-{hi:.2f} x the "
                         f"true one-run scatter ({MIN_SD_RUNS} runs: "
                         + "-".join(f"{v:.2f}" for v in sd_ratio_range(MIN_SD_RUNS)) + " x)")
        for name in OBSERVABLES:
            if (names and name not in names) or (not names and name == "Gs"):
                continue
            stats = simulated_statistic(group, name)
            if stats is None:
                continue
            x, mean, scatter, _ = stats
            key = (name, test, sample)
            sigma = np.asarray(scatter, float)
            extra = _noise_sigma(noise, key, x, mean)
            value = np.asarray(mean, float).copy()
            n_sd = len([r for r in group if name in r["values"]])
            # the seed sd of n runs is an estimate on n - 1 dof; exact noise added to it raises the
            # dof of the sum (Welch-Satterthwaite), so compare can take the residual as Student's t
            dof = np.full(np.shape(sigma), float(n_sd - 1)) if n_sd >= 2 else None
            if extra is not None:
                extra = np.asarray(extra, float)
                value = value + rng.normal(0.0, 1.0, np.shape(value)) * extra
                total = np.sqrt(sigma ** 2 + extra ** 2)
                if dof is not None:
                    dof = satterthwaite_dof(sigma ** 2, dof, extra ** 2, np.inf)
                sigma = total
            if np.any(sigma <= sigma_floor) and not names:
                if skipped is not None:
                    skipped.append(f"{key_label(key)} (no seed scatter or Monte Carlo sigma)")
                continue
            if np.any(sigma <= sigma_floor):
                raise ScoriaInputError(
                    f"{key_label(key)}: no uncertainty available from {len(group)} run(s) ({ids}); "
                    "give several seeds or --noise-from FRACTION|FILE")
            entry = {"name": name, "test": test, "sample": sample}
            if x is None:
                entry.update(value=float(value), sigma=float(sigma))
                entry["units"] = SCALARS[name][0]
            else:
                entry.update(x=[float(v) for v in x], y=[float(v) for v in value],
                             sigma=[float(v) for v in sigma], x_units=CURVES[name][2])
                entry["units"] = CURVES[name][3]
            if dof is not None and np.all(np.isfinite(dof)):
                entry["sigma_dof"] = float(dof) if x is None else [float(v) for v in dof]
            entry.update(kind="synthetic", source=f"scoria measurements from-runs: {ids}"
                         + (f"; sigma: seed sd of {n_sd} runs" if n_sd >= 2 else "; sigma: Monte Carlo")
                         + (f"; noise {noise[0]} seed {seed}" if noise else "")
                         + f"; {datetime.date.today().isoformat()}")
            out.append(entry)
    if not out:
        raise ScoriaInputError("from-runs: the runs produced none of the known observables "
                               f"({', '.join(OBSERVABLES)}); run 'scoria analyze' on them first")
    return out


