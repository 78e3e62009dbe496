"""Real data: Finney's (1970) measured random close packing, a folder with only spheres.txt.

4,021 equal spheres (r = 1 mm) in a roughly spherical cluster ~37 radii across; published
core packing fraction ~0.636 (porosity ~0.364). The domain from the bounding box is a cube
around a *sphere*, so the cmc is placed explicitly at the cluster's centre: a 20 mm cube
(10 Dmax) has its corners 17.3 mm from the centre, inside the cluster (radius ~18.5 mm).
"""
import json
import os
import shutil

import numpy as np
import pytest

from packings import FINNEY
from scoria import cli
from scoria.contacts import coordination, infer_contacts
from scoria.domain import Box, central_cube
from scoria.io import load_packing
from scoria.porosity import porosity_exact, sigma_n_formula

pytestmark = pytest.mark.skipif(not os.path.isfile(FINNEY), reason="Finney data not present")


@pytest.fixture(scope="module")
def finney_run(tmp_path_factory):
    run = tmp_path_factory.mktemp("finney") / "finney"
    run.mkdir()
    shutil.copy(FINNEY, run / "spheres.txt")
    return run


def test_finney_cli(finney_run, tmp_path):
    out = tmp_path / "out"
    code = cli.main(["analyze", str(finney_run), "--cmc-centre", "0", "0", "0", "--cmc-edge-m", "0.02",
                     "--points", "300000", "--no-psd", "--no-sensitivity", "--quiet", "--out", str(out)])
    assert code == 0
    res = json.loads((out / "analysis.json").read_text())
    assert res["contacts_inferred"] and res["contact_tolerance"] == 0.01
    assert res["domain_source"] == "bounding box"
    # Published core packing fraction 0.636: +-0.01 covers the choice of core region (the
    # local scatter sigma_n of a 20 mm cube is ~0.0013 by eq. 3) and the MC error (~0.0009).
    assert res["porosity"] == pytest.approx(0.364, abs=0.01)
    assert res["porosity_exact"] == pytest.approx(0.364, abs=0.01)
    # Finney's data overlap by <= 1.7 % of D: the union (MC) and exact values agree closely
    assert abs(res["porosity"] - res["porosity_exact_overlap_corrected"]) < 4 * res["porosity_sigma"]
    assert res["S3"] == pytest.approx(3000.0)
    # Coordination within 1 % of the diameter: ~6 (isostatic) to ~7 in the RCP literature;
    # over the whole cluster it is lower (surface spheres have fewer neighbours).
    assert 5.8 < res["coordination_number"] < 7.2
    assert res["coordination_all"]["coordination_number"] < res["coordination_number"]
    # An unforced random packing: nearly isotropic fabric
    assert res["fabric_anisotropy"] < 0.1
    g = np.asarray(res["gamma_alpha"]["gamma"])
    assert np.all(np.abs(g - 0.5) < 0.2)


def test_finney_contacts_grow_with_tolerance_and_cmc_placement(finney_run):
    p = load_packing(finney_run)
    core = np.linalg.norm(p.centres, axis=1) < 0.012
    zs = [coordination(p.n_spheres, infer_contacts(p.centres, p.radii, t), selected=core)["coordination_number"]
          for t in (0.0, 0.01, 0.05)]
    assert zs[0] < zs[1] < zs[2]
    assert zs[0] < 4.0                        # overlaps alone miss most contacts: a tolerance is needed
    # the bounding-box domain is a cube around a sphere: a 14 Dmax cmc "fits" the box with
    # the margin, but its corners (24 mm from the centre) leave the cluster: n is biased up
    biased = central_cube(p, edge_over_dmax=14)
    assert porosity_exact(p.centres, p.radii, biased) > 0.364 + 0.03
    # inscribed domain: cube of half-edge 10.5 mm lies inside the cluster
    p2 = load_packing(finney_run, domain=Box([-0.0105] * 3, [0.0105] * 3))
    cmc = central_cube(p2, edge_over_dmax=6)
    n = porosity_exact(p2.centres, p2.radii, cmc)
    assert n == pytest.approx(0.364, abs=0.015)           # smaller cube: larger scatter
    assert sigma_n_formula(n, 3000.0, cmc.edge) < 0.005
