"""Rolling resistance: a contact moment opposing relative rolling (the paper's RRLCM).

It stands for the angularity of scoria grains, which spheres lack: without it a sphere packing
rolls too easily (too low angle of repose, too dense a packing). YADE: CohFrictMat with
momentRotationLaw=True and etaRoll = mu_r on grains AND walls (a contact has the moment law only if
both materials do), Law2_ScGeom6D_CohFrictPhys_CohesionMoment(always_use_moment_law=True,
useIncrementalForm=True). Rolling stiffness kr = ks * alphaKr * R1 R2 (alphaKr = material.alpha_kr)
in both conventions. Maximum rolling moment M* = maxRollPl * Fn, with maxRollPl set by ``radius``:

* ``yade_min`` (default; every run before 2026-12-13): YADE's own value,
  maxRollPl = min(etaRoll1 R1, etaRoll2 R2) = mu_r min(R1, R2); against a box or facet wall
  mu_r R (YADE gives the wall the grain's radius; checked in tests/yade/test_rolling_convention_yade.py).
* ``pfc_effective``: Itasca PFC's rolling-resistance linear model (the paper's software),
  maxRollPl = mu_r R1 R2 / (R1 + R2) grain-grain, mu_r R grain-wall. For equal spheres this is half
  of yade_min: PFC mu_r = 2 x the yade_min mu_r giving the same M*.
  How: YADE's Ip2 sets maxRollPl only when a contact's phys is created, so a PyRunner right after
  the InteractionLoop (scene/rolling_radius.py) rewrites maxRollPl of the contacts made since its
  previous run, every ``scene.rolling_radius.DEFAULT_EVERY`` = 1 step. Exact: every contact
  carries the PFC value from its second Law2 evaluation on. Approximate: in the step a contact is
  created, Law2 uses YADE's value (1-2 x the PFC one); a moment built in one step (kr x relative
  rotation in dt) is far below either cap. Cost: a Python loop over the contacts each step (wall
  time ratio measured in docs/rolling_resistance.md).

Parameters
----------
mu_r : float, -, default 0.6, plausible range 0-1.5
    rolling-resistance coefficient (paper section 3: calibrated 0.6 from the angle of repose).
radius : str, default "yade_min", one of "yade_min", "pfc_effective"
    which radius multiplies mu_r in the maximum rolling moment (see above). Left at its default
    it is not recorded in meta.yaml ``effects`` (runs before the switch existed look the same);
    ``--set rolling_resistance.radius=pfc_effective`` records it.

Example
-------
>>> class S: grain_material, wall_material, law, post_build = {}, {}, {}, []
>>> apply(S, mu_r=0.6, radius="pfc_effective"); S.grain_material["etaRoll"], len(S.post_build)
(0.6, 1)
"""
NAME = "rolling_resistance"
SUMMARY = "rolling resistance (RRLCM): contact moment up to mu_r * R * Fn, stands for angularity"
RADIUS_CONVENTIONS = ("yade_min", "pfc_effective")
PARAMS = {
    "mu_r": {"default": 0.6, "range": [0.0, 1.5], "units": "-",
             "doc": "rolling-resistance coefficient; max rolling moment = mu_r * R_roll * Fn"},
    "radius": {"default": "yade_min", "range": None, "units": "", "choices": list(RADIUS_CONVENTIONS),
               "omit_default": True,
               "doc": "R_roll: yade_min = min(R1, R2); pfc_effective = R1 R2/(R1 + R2) (R at walls)"},
}
#: scoria diagnose (docs/effects_api.md): mu_r 0 is no rolling moment
DIAGNOSIS = {"strength": "mu_r", "absent_at": 0.0, "plan": [0.3, 0.6]}


def apply(spec, mu_r, radius="yade_min"):
    """Switch on the moment law with etaRoll = mu_r for grains and walls; PFC radius on request."""
    spec.grain_material.update(momentRotationLaw=True, etaRoll=mu_r)
    spec.wall_material.update(momentRotationLaw=True, etaRoll=mu_r)
    spec.law.update(always_use_moment_law=True, useIncrementalForm=True)
    if radius == "pfc_effective":
        from scene import rolling_radius
        spec.post_build.append(rolling_radius.hook(mu_r))
