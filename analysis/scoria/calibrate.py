"""Calibration of (mu_f, mu_r) to a measured angle of repose from a swept set of heaps.

Definitions
-----------
* A **sweep** is a folder holding one export folder per run (``<sweep>/<description>/`` with
  ``spheres.txt`` + ``meta.yaml``, as yade-batch writes them); each run's angle is measured by
  :func:`scoria.repose.measure_run` and its ``(mu_f, mu_r, seed)`` read from meta.yaml.
* A **cell** is one ``(mu_f, mu_r)`` pair; its angle is the mean over seeds, its noise
  ``sigma_cell`` the seed standard error (sd / sqrt(n)); a cell with one seed takes the pooled
  seed sd of the sweep, or, if no cell has two seeds, the measurement interval / 1.96.
* The **surface** ``AR(mu_f, mu_r)`` is a weighted least-squares polynomial (full quadratic
  when the cells span at least 3 values of each coefficient, else linear), weights
  ``1 / sigma_cell^2``. ``model_sigma`` is its residual standard error (deg) about the cell means
  (the cell noise when there are no degrees of freedom left).
* The **consistent set** is every ``(mu_f, mu_r)`` in the swept rectangle where
  ``|AR(mu_f, mu_r) - target| <= sqrt(sigma^2 + model_sigma^2)``.  Where the surface has a
  gradient with components along both axes, that set is a strip around a level curve, not a
  point: AR alone cannot separate mu_f and mu_r.

Example
-------
>>> cal = calibrate("runs/repose_sweep", target=31.0, sigma=1.0)      # doctest: +SKIP
>>> cal["closest_to_paper"]["mu_f"], cal["closest_to_paper"]["mu_r"]    # doctest: +SKIP
"""
import math
import os

import numpy as np

from .errors import ScoriaInputError
from .io import read_meta
from .repose import draw_side_view, measure_run
from .runs import find_run_folders

PAPER_CHOICE = (0.7, 0.6)      # mu_f, mu_r adopted by the paper (section 3)


def collect(sweep_dir, progress=None):
    """Measure every run of a sweep.

    Returns (runs, excluded): ``runs`` a list of dicts (``run_dir``, ``name``, ``profile``, ``mu_f``,
    ``mu_r``, ``seed``, ``angle_deg``, ``ci95``, ``height_diameter_deg``), ``excluded`` a list
    of ``{run_dir, reason}`` for heaps that could not be measured (e.g. flatter than a layer).
    A run whose meta.yaml lacks mu_f or mu_r is bad input (error naming the file).
    """
    from .progress import Progress
    folders = find_run_folders(sweep_dir)
    prog = progress if progress is not None else Progress(len(folders), "measuring heaps", "runs")
    runs, excluded = [], []
    for folder in folders:
        try:
            res = measure_run(folder)
        except ScoriaInputError as exc:
            if "spheres.txt:" in str(exc) or "meta.yaml:" in str(exc):
                raise
            excluded.append({"run_dir": folder, "reason": str(exc)})
            prog.update()
            continue
        par = res["run"]
        for key in ("mu_f", "mu_r"):
            if par[key] is None:
                raise ScoriaInputError(f"{os.path.join(folder, 'meta.yaml')}: no '{key}' "
                                       f"(looked in params.material, effects.rolling_resistance)")
        profile = read_meta(os.path.join(folder, "meta.yaml")).get("profile")
        runs.append({"run_dir": folder, "name": res["name"], "sample": res["sample"], "profile": profile,
                     "mu_f": par["mu_f"], "mu_r": par["mu_r"],
                     "seed": par["seed"], "angle_deg": res["angle_of_repose_deg"],
                     "ci95": res["angle_of_repose_ci95"],
                     "height_diameter_deg": res["angle_of_repose_methods"]["height_diameter"],
                     "heap_height": res["heap_height"], "heap_base_diameter": res["heap_base_diameter"]})
        prog.update()
    prog.done()
    if not runs:
        raise ScoriaInputError(f"{sweep_dir}: none of the {len(folders)} heaps could be measured: "
                               + "; ".join(e["reason"] for e in excluded[:3]))
    return runs, excluded


def group_cells(runs):
    """Cells (mu_f, mu_r) with the mean angle over seeds and its noise (see module doc)."""
    cells = {}
    for r in runs:
        cells.setdefault((round(r["mu_f"], 6), round(r["mu_r"], 6)), []).append(r)
    sds = [np.std([r["angle_deg"] for r in v], ddof=1) for v in cells.values() if len(v) >= 2]
    dof = sum(len(v) - 1 for v in cells.values() if len(v) >= 2)
    pooled = math.sqrt(sum((len(v) - 1) * np.var([r["angle_deg"] for r in v], ddof=1)
                           for v in cells.values() if len(v) >= 2) / dof) if dof else None
    out = []
    for (mf, mr), v in sorted(cells.items()):
        a = np.array([r["angle_deg"] for r in v])
        n = len(a)
        meas = float(np.mean([(r["ci95"][1] - r["ci95"][0]) / 2 / 1.96 for r in v]))
        if n >= 2:
            sd, source = float(np.std(a, ddof=1)), "seed scatter"
        elif pooled is not None:
            sd, source = pooled, "pooled seed scatter"
        else:
            sd, source = meas, "measurement CI (one seed)"
        # A seed sd of ~0 (identical heaps) would give an infinite weight: floor it at the
        # measurement's own resolution.
        sd = max(sd, meas, 1e-3)
        out.append({"mu_f": mf, "mu_r": mr, "n_seeds": n, "angle_deg": float(a.mean()),
                    "angle_sd": sd, "angle_sigma": sd / math.sqrt(n), "sigma_source": source,
                    "seeds": [r["seed"] for r in v], "angles": a.tolist(),
                    "run_dirs": [r["run_dir"] for r in v]})
    return out, (None if not sds else pooled)


def _design(mu_f, mu_r, degree):
    mu_f, mu_r = np.asarray(mu_f, float), np.asarray(mu_r, float)
    cols = [np.ones_like(mu_f), mu_f, mu_r]
    if degree == 2:
        cols += [mu_f ** 2, mu_f * mu_r, mu_r ** 2]
    return np.column_stack(cols)


class Surface:
    """Weighted polynomial ``AR(mu_f, mu_r)`` (deg) fitted to cells.

    Attributes: ``degree``, ``coef``, ``cov`` (coefficient covariance), ``model_sigma`` (deg),
    ``residuals`` (deg, cell mean - surface), ``dof``.

    >>> s = Surface([0.4, 0.8, 0.4, 0.8], [0.1, 0.1, 0.9, 0.9], [20, 24, 35, 39], [0.5] * 4)
    >>> round(float(s(0.6, 0.5)), 6)
    29.5
    """

    def __init__(self, mu_f, mu_r, angle, sigma):
        mu_f, mu_r = np.asarray(mu_f, float), np.asarray(mu_r, float)
        angle, sigma = np.asarray(angle, float), np.asarray(sigma, float)
        n_f, n_r = len(np.unique(mu_f)), len(np.unique(mu_r))
        self.degree = 2 if (n_f >= 3 and n_r >= 3 and len(angle) >= 7) else 1
        X = _design(mu_f, mu_r, self.degree)
        if len(angle) < X.shape[1] or np.linalg.matrix_rank(X) < X.shape[1]:
            raise ScoriaInputError(
                f"calibrate: {len(angle)} (mu_f, mu_r) cells do not determine a surface "
                f"(need at least 3 cells not on one line; have mu_f values {sorted(set(mu_f.tolist()))}, "
                f"mu_r values {sorted(set(mu_r.tolist()))})")
        w = 1.0 / sigma ** 2
        A = X * np.sqrt(w)[:, None]
        coef, *_ = np.linalg.lstsq(A, angle * np.sqrt(w), rcond=None)
        self.coef = coef
        self.residuals = angle - X @ coef
        self.dof = len(angle) - X.shape[1]
        if self.dof > 0:
            chi2 = float(np.sum(w * self.residuals ** 2))
            self.model_sigma = float(math.sqrt(np.sum(self.residuals ** 2) / self.dof))
            scale = max(chi2 / self.dof, 1.0)
        else:
            self.model_sigma = float(np.sqrt(np.mean(sigma ** 2)))
            scale = 1.0
        self.cov = np.linalg.inv(A.T @ A) * scale

    def __call__(self, mu_f, mu_r):
        mu_f, mu_r = np.broadcast_arrays(np.asarray(mu_f, float), np.asarray(mu_r, float))
        return (_design(mu_f.ravel(), mu_r.ravel(), self.degree) @ self.coef).reshape(mu_f.shape)

    def sd(self, mu_f, mu_r):
        """Standard deviation of the fitted surface at a point (from the coefficient covariance)."""
        mu_f, mu_r = np.broadcast_arrays(np.asarray(mu_f, float), np.asarray(mu_r, float))
        X = _design(mu_f.ravel(), mu_r.ravel(), self.degree)
        return np.sqrt(np.einsum("ij,jk,ik->i", X, self.cov, X)).reshape(mu_f.shape)

    def gradient(self, mu_f, mu_r, h=1e-4):
        """(dAR/dmu_f, dAR/dmu_r) in degrees per unit coefficient."""
        return (float((self(mu_f + h, mu_r) - self(mu_f - h, mu_r)) / (2 * h)),
                float((self(mu_f, mu_r + h) - self(mu_f, mu_r - h)) / (2 * h)))

    def formula(self):
        names = ["1", "mu_f", "mu_r", "mu_f^2", "mu_f mu_r", "mu_r^2"][:len(self.coef)]
        return "AR = " + " + ".join(f"{c:.3g} {n}" if n != "1" else f"{c:.3g}" for c, n in zip(self.coef, names))


def consistent_set(surface, target, sigma, f_range, r_range, n=81):
    """Grid of the swept rectangle and the mask where |AR - target| <= sqrt(sigma^2 + model_sigma^2)."""
    tol = math.hypot(sigma, surface.model_sigma)
    F, R = np.meshgrid(np.linspace(*f_range, n), np.linspace(*r_range, n), indexing="ij")
    AR = surface(F, R)
    return F, R, AR, np.abs(AR - target) <= tol, tol


def calibrate(sweep_dir, target, sigma, paper=PAPER_CHOICE, runs=None):
    """Collect a sweep, fit the surface and find the (mu_f, mu_r) consistent with ``target``.

    Parameters
    ----------
    sweep_dir : folder of run folders.  target : measured angle of repose (deg).
    sigma : its uncertainty (deg, one standard deviation).  paper : the reference pair.
    runs : optional pre-collected ``(runs, excluded)`` (from :func:`collect`).

    Returns the ``calibration.json`` dict (see docs/repose.md), with private keys
    ``_surface`` and ``_grid`` for plotting.
    """
    if not (sigma > 0 and math.isfinite(sigma)):
        raise ScoriaInputError(f"--sigma must be a positive number of degrees, got {sigma!r}")
    if not math.isfinite(target):
        raise ScoriaInputError(f"--target must be a number of degrees, got {target!r}")
    runs, excluded = runs if runs is not None else collect(sweep_dir)
    cells, pooled = group_cells(runs)
    f = np.array([c["mu_f"] for c in cells])
    r = np.array([c["mu_r"] for c in cells])
    surf = Surface(f, r, [c["angle_deg"] for c in cells], [c["angle_sigma"] for c in cells])
    for c, res in zip(cells, surf.residuals):
        c["surface_residual_deg"] = float(res)
    f_range, r_range = (float(f.min()), float(f.max())), (float(r.min()), float(r.max()))
    F, R, AR, ok, tol = consistent_set(surf, target, sigma, f_range, r_range)

    band = []
    for i in range(F.shape[0]):
        if ok[i].any():
            rr = R[i][ok[i]]
            band.append({"mu_f": float(F[i, 0]), "mu_r_min": float(rr.min()), "mu_r_max": float(rr.max())})
    pf, pr = paper
    ar_paper = float(surf(pf, pr))
    closest = None
    if ok.any():
        d = np.hypot(F - pf, R - pr)
        d[~ok] = np.inf
        i, j = np.unravel_index(int(np.argmin(d)), d.shape)
        gf, gr = surf.gradient(F[i, j], R[i, j])
        closest = {"mu_f": float(F[i, j]), "mu_r": float(R[i, j]),
                   "angle_deg": float(AR[i, j]), "angle_sd": float(surf.sd(F[i, j], R[i, j])),
                   "distance_to_paper": float(d[i, j]),
                   "dAR_dmu_f_deg": gf, "dAR_dmu_r_deg": gr}
    f_span = (band[-1]["mu_f"] - band[0]["mu_f"]) if band else 0.0
    frac = float(ok.mean())
    degenerate = bool(band) and f_span >= 0.5 * (f_range[1] - f_range[0])
    gpf, gpr = surf.gradient(pf, pr)
    span_f = abs(gpf) * (f_range[1] - f_range[0])
    span_r = abs(gpr) * (r_range[1] - r_range[0])
    trade = (f" along a level curve mu_r changes by {-gpf / gpr:+.2f} per unit of mu_f" if gpr != 0 else "")
    general = (f"At (0.7, 0.6) dAR/dmu_f = {gpf:.1f} and dAR/dmu_r = {gpr:.1f} deg per unit;{trade}. "
               f"Over the swept ranges AR changes by {span_f:.1f} deg with mu_f and {span_r:.1f} deg with "
               f"mu_r (tolerance {tol:.1f} deg)"
               + (": AR hardly depends on mu_f, so AR does not determine mu_f at all."
                  if span_f < tol else "."))
    if not band:
        statement = (f"No swept (mu_f, mu_r) gives AR = {target:g} +- {tol:.2f} deg: the target lies "
                     f"outside the swept range {float(AR.min()):.1f}-{float(AR.max()):.1f} deg. "
                     f"AR alone cannot separate mu_f and mu_r in any case: every AR is matched along a "
                     f"level curve (the map's contours), not at a point. " + general)
    else:
        statement = (
            f"AR alone cannot separate mu_f and mu_r: AR = {target:g} +- {tol:.2f} deg is matched along "
            f"a strip covering {100 * frac:.0f} % of the swept rectangle (mu_f {band[0]['mu_f']:.2f}-"
            f"{band[-1]['mu_f']:.2f}, mu_r {min(b['mu_r_min'] for b in band):.2f}-"
            f"{max(b['mu_r_max'] for b in band):.2f}), not at a point; a second measurement "
            f"(e.g. porosity or a shear test) is needed to pick one pair on it. " + general)
    out = {
        "target_deg": float(target), "target_sigma_deg": float(sigma),
        "tolerance_deg": tol, "model_sigma_deg": surf.model_sigma,
        "pooled_seed_sd_deg": pooled,
        "surface": {"kind": f"weighted polynomial, degree {surf.degree}", "formula": surf.formula(),
                    "coefficients": surf.coef.tolist(), "dof": surf.dof,
                    "residual_standard_error_deg": surf.model_sigma,
                    "max_abs_residual_deg": float(np.max(np.abs(surf.residuals)))},
        "swept": {"mu_f": sorted(set(f.tolist())), "mu_r": sorted(set(r.tolist()))},
        "cells": cells, "runs": runs, "excluded": excluded,
        "consistent_band": band, "consistent_fraction": frac, "degenerate": degenerate,
        "paper_choice": {"mu_f": pf, "mu_r": pr, "angle_deg": ar_paper,
                         "angle_sd": float(surf.sd(pf, pr)),
                         "dAR_dmu_f_deg": gpf, "dAR_dmu_r_deg": gpr,
                         "consistent": bool(abs(ar_paper - target) <= tol)},
        "closest_to_paper": closest,
        "statement": statement,
        "_surface": surf, "_grid": (F, R, AR, ok),
    }
    return out


def plot_figure7(cal, path, title=""):
    """AR vs mu_r for each mu_f (cell means, error bars 95 % seed interval) with the surface."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from .atomic import save_figure
    from .figures import legend_outside
    surf = cal["_surface"]
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    mus_f = cal["swept"]["mu_f"]
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(mus_f)))
    rr = np.linspace(min(cal["swept"]["mu_r"]), max(cal["swept"]["mu_r"]), 100)
    for mf, col in zip(mus_f, colors):
        cs = [c for c in cal["cells"] if c["mu_f"] == mf]
        x = [c["mu_r"] for c in cs]
        y = [c["angle_deg"] for c in cs]
        e = [1.96 * c["angle_sigma"] for c in cs]
        ax.errorbar(x, y, yerr=e, fmt="o", color=col, capsize=3, label=f"mu_f = {mf:g}")
        ax.plot(rr, surf(np.full_like(rr, mf), rr), "-", color=col, lw=1, alpha=0.7)
    t, tol = cal["target_deg"], cal["tolerance_deg"]
    ax.axhspan(t - tol, t + tol, color="0.85", zorder=0, label=f"target {t:g} +- {tol:.1f} deg")
    ax.set_xlabel("rolling resistance coefficient mu_r (-)")
    ax.set_ylabel("angle of repose (deg)")
    ax.set_title(title or "Figure 7: angle of repose vs mu_r (mean of seeds, 95 % CI; lines: fitted surface)",
                 fontsize=9)
    legend_outside(ax, fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, dpi=130, bbox_inches="tight")
    plt.close(fig)


def plot_map(cal, path, title=""):
    """The mu_f-mu_r map: AR contours, the consistent band, sweep cells, paper and closest pair."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from .atomic import save_figure
    from .figures import legend_outside
    F, R, AR, ok = cal["_grid"]
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    cs = ax.contour(F, R, AR, levels=12, colors="0.4", linewidths=0.7)
    ax.clabel(cs, fmt="%.0f", fontsize=7)
    ax.contourf(F, R, ok.astype(float), levels=[0.5, 1.5], colors=["tab:orange"], alpha=0.35)
    ax.contour(F, R, AR, levels=[cal["target_deg"]], colors="tab:red", linewidths=1.5)
    ax.plot([c["mu_f"] for c in cal["cells"]], [c["mu_r"] for c in cal["cells"]], "k.", label="swept cells")
    p = cal["paper_choice"]
    ax.plot(p["mu_f"], p["mu_r"], "r*", ms=12, label=f"paper (0.7, 0.6): {p['angle_deg']:.1f} deg")
    if cal["closest_to_paper"]:
        c = cal["closest_to_paper"]
        ax.plot(c["mu_f"], c["mu_r"], "bs", mfc="none", ms=9,
                label=f"closest consistent ({c['mu_f']:.2f}, {c['mu_r']:.2f})")
    ax.plot([], [], color="tab:orange", lw=8, alpha=0.35,
            label=f"consistent: |AR - {cal['target_deg']:g}| <= {cal['tolerance_deg']:.1f} deg")
    ax.set_xlabel("sliding friction coefficient mu_f (-)")
    ax.set_ylabel("rolling resistance coefficient mu_r (-)")
    ax.margins(0.03)
    ax.set_title(title or "fitted AR(mu_f, mu_r) (deg): the consistent set is a strip, not a point\n"
                          "(AR alone cannot separate mu_f and mu_r)", fontsize=8)
    legend_outside(ax)
    fig.tight_layout()
    save_figure(fig, path, dpi=130, bbox_inches="tight")
    plt.close(fig)


def plot_figure6(cal, path, max_cols=9, title=""):
    """Heaps side by side (x-z projection of the exported spheres), one per cell (first seed)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from .atomic import save_figure
    from .io import read_spheres
    mus_f = cal["swept"]["mu_f"]
    mus_r = cal["swept"]["mu_r"][:max_cols]
    fig, axes = plt.subplots(len(mus_f), len(mus_r), figsize=(1.9 * len(mus_r) + 0.6, 1.3 * len(mus_f) + 0.8),
                             squeeze=False, sharex=True, sharey=True)
    by = {(c["mu_f"], c["mu_r"]): c for c in cal["cells"]}
    xmax = zmax = 0.0
    for i, mf in enumerate(mus_f):
        for j, mr in enumerate(mus_r):
            ax = axes[i][j]
            ax.set_aspect("equal")
            cell = by.get((mf, mr))
            if cell is None:
                ax.text(0.5, 0.5, "not run", transform=ax.transAxes, ha="center", fontsize=7)
            else:
                c, r = read_spheres(os.path.join(cell["run_dirs"][0], "spheres.txt"))
                x0 = float(np.median(c[:, 0]))
                draw_side_view(ax, c[:, 0] - x0, c[:, 2], r)
                ax.set_title(f"{cell['angle_deg']:.1f} deg", fontsize=7)
                xmax = max(xmax, float(np.max(np.abs(c[:, 0] - x0) + r)))
                zmax = max(zmax, float(np.max(c[:, 2] + r)))
            if i == len(mus_f) - 1:
                ax.set_xlabel(f"mu_r = {mr:g}\nx (m)", fontsize=7)
            if j == 0:
                ax.set_ylabel(f"mu_f = {mf:g}\nz (m)", fontsize=7)
            ax.tick_params(labelsize=6)
    zmin = min(float(cal["runs"][0].get("floor_z", 0.0)), 0.0)
    axes[0][0].set_xlim(-xmax, xmax)
    axes[0][0].set_ylim(zmin, zmax * 1.05)
    fig.suptitle(title or "Figure 6: heaps (side view of the exported spheres, first seed of each cell)", fontsize=9)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)


def public(cal):
    """The JSON-serialisable part of a :func:`calibrate` result."""
    return {k: v for k, v in cal.items() if not k.startswith("_")}
