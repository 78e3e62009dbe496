"""The paper profiler (studies/profile_paper.py) accepts variants whose options name a functor
group with a digit (``ig2.updateRotations=0``) and refuses a malformed one in one line, exit 2,
before copying any checkpoint."""
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "studies"))

import profile_paper  # noqa: E402


@pytest.mark.parametrize("variant", ["j2", "j1+verlet=-0.1", "j2+ig2.updateRotations=0",
                                     "j1+collider.targetInterv=-1+verlet=-0.2"])
def test_well_formed_variant_reaches_the_checkpoint_check(tmp_path, capsys, variant):
    out = tmp_path / "study"
    assert profile_paper.main([str(tmp_path / "norun"), "--out", str(out), "--variants", variant]) == 2
    err = capsys.readouterr().err
    assert "no checkpoint" in err and "--variants" not in err
    assert not out.exists()


@pytest.mark.parametrize("variant", ["j0", "x2", "j2+2ig=1", "j2+ig2.updateRotations", "j2+a=b"])
def test_malformed_variant_is_refused_by_name(tmp_path, capsys, variant):
    out = tmp_path / "study"
    assert profile_paper.main([str(tmp_path / "norun"), "--out", str(out), "--variants", variant]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and variant in err[0] and err[0].startswith("error: --variants")
    assert not out.exists()
