"""The effect plug-ins: pure-Python geometry of the clump template, and a YADE probe that builds a
tiny scene with the suite's own builder for each effect set and reads back what YADE holds
(materials, interaction physics, clump count) after a few thousand steps."""
import math
import os
import sys

import numpy as np
import pytest

from conftest import run_yade_probe

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "yade_scripts"))

import effects  # noqa: E402
from effects import clumps  # noqa: E402


def _raster_sphericity(d, r=1.0, n=1200):
    """Da/Dc of the union of two discs measured on a pixel grid (independent of the closed form)."""
    half = d / 2 + r
    x = np.linspace(-half, half, n)
    X, Y = np.meshgrid(x, np.linspace(-r, r, int(n * r / half)))
    inside = ((X + d / 2) ** 2 + Y ** 2 <= r * r) | ((X - d / 2) ** 2 + Y ** 2 <= r * r)
    area = inside.mean() * (2 * half) * (2 * r)
    return math.sqrt(4 * area / math.pi) / (2 * half)


@pytest.mark.parametrize("target", [0.75, 0.81, 0.9, 0.97])
def test_template_projected_sphericity_matches_target(target):
    d = clumps.dyad_distance(target)
    assert _raster_sphericity(d) == pytest.approx(target, abs=3e-3)
    radii, pos = clumps.template(target)
    assert radii == [1.0, 1.0] and pos[1][0] - pos[0][0] == pytest.approx(d)


def test_inscribed_volume_ratio_by_monte_carlo():
    rng = np.random.default_rng(0)
    d = clumps.dyad_distance(0.81)
    r = 2.0 / (d + 2.0)
    p = rng.uniform(-1, 1, (400000, 3))
    p = p[(p ** 2).sum(1) <= 1]
    h = d * r / 2
    inside = (((p - [h, 0, 0]) ** 2).sum(1) <= r * r) | (((p + [h, 0, 0]) ** 2).sum(1) <= r * r)
    assert inside.mean() == pytest.approx(clumps.inscribed_volume_ratio(0.81), abs=0.005)


def test_effect_parameters_are_validated():
    with pytest.raises(effects.EffectError, match="cohesion: strength = -1.*out of range"):
        effects.validate({"cohesion": {"strength": -1.0}})
    with pytest.raises(effects.EffectError, match="clumps: sphericity = 0.5"):
        effects.validate({"clumps": {"sphericity": 0.5}})
    with pytest.raises(effects.EffectError, match="unknown parameter"):
        effects.validate({"wall_friction": {"mu": 0.3}})
    assert effects.validate({"twisting_resistance": {}}) == {"twisting_resistance": {"eta_twist": 0.5, "alpha_ktw": 2.0}}


PROBE = r'''
import json, math, sys
sys.path.insert(0, ROOT + "/yade_scripts")
from scene import params as P
from scene.spec import spec_from_params
from scene.builder import add_grains, add_walls_box, build_engines, set_time_step, wall_material
from yade import O
CONFIGS = {
    "bare": dict(no_effects=["rolling_resistance"]),
    "paper": dict(),
    "twist": dict(sets=["twisting_resistance.eta_twist=0.4"]),
    "twist_only": dict(no_effects=["rolling_resistance"], add_effects=["twisting_resistance"]),
    "cohesion": dict(sets=["cohesion.strength=300"]),
    "walls": dict(sets=["wall_friction.mu_w=0.25"]),
    "clumps": dict(add_effects=["clumps"]),
}
out = {}
for name, kw in CONFIGS.items():
    O.reset()
    p = P.resolve("specimen", "sample1", "smoke", **kw)
    spec = spec_from_params(p)
    build_engines(spec, p)
    r = 0.003
    walls = add_walls_box((0, 0, 0), (0.02, 0.02, 0.05), wall_material(spec, p, r), 0.005)
    centres = [(0.006 + 0.0061 * i, 0.006 + 0.0061 * j, 1.02 * r + 0.0061 * k)
               for i in range(2) for j in range(2) for k in range(2)]
    ids = add_grains(spec, p, centres, [r] * 8)
    set_time_step(p)
    # the same simulated time whatever caps dt (4000 steps of 0.6 PWaveTimeStep: fall, contact, rest)
    from yade import utils
    O.run(int(round(4000 * 0.6 * utils.PWaveTimeStep() / O.dt)), True)
    grain = [b for b in O.bodies if b.mat is not None and b.id not in walls][0]
    real = [i for i in O.interactions if i.isReal]
    gg = [i for i in real if i.id1 not in walls and i.id2 not in walls]
    gw = [i for i in real if i.id1 in walls or i.id2 in walls]
    ph = lambda i: {k: getattr(i.phys, k) for k in ("maxTwistPl", "maxRollPl", "normalAdhesion",
                    "cohesionBroken", "momentRotationLaw", "tangensOfFrictionAngle", "kn")}
    out[name] = {"applied": spec.applied, "n_grains": len(ids),
                 "density_scaling": p["numerics"]["density_scaling"],
                 "n_clumps": sum(b.isClump for b in O.bodies),
                 "n_members": sum(b.isClumpMember for b in O.bodies),
                 "max_z": max(b.state.pos[2] for b in O.bodies if b.id not in walls),
                 "grain_mat": {k: getattr(grain.mat, k) for k in ("etaTwist", "isCohesive", "normalCohesion")},
                 "gg": [ph(i) for i in gg], "gw": [ph(i) for i in gw]}
print("PROBE_JSON " + json.dumps(out))
'''


@pytest.fixture(scope="module")
def probe(tmp_path_factory):
    return run_yade_probe(tmp_path_factory.mktemp("effects_probe"), f"ROOT = {ROOT!r}\n", PROBE)


@pytest.mark.yade
def test_twisting_resistance_sets_the_twist_limit(probe):
    r = 0.003
    assert all(not c["momentRotationLaw"] for c in probe["bare"]["gg"])
    assert all(c["maxTwistPl"] < 0 for c in probe["paper"]["gg"])          # paper model: no twist limit set
    tw = probe["twist"]["gg"]
    assert tw and all(c["maxTwistPl"] == pytest.approx(0.4 * r) and c["maxRollPl"] == pytest.approx(0.6 * r) for c in tw)
    only = probe["twist_only"]["gg"]
    # twist alone must not smuggle in a rolling moment: rolling limit 0
    assert only and all(c["maxRollPl"] == 0.0 and c["maxTwistPl"] == pytest.approx(0.5 * r) for c in only)


@pytest.mark.yade
def test_cohesion_makes_bonds_of_the_requested_strength(probe):
    coh = probe["cohesion"]
    scaling = coh["density_scaling"]      # the profile's; cohesion keeps the real Bond number
    assert coh["grain_mat"]["isCohesive"] and coh["grain_mat"]["normalCohesion"] == pytest.approx(300 * scaling)
    bonds = [c for c in coh["gg"] if not c["cohesionBroken"]]
    assert bonds and all(c["normalAdhesion"] == pytest.approx(300 * scaling * 0.003 ** 2) for c in bonds)
    assert all(c["normalAdhesion"] == 0 for c in probe["paper"]["gg"])
    assert all(c["normalAdhesion"] == 0 for c in coh["gw"])                # walls are not sticky


@pytest.mark.yade
def test_wall_friction_changes_only_wall_contacts(probe):
    w = probe["walls"]
    assert w["gw"] and all(c["tangensOfFrictionAngle"] == pytest.approx(0.25) for c in w["gw"])
    assert all(c["tangensOfFrictionAngle"] == pytest.approx(0.7) for c in w["gg"])
    assert all(c["tangensOfFrictionAngle"] == pytest.approx(0.7) for c in probe["paper"]["gw"])


@pytest.mark.yade
def test_clumps_replace_every_grain_and_settle(probe):
    c = probe["clumps"]
    assert c["n_clumps"] == 8 and c["n_members"] == 16 and c["n_grains"] == 8
    assert c["max_z"] < 0.03                                   # no explosion out of the box
    assert c["gg"] and all(x["kn"] == pytest.approx(1e7, rel=1e-6) for x in c["gg"])   # constant kn kept
    assert probe["paper"]["n_clumps"] == 0
