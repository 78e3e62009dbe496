"""Every effect of the library on the shipped (paper's) model: a smoke specimen with it settles,
exports, records it in meta.yaml and is read back by ``scoria analyze``.

Parametrised over the effect files found in yade_scripts/effects/ (a new effect file is tested
without editing this file). Each effect runs at its default; an effect the shipped model already
has (rolling resistance) runs at the middle of its first numeric parameter's range instead, so
that the run differs from the paper's model. This is the test that would have caught the clumps
crash of issue 19 (a clump body counted as a wall at the unloading).

Assertions hold for any trajectory: exit 0 and a complete export are what the settling study
(studies/settling_study.py, docs/specimen.md: every effect at default and range ends,
both samples, 4 seeds each, all settled) shows for every seed; the porosity bound [0.25, 0.75] is
physical (any static packing of these spheres), far outside the measured 0.43-0.49 of smoke runs.
Cost: one smoke run per effect (~20-40 s each).
"""
import json
import os
import subprocess
import sys

import pytest
import yaml

from conftest import ROOT, launch, need_yade

sys.path.insert(0, os.path.join(ROOT, "yade_scripts"))
import effects  # noqa: E402

pytestmark = [pytest.mark.yade]

BASE = yaml.safe_load(open(os.path.join(ROOT, "params", "base.yaml")))["effects"] or {}


def _effect_args(name):
    """launch.py arguments switching ``name`` on at one strength (see the module docstring)."""
    mod = effects.available()[name]
    if name not in BASE:
        return ["--effect", name], None
    for pname, meta in mod.PARAMS.items():
        rng = meta.get("range")
        if rng and isinstance(meta["default"], float):
            mid = 0.5 * (rng[0] + rng[1])
            return ["--set", f"{name}.{pname}={mid!r}"], (pname, mid)
    pytest.skip(f"{name}: in the shipped model and no numeric parameter to vary")


@pytest.mark.parametrize("name", sorted(effects.available()))
def test_effect_runs_on_the_paper_model_and_is_analysed(name, tmp_path):
    need_yade()
    args, varied = _effect_args(name)
    out = tmp_path / f"{name}_smoke"
    res = launch("specimen", "--sample", "sample1", "--profile", "smoke", "--seed", "1", *args,
                 "--out", str(out), timeout=900)
    assert res.returncode == 0, res.stdout[-2500:] + res.stderr[-2500:]
    meta = yaml.safe_load((out / "meta.yaml").read_text())
    assert name in meta["effects"], meta["effects"]
    if varied:
        assert meta["effects"][name][varied[0]] == pytest.approx(varied[1])
    for other, values in BASE.items():               # built on the paper's model, not instead of it
        assert other in meta["effects"], meta["effects"]
    assert meta["equilibrium"]["met"] is True
    ana = tmp_path / "analysis"
    res = subprocess.run([sys.executable, "-m", "scoria", "analyze", str(out), "--cmc-edge-fit",
                          "--points", "20000", "--no-psd", "--no-sensitivity", "--no-figures",
                          "--quiet", "--out", str(ana)], capture_output=True, text=True, cwd=ROOT)
    assert res.returncode == 0, res.stderr[-2000:]
    data = json.loads((ana / "analysis.json").read_text())
    assert 0.25 < data["porosity"] < 0.75, data["porosity"]
    assert data["coordination_all"]["coordination_number"] > 0
