"""Specimen preparation (scene/preparation.py): the contact-law switch of ``fill_then_switch``.

A YADE probe puts a row of three grains (radii 3, 4.5, 6 mm) on a box floor, each touching the
next, made with the study values (mu_f 0.7, mu_r 0.6), switches the existing contacts to the fill
values (0.1, 0) and back, and compares every contact's friction and rolling-moment cap with what
YADE's own Ip2 makes for the same pair when the contact is created afresh under each law (erase
the interactions, let the collider and Ip2 rebuild them): equal to rounding, in both rolling-radius
conventions. Then a smoke specimen prepared with ``fill_then_switch`` settles, records the switch
in meta.yaml, ends at the study values, and is the denser-contact, unwedged packing the study
measured (margins in the test).
"""
import math

import pytest
import yaml

from conftest import ROOT, launch, need_yade, run_yade_probe

PROBE = r'''
import json, math, sys
sys.path.insert(0, ROOT + "/yade_scripts")
from yade import O, utils
from yade.wrapper import (CohFrictMat, ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb,
    Bo1_Box_Aabb, InteractionLoop, Ig2_Sphere_Sphere_ScGeom6D, Ig2_Box_Sphere_ScGeom6D,
    Ip2_CohFrictMat_CohFrictMat_CohFrictPhys, Law2_ScGeom6D_CohFrictPhys_CohesionMoment,
    NewtonIntegrator)
from scene import preparation, rolling_radius

def build(mu_f, mu_r):
    O.reset()
    grains = [O.materials.append(CohFrictMat(young=1e7 / r, poisson=1.0, density=1780.0,
              frictionAngle=math.atan(mu_f), momentRotationLaw=True, etaRoll=mu_r)) for r in (0.003, 0.0045, 0.006)]
    wall = O.materials.append(CohFrictMat(young=1e10, poisson=1.0, density=1780.0,
                              frictionAngle=math.atan(0.5), momentRotationLaw=True, etaRoll=mu_r))
    O.bodies.append(utils.box((0, 0, -0.005), (0.1, 0.1, 0.005), fixed=True, material=wall))
    ov, x, radii = 1e-5, 0.0, (0.003, 0.0045, 0.006)
    for k, r in enumerate(radii):      # a row on the floor, each touching the next
        if k:
            q = radii[k - 1]
            x += math.sqrt((q + r - ov) ** 2 - (r - q) ** 2)
        O.bodies.append(utils.sphere((x, 0, r - ov), r, material=grains[k], fixed=True))
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D(), Ig2_Box_Sphere_ScGeom6D()],
                                 [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys()],
                                 [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True,
                                                                            always_use_moment_law=True)]),
                 NewtonIntegrator(gravity=(0, 0, 0))]
    O.dt = 1e-7

def contacts():
    return {f"{i.id1}-{i.id2}": [i.phys.tangensOfFrictionAngle, i.phys.maxRollPl]
            for i in O.interactions if i.isReal}

def fresh(mu_f, mu_r, pfc):
    build(mu_f, mu_r)
    if pfc:
        rolling_radius.install(O, mu_r)
    O.run(2, True)
    return contacts()

out = {}
for pfc in (False, True):
    key = "pfc" if pfc else "yade"
    study, fill = fresh(0.7, 0.6, pfc), fresh(0.1, 0.0, pfc)
    build(0.7, 0.6)
    if pfc:
        rolling_radius.install(O, 0.6)
    O.run(2, True)
    n_fill = preparation.set_contact_law(0.1, 0.0)
    O.run(2, True)                     # the pfc correction runs again: it must keep the fill cap
    switched_fill = contacts()
    preparation.set_contact_law(0.7, 0.6)
    O.run(2, True)
    out[key] = {"study": study, "fill": fill, "to_fill": switched_fill, "back": contacts(), "n": n_fill,
                "mats": [m.frictionAngle for m in O.materials]}
print("PROBE_JSON " + json.dumps(out))
'''


@pytest.mark.yade
def test_switched_contacts_equal_freshly_made_ones(tmp_path):
    res = run_yade_probe(tmp_path, f"ROOT = {ROOT!r}\n", PROBE)
    for key in ("yade", "pfc"):
        r = res[key]
        assert len(r["study"]) == 5 and r["n"] == 5           # 2 grain-grain + 3 grain-floor
        for pair, (tan_f, cap) in r["study"].items():
            assert r["back"][pair] == pytest.approx([tan_f, cap], rel=1e-12), (key, pair)
            assert r["to_fill"][pair] == pytest.approx(r["fill"][pair], rel=1e-12, abs=1e-15), (key, pair)
        # the floor's friction is its own 0.5 against the grains' 0.7 and 0.1: the smaller one
        floor = [v for p, v in r["study"].items() if p.startswith("0-")]
        assert all(v[0] == pytest.approx(0.5) for v in floor)
        assert all(v[0] == pytest.approx(0.1) for p, v in r["to_fill"].items())
        assert all(v[1] == 0.0 for v in r["to_fill"].values())
    # the conventions differ for unequal grains (pfc: mu_r R1 R2 / (R1 + R2))
    assert res["pfc"]["study"]["1-2"][1] == pytest.approx(0.6 * 0.003 * 0.0045 / 0.0075)
    assert res["yade"]["study"]["1-2"][1] == pytest.approx(0.6 * 0.003)


@pytest.mark.yade
def test_fill_then_switch_specimen_settles_at_the_study_values(tmp_path):
    need_yade()
    out = tmp_path / "fill"
    res = launch("specimen", "--sample", "sample1", "--profile", "smoke", "--out", str(out),
                 "--set", "preparation.method=fill_then_switch", "--set", "preparation.fill_mu_f=0.1")
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    meta = yaml.safe_load((out / "meta.yaml").read_text())
    prep = meta["preparation"]
    assert prep["method"] == "fill_then_switch" and prep["fill_mu_f"] == 0.1
    assert "switched to the study values mu_f 0.7, mu_r 0.6" in prep["switch"]
    assert meta["equilibrium"]["met"] is True
    assert "preparation fill_then_switch: fill with mu_f 0.1, mu_r 0" in res.stdout
    assert math.isclose(meta["params"]["material"]["mu_f"], 0.7)
    # Margins over seeds 1-4 (studies/preparation_study.py, docs/specimen.md "Preparation"): with
    # fill mu_f 0.1 the coordination number (all spheres) was 3.80-4.14 against 2.49-2.60 for
    # gravity deposition, so 3.2 lies ~4 seed sd inside either; the side walls carried 1.56-1.72 x
    # the weight (gravity 0.77-2.66), and 60 x when the switch came before the unloading.
    from scene import packing
    run = packing.read_run(str(out))
    assert packing.coordination_number(run) > 3.2
    loads = packing.wall_loads(run)
    assert 0.85 < loads["floor"] < 1.2
    assert sum(v for k, v in loads.items() if k != "floor") < 5.0


@pytest.mark.yade
def test_fill_then_switch_repose_column_switches_before_the_lift(tmp_path):
    """The repose test honours the same key: its column fills with the fill law, switches to the
    study values and settles again before the cylinder is lifted (repose.py)."""
    need_yade()
    out = tmp_path / "heap"
    res = launch("repose", "--sample", "sample1", "--profile", "smoke", "--out", str(out),
                 "--set", "preparation.method=fill_then_switch", "--set", "preparation.fill_mu_f=0.1",
                 timeout=400)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    log = res.stdout
    assert "preparation fill_then_switch: fill with mu_f 0.1, mu_r 0" in log
    assert log.index("switched to the study values") < log.index("lifting the cylinder")
    meta = yaml.safe_load((out / "meta.yaml").read_text())
    assert "switched to the study values mu_f 0.7, mu_r 0.6" in meta["preparation"]["switch"]
    assert meta["repose"]["switch_equilibrium"]["met"] is True and meta["repose"]["at_rest"] is True


def test_relax_in_box_grows_the_grains_in_the_closed_box_then_settles_under_gravity(tmp_path):
    """relax_in_box: the grains start shrunk, grow back to exactly the sampled sizes, every growth
    stage ends below the overlap tolerance, the lid never sinks below the asked porosity's height,
    the study contact law holds after it, and the specimen then settles to the usual criterion with
    no overlap deeper than gravity makes (margins: the smoke runs of docs/specimen.md)."""
    import numpy as np
    from scene import gsd, packing
    from scene import params as P
    need_yade()
    out = tmp_path / "relaxed"
    sets = ["specimen.box_side=0.05", "specimen.target_height=0.05", "preparation.method=relax_in_box",
            "preparation.growth_stages=4"]
    res = launch("specimen", "--sample", "sample1", "--profile", "smoke", "--out", str(out),
                 *[x for s in sets for x in ("--set", s)])
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    meta = yaml.safe_load((out / "meta.yaml").read_text())
    prep = meta["preparation"]
    assert prep["method"] == "relax_in_box" and prep["growth_stages"] == 4
    rec = prep["relax"]
    assert rec["done"] and rec["stage"] == 4 and len(rec["overlap_per_stage"]) == 4
    assert max(rec["overlap_per_stage"]) < prep["relax_overlap"]
    assert rec["box_porosity"] >= prep["relax_porosity"] - 1e-9, "the lid only rises"
    assert "contacts remade with the study values mu_f 0.7, mu_r 0.6" in prep["switch"]
    assert meta["equilibrium"]["met"] is True
    # the sizes are the sampled ones, to rounding (grown back by the inverse of the shrink)
    params = P.resolve("specimen", "sample1", "smoke", sets=sets)
    sp = params["specimen"]
    sieve, passing = P.target_gsd(params)
    solid = sp["box_side"] ** 2 * sp["target_height"] * (1.0 - sp["expected_porosity"])
    want = np.sort(gsd.sample_diameters(sieve, passing, solid / sp["size_scale"] ** 3, params["seed"])
                   * sp["size_scale"] / 2.0)
    got = np.sort(np.loadtxt(out / "spheres.txt")[:, 3])
    assert got.shape == want.shape and np.allclose(got, want, rtol=1e-6, atol=0.0)
    run = packing.read_run(str(out))
    overlaps = packing.relative_overlaps(run)
    assert overlaps.size and overlaps.max() < 0.05


def test_relax_in_box_that_cannot_relax_within_its_budget_fails_loudly_without_export(tmp_path):
    """A growth stage still overlapping after equilibrium.max_steps / growth_stages steps is a run
    that did not settle: exit 3, one error line naming the stage, nothing exported."""
    need_yade()
    out = tmp_path / "stuck"
    sets = ["specimen.box_side=0.05", "specimen.target_height=0.05", "preparation.method=relax_in_box",
            "preparation.growth_stages=1", "preparation.relax_overlap=1e-12", "equilibrium.max_steps=100"]
    res = launch("specimen", "--sample", "sample1", "--profile", "smoke", "--out", str(out),
                 *[x for s in sets for x in ("--set", s)])
    assert res.returncode == 3, res.stdout[-2000:] + res.stderr[-2000:]
    assert "error: relax_in_box: stage 1 of 1 still has an overlap" in res.stderr
    assert "Traceback" not in res.stderr
    assert not (out / "meta.yaml").exists()
