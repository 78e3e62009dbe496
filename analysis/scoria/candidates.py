"""Candidates of a diagnosis: the model changes a plan varies, and which run belongs to which.

A candidate is one change of the baseline model, described by one strength (``--candidate TEXT``):

* ``NAME`` or ``NAME.PARAM=v1,v2``: an effect of the library (``cohesion``,
  ``cohesion.strength=5000,15000``), added to the baseline, or, when the baseline has it, one of
  its parameters changed (the effect is there but too weak: ``rolling_resistance.mu_r=0.8,1.2``).
  Strength = the parameter; neutral = where the effect is absent (the LIBRARY) or the baseline's,
  or none when the baseline gives the effect an unbounded strength (``UNCAPPED_WITH``:
  twisting_resistance beside rolling_resistance, whose twist spring has no cap): such a
  candidate is fitted to its own runs (an effect candidate has >= 2 levels anyway).
* ``SECTION.KEY=v1,v2``: any numeric params key (``material.mu_f=0.4,0.55``,
  ``specimen.truncate_below_mm=2.36,3.35``). Strength = the value; neutral = the baseline's.
* ``KEY=LEVEL``: a categorical choice (``preparation.method=fill_then_switch``,
  ``rolling_resistance.radius=pfc_effective``); ``KEY=A,B`` gives one candidate per level. A
  choice is on or off: the fingerprint is the difference of its runs from the baseline's, and the
  candidate is judged at that level only (strength 1, the baseline 0; nothing in between).
* ``reading.NAME=v1,v2``: a reading of the measurement rather than a model change
  (``reading.contact_tolerance=0.004,0.008``: what counts as a contact; :mod:`scoria.readings`).
  Its runs are the baseline's own, read at each strength: no simulation. Strength = the
  reading's value; neutral = its ``neutral`` (0: the DEM's own contacts). No context.
* ``...@OTHER=VALUE[@...]``: context, set on every run of the candidate but not varied
  (``preparation.fill_mu_f=0.1,0.3@preparation.method=fill_then_switch``). Such a candidate's
  baseline is not a point of its curve (gravity deposition is no fill friction), so its
  response is fitted to its own runs only (``anchored`` False), which needs >= 2 levels.

Which runs belong to a candidate (:func:`candidate_of`): the run's model settings minus the
baseline's of the same test and sample (:func:`model_diff`: seed, ``run.*`` and ``command``
ignored) must be exactly the candidate's key and context, plus, when the key belongs to an effect
the baseline does not have, any of that effect's own parameters (their defaults).

Units: a strength has its key's units (params/base.yaml; SI, ``*_mm`` in mm, Pa for cohesion).

>>> [c.name for c in parse_candidate("preparation.method=fill_then_switch")]
['preparation.method=fill_then_switch']
>>> c = parse_candidate("preparation.fill_mu_f=0.1,0.3@preparation.method=fill_then_switch")[0]
>>> c.kind, c.levels, c.context, c.anchored
('numeric', [0.1, 0.3], {'preparation.method': 'fill_then_switch'}, False)
"""
import math
import re
from typing import NamedTuple

import yaml

from .errors import ScoriaInputError
from .readings import READINGS, check_readable, check_reading, is_reading

#: Params sections that do not describe the model: they never make two runs different models.
NOT_MODEL = ("seed", "run", "command")
#: Params keys added after runs existed, with the value every earlier run had, so an older run
#: and a newer one of the same model are the same model (material.alpha_ktw: CohFrictMat's
#: default twist spring, params/base.yaml).
KEYS_ADDED_LATER = {"material.alpha_ktw": 2.0}

_KEY = re.compile(r"[A-Za-z_]\w*(\.[A-Za-z_]\w*)*\Z")


def _effects_library():
    """The effects' own listing (``launch.py effects --json``, committed as effects_library.json:
    the analysis side imports nothing from yade_scripts)."""
    import json
    import os
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "effects_library.json")) as fh:
        return json.load(fh)


EFFECTS = _effects_library()

#: The library of candidate effects diagnose knows, from each effect's DIAGNOSIS
#: (yade_scripts/effects/<name>.py): effect -> (strength parameter, the strength at which the
#: effect is absent, or the params key that gives it, default plan strengths). Units: the
#: parameter's (Pa for cohesion, the others dimensionless).
LIBRARY = {name: (e["diagnosis"]["strength"], e["diagnosis"]["absent_at"], tuple(e["diagnosis"]["plan"]))
           for name, e in EFFECTS.items() if e.get("diagnosis")}

#: effect -> the effects that, in a baseline without it, give it an unbounded strength (DIAGNOSIS
#: ``uncapped_with``): a moment-law contact (rolling_resistance) has an uncapped elastic twist
#: spring, eta_twist = infinity, so such a baseline is no point of twisting_resistance's axis.
UNCAPPED_WITH = {name: tuple(e["diagnosis"].get("uncapped_with", ())) for name, e in EFFECTS.items()
                 if e.get("diagnosis")}

#: Ranges of the numeric parameters of the library's effects (their PARAMS "range"): a candidate
#: strength outside is refused before a plan is written (the launcher would refuse the table row
#: after the other runs had started).
PARAM_RANGES = {name: {p: tuple(m["range"]) for p, m in EFFECTS[name]["params"].items() if m.get("range")}
                for name in LIBRARY}


def is_uncapped(effect, base_effects):
    """True when a baseline with ``base_effects`` has ``effect`` at an unbounded strength: it lacks
    the effect but has one of its UNCAPPED_WITH (twisting_resistance beside rolling_resistance).

    >>> is_uncapped("twisting_resistance", {"rolling_resistance": {}}), is_uncapped("twisting_resistance", {})
    (True, False)
    """
    return effect not in base_effects and any(e in base_effects for e in UNCAPPED_WITH.get(effect, ()))


def neutral_strength(effect, param, base_effects, base_params):
    """Strength of ``effect.param`` at which the baseline is unchanged: the baseline's own value if
    it has the effect; None (no such strength: the candidate is fitted to its own runs) if the
    baseline has an effect that makes this one unbounded (UNCAPPED_WITH); else the LIBRARY neutral
    (a number or a dotted params key), else 0.

    >>> neutral_strength("twisting_resistance", "eta_twist", {}, {})
    0.0
    >>> print(neutral_strength("twisting_resistance", "eta_twist", {"rolling_resistance": {"mu_r": 0.6}}, {}))
    None
    """
    if effect in base_effects and param in (base_effects[effect] or {}):
        return float(base_effects[effect][param])
    if is_uncapped(effect, base_effects):
        return None
    neutral = LIBRARY.get(effect, (None, 0.0))[1]
    if isinstance(neutral, str):
        node = base_params
        for part in neutral.split("."):
            node = node.get(part) if isinstance(node, dict) else None
        return float(node) if isinstance(node, (int, float)) else 0.0
    return float(neutral)


class Candidate(NamedTuple):
    """One candidate model change (see the module docstring)."""
    name: str        #: its label in the diagnosis
    key: str         #: the params key (table column) the plan varies, e.g. 'cohesion.strength'
    levels: list     #: plan strengths (numbers) or the one level of a categorical choice
    context: dict    #: other keys set on every run of the candidate {key: value}
    kind: str        #: 'effect' | 'numeric' | 'categorical' | 'reading'

    @property
    def anchored(self):
        """True when the baseline is the candidate's neutral point: no context, or a choice
        (whose baseline is its level 0, context or not)."""
        return self.kind == "categorical" or not self.context

    @property
    def effect(self):
        """The effect the key belongs to (its first part, when that is a library effect), else None."""
        head = self.key.split(".", 1)[0]
        return head if head in EFFECTS else None

    def column_values(self, level):
        """{table column: value} of a run of this candidate at ``level``."""
        return {**self.context, self.key: level}

    def slug(self, level):
        """Plain run-folder name part: ``material.mu_f-0.4``, ``preparation.method=fill_then_switch``."""
        if self.kind == "effect" and "." not in self.name:
            head = f"{self.name}-{level:g}"
        elif self.kind == "categorical":
            head = f"{self.key}={level}"
        else:
            head = f"{self.key}-{level:g}"
        return "+".join([head] + [f"{k}={v}" for k, v in sorted(self.context.items())])


def _value(text, where):
    """A --candidate value: YAML scalar (number, true/false, or a plain word)."""
    try:
        v = yaml.safe_load(text)
    except yaml.YAMLError:
        v = None
    if isinstance(v, str) and v.lower().lstrip("+-.") in ("nan", "inf", "infinity"):
        v = None
    if isinstance(v, (bool, int, float, str)) and not (isinstance(v, float) and not math.isfinite(v)):
        return v
    raise ScoriaInputError(f"--candidate {where}: '{text}' is not a finite number or a plain word")


def _is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def parse_candidate(text):
    """``--candidate TEXT`` -> list of :class:`Candidate` (one per level of a categorical key).

    >>> parse_candidate("cohesion")[0].levels
    [5000.0, 15000.0]
    >>> [c.name for c in parse_candidate("rolling_resistance.radius=pfc_effective,yade_min")]
    ['rolling_resistance.radius=pfc_effective', 'rolling_resistance.radius=yade_min']
    """
    effects, library, ranges = EFFECTS, LIBRARY, PARAM_RANGES
    head, *ctx_parts = text.split("@")
    key, eq, vals = head.partition("=")
    if not _KEY.match(key):
        raise ScoriaInputError(f"--candidate {text}: expected NAME, NAME.PARAM=v1,v2 or SECTION.KEY=v1,v2"
                               "[@KEY=VALUE] with plain names (letters, digits, _)")
    context = {}
    for part in ctx_parts:
        k, eq2, v = part.partition("=")
        if not _KEY.match(k) or not eq2 or not v or "," in v:
            raise ScoriaInputError(f"--candidate {text}: context '@{part}' must be @KEY=VALUE (one value)")
        if k == key or k in context:
            raise ScoriaInputError(f"--candidate {text}: '{k}' is given twice")
        context[k] = _value(v, text)
    head_name = key.split(".", 1)[0]
    if is_reading(key):
        values = [_value(v.strip(), text) for v in vals.split(",") if v.strip()] if eq else []
        check_reading(key, values, f"--candidate {text}")
        if context:
            raise ScoriaInputError(f"--candidate {text}: a reading takes no context (it reads the baseline's runs)")
        if len(set(values)) < 2:
            raise ScoriaInputError(f"--candidate {text}: give two or more different strengths, e.g. {key}=0.004,0.008")
        return [Candidate(key, key, [float(v) for v in values], {}, "reading")]
    if "." not in key:                                        # a library effect by its name
        if key not in library:
            raise ScoriaInputError(f"--candidate {text}: '{key}' is not in the library "
                                   f"({', '.join(library)}); give NAME.PARAM=v1,v2 or SECTION.KEY=v1,v2")
        if eq:
            raise ScoriaInputError(f"--candidate {text}: give the parameter: {key}.{library[key][0]}=v1,v2")
        key = f"{key}.{library[key][0]}"
    if not eq:
        if head_name in library and key == f"{head_name}.{library[head_name][0]}":
            levels = [float(v) for v in library[head_name][2]]
            return [Candidate(head_name, key, levels, context, "effect")]
        raise ScoriaInputError(f"--candidate {text}: give the values, e.g. {key}=1,2")
    values = [_value(v.strip(), text) for v in vals.split(",") if v.strip()]
    if not values:
        raise ScoriaInputError(f"--candidate {text}: give the values, e.g. {key}=1,2")
    param = key.split(".", 1)[1] if "." in key else ""
    numeric = all(_is_number(v) for v in values)
    if head_name in effects:
        meta = effects[head_name]["params"].get(param)
        if meta is None or "." in param:
            raise ScoriaInputError(f"--candidate {text}: '{param}' is not a parameter of {head_name} "
                                   f"(known: {', '.join(effects[head_name]['params'])})")
        choices = meta.get("choices")
        if choices:
            bad = [v for v in values if v not in choices]
            if bad:
                raise ScoriaInputError(f"--candidate {text}: {key} = {bad[0]} is not one of {', '.join(choices)}")
            numeric = False
        elif not numeric:
            raise ScoriaInputError(f"--candidate {text}: {key} takes finite numbers, e.g. {key}=1,2")
        elif head_name in ranges and param in ranges[head_name]:
            lo, hi = ranges[head_name][param]
            bad = [v for v in values if not lo <= v <= hi]
            if bad:
                raise ScoriaInputError(f"--candidate {text}: {key} = {bad[0]:g} is outside the "
                                       f"effect's range [{lo:g}, {hi:g}]")
    elif not numeric and any(_is_number(v) for v in values):
        raise ScoriaInputError(f"--candidate {text}: the values mix numbers and words")
    if not numeric:
        if len(set(values)) < len(values):
            raise ScoriaInputError(f"--candidate {text}: a level is given twice")
        return [Candidate(f"{key}={v}" + "".join(f"@{k}={w}" for k, w in context.items()), key, [v],
                          context, "categorical") for v in values]
    if len(values) < 2:
        raise ScoriaInputError(f"--candidate {text}: at least two strengths are needed for a fingerprint")
    if len(set(values)) < 2:
        raise ScoriaInputError(f"--candidate {text}: the strengths must differ (a fingerprint needs two)")
    kind = "effect" if head_name in effects else "numeric"
    name = (head_name if kind == "effect" and key == f"{head_name}.{library.get(head_name, ('',))[0]}"
            else key) + "".join(f"@{k}={w}" for k, w in context.items())
    return [Candidate(name, key, values, context, kind)]


def default_candidates(base_effects):
    """The library's effects that the baseline lacks, each at its plan strengths, or at its
    ``plan_uncapped`` ones when the baseline gives it an unbounded strength (UNCAPPED_WITH: on
    the paper's model twisting_resistance is planned at eta_twist 0, the twist-free contact of
    PFC's rolling model, and 0.5).

    >>> [(c.name, c.levels) for c in default_candidates({"rolling_resistance": {}}) if c.effect == "twisting_resistance"]
    [('twisting_resistance', [0.0, 0.5])]
    >>> [(c.name, c.levels) for c in default_candidates({}) if c.effect == "twisting_resistance"]
    [('twisting_resistance', [0.25, 0.5])]
    """
    out = []
    for name, (param, _, plan) in LIBRARY.items():
        if name in base_effects:
            continue
        if is_uncapped(name, base_effects):
            plan = EFFECTS[name]["diagnosis"]["plan_uncapped"]
        out += parse_candidate(f"{name}.{param}=" + ",".join(repr(float(v)) for v in plan))
    return out


def model_settings(run):
    """Flat {dotted key: value} of a run's model: its params (minus NOT_MODEL sections and the
    effects; a key of KEYS_ADDED_LATER the run predates at its earlier value), its profile, and
    per effect ``NAME: True`` plus ``NAME.PARAM: value``.

    >>> model_settings({"params": {"seed": 3, "material": {"mu_f": 0.7}}, "profile": "smoke",
    ...                 "effects": {"cohesion": {"strength": 500.0}}})
    {'material.mu_f': 0.7, 'material.alpha_ktw': 2.0, 'profile': 'smoke', 'cohesion': True, 'cohesion.strength': 500.0}
    """
    flat = {}

    def walk(node, prefix):
        for k, v in node.items():
            key = f"{prefix}{k}"
            if isinstance(v, dict):
                walk(v, key + ".")
            else:
                flat[key] = v
    walk({k: v for k, v in (run.get("params") or {}).items() if k not in NOT_MODEL + ("effects",)}, "")
    if run.get("params"):
        for k, v in KEYS_ADDED_LATER.items():
            flat.setdefault(k, v)
    flat["profile"] = run.get("profile")
    for name, params in (run.get("effects") or {}).items():
        flat[name] = True
        for p, v in (params or {}).items():
            flat[f"{name}.{p}"] = v
    return flat


def _same(a, b):
    if _is_number(a) and _is_number(b):
        return math.isclose(float(a), float(b), rel_tol=1e-12, abs_tol=1e-15)
    return a == b


def model_diff(run, base):
    """{key: the run's value} where the run's model settings differ from ``base``'s (None =
    absent in the run).

    >>> model_diff({"params": {"material": {"mu_f": 0.4}}}, {"params": {"material": {"mu_f": 0.7}}})
    {'material.mu_f': 0.4}
    """
    a, b = model_settings(run), model_settings(base)
    for k, spec in READINGS.items():         # a run read no other way is read at the neutral
        a.setdefault(k, spec["neutral"])
        b.setdefault(k, spec["neutral"])
    return {k: a.get(k) for k in sorted(set(a) | set(b)) if not _same(a.get(k), b.get(k))}


def candidates_of(diff, candidates, base_run):
    """Every ``(candidate, strength)`` a run whose model differs from the baseline run
    ``base_run`` by ``diff`` (:func:`model_diff`) belongs to (one run can serve two: a fill at the
    default fill friction is both ``preparation.method=fill_then_switch`` and the context
    candidate ``preparation.fill_mu_f@preparation.method=fill_then_switch`` at 0.01).

    The strength of a categorical candidate is 1 (its level), of the others the key's value (for
    a context candidate the baseline's value when the run leaves the key as the baseline has it).
    """
    base = model_settings(base_run)
    base_effects = base_run.get("effects") or {}
    out = []
    for c in candidates:
        if c.key not in diff and c.anchored:
            continue
        if any(not _same(diff.get(k, base.get(k)), v) for k, v in c.context.items()):
            continue
        extra = set(diff) - {c.key} - set(c.context)
        effect = c.effect
        if effect and effect not in base_effects:
            extra = {k for k in extra if k != effect and not k.startswith(effect + ".")}
        if extra:
            continue
        value = diff.get(c.key, base.get(c.key))
        if c.kind == "categorical":
            if value == c.levels[0]:
                out.append((c, 1.0))
        elif _is_number(value):
            out.append((c, float(value)))
    return out


def neutral_of(c, base_run):
    """Strength at which candidate ``c`` equals the baseline (categorical: 0; context: None)."""
    if c.kind == "categorical":
        return 0.0
    if c.kind == "reading":
        return float(READINGS[c.key]["neutral"])
    if not c.anchored:
        return None
    if c.kind == "effect":
        return neutral_strength(c.key.split(".", 1)[0], c.key.split(".", 1)[1], base_run["effects"],
                                base_run["params"])
    v = model_settings(base_run).get(c.key)
    return float(v) if _is_number(v) else None


def strength_bounds(c, neutral):
    """Physical range ``(lo, hi)`` (None = open) of candidate ``c``'s strength: its effect
    parameter's range, else >= 0 when every level (and the neutral) is >= 0, else None.

    >>> strength_bounds(parse_candidate("rolling_resistance.mu_r=0.1,0.3")[0], 0.6)
    (0.0, 1.5)
    >>> strength_bounds(parse_candidate("material.mu_f=0.4,0.55")[0], 0.7)
    (0.0, None)
    """
    if c.kind == "categorical":
        return None
    if c.kind == "reading":
        return tuple(float(v) for v in READINGS[c.key]["range"])
    effect = c.effect
    if effect and c.key.split(".", 1)[1] in PARAM_RANGES.get(effect, {}):
        return tuple(float(v) for v in PARAM_RANGES[effect][c.key.split(".", 1)[1]])
    if all(v >= 0 for v in c.levels) and (neutral is None or neutral >= 0):
        return (0.0, None)
    return None


def check_candidates(candidates, baseline_runs):
    """Refuse, before any plan is written or any run collected, a candidate the baseline cannot
    take: a params key (not an effect's) the baseline's params do not have, a numeric key whose
    baseline value is not a number, a level equal to the baseline's."""
    settings = model_settings(baseline_runs[0])
    for c in candidates:
        if c.kind == "reading":
            _check_readable(c, baseline_runs)
            continue
        keys = [c.key, *c.context]
        for k in keys:
            head = k.split(".", 1)[0]
            if head not in EFFECTS and k not in settings:
                sections = sorted({s.split(".", 1)[0] for s in settings if "." in s})
                raise ScoriaInputError(f"--candidate {c.name}: '{k}' is not a key of the baseline's params "
                                       f"({baseline_runs[0]['dir']}/meta.yaml; sections: {', '.join(sections)})")
        if c.kind == "numeric" and c.anchored and not _is_number(settings.get(c.key)):
            raise ScoriaInputError(f"--candidate {c.name}: the baseline's {c.key} is {settings.get(c.key)!r}, "
                                   "not a number: give the baseline's own choice as context "
                                   f"(@KEY=VALUE) or a categorical level")
        if c.kind == "categorical" and _is_number(settings.get(c.key)):
            raise ScoriaInputError(f"--candidate {c.name}: {c.key} is a number in the baseline "
                                   f"({settings.get(c.key)!r}): give finite numbers, e.g. {c.key}=1,2")
        if c.kind == "categorical" and _same(settings.get(c.key), c.levels[0]):
            raise ScoriaInputError(f"--candidate {c.name}: the baseline already has {c.key} = {c.levels[0]}")
        if not c.anchored and len(c.levels) < 2:
            raise ScoriaInputError(f"--candidate {c.name}: with context its curve is fitted to its own "
                                   "runs: give at least two values")


def _check_readable(c, baseline_runs):
    """A reading needs specimen runs with their packing and the analysis that chose the cmc."""
    specimens = [r for r in baseline_runs if r["kind"] == "specimen"]
    if not specimens:
        raise ScoriaInputError(f"--candidate {c.name}: a reading of the contacts needs specimen runs in --baseline")
    for r in specimens:
        check_readable(r["dir"], f"--candidate {c.name}")


def _table_value(v, kind):
    """A table cell (a Python expression, scene/table.py): effect strengths as floats (as the
    effects' PARAMS take them), other numbers as given (an int key stays an int)."""
    return repr(float(v)) if kind == "effect" else repr(v)


def plan_tables(observables, baseline_runs, candidates, seeds=None):
    """Rows of the yade-batch tables a diagnosis needs: ``({test: table text}, n_simulations)``.

    Every (test, sample) that is measured and has a baseline run gets: the baseline at each seed,
    and each candidate at each level at each seed (the baseline's seeds, so that differences are
    paired: same initial cloud). One table per test (``# script: <test>``): one diagnosis uses
    every test the measurements name. A reading (kind ``reading``) has no rows: its runs are the
    baseline's, read (:mod:`scoria.readings`).
    """
    from .runs import group_by_test
    groups = group_by_test(baseline_runs)
    needed = sorted({(o["test"], o["sample"]) for o in observables if (o["test"], o["sample"]) in groups})
    if not needed:
        raise ScoriaInputError("--baseline: no baseline run has the test and sample of any measurement")
    candidates = [c for c in candidates if c.kind != "reading"]      # read, not simulated
    cols = sorted({k for c in candidates for k in c.column_values(c.levels[0])})
    tables, total = {}, 0
    for test in sorted({t for t, _ in needed}):
        lines = [f"# script: {test}",
                 "# scoria diagnose --plan: baseline + each candidate at each strength and seed",
                 "description sample profile seed " + " ".join(cols)]
        for t, sample in needed:
            if t != test:
                continue
            g = groups[(t, sample)]
            profile = g[0]["profile"]
            use = seeds or sorted({r["seed"] for r in g if r["seed"] is not None}) or [1]
            for seed in use:
                lines.append(f"baseline-{sample}-seed{seed} '{sample}' '{profile}' {seed} "
                             + " ".join("*" for _ in cols))
                total += 1
                for c in candidates:
                    for level in c.levels:
                        vals = c.column_values(level)
                        lines.append(f"{c.slug(level)}-{sample}-seed{seed} '{sample}' '{profile}' {seed} "
                                     + " ".join(_table_value(vals[k], c.kind if k == c.key else "") if k in vals
                                                  else "*" for k in cols))
                        total += 1
        tables[test] = "\n".join(lines) + "\n"
    return tables, total
