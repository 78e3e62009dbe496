"""What changes with depth in a specimen: porosity and coordination profiles, the lower half's
porosity, and the share of the grains' weight the floor carries.

Definitions
-----------
slab porosity : for horizontal slabs ``[z_k, z_k + h)`` over the whole cross-section of the
    specimen's domain (side walls included: the spheres lie inside it), ``1 - sum_i V_i / (A h)``
    with ``V_i`` the exact volume of sphere i inside the slab (a spherical zone,
    :func:`sphere_slab_volume`). Slabs of height ``h = Dmax`` from the floor up; the last slab
    ends at or below the specimen top (a partly filled slab is left out). Exact: no sampling.
porosity of the lower half : the same for one slab from the floor to half the specimen height,
    the wall layers included; with ~half the spheres it is less noisy than a small cmc.
coordination profile : mean number of sphere-sphere contacts of the spheres whose centre lies in
    each slab (rattlers included, walls excluded).
floor load fraction : the sum of the normal forces on the floor (wall_contacts.csv ``floor``,
    whose normal is vertical, so these are the floor's vertical reactions) over the weight of
    the grains, ``sum 4/3 pi r^3 rho |g|`` at the density they had at the export (the real one
    unless the run stopped with density scaling still on). At rest between frictionless walls it
    is 1; side-wall friction holds part of the weight (< 1, Janssen's arch); a packing wedged
    between the walls reads > 1.

Units: heights in Dmax (``z_over_dmax``, from the floor), porosity and fractions dimensionless,
forces N. Uncertainty: these are exact for the packing; what varies is the packing, so their
uncertainty is the seed scatter the comparisons measure over runs.

>>> import numpy as np
>>> whole, half = sphere_slab_volume(np.zeros(2), np.ones(2), np.array([-2.0, 0.0]), 2.0)
>>> round(float(whole / (4 / 3 * np.pi)), 12), round(float(half / whole), 12)
(1.0, 0.5)
"""
import math

import numpy as np


def sphere_slab_volume(z, r, a, b):
    """Volume of each sphere (centre height ``z``, radius ``r``, arrays) between the planes
    ``a < b`` (same length units; exact spherical zones)."""
    z = np.asarray(z, float)
    r = np.asarray(r, float)
    lo = np.clip(a - z, -r, r)
    hi = np.clip(b - z, -r, r)
    # integral over t in [lo, hi] of pi (r^2 - t^2)
    return math.pi * (r * r * (hi - lo) - (hi ** 3 - lo ** 3) / 3.0)


def _floor_and_top(packing):
    return float(packing.domain.lo[2]), float(packing.domain.hi[2])


def _cross_section(packing):
    lo, hi = packing.domain.lo, packing.domain.hi
    return float((hi[0] - lo[0]) * (hi[1] - lo[1]))


def slab_edges(packing, height=None):
    """Edges (m) of the slabs of height ``height`` (default Dmax) from the floor to the top."""
    floor, top = _floor_and_top(packing)
    h = float(packing.dmax if height is None else height)
    n = int(math.floor((top - floor) / h + 1e-9))
    return floor + h * np.arange(n + 1)


def porosity_profile(packing, height=None):
    """``{"z_over_dmax": slab centres, "porosity": [...], "slab_height_over_dmax": h / Dmax}``."""
    edges = slab_edges(packing, height)
    area = _cross_section(packing)
    c, r = packing.centres, packing.radii
    floor = edges[0]
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        near = np.abs(c[:, 2] - 0.5 * (a + b)) < 0.5 * (b - a) + r
        solid = float(sphere_slab_volume(c[near, 2], r[near], a, b).sum())
        out.append(1.0 - solid / (area * (b - a)))
    mids = 0.5 * (edges[:-1] + edges[1:])
    h = float(edges[1] - edges[0]) if len(edges) > 1 else float(packing.dmax)
    return {"z_over_dmax": ((mids - floor) / packing.dmax).tolist(), "porosity": out,
            "slab_height_over_dmax": h / packing.dmax,
            "definition": "1 - sphere volume in the slab / slab volume, whole cross-section, exact"}


def lower_half_porosity(packing):
    """Exact porosity of the whole cross-section from the floor to half the specimen height."""
    floor, top = _floor_and_top(packing)
    mid = floor + 0.5 * (top - floor)
    c, r = packing.centres, packing.radii
    solid = float(sphere_slab_volume(c[:, 2], r, floor, mid).sum())
    return 1.0 - solid / (_cross_section(packing) * (mid - floor))


def coordination_profile(packing, height=None):
    """``{"z_over_dmax", "coordination_number", "n_spheres"}`` per slab (centres in the slab)."""
    edges = slab_edges(packing, height)
    from .contacts import contact_counts
    z = packing.centres[:, 2]
    counts = contact_counts(packing.n_spheres, packing.contacts)      # sphere-sphere only
    x, zc, n = [], [], []
    for a, b in zip(edges[:-1], edges[1:]):
        sel = (z >= a) & (z < b)
        if sel.any():                   # an empty slab has no mean (none inside a specimen)
            x.append(float((0.5 * (a + b) - edges[0]) / packing.dmax))
            zc.append(float(counts[sel].mean()))
            n.append(int(sel.sum()))
    return {"z_over_dmax": x, "coordination_number": zc, "n_spheres": n}


def grain_weight(packing):
    """Weight (N) of the grains at the density they had at the export, or None when meta.yaml
    does not give the density (params.material.density) or gravity."""
    meta = packing.meta or {}
    params = meta.get("params") or {}
    try:
        rho = float(params["material"]["density"])
        g = float(np.linalg.norm(np.asarray(meta["gravity"], float)))
    except (KeyError, TypeError, ValueError):
        return None
    ts = meta.get("time_saving") or {}
    s = float((params.get("numerics") or {}).get("density_scaling", 1.0) or 1.0)
    # a device run that unloaded ends at the real density; one that stopped scaled keeps s
    if s > 1.0 and not ts.get("unloaded_to_real_density", False):
        rho *= s
    if not (math.isfinite(rho) and math.isfinite(g)) or rho <= 0 or g <= 0:
        return None
    return float(np.sum(4.0 / 3.0 * math.pi * packing.radii ** 3)) * rho * g


def floor_load_fraction(packing):
    """Sum of the floor's normal forces over the grains' weight (see the module docstring), or
    None without wall contacts, a floor, forces or a known weight."""
    wc = packing.wall_contacts
    weight = grain_weight(packing)
    if wc is None or wc.wall is None or weight is None or weight <= 0:
        return None
    floor = wc.wall == "floor"
    if not floor.any() or not np.all(np.isfinite(wc.fn[floor])):
        return None
    return float(wc.fn[floor].sum() / weight)
