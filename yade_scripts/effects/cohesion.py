"""Inter-particle cohesion: tensile and shear strength of contacts (moisture bridges or fines).

Damp scoria or scoria with clayey fines sticks: capillary bridges and fine coatings give each
contact a tensile strength, which raises the angle of repose and lets a looser packing stand.
YADE: CohFrictMat(isCohesive=True, normalCohesion, shearCohesion) on grains and
Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionOnNewContacts=True), so every new contact
becomes a bond and a broken bond re-forms at the next contact, as a moisture bridge would. The
bond's normal adhesion is normalCohesion * min(R1, R2)^2 (N); it is fragile (breaks, then acts as
friction only). Walls are not cohesive.

The strength is given in real Pa. When the profile uses density scaling s (weights x s to save
time), the applied cohesion is strength x s, so the ratio of bond strength to grain weight (the
granular Bond number, which decides the packing) is the physical one.

Parameters
----------
strength : float, Pa, default 500, plausible range 0-2e4
    normal and shear cohesion (bond tensile strength) of grain-grain contacts, real units.

Example
-------
>>> class S: grain_material, ip2, time_saving = {}, {}, {"density_scaling": 10.0}
>>> apply(S, strength=200.0); S.grain_material["normalCohesion"], S.ip2
(2000.0, {'setCohesionOnNewContacts': True})
"""
NAME = "cohesion"
SUMMARY = "inter-particle cohesion (moisture bridges or fines): re-forming CohFrictMat bonds, strength in Pa"
PARAMS = {
    "strength": {"default": 500.0, "range": [0.0, 2.0e4], "units": "Pa",
                 "doc": "normal = shear cohesion of grain contacts (adhesion = strength * min(R1,R2)^2), "
                        "real Pa (multiplied by the profile's density scaling)"},
}
#: scoria diagnose (docs/effects_api.md): strength 0 is no bond
DIAGNOSIS = {"strength": "strength", "absent_at": 0.0, "plan": [5000.0, 15000.0]}


def apply(spec, strength):
    """Make grain contacts cohesive with re-forming bonds of the given strength."""
    scaled = strength * float(spec.time_saving.get("density_scaling", 1.0))
    spec.grain_material.update(isCohesive=True, normalCohesion=scaled, shearCohesion=scaled,
                               fragile=True)
    spec.ip2.update(setCohesionOnNewContacts=True)
