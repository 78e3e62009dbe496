"""Real YADE runs: smoke specimens of both samples, contact stiffness, hard limit, resume, batch.

Every test needs Debian's yade (skipped cleanly if it is not on PATH). The smoke specimens are
built once per session by the ``smoke_specimen`` fixture (tests/conftest.py).
"""
import json
import os
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from conftest import LAUNCH, ROOT, SYSTEM_PYTHON, YADE_SCRIPTS, kill_after_first_checkpoint, launch, need_yade
from scene import gsd, packing

pytestmark = pytest.mark.yade

META_KEYS = {"format_version", "kind", "name", "sample", "profile", "seed", "params", "effects",
             "gsd_target", "size_scale", "domain", "box", "gravity", "yade_version", "steps",
             "simulated_time", "wall_time", "equilibrium", "n_spheres", "time_saving"}
TINY = ["--set", "specimen.box_side=0.05", "--set", "specimen.target_height=0.05",
        "--set", "specimen.truncate_below_mm=6.3"]


@pytest.mark.parametrize("sample", ["sample1", "sample2"])
def test_smoke_specimen(smoke_specimen, sample):
    """The export contract and the simulated outcomes of a smoke specimen (seed 1).

    The bounds on simulated numbers hold for other trajectories (issue 19: another CPU follows
    another one), measured over seeds 11-30 of both samples with the code of this test
    (``python3 studies/specimen_margins_study.py "runs/studies/settling/runs/paper-*"`` after
    ``python3 studies/settling_study.py --first-seed 11``; min / mean / max, sd):
    core porosity 0.426 / 0.448 / 0.483 (sd 0.014) and 0.432 / 0.453 / 0.486 (0.015), bound
    [0.38, 0.53] (>= 3.2 sd each side); floor load over the weight 0.948 / 0.981 / 1.062 (0.025)
    and 0.959 / 0.989 / 1.040 (0.021), bound [0.85, 1.2] (>= 5 sd; the failure it guards against,
    a wedged packing, gave 70 x); largest GSD deviation 0.85 percentage points, bound 3; largest
    relative overlap 5e-5, bound 0.01.
    """
    folder = smoke_specimen(sample)
    run = packing.read_run(folder)
    s, meta = run["spheres"], run["meta"]
    x, r = s[:, :3], s[:, 3]
    with open(os.path.join(folder, "spheres.txt")) as fh:
        assert fh.readline().strip() == "#format x_y_z_r"
    with open(os.path.join(folder, "contacts.csv")) as fh:
        assert fh.readline().strip() == "id1,id2,cx,cy,cz,nx,ny,nz,fn,fs"
    with open(os.path.join(folder, "wall_contacts.csv")) as fh:
        assert fh.readline().strip() == "id1,wall,cx,cy,cz,nx,ny,nz,fn,fs"
    assert META_KEYS <= set(meta), META_KEYS - set(meta)
    assert meta["sample"] == sample and meta["profile"] == "smoke" and meta["seed"] == 1
    assert meta["n_spheres"] == len(s) and 200 <= len(s) <= 2000
    assert meta["effects"] == {"rolling_resistance": {"mu_r": 0.6}}
    assert meta["gravity"] == [0.0, 0.0, -9.81]
    ts = meta["time_saving"]
    assert ts["density_scaling"] == meta["params"]["numerics"]["density_scaling"]
    if ts["density_scaling"] > 1 and meta["params"]["numerics"]["unload_steps"] > 0:
        assert ts["unloaded_to_real_density"] is True and ts["steps_after_deposit"] > 0
        assert meta["deposit_equilibrium"]["met"] is True
        # the final settling at the real density ran with its own settings (docs/specimen.md)
        nm = meta["params"]["numerics"]
        assert f"dt = {nm['final_dt_safety']:g} PWaveTimeStep" in ts["final_stage"]
        assert ts["dt"] < ts["dt_deposit"] / (ts["density_scaling"] ** 0.5) * 1.001
        # every step is accounted to its stage, in the order they ran (the paper build's benchmark)
        stages = meta["performance"]["stages"]
        assert list(stages) == ["specimen deposit", "specimen unload", "specimen at real density"]
        assert sum(v["steps"] for v in stages.values()) == meta["steps"]
        assert stages["specimen deposit"]["steps"] == ts["deposit_steps"]
        assert all(v["wall_s"] > 0 and v["particle_steps_per_s"] > 0 for v in stages.values())
    # every sphere inside the box (walls may be indented by the contact overlap, < 1 % of r)
    lo, hi = np.array(meta["box"]["min"]), np.array(meta["box"]["max"])
    assert np.all(x - r[:, None] >= lo - 0.01 * r[:, None])
    assert np.all(x + r[:, None] <= hi + 0.01 * r[:, None])
    # radii within [Dmin/2, Dmax/2] of the (truncated) target GSD, and its mass curve followed
    sieve, passing = meta["gsd_target"]["sieve_mm"], meta["gsd_target"]["passing_percent"]
    scale = meta["size_scale"]
    assert r.min() >= sieve[0] / 2e3 * scale * (1 - 1e-9)
    assert r.max() <= sieve[-1] / 2e3 * scale * (1 + 1e-9)
    sim = gsd.mass_passing(2 * r / scale, sieve)
    assert np.max(np.abs(sim - np.array(passing))) < 3.0, (sim, passing)
    # target = the sample's sieve table truncated as the profile says
    cut = meta["params"]["specimen"]["truncate_below_mm"]
    ref = gsd.truncate_below(meta["params"]["gsd"]["sieve_mm"], meta["params"]["gsd"]["passing_percent"], cut)
    assert np.allclose(ref[0], sieve) and np.allclose(ref[1], passing)
    # overlaps, contacts, porosity, equilibrium
    assert packing.relative_overlaps(run).max() < 0.01
    c = run["contacts"]
    assert np.all(c[:, 0] < c[:, 1]) and np.allclose(np.linalg.norm(c[:, 5:8], axis=1), 1.0)
    i, j = c[:, 0].astype(int), c[:, 1].astype(int)
    gap = np.linalg.norm(x[j] - x[i], axis=1) - r[i] - r[j]
    assert np.all(gap < 1e-9), "every exported contact is a touching pair"
    assert np.all(np.einsum("ij,ij->i", c[:, 5:8], x[j] - x[i]) > 0), "normal from id1 to id2"
    z = packing.coordination_number(run)
    assert z > 0
    dmin = 2 * r.min()
    n, ci = packing.core_porosity(run, inset=2 * dmin)
    assert 0.38 <= n <= 0.53, n
    eq = meta["equilibrium"]
    assert eq["met"] is True
    # the skeleton bound belongs to an unscaled run's hand-over only (docs/contracts.md)
    assert "skeleton_kinetic_energy_ratio_max" in eq and eq["skeleton_kinetic_energy_ratio_max"] is None
    assert eq["unbalanced_force"] < eq["unbalanced_force_max"]
    assert eq["kinetic_energy_ratio"] < eq["kinetic_energy_ratio_max"]
    assert meta["domain"]["max"][2] <= meta["box"]["max"][2]
    # wall contacts: normal from the sphere centre towards the wall
    w = np.genfromtxt(os.path.join(folder, "wall_contacts.csv"), delimiter=",", skip_header=1,
                      dtype=None, encoding=None)
    assert len(w) > 0
    for row in w[:50]:
        k, name, cp, nrm = int(row[0]), row[1], np.array([row[2], row[3], row[4]]), \
            np.array([row[5], row[6], row[7]])
        assert name in {"xmin", "xmax", "ymin", "ymax", "floor"}
        assert np.dot(nrm, cp - x[k]) > 0
    floor = [row for row in w if row[1] == "floor"]
    assert floor and all(row[7] == pytest.approx(-1.0) for row in floor)
    # the floor carries the grains' real weight: not less (wall friction takes some, as in an
    # unscaled deposit: 0.96-1.03) and not a locked-in multiple of it (the density-scaled deposit
    # unloaded against friction walls left the floor at ~70 x the weight; docs/specimen.md)
    assert 0.85 <= packing.wall_loads(run)["floor"] <= 1.2
    # the VTU opens: one point per sphere with its radius
    root = ET.parse(os.path.join(folder, "specimen.vtu")).getroot()
    piece = root.find("UnstructuredGrid/Piece")
    assert int(piece.get("NumberOfPoints")) == len(s)
    radius = np.array(piece.find("PointData/DataArray").text.split(), float)
    assert np.allclose(radius, r, rtol=1e-7)
    # progress lines (at least every 10 s) name steps, time, unbalanced force, settled, time left
    log = smoke_specimen.log(sample)
    assert "profile smoke:" in log and "GSD truncated below" in log
    for line in [ln for ln in log.splitlines() if "] step " in ln]:
        assert "unbalanced force" in line and "settled" in line and "left (" in line


PROBE = r"""
import json, math, os, sys
sys.path.insert(0, sys.argv[1])
import yaml
from yade import O, utils, ymport
from scene.builder import add_grains, add_walls_box, build_engines, set_time_step, wall_material
from scene import params as P
from scene.spec import spec_from_params
params = P.resolve("specimen", "sample1", "smoke")
spec = spec_from_params(params)
wall = wall_material(spec, params, 0.002)
walls = add_walls_box((0, 0, 0), (0.1, 0.1, 0.1), wall, 0.01)
build_engines(spec, params)
radii = [0.002, 0.006, 0.0035, 0.009]
centres = [(0.02, 0.05, 0.0019999), (0.02 + 0.0079999, 0.05, 0.0019999 + 0.0),
           (0.06, 0.05, 0.0034999), (0.06 + 0.0124999, 0.05, 0.0034999)]
ids = add_grains(spec, params, centres, radii)
set_time_step(params)
O.run(1, True)
out = []
for i in O.interactions:
    if not i.isReal:
        continue
    b1, b2 = O.bodies[i.id1], O.bodies[i.id2]
    kind = "wall" if (i.id1 in walls or i.id2 in walls) else "sphere"
    out.append({"kind": kind, "kn": i.phys.kn, "ks": i.phys.ks, "ids": [i.id1, i.id2]})
O.reset()
n = len(ymport.text(sys.argv[2]))
print("PROBE " + json.dumps({"contacts": out, "ymport": n}))
sys.exit(0)
"""


def test_contact_stiffness_is_constant(smoke_specimen, tmp_path):
    """i.phys.kn/ks = params kn/ks for sphere-sphere contacts of different radii; walls 2 kn."""
    need_yade()
    folder = smoke_specimen("sample1")
    probe = tmp_path / "probe.py"
    probe.write_text(PROBE)
    res = subprocess.run(["yade", "-n", "-x", str(probe), YADE_SCRIPTS,
                          os.path.join(folder, "spheres.txt")], capture_output=True, text=True,
                         timeout=120)
    line = [ln for ln in res.stdout.splitlines() if ln.startswith("PROBE ")]
    assert line, res.stdout[-2000:] + res.stderr[-2000:]
    data = json.loads(line[0][6:])
    sph = [c for c in data["contacts"] if c["kind"] == "sphere"]
    wal = [c for c in data["contacts"] if c["kind"] == "wall"]
    assert len(sph) == 2 and len(wal) >= 3             # radius ratios 3 and 2.6, floor contacts
    for c in sph:
        assert c["kn"] == pytest.approx(1e7, rel=1e-9) and c["ks"] == pytest.approx(1e7, rel=1e-9)
    for c in wal:
        assert c["kn"] == pytest.approx(2e7, rel=2e-3) and c["ks"] == pytest.approx(2e7, rel=2e-3)
    # spheres.txt reads back with ymport.text: one body per line
    assert data["ymport"] == packing.read_run(folder)["meta"]["n_spheres"]


def test_hard_limit_fails_loudly_without_export(tmp_path):
    need_yade()
    out = tmp_path / "unsettled"
    res = launch("specimen", "--sample", "sample1", "--profile", "smoke", "--out", str(out),
                 *TINY, "--set", "equilibrium.max_steps=400", timeout=300)
    assert res.returncode == 3
    assert "NOT settled" in res.stderr and "nothing exported" in res.stderr
    # the failure explains itself: the grains holding the kinetic energy and their motion
    line = [x for x in res.stderr.splitlines() if "NOT settled" in x][0]
    assert "Most kinetic energy: grain " in line and " contacts " in line, line
    assert any(k in line for k in ("free flight", "translation", "twist about", "rolling")), line
    assert not out.exists()


def test_checkpoint_resume_after_kill(tmp_path):
    need_yade()
    out = tmp_path / "resumed"
    args = [SYSTEM_PYTHON, LAUNCH, "specimen", "--sample", "sample2", "--profile", "smoke",
            "--out", str(out), *TINY, "--set", "run.checkpoint_interval_s=1.0",
            "--set", "density_scaling=30", "--set", "run.progress_interval_s=1.0"]
    kill_after_first_checkpoint(args, out)
    res = subprocess.run(args, capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    assert "resuming from checkpoint" in res.stdout
    progress = [ln for ln in res.stdout.splitlines() if "] step " in ln]
    assert progress, "progress lines every run.progress_interval_s"
    for line in progress:
        assert "unbalanced force" in line and "settled" in line and " left (" in line
        assert "steps/s" in line and "t = " in line
    resumed_at = int(res.stdout.split("resuming from checkpoint")[1].split("at step ")[1].split(",")[0])
    run = packing.read_run(str(out))
    assert resumed_at > 0 and run["meta"]["steps"] > resumed_at
    assert run["meta"]["equilibrium"]["met"] is True
    # the stage records survive the kill with the checkpoint: the steps of both sessions add up
    assert sum(v["steps"] for v in run["meta"]["performance"]["stages"].values()) == run["meta"]["steps"]
    assert not (out / ".checkpoint").exists(), "checkpoint removed by the atomic export"
    # the same command again: a no-op that leaves the export untouched
    stamp = (out / "meta.yaml").stat().st_mtime_ns
    again = subprocess.run(args, capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert again.returncode == 0 and "already exported with these params" in again.stdout, again.stdout[-2000:]
    assert (out / "meta.yaml").stat().st_mtime_ns == stamp
    # changed params run again (here to a failing hard limit): named, and the old export survives
    other = subprocess.run(args + ["--set", "equilibrium.max_steps=400"], capture_output=True,
                           text=True, timeout=300, cwd=ROOT)
    assert other.returncode == 3, other.stdout[-2000:] + other.stderr[-2000:]
    assert "exported with other params (differs in: equilibrium.max_steps)" in other.stdout
    assert (out / "meta.yaml").stat().st_mtime_ns == stamp


def test_yade_batch_table_runs_and_overrides(tmp_path):
    need_yade()
    t = tmp_path / "specimens_tiny.table"
    # '*' (the default) in a dotted column: yade's readParamsFromTable needs a default for it
    t.write_text("description sample profile mu_r specimen.box_side specimen.target_height "
                 "specimen.truncate_below_mm equilibrium.max_steps\n"
                 "tiny_s1 'sample1' 'smoke' 0.3 0.05 0.05 6.3 *\n")
    env = dict(os.environ, SCORIA_RUNS=str(tmp_path / "runs"))
    res = subprocess.run([SYSTEM_PYTHON, LAUNCH, "batch", str(t), "--jobs", "1"], env=env,
                         capture_output=True, text=True, timeout=300, cwd=ROOT)
    folder = tmp_path / "runs" / "specimens_tiny" / "tiny_s1"
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    run = packing.read_run(str(folder))
    assert run["meta"]["effects"]["rolling_resistance"]["mu_r"] == 0.3
    assert run["meta"]["params"]["specimen"]["box_side"] == 0.05
    assert run["meta"]["equilibrium"]["met"] is True
    # the job's log is kept with the runs (not next to the script in yade_scripts/)
    assert "[specimen" in (tmp_path / "runs" / "specimens_tiny" / "specimen.py.tiny_s1.log").read_text()
