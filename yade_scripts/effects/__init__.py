"""Physical effects as plug-ins: discovery, validation and application to a SceneSpec.

Definition (docs/effects_api.md): every ``yade_scripts/effects/<name>.py`` defines NAME (== file
name), SUMMARY, PARAMS {param: {default, range [lo, hi], units, doc}} and ``apply(spec, **params)``
which changes the pure-Python SceneSpec. Optional keys: ``choices`` (allowed values, e.g. of a
string switch) and ``omit_default`` (True: a parameter left at its default is not recorded, so
adding a switch leaves existing runs' ``effects`` unchanged; apply() must default it). Optional
module attribute DIAGNOSIS {strength: a PARAMS key, absent_at: a number or a dotted params key,
plan: [two strengths in range], optional uncapped_with: [effect names] with plan_uncapped: [two
strengths]} makes the effect a default candidate of ``scoria diagnose`` (``listing()``,
``launch.py effects --json``); ``uncapped_with`` names the effects that, in a baseline without
this one, give it an unbounded strength (the twisting moment of a moment-law contact is an
uncapped spring), where it is planned at ``plan_uncapped`` instead (docs/effects_api.md). No
registry to edit: files are discovered. Effects are applied in the order listed in
``params['effects']``.

Example
-------
>>> sorted(available())[:1]                                  # doctest: +SKIP
['rolling_resistance']
>>> validate({"rolling_resistance": {}})                     # doctest: +SKIP
{'rolling_resistance': {'mu_r': 0.6}}
"""
import importlib
import math
import os

_HERE = os.path.dirname(os.path.abspath(__file__))


class EffectError(ValueError):
    """Unknown effect or parameter, wrong type or out-of-range value (``effect`` names it)."""

    def __init__(self, message, effect=None):
        super().__init__(message)
        self.effect = effect


def available():
    """{name: module} of every effect file in this folder."""
    out = {}
    for fname in sorted(os.listdir(_HERE)):
        if fname.endswith(".py") and not fname.startswith("_"):
            name = fname[:-3]
            mod = importlib.import_module(f"{__name__}.{name}")
            if getattr(mod, "NAME", None) != name:
                raise EffectError(f"effects/{fname}: NAME must be '{name}'", name)
            _check_diagnosis(fname, mod)
            out[name] = mod
    return out


def _check_diagnosis(fname, mod):
    diag = getattr(mod, "DIAGNOSIS", None)
    if diag is None:
        return
    param = diag.get("strength")
    meta = mod.PARAMS.get(param)
    if meta is None or not meta.get("range"):
        raise EffectError(f"effects/{fname}: DIAGNOSIS strength {param!r} is not a PARAMS key with a range", mod.NAME)
    lo, hi = meta["range"]
    plan = diag.get("plan")
    if not (isinstance(plan, list) and len(plan) == 2 and all(lo <= v <= hi for v in plan)):
        raise EffectError(f"effects/{fname}: DIAGNOSIS plan must be two strengths within [{lo}, {hi}]", mod.NAME)
    if not isinstance(diag.get("absent_at"), (int, float, str)):
        raise EffectError(f"effects/{fname}: DIAGNOSIS absent_at must be a number or a dotted params key", mod.NAME)
    uncapped = diag.get("uncapped_with", [])
    if not (isinstance(uncapped, list) and all(isinstance(e, str) and e != mod.NAME for e in uncapped)):
        raise EffectError(f"effects/{fname}: DIAGNOSIS uncapped_with must be a list of other effects' names", mod.NAME)
    plan = diag.get("plan_uncapped")
    if uncapped and not (isinstance(plan, list) and len(plan) == 2 and all(lo <= v <= hi for v in plan)):
        raise EffectError(f"effects/{fname}: DIAGNOSIS plan_uncapped (the plan beside uncapped_with) must be "
                          f"two strengths within [{lo}, {hi}]", mod.NAME)


def listing():
    """Machine-readable listing of every effect: {name: {summary, params, diagnosis}} (JSON-able;
    ``diagnosis`` is None for an effect that is no default candidate of scoria diagnose).

    >>> sorted(listing()["rolling_resistance"]["diagnosis"])
    ['absent_at', 'plan', 'strength']
    """
    return {name: {"summary": mod.SUMMARY, "params": mod.PARAMS,
                   "diagnosis": getattr(mod, "DIAGNOSIS", None)}
            for name, mod in available().items()}


def validate(requested):
    """Ordered {name: {param: value}} with defaults filled in; EffectError on bad input."""
    mods = available()
    out = {}
    for name, values in (requested or {}).items():
        if name not in mods:
            raise EffectError(f"unknown effect '{name}' (available: {', '.join(sorted(mods))})", name)
        values = dict(values or {})
        given = set(values)
        spec = mods[name].PARAMS
        resolved = {}
        for pname, meta in spec.items():
            value = values.pop(pname, meta["default"])
            default = meta["default"]
            number = isinstance(value, (int, float)) and not isinstance(value, bool)
            if isinstance(value, str) and isinstance(default, (int, float)) and not isinstance(default, bool):
                try:                        # a float literal Python accepts ('1e3', 'nan')
                    value, number = float(value), True
                except ValueError:
                    pass
            if isinstance(default, bool):
                ok = isinstance(value, bool)
            elif isinstance(default, (int, float)):
                ok = number
            else:
                ok = isinstance(value, type(default))
            if not ok:
                raise EffectError(f"effect {name}: parameter {pname} must be "
                                  f"{type(default).__name__}, got {value!r}", name)
            if number and not math.isfinite(value):
                # NaN compares false with both ends of a range: refuse it (and inf) explicitly
                raise EffectError(f"effect {name}: {pname} must be a finite number "
                                  f"({meta.get('units', '-')}), got {value!r}", name)
            if isinstance(default, int) and not isinstance(default, bool) and isinstance(value, float):
                if not value.is_integer():
                    raise EffectError(f"effect {name}: {pname} must be a whole number, got {value!r}", name)
                value = int(value)
            rng = meta.get("range")
            if rng is not None and isinstance(value, (int, float)) and not isinstance(value, bool):
                lo, hi = rng
                if (lo is not None and value < lo) or (hi is not None and value > hi):
                    raise EffectError(f"effect {name}: {pname} = {value!r} is out of range "
                                      f"[{lo}, {hi}] {meta.get('units', '')}".rstrip(), name)
            choices = meta.get("choices")
            if choices is not None and value not in choices:
                raise EffectError(f"effect {name}: {pname} = {value!r} is not one of "
                                  f"{', '.join(map(str, choices))}", name)
            if isinstance(default, float) and isinstance(value, int):
                value = float(value)
            if meta.get("omit_default") and pname not in given and value == default:
                continue    # optional switch left at its default: not recorded, apply() defaults it
            resolved[pname] = value
        if values:
            raise EffectError(f"effect {name}: unknown parameter(s) {', '.join(sorted(values))} "
                              f"(known: {', '.join(spec) or 'none'})", name)
        out[name] = resolved
    return out


def apply_all(spec, requested):
    """Validate ``requested`` and apply the effects in order to ``spec``; records spec.applied."""
    mods = available()
    for name, values in validate(requested).items():
        mods[name].apply(spec, **values)
        spec.applied[name] = dict(values)
    return spec


def describe():
    """Human-readable list of every effect with its parameters, defaults, ranges and units."""
    lines = []
    for name, mod in available().items():
        lines.append(f"{name}: {mod.SUMMARY}")
        for pname, meta in mod.PARAMS.items():
            rng = meta.get("range")
            rng_txt = f", range {rng[0]}-{rng[1]}" if rng else ""
            lines.append(f"    {name}.{pname}: default {meta['default']!r} {meta.get('units', '')}"
                         f"{rng_txt}  {meta.get('doc', '')}".rstrip())
    return "\n".join(lines)
