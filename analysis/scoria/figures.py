"""Figures of the fabric measures (PNG), drawn from analysis dicts (the analysis.json content).

Each ``fig*`` function takes a list of results (one per sample/run, so two samples can share
a figure) and a path; it labels the axes with units and names the samples and runs.

* Fig 8: GSD, percent passing by mass against sieve size (mm), simulated vs target;
* Fig 9: porosity of the central cube against a / Dmax, MC 95 % CI and exact value;
* Fig 10: sigma_n against a / Dmax, eq. (3) and empirical (sub-cubes, 95 % CI);
* Fig 11: grains intercepted per unit area against height / Dmin, with the expected value;
* Fig 13: Gamma(alpha) against alpha (deg) with +-1 standard error, isotropic 1/2 line;
* Fig 14: F3V(p) against p / Dmax; Fig 14b: the intrusion curve against 1 - F3V(p).

With ``paper`` (:func:`scoria.paper.load_paper`) the paper's values are drawn as reference marks
(black, dash-dot): the sieve curve (Fig 8), n and the 12 Dmax cmc (Fig 9), the 10 Dmax beyond which
sigma_n no longer depends on a (Fig 10), the expected grains per area (Fig 11), the mean pore
sizes (Fig 14). Legends sit outside the axes, so they hide no data (:func:`hidden_points`).

>>> paths = draw_all([res], "out", paper=load_paper())          # doctest: +SKIP
"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import numpy as np  # noqa: E402

from .atomic import save_figure  # noqa: E402


def _label(res):
    return f"sample {res.get('sample') or '-'} / run {res.get('name')}"


def _title(results, what):
    return what + "\n" + "; ".join(_label(r) for r in results)


PAPER_STYLE = {"color": "k", "ls": "-.", "lw": 1.2}


def legend_outside(ax, below=False, **kwargs):
    """The legend of ``ax`` outside its frame (to the right, or ``below`` it when another panel is
    on the right), where it can hide no data point."""
    where = ({"loc": "upper center", "bbox_to_anchor": (0.5, -0.16)} if below else
             {"loc": "upper left", "bbox_to_anchor": (1.02, 1.0)})
    return ax.legend(borderaxespad=0.0, fontsize=kwargs.pop("fontsize", 7), **where, **kwargs)


def hidden_points(fig):
    """Data points of ``fig`` that a legend covers: a list of (axes index, artist label, x, y).

    Definition: a point is hidden when its display position lies inside the window extent of a
    legend of the figure and inside the frame of its axes (points clipped away are not data on
    show). Lines, markers and scatter/errorbar collections are checked.

    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> _ = ax.plot([0, 1, 2], [0, 1, 6], "o", label="data")
    >>> _ = ax.legend(loc="upper right")
    >>> [h[1:] for h in hidden_points(fig)]
    [('data', 2.0, 6.0)]
    >>> _ = legend_outside(ax)
    >>> hidden_points(fig)
    []
    >>> plt.close(fig)
    """
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    legends = [a.get_legend() for a in fig.axes if a.get_legend() is not None] + list(fig.legends)
    boxes = [lg.get_window_extent(renderer) for lg in legends]
    hidden = []
    for k, ax in enumerate(fig.axes):
        frame = ax.get_window_extent(renderer)
        items = [(ln.get_label(), ln.get_xydata(), ln.get_transform()) for ln in ax.lines]
        items += [(c.get_label(), c.get_offsets(), c.get_offset_transform()) for c in ax.collections
                  if len(c.get_offsets())]
        for label, xy, trans in items:
            xy = np.asarray(xy, float).reshape(-1, 2)
            disp = trans.transform(xy)
            for (x, y), (dx, dy) in zip(xy, disp):
                if not (np.isfinite(dx) and np.isfinite(dy) and frame.contains(dx, dy)):
                    continue
                if any(b.contains(dx, dy) for b in boxes):
                    hidden.append((k, label, float(x), float(y)))
    return hidden


def _finish(fig, ax, results, what, path, below=False):
    ax.set_title(_title(results, what), fontsize=9)
    ax.grid(True, alpha=0.3)
    legend_outside(ax, below=below)
    fig.tight_layout()
    save_figure(fig, path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path


def _paper(paper, name, sample, test="specimen"):
    """The paper's scalar ``name`` of ``sample`` (a number), or None."""
    entry = paper["scalars"].get((name, test, sample)) if paper else None
    return entry["value"] if entry else None


def _paper_ref(paper, *path):
    from .paper import ref_value
    return ref_value(paper, *path) if paper else None


def _floats(values):
    """A list from JSON as floats, null (not measured) as NaN, which matplotlib leaves out."""
    return np.array([np.nan if v is None else v for v in values], dtype=float)


def _samples(results):
    return list(dict.fromkeys(str(r.get("sample")) for r in results if r.get("sample")))


def _yerr(values, cis):
    """Asymmetric error bars [below, above] from 95 % intervals."""
    return [[v - ci[0] for v, ci in zip(values, cis)], [ci[1] - v for v, ci in zip(values, cis)]]


def _with_sensitivity(results):
    return [r for r in results if r.get("cmc_sensitivity")]


def fig8_gsd(results, path, paper=None):
    results = [r for r in results if "skipped" not in r.get("gsd", {"skipped": 1})]
    if not results:
        return None
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for r in results:
        g = r["gsd"]
        line, = ax.semilogx(g["sieve_mm"], g["passing_sim"], "o-", label=f"DEM {_label(r)}")
        if g.get("passing_sim_ci95"):
            ax.fill_between(g["sieve_mm"], g["passing_sim_ci95"][0], g["passing_sim_ci95"][1],
                            color=line.get_color(), alpha=0.2, label="DEM 95 % CI (grain bootstrap)")
        ax.semilogx(g["sieve_mm"], g["passing_target"], "s--", color=line.get_color(),
                    label=f"target after the profile's reduction {r.get('sample') or ''}")
    for sample in _samples(results):
        curve = paper["curves"].get(("gsd", "specimen", sample)) if paper else None
        if curve:
            ax.semilogx(curve["x"], curve["y"], marker="+", ms=6, **PAPER_STYLE,
                        label=f"paper {sample} (Table 1 / Fig. 1 sieve curve)")
    ax.set_xlabel("sieve opening (mm)")
    ax.set_ylabel("passing by mass (%)")
    ax.set_ylim(0, 100)
    return _finish(fig, ax, results, "Fig. 8: grain size distribution, simulated vs target", path)


def fig9_porosity(results, path, paper=None):
    results = _with_sensitivity(results)
    if not results:
        return None
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for r in results:
        s = r["cmc_sensitivity"]
        x, n = s["a_over_dmax"], s["porosity"]
        line = ax.errorbar(x, n, yerr=_yerr(n, s["porosity_ci95"]), fmt="o-", capsize=3, label=f"MC, 95 % CI: {_label(r)}")
        ax.plot(x, s["porosity_exact"], "x:", color=line[0].get_color(),
                label="exact sphere-cube volumes")
    for sample in _samples(results):
        n = _paper(paper, "porosity", sample)
        if n is not None:
            ax.axhline(n, **PAPER_STYLE, label=f"paper Table 2 {sample}: n = {n:g}")
    a = _paper_ref(paper, "specimen", "cmc_edge_over_dmax")
    if a:
        ax.axvline(a, color="k", ls=":", lw=1, label=f"paper's cmc a = {a:g} Dmax")
    ax.set_xlabel("cmc edge a / Dmax (-)")
    ax.set_ylabel("porosity n (-)")
    return _finish(fig, ax, results, "Fig. 9: porosity of the central cube vs its size", path)


def fig10_sigma(results, path, paper=None):
    results = _with_sensitivity(results)
    if not results:
        return None
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for r in results:
        s = r["cmc_sensitivity"]
        pts = [(x, v) for x, v in zip(s["a_over_dmax"], s["sigma_n_formula"]) if v is not None]
        line, = ax.semilogy(*zip(*pts), "o-", label=f"eq. (3): {_label(r)}") if pts else (None,)
        emp = [(x, v, ci) for x, v, ci in zip(s["a_over_dmax"], s["sigma_n_empirical"],
                                             s["sigma_n_empirical_ci95"]) if v is not None and v > 0]
        if emp:
            x, v, ci = zip(*emp)
            ax.errorbar(x, v, yerr=_yerr(v, ci), fmt="s--", capsize=3,
                        color=line.get_color() if line is not None else None,
                        label="empirical, sub-cubes (95 % CI)")
        if s.get("representative_a_over_dmax"):
            ax.axvline(s["representative_a_over_dmax"], color="grey", ls=":",
                       label=f"representative from a = {s['representative_a_over_dmax']:g} Dmax")
    a = _paper_ref(paper, "specimen", "sigma_n_negligible_above_over_dmax")
    if a:
        ax.axvline(a, **PAPER_STYLE, label=f"paper (Fig. 10): cmc size negligible beyond {a:g} Dmax")
    ax.set_xlabel("cmc edge a / Dmax (-)")
    ax.set_ylabel("standard deviation of local porosity sigma_n (-)")
    return _finish(fig, ax, results, "Fig. 10: sigma_n vs cmc size", path)


def fig11_homogeneity(results, path, paper=None):
    fig, ax = plt.subplots(figsize=(5, 5.5))
    for r in results:
        h = r["homogeneity"]
        line, = ax.plot(h["grains_per_area"], h["z_over_dmin"], "-", lw=1, label=_label(r))
        if h.get("expected_grains_per_area"):
            ax.axvline(h["expected_grains_per_area"], color=line.get_color(), ls="--",
                       label=f"expected N_V mean(D) = {h['expected_grains_per_area']:.3g} 1/m^2")
    for sample in _samples(results):
        v = _paper_ref(paper, "samples", sample, "expected_grains_per_area")
        if v:
            ax.axvline(v, **PAPER_STYLE, label=f"paper {sample} (section 4.2): expected {v:.3g} 1/m^2 (full GSD)")
    ax.set_xlabel("grains intercepted per unit area (1/m^2)")
    ax.set_ylabel("height above the floor z / Dmin (-)")
    return _finish(fig, ax, results, "Fig. 11: homogeneity (horizontal planes)", path)


def fig13_gamma(results, path, paper=None):
    fig = plt.figure(figsize=(10, 4.2))
    ax = fig.add_subplot(1, 2, 1)
    polar = fig.add_subplot(1, 2, 2, projection="polar")
    for r in results:
        g = r["gamma_alpha"]
        edges = g["alpha_edges_deg"]
        line, = ax.step(edges, list(g["gamma"]) + [g["gamma"][-1]], where="post",
                        label=f"{_label(r)} ({g['n_contacts']} contacts)")
        ax.errorbar(g["alpha_deg"], _floats(g["gamma"]), yerr=_floats(g["gamma_sigma"]), fmt="none",
                    ecolor=line.get_color(), capsize=2)
        polar.plot(np.radians(g["alpha_deg"]), g["gamma"], "o-", color=line.get_color(), ms=3)
    iso = _paper_ref(paper, "gamma_alpha_isotropic") or 0.5
    ax.axhline(iso, **PAPER_STYLE, label=f"isotropic Gamma = {iso:g} (paper section 4.3; the paper: "
                                          "contacts concentrate at the poles)")
    ax.set_xlabel("contact normal elevation alpha (deg)")
    ax.set_ylabel("Gamma(alpha) (-)")
    ax.set_xlim(-90, 90)
    theta = np.radians(np.linspace(-90, 90, 91))
    polar.plot(theta, np.full_like(theta, 0.5), "k--", lw=1)
    polar.set_thetamin(-90)
    polar.set_thetamax(90)
    polar.set_title("Gamma(alpha) (-) against alpha (polar; 0 deg = horizontal)", fontsize=8)
    return _finish(fig, ax, results, "Fig. 13: distribution of contact orientations", path, below=True)


def _dmax(r):
    return r.get("dmax") or (r["cmc_edge"] / r["cmc_edge_over_dmax"])


def fig14_psd(results, path, paper=None):
    """Fig. 14: F3V(p) of every run that has a PSD, against p / Dmax (log axis), with the
    bootstrap band when present, the mean pore size marked, and the paper's mean pore sizes."""
    have = [r for r in results if r.get("psd") and r["psd"].get("p")]
    if not have:
        return None
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for r in have:
        p = np.asarray(r["psd"]["p"], dtype=float) / _dmax(r)
        F = np.asarray(r["psd"]["F3V"], dtype=float)
        line, = ax.plot(p, F, label=_label(r))
        band = r["psd"].get("F3V_ci95")
        if band:
            lo, hi = np.asarray(band, dtype=float)          # [[lower...], [upper...]]
            ax.fill_between(p, lo, hi, color=line.get_color(), alpha=0.2, lw=0)
        if r.get("psd_mean_over_dmax"):
            ax.axvline(r["psd_mean_over_dmax"], color=line.get_color(), ls=":", lw=1,
                       label=f"mean pore size {r['psd_mean_over_dmax']:.3g} Dmax")
    for sample in _samples(have):
        v = _paper(paper, "psd_mean_over_dmax", sample)
        if v is not None:
            ax.axvline(v, **PAPER_STYLE, label=f"paper {sample} (section 4.4): mean {v:g} Dmax")
    ax.set_xscale("log")
    ax.set_xlabel("reference sphere diameter p / Dmax (-)")
    ax.set_ylabel("F3V(p) (-)")
    ax.set_ylim(0, 1)
    return _finish(fig, ax, have, "Fig. 14: pore size distribution F3V(p)", path)


def fig14b_intrusion(results, path, paper=None):
    """The intrusion curve (void volume fraction reachable from outside by a sphere of diameter p)
    against 1 - F3V(p) (volume fraction of pores that admit p), both against p / Dmax."""
    have = [r for r in results if (r.get("intrusion") or {}).get("p") and (r.get("psd") or {}).get("p")]
    if not have:
        return None
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for r in have:
        d = _dmax(r)
        line, = ax.plot(np.asarray(r["intrusion"]["p"], float) / d, r["intrusion"]["volume_fraction"],
                        "-", label=f"intrusion: {_label(r)}")
        ax.plot(np.asarray(r["psd"]["p"], float) / d, 1 - np.asarray(r["psd"]["F3V"], float), "--",
                color=line.get_color(), label="1 - F3V(p) (no access path needed)")
    ax.set_xscale("log")
    ax.set_xlabel("reference sphere diameter p / Dmax (-)")
    ax.set_ylabel("void volume fraction (-)")
    ax.set_ylim(0, 1)
    return _finish(fig, ax, have, "Section 4.4: intrusion curve (Purcell-like) vs 1 - F3V(p)", path)


FIGURES = [("fig08_gsd.png", fig8_gsd), ("fig09_porosity_vs_cmc.png", fig9_porosity),
           ("fig10_sigma_n_vs_cmc.png", fig10_sigma), ("fig11_homogeneity.png", fig11_homogeneity),
           ("fig13_gamma_alpha.png", fig13_gamma), ("fig14_psd.png", fig14_psd),
           ("fig14b_intrusion.png", fig14b_intrusion)]


def draw_all(results, out_dir, paper=None):
    """Draw every figure that the results support into ``out_dir``; returns the paths."""
    paths = []
    for name, fn in FIGURES:
        p = fn(results, os.path.join(out_dir, name), paper=paper)
        if p:
            paths.append(p)
    return paths
