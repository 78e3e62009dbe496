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


def test_trend_against_log_scaling_recovers_a_known_slope_and_its_error():
    """A line of slope -2 deg per decade of s plus seed noise of sd 3: the fitted slope lies within
    3 se of -2 in (nearly) every draw, and the stated se matches the spread of the fits."""
    import random
    rng = random.Random(4)
    fits = []
    for _ in range(200):
        groups = {s: [{"seed": k, "a": 40.0 - 2.0 * math.log10(s) + rng.gauss(0, 3)} for k in range(n)]
                  for s, n in ((1, 2), (30, 8), (100, 8), (3000, 8))}
        fits.append(study.trend(groups, "a", 3000))
    slopes = [f["slope_per_decade"] for f in fits]
    within = sum(abs(f["slope_per_decade"] + 2.0) <= 3 * f["slope_se"] for f in fits)
    assert within >= 195
    mean = sum(slopes) / len(slopes)
    spread = math.sqrt(sum((v - mean) ** 2 for v in slopes) / (len(slopes) - 1))
    stated = sum(f["slope_se"] for f in fits) / len(fits)
    assert abs(mean + 2.0) < 0.15 and 0.8 < spread / stated < 1.25
    assert abs(fits[0]["bias_at_device"] - fits[0]["slope_per_decade"] * math.log10(3000)) < 1e-12
    with pytest.raises(ValueError):
        study.trend({1: [{"seed": 1, "a": 1.0}], 30: [{"seed": 1, "a": 2.0}]}, "a", 30)
