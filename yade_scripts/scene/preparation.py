"""Specimen preparation as a model choice (params ``preparation``; docs/specimen.md "Preparation").

Methods (``preparation.method``):

* ``gravity`` (default): the loose cloud falls and settles with the study contact law.
* ``relax_in_box``: the grains (sizes as for the other methods) fill a box closed by a lid at
  the height where their solid fraction is 1 - ``relax_porosity``: placed without overlap at
  radii shrunk by f0 = ((1 - cloud_porosity) / (1 - relax_porosity))^(1/3), then grown back to
  their real radii in ``growth_stages`` equal steps without gravity, with the fill contact law
  (``fill_mu_f``, ``fill_mu_r``), local damping 0.7 and all velocities zeroed every 50 steps (PFC's
  ``calm``), each stage relaxed until the deepest overlap is below ``relax_overlap`` x the smaller
  radius. Then the lid goes, every contact is made anew with the study contact law (the grown
  radii, stiffnesses and rolling caps as Ip2 makes them), gravity is switched on and the specimen
  settles under gravity (deposit, unloading, final stage as for gravity deposition). One stage is
  PFC's ``ball distribute`` (the full-size overlapping cloud at the target porosity; overlaps up to
  1 - f0 of a radius), several its radius expansion. Growing the radii from a non-overlapping cloud
  is what the two earlier attempts lacked: relaxing a cloud placed at full size with overlaps
  stalled on smoke with a chain of deeply overlapping grains from wall to wall whose forces
  balance (docs/specimen.md "Preparation").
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
['fill_then_switch', 'gravity', 'relax_in_box']
>>> round(shrink_factor({"preparation": {"relax_porosity": 0.4}, "specimen": {"cloud_porosity": 0.65}}), 4)
0.8355
"""
import math

METHODS = ("gravity", "fill_then_switch", "relax_in_box")
#: relax_in_box: velocities zeroed every this many steps, overlaps checked every CHECK_EVERY
CALM_EVERY = 50
CHECK_EVERY = 200
RELAX_DAMPING = 0.7
#: relax_in_box lid servo: raised by LID_STEP x the box height after STALL_CHECKS checks in which
#: the deepest overlap fell by less than STALL_GAIN
STALL_CHECKS = 5
STALL_GAIN = 0.02
LID_STEP = 0.002


def shrink_factor(params):
    """relax_in_box: radius factor f0 of the non-overlapping start, so that the shrunk grains at
    specimen.cloud_porosity fill the closed box whose full-size porosity is relax_porosity."""
    n_r = float(params["preparation"]["relax_porosity"])
    n_c = float(params["specimen"]["cloud_porosity"])
    return ((1.0 - n_c) / (1.0 - n_r)) ** (1.0 / 3.0)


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


def _grains():
    from yade import O
    from yade.wrapper import Sphere
    return [b for b in O.bodies if b is not None and b.dynamic and isinstance(b.shape, Sphere)]


def deepest_overlap():
    """Largest overlap over every real contact, relative to the smaller sphere's radius (a wall
    contact: the sphere's)."""
    from yade import O
    from yade.wrapper import Sphere
    worst = 0.0
    for i in O.interactions:
        s1, s2 = O.bodies[i.id1].shape, O.bodies[i.id2].shape
        radii = [s.radius for s in (s1, s2) if isinstance(s, Sphere)]
        if radii:
            worst = max(worst, i.geom.penetrationDepth / min(radii))
    return worst


def _grow(grains, ratio, kn):
    """Radii x ``ratio``; mass, inertia and the constant-kn young (kn / r) follow."""
    for b in grains:
        b.shape.radius *= ratio
        b.state.mass *= ratio ** 3
        b.state.inertia = b.state.inertia * ratio ** 5
        b.material.young = kn / b.shape.radius


def relax_in_box(params, state, save, label):
    """The relax_in_box preparation (module docstring) from ``state["relax"]`` on; ``save()``
    checkpoints (called at most every run.checkpoint_interval_s). Leaves the lid erased, the
    contacts remade with the study contact law, gravity and the deposit's damping on, and
    ``state["relax"]`` = its record (stages, steps, deepest overlap per stage)."""
    import time
    from yade import O
    from yade.wrapper import NewtonIntegrator
    from .builder import GRAVITY, set_time_step
    from .cloud_window import _resort
    from .equilibrium import NotSettled
    prep = params["preparation"]
    rec = state["relax"]
    if rec.get("done"):
        return rec
    from yade import Vector3
    newton = [e for e in O.engines if isinstance(e, NewtonIntegrator)][0]
    newton.gravity, newton.damping = Vector3(0.0, 0.0, 0.0), RELAX_DAMPING
    set_contact_law(*fill_contact_law(params))   # idempotent: a resumed relaxation re-applies it
    grains = _grains()
    kn = float(params["material"]["kn"])
    n_stages, tol = int(prep["growth_stages"]), float(prep["relax_overlap"])
    ratio = (1.0 / rec["shrink_factor"]) ** (1.0 / n_stages)
    per_stage_max = int(params["equilibrium"]["max_steps"]) // max(n_stages, 1)
    interval, t_save = float(params["run"]["checkpoint_interval_s"]), time.time()
    while rec["stage"] < n_stages:
        if not rec.get("grown"):
            _grow(grains, ratio, kn)
            rec["grown"] = True
            rec["stage_start"] = int(O.iter)
            set_time_step(params)
        while True:
            for _ in range(CHECK_EVERY // CALM_EVERY):
                O.run(CALM_EVERY, True)
                for b in grains:
                    b.state.vel, b.state.angVel = Vector3.Zero, Vector3.Zero
            worst = deepest_overlap()
            if worst < tol:
                break
            # jammed: no progress over STALL_CHECKS checks means this box cannot hold the grains
            # at relax_porosity (its walls loosen the packing near them); the lid rises by
            # LID_STEP of the box height, as a servo would, and the porosity reached is recorded
            best = min(rec.get("best", worst), worst)
            rec["stalled"] = rec.get("stalled", 0) + 1 if worst > (1.0 - STALL_GAIN) * rec.get("best", worst) else 0
            rec["best"] = best
            if rec["stalled"] >= STALL_CHECKS:
                lid = O.bodies[state["lid"]]
                lid.state.pos = lid.state.pos + Vector3(0.0, 0.0, LID_STEP * rec["box_height"])
                rec["lid_raised"] = rec.get("lid_raised", 0.0) + LID_STEP * rec["box_height"]
                rec["stalled"], rec["best"] = 0, worst
            if int(O.iter) - rec["stage_start"] > per_stage_max:     # exit 3, nothing exported
                raise NotSettled(f"relax_in_box: stage {rec['stage'] + 1} of {n_stages} still has an "
                                 f"overlap of {worst:.3g} x the smaller radius after {per_stage_max} steps "
                                 f"(equilibrium.max_steps / growth_stages)")
            if interval > 0 and time.time() - t_save > interval:
                save()
                t_save = time.time()
        rec["overlap_per_stage"].append(worst)
        rec["stage"] += 1
        rec["grown"] = False
        rec.pop("best", None)
        rec["stalled"] = 0
        print(f"[{label}] relax_in_box: stage {rec['stage']}/{n_stages} relaxed at step {O.iter} "
              f"(deepest overlap {worst:.2g} x the smaller radius)", flush=True)
    rec["deepest_overlap"] = deepest_overlap()
    O.bodies.erase(state["lid"])
    mu_f, mu_r = study_contact_law(params)
    set_contact_law(mu_f, mu_r)                  # the materials (new contacts)
    O.interactions.clear()                       # every contact made anew at the grown radii
    _resort()
    newton.gravity, newton.damping = Vector3(*GRAVITY), float(params["numerics"]["damping"])
    set_time_step(params)
    solid = sum(4.0 / 3.0 * math.pi * b.shape.radius ** 3 for b in grains)
    area = rec["box_area"]
    rec.update(done=True, steps=int(O.iter), lid_height=rec["box_height"] + rec.get("lid_raised", 0.0))
    rec["box_porosity"] = 1.0 - solid / (area * rec["lid_height"])
    state["preparation_switch"] = (f"relaxed in the closed box at porosity {rec['box_porosity']:.4g} "
                                   f"(asked {prep['relax_porosity']:g}) in "
                                   f"{n_stages} growth stages ({O.iter} steps, fill mu_f {prep['fill_mu_f']:g}, "
                                   f"mu_r {prep['fill_mu_r']:g}); lid removed, contacts remade with the study "
                                   f"values mu_f {mu_f:g}, mu_r {mu_r:g}, gravity on")
    print(f"[{label}] preparation: {state['preparation_switch']}", flush=True)
    return rec
