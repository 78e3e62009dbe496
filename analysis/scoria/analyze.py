"""Orchestration of ``scoria analyze``: every fabric measure of one packing into one dict.

The dict follows the analysis JSON contract (docs/contracts.md): lengths in metres unless a
key says otherwise; every scalar with an uncertainty has a ``<key>_ci95`` or ``<key>_sigma``.

Headline values are measured in the central measurement cube (cmc), as the paper measures
the core of the specimen: porosity of the cube; S3 and coordination of the spheres whose
centres lie in it; Gamma(alpha) of the contacts whose contact point lies in it. The
coordination over all spheres is reported too (``coordination_all``).

>>> from scoria.io import load_packing                              # doctest: +SKIP
>>> from scoria.domain import central_cube                      # doctest: +SKIP
>>> p = load_packing("runs/sample1_quick"); res = analyze(p, central_cube(p))   # doctest: +SKIP
"""
import math
import sys

import numpy as np

from . import contacts as ct
from . import depth
from .domain import Box, cube
from .errors import ScoriaInputError
from .gsd import gsd_check
from .homogeneity import grains_per_area
from .porosity import (porosity_exact, porosity_mc, sigma_n_empirical,
                       sigma_n_formula, specific_surface)
from .progress import Progress

#: Criterion of representativeness of the cmc (documented in the README notes): the smallest
#: a/Dmax from which, for every larger size studied, the porosity of the central cube stays
#: within REPRESENTATIVE_TOLERANCE of the value at the largest size and sigma_n (formula) is
#: below REPRESENTATIVE_TOLERANCE / 2.
REPRESENTATIVE_TOLERANCE = 0.01


def _overlap_pairs(packing):
    """Pairs of overlapping spheres (for the union correction of the exact porosity)."""
    c, r = packing.centres, packing.radii
    i, j = packing.contacts.id1, packing.contacts.id2
    d = np.linalg.norm(c[j] - c[i], axis=1)
    ov = d < r[i] + r[j]
    return i[ov], j[ov]


def cube_porosity(packing, box, n_points, seed, progress, pairs=None):
    """MC porosity (dict), exact porosity and overlap-corrected exact porosity of ``box``."""
    res = porosity_mc(packing.centres, packing.radii, box, n_points, seed=seed, progress=progress)
    res["porosity_exact"] = porosity_exact(packing.centres, packing.radii, box)
    if pairs is not None:
        res["porosity_exact_overlap_corrected"] = porosity_exact(
            packing.centres, packing.radii, box, overlap_pairs=pairs)
    return res


def usable_region(packing, margin=None):
    """The specimen domain less the margin l (default 2 Dmin) on every face."""
    margin = 2.0 * packing.dmin if margin is None else margin
    return packing.domain.shrink(margin)


def cmc_sensitivity(packing, centre=None, a_over_dmax=None, points_per_size=1_000_000,
                    seed=0, progress=True, margin=None, pairs=None):
    """Figures 9 and 10: porosity and sigma_n of the central cube against a / Dmax.

    For each ``a/Dmax`` (default 1, 2, ... up to the largest cube that fits, in steps of 0.5
    when fewer than 8 Dmax fit, at most 16 sizes; the cmc's own size is added by
    :func:`analyze`): MC porosity of the central cube of edge a (``points_per_size`` points, 95 % CI),
    its exact porosity, S3 of the spheres centred in it, sigma_n by eq. (3) and empirically
    over sub-cubes of edge a tiling the usable region (None when fewer than 4 fit).
    ``representative_a_over_dmax`` applies :data:`REPRESENTATIVE_TOLERANCE` (see there);
    None when no size qualifies.
    """
    margin = 2.0 * packing.dmin if margin is None else margin
    c = packing.domain.centre if centre is None else np.asarray(centre, dtype=float)
    largest = largest_cube_over_dmax(packing, c, margin)
    room = largest * packing.dmax
    if a_over_dmax is None:
        a_over_dmax = default_sizes(largest)
    sizes = [float(s) for s in a_over_dmax if s * packing.dmax <= room * (1 + 1e-12)]
    region = usable_region(packing, margin)
    rows = {k: [] for k in ("a_over_dmax", "a", "porosity", "porosity_ci95", "porosity_exact",
                            "porosity_exact_overlap_corrected",
                            "S3", "sigma_n_formula", "sigma_n_empirical",
                            "sigma_n_empirical_ci95", "n_subcubes")}
    prog = Progress(len(sizes), "cmc sensitivity", unit="cube sizes",
                    stream=sys.stderr if progress else None, interval=0.0)
    for k, s in enumerate(sizes):
        a = s * packing.dmax
        box = cube(c, a)
        res = cube_porosity(packing, box, points_per_size, seed + 1000 + k, False, pairs)
        inside = box.contains(packing.centres)
        s3 = specific_surface(packing.radii[inside]) if inside.any() else None
        emp = sigma_n_empirical(packing.centres, packing.radii, region, a, seed=seed)
        rows["a_over_dmax"].append(s)
        rows["a"].append(a)
        rows["porosity"].append(res["porosity"])
        rows["porosity_ci95"].append(res["porosity_ci95"])
        rows["porosity_exact"].append(res["porosity_exact"])
        rows["porosity_exact_overlap_corrected"].append(res.get("porosity_exact_overlap_corrected"))
        rows["S3"].append(s3)
        rows["sigma_n_formula"].append(sigma_n_formula(res["porosity"], s3, a)
                                       if s3 and 0 < res["porosity"] < 1 else None)
        rows["sigma_n_empirical"].append(emp["sigma_n"])
        rows["sigma_n_empirical_ci95"].append(emp["sigma_n_ci95"])
        rows["n_subcubes"].append(emp["n_cubes"])
        prog.update(1)
    if progress:
        prog.done()
    rows["representative_a_over_dmax"] = representative_size(rows)
    rows["criterion"] = (f"smallest a/Dmax from which |n(a) - n(a_max)| <= {REPRESENTATIVE_TOLERANCE} "
                         f"and sigma_n formula <= {REPRESENTATIVE_TOLERANCE / 2} for every larger size")
    return rows


def largest_cube_over_dmax(packing, centre, margin):
    """Edge / Dmax of the largest cube centred at ``centre`` that keeps ``margin`` (m) inside."""
    d = packing.domain
    c = np.asarray(centre, dtype=float)
    return 2.0 * float(np.min(np.minimum(c - d.lo, d.hi - c) - margin)) / packing.dmax


def default_sizes(largest):
    """a/Dmax of the cmc study: whole Dmax steps up to ``largest`` (half steps below 8 Dmax),
    at most 16 sizes."""
    step = 1.0 if largest >= 8 else 0.5
    grid = np.arange(step, math.floor(largest / step + 1e-9) * step + 1e-9, step)
    if grid.size > 16:
        grid = np.unique(np.round(np.linspace(step, grid[-1], 16) / step) * step)
    return np.round(grid, 9).tolist()


def _study_sizes(packing, cmc):
    """Default sizes of the cmc study around ``cmc``, plus the cmc's own a/Dmax."""
    largest = largest_cube_over_dmax(packing, cmc.centre, 2.0 * packing.dmin)
    return sorted(set(default_sizes(largest)) | {round(cmc.edge / packing.dmax, 9)})


def representative_size(rows, tol=REPRESENTATIVE_TOLERANCE):
    """The smallest a/Dmax meeting the representativeness criterion (None if none does)."""
    sizes, n, sig = rows["a_over_dmax"], rows["porosity"], rows["sigma_n_formula"]
    if len(sizes) < 2:
        return None
    ref = n[-1]
    best = None
    for k in range(len(sizes) - 1, -1, -1):
        ok = abs(n[k] - ref) <= tol and sig[k] is not None and sig[k] <= tol / 2
        if not ok:
            break
        best = sizes[k]
    return best


def contact_measures(packing, cmc, seed=0, gamma_bins=18):
    """Every measure of ``packing`` that depends on its contacts (``packing.contacts``, the
    sphere-sphere ones, and ``packing.wall_contacts``), as the analysis JSON holds them.

    Coordination over the spheres centred in the cmc (the headline ``coordination_number`` and
    its variants, ``rattler_fraction``), over all spheres (``coordination_all``,
    ``rattler_fraction_all``), its depth profile, and the orientation of the contacts whose
    contact point lies in the cmc (``gamma_alpha``, ``fabric_anisotropy``). Used by
    :func:`analyze` and by :mod:`scoria.readings` (the same packing read with another contact
    definition), so the two cannot drift apart.
    """
    res = {}
    inside = cmc.contains(packing.centres)
    co = ct.coordination(packing.n_spheres, packing.contacts, packing.wall_contacts, selected=inside)
    rename = {"distribution": "coordination_distribution", "n_selected": "coordination_n_spheres"}
    res.update({rename.get(k, k): v for k, v in co.items()})
    res["coordination_all"] = {k: v for k, v in ct.coordination(
        packing.n_spheres, packing.contacts, packing.wall_contacts).items() if k != "distribution"}
    res["rattler_fraction_all"] = res["coordination_all"].get("rattler_fraction")
    res["coordination_profile"] = depth.coordination_profile(packing)
    cin = cmc.contains(packing.contacts.point)
    normals = packing.contacts.normal[cin]
    res["n_contacts_in_cmc"] = int(cin.sum())
    res["gamma_alpha"] = ct.gamma_alpha(normals, n_bins=gamma_bins)
    res["gamma_alpha_beta"] = ct.gamma_alpha_beta(normals)
    res["beta_independence"] = ct.beta_independence(normals)
    res.update(ct.fabric_anisotropy(normals, seed=seed))
    return res


def analyze(packing, cmc, n_points=10_000_000, seed=0, progress=True, sensitivity=True,
            sensitivity_points=1_000_000, psd=True, psd_points=100_000, out_dir=None,
            gamma_bins=18):
    """All measures of ``packing`` with the cmc ``cmc`` (a Box); returns the JSON dict."""
    c, r = packing.centres, packing.radii
    pairs = _overlap_pairs(packing)
    res = {"name": packing.name, "sample": packing.sample,
           "n_spheres": packing.n_spheres, "n_contacts": len(packing.contacts),
           "n_wall_contacts": len(packing.wall_contacts) if packing.wall_contacts is not None else 0,
           "contacts_inferred": packing.contacts_inferred,
           "contact_tolerance": packing.contact_tolerance,
           "dmin": packing.dmin, "dmax": packing.dmax, "domain": packing.domain.to_dict(),
           "domain_source": getattr(packing, "domain_source", None),
           "cmc_edge": cmc.edge, "cmc_centre": cmc.centre.tolist(),
           "cmc_edge_over_dmax": cmc.edge / packing.dmax, "cmc": cmc.to_dict()}
    # porosity
    por = cube_porosity(packing, cmc, n_points, seed, progress, pairs)
    res.update({k: por[k] for k in ("porosity", "porosity_ci95", "porosity_sigma",
                                    "porosity_exact", "porosity_exact_overlap_corrected")})
    res["porosity_n_points"] = por["n_points"]
    res["porosity_exact_note"] = ("sum of sphere-cube intersection volumes; overlapping volume is "
                                  "counted twice, so it lies below the MC value by the overlap "
                                  "volume fraction; *_overlap_corrected subtracts pairwise lenses")
    inside = cmc.contains(c)
    if not inside.any():
        raise ScoriaInputError("the cmc contains no sphere centre: check --cmc-centre / --cmc-edge")
    res["n_spheres_in_cmc"] = int(inside.sum())
    res["S3"] = specific_surface(r[inside])
    n = res["porosity"]
    res["sigma_n_formula"] = sigma_n_formula(n, res["S3"], cmc.edge) if 0 < n < 1 else None
    emp = sigma_n_empirical(c, r, usable_region(packing), cmc.edge, seed=seed)
    res["sigma_n_empirical"] = emp["sigma_n"]
    res["sigma_n_empirical_ci95"] = emp["sigma_n_ci95"]
    res["sigma_n_empirical_n_cubes"] = emp["n_cubes"]
    if emp["sigma_n"] is None:
        res["sigma_n_empirical_note"] = (f"only {emp['n_cubes']} non-overlapping cube(s) of the cmc "
                                         "edge fit in the specimen; see cmc_sensitivity for smaller a")
    res.update(contact_measures(packing, cmc, seed=seed, gamma_bins=gamma_bins))
    # depth: profiles over the whole cross-section, the lower half, the floor's share of the weight
    res["porosity_profile"] = depth.porosity_profile(packing)
    res["porosity_lower_half"] = depth.lower_half_porosity(packing)
    res["floor_load_fraction"] = depth.floor_load_fraction(packing)
    # homogeneity: cmc's horizontal window over the specimen height
    window = Box([cmc.lo[0], cmc.lo[1], packing.domain.lo[2]], [cmc.hi[0], cmc.hi[1], packing.domain.hi[2]])
    res["homogeneity"] = grains_per_area(c, r, window, n_planes=400, dmin=packing.dmin, seed=seed)
    # GSD
    res["gsd"] = gsd_check(r, packing.meta.get("gsd_target"), seed=seed,
                           source=f"{packing.path}/meta.yaml" if packing.path else "meta.yaml")
    if sensitivity:
        res["cmc_sensitivity"] = cmc_sensitivity(packing, centre=cmc.centre,
                                                 a_over_dmax=_study_sizes(packing, cmc),
                                                 points_per_size=sensitivity_points, seed=seed,
                                                 progress=progress, pairs=pairs)
        res["representative_a_over_dmax"] = res["cmc_sensitivity"]["representative_a_over_dmax"]
    if psd:
        try:
            from .psd import analyze_psd
        except ImportError as exc:
            res["psd_skipped"] = f"scoria.psd is not available ({exc})"
        else:
            psd_res = analyze_psd(packing, cmc, n_points=int(psd_points), seed=seed,
                                  out_dir=out_dir, progress=progress)
            # never let a PSD key overwrite a fabric measure (e.g. its own porosity estimate)
            for key, value in psd_res.items():
                res[key if key not in res else "psd_" + key] = value
    return res


