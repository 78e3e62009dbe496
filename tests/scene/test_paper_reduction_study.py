"""studies/paper_reduction_study.py: the 4.2 mm cut gives the paper's sphere counts, and the paper's
expected grains per area exceed what any packing of its 70,000 / 90,000 spheres can give."""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
STUDY = os.path.join(ROOT, "studies", "paper_reduction_study.py")


def test_counts_and_bound(tmp_path):
    out = tmp_path / "reduction"
    r = subprocess.run([sys.executable, STUDY, "--cuts", "0,4.2", "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())["samples"]
    for name, paper_count in (("sample1", 70000), ("sample2", 90000)):
        full, cut = s[name]["curves"]
        assert abs(cut["spheres_in_cube"] / paper_count - 1) < 0.1      # 73,857 / 92,451
        assert full["spheres_in_cube"] > 4 * paper_count
        assert s[name]["paper"]["intercepts_per_area"] > s[name]["bound_intercepts_per_area"]
        assert cut["intercepts_per_area"] < s[name]["bound_intercepts_per_area"]
    assert sorted(os.listdir(out)) == ["summary.json"]


def test_bad_input_exits_2(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    for args in (["--cuts", "1,a"], ["--cuts", "25"], ["--out", str(f)]):
        r = subprocess.run([sys.executable, STUDY, *args], capture_output=True, text=True)
        assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, args
    assert f.read_text() == "x"
