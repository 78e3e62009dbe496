"""studies/group_difference_study.py: group means, sd-unit differences and Welch t from analysed runs."""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
STUDY = os.path.join(ROOT, "studies", "group_difference_study.py")


def _run(folder, n, nc):
    os.makedirs(folder / "analysis")
    a = {"porosity": n, "coordination_number": nc, "coordination_number_no_rattlers": nc + 0.1,
         "coordination_all": {"coordination_number": nc - 0.5}, "rattler_fraction_all": 0.3,
         "n_spheres_in_cmc": 40}
    (folder / "analysis" / "analysis.json").write_text(json.dumps(a))
    return str(folder)


def test_difference_in_sd_units_and_bad_input(tmp_path):
    a = [_run(tmp_path / f"a{i}", 0.40 + 0.01 * i, 3.0) for i in range(3)]
    b = [_run(tmp_path / f"b{i}", 0.42 + 0.01 * i, 3.0) for i in range(3)]
    out = tmp_path / "out.json"
    r = subprocess.run([sys.executable, STUDY, "--group", "A", *a, "--group", "B", *b, "--json", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    pair = json.loads(out.read_text())["pairs"]["B - A"]
    assert abs(pair["n"]["difference"] - 0.02) < 1e-12 and abs(pair["n"]["over_pooled_sd"] - 2.0) < 1e-9
    assert abs(pair["n"]["welch_t"] - 2.449) < 1e-3
    assert "mean pore / Dmax" in r.stdout and "| A | 3 |" in r.stdout
    for args in (["--group", "A", a[0], "--group", "B", *b],            # one run: no sd
                 ["--group", "A", *a, "--group", "B", *b, str(tmp_path)],  # no analysis.json
                 ["--group", "A", *a, "--group", "B", *b, "--pairs", "A:C"]):
        r = subprocess.run([sys.executable, STUDY, *args], capture_output=True, text=True)
        assert r.returncode == 2 and r.stdout == "" and r.stderr.startswith("error:"), args
        assert len(r.stderr.strip().splitlines()) == 1, args
    r = subprocess.run([sys.executable, STUDY, "--group"], capture_output=True, text=True)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
