"""studies/contact_tolerance_study.py on a lattice whose neighbours sit 0.4 % of the radii sum
apart: no DEM contact, none inferred at T = 0, six per sphere from T = 0.005 on."""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tests", "helpers"))

from packings import simple_cubic, write_run  # noqa: E402

STUDY = os.path.join(ROOT, "studies", "contact_tolerance_study.py")


def _lattice(folder, gap=0.004, n=8, r=1e-3):
    c, rad = simple_cubic(n, radius=r)
    c = c * (1.0 + gap)                          # centre distance (1 + gap) 2 r
    side = 2 * r * (1 + gap) * n
    meta = {"name": "gapped", "sample": "lattice", "kind": "specimen",
            "domain": {"min": [0.0, 0.0, 0.0], "max": [side] * 3},
            "gsd_target": {"sieve_mm": [1.5, 2.0, 2.5], "passing_percent": [0.0, 50.0, 100.0]}}
    return write_run(folder, c, rad, meta=meta, contacts=[])


def test_inferred_contacts_follow_the_gap_and_match_the_dem_at_zero(tmp_path):
    run = _lattice(str(tmp_path / "gapped"))
    out = tmp_path / "out"
    res = subprocess.run([sys.executable, STUDY, run, "--out", str(out), "--tolerances", "0,0.005,0.01",
                          "--target", "3"], capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    s = json.load(open(out / "summary.json"))
    row = s["runs"]["gapped"]
    assert row["dem_contacts"]["coordination_number"] == 0.0
    assert row["inferred"]["0"]["coordination_number"] == 0.0
    assert row["inferred"]["0.005"]["coordination_number"] == 6.0      # the cmc keeps off the borders
    t = s["definitions"]["coordination_number"]["tolerance_at_target"][0]
    assert 0.0 < t < 0.005
    assert sorted(os.listdir(run)) == ["contacts.csv", "meta.yaml", "spheres.txt"]   # only read


def test_a_folder_without_dem_contacts_exits_2_before_any_work(tmp_path):
    run = _lattice(str(tmp_path / "gapped"))
    os.remove(os.path.join(run, "contacts.csv"))
    res = subprocess.run([sys.executable, STUDY, run, "--out", str(tmp_path / "out")],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 2 and res.stderr.count("\n") == 1 and "contacts.csv" in res.stderr
    assert not (tmp_path / "out").exists()
