#!/usr/bin/env python3
"""Study: would a sharper test than chi2 over every point let the loop see a one-observable effect?

    .venv/bin/python studies/focused_test_power.py [--trials 100] [--seed 1]

Why (issue 15): mid-range wall friction moves one observable of both tests, the vessel's drag, by
-1.53 seed sd a run (8 heaps a group, docs/model_error_loop.md), and nothing else; ``scoria
diagnose`` calls a baseline ``nothing_missing`` when its chi2 over all J points passes, which
spreads that signal over J. The candidate tried here is the look-elsewhere-corrected likelihood
ratio of :func:`focused_p`: per candidate, Delta chi2 = chi2(s0) - min_s chi2(s) of its own
response model with the prediction variance held at s0, on chi^2 with the curve's shape
coefficients as dof (1 line, 2 quadratic), Bonferroni over the candidates. Synthetic plans shaped
like the library study's (9 observables in units of one run's seed sd, 5 candidates: one moves
the last observable alone by -1.53 at strength 1, four random fingerprints of size 2; plan levels
0.5 and 1; the data are n laboratory repeats: their mean, and sigma the sd of the n runs over
sqrt(n) plus 0.1 of noise, on n - 1 dof; the library study instead gives its data one heap's sd).
Prints, per design, how often the overall test, the focused one and either fires, and how often
the focused test's best candidate is the true one. Not used by the loop (the verdict: see
docs/model_error_loop.md "A sharper test").
"""
import argparse
import os
import sys

import numpy as np
from scipy import stats

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "analysis"))
from scoria.diagnose import GRID_POINTS, P_ACCEPT, _band_terms, diagnose_arrays, search_grid  # noqa: E402

J = 9
#: (hidden strength, baseline seeds, data seeds, plan seeds a level)
DESIGNS = [(0, 4, 4, 2), (0, 8, 8, 2), (0, 12, 12, 2), (1, 4, 4, 2), (1, 8, 8, 2), (1, 12, 12, 2),
           (0, 12, 12, 6), (1, 12, 12, 6)]


def focused_p(results, meas, sigma, sigma_dof):
    """(p, best candidate) of the focused test over a diagnosis's candidates (module doc).

    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> base = rng.normal(0, 0.05, (4, 2))
    >>> runs = {"A": [(s, np.array([s, 0.0]) + rng.normal(0, 0.05, 2)) for s in (1.0, 2.0) for _ in range(2)]}
    >>> res = diagnose_arrays(np.array([1.5, 0.0]), np.full(2, 0.1), ["a", "b"], base, runs, neutral={"A": 0.0})
    >>> p, name = focused_p(res["candidates"], np.array([1.5, 0.0]), np.full(2, 0.1), None)
    >>> name, p < 1e-6
    ('A', True)
    """
    p_min, name = 1.0, None
    for r in results:
        model = r["model"]
        s0 = model.s0 if r["mode"] != "unanchored" else model.range[0]
        v0 = model.band(s0)[2]
        grid = [1.0] if r["mode"] == "categorical" else search_grid(model, r["mode"], None, GRID_POINTS // 4)
        chi = [float(_band_terms(*model.band(s)[:2], v0, meas, sigma, sigma_dof, model.var_dof).sum())
               for s in [s0, *grid]]
        dof = 1 if r["mode"] == "categorical" else max(1, model.degree)
        p = float(stats.chi2.sf(max(chi[0] - min(chi[1:]), 0.0), dof))
        if p < p_min:
            p_min, name = p, r["candidate"]
    return min(1.0, len(results) * p_min), name


def trial(rng, truth, nb, nd, plan_seeds):
    fp = {"walls": np.eye(J)[J - 1] * -1.53}
    q, _ = np.linalg.qr(rng.normal(size=(J, 4)))
    for k, n in enumerate(["cohesion", "twisting", "clumps", "mu_r"]):
        fp[n] = 2.0 * q[:, k]
    base = rng.normal(0, 1, (nb, J))
    runs = {c: [(s, s * r + rng.normal(0, 1, J)) for s in (0.5, 1.0) for _ in range(plan_seeds)] for c, r in fp.items()}
    data = rng.normal(0, 1, (nd, J)) + truth * fp["walls"]
    meas = data.mean(0)
    sig = np.sqrt(data.std(0, ddof=1) ** 2 / nd + 0.1 ** 2)
    dof = np.full(J, nd - 1.0)
    res = diagnose_arrays(meas, sig, [f"o{j}" for j in range(J)], base, runs, neutral={c: 0.0 for c in fp},
                          sigma_dof=dof)
    p, name = focused_p(res["candidates"], meas, sig, dof)
    return res["baseline"]["p_value"] < P_ACCEPT, p < P_ACCEPT, name == "walls" and p < P_ACCEPT


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args(argv)
    rng = np.random.default_rng(a.seed)
    print("| hidden | baseline seeds | data seeds | plan seeds a level | overall fires | focused fires | either | focused names the truth |")
    print("|---|---|---|---|---|---|---|---|")
    for truth, nb, nd, ps in DESIGNS:
        v = np.array([trial(rng, truth, nb, nd, ps) for _ in range(a.trials)])
        print(f"| {'walls' if truth else 'none'} | {nb} | {nd} | {ps} | {v[:, 0].mean():.2f} | {v[:, 1].mean():.2f} | "
              f"{(v[:, 0] | v[:, 1]).mean():.2f} | {v[:, 2].mean():.2f} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
