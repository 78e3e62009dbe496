"""Pore size distribution F3V(p) of a sphere packing in its cmc (paper 4.4, Matheron):
:func:`analyze_psd`.

Definitions
-----------
* ``P(x)`` (m): for a void point x, the diameter of the largest ball in the void (all
  spheres count as solid, also those outside the cmc) containing x
  (:mod:`scoria.psd._opening`, exact for the sphere geometry, no voxels).
* ``F3V(p) = Prob(P(x) <= p)`` over void points x uniform in the cmc: the fraction of the
  void inaccessible to a sphere of diameter p; ``f3V = dF3V/dp`` (1/m), eq. (7).
* Mean and median pore diameter: of P(x) over the void points (m), also divided by Dmax and
  Dmin; 95 % intervals by bootstrap of the point sample.
* Intrusion (Purcell) curve ``V(p)``: the fraction of the void reachable by a sphere of
  diameter p from outside the cmc (:mod:`scoria.psd._intrusion`); ``V <= 1 - F3V``.

The random points are drawn uniform in the cmc until ``n_points`` of them fall in the void
(the paper's method, which also estimates the porosity).

>>> import numpy as np
>>> from scoria.domain import Box
>>> from types import SimpleNamespace
>>> g = np.arange(5) * 2.0 + 1
>>> c = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
>>> pk = SimpleNamespace(centres=c, radii=np.ones(len(c)), dmin=2.0, dmax=2.0, name="sc", sample=None, meta={})
>>> res = analyze_psd(pk, Box([4, 4, 4], [6, 6, 6]), n_points=2000, progress=False)
>>> round(max(res["psd"]["p"]) / 2, 3)        # largest hole of the SC lattice: sqrt(3) - 1
0.732
"""
import warnings

import numpy as np

from ..errors import ScoriaInputError
from ..progress import Progress
from ._figures import draw_psd_figures
from ._intrusion import Intrusion
from ._opening import Opening
from ._solid import SolidDistance
from ._through import CERT_TOL

#: fewest void points for which a distribution is reported
MIN_VOID_POINTS = 50
#: overlap (fraction of the smaller radius) above which the void is called ill-defined
OVERLAP_WARN = 0.05
N_BOOT = 200


def overlap_check(centres, radii, solid=None):
    """Largest overlap depth between two spheres, as a fraction of the smaller radius."""
    solid = SolidDistance(centres, radii) if solid is None else solid
    k = min(9, len(radii))
    if k < 2:
        return 0.0
    nb = solid.nearest(solid.centres, k)
    c = solid.centres[nb]
    r = solid.radii[nb]
    d = np.linalg.norm(c - solid.centres[:, None], axis=2)
    self_ = nb == np.arange(len(radii))[:, None]
    depth = (solid.radii[:, None] + r - d) / np.minimum(solid.radii[:, None], r)
    depth[self_] = -np.inf
    return float(max(depth.max(), 0.0))


def sample_void_points(solid, cmc, n_points, seed=0, max_factor=50):
    """Uniform points in the cmc, ``n_points`` of them in the void.

    Returns (points, tried, void_found): the porosity estimate is void_found / tried."""
    rng = np.random.default_rng(seed)
    kept, tried, have = [], 0, 0
    batch = max(1000, int(n_points))
    while have < n_points:
        x = rng.uniform(cmc.lo, cmc.hi, size=(batch, 3))
        tried += batch
        v = x[solid.rho(x) > 0]
        kept.append(v)
        have += len(v)
        if tried >= max_factor * max(n_points, 1000) and have < n_points:
            break
    pts = np.concatenate(kept)[:n_points]
    return pts, tried, have


def distribution(P, p_grid):
    """F3V on ``p_grid`` (fraction of P <= p) and f3V (1/m) by central differences."""
    Ps = np.sort(P)
    F = np.searchsorted(Ps, p_grid, side="right") / len(Ps)
    f = np.gradient(F, p_grid) if len(p_grid) > 1 else np.zeros_like(F)
    return F, f


def bootstrap(P, p_grid, n_boot=N_BOOT, seed=0):
    """95 % bootstrap intervals of mean, median and F3V(p_grid) of the sample P."""
    rng = np.random.default_rng(seed + 7919)
    n = len(P)
    # Resample a fine histogram (multinomial counts) instead of the points: same law, O(bins).
    edges = np.linspace(0.0, P.max() * (1 + 1e-12), 4097)
    counts, _ = np.histogram(P, edges)
    sums, _ = np.histogram(P, edges, weights=P)
    mean_bin = np.where(counts > 0, sums / np.maximum(counts, 1), 0.5 * (edges[1:] + edges[:-1]))
    prob = counts / n
    means, medians, Fs = [], [], []
    cdf_at = np.searchsorted(edges, p_grid, side="right") - 1
    for _ in range(n_boot):
        c = rng.multinomial(n, prob)
        means.append(float((c * mean_bin).sum() / n))
        cum = np.cumsum(c)
        k = int(np.searchsorted(cum, 0.5 * n))
        below = cum[k - 1] if k > 0 else 0
        frac = (0.5 * n - below) / max(c[k], 1)
        medians.append(float(edges[k] + frac * (edges[k + 1] - edges[k])))
        Fs.append(np.concatenate([[0], cum])[np.clip(cdf_at + 1, 0, len(cum))] / n)
    lo_hi = lambda a: np.percentile(np.asarray(a), [2.5, 97.5], axis=0)
    return lo_hi(means), lo_hi(medians), lo_hi(Fs)


def analyze_psd(packing, cube, n_points=100_000, seed=0, out_dir=None, progress=True, label=None,
                n_bins=100):
    """F3V(p), f3V(p), mean / median pore size and the intrusion curve of ``packing`` in ``cube``.

    Parameters
    ----------
    packing : object with ``centres`` (N, 3) m, ``radii`` (N,) m, ``dmin``, ``dmax`` (m)
        (a :class:`scoria.io.Packing`); all its spheres are solid.
    cube : Box, the cmc (m).  n_points : void points to use.  seed : random seed.
    out_dir : folder for the figures (none if None).  progress : progress lines on stderr.
    label : text naming the sample / run in figures (default ``packing.name``).
    n_bins : points of the p grid of the curves.

    Returns a dict (lengths in m): ``psd`` {``p``, ``F3V``, ``f3V`` (1/m), ``F3V_ci95``},
    ``psd_mean``, ``psd_median`` and their ``_over_dmax`` / ``_over_dmin`` with ``_ci95``,
    ``intrusion`` {``p``, ``volume_fraction``}, ``intrusion_max_deficit`` {``p``, ``value``},
    ``psd_n_void_points``, ``psd_porosity`` (+ ``_ci95``), ``psd_tolerance`` (m),
    ``psd_max_overlap`` (fraction of the smaller radius), ``psd_warnings``.
    Raises ScoriaInputError when the cmc has no void or too few void points.
    """
    import time
    t0 = time.monotonic()
    label = label or getattr(packing, "name", "packing")
    dmin, dmax = float(packing.dmin), float(packing.dmax)
    n_points = int(n_points)
    if n_points < MIN_VOID_POINTS:
        raise ScoriaInputError(f"--points: need at least {MIN_VOID_POINTS} void points, got {n_points}")
    stream = None if not progress else __import__("sys").stderr
    if stream:
        print(f"psd: building the Apollonius vertex balls of {len(packing.radii)} spheres", file=stream, flush=True)
    solid = SolidDistance(packing.centres, packing.radii)
    warn = []
    pts, tried, found = sample_void_points(solid, cube, n_points, seed)
    if len(pts) == 0:
        raise ScoriaInputError(f"{label}: no void point among {tried} random points in the cmc "
                               f"{cube.lo.tolist()}..{cube.hi.tolist()} m (porosity 0): no pore size distribution")
    if len(pts) < MIN_VOID_POINTS:
        raise ScoriaInputError(f"{label}: only {len(pts)} void points among {tried} random points in the cmc: "
                               f"too few for a pore size distribution (need {MIN_VOID_POINTS})")
    if len(packing.radii) < 5:
        raise ScoriaInputError(f"{label}: {len(packing.radii)} spheres: the pore size distribution needs "
                               f"at least 5 (one Delaunay tetrahedron)")
    opening = Opening(packing.centres, packing.radii, progress_stream=stream)
    ov = overlap_check(packing.centres, packing.radii, opening.solid)
    if ov > OVERLAP_WARN:
        msg = (f"{label}: spheres overlap by up to {100 * ov:.1f} % of the smaller radius "
               f"(> {100 * OVERLAP_WARN:.0f} %): the void, hence the PSD, is ill-defined there")
        warnings.warn(msg)
        warn.append(msg)
    if len(pts) < n_points:
        msg = f"{label}: only {len(pts)} of the {n_points} void points asked for were found in {tried} tries"
        warnings.warn(msg)
        warn.append(msg)
    prog = Progress(len(pts), "psd: opening diameters", unit="points", stream=stream)
    P, best_c, best_r = opening.diameters(pts, progress=prog)
    prog.done()
    intr = Intrusion(opening, cube)
    I = intr.diameters(pts, best_c, best_r)
    I = np.minimum(I, P)
    p_grid = np.linspace(0.0, float(P.max()), n_bins)
    F, f = distribution(P, p_grid)
    V = (np.searchsorted(np.sort(I), p_grid, side="right") / len(I))
    V = 1.0 - V
    mean_ci, med_ci, F_ci = bootstrap(P, p_grid, seed=seed)
    n_void = len(pts)
    phi = found / tried
    phi_se = np.sqrt(phi * (1 - phi) / tried)
    deficit = (1.0 - F) - V
    k = int(np.argmax(deficit))
    res = {
        "psd": {"p": p_grid.tolist(), "F3V": F.tolist(), "f3V": f.tolist(),
                "F3V_ci95": [F_ci[0].tolist(), F_ci[1].tolist()]},
        "psd_mean": float(P.mean()), "psd_mean_ci95": mean_ci.tolist(),
        "psd_median": float(np.median(P)), "psd_median_ci95": med_ci.tolist(),
        "intrusion": {"p": p_grid.tolist(), "volume_fraction": V.tolist()},
        "intrusion_max_deficit": {"p": float(p_grid[k]), "value": float(deficit[k]),
                                  "definition": "max over p of (1 - F3V(p)) - intrusion(p)"},
        "psd_n_void_points": n_void, "psd_n_points_tried": int(tried),
        "psd_porosity": float(phi), "psd_porosity_ci95": [float(phi - 1.96 * phi_se), float(phi + 1.96 * phi_se)],
        "psd_tolerance": float(CERT_TOL * P.max()),
        "psd_max_overlap": ov, "psd_warnings": warn,
        "psd_seed": int(seed), "psd_time_s": float(time.monotonic() - t0),
    }
    for key in ("mean", "median"):
        v = res[f"psd_{key}"]
        ci = res[f"psd_{key}_ci95"]
        for name, d in (("dmax", dmax), ("dmin", dmin)):
            res[f"psd_{key}_over_{name}"] = v / d
            res[f"psd_{key}_over_{name}_ci95"] = [ci[0] / d, ci[1] / d]
    if out_dir is not None:
        res["psd_figures"] = draw_psd_figures(res, packing, out_dir, label)
    return res
