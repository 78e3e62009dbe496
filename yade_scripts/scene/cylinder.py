"""The cylinder-lift (cylindrical vessel pouring) test: vessel, floor, lift, heap checks.

Definition (paper section 3, Itasca 2015): a open cylinder of facets standing on a floor is
filled by gravity, the grains settle, the cylinder is lifted vertically at a constant speed
``repose.lift_speed`` (m/s) until its bottom edge is one Dmax above the highest grain, and the
grains spill into a heap that settles to rest.

* **Floor**: a fixed, smooth box (its top face at z = 0) with the walls' material: sliding friction
  atan(walls.mu) (a contact uses min with mu_f, so by default the grains' 0.7) AND, when the
  ``rolling_resistance`` effect is on, the same rolling resistance as grain-grain contacts (YADE
  treats the box as a virtual sphere of the grain's radius, so the maximum rolling moment is
  mu_r R Fn). It stands for a rough board, and is much cheaper than a layer of fixed grains, which
  would double the sphere count of the small profiles.
* **Cylinder**: ``yade.geom.facetCylinder`` side only (no lid, no bottom), ``segments`` facets,
  walls' material; kinematic: the facets stay non-dynamic and a TranslationEngine gives them the
  velocity (0, 0, lift_speed) during the lift (0 before and after).
* **At rest**: the heap is measured only when, for ``consecutive_checks`` checks in a row,
  the unbalanced force is below ``equilibrium.unbalanced_force_max`` and the kinetic energy ratio
  Ek / sum(m g Dmin) is below ``equilibrium.kinetic_energy_ratio_max`` (the criterion the
  specimens use; recorded in meta.yaml ``equilibrium``).

The pure-Python parts (``validate_repose``, ``fill_solid_volume``) import no
yade; the builders import it lazily.

Example (inside yade)
---------------------
>>> mat = wall_material(spec, params, r_min)                             # doctest: +SKIP
>>> floor = add_floor(mat, half_size=0.3)                                # doctest: +SKIP
>>> ids = add_cylinder(mat, radius=0.05, height=0.2, segments=24)        # doctest: +SKIP
>>> O.engines += [lift_engine(ids, 0.05)]                                # doctest: +SKIP
"""
import math

# The repose section of the params (params/repose/<profile>.yaml): key -> (lower, upper, units).
# Lower bounds are exclusive: a lift speed of 0 would never empty the vessel.
REPOSE_KEYS = {
    "cylinder_radius": (0.0, None, "m"),
    "fill_height": (0.0, None, "m"),
    "lift_speed": (0.0, None, "m/s"),
    "segments": (4, 1000, "facets"),       # facetCylinder needs >= 5
    "floor_half_size": (0.0, None, "m"),
    "max_settle_time": (0.0, None, "s"),
}
STIFFNESS_MODELS = ("constant", "young")


class ReposeParamsError(ValueError):
    """Bad repose parameters; the message names where the value came from and the field."""


def validate_repose(params, where="params"):
    """Check params['repose'] and the stiffness model; return the repose dict.

    ``where`` names the source (e.g. a table row) in the message. Raises ReposeParamsError.

    >>> validate_repose({"repose": {"cylinder_radius": 0.05, "fill_height": 0.1, "lift_speed": 0.0,
    ...     "segments": 24, "floor_half_size": 0.3, "max_settle_time": 5.0,
    ...     "stiffness_model": "constant"}})
    Traceback (most recent call last):
    ...
    scene.cylinder.ReposeParamsError: params: repose.lift_speed = 0.0 must be > 0 m/s
    """
    rep = params.get("repose")
    if not isinstance(rep, dict):
        raise ReposeParamsError(f"{where}: no 'repose' section (params/repose/<profile>.yaml)")
    for key, (lo, hi, units) in REPOSE_KEYS.items():
        if key not in rep:
            raise ReposeParamsError(f"{where}: repose.{key} is missing ({units})")
        v = rep[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ReposeParamsError(f"{where}: repose.{key} must be a finite number ({units}), got {v!r}")
        if lo is not None and not v > lo:
            raise ReposeParamsError(f"{where}: repose.{key} = {v!r} must be > {lo:g} {units}")
        if hi is not None and v > hi:
            raise ReposeParamsError(f"{where}: repose.{key} = {v!r} must be <= {hi:g} {units}")
    model = rep.get("stiffness_model")
    if model not in STIFFNESS_MODELS:
        raise ReposeParamsError(f"{where}: repose.stiffness_model must be one of "
                                f"{', '.join(STIFFNESS_MODELS)}, got {model!r}")
    if rep["floor_half_size"] <= rep["cylinder_radius"]:
        raise ReposeParamsError(f"{where}: repose.floor_half_size = {rep['floor_half_size']} m must exceed "
                                f"repose.cylinder_radius = {rep['cylinder_radius']} m")
    return rep


def fill_solid_volume(rep, porosity):
    """Solid volume (m^3) that fills the cylinder to ``fill_height`` at ``porosity``."""
    return math.pi * rep["cylinder_radius"] ** 2 * rep["fill_height"] * (1.0 - porosity)


def cloud_square_half_side(radius):
    """Half side (m) of the square inscribed in the cylinder: the loose cloud is placed there."""
    return radius / math.sqrt(2.0)


def add_floor(mat, half_size, thickness=0.02, floor_z=0.0):
    """A fixed box whose top face is z = floor_z, ``2 half_size`` wide (m); returns its id."""
    from yade import O, utils
    return O.bodies.append(utils.box(center=(0.0, 0.0, floor_z - thickness / 2),
                                     extents=(half_size, half_size, thickness / 2),
                                     fixed=True, material=mat, wire=True))


def add_cylinder(mat, radius, height, segments, floor_z=0.0):
    """Side facets of a vertical cylinder (axis x = y = 0) standing on z = floor_z; their ids."""
    from yade import O, geom
    facets = geom.facetCylinder(center=(0.0, 0.0, floor_z + height / 2), radius=radius, height=height,
                                segmentsNumber=int(segments), wallMask=4, material=mat, wire=True,
                                fixed=True)
    return O.bodies.append(facets)


def lift_engine(ids, speed):
    """TranslationEngine lifting ``ids`` at ``speed`` m/s along +z; created dead (switched on later)."""
    from yade.wrapper import TranslationEngine
    return TranslationEngine(ids=list(ids), translationAxis=(0, 0, 1), velocity=float(speed),
                             dead=True, label="lift")


PRUNE_COMMAND = "import scene.cylinder as _cyl; _cyl.prune_lost_grains()"


def prune_engine(half_size, every=100):
    """PyRunner that removes grains which ran off the floor (see :func:`prune_lost_grains`).

    Without it a grain without rolling resistance rolls off a smooth floor for ever and the heap
    never comes to rest. The floor half size is kept in ``O.tags`` so checkpoints carry it.
    """
    from yade import O
    from yade.wrapper import PyRunner
    O.tags["repose_floor_half_size"] = repr(float(half_size))
    return PyRunner(command=PRUNE_COMMAND, iterPeriod=int(every), label="prune")


def prune_lost_grains():
    """Erase grains (spheres or whole clumps) whose centre left the floor square or fell below it.

    Counts and masses are accumulated in ``O.tags['repose_lost']`` / ``['repose_lost_mass']``
    (recorded in meta.yaml ``repose.lost_grains``: the heap is measured on what stayed).
    """
    from yade import O
    from yade.wrapper import Sphere
    half = float(O.tags["repose_floor_half_size"])
    gone, mass = [], 0.0
    for b in O.bodies:
        if b is None or not b.dynamic or not (b.isClump or isinstance(b.shape, Sphere)):
            continue
        p = b.state.pos
        if abs(p[0]) > half or abs(p[1]) > half or p[2] < 0.0:
            gone.append((b.id, b.isClump))
            mass += b.state.mass
    for i, is_clump in gone:
        O.bodies.erase(i, True) if is_clump else O.bodies.erase(i)
    if gone:
        keys = O.tags.keys()
        O.tags["repose_lost"] = str(int(O.tags["repose_lost"] if "repose_lost" in keys else 0) + len(gone))
        O.tags["repose_lost_mass"] = repr(float(O.tags["repose_lost_mass"] if "repose_lost_mass" in keys else 0.0) + mass)


def grain_spheres():
    """The grains' sphere bodies (free spheres and clump members; not the floor or cylinder)."""
    from yade import O
    from yade.wrapper import Sphere
    return [b for b in O.bodies
            if b is not None and isinstance(b.shape, Sphere) and (b.dynamic or b.isClumpMember)]


def grain_mass():
    """Total mass (kg, including density scaling) of the grains still in the scene."""
    from yade import O
    from yade.wrapper import Sphere
    return sum(b.state.mass for b in O.bodies if b is not None and b.dynamic
               and (b.isClump or isinstance(b.shape, Sphere)))


def lost_grains():
    """(number, mass in kg including density scaling) of grains pruned so far."""
    from yade import O
    keys = O.tags.keys()
    return (int(O.tags["repose_lost"]) if "repose_lost" in keys else 0,
            float(O.tags["repose_lost_mass"]) if "repose_lost_mass" in keys else 0.0)


def young_grain_material(spec, params):
    """One CohFrictMat for all grains with young = E_c (the paper's Potyondy & Cundall stiffness).

    YADE's Ip2_CohFrictMat then gives kn = 2 E_c R1 R2 / (R1 + R2) (and kn = 2 E_c R at the
    stiff walls), ks = poisson kn with poisson = material.ks / material.kn.
    """
    from yade import O
    from yade.wrapper import CohFrictMat
    from scene.builder import grain_density
    m = params["material"]
    kwargs = dict(spec.grain_material)
    kwargs.update(young=m["E_c"], poisson=m["ks"] / m["kn"], density=grain_density(params),
                  frictionAngle=math.atan(m["mu_f"]))
    return O.materials.append(CohFrictMat(**kwargs))
