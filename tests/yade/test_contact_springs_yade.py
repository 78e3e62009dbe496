"""The rolling and twisting springs of every contact, read back from YADE (material.alpha_kr,
material.alpha_ktw).

A few spheres of unequal radii fall onto the suite's box floor (scene builder and effects exactly
as the run scripts use them) with the paper's rolling resistance and both alphas changed from
CohFrictMat's 2. After every step each real contact must have

    kr = alpha_kr ks R1 R2,   ktw = alpha_ktw ks R1 R2   (R2 = R1 at a wall, as YADE takes it)

YADE's Ip2 takes the harmonic mean of the two materials' alphas, so a wall left at 2 gives
0.44 and 0.8 instead of 0.25 and 0.5: far outside the tolerance. The time-step cap
(scene.builder.rotational_time_step) must see a wall's alphas too: with walls stiffer in rotation
than the grains its bound is shorter.
"""
import os

import pytest

from conftest import run_yade_probe
from yade_probes import falling_columns

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ALPHA_KR, ALPHA_KTW = 0.25, 0.5
RADII = [0.002, 0.003, 0.0045, 0.0025, 0.004, 0.0035]

PROBE = r'''
import json, sys
sys.path.insert(0, ROOT + "/yade_scripts")
from scene import params as P
from scene.spec import spec_from_params
from scene.builder import add_grains, add_walls_box, build_engines, rotational_time_step, set_time_step, wall_material
from yade import O
from yade.wrapper import Sphere
p = P.resolve("specimen", "sample1", "smoke", sets=[f"material.alpha_kr={ALPHA_KR}", f"material.alpha_ktw={ALPHA_KTW}"])
spec = spec_from_params(p)
build_engines(spec, p)
''' + falling_columns() + r'''
from yade import utils
rows = []
for step in range(int(round(2500 * 0.6 * utils.PWaveTimeStep() / O.dt))):   # the fall and landing
    O.step()
    for i in O.interactions:
        if not i.isReal:
            continue
        wall = not (isinstance(O.bodies[i.id1].shape, Sphere) and isinstance(O.bodies[i.id2].shape, Sphere))
        rows.append([wall, i.phys.kr, i.phys.ktw, i.phys.ks, i.geom.refR1, i.geom.refR2])
matched = rotational_time_step(p)
O.materials[wall_mat].alphaKr = O.materials[wall_mat].alphaKtw = 2.0     # a wall left at YADE's default
stiff_walls = rotational_time_step(p)
print("PROBE_JSON " + json.dumps({"rows": rows, "matched": matched, "stiff_walls": stiff_walls,
                                  "moment_law": spec.grain_material["momentRotationLaw"]}))
'''


@pytest.fixture(scope="module")
def probe(tmp_path_factory):
    return run_yade_probe(tmp_path_factory.mktemp("contact_springs"),
                          f"ROOT = {ROOT!r}\nALPHA_KR = {ALPHA_KR!r}\nALPHA_KTW = {ALPHA_KTW!r}\nRADII = {RADII!r}\n", PROBE)


@pytest.mark.yade
def test_every_contact_has_the_params_springs_walls_included(probe):
    rows = probe["rows"]
    assert probe["moment_law"], "the paper's rolling resistance switches the moment law on"
    assert any(r[0] for r in rows) and any(not r[0] for r in rows), "needs grain-grain and grain-wall contacts"
    for wall, kr, ktw, ks, r1, r2 in rows:
        assert kr == pytest.approx(ALPHA_KR * ks * r1 * r2, rel=1e-9), ("wall" if wall else "grain", r1, r2)
        assert ktw == pytest.approx(ALPHA_KTW * ks * r1 * r2, rel=1e-9), ("wall" if wall else "grain", r1, r2)


@pytest.mark.yade
def test_the_time_step_cap_sees_the_walls_alphas(probe):
    # walls at 2 against grains at 0.5: the wall contact's alpha is 0.8, its rotational spring
    # (0.8 + 1) / (0.5 + 1) = 1.2 x stiffer, the bound sqrt(1.2) shorter when a wall contact is
    # the stiffest (it is for the smallest grain here)
    assert probe["stiff_walls"] == pytest.approx(probe["matched"] / (1.8 / 1.5) ** 0.5, rel=1e-6)
