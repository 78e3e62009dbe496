"""Contacts: inference, coordination, rattlers, Gamma(alpha), Gamma(alpha, beta), fabric."""
import math

import numpy as np
import pytest

from packings import fcc, random_polydisperse, simple_cubic
from scoria.contacts import (ContactSet, beta_independence, contact_counts, coordination,
                             fabric_anisotropy, gamma_alpha, gamma_alpha_beta, infer_contacts,
                             rattlers)


def _interior(c, r, lo, hi):
    return np.all((c > lo) & (c < hi), axis=1)


def test_lattice_coordination():
    c, r = simple_cubic(6, radius=1e-3)
    cs = infer_contacts(c, r, tolerance=0.01)
    inner = _interior(c, r, 1.5e-3, 10.5e-3)               # centres not on the faces
    res = coordination(len(r), cs, selected=inner)
    assert res["coordination_number"] == 6.0 and res["coordination_number_no_rattlers"] == 6.0
    assert res["distribution"]["fraction"][6] == 1.0
    assert coordination(len(r), cs)["coordination_number"] == pytest.approx(2 * len(cs) / len(r))
    c, r = fcc(4, radius=1e-3)
    cs = infer_contacts(c, r, tolerance=0.01)
    a = 2 * math.sqrt(2) * 1e-3
    inner = _interior(c, r, 0.6 * a, 3.4 * a)
    assert coordination(len(r), cs, selected=inner)["coordination_number"] == 12.0


def test_tolerance_controls_gaps():
    c, r = simple_cubic(3, radius=1e-3)
    c = c * 1.005                                           # gaps of 0.5 % of the sum of radii
    assert len(infer_contacts(c, r, tolerance=0.001)) == 0
    assert len(infer_contacts(c, r, tolerance=0.01)) == 54


def test_inference_polydisperse_matches_bruteforce():
    rng = np.random.default_rng(3)
    c = rng.uniform(0, 1, (400, 3))
    r = np.exp(rng.uniform(np.log(0.01), np.log(0.12), 400))
    cs = infer_contacts(c, r, tolerance=0.02)
    d = np.linalg.norm(c[:, None] - c[None], axis=-1)
    i, j = np.nonzero(np.triu(d <= 1.02 * (r[:, None] + r[None]), k=1))
    assert cs.id1.tolist() == i.tolist() and cs.id2.tolist() == j.tolist()
    assert np.allclose(cs.normal, (c[j] - c[i]) / d[i, j][:, None])


def test_rattlers_iterative_and_walls():
    # chain 0-1-2 plus triangle 3-4-5: the chain unravels (0, 2 have 1 contact, then 1 has 0)
    cs = ContactSet([0, 1, 3, 3, 4], [1, 2, 4, 5, 5], np.zeros((5, 3)), np.tile([1, 0, 0], (5, 1)))
    assert rattlers(6, cs).tolist() == [True, True, True, False, False, False]
    walls = ContactSet([0, 0], [-1, -1], np.zeros((2, 3)), np.tile([0, 0, -1], (2, 1)),
                       wall=["zmin", "xmin"])
    assert contact_counts(6, cs, walls).tolist() == [3, 2, 1, 2, 2, 2]
    res = coordination(6, cs, walls)
    assert res["coordination_number"] == pytest.approx(10 / 6)
    assert res["coordination_number_with_walls"] == pytest.approx(12 / 6)
    assert res["coordination_number_no_rattlers"] == 2.0 and res["n_rattlers"] == 3
    # walls count: 2 (one contact) goes, then 1 (left touching 0 only) goes; 0 keeps its two
    # wall contacts. Survivors 0, 3, 4, 5 have 2 contacts each.
    assert res["coordination_number_with_walls_no_rattlers"] == 2.0


def test_gamma_alpha_lattices():
    c, r = simple_cubic(4, radius=1e-3)
    g = gamma_alpha(infer_contacts(c, r).normal, n_bins=9)     # 20 deg bins, centre bin +-10
    w = np.diff(np.sin(np.radians(g["alpha_edges_deg"])))
    f = np.asarray(g["gamma"]) * w
    assert f[4] == pytest.approx(2 / 3) and f[0] == pytest.approx(1 / 6) and f[8] == pytest.approx(1 / 6)
    assert g["gamma"][4] == pytest.approx((2 / 3) / (2 * math.sin(math.radians(10))))
    c, r = fcc(3, radius=1e-3)
    g = gamma_alpha(infer_contacts(c, r).normal, n_bins=9)
    f = np.asarray(g["gamma"]) * w
    assert f[4] == pytest.approx(1 / 3) and f[2] == pytest.approx(1 / 3) and f[6] == pytest.approx(1 / 3)
    assert sum(f) == pytest.approx(1.0, abs=1e-12)


def _isotropic(m, seed):
    v = np.random.default_rng(seed).normal(size=(m, 3))
    return v / np.linalg.norm(v, axis=1)[:, None]


def test_gamma_isotropic_and_normalisation():
    n = _isotropic(20000, 1)
    g = gamma_alpha(n, n_bins=18)
    gam, sig = np.asarray(g["gamma"]), np.asarray(g["gamma_sigma"])
    # normalisation: integral Gamma cos d alpha with the exact bin integrals of cos
    edges = np.radians(g["alpha_edges_deg"])
    assert np.sum(gam * np.diff(np.sin(edges))) == pytest.approx(1.0, abs=1e-6)
    # isotropy: 1/2 within 4 standard errors in every bin, and chi2-consistent overall
    z = (gam - 0.5) / sig
    assert np.all(np.abs(z) < 4) and np.mean(z ** 2) < 2.5
    gab = np.asarray(gamma_alpha_beta(n, n_alpha=6, n_beta=8)["gamma"])
    assert np.all(np.abs(gab - 0.25) < 0.05)
    assert beta_independence(n)["p_value"] > 1e-3
    # a strongly vertical set is not 1/2
    vert = n.copy()
    vert[:, 2] *= 4
    gv = gamma_alpha(vert, n_bins=18)["gamma"]
    assert gv[0] > 1.0 and gv[9] < 0.5


def test_beta_dependence_detected():
    n = _isotropic(5000, 2)
    n[:, 0] *= 1.5                                              # prefer the x axis
    assert beta_independence(n)["p_value"] < 1e-6


def test_fabric_anisotropy():
    assert fabric_anisotropy(np.tile([0, 0, 1.0], (10, 1)), n_boot=0)["fabric_anisotropy"] == pytest.approx(1.0)
    c, r = fcc(3, radius=1e-3)
    assert fabric_anisotropy(infer_contacts(c, r).normal, n_boot=0)["fabric_anisotropy"] < 0.05
    iso = fabric_anisotropy(_isotropic(20000, 4), n_boot=100)
    assert iso["fabric_anisotropy"] < 0.03
    lo, hi = iso["fabric_anisotropy_ci95"]
    assert lo <= iso["fabric_anisotropy"] <= hi
    n = _isotropic(20000, 5)
    n[:, 2] *= 2
    res = fabric_anisotropy(n, n_boot=50)
    assert res["fabric_anisotropy"] > 0.2 and res["vertical_excess"] > 0.1


def test_random_packing_has_no_contacts():
    c, r = random_polydisperse(50, [0, 0, 0], [1, 1, 1], 0.02, 0.06, seed=1)
    assert len(infer_contacts(c, r, tolerance=0.0)) == 0


def test_gamma_alpha_beta_marginal_is_gamma_alpha():
    n = _isotropic(3000, 9)
    n[:, 2] *= 1.7
    ga = np.asarray(gamma_alpha(n, n_bins=6)["gamma"])
    gab = np.asarray(gamma_alpha_beta(n, n_alpha=6, n_beta=8)["gamma"])
    # (1/pi) integral Gamma(alpha, beta) d beta = Gamma(alpha)
    assert gab.sum(axis=1) * (2 * np.pi / 8) / np.pi == pytest.approx(ga, rel=1e-12)
