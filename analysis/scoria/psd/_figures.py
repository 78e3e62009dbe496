"""Figures of the pore size distribution (paper Fig. 14-16).

* ``psd_F3V.png``: F3V(p) with its bootstrap 95 % band and the intrusion curve 1 - V(p);
* ``psd_f3V.png``: the density f3V(p) (1/mm);
* ``psd_gsd.png``: PSD and GSD on one size axis (mm, log): percent finer of the pores
  (100 F3V) and percent passing of the grains, from the spheres and from meta.yaml's
  ``gsd_target`` when present.

Each figure names the run (``label``) and the number of void points.
"""
import os

import numpy as np

from ..atomic import save_figure


def _fig():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt.subplots(figsize=(6.4, 4.4))


def draw_psd_figures(res, packing, out_dir, label):
    """Write the three PSD figures into ``out_dir``; return their file names."""
    import matplotlib.pyplot as plt
    os.makedirs(out_dir, exist_ok=True)
    p_mm = np.asarray(res["psd"]["p"]) * 1e3
    F = np.asarray(res["psd"]["F3V"])
    lo, hi = (np.asarray(v) for v in res["psd"]["F3V_ci95"])
    V = np.asarray(res["intrusion"]["volume_fraction"])
    sub = f"{label}, {res['psd_n_void_points']} void points"
    names = []

    fig, ax = _fig()
    ax.fill_between(p_mm, lo, hi, color="C0", alpha=0.3, label="95 % bootstrap band")
    ax.plot(p_mm, F, "C0", label="F3V(p): inaccessible fraction")
    ax.plot(p_mm, 1 - V, "C3--", label="1 - intrusion(p) (mercury from outside the cmc)")
    ax.set_xlabel("pore diameter p (mm)")
    ax.set_ylabel("fraction of the void volume (-)")
    ax.set_title(f"Pore size distribution F3V(p)\n{sub}", fontsize=10)
    ax.set_ylim(0, 1.02)
    ax.legend(fontsize=8)
    save_figure(fig, os.path.join(out_dir, "psd_F3V.png"), dpi=120)
    plt.close(fig)
    names.append("psd_F3V.png")

    fig, ax = _fig()
    ax.plot(p_mm, np.asarray(res["psd"]["f3V"]) * 1e-3, "C0")
    ax.set_xlabel("pore diameter p (mm)")
    ax.set_ylabel("f3V(p) = dF3V/dp (1/mm)")
    ax.set_title(f"Pore size density f3V(p)\n{sub}", fontsize=10)
    save_figure(fig, os.path.join(out_dir, "psd_f3V.png"), dpi=120)
    plt.close(fig)
    names.append("psd_f3V.png")

    fig, ax = _fig()
    d_mm = np.sort(2e3 * np.asarray(packing.radii))
    m = np.cumsum(d_mm ** 3)
    ax.plot(d_mm, 100 * m / m[-1], "C2", label="GSD of the spheres (mass passing)")
    tgt = (getattr(packing, "meta", None) or {}).get("gsd_target") or {}
    if tgt.get("sieve_mm") and tgt.get("passing_percent"):
        ax.plot(tgt["sieve_mm"], tgt["passing_percent"], "ks--", ms=4, label="GSD target (meta.yaml)")
    ok = p_mm > 0
    ax.plot(p_mm[ok], 100 * F[ok], "C0", label="PSD: 100 F3V(p) (pore volume finer)")
    ax.set_xscale("log")
    ax.set_xlabel("size: grain diameter D or pore diameter p (mm)")
    ax.set_ylabel("percent finer (%)")
    ax.set_ylim(0, 102)
    ax.set_title(f"PSD and GSD\n{sub}", fontsize=10)
    ax.legend(fontsize=8)
    save_figure(fig, os.path.join(out_dir, "psd_gsd.png"), dpi=120)
    plt.close(fig)
    names.append("psd_gsd.png")
    return names
