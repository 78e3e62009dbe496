"""The sieve tables of params/samples reproduce the paper's Dmin, Dmax, Cu, Cc; the sampler is by mass."""
import math
import os

import numpy as np
import pytest
import yaml

from conftest import ROOT
from scene import gsd
from scene import params as P

PAPER = {"sample1": (2.00, 19.05, 2.98, 1.05), "sample2": (0.85, 19.05, 5.21, 0.87)}
ASTM_MM = {19.05, 16.0, 12.5, 9.5, 8.0, 6.3, 4.75, 4.0, 3.35, 2.80, 2.36, 2.00, 1.70, 1.40, 1.18,
           1.00, 0.85}


def _table(sample):
    with open(os.path.join(ROOT, "params", "samples", f"{sample}.yaml")) as fh:
        return yaml.safe_load(fh)["gsd"]


@pytest.mark.parametrize("sample", sorted(PAPER))
def test_table_reproduces_paper_coefficients(sample):
    g = _table(sample)
    dmin, dmax, cu, cc = PAPER[sample]
    assert set(g["sieve_mm"]) <= ASTM_MM, "only standard ASTM E11 sieve sizes"
    assert g["assumption"].strip(), "the closing assumption must be stated"
    c = gsd.coefficients(g["sieve_mm"], g["passing_percent"])
    assert c["Dmin"] == pytest.approx(dmin, rel=0.02)
    assert c["Dmax"] == pytest.approx(dmax, rel=0.02)
    assert c["Cu"] == pytest.approx(cu, rel=0.02)
    assert c["Cc"] == pytest.approx(cc, rel=0.02)
    # independent check of the log-linear interpolation of D10/D30/D60 by hand
    d, p = np.log(g["sieve_mm"]), np.array(g["passing_percent"])
    for x, key in ((10, "D10"), (30, "D30"), (60, "D60")):
        k = int(np.searchsorted(p, x))          # first sieve with passing >= x
        t = (x - p[k - 1]) / (p[k] - p[k - 1])
        assert math.exp(d[k - 1] + t * (d[k] - d[k - 1])) == pytest.approx(c[key], rel=1e-9)


def test_interpolation_analytic():
    # passing linear in log D from 1 mm (0 %) to 100 mm (100 %): D_x = 10^(x/50) mm
    c = gsd.coefficients([1.0, 100.0], [0.0, 100.0])
    assert c["D10"] == pytest.approx(10 ** 0.2)
    assert c["Cu"] == pytest.approx(10 ** 1.0)
    assert c["Cc"] == pytest.approx(10 ** (2 * 0.6 - 0.2 - 1.2))     # D30^2 / (D10 D60)


def test_truncation_renormalises():
    s, p = gsd.truncate_below([1.0, 100.0], [0.0, 100.0], 10.0)   # drops the lower half (by mass)
    assert s[0] == 10.0 and p[0] == pytest.approx(0.0)
    assert gsd.passing_at(s, p, 31.6227766) == pytest.approx(50.0, abs=1e-6)


@pytest.mark.parametrize("sample", sorted(PAPER))
def test_sampler_follows_mass_curve_and_seed(sample):
    g = _table(sample)
    sieve, passing = gsd.truncate_below(g["sieve_mm"], g["passing_percent"], 4.75)
    d = gsd.sample_diameters(sieve, passing, 4e-4, seed=3)
    assert d.min() >= sieve[0] * 1e-3 * (1 - 1e-12) and d.max() <= sieve[-1] * 1e-3 * (1 + 1e-12)
    assert np.sum(math.pi / 6 * d ** 3) == pytest.approx(4e-4, rel=0.01)
    sim = gsd.mass_passing(d, sieve)
    assert np.max(np.abs(sim - passing)) < 1.5          # % passing BY MASS, each sieve
    # by number the curve is very different (many more small spheres): the sampler is by mass
    by_number = np.array([np.mean(d * 1e3 <= s) * 100 for s in sieve])
    assert np.max(by_number - passing) > 10
    assert np.array_equal(d, gsd.sample_diameters(sieve, passing, 4e-4, seed=3))
    assert not np.array_equal(d, gsd.sample_diameters(sieve, passing, 4e-4, seed=4))


def test_paper_profile_counts_match_paper():
    """The paper profile's truncation gives about the paper's 70,000 and 90,000 spheres."""
    for sample, n_paper in (("sample1", 70000), ("sample2", 90000)):
        p = P.resolve("specimen", sample, "paper")
        sieve, passing = P.target_gsd(p)
        sp = p["specimen"]
        solid = sp["box_side"] ** 2 * sp["target_height"] * (1 - sp["expected_porosity"])
        n = gsd.spheres_per_solid_volume(sieve, passing) * solid
        assert n == pytest.approx(n_paper, rel=0.1)


def test_curve_checks():
    with pytest.raises(ValueError, match="not monotone"):
        gsd.check_curve([1, 2, 3], [0, 60, 50])
    with pytest.raises(ValueError, match="no Dmin"):
        gsd.check_curve([1, 2, 3], [5, 60, 100])
    with pytest.raises(ValueError, match="no Dmax"):
        gsd.check_curve([1, 2, 3], [0, 60, 90])


@pytest.mark.parametrize("sample,cut", [("sample1", None), ("sample2", 2.36), ("sample2", 4.2)])
def test_intercepts_per_area_matches_sampled_spheres(sample, cut):
    # N_A = N_V E[D] in closed form against the same quantity of spheres drawn by the sampler
    g = _table(sample)
    sizes, passing = gsd.truncate_below(g["sieve_mm"], g["passing_percent"], cut)   # None: whole curve
    d = np.asarray(gsd.sample_diameters(sizes, passing, 2e-3, seed=3))
    sampled = 0.6 * d.mean() / np.mean(math.pi / 6 * d ** 3)
    assert gsd.intercepts_per_area(sizes, passing, 0.4) == pytest.approx(sampled, rel=0.02)


def test_intercepts_per_area_falls_with_the_cut_and_rejects_bad_porosity():
    g = _table("sample2")
    values = [gsd.intercepts_per_area(*gsd.truncate_below(g["sieve_mm"], g["passing_percent"], c), 0.39)
              for c in (1.18, 2.36, 4.2)]
    assert values[0] > values[1] > values[2]
    with pytest.raises(ValueError, match="porosity"):
        gsd.intercepts_per_area(g["sieve_mm"], g["passing_percent"], 1.0)
