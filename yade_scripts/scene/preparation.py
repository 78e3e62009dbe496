"""Specimen preparation as a model choice (params ``preparation``; docs/specimen.md "Preparation").

Methods (``preparation.method``):

* ``gravity`` (default): the loose cloud falls and settles with the study contact law.
* ``fill_then_switch``: the cloud falls and settles with the fill contact law (grain sliding
  friction ``fill_mu_f``, rolling-resistance coefficient ``fill_mu_r``), then the study values
  (``material.mu_f``, the rolling_resistance effect's ``mu_r``) are switched on, on the materials
  and on every existing contact, once the packing is at the real density (after the unloading,
  before the final stage), and the specimen settles again (scene/protocol.py). Itasca's own
  rolling-resistance repose example builds its column with friction 0.01 and no rolling
  resistance before the heaps vary both (docs/specimen.md "Preparation").

What a switch changes: every grain material's ``frictionAngle`` = atan(mu_f) and, with a moment
law, ``etaRoll`` = mu_r on grains and walls (the walls keep their own friction: a wall contact
takes the smaller of the two, as YADE's Ip2 does); every existing contact's
``tangensOfFrictionAngle`` and ``maxRollPl`` (its rolling-moment cap per unit normal force) as
Ip2 would have made them, in the run's rolling-radius convention (scene/rolling_radius.py). Law2
caps a stored shear force or moment above the new limits at the next step. Inside yade.

>>> sorted(METHODS)
['fill_then_switch', 'gravity']
"""
import math

METHODS = ("gravity", "fill_then_switch")


def study_contact_law(params):
    """(mu_f, mu_r) of the model under study: material.mu_f and the rolling_resistance effect's
    mu_r (0 without the effect)."""
    rr = (params.get("effects") or {}).get("rolling_resistance")
    return float(params["material"]["mu_f"]), float(rr["mu_r"]) if rr else 0.0


def fill_contact_law(params):
    """(mu_f, mu_r) of the fill of ``fill_then_switch``."""
    prep = params["preparation"]
    return float(prep["fill_mu_f"]), float(prep["fill_mu_r"])


def current_mu_f(params, state):
    """The grains' sliding friction now: the fill's until the switch (``state["preparation_switch"]``),
    else material.mu_f (wall contacts take min with the wall's, scene/protocol.set_wall_friction)."""
    if params["preparation"]["method"] == "fill_then_switch" and not state.get("preparation_switch"):
        return fill_contact_law(params)[0]
    return float(params["material"]["mu_f"])


def set_contact_law(mu_f, mu_r):
    """Grain sliding friction ``mu_f`` and rolling-resistance coefficient ``mu_r`` on every
    material and existing contact (see the module docstring). Returns the number of contacts
    updated. Idempotent."""
    from yade import O
    from yade.wrapper import Sphere
    from . import rolling_radius
    grains = [b for b in O.bodies if b is not None and isinstance(b.shape, Sphere) and b.material is not None]
    grain_mats = {b.material.id for b in grains}
    for mid in grain_mats:
        O.materials[mid].frictionAngle = math.atan(mu_f)
    rolling = any(getattr(O.materials[mid], "momentRotationLaw", False) for mid in grain_mats)
    if rolling:
        for mat in O.materials:
            if getattr(mat, "momentRotationLaw", False):
                mat.etaRoll = mu_r
    pfc = "rolling_radius_mu_r" in O.tags.keys()      # O.tags has no __contains__
    if pfc:
        O.tags["rolling_radius_mu_r"] = repr(float(mu_r))
        rolling_radius.reset()
    n = 0
    for i in O.interactions:                     # real interactions only
        b1, b2 = O.bodies[i.id1], O.bodies[i.id2]
        if b1.material is None or b2.material is None:
            continue
        i.phys.tangensOfFrictionAngle = math.tan(min(b1.material.frictionAngle, b2.material.frictionAngle))
        if rolling and hasattr(i.phys, "maxRollPl"):
            s1, s2 = b1.shape, b2.shape
            r1 = s1.radius if isinstance(s1, Sphere) else None
            r2 = s2.radius if isinstance(s2, Sphere) else None
            if r1 is None:
                r1, r2 = r2, None
            if r1 is not None:
                cap = rolling_radius.pfc_max_roll if pfc else rolling_radius.yade_max_roll
                i.phys.maxRollPl = cap(mu_r, r1, r2)
        n += 1
    return n


def begin_fill(params):
    """Put the fill contact law on (``fill_then_switch``); a description for the log, or None."""
    if params["preparation"]["method"] != "fill_then_switch":
        return None
    mu_f, mu_r = fill_contact_law(params)
    set_contact_law(mu_f, mu_r)
    return f"fill with mu_f {mu_f:g}, mu_r {mu_r:g}"


def end_fill(params):
    """Switch the study contact law on after the fill; a description (with the contacts
    updated) for the log and meta.yaml, or None for ``gravity``."""
    if params["preparation"]["method"] != "fill_then_switch":
        return None
    from yade import O
    mu_f, mu_r = study_contact_law(params)
    n = set_contact_law(mu_f, mu_r)
    return f"switched to the study values mu_f {mu_f:g}, mu_r {mu_r:g} at step {O.iter} ({n} contacts)"
