"""Twisting resistance: a contact moment opposing relative spin about the contact normal.

Angular, rough scoria grains touch over a finite patch rather than at a point, so relative spin
about the normal is resisted; spheres with a point contact spin freely. YADE: CohFrictMat with
momentRotationLaw=True and etaTwist = eta_twist on grains and walls (a contact has moments only if
both materials have the flag), twisting stiffness ktw = alphaKtw * ks * R1 R2 and maximum twisting
moment min(etaTwist1 R1, etaTwist2 R2) * Fn. If rolling resistance is not also applied, etaRoll
is set to 0 so that switching on the moment law does not add an (unbounded, elastic) rolling
moment by the back door.

Without this effect a moment-law contact (rolling_resistance on, the paper's model) still has
the twist spring ktw (material.alpha_ktw) and NO cap: YADE's etaTwist < 0 is an elastic,
unbounded twisting moment, so that baseline sits at eta_twist = infinity, not at the absent
end (0) of this effect's axis. Adding the effect there caps, i.e. weakens, the twisting
resistance; eta_twist = 0 is the twist-free contact of PFC's rolling-resistance linear model
(the paper's), which has no twisting moment. Hence DIAGNOSIS ``uncapped_with``: on such a
baseline ``scoria diagnose`` plans this candidate at ``plan_uncapped`` (0, the twist-free
contact, and 0.5) and fits it to its own runs (no anchor at the baseline).
How far the uncapped spring goes (docs/model_error_loop.md "Twisting on the paper's model"):
on three settled smoke specimens of the paper's model the median contact carries 0.24-0.36
min(R1, R2) Fn of twist and 17-25 % carry more than 0.75, above the rolling cap of 0.6
(studies/twist_mobilisation.py).

Parameters
----------
eta_twist : float, -, default 0.5, plausible range 0-1.5
    twisting-resistance coefficient; max twisting moment = eta_twist * min(R1, R2) * Fn.
alpha_ktw : float, -, default 2.0, plausible range 0.1-10
    twisting stiffness ratio; ktw = alpha_ktw * ks * R1 * R2 (CohFrictMat default 2); replaces
    material.alpha_ktw (the twist spring every moment-law contact has) while the effect is on.

Example
-------
>>> class S: grain_material, wall_material, law = {}, {}, {}
>>> apply(S, eta_twist=0.4, alpha_ktw=2.0); S.grain_material["etaTwist"], S.grain_material["etaRoll"]
(0.4, 0.0)
"""
NAME = "twisting_resistance"
SUMMARY = "twisting resistance: contact moment about the normal up to eta_twist * R * Fn (finite contact patch)"
PARAMS = {
    "eta_twist": {"default": 0.5, "range": [0.0, 1.5], "units": "-",
                  "doc": "twisting-resistance coefficient; max twisting moment = eta_twist * min(R1, R2) * Fn"},
    "alpha_ktw": {"default": 2.0, "range": [0.1, 10.0], "units": "-",
                  "doc": "twisting stiffness ktw = alpha_ktw * ks * R1 * R2"},
}
#: scoria diagnose (docs/effects_api.md): eta_twist 0 is no twisting moment; a baseline with
#: rolling_resistance (the moment law) and without this effect has eta_twist = infinity (above)
DIAGNOSIS = {"strength": "eta_twist", "absent_at": 0.0, "plan": [0.25, 0.5],
             "uncapped_with": ["rolling_resistance"], "plan_uncapped": [0.0, 0.5]}


def apply(spec, eta_twist, alpha_ktw):
    """Switch on the moment law with etaTwist / alphaKtw for grains and walls."""
    for mat in (spec.grain_material, spec.wall_material):
        mat.setdefault("etaRoll", 0.0)          # no rolling moment unless rolling_resistance sets one
        mat.update(momentRotationLaw=True, etaTwist=eta_twist, alphaKtw=alpha_ktw)
    spec.law.update(always_use_moment_law=True, useIncrementalForm=True)
