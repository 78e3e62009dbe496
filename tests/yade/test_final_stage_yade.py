"""The final settling stage at the real density (scene/protocol.py ``enter_final_stage``).

A YADE probe builds grains over a floor: A resting on the floor (static, carries its weight),
B in free flight moving up and sideways with spin, C falling freely, D released on the steep flank
(80 degrees from the top) of a big fixed sphere, so that it slides and rolls off while its contact
carries only a few % of its weight. With the rattler quench every step, B must lose its upward
velocity but keep its sideways velocity and spin (a grain hopping down the free surface keeps
going), C must keep falling exactly as free fall says, and A and D must
follow trajectories bit-for-bit identical to the same run without the quench (the quench never
touches a supported grain, and never freezes a grain that slides off: the rule before this one
quenched grains in contact carrying < half their weight, and held D on the flank). A grain E
pushed sideways by a contact while moving up and spinning keeps its velocity and loses only its twist about that
contact's normal (twisting resistance is off, and a twist moves nothing). Also: dt and
damping are the final-stage ones, and entering the stage twice (a resumed run) leaves one quench
engine.
"""
import os

import pytest

from conftest import ROOT, run_yade_probe

PROBE = r'''
import json, sys
sys.path.insert(0, ROOT + "/yade_scripts")
from yade import O, utils, Vector3
from yade.wrapper import (CohFrictMat, ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb,
    Bo1_Box_Aabb, InteractionLoop, Ig2_Sphere_Sphere_ScGeom6D, Ig2_Box_Sphere_ScGeom6D,
    Ip2_CohFrictMat_CohFrictMat_CohFrictPhys, Law2_ScGeom6D_CohFrictPhys_CohesionMoment,
    NewtonIntegrator)
from scene import equilibrium as EQ
from scene import protocol as PR

r = 0.004
mat = O.materials.append(CohFrictMat(young=1e7 / r, poisson=1.0, density=1780.0,
                                     frictionAngle=0.61, momentRotationLaw=True, etaRoll=0.6,
                                     isCohesive=False))
O.bodies.append(utils.box((0, 0, -0.005), (0.2, 0.2, 0.005), fixed=True, material=mat))
A = O.bodies.append(utils.sphere((0, 0, r), r, material=mat))
B = O.bodies.append(utils.sphere((0.1, 0.1, 0.05), r, material=mat))
C = O.bodies.append(utils.sphere((-0.1, -0.1, 0.08), r, material=mat))
import math
RB, th = 0.02, math.radians(80.0)      # D touches the big fixed sphere 80 degrees from its top
O.bodies.append(utils.sphere((0.1, -0.1, 0.03), RB, fixed=True, material=mat))
gap = RB + r - 5e-11                   # ~ the static overlap of its weight's normal part
D = O.bodies.append(utils.sphere((0.1 + gap * math.sin(th), -0.1, 0.03 + gap * math.cos(th)),
                                 r, material=mat))
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()]),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D(), Ig2_Box_Sphere_ScGeom6D()],
                             [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys()],
                             [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True,
                                                                        always_use_moment_law=True)]),
             NewtonIntegrator(gravity=(0, 0, -9.81), damping=0.2)]
O.dt = 0.4 * utils.PWaveTimeStep()
for b in (B, C, D):                    # B, C, D hover until A is at rest on the floor
    O.bodies[b].state.blockedDOFs = "xyzXYZ"
O.run(20000, True)
for b in (B, C, D):
    O.bodies[b].state.blockedDOFs = ""
O.bodies[B].state.vel = Vector3(0.1, -0.05, 0.5)
O.bodies[B].state.angVel = Vector3(3.0, 0.0, 50.0)
O.bodies[C].state.vel = Vector3(0.0, 0.0, -0.2)
params = {"numerics": {"final_dt_safety": 0.3, "final_damping": 0.7, "rattler_quench_every": 1,
                       "rotational_dt_safety": 0.8, "rotational_contacts": 4},
          "walls": {"mu": math.tan(0.61)}, "material": {"mu_f": math.tan(0.61)}}
floor_contact = [i for i in O.bodies[A].intrs() if i.isReal][0]
floor_contact.phys.shearForce = Vector3(1e-6, 0, 0)
PR.set_wall_friction(0.0, math.tan(0.61))            # what the unloading does
unload_tan = floor_contact.phys.tangensOfFrictionAngle
unload_shear = list(floor_contact.phys.shearForce)
PR.enter_final_stage(params)
text = PR.enter_final_stage(params)    # twice, as a resumed run does
final_tan = floor_contact.phys.tangensOfFrictionAngle
n_quench = sum(1 for e in O.engines if getattr(e, "label", "") == PR.RATTLER_QUENCH)
damping = [e.damping for e in O.engines if isinstance(e, NewtonIntegrator)][0]
dt = O.dt
O.saveTmp()
steps = 3000
vC0 = O.bodies[C].state.vel[2]
O.run(steps, True)
def st(i):
    s = O.bodies[i].state
    return {"pos": list(s.pos), "vel": list(s.vel), "angVel": list(s.angVel)}
with_q = {"A": st(A), "B": st(B), "C": st(C), "D": st(D),
          "A_weight_carried": O.forces.f(A)[2] / (O.bodies[A].state.mass * 9.81),
          "D_weight_carried": O.forces.f(D)[2] / (O.bodies[D].state.mass * 9.81)}
O.loadTmp()
O.engines = [e for e in O.engines if getattr(e, "label", "") != PR.RATTLER_QUENCH]
O.run(steps, True)
without_q = {"A": st(A), "B": st(B), "D": st(D)}
d_start = list(O.bodies[D].state.refPos)
# E: pressed sideways against a fixed grain F (a horizontal contact carries none of its weight)
# while moving up and spinning; one direct quench call after a step has computed its contact force.
O.bodies.append(utils.sphere((-0.1, 0.1, 0.1), r, fixed=True, material=mat))
E = O.bodies.append(utils.sphere((-0.1 + 1.99 * r, 0.1, 0.1), r, material=mat))
O.bodies[E].state.vel = Vector3(0.0, 0.02, 0.3)
O.bodies[E].state.angVel = Vector3(1.0, 2.0, 3.0)
O.run(1, True)
e_before = st(E)
e_force = list(O.forces.f(E))
e_real = sum(1 for i in O.bodies[E].intrs() if i.isReal)
PR._rattler_quench([O.bodies[E]], Vector3(0, 0, -9.81))
e_after = st(E)
# skeleton kinetic energy (the unscaled hand-over): G sits in the groove of two fixed grains (2
# contacts) and moves; every other dynamic grain has at most 1 contact (E: 1, A: floor only).
for xg in (-0.05 - 0.99 * r, -0.05 + 0.99 * r):
    O.bodies.append(utils.sphere((xg, 0.1, 0.1), r, fixed=True, material=mat))
G = O.bodies.append(utils.sphere((-0.05, 0.1, 0.1 + 0.99 * r * 3 ** 0.5), r, material=mat))
O.run(1, True)
contacts_per_grain = {k: sum(1 for i in O.bodies[k].intrs() if i.isReal) for k in (A, E, G)}
O.bodies[G].state.vel = Vector3(0.0, 0.3, 0.0)
O.bodies[G].state.angVel = Vector3(0.0, 0.0, 5.0)
gs = O.bodies[G].state
g_energy = 0.5 * gs.mass * 0.09 + 0.5 * gs.inertia[2] * 25.0
skeleton_energy = EQ.skeleton_kinetic_energy()
print("PROBE_JSON " + json.dumps({"with": with_q, "without": without_q, "n_quench": n_quench,
      "contacts_per_grain": list(contacts_per_grain.values()), "g_energy": g_energy,
      "skeleton_energy": skeleton_energy, "all_energy": utils.kineticEnergy(),
      "unload_tan": unload_tan, "unload_shear": unload_shear, "final_tan": final_tan,
      "E_before": e_before, "E_after": e_after, "E_force": e_force, "E_real": e_real,
      "damping": damping, "dt": dt, "pwave": utils.PWaveTimeStep(), "text": text, "steps": steps,
      "vC0": vC0}))
'''


@pytest.fixture(scope="module")
def probe(tmp_path_factory):
    return run_yade_probe(tmp_path_factory.mktemp("final_stage"), f"ROOT = {ROOT!r}\n", PROBE)


@pytest.mark.yade
def test_final_stage_settings_and_single_quench_engine(probe):
    assert probe["n_quench"] == 1
    assert probe["damping"] == pytest.approx(0.7)
    assert probe["dt"] == pytest.approx(0.3 * probe["pwave"], rel=1e-12)
    assert "every 1 steps" in probe["text"]


@pytest.mark.yade
def test_quench_stops_upward_flight_but_keeps_sideways_motion_and_spin(probe):
    b, free = probe["with"]["B"], probe["without"]["B"]
    assert b["vel"][2] <= 0.0
    assert free["vel"][2] > 0.3                                  # unquenched it was still flying up
    # sideways velocity and spin are those of the unquenched flight (local damping acts on both)
    assert b["vel"][:2] == pytest.approx(free["vel"][:2], rel=1e-9)
    assert b["angVel"] == pytest.approx(free["angVel"], rel=1e-9)
    assert abs(b["vel"][0]) > 0.05 and abs(b["angVel"][2]) > 10


@pytest.mark.yade
def test_quench_keeps_free_fall(probe):
    c = probe["with"]["C"]
    # damping acts on the weight in free fall: a = g (1 - 0.7) while falling (local damping)
    expected = probe["vC0"] - 9.81 * (1 - 0.7) * probe["steps"] * probe["dt"]
    assert c["vel"][2] == pytest.approx(expected, rel=1e-6)
    assert c["vel"][0] == 0.0 and c["vel"][1] == 0.0


@pytest.mark.yade
def test_quench_never_touches_a_supported_grain(probe):
    assert probe["with"]["A_weight_carried"] == pytest.approx(1.0, abs=0.05)
    assert probe["with"]["A"] == probe["without"]["A"]            # bit-for-bit the same trajectory


@pytest.mark.yade
def test_quench_never_freezes_a_grain_sliding_off_a_steep_contact(probe):
    d, free = probe["with"]["D"], probe["without"]["D"]
    assert 0.0 < probe["with"]["D_weight_carried"] < 0.5        # in contact, but underloaded
    # unquenched, D accelerates down and outward along the flank: at least a tenth of the damped
    # free-fall speed, with a real outward (+x) component
    speed = sum(v * v for v in free["vel"]) ** 0.5
    assert speed > 0.1 * 9.81 * (1 - 0.7) * probe["steps"] * probe["dt"]
    assert free["vel"][0] > 0.05 * speed         # tangent at 80 deg: x part cos 80 = 0.17
    assert d == free                        # and the quench left it bit-for-bit alone


@pytest.mark.yade
def test_quench_keeps_the_velocity_of_a_grain_in_contact_and_removes_only_its_twist(probe):
    before, after = probe["E_before"], probe["E_after"]
    assert probe["E_real"] == 1 and abs(probe["E_force"][0]) > 0   # one real sideways contact (x)
    m = 1780.0 * 4.0 / 3.0 * 3.141592653589793 * 0.004 ** 3
    assert probe["E_force"][2] < 0.5 * m * 9.81                    # carrying < half its weight
    assert before["vel"][2] > 0.2                                   # it was moving up
    assert after["vel"] == before["vel"] and after["pos"] == before["pos"]
    # the spin about the contact normal (x) is gone, the rolling components stay
    assert abs(after["angVel"][0]) < 1e-3 * abs(before["angVel"][0])
    assert after["angVel"][1:] == pytest.approx(before["angVel"][1:], rel=1e-3, abs=1e-6)


@pytest.mark.yade
def test_walls_frictionless_while_unloading_and_restored_for_the_final_stage(probe):
    assert probe["unload_tan"] == 0.0 and probe["unload_shear"] == [0.0, 0.0, 0.0]
    assert probe["final_tan"] == pytest.approx(__import__("math").tan(0.61), rel=1e-12)


@pytest.mark.yade
def test_skeleton_kinetic_energy_counts_only_grains_with_two_contacts(probe):
    assert probe["contacts_per_grain"] == [1, 1, 2]                # A, E, G
    assert probe["skeleton_energy"] == pytest.approx(probe["g_energy"], rel=1e-9)
    assert probe["all_energy"] > 1.5 * probe["skeleton_energy"]    # the others move too


def test_final_rattler_ke_factor_stops_where_the_snapshot_of_the_same_trajectory_was_taken(tmp_path):
    """numerics.final_rattler_ke_factor F ends the final stage on the looser criterion; a run with
    run.snapshot_final_ke_factor [F, ...] exports that moment to early_stop_fF/ and goes on. On one machine
    both follow the same trajectory, so the device must stop at the snapshot's step, with the same
    packing, and the snapshot run must end no earlier."""
    import numpy as np
    import yaml
    from conftest import launch, need_yade
    need_yade()
    common = ["specimen", "--sample", "sample2", "--profile", "smoke", "--seed", "5"]
    full, short = tmp_path / "full", tmp_path / "short"
    res = launch(*common, "--out", str(full), "--set", "run.snapshot_final_ke_factor=[10, 3]")
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    res = launch(*common, "--out", str(short), "--set", "numerics.final_rattler_ke_factor=10")
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    early = yaml.safe_load((full / "early_stop_f10" / "meta.yaml").read_text())
    end = yaml.safe_load((full / "meta.yaml").read_text())
    dev = yaml.safe_load((short / "meta.yaml").read_text())
    assert "grains with >= 2 contacts" in early["equilibrium"]["criterion"]
    assert early["equilibrium"]["kinetic_energy_ratio_max"] == 10 * end["equilibrium"]["kinetic_energy_ratio_max"]
    assert early["steps"] <= end["steps"]
    assert early["time_saving"]["unloaded_to_real_density"] is True, "the snapshot is at the real density"
    assert dev["steps"] == early["steps"], (dev["steps"], early["steps"])
    assert np.array_equal(np.loadtxt(short / "spheres.txt"), np.loadtxt(full / "early_stop_f10" / "spheres.txt"))
    assert not list(short.glob("early_stop*"))
    three = yaml.safe_load((full / "early_stop_f3" / "meta.yaml").read_text())
    assert early["steps"] <= three["steps"] <= end["steps"], "the tighter factor is met no earlier"
    # the study that validates the factor reads such pairs; a folder not exported yet is pending
    import json
    import subprocess
    import sys
    study = os.path.join(ROOT, "studies", "final_stage_study.py")
    res = subprocess.run([sys.executable, study, "--device", str(full), str(tmp_path / "later"),
                          "--out", str(tmp_path / "study"), "--points", "2e5"], capture_output=True, text=True,
                         timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    summary = json.loads((tmp_path / "study" / "summary.json").read_text())
    assert summary["pending"] == [str(tmp_path / "later")]
    pair = summary["runs"][str(full)]["snapshots"]["10"]["paired"]
    assert pair["steps_saved"] == end["steps"] - early["steps"]
    assert abs(pair["porosity"]) <= 0.01 and abs(pair["coordination_number"]) <= 0.5
