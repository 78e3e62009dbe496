"""SceneSpec: the declarative physics of a run, filled from params, changed by effects.

Definition (docs/effects_api.md): pure Python, no yade import. The scene builder
(scene/builder.py) turns it into YADE objects. Fields:

grain_material : dict of extra CohFrictMat kwargs for every grain (the builder itself sets
    young = kn / R, poisson = ks / kn, density = rho * density_scaling, frictionAngle = atan(mu_f))
wall_material : dict of CohFrictMat kwargs for walls/floor/cylinder (frictionAngle = atan(walls.mu))
ip2 : kwargs for Ip2_CohFrictMat_CohFrictMat_CohFrictPhys
law : kwargs for Law2_ScGeom6D_CohFrictPhys_CohesionMoment
grain_shape : None (spheres) or a dict describing a clump template (set by an effect)
post_build : callables f(O, grain_ids) run after the grains exist, before the run starts
applied : ordered {effect name: {param: value}}, recorded in meta.yaml ``effects``
time_saving : {device: value} recorded in meta.yaml ``time_saving``

Example
-------
>>> spec = spec_from_params({"material": {"alpha_kr": 2.0, "alpha_ktw": 2.0}, "walls": {"mu": 0.7},
...                          "numerics": {"density_scaling": 1.0}, "effects": {}})
>>> spec.grain_material["momentRotationLaw"], spec.wall_material["alphaKr"], spec.wall_material["alphaKtw"]
(False, 2.0, 2.0)
"""
import math


class SceneSpec:
    """Declarative physics of a scene (see the module docstring)."""

    def __init__(self):
        self.grain_material = {}
        self.wall_material = {}
        self.ip2 = {}
        self.law = {}
        self.grain_shape = None
        self.post_build = []
        self.applied = {}
        self.time_saving = {}

    def __repr__(self):
        return (f"SceneSpec(grain_material={self.grain_material}, wall_material={self.wall_material}, "
                f"ip2={self.ip2}, law={self.law}, grain_shape={self.grain_shape}, "
                f"post_build={len(self.post_build)} hooks, applied={self.applied})")


def spec_from_params(params):
    """The bare linear contact with sliding friction, then the params' effects applied in order."""
    import effects
    spec = SceneSpec()
    # The springs' alphas on walls too: YADE takes a contact's harmonic mean of its two materials'
    # alphas, so a wall left at CohFrictMat's 2 made the grain-wall rolling spring 0.44 for grains at 0.25.
    springs = dict(alphaKr=float(params["material"]["alpha_kr"]),
                   alphaKtw=float(params["material"]["alpha_ktw"]))
    spec.grain_material.update(isCohesive=False, momentRotationLaw=False, **springs)
    spec.wall_material.update(isCohesive=False, momentRotationLaw=False,
                              frictionAngle=math.atan(params["walls"]["mu"]), **springs)
    spec.law.update(useIncrementalForm=True, always_use_moment_law=False)
    spec.time_saving["density_scaling"] = float(params["numerics"]["density_scaling"])
    effects.apply_all(spec, params.get("effects") or {})
    return spec
