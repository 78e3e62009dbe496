"""scoria.depth: slab volumes, porosity and coordination profiles, the lower half, the floor load.

Analytic cases: a simple cubic lattice (every Dmax slab from the floor holds one whole layer,
porosity 1 - pi/6; coordination counted by hand), numerical quadrature of random zones, and
floor reactions written to carry a known share of a known weight.
"""
import json
import math

import numpy as np
import pytest

from packings import simple_cubic, write_run
from scoria import cli, depth
from scoria.domain import Box
from scoria.io import Packing, load_packing
from scoria.runs import load_observables

R = 1e-3
N = 4


def lattice(meta=None, wall_contacts=None):
    c, r = simple_cubic(N, radius=R)
    return Packing(c, r, domain=Box([0, 0, 0], [2 * N * R] * 3), meta=meta or {}, wall_contacts=wall_contacts)


def test_sphere_slab_volume_matches_quadrature():
    rng = np.random.default_rng(3)
    z, r = rng.uniform(-1, 1, 50), rng.uniform(0.1, 1.0, 50)
    a, b = -0.3, 0.4
    t = np.linspace(a, b, 200001)
    area = np.pi * np.clip(r[:, None] ** 2 - (t[None, :] - z[:, None]) ** 2, 0, None)
    quad = (getattr(np, "trapezoid", None) or np.trapz)(area, t, axis=1)
    assert depth.sphere_slab_volume(z, r, a, b) == pytest.approx(quad, abs=1e-8)
    # a slab holding the whole sphere gives its volume, one missing it gives 0
    assert depth.sphere_slab_volume([0.0], [1.0], -5, 5)[0] == pytest.approx(4 / 3 * math.pi)
    assert depth.sphere_slab_volume([0.0], [1.0], 2, 3)[0] == 0.0


def test_lattice_profiles_are_exact():
    p = lattice()
    prof = depth.porosity_profile(p)
    assert prof["z_over_dmax"] == pytest.approx([0.5, 1.5, 2.5, 3.5])
    assert prof["porosity"] == pytest.approx([1 - math.pi / 6] * N, rel=1e-12)
    assert depth.lower_half_porosity(p) == pytest.approx(1 - math.pi / 6, rel=1e-12)
    # in-plane neighbours average 2 x 2 (N - 1) / N = 3; vertical ones 1 at the bottom and top
    # layers, 2 inside
    co = depth.coordination_profile(p)
    assert co["coordination_number"] == pytest.approx([4.0, 5.0, 5.0, 4.0])
    assert co["n_spheres"] == [N * N] * N


def test_slab_porosity_sees_a_missing_layer():
    c, r = simple_cubic(N, radius=R)
    keep = c[:, 2] > 2 * R                        # the bottom layer removed: that slab is empty
    p = Packing(c[keep], r[keep], domain=Box([0, 0, 0], [2 * N * R] * 3))
    prof = depth.porosity_profile(p)
    assert prof["porosity"][0] == pytest.approx(1.0) and prof["porosity"][1] == pytest.approx(1 - math.pi / 6)
    assert depth.lower_half_porosity(p) == pytest.approx(1 - math.pi / 12)
    assert depth.coordination_profile(p)["z_over_dmax"] == pytest.approx([1.5, 2.5, 3.5])


def _floor(fraction, rho, g=9.81, n=N):
    """Floor rows under the bottom spheres carrying ``fraction`` of the weight at density rho."""
    c, r = simple_cubic(n, radius=R)
    column = n * rho * 4 / 3 * math.pi * R ** 3 * g
    rows = [(i, "floor", x, y, 0.0, 0.0, 0.0, -1.0, fraction * column, 0.0)
            for i, (x, y, z) in enumerate(c) if z < 2 * R]
    return rows


@pytest.mark.parametrize("fraction", [1.0, 0.62])
def test_floor_load_fraction_of_a_known_weight(tmp_path, fraction):
    meta = {"kind": "specimen", "sample": "lattice", "gravity": [0, 0, -9.81],
            "params": {"material": {"density": 1780.0}, "numerics": {"density_scaling": 1.0}},
            "domain": {"min": [0, 0, 0], "max": [2 * N * R] * 3}}
    c, r = simple_cubic(N, radius=R)
    run = write_run(tmp_path / "run", c, r, meta=meta, contacts=[], wall_contacts=_floor(fraction, 1780.0))
    assert depth.floor_load_fraction(load_packing(str(run))) == pytest.approx(fraction, rel=1e-12)


def test_floor_load_uses_the_density_at_the_export():
    rows = _floor(1.0, 1780.0)
    from scoria.contacts import ContactSet
    wc = ContactSet([r[0] for r in rows], [-1] * len(rows), [r[2:5] for r in rows], [r[5:8] for r in rows],
                    [r[8] for r in rows], [0.0] * len(rows), wall=["floor"] * len(rows))
    base = {"gravity": [0, 0, -9.81], "params": {"material": {"density": 1780.0},
                                                 "numerics": {"density_scaling": 10.0}}}
    unloaded = dict(base, time_saving={"unloaded_to_real_density": True})
    assert depth.floor_load_fraction(lattice(unloaded, wc)) == pytest.approx(1.0)
    # stopped while still scaled: the grains weighed 10 x, so the same forces are 1/10 of it
    assert depth.floor_load_fraction(lattice(base, wc)) == pytest.approx(0.1)
    assert depth.floor_load_fraction(lattice({}, wc)) is None                  # no density / gravity
    assert depth.floor_load_fraction(lattice(unloaded, None)) is None         # no wall contacts


def test_analyze_writes_them_and_the_loop_reads_them(tmp_path):
    n = 8                                          # 16 mm: a 4 mm cmc fits inside the 4 mm margins
    meta = {"name": "sc", "sample": "lattice", "kind": "specimen", "gravity": [0, 0, -9.81],
            "params": {"material": {"density": 1780.0}},
            "domain": {"min": [0, 0, 0], "max": [2 * n * R] * 3},
            "gsd_target": {"sieve_mm": [1.5, 2.0, 2.5], "passing_percent": [0.0, 50.0, 100.0]}}
    c, r = simple_cubic(n, radius=R)
    run = write_run(tmp_path / "sc", c, r, meta=meta, wall_contacts=_floor(0.8, 1780.0, n=n))
    assert cli.main(["analyze", str(run), "--cmc-edge", "2", "--points", "20000", "--no-psd", "--quiet",
                     "--no-sensitivity"]) == 0
    res = json.loads((run / "analysis" / "analysis.json").read_text())
    assert res["floor_load_fraction"] == pytest.approx(0.8)
    assert res["porosity_lower_half"] == pytest.approx(1 - math.pi / 6)
    obs = load_observables(str(run))["values"]
    assert obs["floor_load_fraction"] == pytest.approx(0.8)
    assert obs["porosity_profile"][1] == pytest.approx([1 - math.pi / 6] * n)
    assert obs["coordination_profile"][0] == pytest.approx([k + 0.5 for k in range(n)])
    assert 0.0 <= obs["rattler_fraction_all"] <= 1.0


def test_measurements_from_runs_carry_them_with_the_seed_scatter(tmp_path):
    """Two 'seeds' whose floors carry 0.8 and 0.9 of the weight: a measurements file built from
    them holds the floor load with the seed scatter as its sigma, and the depth curves."""
    from scoria.measurements import from_runs
    runs = []
    for k, fraction in enumerate((0.8, 0.9)):
        meta = {"name": f"sc{k}", "sample": "lattice", "kind": "specimen", "seed": k, "gravity": [0, 0, -9.81],
                "params": {"material": {"density": 1780.0}}, "domain": {"min": [0, 0, 0], "max": [2 * N * R] * 3}}
        c, r = simple_cubic(N, radius=R)
        run = write_run(tmp_path / f"sc{k}", c, r, meta=meta, wall_contacts=_floor(fraction, 1780.0))
        res = {"floor_load_fraction": depth.floor_load_fraction(load_packing(str(run))),
               "porosity_profile": depth.porosity_profile(lattice())}
        (run / "analysis").mkdir()
        (run / "analysis" / "analysis.json").write_text(json.dumps(res))
        runs.append(str(run))
    obs = {o["name"]: o for o in from_runs(runs)}
    assert obs["floor_load_fraction"]["value"] == pytest.approx(0.85)
    assert obs["floor_load_fraction"]["sigma"] == pytest.approx(np.std([0.8, 0.9], ddof=1))
    # identical curves in both runs: no scatter, so from_runs leaves the curve out (it says so)
    assert "porosity_profile" not in obs
