"""Checks of an exported packing (run folder): porosity, coordination, overlaps, mass GSD.

Used by the tests and the time-saving-device study (not by the yade scripts); numpy + scipy.
These are quick checks, the full fabric analysis is the ``scoria`` package's job.

Definitions
-----------
domain porosity : 1 - (solid volume inside the meta.yaml domain) / (domain volume); exact for a
    domain whose side walls and floor contain the spheres (the caps of the spheres crossing the
    top plane are cut off).
core porosity : Monte Carlo porosity of the domain inset by ``inset`` (m) on every side (the paper
    keeps l = 2 Dmin from the borders); 95 % interval from the binomial error of the point count.
coordination number : 2 * (sphere-sphere contacts) / (number of spheres), walls excluded.
relative overlap : (r1 + r2 - |x1 - x2|) / min(r1, r2) over touching pairs.
wall loads : sum of the normal forces (N) on each wall (wall_contacts.csv) divided by the weight of
    the grains at the real density (sum of 4/3 pi r^3 rho |g|, rho = material.density). A packing
    at rest on a floor between frictionless walls has floor load 1; wall friction carries part of
    the weight (floor < 1), and a packing wedged between the walls reads floor > 1.

Example
-------
>>> run = read_run("runs/s1_smoke")                     # doctest: +SKIP
>>> round(coordination_number(run), 2)                  # doctest: +SKIP
2.95
"""
import math
import os

import numpy as np
import yaml


def read_run(folder):
    """dict with spheres (N,4: x y z r), contacts (M,10 array), meta (dict) of a run folder."""
    spheres = np.loadtxt(os.path.join(folder, "spheres.txt"), skiprows=1, ndmin=2)
    contacts = np.loadtxt(os.path.join(folder, "contacts.csv"), delimiter=",", skiprows=1, ndmin=2)
    with open(os.path.join(folder, "meta.yaml")) as fh:
        meta = yaml.safe_load(fh)
    return {"spheres": spheres, "contacts": contacts.reshape(-1, 10), "meta": meta, "folder": folder}


def domain_porosity(run):
    """Exact porosity of the meta.yaml domain (spheres crossing the top are cut by the plane)."""
    s = run["spheres"]
    lo, hi = np.array(run["meta"]["domain"]["min"]), np.array(run["meta"]["domain"]["max"])
    z, r = s[:, 2], s[:, 3]
    vol = 4.0 / 3.0 * math.pi * r ** 3
    h_above = np.clip(z + r - hi[2], 0.0, 2.0 * r)          # height of the cap above the top
    cap = math.pi * h_above ** 2 * (3.0 * r - h_above) / 3.0
    return 1.0 - float(np.sum(vol - cap)) / float(np.prod(hi - lo))


def core_porosity(run, inset, n_points=200000, seed=0):
    """(porosity, (lo95, hi95)) by Monte Carlo inside the domain inset by ``inset`` (m)."""
    from scipy.spatial import cKDTree
    s = run["spheres"]
    lo = np.array(run["meta"]["domain"]["min"]) + inset
    hi = np.array(run["meta"]["domain"]["max"]) - inset
    if np.any(hi <= lo):
        raise ValueError(f"inset {inset} m leaves no core in the domain")
    pts = np.random.default_rng(seed).uniform(lo, hi, (n_points, 3))
    tree = cKDTree(s[:, :3])
    k = min(12, len(s))
    dist, idx = tree.query(pts, k=k)
    solid = np.any(dist < s[idx, 3], axis=1)
    n = 1.0 - solid.mean()
    half = 1.96 * math.sqrt(max(n * (1 - n), 1e-12) / n_points)
    return float(n), (float(n - half), float(n + half))


def coordination_number(run):
    """2 * sphere-sphere contacts / spheres (walls excluded)."""
    return 2.0 * len(run["contacts"]) / len(run["spheres"])


def wall_loads(run):
    """{wall name: sum of its contacts' normal forces / weight of the grains} (see module doc)."""
    import csv
    rho = run["meta"]["params"]["material"]["density"]
    g = float(np.linalg.norm(run["meta"]["gravity"]))
    r = run["spheres"][:, 3]
    weight = float(np.sum(4.0 / 3.0 * math.pi * r ** 3)) * rho * g
    loads = {}
    with open(os.path.join(run["folder"], "wall_contacts.csv")) as fh:
        for row in csv.DictReader(fh):
            loads[row["wall"]] = loads.get(row["wall"], 0.0) + float(row["fn"])
    return {k: v / weight for k, v in loads.items()}


def relative_overlaps(run):
    """Relative overlaps of all touching sphere pairs (array, may be empty)."""
    from scipy.spatial import cKDTree
    s = run["spheres"]
    r = s[:, 3]
    pairs = cKDTree(s[:, :3]).query_pairs(2.0 * r.max(), output_type="ndarray")
    if len(pairs) == 0:
        return np.zeros(0)
    d = np.linalg.norm(s[pairs[:, 0], :3] - s[pairs[:, 1], :3], axis=1)
    ov = r[pairs[:, 0]] + r[pairs[:, 1]] - d
    rel = ov / np.minimum(r[pairs[:, 0]], r[pairs[:, 1]])
    return rel[rel > 0]
