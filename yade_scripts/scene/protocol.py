"""The time-saving protocol of a specimen: deposit, gradual unloading, final settling.

Stages (``settle``; the stage is carried in the checkpointed state, so a resumed run continues
where it was): deposit -> unload -> final -> done (and, before them, scene/preparation.py's own:
the switch of fill_then_switch comes before the final stage, or in its own after_switch stage
when no final stage follows).

* deposit: the loose cloud falls and settles to the equilibrium criterion (scene/equilibrium.py),
  with density scaling x s (grain mass and weight x s; dt x sqrt(s)) when numerics.density_scaling
  > 1. An unscaled run hands over to the final stage once its skeleton is at rest.
* unload: s halved every numerics.unload_steps steps down to 1 (dt following sqrt(s)), the side
  walls frictionless for the first numerics.unload_release_steps of each halving.
* final: settling at the real density with the final-stage settings (dt, damping, the rattler
  quench), so that contacts and overlaps are those of the real grains.

Also here: the two quenches (a grain's spin about its only contact's normal, and the upward
velocity of contactless caged fines) and the walls' friction switch. Why each rule, and the
measurements behind it: docs/specimen.md. Inside yade.

Example (inside yade)
---------------------
>>> eq = settle(params, state, ckpt, label="specimen")   # doctest: +SKIP
>>> state["stage"]                                        # doctest: +SKIP
'done'
"""
import math

from yade import O, utils
from yade.wrapper import Sphere

from . import bed_sleep, cloud_window, preparation
from .checkpoint import save_checkpoint, save_stage_entry
from .equilibrium import _settled, loosened, run_to_equilibrium
from .params import snapshot_factors
from .runner import StageRunner


RATTLER_QUENCH = "_scoria_rattler_quench"


def _remove_sole_contact_twist(b, real):
    """Remove the spin of grain ``b`` about the normal of its only contact (``real``: its real
    interactions). A point contact transmits nothing from that spin (w x n = 0 at the contact
    point), so while the grain has one contact its removal changes no force; without a twist law
    nothing else would ever stop it. Measured: grains spinning at 10-14 rad/s on the floor held
    96 % of the kinetic energy of smoke runs without rolling resistance (seed 14: Ek ratio 1.4e-5
    for 150,000 steps at unbalanced force 1e-11, exit 3; issue 19, docs/specimen.md)."""
    if len(real) == 1:
        n = real[0].geom.normal
        b.state.angVel = b.state.angVel - n * float(b.state.angVel.dot(n))


TWIST_QUENCH = "_scoria_twist_quench"


def _twist_quench(grains):
    for b in grains:
        _remove_sole_contact_twist(b, [i for i in b.intrs() if i.isReal])


def twist_is_unresisted():
    """True when nothing opposes a spin about a grain contact's normal: the grains have no moment
    law (the bare contact, cohesion or wall friction without rolling/twisting resistance), or a
    twisting strength etaTwist of 0 (YADE caps the twisting moment at min(etaTwist R) Fn = 0;
    a negative etaTwist, the default, is an uncapped elastic twist spring). Measured: with
    twisting_resistance.eta_twist = 0 a smoke run of sample 2 (seed 11) held Ek ratio 1.35e-5 in
    grains spinning on one contact until the hard limit (docs/specimen.md)."""
    mats = {b.material.id: b.material for b in O.bodies
            if b is not None and b.dynamic and isinstance(b.shape, Sphere) and b.material is not None}
    return any(not getattr(m, "momentRotationLaw", False) or getattr(m, "etaTwist", -1.0) == 0.0
               for m in mats.values())


def install_twist_quench(params):
    """Deposit and unloading of a specimen, every stage of a heap (repose.py): every
    numerics.rattler_quench_every steps, a grain with a single
    contact loses its spin about that contact's normal (``_remove_sole_contact_twist``), but only
    when no twist law exists (``twist_is_unresisted``); with a moment law the twist spring and the
    local damping stop it. Idempotent (a resumed run re-installs it); the final stage's rattler
    quench does the same and more, and replaces it. Returns True when the quench is on."""
    import __main__
    from yade.wrapper import PyRunner
    every = int(params["numerics"]["rattler_quench_every"])
    engines = [e for e in O.engines if getattr(e, "label", "") != TWIST_QUENCH]
    on = every > 0 and twist_is_unresisted()
    if on:
        grains = [b for b in O.bodies if b is not None and b.dynamic and isinstance(b.shape, Sphere)]
        setattr(__main__, TWIST_QUENCH, lambda: _twist_quench(grains))
        engines.append(PyRunner(command=TWIST_QUENCH + "()", iterPeriod=every, label=TWIST_QUENCH))
    O.engines = engines
    return on


def _rattler_quench(grains, gravity):
    """Rattler quench: a grain with no contact at all (a caged fine in flight) loses the upward
    part of its velocity; its sideways velocity and spin are kept. So a bounce in a cage ends at
    once (the grain falls back onto the floor of its cage, and a bounce only ends in flight,
    where the next call takes the rebound away), while a grain hopping or rolling down the free
    surface keeps going. A grain that touches anything keeps its velocity: it may be sliding or
    rolling off a steep contact; a grain with a single contact only loses its twist about that
    contact's normal (it moves nothing, and with twisting resistance off it would never stop).
    Two earlier rules biased the packing: quenching grains in contact that carried < half their
    weight froze grains sliding off steep contacts (an unscaled smoke run held unbalanced force
    0.22 for 3e6 steps, exit 3), and zeroing the sideways velocity and spin
    of contactless grains arrested the surface grains of unscaled runs early (coordination number
    -2.3 % on smoke, docs/specimen.md). Why at all: at the real density a caged fine bounces for
    ~100 ms of simulated time (restitution ~0.8 with local damping 0.2) while dt is ~4e-7 s, i.e.
    ~3e5 steps."""
    gn = gravity.norm()
    down = gravity / gn
    for b in grains:
        real = [i for i in b.intrs() if i.isReal]
        _remove_sole_contact_twist(b, real)
        if real or O.forces.f(b.id).squaredNorm() > 0.0:
            continue
        v_down = float(b.state.vel.dot(down))
        if v_down < 0.0:
            b.state.vel = b.state.vel - down * v_down


def set_wall_friction(mu_wall, mu_f, keep=()):
    """Friction coefficient of every non-sphere body (walls, floor) to ``mu_wall``: on their
    materials (new contacts) and on their existing contacts, whose friction is
    tan(min(atan mu_wall, atan mu_f)) as YADE's Ip2 makes it; a frictionless wall contact also
    loses its stored shear force. Bodies whose ids are in ``keep`` are left as they are (they
    must not share a material with the others). Idempotent."""
    from yade import Vector3
    from .builder import copy_material
    # walls = everything that is neither a grain nor a clump (a clump body is no Sphere and has
    # no material: counted as a wall it crashed the clumps effect at the unloading, issue 19)
    walls = {b.id for b in O.bodies if b is not None and not isinstance(b.shape, Sphere)
             and not b.isClump and b.id not in keep}
    for k in keep:                  # a kept body gets its own copy of a shared wall material
        if any(O.bodies[i].material.id == O.bodies[k].material.id for i in walls):
            clone = copy_material(O.bodies[k].material)
            O.bodies[k].material = O.materials[O.materials.append(clone)]
    fa = math.atan(mu_wall)
    for mid in {O.bodies[i].material.id for i in walls}:
        O.materials[mid].frictionAngle = fa
    tan_phi = math.tan(min(fa, math.atan(mu_f)))
    for i in O.interactions:
        if i.isReal and (i.id1 in walls or i.id2 in walls):
            i.phys.tangensOfFrictionAngle = tan_phi
            if mu_wall == 0.0:
                i.phys.shearForce = Vector3(0.0, 0.0, 0.0)


def enter_final_stage(params):
    """Settings of the final settling at the real density (params ``numerics``): O.dt =
    final_dt_safety * PWaveTimeStep, NewtonIntegrator damping = final_damping, and every
    rattler_quench_every steps (0 = never) the rattler quench (``_rattler_quench``). Idempotent, so a
    resumed run re-applies it. Returns a one-line description for the log and meta.yaml."""
    import __main__
    from yade.wrapper import NewtonIntegrator, PyRunner
    nm = params["numerics"]
    set_wall_friction(params["walls"]["mu"], params["material"]["mu_f"])   # after the unloading
    from .builder import bounded_time_step
    O.dt, dt_pw = bounded_time_step(params, nm["final_dt_safety"])
    capped = ", capped by the rotational bound" if O.dt < dt_pw else ""
    gravity = None
    for e in O.engines:
        if isinstance(e, NewtonIntegrator):
            e.damping = nm["final_damping"]
            gravity = e.gravity
    grains = [b for b in O.bodies if b is not None and b.dynamic and isinstance(b.shape, Sphere)]
    setattr(__main__, RATTLER_QUENCH, lambda: _rattler_quench(grains, gravity))
    engines = [e for e in O.engines if getattr(e, "label", "") not in (RATTLER_QUENCH, TWIST_QUENCH)]
    every = int(nm["rattler_quench_every"])
    if every > 0:
        engines.append(PyRunner(command=RATTLER_QUENCH + "()", iterPeriod=every, label=RATTLER_QUENCH))
    O.engines = engines
    quench = (f"rattler quench (contactless grains: upward velocity; single contact: twist) "
              f"every {every} steps" if every > 0
              else "no rattler quench")
    return (f"dt = {nm['final_dt_safety']:g} PWaveTimeStep ({O.dt:.3g} s{capped}), local damping "
            f"{nm['final_damping']:g}, {quench}")


def _unload(params, state, ckpt, label):
    """The unloading stage: s halved every numerics.unload_steps steps from state["s_now"] to 1,
    the side walls frictionless for the first numerics.unload_release_steps of each halving;
    checkpointed after each halving (``settle``)."""
    from .builder import rescale_grain_density, set_time_step
    per_stage = int(params["numerics"]["unload_steps"])
    print(f"[{label}] unloading from density x {state['s_now']:g} to the real density, "
          f"halving every {per_stage} steps", flush=True)
    # Frictionless walls for the first unload_release_steps of every halving: with friction
    # all along, the walls hold the packing compressed like a cork in a bottle -- measured
    # (smoke, s = 300, walls.mu 0.7): after unloading the floor still carried 68 x the real
    # weight and the mean contact force was 71 x the unscaled one. Frictionless walls for a
    # whole halving let the grains along them slide down and add contacts (smoke: +2.6 % at
    # 5,000 steps, +5 % at 20,000 per halving), and releasing the cork only at the end opened
    # contacts (-10 %): so the walls let go only while the packing rebounds elastically from
    # each halving (a few column periods; the period in steps does not depend on s), and
    # hold again afterwards (docs/specimen.md). Only the side walls let go by default
    # (unload_release_floor): with a frictionless floor too, a smoke run without rolling
    # resistance kept creeping after the release and never met the criterion in 5e5 steps.
    release = int(params["numerics"]["unload_release_steps"])
    floor = () if params["numerics"].get("unload_release_floor", True) else \
        tuple(int(k) for k, v in state.get("walls", {}).items() if v == "floor")
    runner = StageRunner(params, state, ckpt, f"{label} unload")
    while state["s_now"] > 1.0:
        set_wall_friction(0.0 if release > 0 else params["walls"]["mu"], preparation.current_mu_f(params, state),
                          keep=floor)
        new = max(1.0, state["s_now"] / 2.0)
        rescale_grain_density(new / state["s_now"])
        state["s_now"] = new
        dt, dt_pw = set_time_step(params)
        # The halving and its release window were validated in simulated time at dt_safety x
        # PWaveTimeStep (docs/specimen.md); when the rotational cap makes dt smaller, both are
        # stretched to the same simulated time. Measured (smoke, 5 + 5 seeds, dt 0.39 instead
        # of 0.6 PW): N_c +3.6 % against the unscaled runs without the stretch, +4.0 % with it,
        # so the stretch is not what keeps the device off the scatter (docs/specimen.md).
        stretch = max(1.0, dt_pw / dt)
        steps_now, release_now = int(round(per_stage * stretch)), int(round(release * stretch))
        end = O.iter + steps_now

        def progress(new=new, steps_now=steps_now, end=end):
            left = (end - O.iter + steps_now * math.ceil(math.log2(max(new, 1.0)))) / max(runner.steps_per_s(), 1e-9)
            settled, total = _settled(params["equilibrium"]["settled_speed"])
            return (f"density x {new:g}, step {O.iter}, t = {O.time:.4g} s, unbalanced force "
                    f"{utils.unbalancedForce():.3g}, settled {settled}/{total} spheres, "
                    f"{runner.steps_per_s():.0f} steps/s, ~{left:.0f} s left (unloading step budget)")
        runner.run(min(release_now, steps_now), progress)      # the release window, exactly
        if release_now < steps_now:
            set_wall_friction(params["walls"]["mu"], preparation.current_mu_f(params, state))
            runner.run(steps_now - release_now, progress)
        runner.checkpoint_if_due(f" (density x {new:g})")
    state["consecutive"] = 0
    state["stage"] = "final"


def _switch(params, state, label):
    """fill_then_switch: the study contact law from here on, once the packing is at the real
    density (before the final stage; after the deposit when no stage follows). Switching before
    the unloading locked the fill's dense packing against the side walls: on smoke (fill mu_f
    0.1, 4 seeds) the side walls then carried 60 x the grains' weight after the unloading,
    against 1.4 x for gravity deposition. Returns the switch description, or None."""
    if state.get("preparation_switch"):
        return None
    switch = preparation.end_fill(params)        # None unless fill_then_switch
    if switch:
        state["preparation_switch"] = switch
        print(f"[{label}] preparation: {switch}", flush=True)
    return switch


def settle(params, state, ckpt, label="specimen", snapshot=None):
    """Deposit to equilibrium, then (density scaling s > 1 with numerics.unload_steps > 0) unload
    gradually to the real density (s halved every unload_steps steps, dt following sqrt(s)), then
    settle again at the real density with the final-stage settings (``enter_final_stage``), so
    that contacts and overlaps are those of the real grains. An unscaled run (s = 1) gets the same
    final stage, entered once its deposit's skeleton (grains with >= 2 contacts) is at rest
    (numerics.handover_*: skeleton and all-grain kinetic energy, unbalanced force, against the
    criterion's; its caged fines are what the final stage is for), so that device and reference
    end on the same criterion with the same settings. While unloading, the side walls are
    frictionless for the first numerics.unload_release_steps of each halving. s > 1 with
    unload_steps = 0 stops after the deposit (measured biased: +6 % coordination, docs/specimen.md).

    The final stage ends on the criterion with the all-grain kinetic-energy ratio allowed
    numerics.final_rattler_ke_factor x its maximum (the skeleton's, grains with >= 2 contacts,
    below the maximum itself; factor 1 = the plain criterion). ``snapshot`` = callback(F, eq): with
    run.snapshot_final_ke_factor set, called in the final stage when the looser criterion of F
    first holds, once per factor of the list (``run_to_equilibrium``), for the paired validation
    of the factor.

    ``state`` (checkpointed) carries the stage: deposit -> unload -> final -> done, so a resumed
    run continues where it was. Returns the final equilibrium dict; ``state`` gets
    deposit_equilibrium, deposit_steps, dt_deposit, final_stage (and final_equilibrium)."""
    s = params["numerics"]["density_scaling"]
    per_stage = int(params["numerics"]["unload_steps"])
    state.setdefault("stage", "deposit")
    if state["stage"] in ("deposit", "unload"):
        install_twist_quench(params)
    if state["stage"] == "deposit" and "relax" in state:      # preparation relax_in_box
        preparation.relax_in_box(params, state, lambda: ckpt and save_checkpoint(ckpt, state), label)
    if state["stage"] == "deposit":
        fill = preparation.begin_fill(params)        # idempotent: a resumed fill re-applies it
        if fill:
            print(f"[{label}] preparation {params['preparation']['method']}: {fill}", flush=True)
        deposit_params = params
        if s <= 1.0:
            # Unscaled: the deposit is already at the real density, where caged fines bounce for
            # ~3e5 steps and their impacts keep the unbalanced force at 0.02-0.08 (the reason for
            # the final stage). Hand over to the final stage once the skeleton is at rest: its
            # kinetic energy (grains with >= 2 contacts) below handover_skeleton_ke_factor x the
            # criterion, with the unbalanced force (rattlers included) below handover_uf_factor x
            # and the all-grain kinetic energy below handover_ke_factor x (no skeleton exists
            # during the pour, and collisions make the unbalanced force small there). The full
            # criterion is met at the end, with the final-stage settings, as for the device. An
            # earlier rule (all-grain Ek < 100 x alone) handed the smoke reference over while
            # grains still moved, and the quench of that time (it zeroed the sideways velocity of
            # contactless grains) arrested the ones hopping down the surface: coordination
            # number 2.447-2.456 against 2.514 for the same seeds run to the full criterion at
            # damping 0.2 (docs/specimen.md).
            eq, nm = params["equilibrium"], params["numerics"]
            deposit_params = dict(params, equilibrium=dict(
                eq, kinetic_energy_ratio_max=nm["handover_ke_factor"] * eq["kinetic_energy_ratio_max"],
                skeleton_kinetic_energy_ratio_max=(nm["handover_skeleton_ke_factor"]
                                                   * eq["kinetic_energy_ratio_max"]),
                unbalanced_force_max=nm["handover_uf_factor"] * eq["unbalanced_force_max"]))
        cloud_window.install(params, state)       # idempotent; off unless cloud_window_every > 0
        bed_sleep.install(params, state)          # idempotent; off unless bed_sleep_every > 0
        # with sleepers the criterion is met only for the awake grains: wake every grain, end the
        # device and check again (run_to_equilibrium restarts the count when on_met says True)
        state["deposit_equilibrium"] = run_to_equilibrium(
            deposit_params, state["d_min"], state=state, checkpoint_dir=ckpt, label=f"{label} deposit",
            on_met=lambda: bed_sleep.finish(state))
        if "cloud_window" in state:
            cloud_window.finish(state)
        state["deposit_steps"] = int(O.iter)
        state["dt_deposit"] = float(O.dt)
        state["s_now"] = s
        state["stage"] = ("unload" if per_stage > 0 else "done") if s > 1.0 else "final"
        state["consecutive"] = 0
        if state["stage"] == "done" and params["preparation"]["method"] == "fill_then_switch":
            state["stage"] = "after_switch"     # no later stage settles it: a stage of its own
    if state["stage"] == "after_switch":        # (a resumed run must not skip it)
        _switch(params, state, label)
        state["deposit_equilibrium"] = run_to_equilibrium(
            params, state["d_min"], state=state, checkpoint_dir=ckpt, label=f"{label} after the switch")
        state["stage"] = "done"
    if state["stage"] == "unload":
        _unload(params, state, ckpt, label)
    if state["stage"] == "final":
        if "final_stage" not in state:         # entered now (not resumed inside it): forks start here
            state["final_stage_started_at_step"] = int(O.iter)
            save_stage_entry(ckpt, state, params)
        _switch(params, state, label)
        state["final_stage"] = enter_final_stage(params)
        print(f"[{label}] final settling at the real density: {state['final_stage']}", flush=True)
        factor = params["numerics"]["final_rattler_ke_factor"]
        final_params = params if factor == 1.0 else dict(
            params, equilibrium=loosened(params["equilibrium"], factor))
        factors = snapshot_factors(params["run"].get("snapshot_final_ke_factor"))
        state["final_equilibrium"] = run_to_equilibrium(
            final_params, state["d_min"], state=state, checkpoint_dir=ckpt, label=f"{label} at real density",
            snapshot=(factors, snapshot) if factors and snapshot else None)
        state["stage"] = "done"
    return state.get("final_equilibrium", state["deposit_equilibrium"])
