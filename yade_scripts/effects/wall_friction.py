"""Wall friction: the sliding friction of the container walls, floor and repose cylinder.

The vessel's walls are smoother than scoria (steel, acrylic) and their friction holds the grains
near the wall, which shapes the heap and the near-wall packing. The base model uses walls.mu
(the grain value by default); this effect sets the wall friction coefficient explicitly. A
grain-wall contact uses min(atan mu_w, atan mu_f), so values above the grains' mu_f change nothing.

Parameters
----------
mu_w : float, -, default 0.3, plausible range 0-1.0
    wall friction coefficient (about 0.2-0.4 for scoria on steel or acrylic).

Example
-------
>>> import math
>>> class S: wall_material = {}
>>> apply(S, mu_w=0.3); round(math.tan(S.wall_material["frictionAngle"]), 6)
0.3
"""
import math

NAME = "wall_friction"
SUMMARY = "friction of the container walls, floor and cylinder (mu_w; a contact uses min with mu_f)"
PARAMS = {
    "mu_w": {"default": 0.3, "range": [0.0, 1.0], "units": "-",
             "doc": "wall friction coefficient; CohFrictMat frictionAngle = atan(mu_w) for walls"},
}
#: scoria diagnose (docs/effects_api.md): absent when mu_w is the base model's walls.mu
DIAGNOSIS = {"strength": "mu_w", "absent_at": "walls.mu", "plan": [0.35, 0.0]}


def apply(spec, mu_w):
    """Set the friction angle of every wall material."""
    spec.wall_material.update(frictionAngle=math.atan(mu_w))
