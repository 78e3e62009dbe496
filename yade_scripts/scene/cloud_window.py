"""Deposit device: the grains of the falling cloud stay out of the collider until they near the pile.

Why: at paper scale the InteractionLoop takes ~65 % of a deposit step, and almost all of it goes
to pairs of cloud grains whose bounding boxes overlap (237,645 pairs for 69 contacts at step
5,510, docs/specimen.md "Paper scale"). The cloud (scene/cloud.py) is non-overlapping, starts at
rest and lies inside the side walls, so until a grain meets the pile it falls in rigid
translation with all the other cloud grains: no cloud grain can touch another one, and those
pairs only cost time (and their bounds the collider's time).

Rule (``numerics.cloud_window_every`` = K > 0; 0 = off). Every grain starts in the cloud: no
bounding box (``Body.bounded`` False), so the collider neither sorts nor pairs it and the
InteractionLoop never sees it; NewtonIntegrator moves it as before. Every K steps a cloud grain
becomes active (bounded again) when its bottom is below the local front + margin: front = the
highest top of the disturbed grains (active and no longer moving with the cloud) in its column and
the eight around it (square columns Dmax + margin wide, so any grain it could touch is among them;
the floor where there is none), margin = 2 v_rel K dt + 0.1 Dmax, v_rel the largest speed of a
disturbed grain relative to the cloud: twice the distance they could close in K steps. Then the
collider re-sorts at once, so that pairs of grains activated together get their interactions. When
no cloud grain is left the device ends. The safety is in the rule: a cloud grain has no bound, so
nothing would stop a grain that reached it unwoken (the tests check that no two grains overlap
without a contact).

So the trajectories are those of the full deposit (free fall is integrated by the same
NewtonIntegrator, local damping included); what differs is only the order of force summation
(YADE's interaction container), at round-off level. Measured and tested: docs/specimen.md,
tests/yade/test_cloud_window_yade.py. Inside yade.

Example (inside yade)
---------------------
>>> install(params, state)          # doctest: +SKIP
>>> state["cloud_window"]["cloud"]  # grains still falling  # doctest: +SKIP
4012
"""
import numpy as np
from yade import O
from yade.wrapper import Sphere

ENGINE = "_scoria_cloud_window"
#: grains woken above the disturbed front beyond the distance it can travel in K steps (in Dmax):
#: a woken grain still in the fall can be hit during the interval and pass the disturbance on to
#: the grains resting on it; with 0.1 Dmax a smoke trajectory lost a contact within 3,000 steps
SKIN = 2.0


def _collider():
    for e in O.engines:
        if type(e).__name__ == "InsertionSortCollider":
            return e
    raise RuntimeError("cloud window: no InsertionSortCollider in O.engines")


def _resort():
    """Run the collider now with a full sort: pairs of grains woken together (their bounding
    boxes already overlap, so the insertion sort would never see them cross) get their
    interactions. Setting ``doSort`` alone is not enough: with a Verlet distance the collider
    runs only when a grain has left its swept bounds, which can be too late."""
    c = _collider()
    c.doSort = True
    c()


def _grains():
    return [b for b in O.bodies if b is not None and isinstance(b.shape, Sphere) and b.dynamic
            or (b is not None and b.isClumpMember)]


def _clump_members(b):
    """The bodies to wake with grain ``b``: its clump's members, or itself."""
    if b.isClumpMember:
        return [O.bodies[i] for i in O.bodies[b.clumpId].shape.members.keys()]
    return [b]


def _hide_the_cloud():
    """Take the bounding box from every grain still in the cloud's rigid fall: no real contact and the
    velocity of the highest grain (at the start of a deposit: all of them, at rest; later, e.g.
    from a checkpoint of a deposit run without the device: those not yet disturbed)."""
    grains = _grains()
    top = max(grains, key=lambda b: b.state.pos[2])
    v0 = top.state.vel
    tol = 1e-9 * max(v0.norm(), 1e-12)
    for b in grains:
        free = (b.state.vel - v0).norm() <= tol and not any(i.isReal for i in b.intrs())
        if free:
            b.bounded = False
            b.bound = None


def _column_front(x, y, top, cell, floor):
    """front(x, y): the highest top of the grains (x, y, top) in the cell of (x, y) and its eight
    neighbours (cells of ``cell`` m; ``floor`` where there is none) -- a function of arrays."""
    ix, iy = np.floor(x / cell).astype(int), np.floor(y / cell).astype(int)
    n = int(max(ix.max(initial=0), iy.max(initial=0))) + 3
    grid = np.full((n + 2, n + 2), floor)
    np.maximum.at(grid, (ix + 1, iy + 1), top)
    near = grid.copy()
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            near[1:-1, 1:-1] = np.maximum(near[1:-1, 1:-1], grid[1 + dx:n + 1 + dx, 1 + dy:n + 1 + dy])
    return lambda qx, qy: near[np.clip(np.floor(qx / cell).astype(int), -1, n) + 1,
                               np.clip(np.floor(qy / cell).astype(int), -1, n) + 1]


def step(state, every, d_max):
    """One check of the window (module docstring: the rule); returns the grains activated."""
    grains = _grains()
    rows = []
    for b in grains:
        st = b.state
        p, v = st.pos, st.vel
        rows.append((p[0], p[1], p[2], b.shape.radius, v[0], v[1], v[2], b.bounded))
    a = np.array(rows)
    active = a[:, 7] > 0
    cloud = np.flatnonzero(~active)
    if cloud.size == 0:
        finish(state)
        return 0
    v_cloud = a[cloud[0], 4:7]           # the cloud falls as one: every cloud grain has it
    rel = np.linalg.norm(a[:, 4:7] - v_cloud, axis=1)
    # only a grain that no longer moves with the cloud can close in on it: a woken grain still
    # in the rigid fall is no front (counting it let the front climb one layer per check)
    disturbed = active & (rel > 1e-9 * max(float(np.linalg.norm(v_cloud)), 1e-9))
    v_rel = rel[disturbed].max(initial=0.0)
    margin = 2.0 * v_rel * every * O.dt + SKIN * d_max
    # contacts across a column boundary: a cloud grain can touch only grains whose centres lie
    # within Dmax + margin horizontally, i.e. in its cell or a neighbour when cells are that wide
    front = _column_front(a[disturbed, 0], a[disturbed, 1], a[disturbed, 2] + a[disturbed, 3],
                          d_max + margin, state["cloud_window"]["floor"])
    bottom = a[cloud, 2] - a[cloud, 3]
    wake = cloud[bottom < front(a[cloud, 0], a[cloud, 1]) + margin]
    woken = 0
    for k in wake:
        b = grains[int(k)]
        if b.bounded:
            continue                         # a clump member woken with its clump
        for m in _clump_members(b):
            m.bounded = True
            woken += 1
    left = int(cloud.size) - woken
    if woken:
        _resort()
    top = a[disturbed, 2] + a[disturbed, 3]
    state["cloud_window"].update(cloud=left, margin=float(margin), front_max=float(top.max(initial=0.0)))
    if left == 0:
        finish(state)
    return woken


def install(params, state, floor_z=0.0):
    """Start or resume the device for the deposit (idempotent; no-op when the K is 0 or it ended).

    A fresh deposit hides every grain still in the cloud's fall (``_hide_the_cloud``); a resumed
    one finds them hidden in the saved scene and only gets the engine back."""
    import __main__
    from yade.wrapper import PyRunner
    every = int(params["numerics"].get("cloud_window_every", 0))
    O.engines = [e for e in O.engines if getattr(e, "label", "") != ENGINE]
    if every <= 0 or state.get("cloud_window", {}).get("done"):
        return
    if "cloud_window" not in state:
        _hide_the_cloud()
        state["cloud_window"] = {"floor": float(floor_z), "every": every, "done": False,
                                 "installed_at_step": int(O.iter)}
    d_max = 2.0 * max(b.shape.radius for b in _grains())
    setattr(__main__, ENGINE, lambda: step(state, every, d_max))
    O.engines = O.engines + [PyRunner(command=ENGINE + "()", iterPeriod=every, label=ENGINE)]
    step(state, every, d_max)


def finish(state):
    """End the device: every grain bounded again (the collider re-sorts), the engine removed."""
    n = 0
    for b in _grains():
        if not b.bounded:
            b.bounded = True
            n += 1
    if n:
        _resort()
    O.engines = [e for e in O.engines if getattr(e, "label", "") != ENGINE]
    if "cloud_window" in state:
        state["cloud_window"].update(done=True, cloud=0, woken_at_finish=n, ended_at_step=int(O.iter))
