"""Compare simulated runs with measurements: normalised residuals and chi^2 per degree of freedom.

For each measured observable (see :mod:`scoria.measurements`) the runs of the same test and sample
give a simulated value: the mean over the runs, with the seed-to-seed standard error when several
runs are given, else the run's own Monte Carlo sigma. The normalised residual of point j is

    r_j = (sim_j - meas_j) / sqrt(sigma_meas_j^2 + sigma_sim_j^2)

When a sigma is itself estimated (the simulated seed scatter of n runs: n - 1 dof; a measured
sigma with ``sigma_dof``), r_j follows Student's t, not a normal law: its Welch-Satterthwaite
dof is nu_j = (s_m^2 + s_s^2)^2 / (s_m^4 / dof_m + s_s^4 / dof_s), and the residual reported
and summed is the normal quantile of the same tail probability, z_j = Phi^-1(F_t(r_j; nu_j))
(|z_j| <= |r_j|; ``residual_raw`` keeps r_j). Plugging 2-3 runs' sds in as exact failed
consistent models several times the nominal rate (tests/analysis/test_compare.py). Then
chi^2 = sum z_j^2 over all points, dof = number of points, p = P(chi^2_dof > chi^2).
The model *fails* when p < ``P_FAIL`` (0.01). Curves are interpolated onto the measured x and
the stretches where |r| > 2 are reported ("gamma_alpha under-predicted for alpha_deg in [60, 90]").

>>> obs = [{"name": "porosity", "test": "specimen", "sample": "s1", "value": 0.39, "sigma": 0.01}]
>>> runs = [{"id": "a", "kind": "specimen", "sample": "s1", "values": {"porosity": 0.41},
...          "sigmas": {"porosity": 0.0}, "effects": {}}]
>>> round(compare(obs, runs)["chi2"], 6)
4.0
"""
import datetime
import json
import os

import numpy as np
from scipy import stats

from .measurements import MIN_SD_RUNS, satterthwaite_dof, sd_ratio_range
from .observables import CURVES, key_label, observable_key, simulated_statistic
from .runs import group_by_test

#: p-value below which a model is declared inconsistent with the measurements.
P_FAIL = 0.01
#: |r| above which a curve point counts as misfit when localising.
R_LOCAL = 2.0
def p_value(chi2, dof):
    """Probability that chi^2 with ``dof`` degrees of freedom exceeds ``chi2`` (1 if dof <= 0)."""
    return float(stats.chi2.sf(chi2, dof)) if dof > 0 else 1.0


def t_calibrated(r, var_meas, dof_meas, var_sim, dof_sim):
    """Normal-equivalent residuals and the Welch-Satterthwaite dof of their denominator.

    ``r = (sim - meas) / sqrt(var_meas + var_sim)`` with each variance estimated on its ``dof``
    (``inf`` for a sigma taken as exact). Returns ``(z, nu)``: ``z`` has the tail probability of
    ``r`` under Student's t with ``nu`` dof, as a standard normal deviate (``z = r`` where ``nu``
    is infinite). Arrays broadcast.

    >>> z, nu = t_calibrated(3.0, 0.0, float("inf"), 1.0, 1)   # t_1 (Cauchy): P(T > 3) = 0.102
    >>> round(float(nu), 3), round(float(z), 3)
    (1.0, 1.268)
    >>> [round(float(v), 3) for v in t_calibrated(2.0, 1.0, float("inf"), 1.0, float("inf"))]
    [2.0, inf]
    """
    nu = satterthwaite_dof(var_meas, dof_meas, var_sim, dof_sim)
    r, nu = np.broadcast_arrays(np.asarray(r, float), nu)
    z = r.astype(float).copy()
    finite = np.isfinite(nu)
    if finite.any():
        tail = stats.t.sf(np.abs(r[finite]), nu[finite])
        # beyond ~1e-300 the tail underflows: keep r there (such a point fails either way)
        zz = np.where(tail > 1e-300, stats.norm.isf(np.maximum(tail, 1e-300)), np.abs(r[finite]))
        z[finite] = np.sign(r[finite]) * zz
    return (z, nu) if z.ndim else (float(z), float(nu))


def effects_label(effects):
    """Short label of an effect set, e.g. ``'rolling_resistance(mu_r=0.6) + cohesion(strength=200)'``."""
    if not effects:
        return "bare linear contact"
    parts = []
    for name, p in effects.items():
        args = ", ".join(f"{k}={v:g}" if isinstance(v, (int, float)) else f"{k}={v}"
                         for k, v in (p or {}).items())
        parts.append(f"{name}({args})")
    return " + ".join(parts)


def model_label(effects, params=None):
    """:func:`effects_label` plus the model choices outside the effects that a run's params make
    (today the specimen preparation when it is not plain gravity deposition), so a history shows
    a preparation change as a change of model.

    >>> model_label({}, {"preparation": {"method": "fill_then_switch", "fill_mu_f": 0.15, "fill_mu_r": 0.0}})
    'bare linear contact + preparation fill_then_switch(fill_mu_f=0.15, fill_mu_r=0)'
    """
    label = effects_label(effects)
    prep = (params or {}).get("preparation") if isinstance(params, dict) else None
    if isinstance(prep, dict) and prep.get("method") not in (None, "gravity"):
        args = ", ".join(f"{k}={prep[k]:g}" for k in sorted(prep) if k.startswith(prep["method"].split("_")[0] + "_")
                         and isinstance(prep[k], (int, float)))
        label += f" + preparation {prep['method']}" + (f"({args})" if args else "")
    return label


def record_label(record):
    """The model label of a history record, rebuilt from its effects and params when it has them
    (records written before the label showed the preparation get it too)."""
    if "effects" in record:
        return model_label(record.get("effects") or {}, record.get("params"))
    return record.get("label", "")


def _localise(name, x, r, x_units):
    """Sentences naming the stretches of a curve where |r| > R_LOCAL."""
    xk = CURVES[name][0]
    out, start = [], None
    sign = np.sign(r) * (np.abs(r) > R_LOCAL)
    for j in range(len(r) + 1):
        s = sign[j] if j < len(r) else 0
        if start is not None and s != sign[start]:
            lo, hi = x[start], x[j - 1]
            word = "over-predicted" if sign[start] > 0 else "under-predicted"
            worst = np.max(np.abs(r[start:j]))
            out.append(f"{name} {word} for {xk} in [{lo:g}, {hi:g}] {x_units} "
                       f"({j - start} point(s), worst |r| = {worst:.1f})")
            start = None
        if start is None and s != 0:
            start = j
    return out


def simulated_points(obs, group):
    """Measured and simulated points of one observable for the runs ``group`` of its test and sample.

    Returns a dict of arrays ``x`` (None for scalars), ``meas``, ``sigma_meas``, ``sim`` (mean
    over the runs, interpolated onto the measured x), ``sigma_sim`` (uncertainty of that mean),
    ``scatter`` (one run's seed-to-seed sigma), ``dof_meas`` (the measured sigma's ``sigma_dof``,
    inf when not given), ``n_runs`` and ``note``; or a string saying why
    there is no simulation counterpart.
    """
    key = observable_key(obs)
    stats_ = simulated_statistic(group, obs["name"]) if group else None
    if stats_ is None:
        return (f"no {obs['test']} run of {obs['sample']}" if not group
                else f"the {obs['test']} runs of {obs['sample']} do not produce {obs['name']}")
    x_sim, mean, scatter, sig_mean = stats_
    n_runs = len([r for r in group if obs["name"] in r["values"]])
    note = ""
    if x_sim is None:
        return {"x": None, "meas": np.array([obs["value"]]), "sigma_meas": np.array([obs["sigma"]]),
                "dof_meas": np.array([float(obs.get("sigma_dof", np.inf))]),
                "sim": np.array([mean]), "sigma_sim": np.array([sig_mean]),
                "scatter": np.array([scatter]), "n_runs": n_runs, "note": note}
    x = np.asarray(obs["x"], float)
    inside = (x >= x_sim.min()) & (x <= x_sim.max())
    if not inside.any():
        return "the simulated curve does not cover the measured x range"
    if not inside.all():
        note = (f"{key_label(key)}: {int((~inside).sum())} measured point(s) outside the "
                "simulated x range are not compared")
    x = x[inside]

    def on_x(v):
        return np.interp(x, x_sim, np.broadcast_to(np.asarray(v, float), x_sim.shape))
    return {"x": x, "meas": np.asarray(obs["y"], float)[inside],
            "sigma_meas": np.asarray(obs["sigma"], float)[inside], "sim": on_x(mean),
            "dof_meas": np.broadcast_to(np.asarray(obs.get("sigma_dof", np.inf), float), inside.shape)[inside],
            "sigma_sim": on_x(sig_mean), "scatter": on_x(scatter), "n_runs": n_runs, "note": note}


def compare(observables, runs):
    """Residuals of ``runs`` against ``observables`` (both as loaded by this package).

    Returns a dict with ``rows`` (one per observable with a counterpart: measured, simulated,
    sigmas, residuals, chi2), ``missing`` (observables with no simulation counterpart, with the
    reason), ``unmeasured`` (observables the runs produce that were not measured), ``chi2``,
    ``dof``, ``chi2_per_dof``, ``p_value``, ``fails`` and ``localisation`` sentences.
    """
    groups = group_by_test(runs)
    rows, missing, notes = [], [], []
    for obs in observables:
        key = observable_key(obs)
        group = groups.get((obs["test"], obs["sample"]))
        pts = simulated_points(obs, group)
        if isinstance(pts, str):
            missing.append({"observable": key_label(key), "reason": pts})
            continue
        if pts["note"]:
            notes.append(pts["note"])
        x, meas, sm, sim, ss, n_runs = (pts[k] for k in ("x", "meas", "sigma_meas", "sim", "sigma_sim", "n_runs"))
        source = "seed-to-seed standard error" if n_runs >= 2 else "Monte Carlo sigma of the run"
        raw = (sim - meas) / np.sqrt(sm ** 2 + ss ** 2)
        r, nu = t_calibrated(raw, sm ** 2, pts["dof_meas"], ss ** 2, n_runs - 1 if n_runs >= 2 else np.inf)
        r, nu = np.atleast_1d(r), np.atleast_1d(nu)
        nu_out = [float(v) if np.isfinite(v) else None for v in nu]
        row = {"observable": key_label(key), "key": list(key), "name": obs["name"],
               "units": obs.get("units", ""), "kind": obs.get("kind"), "n_runs": n_runs,
               "runs": [rr["id"] for rr in group if obs["name"] in rr["values"]],
               "sim_sigma_source": source, "chi2": float(np.sum(r ** 2)), "n_points": int(r.size)}
        if x is None:
            row.update(measured=float(meas[0]), sigma_meas=float(sm[0]), simulated=float(sim[0]),
                       sigma_sim=float(ss[0]), residual=float(r[0]), residual_raw=float(raw[0]),
                       residual_dof=nu_out[0])
        else:
            row.update(x=x.tolist(), x_units=obs.get("x_units", CURVES[obs["name"]][2]),
                       measured=meas.tolist(), sigma_meas=sm.tolist(), simulated=sim.tolist(),
                       sigma_sim=ss.tolist(), residual=r.tolist(), residual_raw=raw.tolist(),
                       residual_dof=nu_out,
                       localisation=_localise(obs["name"], x, r, obs.get("x_units", CURVES[obs["name"]][2])))
        rows.append(row)
    few = sorted({(r["key"][1], r["key"][2], r["n_runs"]) for r in rows if 2 <= r["n_runs"] < MIN_SD_RUNS})
    for test, sample, n in few:
        lo, hi = sd_ratio_range(n)
        notes.append(f"{test} {sample}: the simulated sigmas are the seed scatter of {n} runs ({n - 1} dof; "
                     f"90 % of such sds lie within {lo:.2f}-{hi:.2f} x the true one): the residuals are "
                     f"taken as Student's t (residual_dof), so a misfit must be larger to show: give "
                     f"{MIN_SD_RUNS} or more seeds")
    measured_keys = {tuple(r["key"]) for r in rows}
    unmeasured = sorted({key_label((name, k[0], k[1])) for k, g in groups.items()
                         for rr in g for name in rr["values"] if (name, k[0], k[1]) not in measured_keys})
    chi2 = float(sum(r["chi2"] for r in rows))
    dof = int(sum(r["n_points"] for r in rows))
    p = p_value(chi2, dof)
    effect_sets = {json.dumps(r["effects"], sort_keys=True) for r in runs}
    if len(effect_sets) > 1:
        notes.append("the runs do not all have the same effects: "
                     + "; ".join(effects_label(json.loads(e)) for e in sorted(effect_sets)))
    return {"rows": rows, "missing": missing, "unmeasured": unmeasured, "notes": notes,
            "chi2": chi2, "dof": dof, "chi2_per_dof": chi2 / dof if dof else float("nan"),
            "p_value": p, "fails": bool(dof and p < P_FAIL),
            "localisation": [s for r in rows for s in r.get("localisation", [])],
            "effects": runs[0]["effects"] if runs else {}, "runs": [r["id"] for r in runs]}


def residual_figure(result, path, title=""):
    """Normalised residuals of every compared point against the +-1 and +-2 sigma bands."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from .atomic import save_figure
    from .figures import legend_outside
    fig, ax = plt.subplots(figsize=(max(6.0, 1.4 * len(result["rows"]) + 3), 4.2))
    ax.axhspan(-2, 2, color="0.9", label="±2σ (measurement ⊕ simulation)")
    ax.axhspan(-1, 1, color="0.8", label="±1σ")
    ax.axhline(0, color="k", lw=0.8)
    labels = []
    for i, r in enumerate(result["rows"]):
        rr = np.atleast_1d(np.asarray(r["residual"], float))
        xs = i + (np.linspace(-0.3, 0.3, rr.size) if rr.size > 1 else np.zeros(1))
        ax.plot(xs, rr, "o-" if rr.size > 1 else "o", ms=5)
        labels.append(r["observable"].replace(" [", "\n["))
    ax.set_xticks(range(len(labels)))
    ax.set_xticklabels(labels, fontsize=7)
    ax.set_xlim(-0.6, len(labels) - 0.4)            # the first and last points off the frame's edge
    ax.set_ylabel("normalised residual (sim − meas)/σ  [1]")
    ax.set_xlabel("observable [test sample] (curves: points left to right = increasing x)")
    ax.set_title((title + "\n" if title else "") + f"{effects_label(result['effects'])}: "
                 f"χ²/dof = {result['chi2_per_dof']:.3g} (p = {result['p_value']:.2g}); "
                 f"runs {', '.join(result['runs'][:4])}{' …' if len(result['runs']) > 4 else ''}",
                 fontsize=8)
    legend_outside(ax)                              # outside the frame: it hides no point
    fig.tight_layout()
    save_figure(fig, path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def history_record(result, runs, measurements_path):
    """One history line: date, measurements, effects (with parameters), params, chi^2, residuals, runs."""
    return {
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "measurements": os.path.abspath(measurements_path) if measurements_path else "",
        "effects": result["effects"], "label": model_label(result["effects"], runs[0]["params"] if runs else None),
        "params": runs[0]["params"] if runs else {},
        "runs": result["runs"], "run_dirs": [r["dir"] for r in runs],
        "profiles": {r["id"]: r.get("profile") for r in runs},
        "chi2": result["chi2"], "dof": result["dof"],
        "chi2_per_dof": result["chi2_per_dof"] if result["dof"] else None,
        "p_value": result["p_value"],
        "residuals": {r["observable"]: r["residual"] for r in result["rows"]},
        "missing": [m["observable"] for m in result["missing"]],
    }


def append_history(path, record):
    """Append one JSON line to the history file (one complete line per write; never rewrites)."""
    line = json.dumps(record, allow_nan=False, default=float) + "\n"
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    with open(path, "a", encoding="utf-8") as fh:
        fh.write(line)
