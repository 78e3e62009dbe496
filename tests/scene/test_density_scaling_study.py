"""The harmlessness test of the density-scaling study (studies/density_scaling_study.py):
'within scatter' = |mean difference| <= 2 standard errors of the difference, each group with its
own number of seeds, and a single-seed group borrowing the other group's seed scatter."""
import math
import os
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "studies"))
sys.path.insert(0, os.path.join(ROOT, "yade_scripts"))

import density_scaling_study as study  # noqa: E402

QUANTITIES = ("domain_porosity", "core_porosity", "coordination_number", "max_rel_overlap",
              "wall_time_s", "particle_steps_per_s")


def _rows(values):
    return [{q: float(v) for q in QUANTITIES} for v in values]


def test_same_distribution_is_within_and_a_shift_of_five_se_is_not():
    rng = np.random.default_rng(3)
    ref = rng.normal(2.5, 0.05, 5)
    same = rng.normal(2.5, 0.05, 5)
    res = study.compare(_rows(same), _rows(ref))["coordination_number"]
    se2 = 2 * math.sqrt(np.var(same, ddof=1) / 5 + np.var(ref, ddof=1) / 5)
    assert res["two_se_of_difference"] == pytest.approx(se2)
    assert res["within_scatter"] is bool(abs(same.mean() - ref.mean()) <= se2)
    shifted = ref + 5 * se2
    assert study.compare(_rows(shifted), _rows(ref))["coordination_number"]["within_scatter"] is False


def test_single_seed_reference_borrows_the_device_scatter():
    dev = [2.80, 2.84, 2.76]
    res = study.compare(_rows(dev), _rows([2.79]))["coordination_number"]
    sd = float(np.std(dev, ddof=1))
    assert res["sd_borrowed"] == "reference" and res["reference_n"] == 1 and res["device_n"] == 3
    assert res["two_se_of_difference"] == pytest.approx(2 * math.sqrt(sd ** 2 / 3 + sd ** 2 / 1))
    assert res["within_scatter"] is True
    far = study.compare(_rows(dev), _rows([2.80 + 10 * sd]))["coordination_number"]
    assert far["within_scatter"] is False
