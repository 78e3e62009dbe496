"""Deposit device: grains at rest in the bed sleep, and their contacts with each other leave the loop.

Why: a paper-scale deposit step costs ~0.9 us for every pair the InteractionLoop holds, moving or
not (docs/specimen.md "Paper scale"), and in the deposit's tail almost none of them moves: at step
114,000 of sample 1, 72,164 of 72,595 grains were slower than 1 mm/s while ~300 fines still fell
through the pores. Putting the grains slower than 1 mm/s that are farther than ~3 cm from a
faster one out of the loop took 360,025 pairs to 125,886 and the step rate x 2.7 (probe on that
checkpoint, 40 steps each way, two threads).

Rule (``numerics.bed_sleep_every`` = K > 0 steps, 0 = off; ``numerics.bed_sleep_speed`` = v_s,
m/s; a grain's speed is max(|v|, |w| R)). Every K steps:

1. Wake a sleeper that touches a moving grain (a real contact with an awake grain at >= v_s), or
   whose force or torque from its live contacts (those with awake grains) has changed since it
   fell asleep by more than ``WAKE_LOAD`` x its weight (x its radius for the torque). Waking: it is
   dynamic again and its stashed contacts come back with every CohFrictPhys attribute they had
   (forces, rolling and twisting moments, plastic and cohesive state), at the same geometry, since
   neither grain moved.
2. Put to sleep an awake grain slower than v_s at this check and the one before that touches no
   moving grain: velocity zero, not dynamic; its real contacts with sleepers and walls are stashed
   and erased. Collider masks keep them erased: sleepers carry ``SLEEP``, awake grains ``AWAKE``
   and the collider's ``avoidSelfInteractionMask`` is ``SELF``, so the collider never pairs two
   sleepers or a sleeper and a wall, while an awake grain and a sleeper still meet (the sleeper
   keeps its bound): a contact with a sleeper is always detected, unlike a grain without a bound.

The deposit ends only when its criterion holds with every grain awake: when it holds with
sleepers, every grain wakes, the device ends (its record: ``state["bed_sleep"]``) and the checks
start again (scene/protocol.py). Before a checkpoint is written every grain wakes (the stash is
not saved), and the device goes on at its next check, so a resumed run does what an unbroken one
does.

What it changes: a sleeper's residual motion below v_s is stopped, and it answers a load change
only at the next check (up to K steps late). So it is a time-saving device that needs the
validation of docs/specimen.md, not an exact one like scene/cloud_window.py. Refused with clumps
(a clump sleeps as one body: not built). Inside yade; tests/yade/test_bed_sleep_yade.py.

Example (inside yade)
---------------------
>>> install(params, state)          # doctest: +SKIP
>>> state["bed_sleep"]["asleep"]    # grains asleep at the last check  # doctest: +SKIP
61203
"""
from yade import O, Vector3, utils
from yade.wrapper import Sphere

from .cloud_window import _collider, _resort   # the collider's full sort, shared

ENGINE = "_scoria_bed_sleep"
#: collider masks (Body.groupMask) while the device runs; the walls keep YADE's default 1
AWAKE, SLEEP, SELF = 0b101, 0b110, 0b010
#: a sleeper wakes when the load from its live contacts changed by more than this x its weight
#: (x its radius for the torque): a calm grain's own residual is below ~0.01 x (v_s over K steps
#: of gravity), so only a neighbour's new push or pull passes it
WAKE_LOAD = 0.1
#: a sleeping round waits for at least this many candidates, or this share of the awake grains
MIN_BATCH, MIN_BATCH_SHARE = 8, 0.01


class _Sleep:
    """What the device holds between checks (not checkpointed: every grain wakes before a save)."""

    def __init__(self):
        self.asleep = {}        # id -> (force, torque) from its live contacts when it fell asleep
        self.stash = {}         # (id1, id2) -> the CohFrictPhys attributes of an erased contact
        self.keys_of = {}       # id -> stash keys it is part of
        self.calm_before = set()
        self.walls = set()      # ids of the bodies that are no grains (fixed for the deposit)


_now = _Sleep()


def _speed(b):
    return max(b.state.vel.norm(), b.state.angVel.norm() * b.shape.radius)


def _other(i, bid):
    return i.id2 if i.id1 == bid else i.id1


def contact_load(i, bid):
    """(force, torque) that contact ``i`` puts on body ``bid`` (N, N m): YADE's ScGeom laws apply
    -(Fn + Fs) at the contact point to id1 and the opposite to id2, and the moment -(Mt + Mb) to
    id1 and +(Mt + Mb) to id2 (checked against O.forces in the test)."""
    p = i.phys
    f = p.normalForce + p.shearForce
    m = p.moment_twist + p.moment_bending
    x = O.bodies[bid].state.pos
    if i.id1 == bid:
        return -f, (i.geom.contactPoint - x).cross(-f) - m
    return f, (i.geom.contactPoint - x).cross(f) + m


def _live_load(bid):
    """(force, torque) on ``bid`` from its real contacts now in the container."""
    f, t = None, None
    for i in O.bodies[bid].intrs():
        if i.isReal:
            fi, ti = contact_load(i, bid)
            f, t = (fi, ti) if f is None else (f + fi, t + ti)
    if f is None:
        return Vector3.Zero, Vector3.Zero
    return f, t


def _gravity():
    """|g| of the scene's NewtonIntegrator (m/s2)."""
    for e in O.engines:
        if type(e).__name__ == "NewtonIntegrator":
            return float(e.gravity.norm())
    raise RuntimeError("bed sleep: no NewtonIntegrator in O.engines")


def _grains():
    return [b for b in O.bodies if b is not None and isinstance(b.shape, Sphere) and not b.isClumpMember
            and (b.dynamic or b.id in _now.asleep)]


def _restore(key, attrs):
    """The stashed contact ``key`` (id1, id2) back in the container with its attributes ``attrs``."""
    j = utils.createInteraction(key[0], key[1])
    for name, value in attrs.items():
        setattr(j.phys, name, value)


def _wake(ids):
    """Wake ``ids``: dynamic, mask AWAKE, their stashed contacts back as they were."""
    for bid in ids:
        _now.asleep.pop(bid, None)
        b = O.bodies[bid]
        b.dynamic = True
        b.groupMask = AWAKE
        for key in _now.keys_of.pop(bid, ()):
            attrs = _now.stash.pop(key, None)
            if attrs is not None:             # else restored already, with its other grain
                _restore(key, attrs)


def _sleep(ids):
    """Put ``ids`` to sleep (module docstring, rule 2)."""
    for bid in ids:
        b = O.bodies[bid]
        b.state.vel, b.state.angVel = Vector3.Zero, Vector3.Zero
        b.dynamic = False
        b.groupMask = SLEEP
        _now.asleep[bid] = None
    erase, walls = [], _now.walls
    for bid in ids:
        for i in O.bodies[bid].intrs():
            if not i.isReal:
                continue
            o = _other(i, bid)
            if o in _now.asleep or o in walls:
                key = (i.id1, i.id2)
                if key not in _now.stash:
                    _now.stash[key] = i.phys.dict()
                    erase.append(key)
                    for end in key:
                        if end not in walls:
                            _now.keys_of.setdefault(end, []).append(key)
    for key in erase:
        O.interactions.erase(key[0], key[1])
    for bid in ids:                          # the load a sleeper keeps from awake neighbours
        _now.asleep[bid] = _live_load(bid)
    if erase:
        O.interactions.eraseNonReal()       # the erased contacts are potential now: drop every
        _resort()                           # potential pair; the sort brings back those allowed


def step(state, v_s):
    """One check (module docstring: the rule); returns (woken, put to sleep).

    Its cost follows the awake grains, not the bed: only sleepers that touch an awake grain or
    kept a load from one can have anything to wake for (a sleeper with neither has no live
    contact, and none can appear without an awake grain touching it)."""
    awake = [b for b in _grains() if b.id not in _now.asleep]
    speed = {b.id: _speed(b) for b in awake}
    moving = {bid for bid, v in speed.items() if v >= v_s}
    suspects = {bid for bid, ref in _now.asleep.items() if ref[0].norm() > 0 or ref[1].norm() > 0}
    for b in awake:
        for i in b.intrs():
            o = _other(i, b.id)
            if i.isReal and o in _now.asleep:
                suspects.add(o)
    wake = set()
    g = _gravity()
    for bid in suspects:
        b = O.bodies[bid]
        ref = _now.asleep[bid]
        live = [i for i in b.intrs() if i.isReal]
        if not live:
            wake.add(bid)                    # it lost the awake contacts it was leaning on
            continue
        if any(_other(i, bid) in moving for i in live):
            wake.add(bid)
            continue
        f, t = _live_load(bid)
        weight = b.state.mass * g
        if ((f - ref[0]).norm() > WAKE_LOAD * weight
                or (t - ref[1]).norm() > WAKE_LOAD * weight * b.shape.radius):
            wake.add(bid)
    if wake:
        _wake(wake)
        _resort()
    calm = {bid for bid, v in speed.items() if v < v_s}
    candidates = []
    for bid in calm & _now.calm_before:
        if not any(i.isReal and _other(i, bid) in moving for i in O.bodies[bid].intrs()):
            candidates.append(bid)
    # each sleeping round ends in a full collider sort: wait for a batch of candidates (they stay
    # candidates while they stay calm)
    if len(candidates) < max(MIN_BATCH, MIN_BATCH_SHARE * len(speed)):
        candidates = []
        _now.calm_before = calm
    else:
        _now.calm_before = set()
        _sleep(candidates)
    rec = state["bed_sleep"]
    rec.update(asleep=len(_now.asleep), stashed=len(_now.stash))
    rec["woken"] = rec.get("woken", 0) + len(wake)
    rec["slept"] = rec.get("slept", 0) + len(candidates)
    rec["checks"] = rec.get("checks", 0) + 1
    return len(wake), len(candidates)


def wake_all():
    """Every sleeper awake with its contacts back (before a checkpoint; the device goes on)."""
    if _now.asleep:
        _wake(list(_now.asleep))
    for key, attrs in list(_now.stash.items()):   # none left unless a key lost its grain
        _restore(key, attrs)
    _now.stash.clear()
    _now.keys_of.clear()
    _now.calm_before = set()
    _resort()


def _default_masks():
    """Every grain and the collider back to YADE's default masks; the collider re-sorts."""
    for b in O.bodies:
        if b is not None and isinstance(b.shape, Sphere) and b.groupMask == AWAKE:
            b.groupMask = 1
    _collider().avoidSelfInteractionMask = 0
    _resort()


def install(params, state):
    """Start or resume the device for the deposit (idempotent; no-op when K is 0 or it ended)."""
    import __main__
    from yade.wrapper import PyRunner
    from . import checkpoint
    every = int(params["numerics"].get("bed_sleep_every", 0))
    O.engines = [e for e in O.engines if getattr(e, "label", "") != ENGINE]
    if every <= 0 or state.get("bed_sleep", {}).get("done"):
        if "bed_sleep" in state and not state["bed_sleep"].get("done"):
            # resumed with the device switched off (checkpoint.RESUME_KEYS allows it): its
            # checkpoint has every grain awake, only the masks are left to undo
            _default_masks()
            state["bed_sleep"].update(done=True, asleep=0, stashed=0, ended_at_step=int(O.iter),
                                      switched_off_on_resume=True)
        return
    if any(b is not None and b.isClump for b in O.bodies):
        raise ValueError("numerics.bed_sleep_every: the bed-sleep device does not handle clumps; set it to 0")
    masks = {b.groupMask for b in O.bodies if b is not None}
    if masks - {1, AWAKE, SLEEP}:
        raise ValueError(f"numerics.bed_sleep_every: the scene uses collider masks {sorted(masks)}; "
                         "the device needs YADE's default 1")
    v_s = float(params["numerics"]["bed_sleep_speed"])
    _now.__init__()                 # a fresh or loaded scene has every grain awake (saved so)
    _now.walls = {b.id for b in O.bodies if b is not None and not isinstance(b.shape, Sphere)}
    state.setdefault("bed_sleep", {"every": every, "speed_m_s": v_s, "done": False,
                                   "installed_at_step": int(O.iter)})
    for b in O.bodies:
        if b is not None and isinstance(b.shape, Sphere):
            b.groupMask = AWAKE
    _collider().avoidSelfInteractionMask = SELF
    checkpoint.before_save(wake_all)
    setattr(__main__, ENGINE, lambda: step(state, v_s))
    O.engines = O.engines + [PyRunner(command=ENGINE + "()", iterPeriod=every, label=ENGINE)]


def finish(state):
    """End the device: every grain awake as before, the engine removed. True if it was running."""
    from . import checkpoint
    running = any(getattr(e, "label", "") == ENGINE for e in O.engines)
    if not running:
        return False
    wake_all()
    _default_masks()
    O.engines = [e for e in O.engines if getattr(e, "label", "") != ENGINE]
    checkpoint.before_save(wake_all, remove=True)
    state["bed_sleep"].update(done=True, asleep=0, stashed=0, ended_at_step=int(O.iter))
    return True
