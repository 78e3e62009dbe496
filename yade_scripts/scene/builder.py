"""Turn a SceneSpec + params into YADE objects: materials, walls, engines, grains.

Runs inside yade only. The shared scene code of specimen.py and repose.py (docs/specimen.md):

- ``grain_material_for_radius(spec, params, r)``: a new CohFrictMat for one sphere of radius r (m)
  with young = kn / r and poisson = ks / kn, so EVERY sphere-sphere contact gets exactly
  kn = 2 E1R1 E2R2 / (E1R1 + E2R2) = kn and ks = poisson kn = ks, whatever the radii.
- ``wall_material(spec, params, r_min)``: one stiff CohFrictMat for walls (young =
  walls.young_factor * kn / r_min, poisson = 1): a sphere-wall contact gets kn_wall = 2 kn and
  ks_wall = 2 ks to within 2 / young_factor (the rigid-wall limit of the harmonic mean).
- ``add_walls_box(lo, hi, mat, thickness)``: floor + 4 side walls (open top); {body id: name}.
- ``build_engines(spec, params)``: the engine list (gravity -z, local damping).
- ``add_grains(spec, params, centres, radii)``: the spheres, then ``spec.post_build`` hooks.
- ``set_time_step(params)``: O.dt = numerics.dt_safety * PWaveTimeStep().

Example (inside yade)
---------------------
>>> spec = spec_from_params(params)                                  # doctest: +SKIP
>>> walls = add_walls_box((0, 0, 0), (0.1, 0.1, 0.2), wall_material(spec, params, 2e-3), 0.01)
"""
import math

from yade import O, utils
from yade.wrapper import (Bo1_Box_Aabb, Bo1_Facet_Aabb, Bo1_Sphere_Aabb, CohFrictMat,
                          ForceResetter, Ig2_Box_Sphere_ScGeom6D, Ig2_Facet_Sphere_ScGeom6D,
                          Ig2_Sphere_Sphere_ScGeom6D, InsertionSortCollider, InteractionLoop,
                          Ip2_CohFrictMat_CohFrictMat_CohFrictPhys,
                          Law2_ScGeom6D_CohFrictPhys_CohesionMoment, NewtonIntegrator)

GRAVITY = (0.0, 0.0, -9.81)


def grain_density(params):
    """Density (kg/m3) given to grains: real density x the density-scaling factor."""
    return params["material"]["density"] * params["numerics"]["density_scaling"]


def grain_material_for_radius(spec, params, r):
    """Append a CohFrictMat for one grain sphere of radius ``r`` (m); return its material id."""
    m = params["material"]
    kwargs = dict(spec.grain_material)
    kwargs.update(young=m["kn"] / r, poisson=m["ks"] / m["kn"], density=grain_density(params),
                  frictionAngle=math.atan(m["mu_f"]))
    return O.materials.append(CohFrictMat(**kwargs))


grain_material = grain_material_for_radius


def wall_material(spec, params, r_min):
    """Append the walls' CohFrictMat (rigid-wall limit, friction atan(walls.mu)); return its id."""
    kwargs = dict(spec.wall_material)
    kwargs.setdefault("frictionAngle", math.atan(params["walls"]["mu"]))
    kwargs.update(young=params["walls"]["young_factor"] * params["material"]["kn"] / r_min,
                  poisson=1.0, density=params["material"]["density"])
    return O.materials.append(CohFrictMat(**kwargs))


def copy_material(mat):
    """A new material of the same class with every attribute of ``mat`` except its id and label
    (not yet appended to O.materials)."""
    return mat.__class__(**{k: v for k, v in mat.dict().items() if k not in ("id", "label")})


def add_walls_box(lo, hi, mat, thickness):
    """Floor and four side walls (fixed boxes) around the interior [lo, hi]; {id: name}."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    t = thickness
    cx, cy, cz = (x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2
    hx, hy, hz = (x1 - x0) / 2 + t, (y1 - y0) / 2 + t, (z1 - z0) / 2
    boxes = {
        "floor": ((cx, cy, z0 - t / 2), (hx, hy, t / 2)),
        "xmin": ((x0 - t / 2, cy, cz), (t / 2, hy, hz)),
        "xmax": ((x1 + t / 2, cy, cz), (t / 2, hy, hz)),
        "ymin": ((cx, y0 - t / 2, cz), (hx, t / 2, hz)),
        "ymax": ((cx, y1 + t / 2, cz), (hx, t / 2, hz)),
    }
    names = {}
    for name, (centre, half) in boxes.items():
        bid = O.bodies.append(utils.box(center=centre, extents=half, fixed=True, material=mat,
                                        wire=True))
        names[bid] = name
    return names


def build_engines(spec, params, gravity=GRAVITY):
    """Set O.engines: collider, 6D geometry, CohFrictPhys, CohesionMoment law, Newton."""
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb(), Bo1_Facet_Aabb()]),
        InteractionLoop(
            [Ig2_Sphere_Sphere_ScGeom6D(), Ig2_Box_Sphere_ScGeom6D(), Ig2_Facet_Sphere_ScGeom6D()],
            [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(**spec.ip2)],
            [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(**spec.law)],
        ),
        NewtonIntegrator(gravity=gravity, damping=params["numerics"]["damping"]),
    ]


def add_grains(spec, params, centres, radii):
    """Append one sphere per (centre, radius) with its own constant-kn material; run post_build.

    Returns the list of grain body ids (after the hooks ran, the ids of the grains as the hooks
    left them, e.g. clump ids, are what the hooks return if they return a list).
    """
    ids = []
    for c, r in zip(centres, radii):
        mid = grain_material_for_radius(spec, params, float(r))
        ids.append(O.bodies.append(utils.sphere(tuple(map(float, c)), float(r), material=mid)))
    for hook in spec.post_build:
        new = hook(O, ids)
        if new is not None:
            ids = list(new)
    return ids


def set_time_step(params):
    """O.dt = dt_safety * PWaveTimeStep() (set after the grains, and after post_build)."""
    O.dt = params["numerics"]["dt_safety"] * utils.PWaveTimeStep()
    return O.dt


def rescale_grain_density(factor):
    """Multiply the mass and inertia of every dynamic body, and its material's density, by
    ``factor`` (walls untouched). Used to unload a density-scaled deposit back to real density."""
    mats = set()
    for b in O.bodies:
        if b is None or not (b.dynamic or b.isClumpMember):
            continue
        b.state.mass *= factor
        b.state.inertia = b.state.inertia * factor
        if b.material is not None:
            mats.add(b.material.id)
    for mid in mats:
        if mid >= 0:
            O.materials[mid].density *= factor
