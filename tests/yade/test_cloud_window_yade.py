"""The deposit device of scene/cloud_window.py: the falling cloud's grains stay out of the collider.

Its claim is that it changes no trajectory: until a cloud grain nears the pile it falls in rigid
translation with the others, so the pairs it removes never touch. A probe builds the same smoke
cloud twice (specimen.py's own ``build``) and runs it 2,500 steps with and without the device:
the positions must agree far better than a 1e-13 m nudge of one grain would leave them (measured
here: 0 m after 1,000 steps and 2.6e-10 m after 3,000 with the device; 2.0e-7 m after 3,000
for the nudge; 1e-3 m after 2,000 steps for a first version whose collider did not re-sort when
grains were woken, so grains woken together never got their pair). Also: the device did remove
pairs, ended once every grain was woken, and a whole smoke specimen built with it has no two
grains overlapping without a contact.
"""
import os

import numpy as np
import pytest

from conftest import ROOT, SPECIMEN_LIB, launch, need_yade, overlaps_without_contact, run_yade_probe

PROBE = SPECIMEN_LIB + r'''
import numpy as np
from scene import cloud_window
params = P.resolve("specimen", "sample1", "smoke", sets=["seed=3"])
out = {}
for every, interv in ((0, 100), (50, 100), (0, -1), (0, -2)):
    params["numerics"]["cloud_window_every"] = every
    params["numerics"]["collider_target_interv"] = max(interv, -1)
    params["numerics"]["collider_verlet_dist"] = -0.2 if interv == -2 else -0.5
    state = lib["build"](params, spec_from_params(params))
    out[f"interv_{every}_{interv}"] = [e.targetInterv for e in O.engines if type(e).__name__ == "InsertionSortCollider"]
    cloud_window.install(params, state)
    O.run(50, True)
    if interv == 100:
        out[f"pairs_at_50_{every}"] = len(O.interactions)
        out[f"cloud_at_50_{every}"] = state.get("cloud_window", {}).get("cloud")
    O.run(2450, True)
    out[f"pos_{every}_{interv}"] = [[b.state.pos[i] for i in range(3)] for b in O.bodies if isinstance(b.shape, Sphere)]
    out[f"done_{every}"] = state.get("cloud_window", {}).get("done")
    out[f"unbounded_{every}"] = sum(1 for b in O.bodies if not b.bounded)
print("PROBE_JSON " + json.dumps(out))
'''


@pytest.fixture(scope="module")
def probe(tmp_path_factory):
    """The probe's results: the same smoke cloud without a device, with the cloud window, with
    the collider's uniform sweep (one yade process)."""
    return run_yade_probe(tmp_path_factory.mktemp("devices"), f"ROOT = {ROOT!r}\n", PROBE, timeout=600)


def test_the_cloud_window_leaves_the_trajectory_as_it_was(probe):
    res = probe
    assert res["cloud_at_50_50"] > 0 and res["pairs_at_50_50"] < 0.8 * res["pairs_at_50_0"], \
        "the device masked the cloud and removed its pairs"
    assert res["done_50"] is True and res["unbounded_50"] == 0, "every grain woken, the device ended"
    dx = np.abs(np.array(res["pos_0_100"]) - np.array(res["pos_50_100"])).max()
    assert dx < 1e-6, f"positions differ by {dx:.3g} m after 2,500 steps"


def test_the_collider_sweep_setting_is_applied_and_leaves_the_trajectory_as_it_was(probe):
    """numerics.collider_target_interv -1 (every grain sweeps the full verletDist) and a shorter
    collider_verlet_dist change how often the collider runs, never which contacts exist (measured
    on quick after 8,000 steps: 2.9e-11 m and 1.2e-5 m, where a 1e-13 m nudge of every grain gives
    5.5e-4 m and of the lowest one 1.4e-6 m)."""
    res = probe
    assert res["interv_0_100"] == [100] and res["interv_0_-1"] == [-1]
    for variant in ("pos_0_-1", "pos_0_-2"):         # the uniform sweep; and with verletDist 0.2 Rmin
        dx = np.abs(np.array(res["pos_0_100"]) - np.array(res[variant])).max()
        assert dx < 1e-6, f"{variant}: positions differ by {dx:.3g} m after 2,500 steps"


def test_a_smoke_specimen_built_with_the_window_has_no_overlap_without_a_contact(tmp_path):
    need_yade()
    out = tmp_path / "windowed"
    res = launch("specimen", "--sample", "sample1", "--profile", "smoke", "--out", str(out), "--seed", "4",
                 "--set", "numerics.cloud_window_every=50")
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    missed = overlaps_without_contact(out)
    assert not missed, f"overlaps without a contact: {sorted(missed)[:5]}"
    meta = (out / "meta.yaml").read_text()
    assert "cloud_window:" in meta and "done: true" in meta
    assert os.path.isfile(out / "spheres.txt")
