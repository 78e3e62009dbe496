"""Rolling-moment radius convention: PFC's effective radius on top of YADE's CohFrictPhys.

Definition. The maximum rolling moment of a contact is M* = maxRollPl * Fn, with

    yade_min       maxRollPl = min(etaRoll1 R1, etaRoll2 R2) = mu_r min(R1, R2)   (YADE's Ip2)
    pfc_effective  maxRollPl = mu_r R1 R2 / (R1 + R2)   grain-grain                (Itasca PFC
                   maxRollPl = mu_r R                  grain-wall (R: the grain)    rrlinear model)

YADE's ``Ip2_CohFrictMat_CohFrictMat_CohFrictPhys`` sets ``maxRollPl`` once, when an interaction's
phys is created (later steps leave it alone; a value written from Python stays), and has no
MatchMaker for it. So the PFC value is written over YADE's by a ``PyRunner`` placed right after the
``InteractionLoop``, every ``every`` steps, on every real contact made since its previous run whose
two bodies are spheres (grain-grain, clump members included) or a sphere and a box/facet wall.
YADE already gives a sphere-wall contact mu_r R (its 6D box and facet geometries give the wall the
sphere's radius, or twice it for facets, so the min is the grain's); it is rewritten to mu_r R all
the same, so the result does not depend on that detail.

Exact: after each run of the engine every contact has the PFC value (to rounding).
Approximate: the step a contact is created, Law2 has already used YADE's value,
mu_r min(R1, R2) (1-2 x the PFC value, 2 for equal spheres), and keeps it for at most ``every``
Law2 evaluations; the next evaluation clips the rolling moment to the new limit. With the default
``every`` = 1 that is the contact's first evaluation only, when its moment is one increment
kr x (relative rotation in one dt). mu_r is kept in ``O.tags`` and the period in the PyRunner, so
checkpoints resume with the same correction.

Parameters
----------
mu_r : float, -   rolling-resistance coefficient
every : int, steps   period of the correcting engine (default 1: exact from the 2nd step of a contact)

Example
-------
>>> round(pfc_max_roll(0.6, 1.0, 1.0), 12), round(pfc_max_roll(0.6, 1.0, 3.0), 12)
(0.3, 0.45)
>>> round(pfc_max_roll(0.6, 2e-3, None), 12)        # against a wall: mu_r R
0.0012
"""
COMMAND = "import scene.rolling_radius as _rr; _rr.correct_max_roll()"
LABEL = "rolling_radius"
DEFAULT_EVERY = 1


def pfc_max_roll(mu_r, r1, r2):
    """PFC maxRollPl (m): mu_r R1 R2 / (R1 + R2); ``r2 = None`` is a wall: mu_r R1."""
    if r2 is None:
        return mu_r * r1
    return mu_r * r1 * r2 / (r1 + r2)


def yade_max_roll(mu_r, r1, r2):
    """YADE's maxRollPl (m) with etaRoll = mu_r on both sides: mu_r min(R1, R2) (wall: mu_r R1)."""
    return mu_r * (r1 if r2 is None else min(r1, r2))


_last_iter = None     # O.iter of the previous correction in this process (None: never ran)


def correct_max_roll():
    """Set maxRollPl of every contact made real since the previous call to the PFC value.

    Run by the PyRunner after the InteractionLoop. Only contacts with ``iterMadeReal`` at or after
    the previous call are rewritten (older ones already carry the PFC value: Ip2 never touches an
    existing phys); the first call in a process (fresh run, resumed checkpoint, new scene) rewrites
    all of them.
    """
    global _last_iter
    from yade import O
    from yade.wrapper import Sphere
    mu_r = float(O.tags["rolling_radius_mu_r"])
    now = O.iter
    since = -1 if (_last_iter is None or now < _last_iter) else _last_iter
    bodies = O.bodies
    for i in O.interactions:              # iterates real interactions only
        if i.iterMadeReal < since:
            continue
        s1, s2 = bodies[i.id1].shape, bodies[i.id2].shape
        sph1, sph2 = isinstance(s1, Sphere), isinstance(s2, Sphere)
        if sph1 and sph2:
            i.phys.maxRollPl = pfc_max_roll(mu_r, s1.radius, s2.radius)
        elif sph1 or sph2:
            i.phys.maxRollPl = pfc_max_roll(mu_r, (s1 if sph1 else s2).radius, None)
    _last_iter = now


def reset():
    """Make the next correction rewrite every contact (after mu_r changed, scene/preparation.py)."""
    global _last_iter
    _last_iter = None


def install(O, mu_r, every=DEFAULT_EVERY):
    """Insert the correcting PyRunner right after the InteractionLoop (idempotent); return it."""
    from yade.wrapper import InteractionLoop, PyRunner
    O.tags["rolling_radius_mu_r"] = repr(float(mu_r))
    engines = [e for e in O.engines if e.label != LABEL]
    loops = [k for k, e in enumerate(engines) if isinstance(e, InteractionLoop)]
    if not loops:
        raise RuntimeError("rolling_radius: no InteractionLoop in O.engines (build the engines first)")
    runner = PyRunner(command=COMMAND, iterPeriod=int(every), initRun=True, label=LABEL)
    engines.insert(loops[0] + 1, runner)
    O.engines = engines
    return runner


def hook(mu_r, every=DEFAULT_EVERY):
    """A SceneSpec post_build callable f(O, grain_ids) that installs the correction."""
    def install_pfc_rolling_radius(O, grain_ids):
        install(O, mu_r, every)
        return None
    return install_pfc_rolling_radius


def measure_overhead(steps=300, blocks=3):
    """Wall-time ratio (with correction) / (without) on the live scene, alternating blocks of
    ``steps`` steps with the PyRunner alive and dead (same state, same load); returns
    {ratio, with_s, without_s, contacts}. The scene must already contain the engine."""
    import time
    from yade import O
    runner = [e for e in O.engines if e.label == LABEL][0]
    spent = {True: 0.0, False: 0.0}
    for _ in range(blocks):
        for alive in (False, True):
            runner.dead = not alive
            t0 = time.perf_counter()
            O.run(steps, True)
            spent[alive] += time.perf_counter() - t0
    runner.dead = False
    return {"ratio": spent[True] / spent[False], "with_s": spent[True], "without_s": spent[False],
            "contacts": O.interactions.countReal(), "steps_each": steps * blocks}
