"""The rolling-moment radius convention of the rolling_resistance effect, read back from YADE.

A few spheres of unequal radii fall onto the suite's box floor (scene builder, effects, post_build
hooks exactly as the run scripts use them). After EVERY step, each real contact's maxRollPl is
compared with the convention's definition:

    yade_min       mu_r min(R1, R2) grain-grain,          mu_r R grain-wall
    pfc_effective  mu_r R1 R2 / (R1 + R2) grain-grain,    mu_r R grain-wall

The two definitions differ by a factor 1.4-2 on these radii, so a wrong convention (or a correcting
engine that does not run, or runs before the contacts exist) fails by far more than the tolerance.
"""
import os
import sys

import pytest

from conftest import run_yade_probe
from yade_probes import falling_columns

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "yade_scripts"))

from scene import rolling_radius  # noqa: E402

MU_R = 0.6
RADII = [0.002, 0.003, 0.0045, 0.0025, 0.004, 0.0035]

PROBE = r'''
import json, sys
sys.path.insert(0, ROOT + "/yade_scripts")
from scene import params as P
from scene.spec import spec_from_params
from scene.builder import add_grains, add_walls_box, build_engines, set_time_step, wall_material
from yade import O
from yade.wrapper import Sphere
out = {}
for conv in ("yade_min", "pfc_effective"):
    O.reset()
    sets = [f"rolling_resistance.mu_r={MU_R}"]
    if conv != "yade_min":                  # yade_min: the default, not named
        sets.append(f"rolling_resistance.radius={conv}")
    p = P.resolve("specimen", "sample1", "smoke", sets=sets)
    spec = spec_from_params(p)
    build_engines(spec, p)
''' + falling_columns("    ") + r'''
    # the same simulated time whatever caps dt (2500 steps of 0.6 PWaveTimeStep: the fall and landing)
    from yade import utils
    n_steps = int(round(2500 * 0.6 * utils.PWaveTimeStep() / O.dt))
    seen, rows = set(), []
    for step in range(n_steps):
        O.step()
        for i in O.interactions:
            s1, s2 = O.bodies[i.id1].shape, O.bodies[i.id2].shape
            r1 = s1.radius if isinstance(s1, Sphere) else None
            r2 = s2.radius if isinstance(s2, Sphere) else None
            if r1 is None:
                r1, r2 = r2, None
            key = (i.id1, i.id2)
            rows.append([step, r1, r2, i.phys.maxRollPl, key not in seen])
            seen.add(key)
    out[conv] = {"rows": rows, "engines": [type(e).__name__ + ":" + e.label for e in O.engines],
                 "applied": spec.applied}
print("PROBE_JSON " + json.dumps(out))
'''


@pytest.fixture(scope="module")
def probe(tmp_path_factory):
    return run_yade_probe(tmp_path_factory.mktemp("rolling_convention"), f"ROOT = {ROOT!r}\nMU_R = {MU_R!r}\nRADII = {RADII!r}\n", PROBE)


def _expected(conv, r1, r2):
    if r2 is None:
        return MU_R * r1
    return MU_R * (min(r1, r2) if conv == "yade_min" else r1 * r2 / (r1 + r2))


def _check(rows, conv):
    gg = [r for r in rows if r[2] is not None]
    gw = [r for r in rows if r[2] is None]
    # the scene must exercise what is tested: unequal grain-grain pairs, wall contacts, new contacts
    assert any(abs(r[1] - r[2]) > 1e-4 for r in gg), "no contact between unequal spheres"
    assert gw, "no grain-wall contact"
    assert sum(r[4] for r in gg) >= 3 and sum(r[4] for r in gw) >= 2
    for step, r1, r2, got, new in rows:
        assert got == pytest.approx(_expected(conv, r1, r2), rel=1e-9), (conv, step, r1, r2, new)


@pytest.mark.yade
def test_yade_min_is_yades_own_value(probe):
    _check(probe["yade_min"]["rows"], "yade_min")
    assert "PyRunner:" + rolling_radius.LABEL not in probe["yade_min"]["engines"]
    assert probe["yade_min"]["applied"]["rolling_resistance"] == {"mu_r": MU_R}   # not recorded


@pytest.mark.yade
def test_pfc_effective_after_every_step(probe):
    _check(probe["pfc_effective"]["rows"], "pfc_effective")
    eng = probe["pfc_effective"]["engines"]
    k = eng.index("PyRunner:" + rolling_radius.LABEL)
    assert eng[k - 1].startswith("InteractionLoop")
    assert probe["pfc_effective"]["applied"]["rolling_resistance"] == {"mu_r": MU_R, "radius": "pfc_effective"}


def test_pfc_radius_definition():
    assert rolling_radius.pfc_max_roll(0.6, 2.0, 2.0) == pytest.approx(0.5 * rolling_radius.yade_max_roll(0.6, 2.0, 2.0))
    assert rolling_radius.pfc_max_roll(0.5, 1.0, 3.0) == pytest.approx(0.375)
    assert rolling_radius.pfc_max_roll(0.5, 1.0, None) == rolling_radius.yade_max_roll(0.5, 1.0, None) == 0.5
