"""The equilibrium criterion and the loop that runs a scene until it holds.

Criterion (params ``equilibrium``), checked every ``check_every_steps`` steps:
    unbalancedForce() < unbalanced_force_max  AND
    kineticEnergy() / sum_i(m_i g Dmin) < kinetic_energy_ratio_max
held for ``consecutive_checks`` consecutive checks. (The ratio is the grains' kinetic energy per
the potential energy of lifting every grain by the smallest diameter Dmin: dimensionless and
unchanged by density scaling.) Hard limits ``max_steps`` and ``max_simulated_time``: exceeding one
raises NotSettled (the scripts exit 3 and export nothing); its message names the grains holding
the most kinetic energy and how they move.

Progress lines (stepping and checkpoints: scene/runner.py): steps, simulated time, unbalanced
force, kinetic-energy ratio, spheres settled (|v| < settled_speed), steps/s and the time left,
estimated from the trend of the criterion (log-linear fit of the worse of the two ratios over the
recent checks), or, when it is not decreasing, the bound given by the step budget (the line says
which). The stages that use this loop (deposit, unloading, final settling) are in
scene/protocol.py.

Example (inside yade)
---------------------
>>> result = run_to_equilibrium(params, d_min, checkpoint_dir="out/.checkpoint")  # doctest: +SKIP
>>> result["met"]                                                                 # doctest: +SKIP
True
"""
import math
import shutil
import sys

from yade import O, utils
from yade.wrapper import Sphere

from .runner import StageRunner, log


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


def run_to_equilibrium(params, d_min, state=None, checkpoint_dir=None, label="specimen", snapshot=None,
                       on_met=None):
    """Run until the criterion holds; return the ``equilibrium`` dict for meta.yaml.

    ``d_min`` (m) is the smallest grain diameter; ``state`` is the dict carried by checkpoints
    (wall time used, consecutive count, any caller keys, e.g. wall names) and is updated in place.
    ``snapshot`` = (factors, callback): for each F in ``factors``, the first time a looser
    criterion holds (the all-grain ratio below F x its maximum, the skeleton's below the maximum
    itself, the same unbalanced force and consecutive checks), ``callback(F, equilibrium dict)``
    is called once (``state["snapshots"]``) and the run goes on: the validation of
    numerics.final_rattler_ke_factor compares those snapshots with the end of the same
    trajectory. ``on_met()``, if given, is called when the criterion has held for the
    consecutive checks; if it returns True (it changed the scene: scene/bed_sleep.py wakes its
    sleepers), the count starts again. Stepping, progress lines and checkpoints:
    scene/runner.py. Raises NotSettled on the hard limits.
    """
    eq = params["equilibrium"]
    state = state if state is not None else {}
    state.setdefault("consecutive", 0)
    runner = StageRunner(params, state, checkpoint_dir, label)
    e_ref = reference_energy(d_min)
    history = []          # (step, log worse ratio)
    last = {"uf": float("nan"), "ke": float("nan"), "note": " (last check)"}

    def progress():
        return (f"step {O.iter}, t = {O.time:.4g} s, unbalanced force {last['uf']:.3g}, "
                f"Ek ratio {last['ke']:.3g}{last['note']}, settled "
                f"{'/'.join(map(str, _settled(eq['settled_speed'])))} spheres, "
                f"{runner.steps_per_s():.0f} steps/s, {_eta(history, runner.rate, eq)}")

    log(f"[{label}] equilibrium criterion: {criterion_text(eq)}; hard limit {eq['max_steps']} steps "
        f"or {eq['max_simulated_time']} s simulated; dt = {O.dt:.3g} s")
    while True:
        last["note"] = " (last check)"
        runner.run(int(eq["check_every_steps"]), progress)
        uf = utils.unbalancedForce()
        ke = utils.kineticEnergy() / e_ref if e_ref > 0 else float("nan")
        last.update(uf=uf, ke=ke, note="")
        skeleton = _once(lambda: skeleton_kinetic_energy() / e_ref)
        ok = _criterion_holds(eq, uf, ke, skeleton)
        state["consecutive"] = state["consecutive"] + 1 if ok else 0
        if snapshot is not None:
            _snapshots(snapshot, state, eq, uf, ke, skeleton)
        runner.update_wall_time()
        worse = max(uf / eq["unbalanced_force_max"] if math.isfinite(uf) else 1e9,
                    ke / eq["kinetic_energy_ratio_max"] if math.isfinite(ke) else 1e9)
        history.append((O.iter, math.log(max(worse, 1e-12))))
        history = history[-20:]
        if state["consecutive"] >= eq["consecutive_checks"] and on_met is not None and on_met():
            log(f"[{label}] criterion met at step {O.iter} with grains asleep: all awake, checking again")
            state["consecutive"] = 0
        if state["consecutive"] >= eq["consecutive_checks"]:
            log(f"[{label}] equilibrium met at step {O.iter}, t = {O.time:.4g} s: unbalanced force "
                f"{uf:.3g}, kinetic energy ratio {ke:.3g}, wall {state['wall_time']:.1f} s")
            return _result(eq, uf, ke)
        if O.iter >= eq["max_steps"] or O.time >= eq["max_simulated_time"]:
            raise NotSettled(f"[{label}] NOT settled within the hard limit ({O.iter} steps, "
                             f"{O.time:.4g} s simulated; limits {eq['max_steps']} steps, "
                             f"{eq['max_simulated_time']} s): unbalanced force {uf:.3g} "
                             f"(max {eq['unbalanced_force_max']}), kinetic energy ratio {ke:.3g} "
                             f"(max {eq['kinetic_energy_ratio_max']}); nothing exported. Most kinetic "
                             f"energy: " + "; ".join(kinetic_energy_holders()))
        runner.progress_if_due(progress)
        runner.checkpoint_if_due()


def loosened(eq, factor):
    """``eq`` with the all-grain kinetic-energy bound ``factor`` x its own and the skeleton's
    (grains with >= 2 contacts) at the plain bound: the criterion of
    numerics.final_rattler_ke_factor and of the snapshots of run.snapshot_final_ke_factor."""
    return dict(eq, kinetic_energy_ratio_max=factor * eq["kinetic_energy_ratio_max"],
                skeleton_kinetic_energy_ratio_max=eq["kinetic_energy_ratio_max"])


def _once(compute):
    """``compute`` wrapped so that it runs at most once (the skeleton's energy loops over every grain)."""
    memo = []

    def value():
        if not memo:
            memo.append(compute())
        return memo[0]
    return value


def _criterion_holds(eq, uf, ke, skeleton):
    """Criterion ``eq`` at one check: unbalanced force ``uf``, kinetic-energy ratio ``ke`` and, if
    ``eq`` bounds it, the skeleton's ratio ``skeleton()`` (asked for only when the rest holds)."""
    ok = (math.isfinite(uf) and math.isfinite(ke) and uf < eq["unbalanced_force_max"]
          and ke < eq["kinetic_energy_ratio_max"])
    if ok and eq.get("skeleton_kinetic_energy_ratio_max") is not None:
        ok = skeleton() < eq["skeleton_kinetic_energy_ratio_max"]
    return ok


def _snapshots(snapshot, state, eq, uf, ke, skeleton):
    """The snapshot checks of ``run_to_equilibrium`` (its docstring), each factor counted apart."""
    factors, callback = snapshot
    record = state.setdefault("snapshots", {})
    for f in factors:
        rec = record.setdefault(f"{f:g}", {"consecutive": 0, "done": False})
        if rec["done"]:
            continue
        loose = loosened(eq, f)
        rec["consecutive"] = rec["consecutive"] + 1 if _criterion_holds(loose, uf, ke, skeleton) else 0
        if rec["consecutive"] >= eq["consecutive_checks"]:
            callback(f, _result(loose, uf, ke))
            rec["done"] = True


def _result(eq, uf, ke):
    """The ``equilibrium`` dict of meta.yaml for criterion ``eq`` met at (uf, ke), now."""
    return {"criterion": criterion_text(eq), "unbalanced_force": float(uf),
            "unbalanced_force_max": eq["unbalanced_force_max"], "kinetic_energy_ratio": float(ke),
            "kinetic_energy_ratio_max": eq["kinetic_energy_ratio_max"],
            "skeleton_kinetic_energy_ratio_max": eq.get("skeleton_kinetic_energy_ratio_max"),
            "consecutive_checks": eq["consecutive_checks"], "met": True,
            "step": int(O.iter), "time_s": float(O.time)}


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
