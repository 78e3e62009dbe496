"""Shared fixtures: real smoke specimens built once per test session (YADE), the inputs of
``scoria report`` (``report_inputs``, tests/helpers/report_fixtures.py), and paths.

``smoke_specimen(sample)`` -> run folder of a smoke specimen of ``sample`` (seed 1, default
params), built on first use with ``launch.py specimen`` and reused by every test of the session.
Tests using it must be marked ``@pytest.mark.yade``; it skips cleanly when yade is not on PATH.
"""
import os
import shutil
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
YADE_SCRIPTS = os.path.join(ROOT, "yade_scripts")
LAUNCH = os.path.join(YADE_SCRIPTS, "launch.py")
SYSTEM_PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable

if YADE_SCRIPTS not in sys.path:
    sys.path.insert(0, YADE_SCRIPTS)
# shared fixtures and synthetic packings of every group (tests/analysis, tests/scene, tests/yade)
HELPERS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "helpers")
if HELPERS not in sys.path:
    sys.path.insert(0, HELPERS)


#: a probe's first lines (run_yade_probe, header ``ROOT = ...``): yade_scripts importable and
#: ``lib`` = specimen.py's functions without its main(), so a probe builds scenes as the script does
SPECIMEN_LIB = r'''
import json, sys
sys.path.insert(0, ROOT + "/yade_scripts")
from yade import O
from yade.wrapper import Sphere
from scene import params as P
from scene.spec import spec_from_params
src = open(ROOT + "/yade_scripts/specimen.py").read()
assert "\nmain()\nsys.exit(0)\n" in src
lib = {"__name__": "specimen_lib"}
exec(compile(src.replace("\nmain()\nsys.exit(0)\n", "\n"), "specimen.py", "exec"), lib)
'''


def launch(*args, timeout=600):
    """Run ``launch.py ARGS`` under YADE's Python; CompletedProcess with text output."""
    return subprocess.run([SYSTEM_PYTHON, LAUNCH, *args], capture_output=True, text=True,
                          timeout=timeout, cwd=ROOT)


def run_yade_probe(folder, header, probe, timeout=300):
    """Run a probe script (``header`` + ``probe`` source) with ``yade -n -x`` in ``folder``; the probe
    prints one line ``PROBE_JSON {...}``, returned parsed. Skips when yade is not on PATH."""
    import json
    need_yade()
    script = os.path.join(str(folder), "probe.py")
    with open(script, "w") as fh:
        fh.write(header + probe)
    res = subprocess.run(["yade", "-n", "-x", script], capture_output=True, text=True,
                         cwd=str(folder), timeout=timeout)
    line = [x for x in res.stdout.splitlines() if x.startswith("PROBE_JSON ")]
    assert res.returncode == 0 and line, res.stdout[-2000:] + res.stderr[-2000:]
    return json.loads(line[0][len("PROBE_JSON "):])


def kill_after_first_checkpoint(args, out, wait=0.5, also=None):
    """Start ``args`` (a checkpointed run into ``out``), SIGKILL its process group ``wait`` s after
    its first checkpoint appears (and the path ``also``, if given: e.g. the old checkpoint moved
    aside first); asserts that it did appear and that nothing was exported yet."""
    import signal
    import time
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True, cwd=ROOT)
    scene_file = os.path.join(str(out), ".checkpoint", "scene.yade.gz")
    t0 = time.time()
    try:
        while (not os.path.exists(scene_file) or (also and not os.path.exists(also))) \
                and time.time() - t0 < 120 and proc.poll() is None:
            time.sleep(0.2)
        assert os.path.exists(scene_file), "no checkpoint written"
        time.sleep(wait)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    assert not os.path.exists(os.path.join(str(out), "meta.yaml")), "killed before the export"


def overlaps_without_contact(out, depth=1e-9):
    """Pairs of an exported specimen ``out`` that overlap deeper than ``depth`` (m) without a row in
    contacts.csv: a contact the collider missed. A contact made by the very last step has no
    interaction yet (measured 5.8e-12 m on smoke seed 4); equilibrium contacts overlap by
    1e-8-6e-8 m, a grain that passed through another by ~mm."""
    import numpy as np
    from scipy.spatial import cKDTree
    s = np.loadtxt(os.path.join(str(out), "spheres.txt"))
    c, r = s[:, :3], s[:, 3]
    pairs = cKDTree(c).query_pairs(2 * r.max(), output_type="ndarray")
    gap = np.linalg.norm(c[pairs[:, 0]] - c[pairs[:, 1]], axis=1) - r[pairs[:, 0]] - r[pairs[:, 1]]
    overlapping = {tuple(p) for p in pairs[gap < -depth]}
    rows = np.loadtxt(os.path.join(str(out), "contacts.csv"), delimiter=",", skiprows=1, usecols=(0, 1),
                      ndmin=2).astype(int)
    return overlapping - {tuple(sorted(x)) for x in rows}


def read_meta(folder):
    """A run folder's meta.yaml as a dict."""
    import yaml
    with open(os.path.join(folder, "meta.yaml")) as fh:
        return yaml.safe_load(fh)


def need_yade():
    if shutil.which("yade") is None:
        pytest.skip("yade is not on PATH (./run_all.sh setup installs it)")


def shared_session_dir(tmp_path_factory, name):
    """A folder of this test session that every pytest-xdist worker sees (the parent of the
    workers' own base temps; ``./run_all.sh test`` runs two workers), created on first use."""
    base = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        base = base.parent
    folder = base / name
    folder.mkdir(exist_ok=True)
    return folder


@pytest.fixture(scope="session")
def smoke_specimen(tmp_path_factory):
    """Factory: smoke_specimen("sample1") -> path of its exported run folder (built once per test
    session: the first worker to ask builds it under a file lock, the others wait and reuse it)."""
    import fcntl
    shared = shared_session_dir(tmp_path_factory, "smoke_specimens")
    cache = {}

    def get(sample):
        need_yade()
        if sample not in cache:
            out, log, done = (shared / f"{sample}_smoke", shared / f"{sample}_smoke.log",
                              shared / f"{sample}_smoke.done")
            with open(shared / f"{sample}.lock", "w") as lock:
                fcntl.flock(lock, fcntl.LOCK_EX)      # released when the file closes
                if not done.exists():
                    if out.exists():                  # a worker's failed attempt of this session
                        shutil.rmtree(out)
                    res = launch("specimen", "--sample", sample, "--profile", "smoke", "--out", str(out))
                    log.write_text(res.stdout + res.stderr)
                    if res.returncode != 0:
                        raise AssertionError(f"smoke specimen {sample} failed ({res.returncode}):\n"
                                             f"{res.stdout[-3000:]}\n{res.stderr[-3000:]}")
                    done.touch()
            cache[sample] = (str(out), log.read_text())
        return cache[sample][0]

    get.log = lambda sample: cache[sample][1]
    return get


@pytest.fixture(scope="session")
def report_inputs(tmp_path_factory):
    """The analysed fixture runs, calibration and comparison of tests/helpers/report_fixtures.py
    (built once per session, ~15 s): a dict of their paths."""
    from report_fixtures import report_inputs as build
    return build(tmp_path_factory.mktemp("report_inputs"))
