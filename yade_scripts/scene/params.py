"""Run parameters: load the YAML layers, merge them, apply overrides, validate.

Definition: the params of a run of ``yade_scripts/<command>.py`` are the deep merge, later
layers winning, of

    params/base.yaml <- params/samples/<sample>.yaml <- params/profiles/<profile>.yaml
    <- params/<command>/<profile>.yaml (if it exists) <- --params FILE
    <- --set / --effect / --no-effect <- a yade-batch table row

Keys are dotted paths (``material.mu_f``); short aliases (ALIASES) keep working, and
``<effect>.<param>`` addresses a parameter of an effect. A file may only set keys that
base.yaml defines, except the sample's ``gsd`` section, the ``effects`` section and command
files ``params/<command>/*.yaml`` (which may add their own sections, e.g. ``repose``). A value
must have the type of its default; RANGES bounds the physical ones. Every error is a
ParamsError whose one-line message names the file (and line) or the option and the field.

Pure Python (PyYAML + numpy): imported by the launcher (no yade) and by the yade scripts.

Example
-------
>>> p = resolve("specimen", "sample1", "smoke", sets=["mu_r=0.3"])   # doctest: +SKIP
>>> p["effects"]["rolling_resistance"]["mu_r"]                         # doctest: +SKIP
0.3
"""
import copy
import math
import os

import yaml

from . import gsd as gsd_mod
from .preparation import METHODS as PREPARATION_METHODS     # the specimen preparation methods

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PARAMS_DIR = os.path.join(ROOT, "params")

ALIASES = {
    "mu_f": "material.mu_f",
    "kn": "material.kn",
    "ks": "material.ks",
    "mu_r": "rolling_resistance.mu_r",
    "damping": "numerics.damping",
    "density_scaling": "numerics.density_scaling",
    "seed": "seed",
}

# key: (lower, upper, units, lower_inclusive); None = unbounded
RANGES = {
    "seed": (0, 2 ** 31 - 1, "-", True),
    "material.density": (0.0, None, "kg/m3", False),
    "material.Gs": (0.0, None, "-", False),
    "material.mu_f": (0.0, 10.0, "-", True),
    "material.kn": (0.0, None, "N/m", False),
    "material.ks": (0.0, None, "N/m", False),
    "material.E_c": (0.0, None, "Pa", False),
    "material.alpha_kr": (0.0, None, "-", True),
    "material.alpha_ktw": (0.0, None, "-", True),
    "walls.mu": (0.0, 10.0, "-", True),
    "walls.young_factor": (1.0, None, "-", True),
    "numerics.damping": (0.0, 0.99, "-", True),
    "numerics.dt_safety": (0.0, 1.0, "-", False),
    "numerics.density_scaling": (1.0, 1.0e6, "-", True),
    "numerics.unload_steps": (0, None, "steps", True),
    "numerics.unload_release_steps": (0, None, "steps", True),
    "numerics.final_dt_safety": (0.0, 1.0, "-", False),
    "numerics.rotational_dt_safety": (0.0, 1.0, "-", False),
    "numerics.rotational_contacts": (1.0, 12.0, "contacts", True),
    "numerics.final_damping": (0.0, 0.99, "-", True),
    "numerics.rattler_quench_every": (0, None, "steps", True),
    "numerics.handover_uf_factor": (1.0, None, "-", True),
    "numerics.handover_ke_factor": (1.0, None, "-", True),
    "numerics.handover_skeleton_ke_factor": (0.0, None, "-", False),
    "numerics.cloud_window_every": (0, None, "steps", True),
    "numerics.bed_sleep_every": (0, None, "steps", True),
    "numerics.bed_sleep_speed": (0.0, None, "m/s", False),
    "numerics.collider_target_interv": (-1, None, "steps", True),
    "numerics.collider_verlet_dist": (-10.0, 1.0, "m or -Rmin", True),
    "numerics.final_rattler_ke_factor": (1.0, None, "-", True),
    "specimen.box_side": (0.0, None, "m", False),
    "specimen.target_height": (0.0, None, "m", False),
    "specimen.expected_porosity": (0.0, 0.99, "-", False),
    "specimen.cloud_porosity": (0.0, 0.99, "-", False),
    "specimen.size_scale": (0.0, None, "-", False),
    "specimen.truncate_below_mm": (0.0, None, "mm", False),
    "specimen.top_percentile": (0.0, 100.0, "%", True),
    "preparation.fill_mu_f": (0.0, 10.0, "-", True),
    "preparation.fill_mu_r": (0.0, 1.5, "-", True),
    "preparation.relax_porosity": (0.3, 0.7, "-", True),
    "preparation.growth_stages": (1, 1000, "-", True),
    "preparation.relax_overlap": (0.0, 0.5, "-", False),
    "equilibrium.unbalanced_force_max": (0.0, None, "-", False),
    "equilibrium.kinetic_energy_ratio_max": (0.0, None, "-", False),
    "equilibrium.consecutive_checks": (1, None, "-", True),
    "equilibrium.check_every_steps": (1, None, "steps", True),
    "equilibrium.max_steps": (1, None, "steps", True),
    "equilibrium.max_simulated_time": (0.0, None, "s", False),
    "equilibrium.settled_speed": (0.0, None, "m/s", False),
    "run.progress_interval_s": (0.0, 10.0, "s", False),
    "run.checkpoint_interval_s": (0.0, None, "s", True),
}


OPEN_SECTIONS = ("gsd", "effects")     # sections whose keys base.yaml does not list


class ParamsError(ValueError):
    """Bad parameters; the message is one line naming the file/option and the field."""


# ----------------------------------------------------------------------------- YAML layers

def _key_lines(node, prefix=""):
    """Map dotted key -> 1-based line for a composed YAML mapping node."""
    out = {}
    if isinstance(node, yaml.MappingNode):
        for knode, vnode in node.value:
            key = prefix + str(knode.value)
            out[key] = knode.start_mark.line + 1
            out.update(_key_lines(vnode, key + "."))
    return out


def _display(path):
    """A path as shown in messages: relative to the project root when inside it."""
    rel = os.path.relpath(os.path.abspath(path), ROOT)
    return path if rel.startswith("..") else rel


def load_yaml(path):
    """(data, {dotted key: line}) of a YAML mapping file; ParamsError for missing/malformed."""
    from .table import read_text
    rel = _display(path)
    try:
        text = read_text(path, ParamsError, "text (UTF-8) YAML file")
    except ParamsError as exc:
        raise ParamsError(str(exc).replace(path, rel, 1)) from None
    try:
        data = yaml.safe_load(text)
        node = yaml.compose(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{rel}:{mark.line + 1}" if mark is not None else rel
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ParamsError(f"{where}: malformed YAML ({problem})") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ParamsError(f"{rel}:1: expected a mapping of parameters, got {type(data).__name__}")
    return data, _key_lines(node)


def _flatten(d, prefix=""):
    out = {}
    for k, v in d.items():
        key = prefix + str(k)
        if isinstance(v, dict) and str(k) not in ("effects",) and not key.startswith("effects."):
            if key == "gsd":
                out[key] = v
                continue
            out.update(_flatten(v, key + "."))
        else:
            out[key] = v
    return out


def changed_keys(old, new):
    """{dotted key: (old value, new value)} where two params dicts differ (keys of either).

    >>> changed_keys({"a": {"b": 1, "c": 2}}, {"a": {"b": 1, "c": 3}, "d": 0})
    {'a.c': (2, 3), 'd': (None, 0)}
    """
    flat_old, flat_new = _flatten(old), _flatten(new)
    return {k: (flat_old.get(k), flat_new.get(k)) for k in sorted(set(flat_old) | set(flat_new))
            if flat_old.get(k) != flat_new.get(k)}


def get(params, dotted, default=None):
    """Value at a dotted key of a nested params dict (``default`` if absent)."""
    cur = params
    for part in dotted.split("."):
        if not isinstance(cur, dict) or part not in cur:
            return default
        cur = cur[part]
    return cur


def _set(params, dotted, value):
    parts = dotted.split(".")
    cur = params
    for part in parts[:-1]:
        cur = cur.setdefault(part, {})
    cur[parts[-1]] = value


def _is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _number_literal(value):
    """A string that is a Python float literal ('1e7', 'inf', '1_000') as a number, else as is.

    YAML 1.1 reads 1e7 (no dot) as a string; every literal Python's float() accepts is a number.
    """
    if isinstance(value, str):
        for conv in (int, float):
            try:
                return conv(value.strip())
            except ValueError:
                pass
    return value


def _type_ok(default, value):
    if default is None or value is None:
        return True
    if isinstance(default, bool):
        return isinstance(value, bool)
    if isinstance(default, float):
        return _is_number(value)
    if isinstance(default, int):
        # a whole number written as a float literal (3.0, 1e6) is an int; 3.5 is not
        return _is_number(value) and (isinstance(value, int) or
                                      (math.isfinite(value) and float(value).is_integer()))
    return isinstance(value, type(default))


def _coerce(default, value):
    if isinstance(default, float) and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if isinstance(default, int) and not isinstance(default, bool) and isinstance(value, float):
        return int(value)
    return value


def _type_error(where, key, default, value):
    if isinstance(default, int) and not isinstance(default, bool) and _is_number(value):
        return ParamsError(f"{where}: {key} must be a whole number (int like its default {default!r}), "
                           f"got {value!r}")
    return ParamsError(f"{where}: {key} must be {type(default).__name__} like its default "
                       f"{default!r}, got {value!r}")


class _Resolver:
    """Accumulates layers, remembering where each key was last set (for error messages)."""

    def __init__(self):
        self.params = {}
        self.where = {}          # dotted key -> "file:line" or "--set ..." or "table:line"

    def merge_file(self, path, may_add=False):
        data, lines = load_yaml(path)
        rel = _display(path)
        self.merge(data, lambda k: f"{rel}:{lines.get(k, 1)}", may_add=may_add, origin=rel)

    def merge(self, data, where_of, may_add=False, origin=""):
        for key, value in _flatten(data).items():
            top = key.split(".")[0]
            if top == "effects":
                self._merge_effects(value, where_of)
                continue
            if top == "gsd" or may_add or not self.params:
                pass
            elif get(self.params, key, _MISSING) is _MISSING:
                raise ParamsError(f"{where_of(key)}: unknown parameter '{key}'")
            self.set(key, value, where_of(key), must_exist=False)
            if top == "gsd" and isinstance(value, dict):
                for sub in value:
                    self.where[f"gsd.{sub}"] = where_of(f"gsd.{sub}")

    def _merge_effects(self, value, where_of):
        if value is None:
            return
        if not isinstance(value, dict):
            raise ParamsError(f"{where_of('effects')}: 'effects' must be a mapping {{name: {{param: value}}}}")
        eff = self.params.setdefault("effects", {})
        for name, pars in value.items():
            where = where_of(f"effects.{name}")
            if pars is False:
                eff.pop(name, None)
                continue
            if pars is None or pars is True:
                pars = {}
            if not isinstance(pars, dict):
                raise ParamsError(f"{where}: effects.{name} must be a mapping of parameters")
            eff.setdefault(name, {}).update(pars)
            self.where[f"effects.{name}"] = where

    def set(self, key, value, where, must_exist=True):
        old = get(self.params, key, _MISSING)
        if old is _MISSING and must_exist:
            raise ParamsError(f"{where}: unknown parameter '{key}'")
        if old is not _MISSING and _is_number(old) and isinstance(value, str):
            value = _number_literal(value)
        if old is not _MISSING and not _type_ok(old, value):
            raise _type_error(where, key, old, value)
        _set(self.params, key, _coerce(old, value) if old is not _MISSING else value)
        self.where[key] = where

    def override(self, key, value, where):
        """A --set / table override: alias or dotted key or <effect>.<param>."""
        key = ALIASES.get(key, key)
        first = key.split(".")[0]
        from effects import available   # local: effects imports nothing heavy
        if first in available() and first not in self.params:
            name, _, pname = key.partition(".")
            if not pname:
                raise ParamsError(f"{where}: '{key}' needs a parameter name ({name}.PARAM)")
            self.params.setdefault("effects", {}).setdefault(name, {})[pname] = value
            self.where[f"effects.{name}"] = where
            return
        self.set(key, value, where)


_MISSING = object()


def parse_value(text):
    """A --set value: parsed as YAML (0.3 -> float, true -> bool, [1, 2] -> list, abc -> str)."""
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        return text
    return _number_literal(value)       # YAML 1.1 reads 2e7 as a string: accept Python numbers


def resolve(command, sample, profile, params_file=None, sets=(), add_effects=(), no_effects=(),
            table_row=None, table_where="table"):
    """The validated params dict of one run (see the module docstring for the layering).

    ``sets`` are "key=value" strings; ``table_row`` is a dict {column: value} from a yade-batch
    table (``table_where`` names it, e.g. "params/batch/x.table:3"). Raises ParamsError.
    """
    r = _Resolver()
    r.merge_file(os.path.join(PARAMS_DIR, "base.yaml"), may_add=True)
    row = dict(table_row or {})
    sample = row.pop("sample", None) or sample
    profile = row.pop("profile", None) or profile
    for kind, name in (("samples", sample), ("profiles", profile)):
        if not name and table_row is not None:
            raise ParamsError(f"{table_where}: no {kind[:-1]} (the table needs a column "
                              f"'{kind[:-1]}' with a value in every row, e.g. '{_first(kind)}'; "
                              f"choose one of {_names(kind)})")
        if not name:
            raise ParamsError(f"--{kind[:-1]}: missing (choose one of {_names(kind)})")
        path = os.path.join(PARAMS_DIR, kind, f"{name}.yaml")
        if not isinstance(name, str) or not os.path.isfile(path):
            raise ParamsError(f"--{kind[:-1]} {name}: unknown {kind[:-1]} (no params/{kind}/{name}.yaml;"
                              f" choose one of {_names(kind)})")
        r.merge_file(path)
    cmd_file = os.path.join(PARAMS_DIR, command, f"{profile}.yaml")
    if os.path.isfile(cmd_file):
        r.merge_file(cmd_file, may_add=True)
    if params_file:
        r.merge_file(os.path.abspath(params_file))
    for item in sets:
        key, eq, text = item.partition("=")
        if not eq or not key.strip():
            raise ParamsError(f"--set {item}: expected KEY=VALUE")
        r.override(key.strip(), parse_value(text.strip()), f"--set {item}")
    for name in add_effects:
        r.params.setdefault("effects", {}).setdefault(name, {})
        r.where[f"effects.{name}"] = f"--effect {name}"
    for name in no_effects:
        if name not in r.params.get("effects", {}):
            import effects as eff_mod
            if name not in eff_mod.available():
                raise ParamsError(f"--no-effect {name}: unknown effect (available: "
                                  f"{', '.join(sorted(eff_mod.available()))})")
        r.params.get("effects", {}).pop(name, None)
    for col, value in row.items():
        if col == "description":
            continue
        r.override(col, value, f"{table_where}: column '{col}'")
    r.params["command"] = command
    r.params["sample"] = sample
    r.params["profile"] = profile
    validate(r.params, r.where)
    return r.params


def names(kind):
    """The sample or profile names available: ``kind`` 'samples' or 'profiles' (params/<kind>/)."""
    folder = os.path.join(PARAMS_DIR, kind)
    return sorted(f[:-5] for f in os.listdir(folder) if f.endswith(".yaml")) if os.path.isdir(folder) else []


def _names(kind):
    return ", ".join(names(kind)) or "(none)"


def _first(kind):
    return (names(kind) or ["NAME"])[0]


#: The smallest container width, in Dmax (the largest grain after size_scale): the specimen's box
#: side and the repose fill cloud's side (the square inscribed in the cylinder, sqrt(2) R). Below
#: 1 Dmax the loose cloud cannot be drawn at all (YADE would crash); below 2 the "specimen" is a
#: column of single grains. The smoke profiles use 3.1 (box) and 3.0 (repose).
MIN_WIDTH_DMAX = 2.0


def grain_dmax(params):
    """Largest grain diameter (m) the run can draw: the target GSD's Dmax x size_scale."""
    sieve, passing = target_gsd(params)
    top = next(d for d, p in zip(sieve, passing) if p >= 100.0 - 1e-9)
    return top * 1e-3 * (get(params, "specimen.size_scale", 1.0) or 1.0)


def _check_geometry(params, loc):
    """The container must hold the GSD (MIN_WIDTH_DMAX); ParamsError naming the key otherwise."""
    command = params.get("command")
    dmax = grain_dmax(params)
    need = MIN_WIDTH_DMAX * dmax
    how = (f"grains up to Dmax = {dmax * 1e3:.4g} mm (the target GSD's largest sieve x "
           f"specimen.size_scale {get(params, 'specimen.size_scale', 1.0):g})")
    side = get(params, "specimen.box_side")
    if command == "specimen" and _is_number(side) and side < need:
        raise ParamsError(f"{loc('specimen.box_side')}: specimen.box_side = {side:g} m cannot hold the GSD: "
                          f"{how} need a box side of at least {MIN_WIDTH_DMAX:g} Dmax = {need:.4g} m")
    radius = get(params, "repose.cylinder_radius")
    if command == "repose" and _is_number(radius) and radius > 0 and math.sqrt(2.0) * radius < need:
        rmin = need / math.sqrt(2.0)
        raise ParamsError(f"{loc('repose.cylinder_radius')}: repose.cylinder_radius = {radius:g} m cannot hold "
                          f"the GSD: {how} need a fill square (sqrt(2) R) of at least {MIN_WIDTH_DMAX:g} "
                          f"Dmax, i.e. a radius of at least {rmin:.4g} m")


def _check_finite(node, key, loc):
    """Every number of the params tree is finite (NaN and inf are refused, naming the key)."""
    if isinstance(node, dict):
        for k, v in node.items():
            _check_finite(v, f"{key}.{k}" if key else str(k), loc)
    elif isinstance(node, (list, tuple)):
        for i, v in enumerate(node):
            if isinstance(v, float) and not math.isfinite(v):
                raise ParamsError(f"{loc(key)}: {key}[{i}] must be a finite number, got {v!r}")
            if isinstance(v, (dict, list, tuple)):
                _check_finite(v, key, loc)
    elif isinstance(node, float) and not math.isfinite(node):
        raise ParamsError(f"{loc(key)}: {key} must be a finite number, got {node!r}")


def snapshot_factors(value):
    """The factors of run.snapshot_final_ke_factor as a list: null -> [], F -> [F], a list as is.

    >>> snapshot_factors(None), snapshot_factors(10), snapshot_factors([10, 3])
    ([], [10], [10, 3])
    """
    return value if isinstance(value, list) else [] if value is None else [value]


def validate(params, where=None):
    """Check ranges, the GSD table and the effects; normalises ``params['effects']`` in place."""
    where = where or {}

    def loc(key):
        w = where.get(key)
        while w is None and "." in key:
            key = key.rsplit(".", 1)[0]
            w = where.get(key)
        return w or "params"

    _check_finite(params, "", loc)
    for key, (lo, hi, units, lo_incl) in RANGES.items():
        value = get(params, key, _MISSING)
        if value is _MISSING or value is None:
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ParamsError(f"{loc(key)}: {key} must be a finite number ({units}), got {value!r}")
        below = value < lo if lo_incl else value <= lo
        if (lo is not None and below) or (hi is not None and value > hi):
            rng = f"{'[' if lo_incl else '('}{lo}, {hi if hi is not None else 'inf'}]"
            raise ParamsError(f"{loc(key)}: {key} = {value!r} is out of range {rng} {units}")
    g = params.get("gsd")
    if not isinstance(g, dict) or "sieve_mm" not in g or "passing_percent" not in g:
        raise ParamsError(f"{loc('gsd')}: gsd needs sieve_mm and passing_percent lists")
    try:
        gsd_mod.check_curve(g["sieve_mm"], g["passing_percent"], where="gsd")
    except (ValueError, TypeError) as exc:
        raise ParamsError(f"{loc('gsd.passing_percent')}: {exc}") from None
    cut = get(params, "specimen.truncate_below_mm")
    if cut is not None and cut >= max(g["sieve_mm"]):
        raise ParamsError(f"{loc('specimen.truncate_below_mm')}: specimen.truncate_below_mm = {cut} "
                          f"removes the whole GSD (Dmax {max(g['sieve_mm'])} mm)")
    _check_geometry(params, loc)
    if (get(params, "numerics.bed_sleep_every", 0) or 0) > 0 and "clumps" in (params.get("effects") or {}):
        raise ParamsError(f"{loc('numerics.bed_sleep_every')}: numerics.bed_sleep_every > 0 with the clumps "
                          f"effect: the bed-sleep device does not handle clumps (scene/bed_sleep.py); set it to 0")
    snap = get(params, "run.snapshot_final_ke_factor")
    factors = snapshot_factors(snap)
    if not all(isinstance(f, (int, float)) and not isinstance(f, bool) and math.isfinite(f) and f > 1.0
               for f in factors) or len(set(factors)) != len(factors) or snap == []:
        raise ParamsError(f"{loc('run.snapshot_final_ke_factor')}: run.snapshot_final_ke_factor must be null, "
                          f"a number > 1 or a list of distinct numbers > 1, got {snap!r}")
    method = get(params, "preparation.method", "gravity")
    if method not in PREPARATION_METHODS:
        raise ParamsError(f"{loc('preparation.method')}: preparation.method must be one of "
                          f"{', '.join(PREPARATION_METHODS)}, got {method!r}")
    if method == "relax_in_box" and not (get(params, "preparation.relax_porosity")
                                         < get(params, "specimen.cloud_porosity")):
        raise ParamsError(f"{loc('preparation.relax_porosity')}: relax_in_box grows the grains from a "
                          f"cloud at specimen.cloud_porosity ({get(params, 'specimen.cloud_porosity')}), "
                          f"so preparation.relax_porosity must be smaller, got "
                          f"{get(params, 'preparation.relax_porosity')}")
    import effects as eff_mod
    try:
        params["effects"] = eff_mod.validate(params.get("effects") or {})
    except eff_mod.EffectError as exc:
        name = getattr(exc, "effect", None)
        raise ParamsError(f"{loc('effects.' + name) if name else loc('effects')}: {exc}") from None
    return params


def target_gsd(params):
    """The GSD the run aims at (after the profile's truncation), sizes in mm of the REAL grains.

    Returns (sieve_mm, passing_percent) as lists.
    """
    g = params["gsd"]
    return gsd_mod.truncate_below(g["sieve_mm"], g["passing_percent"],
                                  get(params, "specimen.truncate_below_mm"))


def describe_scaling(params):
    """One line telling how the profile reduces the paper's specimen (printed by the scripts)."""
    sp = params["specimen"]
    sieve, passing = target_gsd(params)
    cut = sp.get("truncate_below_mm")
    parts = [f"box side {sp['box_side']:.3g} m, target height {sp['target_height']:.3g} m"]
    parts.append(f"GSD truncated below {cut:g} mm (fines removed, curve renormalised)" if cut
                 else "full GSD")
    if sp.get("size_scale", 1.0) != 1.0:
        parts.append(f"grain sizes x {sp['size_scale']:g}")
    parts.append(f"density scaling x {params['numerics']['density_scaling']:g}, "
                 f"dt = {params['numerics']['dt_safety']:g} PWaveTimeStep (at most "
                 f"{params['numerics']['rotational_dt_safety']:g} x the rotational critical step)")
    if sp.get("note"):
        parts.append(str(sp["note"]))
    return f"profile {params['profile']}: " + "; ".join(parts)


def dump(params, path):
    """Write params as YAML (atomic: temporary name then rename)."""
    tmp = f"{path}.part{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as fh:
        yaml.safe_dump(to_plain(params), fh, sort_keys=False)
    os.replace(tmp, path)


def to_plain(obj):
    """Plain Python types (numpy scalars/arrays -> float/list) for YAML/JSON."""
    if isinstance(obj, dict):
        return {str(k): to_plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_plain(v) for v in obj]
    if hasattr(obj, "tolist"):
        return obj.tolist()
    return copy.copy(obj)
