"""Run a YADE scene until static equilibrium, with progress lines and checkpoints.

Criterion (params ``equilibrium``), checked every ``check_every_steps`` steps:
    unbalancedForce() < unbalanced_force_max  AND
    kineticEnergy() / sum_i(m_i g Dmin) < kinetic_energy_ratio_max
held for ``consecutive_checks`` consecutive checks. (The ratio is the grains' kinetic energy per
the potential energy of lifting every grain by the smallest diameter Dmin: dimensionless and
unchanged by density scaling.) Hard limits ``max_steps`` and ``max_simulated_time``: exceeding one
raises NotSettled (the scripts exit 3 and export nothing).

Progress: a line at least every ``run.progress_interval_s`` s of wall time: steps, simulated time,
unbalanced force, kinetic-energy ratio, spheres settled (|v| < settled_speed), steps/s and the time
left, estimated from the trend of the criterion (log-linear fit of the worse of the two ratios over
the recent checks), or, when it is not decreasing, the bound given by the step budget (the line says
which).

Checkpoint: every ``run.checkpoint_interval_s`` s (0 = never) O.save into ``checkpoint_dir`` as
scene.yade.gz plus state.json (written to temporary names, then renamed).

Example (inside yade)
---------------------
>>> result = run_to_equilibrium(params, grain_ids, checkpoint_dir="out/.checkpoint")  # doctest: +SKIP
>>> result["met"]                                                                      # doctest: +SKIP
True
"""
import json
import math
import os
import shutil
import sys
import time

from yade import O, utils
from yade.wrapper import Sphere


class NotSettled(RuntimeError):
    """The hard step/time limit was reached before the equilibrium criterion was met."""


def exit_not_settled(exc, checkpoint_dir):
    """Fail loudly without exporting: print the reason, drop the checkpoints of the failed run
    (a rerun must not resume an unsettled state), exit status 3. The run folder stays: the user
    may have made it (the launcher removes a folder it created itself if the run wrote nothing)."""
    print(f"error: {exc}", file=sys.stderr, flush=True)
    if checkpoint_dir:
        shutil.rmtree(checkpoint_dir, ignore_errors=True)
    sys.exit(3)


CRITERION = ("unbalancedForce < {uf:g} and kineticEnergy / sum(m g Dmin) < {ke:g} "
             "for {n} consecutive checks every {every} steps")


def criterion_text(eq):
    """The human-readable criterion of params['equilibrium']."""
    text = CRITERION.format(uf=eq["unbalanced_force_max"], ke=eq["kinetic_energy_ratio_max"],
                            n=eq["consecutive_checks"], every=eq["check_every_steps"])
    if eq.get("skeleton_kinetic_energy_ratio_max") is not None:
        text += (f" and the same ratio < {eq['skeleton_kinetic_energy_ratio_max']:g} for the grains "
                 f"with >= 2 contacts")
    return text


def skeleton_kinetic_energy():
    """Kinetic energy (J, translation + rotation) of the grains with >= 2 real contacts (walls
    count): the load-bearing skeleton, without the rattlers that fly in their cages."""
    total = 0.0
    for b in O.bodies:
        if b is None or not b.dynamic or not isinstance(b.shape, Sphere):
            continue
        if sum(1 for i in b.intrs() if i.isReal) < 2:
            continue
        v, w, inertia = b.state.vel, b.state.angVel, b.state.inertia
        total += 0.5 * b.state.mass * v.squaredNorm() + 0.5 * (
            inertia[0] * w[0] ** 2 + inertia[1] * w[1] ** 2 + inertia[2] * w[2] ** 2)
    return total


def kinetic_energy_holders(n=3):
    """The ``n`` grains carrying the most kinetic energy, as one-line descriptions: id, radius,
    energy share (translation / rotation), real contacts and the kind of motion: 'free flight' (no
    contact), 'translation', 'twist about its contact normal' (spin along the normal of a contact,
    which with twisting resistance off nothing opposes), 'rolling' (spin across the normals).
    Used in the NotSettled message so that a run that hits the hard limit explains itself."""
    rows, total = [], 0.0
    for b in O.bodies:
        if b is None or not b.dynamic or b.isClumpMember:
            continue
        if not (b.isClump or isinstance(b.shape, Sphere)):
            continue
        v, w, inertia = b.state.vel, b.state.angVel, b.state.inertia
        et = 0.5 * b.state.mass * v.squaredNorm()
        er = 0.5 * (inertia[0] * w[0] ** 2 + inertia[1] * w[1] ** 2 + inertia[2] * w[2] ** 2)
        total += et + er
        rows.append((et + er, et, er, b))
    rows.sort(key=lambda r: -r[0])
    out = []
    for e, et, er, b in rows[:n]:
        real = [i for i in b.intrs() if i.isReal]
        w = b.state.angVel
        if not real:
            kind = "free flight"
        elif et >= er:
            kind = "translation"
        else:
            wn = max(abs(float(w.dot(i.geom.normal))) for i in real)
            kind = ("twist about its contact normal" if wn * wn > 0.5 * w.squaredNorm()
                    else "rolling")
        others = sorted((i.id2 if i.id1 == b.id else i.id1) for i in real)
        radius = getattr(b.shape, "radius", float("nan"))
        out.append(f"grain {b.id} (R {radius * 1e3:.3g} mm) {100 * e / total if total > 0 else 0:.0f} % "
                   f"of Ek ({100 * et / e if e > 0 else 0:.0f} % translation), {len(real)} contacts "
                   f"{others}, |v| {b.state.vel.norm():.3g} m/s, |w| {w.norm():.3g} rad/s: {kind}")
    return out


def reference_energy(d_min, g=9.81):
    """sum over dynamic grains of m g Dmin (J); clump members count through their clump."""
    mass = sum(b.state.mass for b in O.bodies
               if b.dynamic and not b.isClumpMember and (b.isClump or isinstance(b.shape, Sphere)))
    return mass * g * d_min


def _settled(speed):
    n = 0
    total = 0
    for b in O.bodies:
        if isinstance(b.shape, Sphere) and b.dynamic or (b.isClumpMember):
            total += 1
            if b.state.vel.norm() < speed:
                n += 1
    return n, total


def _log(msg):
    print(msg, flush=True)
    sys.stdout.flush()


def save_checkpoint(checkpoint_dir, state):
    """O.save the scene and dump ``state`` (JSON) into ``checkpoint_dir`` atomically."""
    os.makedirs(checkpoint_dir, exist_ok=True)
    tmp = os.path.join(checkpoint_dir, "scene.part.yade.gz")
    O.save(tmp)
    os.replace(tmp, os.path.join(checkpoint_dir, "scene.yade.gz"))
    tmpj = os.path.join(checkpoint_dir, "state.part.json")
    with open(tmpj, "w") as fh:
        json.dump(state, fh)
    os.replace(tmpj, os.path.join(checkpoint_dir, "state.json"))


def load_checkpoint(checkpoint_dir):
    """O.load a checkpoint; return its state dict, or None if there is none."""
    scene = os.path.join(checkpoint_dir, "scene.yade.gz")
    sfile = os.path.join(checkpoint_dir, "state.json")
    if not (os.path.isfile(scene) and os.path.isfile(sfile)):
        return None
    with open(sfile) as fh:
        state = json.load(fh)
    O.load(scene)
    return state


def run_to_equilibrium(params, d_min, state=None, checkpoint_dir=None, label="specimen"):
    """Run until the criterion holds; return the ``equilibrium`` dict for meta.yaml.

    ``d_min`` (m) is the smallest grain diameter; ``state`` is the dict carried by checkpoints
    (wall time used, consecutive count, any caller keys, e.g. wall names) and is updated in place.
    Raises NotSettled on the hard limits.
    """
    eq = params["equilibrium"]
    run = params["run"]
    state = state if state is not None else {}
    state.setdefault("wall_time", 0.0)
    state.setdefault("consecutive", 0)
    e_ref = reference_energy(d_min)
    every = int(eq["check_every_steps"])
    t_start = time.time() - state["wall_time"]
    t_progress = time.time()
    t_ckpt = time.time()
    history = []          # (step, log worse ratio)
    step_rate = None
    uf = ke = float("nan")
    _log(f"[{label}] equilibrium criterion: {criterion_text(eq)}; hard limit {eq['max_steps']} steps "
         f"or {eq['max_simulated_time']} s simulated; dt = {O.dt:.3g} s")
    while True:
        target = O.iter + every
        while O.iter < target:
            # sub-chunks of ~2 s of wall time keep progress lines frequent on big scenes
            chunk = min(target - O.iter, 10 if not step_rate else max(1, int(2 * step_rate)))
            t0, i0 = time.time(), O.iter
            O.run(chunk, True)
            dt_wall = time.time() - t0
            if dt_wall > 0:
                rate = (O.iter - i0) / dt_wall
                step_rate = rate if step_rate is None else 0.7 * step_rate + 0.3 * rate
            if O.iter < target and time.time() - t_progress >= run["progress_interval_s"]:
                t_progress = time.time()
                _log(f"[{label}] step {O.iter}, t = {O.time:.4g} s, unbalanced force {uf:.3g}, "
                     f"Ek ratio {ke:.3g} (last check), settled {'/'.join(map(str, _settled(eq['settled_speed'])))} "
                     f"spheres, {(step_rate or 0):.0f} steps/s, {_eta(history, step_rate, eq)}")
        uf = utils.unbalancedForce()
        ke = utils.kineticEnergy() / e_ref if e_ref > 0 else float("nan")
        ok = (math.isfinite(uf) and math.isfinite(ke) and uf < eq["unbalanced_force_max"]
              and ke < eq["kinetic_energy_ratio_max"])
        if eq.get("skeleton_kinetic_energy_ratio_max") is not None and ok:
            ok = skeleton_kinetic_energy() / e_ref < eq["skeleton_kinetic_energy_ratio_max"]
        state["consecutive"] = state["consecutive"] + 1 if ok else 0
        state["wall_time"] = time.time() - t_start
        worse = max(uf / eq["unbalanced_force_max"] if math.isfinite(uf) else 1e9,
                    ke / eq["kinetic_energy_ratio_max"] if math.isfinite(ke) else 1e9)
        history.append((O.iter, math.log(max(worse, 1e-12))))
        history = history[-20:]
        if state["consecutive"] >= eq["consecutive_checks"]:
            _log(f"[{label}] equilibrium met at step {O.iter}, t = {O.time:.4g} s: unbalanced force "
                 f"{uf:.3g}, kinetic energy ratio {ke:.3g}, wall {state['wall_time']:.1f} s")
            return {"criterion": criterion_text(eq), "unbalanced_force": float(uf),
                    "unbalanced_force_max": eq["unbalanced_force_max"],
                    "kinetic_energy_ratio": float(ke),
                    "kinetic_energy_ratio_max": eq["kinetic_energy_ratio_max"],
                    "skeleton_kinetic_energy_ratio_max": eq.get("skeleton_kinetic_energy_ratio_max"),
                    "consecutive_checks": eq["consecutive_checks"], "met": True}
        if O.iter >= eq["max_steps"] or O.time >= eq["max_simulated_time"]:
            raise NotSettled(f"[{label}] NOT settled within the hard limit ({O.iter} steps, "
                             f"{O.time:.4g} s simulated; limits {eq['max_steps']} steps, "
                             f"{eq['max_simulated_time']} s): unbalanced force {uf:.3g} "
                             f"(max {eq['unbalanced_force_max']}), kinetic energy ratio {ke:.3g} "
                             f"(max {eq['kinetic_energy_ratio_max']}); nothing exported. Most kinetic "
                             f"energy: " + "; ".join(kinetic_energy_holders()))
        now = time.time()
        if now - t_progress >= run["progress_interval_s"]:
            t_progress = now
            settled, total = _settled(eq["settled_speed"])
            _log(f"[{label}] step {O.iter}, t = {O.time:.4g} s, unbalanced force {uf:.3g}, "
                 f"Ek ratio {ke:.3g}, settled {settled}/{total} spheres, "
                 f"{(step_rate or 0):.0f} steps/s, {_eta(history, step_rate, eq)}")
        if checkpoint_dir and run["checkpoint_interval_s"] > 0 and \
                now - t_ckpt >= run["checkpoint_interval_s"]:
            t_ckpt = now
            save_checkpoint(checkpoint_dir, state)
            _log(f"[{label}] checkpoint saved at step {O.iter} in {checkpoint_dir}")


def _eta(history, step_rate, eq):
    """'~X s left (criterion trend)' or '<= X s left (step budget)'."""
    budget_steps = max(eq["max_steps"] - O.iter, 0)
    if O.dt > 0:
        budget_steps = min(budget_steps, max(eq["max_simulated_time"] - O.time, 0) / O.dt)
    if not step_rate:
        return "time left unknown"
    if len(history) >= 4:
        xs = [h[0] for h in history]
        ys = [h[1] for h in history]
        n = len(xs)
        mx, my = sum(xs) / n, sum(ys) / n
        sxx = sum((x - mx) ** 2 for x in xs)
        slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else 0.0
        if slope < 0:
            steps_left = max(ys[-1], 0.0) / -slope + eq["consecutive_checks"] * eq["check_every_steps"]
            if steps_left < budget_steps:
                return f"~{steps_left / step_rate:.0f} s left (criterion trend)"
    return f"<= {budget_steps / step_rate:.0f} s left (step budget)"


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
    """Deposit and unloading: every numerics.rattler_quench_every steps, a grain with a single
    contact loses its spin about that contact's normal (``_remove_sole_contact_twist``), but only
    when no twist law exists (``twist_is_unresisted``); with a moment law the twist spring and the
    local damping stop it. Idempotent (a resumed run re-installs it); the final stage's rattler
    quench does the same and more, and replaces it."""
    import __main__
    from yade.wrapper import PyRunner
    every = int(params["numerics"]["rattler_quench_every"])
    engines = [e for e in O.engines if getattr(e, "label", "") != TWIST_QUENCH]
    if every > 0 and twist_is_unresisted():
        grains = [b for b in O.bodies if b is not None and b.dynamic and isinstance(b.shape, Sphere)]
        setattr(__main__, TWIST_QUENCH, lambda: _twist_quench(grains))
        engines.append(PyRunner(command=TWIST_QUENCH + "()", iterPeriod=every, label=TWIST_QUENCH))
    O.engines = engines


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


def settle(params, state, ckpt, label="specimen"):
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

    ``state`` (checkpointed) carries the stage: deposit -> unload -> final -> done, so a resumed
    run continues where it was. Returns the final equilibrium dict; ``state`` gets
    deposit_equilibrium, deposit_steps, dt_deposit, final_stage (and final_equilibrium)."""
    from .builder import rescale_grain_density, set_time_step
    s = params["numerics"]["density_scaling"]
    per_stage = int(params["numerics"]["unload_steps"])
    state.setdefault("stage", "deposit")
    if state["stage"] in ("deposit", "unload"):
        install_twist_quench(params)
    if state["stage"] == "deposit":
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
        state["deposit_equilibrium"] = run_to_equilibrium(
            deposit_params, state["d_min"], state=state, checkpoint_dir=ckpt, label=f"{label} deposit")
        state["deposit_steps"] = int(O.iter)
        state["dt_deposit"] = float(O.dt)
        state["s_now"] = s
        state["stage"] = ("unload" if per_stage > 0 else "done") if s > 1.0 else "final"
        state["consecutive"] = 0
    if state["stage"] == "unload":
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
        t0 = t_progress = t_ckpt = time.time()
        rate = None
        while state["s_now"] > 1.0:
            set_wall_friction(0.0 if release > 0 else params["walls"]["mu"], params["material"]["mu_f"],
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
            done = 0
            while done < steps_now:
                n = min(steps_now - done, 10 if rate is None else max(1, int(2 * rate)))
                if done < release_now:
                    n = min(n, release_now - done)      # end the release window exactly
                elif done == release_now:
                    set_wall_friction(params["walls"]["mu"], params["material"]["mu_f"])
                t1 = time.time()
                O.run(n, True)
                done += n
                if time.time() > t1:
                    rate = n / (time.time() - t1)
                if time.time() - t_progress >= params["run"]["progress_interval_s"]:
                    t_progress = time.time()
                    left = (steps_now - done + steps_now * math.ceil(math.log2(max(new, 1.0)))) / rate
                    settled, total = _settled(params["equilibrium"]["settled_speed"])
                    _log(f"[{label} unload] density x {new:g}, step {O.iter}, t = {O.time:.4g} s, "
                         f"unbalanced force {utils.unbalancedForce():.3g}, settled {settled}/{total} "
                         f"spheres, {rate:.0f} steps/s, ~{left:.0f} s left (unloading step budget)")
            state["wall_time"] += time.time() - t0
            t0 = time.time()
            if ckpt and params["run"]["checkpoint_interval_s"] > 0 and \
                    time.time() - t_ckpt >= params["run"]["checkpoint_interval_s"]:
                t_ckpt = time.time()
                save_checkpoint(ckpt, state)
                _log(f"[{label}] checkpoint saved at step {O.iter} (density x {new:g}) in {ckpt}")
        state["wall_time"] += time.time() - t0
        state["consecutive"] = 0
        state["stage"] = "final"
    if state["stage"] == "final":
        state["final_stage"] = enter_final_stage(params)
        print(f"[{label}] final settling at the real density: {state['final_stage']}", flush=True)
        state["final_equilibrium"] = run_to_equilibrium(
            params, state["d_min"], state=state, checkpoint_dir=ckpt, label=f"{label} at real density")
        state["stage"] = "done"
    return state.get("final_equilibrium", state["deposit_equilibrium"])
