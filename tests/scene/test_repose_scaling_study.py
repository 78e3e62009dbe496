"""The repose density-scaling study (studies/repose_scaling_study.py) applies the specimens' rule
to heap quantities and pairs heaps by seed (same seed = same initial cloud)."""
import math
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "studies"))
sys.path.insert(0, os.path.join(ROOT, "yade_scripts"))

import repose_scaling_study as study  # noqa: E402


def _rows(angles, seeds):
    return [{"seed": s, "angle_cone_fit_deg": a, "heap_height_m": 0.06} for a, s in zip(angles, seeds)]


def test_paired_difference_uses_only_seeds_in_both_groups():
    dev = _rows([36.0, 34.0, 38.0], [1, 2, 3])
    ref = _rows([35.0, 33.0], [1, 2])
    p = study.paired(dev, ref, "angle_cone_fit_deg")
    assert p["n"] == 2 and p["mean"] == pytest.approx(1.0)
    assert p["two_se"] == pytest.approx(0.0)
    one = study.paired(dev, _rows([35.0], [3]), "angle_cone_fit_deg")
    assert one["n"] == 1 and one["mean"] == pytest.approx(3.0) and math.isnan(one["two_se"])


def test_heap_quantities_go_through_the_specimens_rule():
    dev = _rows([36.0, 34.0, 38.0], [1, 2, 3])
    ref = _rows([35.0, 33.0, 37.0], [1, 2, 3])
    cmp_ = study.compare(dev, ref, study.QUANTITIES)
    assert set(cmp_) == {"angle_cone_fit_deg", "heap_height_m"}      # only what every row has
    c = cmp_["angle_cone_fit_deg"]
    assert c["difference"] == pytest.approx(1.0)
    assert c["two_se_of_difference"] == pytest.approx(2 * math.sqrt(4 / 3 + 4 / 3))
    assert c["within_scatter"] is True
    far = study.compare(_rows([50.0, 48.0, 52.0], [1, 2, 3]), ref, study.QUANTITIES)
    assert far["angle_cone_fit_deg"]["within_scatter"] is False
