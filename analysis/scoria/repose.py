"""Angle of repose of a conical heap of spheres, by two independent methods.

Definitions (z up, the floor at ``floor_z``, the heap axis a vertical line at ``axis_xy``):

* **surface grains**: the space around the axis is cut into cells of azimuth (``n_sectors``
  sectors) by radius (rings of width ``ring_width``, default the mean grain diameter); the
  surface point of a cell is the top (z + r) of its highest grain.
* **profile**: the median over sectors of the surface height of each ring; the heap *toe*
  radius ``R_toe`` is where the profile falls to ``h_ref`` (default one mean grain diameter:
  a single layer of grains lying on the floor is not heap).
* (a) ``cone_fit``: least squares ``z_top = a - tan(theta) r`` over the surface points with
  ``tip_fraction R_toe < r < (1 - toe_fraction) R_toe`` (the rounded tip and the spreading toe
  are excluded; so are radii where a sector's arc is under two ring widths, whose cells often
  hold no surface grain). 95 % interval from the slope's standard error (residual standard error and
  t quantile); it also fits each sector alone (``sector`` angles) so an asymmetric heap shows.
* (b) ``height_diameter``: ``atan(2 (H - h_ref) / D)`` with ``H`` the top of the highest grain
  near the axis above the floor and ``D = 2 R_toe`` measured at the same reference height
  ``h_ref`` (so an exact cone gives its angle whatever ``h_ref`` is).

The reported angle is (a); its ``angle_of_repose_ci95`` combines, in quadrature, the fit
interval half-width and the sector-scatter half-width (t quantile x sd / sqrt(n_sectors)),
because neighbouring surface points are correlated and the fit interval alone is too narrow.

Example
-------
>>> import numpy as np
>>> from scoria.repose import synthetic_cone, angle_of_repose
>>> c, r = synthetic_cone(31.0, base_radius=0.1, grain_radius=0.0015, seed=1)
>>> res = angle_of_repose(c, r, floor_z=0.0, axis_xy=(0.0, 0.0))
>>> abs(res["angle_of_repose_deg"] - 31.0) < 1.0
True
"""
import math

import numpy as np
from scipy import stats

from .errors import ScoriaInputError


#: A heap that kept at least this fraction of its filled column's height after the lift is a
#: standing column, not a cone: its cone fit is no angle of repose. Measured on the smoke heaps
#: of the hidden-effect study (x 3000): cohesion 10 / 15 kPa kept 0.93-0.99 (base = the
#: vessel's), 5 kPa 0.43 and 0.89 (half stood, base 1.2 x the vessel's), cohesionless 0.46.
COLUMN_STOOD = 0.9


def _t95(dof):
    """Two-sided 95 % Student-t quantile for ``dof`` degrees of freedom."""
    return float(stats.t.ppf(0.975, max(int(dof), 1)))


def surface_points(centres, radii, floor_z, axis_xy, n_sectors=8, ring_width=None):
    """Highest grain top per (sector, ring) cell.

    Parameters
    ----------
    centres : (N, 3) array, m
    radii : (N,) array, m
    floor_z : float, m -- height of the floor surface.
    axis_xy : (2,) -- the heap axis (m).
    n_sectors : int -- number of azimuthal sectors.
    ring_width : float, m -- default: the mean grain diameter.

    Returns
    -------
    dict with ``r`` (cell radius of the surface grain's centre, m), ``h`` (its top above the
    floor, m), ``sector`` (index), ``ring`` (index) for every non-empty cell, and
    ``ring_width``.
    """
    centres = np.asarray(centres, float)
    radii = np.asarray(radii, float)
    if ring_width is None:
        ring_width = 2.0 * float(np.mean(radii))
    dx = centres[:, 0] - axis_xy[0]
    dy = centres[:, 1] - axis_xy[1]
    rad = np.hypot(dx, dy)
    top = centres[:, 2] + radii - floor_z
    sector = np.floor((np.arctan2(dy, dx) + math.pi) / (2 * math.pi) * n_sectors).astype(int) % n_sectors
    ring = np.floor(rad / ring_width).astype(int)
    key = sector * (ring.max() + 1) + ring
    order = np.lexsort((-top, key))            # per key, the highest top first
    first = np.ones(len(order), bool)
    first[1:] = key[order][1:] != key[order][:-1]
    pick = order[first]
    return {"r": rad[pick], "h": top[pick], "sector": sector[pick], "ring": ring[pick],
            "ring_width": ring_width}


def radial_profile(surf, n_sectors):
    """Median over sectors of the surface height per ring (empty cells count as height 0).

    Returns (ring centre radius (m), median height (m)) for rings 0..max.
    """
    n_ring = int(surf["ring"].max()) + 1
    grid = np.zeros((n_sectors, n_ring))
    grid[surf["sector"], surf["ring"]] = surf["h"]
    return (np.arange(n_ring) + 0.5) * surf["ring_width"], np.median(grid, axis=0)


def _toe_radius(ring_r, prof, h_ref):
    """Outermost radius where the profile is still above ``h_ref`` (linear interpolation)."""
    above = np.nonzero(prof > h_ref)[0]
    if len(above) == 0:
        return None
    # The first ring (from the axis) after which the profile stays below h_ref.
    i = int(above.max())
    if i + 1 >= len(prof):
        return float(ring_r[i])
    h0, h1 = prof[i], prof[i + 1]
    return float(ring_r[i] + (h0 - h_ref) / (h0 - h1) * (ring_r[i + 1] - ring_r[i]))


def _line_fit(r, h):
    """OLS h = a - b r; returns (b, standard error of b, dof) or None if under-determined."""
    n = len(r)
    if n < 3 or np.ptp(r) <= 0:
        return None
    if np.ptp(h) == 0:                       # an exactly level surface: linregress's stderr is NaN
        return 0.0, 0.0, n - 2
    res = stats.linregress(r, h)
    return -float(res.slope), float(res.stderr), n - 2


def angle_of_repose(centres, radii, floor_z, axis_xy=None, n_sectors=8, ring_width=None,
                    h_ref=None, tip_fraction=0.15, toe_fraction=0.15):
    """Angle of repose (degrees) of a heap by cone fit and by atan(2H/D), with uncertainties.

    Parameters
    ----------
    centres : (N, 3) array, m;  radii : (N,) array, m
    floor_z : float, m -- floor surface; spheres whose centre is below it (a rough floor's
        fixed grains) are ignored.
    axis_xy : (2,) m or None -- heap axis; default the volume-weighted centroid of the grains
        more than ``h_ref`` above the floor.
    n_sectors : int -- azimuthal sectors (also the sector-scatter sample size).
    ring_width, h_ref : float, m -- default: the mean grain diameter.
    tip_fraction, toe_fraction : float -- radial fractions of the toe radius excluded from
        the cone fit at the tip and at the toe.

    Returns
    -------
    dict with the contract fields ``angle_of_repose_deg``, ``angle_of_repose_ci95``
    [lo, hi] (deg), ``angle_of_repose_methods`` {method: deg}, ``heap_height`` (m),
    ``heap_base_diameter`` (m), and details (``cone_fit``, ``height_diameter``,
    ``sectors``, ``axis_xy``, ``n_surface_points``, ...).

    >>> c, r = synthetic_cone(40.0, 0.08, 0.002, seed=2)
    >>> round(angle_of_repose(c, r, 0.0, (0, 0))["angle_of_repose_deg"])
    40
    """
    centres = np.asarray(centres, float)
    radii = np.asarray(radii, float)
    if centres.ndim != 2 or centres.shape[1] != 3 or len(radii) != len(centres):
        raise ScoriaInputError("angle_of_repose: centres must be (N, 3) and radii (N,)")
    keep = centres[:, 2] >= floor_z
    centres, radii = centres[keep], radii[keep]
    if len(radii) < 20:
        raise ScoriaInputError(f"angle_of_repose: only {len(radii)} grains above the floor "
                               f"(z >= {floor_z:g} m); not a heap")
    d_mean = 2.0 * float(np.mean(radii))
    if h_ref is None:
        h_ref = d_mean
    if ring_width is None:
        ring_width = d_mean
    if axis_xy is None:
        up = centres[:, 2] + radii - floor_z > h_ref
        if not up.any():
            raise ScoriaInputError(
                f"angle_of_repose: the heap is flatter than one grain layer (h_ref = {h_ref:.3g} m); "
                f"no cone to measure")
        w = radii[up] ** 3
        axis_xy = (float(np.sum(w * centres[up, 0]) / w.sum()), float(np.sum(w * centres[up, 1]) / w.sum()))
    axis_xy = (float(axis_xy[0]), float(axis_xy[1]))

    surf = surface_points(centres, radii, floor_z, axis_xy, n_sectors, ring_width)
    ring_r, prof = radial_profile(surf, n_sectors)
    r_toe = _toe_radius(ring_r, prof, h_ref)
    if r_toe is None or r_toe < 3 * ring_width:
        raise ScoriaInputError(
            f"angle_of_repose: the heap is flatter than one grain layer (h_ref = {h_ref:.3g} m) "
            f"or narrower than 3 rings; no cone to measure")
    # Heap height: the highest grain top within one ring width of the axis (else the highest).
    rad = np.hypot(centres[:, 0] - axis_xy[0], centres[:, 1] - axis_xy[1])
    tops = centres[:, 2] + radii - floor_z
    near = rad < max(ring_width, 0.1 * r_toe)
    height = float(tops[near].max() if near.any() else tops.max())

    # Cells narrower (in arc) than two grain diameters often hold no surface grain and would
    # pull the fit down: start the fit where the sector arc is at least 2 ring widths.
    r_min = max(tip_fraction * r_toe, n_sectors * ring_width / math.pi)
    r_max = (1.0 - toe_fraction) * r_toe
    sel = (surf["r"] > r_min) & (surf["r"] < r_max)
    fit = _line_fit(surf["r"][sel], surf["h"][sel])
    if fit is None:
        raise ScoriaInputError("angle_of_repose: fewer than 3 surface grains between tip and toe")
    slope, se, dof = fit
    theta = math.degrees(math.atan(slope))
    t = _t95(dof)
    fit_ci = [math.degrees(math.atan(slope - t * se)), math.degrees(math.atan(slope + t * se))]

    sectors = []
    for k in range(n_sectors):
        sk = sel & (surf["sector"] == k)
        fk = _line_fit(surf["r"][sk], surf["h"][sk])
        sectors.append({
            "sector": k,
            "azimuth_deg": [-180.0 + 360.0 * k / n_sectors, -180.0 + 360.0 * (k + 1) / n_sectors],
            "angle_deg": None if fk is None else math.degrees(math.atan(fk[0])),
            "n_points": int(sk.sum()),
        })
    sec_angles = np.array([s["angle_deg"] for s in sectors if s["angle_deg"] is not None])
    if len(sec_angles) >= 2:
        sec_mean = float(sec_angles.mean())
        sec_sd = float(sec_angles.std(ddof=1))
        sec_half = _t95(len(sec_angles) - 1) * sec_sd / math.sqrt(len(sec_angles))
    else:
        sec_mean, sec_sd, sec_half = float("nan"), float("nan"), 0.0

    fit_half = 0.5 * (fit_ci[1] - fit_ci[0])
    half = math.hypot(fit_half, sec_half)
    hd = math.degrees(math.atan(2.0 * (height - h_ref) / (2.0 * r_toe)))
    # The height-diameter method's uncertainty: H and D are each resolved to about one
    # ring width / one grain; propagate that +-ring_width/2 on both (95 % ~ 2 sigma).
    dH = dR = 0.5 * ring_width
    g = (height - h_ref) / r_toe
    dg = g * math.hypot(dH / max(height - h_ref, 1e-12), dR / r_toe)
    hd_half = math.degrees(2.0 * dg / (1.0 + g * g))

    def _num(x):
        return None if x is None or not math.isfinite(x) else float(x)

    return {
        "angle_of_repose_deg": theta,
        "angle_of_repose_ci95": [theta - half, theta + half],
        "angle_of_repose_methods": {"cone_fit": theta, "height_diameter": hd,
                                    "sector_mean": _num(sec_mean)},
        "angle_of_repose_methods_ci95": {
            "cone_fit": [theta - half, theta + half],
            "height_diameter": [hd - hd_half, hd + hd_half],
            "sector_mean": None if not sec_half else [sec_mean - sec_half, sec_mean + sec_half],
        },
        "heap_height": height,
        "heap_height_ci95": [height - dH, height + dH],
        "heap_base_diameter": 2.0 * r_toe,
        "heap_base_diameter_ci95": [2.0 * (r_toe - dR), 2.0 * (r_toe + dR)],
        "reference_height": h_ref,
        "ring_width": ring_width,
        "axis_xy": list(axis_xy),
        "floor_z": float(floor_z),
        "n_grains": int(len(radii)),
        "n_surface_points": int(sel.sum()),
        "cone_fit": {"tan_angle": slope, "tan_angle_se": se, "dof": dof,
                     "ci95_fit_only": fit_ci, "ci95_half_width_fit": fit_half,
                     "ci95_half_width_sectors": sec_half,
                     "r_range": [r_min, r_max]},
        "sector_scatter_sd_deg": _num(sec_sd),
        "sectors": sectors,
        "profile": {"r": ring_r.tolist(), "h": prof.tolist()},
    }


def synthetic_cone(angle_deg, base_radius, grain_radius, seed=0, spread=0.3, floor_z=0.0):
    """Spheres filling a cone of given angle: a jittered simple-cubic lattice clipped to it.

    A lattice of spacing ``2 grain_radius`` (radii drawn in ``grain_radius * [1-spread/2,
    1+spread/2]``, centres jittered by 10 % of the spacing) keeps every sphere whose top lies
    under the cone surface ``z = (base_radius - r) tan(angle)``; a known answer for tests.

    >>> c, r = synthetic_cone(25.0, 0.05, 0.003)
    >>> bool(np.all(c[:, 2] + r <= (0.05 - np.hypot(c[:, 0], c[:, 1])) * np.tan(np.radians(25)) + 1e-12))
    True
    """
    rng = np.random.default_rng(seed)
    step = 2.0 * grain_radius
    t = math.tan(math.radians(angle_deg))
    height = base_radius * t
    xs = np.arange(-base_radius, base_radius + step, step)
    zs = np.arange(grain_radius, height + step, step)
    X, Y, Z = np.meshgrid(xs, xs, zs, indexing="ij")
    c = np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])
    c[:, :2] += rng.uniform(-0.1, 0.1, (len(c), 2)) * step
    r = grain_radius * rng.uniform(1 - spread / 2, 1 + spread / 2, len(c))
    c[:, 2] = np.maximum(c[:, 2], r)         # nothing below the floor
    inside = c[:, 2] + r <= (base_radius - np.hypot(c[:, 0], c[:, 1])) * t
    c = c[inside]
    c[:, 2] += floor_z
    return c, r[inside]


def lift_drag(drag, where="meta.yaml"):
    """The vessel's drag from meta.yaml ``repose.lift_drag`` (written by the lift since
    2026-12-24; {} for older runs): ``lift_drag_profile``, the grains' mean downward force on the
    rising cylinder over the grains' weight in each of the lift's ``bins`` equal parts of its
    distance, and the observable ``cylinder_drag_fraction``, its mean over the first
    DRAG_LIFT_SHARE (30 %) of the lift, where the whole column still fills the vessel. The drag is
    the wall friction at its limit (the wall slides past the grains): what a load cell under the
    lifting arm reads.

    >>> d = lift_drag({"bins": 10, "weight_n": 2.0, "samples": [2] * 10,
    ...                "sum_n": [0.8, 0.6, 0.4, 0.2, 0, 0, 0, 0, 0, 0]})
    >>> round(d["cylinder_drag_fraction"], 4), d["lift_drag_profile"][:2]
    (0.15, [0.2, 0.15])
    """
    if drag is None:
        return {}
    try:
        bins, w = int(drag["bins"]), float(drag["weight_n"])
        sums = np.asarray(drag["sum_n"], float)
        n = np.asarray(drag["samples"], float)
    except (KeyError, TypeError, ValueError) as exc:
        raise ScoriaInputError(f"{where}: bad 'repose.lift_drag' ({exc})") from None
    if bins < 1 or sums.shape != (bins,) or n.shape != (bins,) or not w > 0 or not np.isfinite(sums).all():
        raise ScoriaInputError(f"{where}: 'repose.lift_drag' needs 'bins' >= 1, 'sum_n' and 'samples' "
                               "of that length and a positive 'weight_n'")
    first = slice(0, max(1, int(round(DRAG_LIFT_SHARE * bins))))
    with np.errstate(invalid="ignore", divide="ignore"):
        profile = sums / n / w
    out = {"lift_drag_profile": [float(v) if np.isfinite(v) else None for v in profile]}
    if n[first].sum() > 0:
        out["cylinder_drag_fraction"] = float(sums[first].sum() / n[first].sum() / w)
    return out


#: The share of the lift (from its start) over which ``cylinder_drag_fraction`` is averaged.
DRAG_LIFT_SHARE = 0.3


def measure_run(run_dir, n_sectors=8, spheres=None):
    """Angle of repose of an exported repose run folder (``spheres.txt`` + ``meta.yaml``);
    ``spheres`` = ``(centres, radii)`` already read from its spheres.txt (else read here).

    The floor height is ``meta.repose.floor_z`` (else ``meta.domain.min[2]``, else the
    lowest sphere bottom); the axis is ``meta.repose.axis_xy`` (the cylinder axis) when
    present, else the heap's centroid. Returns :func:`angle_of_repose`'s dict plus ``name``,
    ``sample``, ``run_dir`` and the run's ``mu_f``/``mu_r``/``seed`` when meta.yaml has them.

    >>> res = measure_run("runs/repose_smoke")                 # doctest: +SKIP
    """
    import os
    from .io import read_meta, read_spheres
    run_dir = os.fspath(run_dir)
    if not os.path.isdir(run_dir):
        raise ScoriaInputError(f"{run_dir}: run folder not found")
    meta_path = os.path.join(run_dir, "meta.yaml")
    meta = read_meta(meta_path)
    check_heap(meta, meta_path)
    centres, radii = spheres if spheres is not None else read_spheres(os.path.join(run_dir, "spheres.txt"))
    rep = meta.get("repose") or {}
    if not isinstance(rep, dict):
        raise ScoriaInputError(f"{meta_path}: field 'repose' must be a mapping")
    try:
        if "floor_z" in rep:
            floor_z = float(rep["floor_z"])
        elif isinstance(meta.get("domain"), dict) and "min" in meta["domain"]:
            floor_z = float(meta["domain"]["min"][2])
        else:
            floor_z = float(np.min(centres[:, 2] - radii))
        axis = rep.get("axis_xy")
        axis = None if axis is None else (float(axis[0]), float(axis[1]))
    except (TypeError, ValueError, IndexError, KeyError) as exc:
        raise ScoriaInputError(f"{meta_path}: bad 'repose.floor_z', 'repose.axis_xy' or "
                               f"'domain.min': {exc}") from None
    if not all(math.isfinite(v) for v in (floor_z, *(axis or ()))):
        raise ScoriaInputError(f"{meta_path}: 'repose.floor_z' / 'repose.axis_xy' must be finite numbers")
    top = rep.get("fill_top")
    if isinstance(top, (int, float)) and math.isfinite(top):
        # a heap slumps from its column: a grain resting wholly above the settled column's top was
        # carried up by the lifted vessel (a plug jammed in it), and the heap is not the test's
        above = int(np.sum(centres[:, 2] - radii > top))
        if above:
            raise ScoriaInputError(f"{run_dir}: {above} of {len(radii)} grains rest above the filled "
                                   f"column's top (meta.yaml repose.fill_top = {top:.4g} m): they were "
                                   "carried up by the lifted vessel, so this is not a heap (rerun with "
                                   "another seed, or a wider vessel)")
    try:
        res = angle_of_repose(centres, radii, floor_z, axis, n_sectors=n_sectors)
    except ScoriaInputError as exc:
        raise ScoriaInputError(f"{run_dir}: {exc}") from None
    if isinstance(top, (int, float)) and math.isfinite(top) and top > floor_z:
        # the slump: how much of the filled column's height the heap kept after the lift
        res["fill_height"] = float(top - floor_z)
        res["height_retained"] = float(res["heap_height"] / (top - floor_z))
        res["column_stood"] = bool(res["height_retained"] >= COLUMN_STOOD)
    res.update(lift_drag(rep.get("lift_drag"), meta_path))
    res["name"] = str(meta.get("name") or os.path.basename(os.path.normpath(os.path.abspath(run_dir))))
    res["sample"] = meta.get("sample")
    res["run_dir"] = run_dir
    res["run"] = run_parameters(meta)
    return res


def draw_side_view(ax, x, z, r, color="sienna"):
    """Draw spheres as circles of their true radius (data units) in the x-z plane of ``ax``."""
    from matplotlib.collections import EllipseCollection
    d = 2.0 * np.asarray(r)
    ax.add_collection(EllipseCollection(d, d, np.zeros_like(d), units="xy", offsets=np.column_stack([x, z]),
                                        offset_transform=ax.transData, facecolors=color,
                                        edgecolors="none", alpha=0.6))


def plot_heap(centres, radii, res, path, title=""):
    """heap.png: side view of a heap (spheres projected on the x-z plane through the axis, at
    their true radius) with the measured surface profile (median ring heights, both sides) and the
    cone of the reported angle through the heap's mid-height profile point."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from .atomic import save_figure
    c = np.asarray(centres, float)
    r = np.asarray(radii, float)
    x = c[:, 0] - res["axis_xy"][0]
    z0 = res["floor_z"]
    xmax = float(np.max(np.abs(x) + r))
    ztop = float(np.max(c[:, 2] + r) - z0) * 1.15
    fig, ax = plt.subplots(figsize=(7, min(5.0, max(2.0, 6.0 * ztop / (2 * xmax) + 1.3))))
    draw_side_view(ax, x, c[:, 2] - z0, r)
    ring_r = np.asarray(res["profile"]["r"], float)
    prof = np.asarray(res["profile"]["h"], float)
    ok = np.isfinite(prof)
    for sign in (-1.0, 1.0):
        ax.plot(sign * ring_r[ok], prof[ok], "k.", ms=3, label="surface profile (median of sectors)" if sign > 0 else None)
    theta = res["angle_of_repose_deg"]
    r_toe = 0.5 * res["heap_base_diameter"]
    t = math.tan(math.radians(theta))
    rr = np.array([0.0, r_toe])
    for sign in (-1.0, 1.0):
        ax.plot(sign * rr, res["reference_height"] + (r_toe - rr) * t, "b-", lw=1,
                label=f"{theta:.1f} deg (reported angle) from the toe" if sign > 0 else None)
    ax.set_xlim(-xmax, xmax)
    ax.set_ylim(0.0, ztop)
    ax.set_aspect("equal")
    ax.axhline(0.0, color="k", lw=1)
    ax.set_xlabel("x - axis (m)")
    ax.set_ylabel("height above the floor (m)")
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title(title or f"heap side view: angle of repose {theta:.1f} deg", fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, dpi=120)
    plt.close(fig)


def check_heap(meta, meta_path):
    """Refuse a run whose meta.yaml says it is not a repose heap (``kind: specimen``).

    A folder without meta.yaml, or whose meta.yaml has no ``kind``, is measured as a heap
    (synthetic heaps have none); ``kind: repose`` is a heap; any other kind is refused, so a
    box of grains never gets an "angle of repose".
    """
    kind = meta.get("kind")
    if kind is not None and kind != "repose":
        raise ScoriaInputError(f"{meta_path}: field 'kind' is {kind!r}, not 'repose': this run is not a "
                               "heap, it has no angle of repose (use 'scoria analyze' for a specimen)")


def run_parameters(meta):
    """The (mu_f, mu_r, seed) a repose run was made with, from its meta.yaml dict.

    Looks for ``params.material.mu_f`` / ``mu_f``, ``effects.rolling_resistance.mu_r`` /
    ``params.effects.rolling_resistance.mu_r`` / ``params.material.mu_r`` / ``mu_r``, and
    ``seed``; missing values are None.
    """
    params = meta.get("params") or {}
    material = params.get("material") or {} if isinstance(params, dict) else {}
    effects = meta.get("effects") or (params.get("effects") if isinstance(params, dict) else None) or {}

    def first(*vals):
        for v in vals:
            if v is not None:
                return float(v)
        return None

    rr = effects.get("rolling_resistance") if isinstance(effects, dict) else None
    mu_r = first((rr or {}).get("mu_r") if isinstance(rr, dict) else None,
                 material.get("mu_r"), params.get("mu_r") if isinstance(params, dict) else None,
                 meta.get("mu_r"))
    if isinstance(effects, dict) and "rolling_resistance" not in effects and mu_r is None and effects:
        mu_r = 0.0                   # rolling resistance switched off: bare sliding friction
    mu_f = first(material.get("mu_f"), params.get("mu_f") if isinstance(params, dict) else None,
                 meta.get("mu_f"))
    seed = meta.get("seed")
    return {"mu_f": mu_f, "mu_r": mu_r, "seed": None if seed is None else int(seed)}
