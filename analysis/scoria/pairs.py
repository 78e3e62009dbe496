"""Two candidate changes at once: the additive pair fit of the model-error loop.

Definition. The plan measures each candidate's fingerprint alone, from the baseline. When no
single change explains the misfit (or one explains only part of it), two changes together may.
With the one-at-a-time response models f_a(s), f_b(t) (scoria.diagnose.ResponseModel) and the
baseline mean m0, the pair's prediction is additive:

    f_ab(s, t) = f_a(s) + f_b(t) - m0,      variance v_a(s) + v_b(t)

(bands add the same way: [lo_a + lo_b - m0, hi_a + hi_b - m0]). The fit minimises
chi2_ab(s, t) = sum_j (clip(m_j, lo, hi) - m_j)^2 / (sigma_j^2 + v_a + v_b) on the grid of both
candidates' searched strengths (scoria.diagnose.search_grid); a pair is *acceptable* when
P(chi^2_{J-2} > chi2_ab) >= P_ACCEPT (J measured points, two fitted strengths), so pairs need J >= 3.
Each strength's intervals are those of its profile chi2 (minimised over the other strength):
Delta chi2 <= 1 (1 sigma) and <= 4 (95 %).

The additivity is an assumption, not a measurement: the two changes were never run together, and
one can switch the other off (a specimen deposited with a low fill friction is the same whatever
the study's rolling resistance). So a pair is a proposal for the loop's next run: rerun with both
changes and compare; the rerun's chi2 is the verdict.

Verdicts (``pair_verdict``): ``pair`` when the best pair is acceptable, beats the best single
change by more than DCHI2_DECISIVE (the second strength earns its keep) and no other acceptable
pair is within DCHI2_DECISIVE of it; ``pairs_cannot_tell_apart`` when another one is;
``no_pair`` when no acceptable pair beats the best single change that way.

>>> import numpy as np
>>> from scoria.diagnose import diagnose_arrays
>>> rng = np.random.default_rng(1)
>>> resp = {"A": np.array([1.0, 0.0, 2.0, 0.5]), "B": np.array([0.0, 1.0, -1.0, 1.0])}
>>> base = rng.normal(0, 0.05, (4, 4))
>>> runs = {c: [(s, s * r + rng.normal(0, 0.05, 4)) for s in (1.0, 2.0) for _ in range(3)]
...         for c, r in resp.items()}
>>> truth = 1.5 * resp["A"] + 0.8 * resp["B"]
>>> res = diagnose_arrays(truth, np.full(4, 0.1), ["o1", "o2", "o3", "o4"], base, runs,
...                       neutral={"A": 0.0, "B": 0.0})
>>> res["verdict"], res["pair_verdict"], res["pairs"][0]["candidates"]
('not_in_library', 'pair', ['A', 'B'])
>>> [round(s, 1) for s in res["pairs"][0]["strengths"]]
[1.5, 0.8]
"""
import itertools

import numpy as np

#: Grid points per strength of a pair (the single fits use scoria.diagnose.GRID_POINTS).
PAIR_GRID_POINTS = 161


def _profile_interval(grid, profile, delta):
    """Envelope of the strengths whose profile chi2 is within ``delta`` of its minimum."""
    inside = profile <= profile.min() + delta
    left, right = int(np.argmax(inside)), int(len(grid) - 1 - np.argmax(inside[::-1]))
    return [float(grid[left]), float(grid[right])], bool(len(grid) > 1 and (left == 0 or right == len(grid) - 1))


def fit_pair(a, b, m0, meas, sigma, bounds=None, points=PAIR_GRID_POINTS, sigma_dof=None):
    """Additive fit of two single-candidate results ``a`` and ``b`` of
    :func:`scoria.diagnose.diagnose_arrays` (each with its ``model`` and ``mode``); ``m0`` the
    baseline mean (J). Returns the pair's dict (module doc)."""
    from .diagnose import P_ACCEPT, _chi2_terms, p_value, search_grid
    from .measurements import satterthwaite_dof
    bounds = bounds or {}
    grids, lo, hi, var = [], [], [], []
    for r in (a, b):
        g = search_grid(r["model"], r["mode"], bounds.get(r["candidate"]), points)
        bands = [r["model"].band(s) for s in g]
        grids.append(g)
        lo.append(np.array([x[0] for x in bands]))
        hi.append(np.array([x[1] for x in bands]))
        var.append(np.array([x[2] for x in bands]))
    low = lo[0][:, None, :] + lo[1][None, :, :] - m0
    high = hi[0][:, None, :] + hi[1][None, :, :] - m0
    v = var[0][:, None, :] + var[1][None, :, :]
    pred = np.clip(meas, low, high)
    # the pair's prediction variance sums the two models' (each on its pooled scatter's dof)
    vdof = satterthwaite_dof(var[0][:, None, :], a["model"].var_dof, var[1][None, :, :], b["model"].var_dof)
    chi = _chi2_terms(pred, v, meas, sigma, sigma_dof, vdof).sum(axis=2)
    ties = np.flatnonzero(chi.ravel() <= chi.min() + 1e-9 * max(1.0, chi.min()))
    i, k = np.unravel_index(int(ties[len(ties) // 2]), chi.shape)
    J = meas.size
    intervals, intervals95, edge95 = [], [], []
    for axis, g in ((1, grids[0]), (0, grids[1])):
        prof = chi.min(axis=axis)
        intervals.append(_profile_interval(g, prof, 1.0)[0])
        iv, edge = _profile_interval(g, prof, 4.0)
        intervals95.append(iv)
        edge95.append(edge)
    chi2 = float(chi[i, k])
    p = p_value(chi2, J - 2)
    return {"candidates": [a["candidate"], b["candidate"]],
            "strengths": [float(grids[0][i]), float(grids[1][k])],
            "interval": intervals, "interval_95": intervals95, "at_edge_95": edge95,
            "chi2": chi2, "dof": J - 2, "chi2_per_dof": chi2 / (J - 2), "p_value": p,
            "acceptable": bool(p >= P_ACCEPT),
            "best_single_chi2": float(min(a["chi2"], b["chi2"])),
            "prediction": pred[i, k], "prediction_var": v[i, k],
            "terms": _chi2_terms(pred[i, k], v[i, k], meas, sigma, sigma_dof, vdof[i, k])}


def fit_pairs(results, m0, meas, sigma, bounds=None, sigma_dof=None):
    """Every pair of the single-candidate ``results``, best (lowest chi2) first; [] when fewer
    than 3 points are measured (two strengths leave no degree of freedom)."""
    if np.asarray(meas).size < 3:
        return []
    pairs = [fit_pair(a, b, np.asarray(m0, float), np.asarray(meas, float), np.asarray(sigma, float), bounds,
                      sigma_dof=sigma_dof) for a, b in itertools.combinations(results, 2)]
    return sorted(pairs, key=lambda r: r["chi2"])


def pair_verdict(pairs, best_single_chi2):
    """(verdict, message) of the pair fits (module doc); (None, None) without pairs."""
    from .diagnose import DCHI2_DECISIVE
    if not pairs:
        return None, None
    good = [r for r in pairs if r["acceptable"] and r["chi2"] < best_single_chi2 - DCHI2_DECISIVE]
    if not good:
        r = pairs[0]
        return "no_pair", (f"no pair of changes beats the best single one by more than {DCHI2_DECISIVE:g} in "
                           f"chi2 while fitting (best pair {' + '.join(r['candidates'])}: chi2/dof "
                           f"{r['chi2_per_dof']:.3g}, dof {r['dof']}, p = {r['p_value']:.2g})")
    a = good[0]
    what = " + ".join(f"{c} at {s:.4g} (95 % [{iv[0]:.3g}, {iv[1]:.3g}]{', edge' if e else ''})"
                      for c, s, iv, e in zip(a["candidates"], a["strengths"], a["interval_95"], a["at_edge_95"]))
    tail = (f"chi2/dof {a['chi2_per_dof']:.3g} (dof {a['dof']}, p = {a['p_value']:.2g}) against "
            f"{best_single_chi2:.3g} in chi2 for the best single change; additive estimate from "
            "one-at-a-time runs: rerun with both changes to check")
    rivals = [r for r in good[1:] if r["chi2"] - a["chi2"] < DCHI2_DECISIVE]
    if rivals:
        return "pairs_cannot_tell_apart", (f"two changes together fit, but several pairs do: {what}, {tail}; "
                                           "also within " f"{DCHI2_DECISIVE:g} in chi2: "
                                           + "; ".join(" + ".join(r["candidates"]) for r in rivals[:3]))
    return "pair", f"two changes together: {what}: {tail}"
