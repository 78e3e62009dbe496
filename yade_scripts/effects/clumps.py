"""Non-spherical grains: every sphere replaced by a clump of two overlapping equal spheres (a dyad).

Scoria grains are sub-spherical (mean Wadell sphericity S = 0.81, paper section 2); elongated
grains interlock and pack differently from spheres. The clump template is a dyad of two equal
spheres (radius r, centres a distance d apart) whose projected sphericity, paper eq. (1),

    S = Da / Dc,   Da = sqrt(4 A / pi),   Dc = d + 2 r,

equals the ``sphericity`` parameter. A is the area of the projection on a plane containing the
dyad's axis (the grain lying on its largest face, as photographed for the measurement): the
union of two discs, A = 2 pi r^2 - lens(d), lens(d) = 2 r^2 acos(d / 2r) - (d / 2) sqrt(4 r^2 - d^2).
S falls from 1 (d = 0) to 1/sqrt(2) = 0.707 (d = 2r, touching), so 0.72 <= sphericity <= 1.

In a ``post_build`` hook every grain sphere (radius R) is replaced by a dyad INSCRIBED in it
(length d + 2r = 2R, random orientation, seeded): the loose cloud stays free of overlaps (an
equal-volume dyad is 1.34 R long at S = 0.81 and makes overlapping neighbours explode). The
price, stated in meta.yaml through ``grain_shape``: each grain's volume is multiplied by
``volume_ratio`` (0.42 at S = 0.81), the same factor for every size, so the GSD's shape is kept
and its sizes scale by volume_ratio^(1/3). Each member gets a copy of its sphere's material with
young x R / r, so every member-member contact keeps exactly kn (the suite's constant-kn rule).
Contacts between members of one clump are not computed by YADE and not exported.

Parameters
----------
sphericity : float, -, default 0.81, plausible range 0.72-1.0
    Wadell projected sphericity S of the grain shape (0.81 measured on 30 grains per fraction).

Example
-------
>>> round(dyad_sphericity(dyad_distance(0.81)), 4)
0.81
>>> round(inscribed_volume_ratio(0.81), 2)
0.42
"""
import math

NAME = "clumps"
SUMMARY = "non-spherical grains: dyad clumps of equal volume with projected sphericity S (default 0.81)"
PARAMS = {
    "sphericity": {"default": 0.81, "range": [0.72, 1.0], "units": "-",
                   "doc": "Wadell projected sphericity Da/Dc of the two-sphere clump template (eq. 1)"},
}
#: scoria diagnose (docs/effects_api.md): sphericity 1 is a single sphere
DIAGNOSIS = {"strength": "sphericity", "absent_at": 1.0, "plan": [0.9, 0.81]}


def dyad_sphericity(d, r=1.0):
    """Projected sphericity Da/Dc of two discs of radius ``r`` with centres ``d`` apart (0 <= d <= 2r)."""
    d = min(max(float(d), 0.0), 2.0 * r)
    lens = 2 * r * r * math.acos(d / (2 * r)) - 0.5 * d * math.sqrt(max(4 * r * r - d * d, 0.0))
    area = 2 * math.pi * r * r - lens
    return math.sqrt(4 * area / math.pi) / (d + 2 * r)


def dyad_distance(sphericity, r=1.0):
    """Centre distance d (same units as ``r``) of the dyad with the given projected sphericity."""
    if not (1 / math.sqrt(2) - 1e-12 <= sphericity <= 1.0):
        raise ValueError(f"clumps: sphericity {sphericity} outside [0.707, 1] reachable by a dyad")
    lo, hi = 0.0, 2.0 * r                  # S decreases monotonically with d: bisection
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if dyad_sphericity(mid, r) > sphericity:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def template(sphericity):
    """Relative radii and positions of the clump template (spheres of radius 1)."""
    half = 0.5 * dyad_distance(sphericity)
    return [1.0, 1.0], [(-half, 0.0, 0.0), (half, 0.0, 0.0)]


def inscribed_volume_ratio(sphericity):
    """Volume of the dyad inscribed in a sphere of radius 1 over the sphere's volume."""
    d = dyad_distance(sphericity)          # in units of the member radius r = 1
    r = 2.0 / (d + 2.0)                    # member radius when the dyad length is 2
    dd = d * r
    lens = math.pi * (4 * r + dd) * (2 * r - dd) ** 2 / 12.0
    return (2 * 4.0 / 3.0 * math.pi * r ** 3 - lens) / (4.0 / 3.0 * math.pi)


def replace_grains(O, grain_ids, sphericity, seed=0):
    """post_build hook: replace each grain sphere by the dyad inscribed in it (random axis, seeded
    by ``seed`` and the grain count); returns the clump ids (the grains' ids from now on)."""
    import random
    from yade import utils                  # only inside YADE
    from scene.builder import copy_material
    if sphericity >= 1.0:
        return None
    d = dyad_distance(sphericity)
    rng = random.Random(seed * 1000003 + len(grain_ids))
    clumps = []
    for gid in grain_ids:
        b = O.bodies[gid]
        c, R, mat = b.state.pos, b.shape.radius, b.mat
        r = 2.0 * R / (d + 2.0)
        z = rng.uniform(-1.0, 1.0)
        phi = rng.uniform(0.0, 2.0 * math.pi)
        s = math.sqrt(1.0 - z * z)
        half = 0.5 * d * r
        axis = (s * math.cos(phi) * half, s * math.sin(phi) * half, z * half)
        member_mat = copy_material(mat)
        member_mat.young = mat.young * R / r
        mid = O.materials.append(member_mat)
        O.bodies.erase(gid)
        members = [utils.sphere((c[0] + sgn * axis[0], c[1] + sgn * axis[1], c[2] + sgn * axis[2]), r,
                                material=mid) for sgn in (-1.0, 1.0)]
        clump_id, _ = O.bodies.appendClumped(members)
        clumps.append(clump_id)
    return clumps


def apply(spec, sphericity):
    """Describe the dyad grain shape and register the replacement hook."""
    radii, positions = template(sphericity)
    spec.grain_shape = {"type": "dyad_clump_inscribed", "sphericity": sphericity,
                        "rel_radii": radii, "rel_positions": positions,
                        "volume_ratio": inscribed_volume_ratio(sphericity)}
    spec.post_build.append(lambda O, grain_ids: replace_grains(O, grain_ids, sphericity))
