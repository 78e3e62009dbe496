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
- ``set_time_step(params)``: O.dt = numerics.dt_safety * PWaveTimeStep(), capped by the
  rotational springs' critical step (``rotational_time_step``).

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
        # targetInterv: YADE's default (100) shrinks the sweep of slow grains to 0.1 verletDist, so
        # in a deposit some grain always outruns its sweep and the collider ran every 1.6 steps
        # (47 % of a paper-scale step); -1 gives every grain the full verletDist (docs/specimen.md)
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb(), Bo1_Facet_Aabb()],
                              targetInterv=int(params["numerics"]["collider_target_interv"]),
                              verletDist=float(params["numerics"]["collider_verlet_dist"])),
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


def _harmonic(a, b):
    """A contact's alpha from its two materials' as YADE's Ip2_CohFrictMat_CohFrictMat_CohFrictPhys
    makes it: 2 a b / (a + b), 0 if either is 0.

    >>> _harmonic(0.25, 2.0), _harmonic(2.0, 2.0), _harmonic(0.0, 2.0)
    (0.4444444444444444, 2.0, 0.0)
    """
    return 2.0 * a * b / (a + b) if a and b else 0.0


def rotational_time_step(params):
    """Critical time step (s) of the grains' rotational springs, 2 / omega_rot (a priori bound).

    Definition: each grain sphere (radius R1, inertia I = 0.4 m R1^2 at its material's density)
    has the shear stiffness k1 = young R1 poisson of its material (YADE's Ip2 takes the harmonic
    mean of the two grains' k: constant ks for the constant-kn grains, 2 ks at a rigid wall). Per
    contact, k_rot = ks_c (alpha R1 R2 + R1^2): the rolling/twisting spring plus the shear spring's
    lever, at the stiffest grain partner (R2 = Rmax, ks_c = 2 k1 kp / (k1 + kp), kp the largest k)
    or at a wall (R2 = R1 as YADE takes it, ks_c = 2 k1); alpha = max(alphaKr, alphaKtw) when grains
    and walls have the moment law, else 0, each the contact's as YADE's Ip2 makes it: the harmonic
    mean of its two materials' (0 if either is 0; at a wall the largest over the walls). omega_rot^2 = numerics.rotational_contacts x k_rot / I,
    maximised over the grains. YADE's PWaveTimeStep bounds only the translational springs; for the
    smallest grains the rotational ones are 3-5 x stiffer (omega_rot x PWaveTimeStep = 4.1 on
    smoke, 4.9 on quick), hence the cap (base.yaml numerics.rotational_dt_safety).
    """
    from yade.wrapper import Sphere
    spheres = [b for b in O.bodies if b is not None and isinstance(b.shape, Sphere)
               and (b.dynamic or b.isClumpMember)]
    if not spheres:
        return float("inf")
    walls = [b for b in O.bodies if b is not None and not isinstance(b.shape, Sphere) and not b.isClump
             and b.material is not None]
    moment = all(getattr(b.material, "momentRotationLaw", False) for b in spheres + walls)
    k = [b.material.young * b.shape.radius * b.material.poisson for b in spheres]
    k_p, r_max = max(k), max(b.shape.radius for b in spheres)
    wall_alphas = {(w.material.alphaKr, w.material.alphaKtw) for w in walls}   # a cylinder has hundreds of facets
    omega2 = 0.0
    for b, k1 in zip(spheres, k):
        r1, mat = b.shape.radius, b.material
        alpha = max(mat.alphaKr, mat.alphaKtw) if moment else 0.0
        alpha_wall = max((max(_harmonic(mat.alphaKr, a_kr), _harmonic(mat.alphaKtw, a_ktw))
                          for a_kr, a_ktw in wall_alphas), default=0.0) if moment else 0.0
        inertia = 0.4 * (4.0 / 3.0 * math.pi * r1 ** 3 * mat.density) * r1 ** 2
        k_rot = max(2.0 * k1 * k_p / (k1 + k_p) * (alpha * r1 * r_max + r1 * r1),
                    2.0 * k1 * (alpha_wall + 1.0) * r1 * r1)
        omega2 = max(omega2, params["numerics"]["rotational_contacts"] * k_rot / inertia)
    return 2.0 / math.sqrt(omega2)


def rotational_dt_bound(params):
    """The cap on dt (s): numerics.rotational_dt_safety x ``rotational_time_step`` (meta.yaml
    ``time_saving.dt_rotational_bound``)."""
    return params["numerics"]["rotational_dt_safety"] * rotational_time_step(params)


def bounded_time_step(params, pwave_safety):
    """(dt, dt_pwave): dt = min(dt_pwave, ``rotational_dt_bound``), dt_pwave = pwave_safety x
    PWaveTimeStep; dt < dt_pwave means the rotational cap is active."""
    dt_pw = pwave_safety * utils.PWaveTimeStep()
    return min(dt_pw, rotational_dt_bound(params)), dt_pw


def set_time_step(params):
    """O.dt = min(dt_safety x PWaveTimeStep, the rotational bound) (``bounded_time_step``; set after
    the grains, after post_build, and again at each density change); returns (dt, dt_pwave)."""
    O.dt, dt_pw = bounded_time_step(params, params["numerics"]["dt_safety"])
    return O.dt, dt_pw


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
