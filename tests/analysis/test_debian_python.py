"""The analysis must also run under Debian's /usr/bin/python3 (numpy 1.24, scipy 1.10,
matplotlib 3.6): YADE users call it from YADE's own Python."""
import json
import os
import subprocess

import pytest

PY = "/usr/bin/python3"
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

SCRIPT = r"""
import json, math, sys, tempfile, os
sys.path.insert(0, os.path.join(%(root)r, "tests", "helpers"))
import numpy as np
from packings import simple_cubic, fcc, write_run
from scoria.domain import Box
from scoria.porosity import porosity_exact, porosity_mc
from scoria.contacts import infer_contacts, gamma_alpha, coordination
from scoria import cli
c, r = simple_cubic(6, radius=1e-3)
box = Box([2e-3] * 3, [10e-3] * 3)
mc = porosity_mc(c, r, box, 50000, seed=1, progress=False)
c2, r2 = fcc(3, radius=1e-3)
cs = infer_contacts(c2, r2)
g = gamma_alpha(cs.normal, n_bins=9)
run = write_run(os.path.join(tempfile.mkdtemp(), "sc"), *simple_cubic(10, radius=1e-3),
                meta={"domain": {"min": [0, 0, 0], "max": [0.02, 0.02, 0.02]}})
code = cli.main(["analyze", run, "--cmc-edge", "3", "--points", "5000", "--sensitivity-points",
                 "1000", "--no-psd", "--quiet", "--out", os.path.join(run, "a")])
res = json.load(open(os.path.join(run, "a", "analysis.json")))
print(json.dumps({"numpy": np.__version__, "exact": porosity_exact(c, r, box), "mc": mc,
                  "gamma": g["gamma"], "edges": g["alpha_edges_deg"], "code": code,
                  "nc": res["coordination_number"], "figures": res["figures"]}))
"""


def _has_numpy():
    if not os.path.exists(PY):
        return False
    return subprocess.run([PY, "-c", "import numpy, scipy, matplotlib, yaml"],
                          capture_output=True).returncode == 0


@pytest.mark.skipif(not _has_numpy(), reason="/usr/bin/python3 lacks numpy/scipy/matplotlib/yaml")
def test_runs_under_debian_python(tmp_path):
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "analysis"), MPLBACKEND="Agg")
    out = subprocess.run([PY, "-c", SCRIPT % {"root": ROOT}], capture_output=True, text=True,
                         env=env, timeout=300, cwd=str(tmp_path))
    assert out.returncode == 0, out.stderr[-3000:]
    res = json.loads(out.stdout.strip().splitlines()[-1])
    import math
    assert res["exact"] == pytest.approx(1 - math.pi / 6, rel=1e-11)
    lo, hi = res["mc"]["porosity_ci95"]
    assert hi - lo < 0.02 and abs(res["mc"]["porosity"] - (1 - math.pi / 6)) < 4 * res["mc"]["porosity_sigma"]
    # FCC: a third of the orientations at 0 and at +-45 deg (bins of 20 deg)
    w = [math.sin(math.radians(b)) - math.sin(math.radians(a)) for a, b in zip(res["edges"][:-1], res["edges"][1:])]
    f = [g * wi for g, wi in zip(res["gamma"], w)]
    assert f[4] == pytest.approx(1 / 3) and f[2] == pytest.approx(1 / 3) and sum(f) == pytest.approx(1.0)
    assert res["code"] == 0 and res["nc"] == 6.0 and len(res["figures"]) == 4
