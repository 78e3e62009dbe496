"""Diagnose the missing physical effect from fingerprints: how each observable responds to each
candidate effect's strength.

Definition. For a candidate effect c with strength s (s0 = the baseline's value, "effect absent"),
each measured point j gets a response model f_cj(s) = sum_p b_jp (s - s0)^p (p <= 1 with two
distinct strengths, p <= 2 with three or more), fitted by least squares to the plan runs (mean
over seeds at each strength, weight n_seeds / sigma_seed^2, sigma_seed pooled over all groups;
strengths closer than ``POOL_LEVELS`` (1 %) of the explored span are one level).
The model's own variance v_cj(s) comes from the fit covariance, so seed scatter propagates into

    chi2_c(s) = sum_j (f_cj(s) - m_j)^2 / (sigma_j^2 + v_cj(s)).

When three or more strengths were run the response is a quadratic, except for an observable
whose level means are monotone while the quadratic turns inside the explored range (a saturating
response: the parabola would invent an extremum no run shows). Such an observable gets a band
[lo_j(s), hi_j(s)] instead: a monotone response of one curvature sign through the level means
lies between the chord of its segment and the neighbouring segments' lines extended into it, and
between the two level means; its term is zero inside the band,
(clip(m_j, lo_j, hi_j) - m_j)^2 / (sigma_j^2 + v_j(s)), v_j from the level means' seed scatter
(``response_shape`` in the result names the shape per point: "quadratic", "linear" with two
strengths, "monotone band", "between levels"). With four or more strengths an observable whose
level means refute the quadratic (its lack-of-fit chi2 over the levels exceeds 2 (L - 3), Akaike's
criterion: a threshold such as a cohesive column that stands) is trusted at its level means only:
between two of them its band is [min, max] of the two ("between levels"), variance the larger of
the two level means'. With exactly three strengths no lack of fit can refute the quadratic (it
passes through the three level means); where the response is curved (the observables' c2 jointly,
p < ``P_CURVED``, 0.01) the quadratic points' shape is "quadratic, shape untested", and the fit's
intervals are the envelope of the model's and those of the same chi2 with every point "between
levels" (a step
anywhere between two levels fits three level means as well: the library study's cohesion and
clump cases had their truths outside the quadratic's 95 % interval and inside the joined one); a
``match`` then names the plan level that would test the shape (``shape_level``, see
:func:`refine_level`). The bands' variances are per level: each level's own seed scatter moderated
toward the pooled one with ``MODERATE_DOF`` (2) prior degrees of freedom (the scatter depends on
the strength: near a threshold a level mixes columns that stood and slumped). Where chi2 is flat
the fitted strength is the middle of the flat stretch and the intervals span it: the data do not
locate the strength there.

The fitted strength s* minimises chi2_c over the explored range; its 1-sigma interval is the
envelope of the set where chi2_c(s) <= chi2_c(s*) + 1, its 95 % interval (``interval_95``) the
envelope where chi2_c(s) <= chi2_c(s*) + 4. A fit is *acceptable* when P(chi^2_{J-1} > chi2_c(s*)) >= ``P_ACCEPT``
(0.01; J measured points, one fitted strength); the baseline is acceptable when
P(chi^2_J > chi2_base) >= ``P_ACCEPT``. Verdicts:

* ``nothing_missing``: the baseline is acceptable;
* ``not_in_library``: the baseline fails and no candidate is acceptable; when the best one fits
  inside its plan's levels with p >= ``P_BORDERLINE`` (0.001) it is borderline and
  ``rerun_advised`` names it and its strength: the plan's 2 seeds a level may be what misses;
* ``cannot_tell_apart``: two candidates are acceptable and their best chi^2 differ by less than
  ``DCHI2_DECISIVE`` (4, i.e. ~2 sigma); the measurement that would separate them is the
  observable (measured or not) with the largest predicted difference over its sigma;
* ``match``: exactly one candidate is acceptable (or the best beats the next acceptable one by
  more than ``DCHI2_DECISIVE``);
* ``refine`` (only with a rerun, :func:`judge_rerun`, ``scoria diagnose --rerun``): the diagnosis
  was a ``match``, but the runs made afterwards at the fitted strength (fresh seeds) fail the
  measurements (``scoria compare``: p < 0.01): the response between the plan's levels is not what
  the plan's runs made it (a threshold, seeds near one that stood or slumped), so the advice is a
  plan level splitting the segment the fit lies in (``next_level``, :func:`refine_level`), with
  the rerun's runs joining the plan. The same for a borderline ``not_in_library`` whose rerun
  fails; if its rerun passes, the rerun's runs join the plan as its new level (``next_level`` None);
* ``beyond_plan``: as ``match``, but that candidate's best strength is the end of the searched
  range past the plan's strengths, with the plan's last strength outside its 1-sigma interval
  (``beyond_plan`` of the candidate; a physical bound of the strength does not count): the fit
  leans on an extrapolation no run supports (in the library study it named twisting resistance
  for a halved sliding friction), so the advice is a plan level beyond it (``next_level``), not
  a strength.

>>> import numpy as np
>>> rng = np.random.default_rng(0)
>>> resp = {"A": np.array([1.0, 0.0, 2.0]), "B": np.array([0.0, 1.0, -1.0])}
>>> base = rng.normal(0, 0.05, (3, 3))
>>> runs = {c: [(s, s * r + rng.normal(0, 0.05, 3)) for s in (1.0, 2.0) for _ in range(3)]
...         for c, r in resp.items()}
>>> res = diagnose_arrays(1.5 * resp["A"], np.full(3, 0.1), ["o1", "o2", "o3"], base, runs,
...                       neutral={"A": 0.0, "B": 0.0})
>>> res["verdict"], res["candidates"][0]["candidate"]
('match', 'A')
"""

import numpy as np
from scipy import stats

# the library and the candidates (parsing, matching runs, plan tables) live in scoria.candidates
from .candidates import (EFFECTS, LIBRARY, PARAM_RANGES, Candidate, neutral_strength,  # noqa: F401
                         parse_candidate, plan_tables)

P_ACCEPT = 0.01
#: A ``not_in_library`` whose best candidate fits inside its plan with p at least this is
#: borderline (``rerun_advised``): a rerun at its strength tests that hypothesis with fresh seeds
#: instead of the plan's interpolated response (2 seeds a level), see :func:`judge_rerun`.
P_BORDERLINE = 1e-3
DCHI2_DECISIVE = 4.0
GRID_POINTS = 801
EXTRAPOLATE = 0.25
#: Fewer degrees of freedom than this in the pooled seed scatter trigger a warning.
MIN_SCATTER_DOF = 3

#: A 3-level response whose curvature (the quadratics' c2, jointly over the observables) has a
#: p-value below this leaves the shape between the levels untested (ResponseModel.untested).
P_CURVED = 0.01
#: Prior degrees of freedom of the pooled seed scatter in each level's own (ResponseModel.level_var).
MODERATE_DOF = 2
#: Strengths closer than this fraction of the explored span are one level of the response model.
POOL_LEVELS = 0.01


def _pool_close_levels(s):
    """The strengths ``s`` with each run of neighbours closer than POOL_LEVELS x the span replaced
    by their mean: two levels 0.3 % of the span apart (a rerun at 14.95 kPa beside a plan level at
    15) would make a segment whose line, extended past the plan, swings with the seed noise.

    >>> _pool_close_levels(np.array([0.0, 5.0, 14.95, 14.95, 15.0, 15.0])).tolist()
    [0.0, 5.0, 14.975, 14.975, 14.975, 14.975]
    """
    s = np.asarray(s, float).copy()
    lv = np.unique(s)
    if len(lv) < 2:
        return s
    gap = POOL_LEVELS * (lv[-1] - lv[0])
    groups = np.concatenate([[0], np.cumsum(np.diff(lv) >= gap)])
    for g in np.unique(groups):
        members = np.isin(s, lv[groups == g])
        s[members] = s[members].mean()
    return s


class ResponseModel:
    """Polynomial response of J observables to one strength, fitted to runs (s, y[J]).

    Parameters
    ----------
    points : list of (strength, y) with y an array of J values (one run each).
    s0 : float, the strength of "effect absent" (the polynomial is in s - s0).
    scatter : array J, one run's seed-to-seed sigma (used when no strength has >= 2 runs, and
        as the floor of the pooled estimate).
    replicates : int, optional: the runs at every strength are the same ``replicates`` packings
        read another way (a reading, scoria.readings), not independent runs, given in the same
        order at every strength (the k-th point of each strength is packing k). The variances
        are then those of the mean of ``replicates`` independent curves, one per packing (the
        quadratic's and the chords' from the per-packing fits: an observable the reading leaves
        unchanged keeps the baseline's own variance), and the scatter counts ``replicates - 1``
        dof, not the levels' pooled count. Should a strength lack some packing, the fit's
        covariance is scaled by the runs over the packings instead (exact for a constant,
        conservative otherwise).

    >>> m = ResponseModel([(0, np.array([0.])), (1, np.array([1.])), (2, np.array([2.]))], 0, np.array([0.1]))
    >>> round(float(m.predict(1.5)[0][0]), 6)
    1.5
    """

    def __init__(self, points, s0, scatter, replicates=None):
        s = _pool_close_levels(np.array([p[0] for p in points], float))
        y = np.array([np.asarray(p[1], float) for p in points])
        self.s0 = float(s0)
        levels = np.unique(s)
        means = np.array([y[s == v].mean(axis=0) for v in levels])
        counts = np.array([(s == v).sum() for v in levels], float)
        # per level: the sum of squared deviations from its mean (0 for a level of one run)
        ss = np.array([((y[s == v] - means[k]) ** 2).sum(axis=0) for k, v in enumerate(levels)])
        dof = int((counts - 1).sum())
        if dof > 0:
            pooled = np.sqrt(ss.sum(axis=0) / dof)
            self.scatter = np.maximum(pooled, np.asarray(scatter, float))
        else:
            self.scatter = np.asarray(scatter, float) * np.ones(y.shape[1])
        if replicates is not None and dof > 0:
            # paired levels (the same packings): the pooled estimate is the packings' scatter
            # averaged over the levels, but it rests on replicates - 1 independent dof
            dof = int(replicates) - 1
        self.scatter_dof = dof
        # The seed scatter depends on the strength (near a threshold a level mixes columns that
        # stood and slumped: heap heights 0.058 and 0.102 m at 5 kPa, 0.157 and 0.156 at 15), so
        # the level means' variances are each level's own, moderated toward the pooled one with
        # MODERATE_DOF prior degrees of freedom (a level of one run gets the pooled value).
        self.level_var = (ss + MODERATE_DOF * self.scatter ** 2) / (counts - 1 + MODERATE_DOF)[:, None]
        self.degree = min(2, len(levels) - 1)
        self.range = (float(levels.min()), float(levels.max()))
        G = np.vander(levels - self.s0, self.degree + 1, increasing=True)
        W = np.diag(counts)
        self.cov_unit = np.linalg.pinv(G.T @ W @ G)          # times scatter_j^2 gives Cov_j
        self.coef = self.cov_unit @ G.T @ W @ means            # (degree+1, J)
        # paired levels: the packings' own curves (n, levels, J), their coefficients (n, d+1, J)
        self.paired = None
        if replicates is not None and (counts == replicates).all() and replicates >= 2:
            self.paired = np.stack([y[s == v] for v in levels], axis=1)
            self.paired_coef = np.einsum("dl,nlj->ndj", np.linalg.pinv(G), self.paired)
        elif replicates is not None:    # after the fit: only its covariance counts the packings
            self.cov_unit = self.cov_unit * counts.sum() / float(replicates)
        self.levels, self.level_means, self.level_counts = levels, means, counts
        # A quadratic through a saturating response (monotone level means) overshoots: it invents
        # an extremum between the plan's strengths that no run shows (measured: N_c fell 3.39 ->
        # 2.60 -> 2.47 at mu_r 0, 0.25, 0.8 and the parabola dipped to 2.26 at 0.56, which ruled
        # out the true 0.5). Such observables get the shape-constrained band instead (band()).
        self.banded = np.zeros(means.shape[1], bool)
        if self.degree == 2 and abs(self.coef[2]).max() > 0:
            d = np.diff(means, axis=0)
            monotone = (d >= 0).all(axis=0) | (d <= 0).all(axis=0)
            with np.errstate(divide="ignore", invalid="ignore"):
                turn = self.s0 - self.coef[1] / (2 * self.coef[2])
            inside = (turn > self.range[0]) & (turn < self.range[1]) & (self.coef[2] != 0)
            self.banded = monotone & inside
        # With four or more strengths the level means can refute the parabola: a threshold (the
        # smoke column stands after the lift from some cohesion on: heap height 0.066, 0.080,
        # 0.139, 0.156 m at 0, 5, 10, 15 kPa) is a step no quadratic follows, and its fit put the
        # data's 0.134 m at 14.5 kPa (truth 10). Such an observable is only trusted at its level
        # means, and between two of them the response may be anywhere between the two (a step can
        # sit anywhere in the segment: a straight line there missed a synthetic step's truth in
        # 99 of 100 trials). It gets that band when the level means are the better model by
        # Akaike's criterion for known sigma: the quadratic's lack-of-fit chi2 exceeds 2 x the
        # (L - 3) parameters the level means spend more.
        self.piecewise = np.zeros(means.shape[1], bool)
        self.lack_of_fit = np.zeros(means.shape[1])        # of the quadratic; 0 below 4 levels
        if len(levels) >= 4:                              # degree 2: G is the quadratic's
            self.lack_of_fit = (counts[:, None] * (means - G @ self.coef) ** 2).sum(axis=0) / self.scatter ** 2
            self.piecewise = (self.lack_of_fit > 2 * (len(levels) - 3)) & ~self.banded
        # Three levels: the quadratic passes through all three level means, so no lack of fit can
        # refute it. Where the response is curved beyond the seed noise (the c2 of all the
        # observables, one F test of their t values, p < P_CURVED) a step between two levels fits the
        # level means as well (the smoke column stands from some cohesion on; the lower-half
        # porosity of clump specimens fell 0.47 -> 0.43 between sphericity 0.84 and 0.86, inside
        # the plan's 0.81-0.9): the fit's interval is then also taken "between levels"
        # (fit_candidate, ``shape_untested``). One joint test, not one per observable: one effect
        # has one shape, and 12 observables tested at 2 sigma would call half the straight lines curved.
        self.untested = False
        self.curvature_p = 1.0
        if len(levels) == 3 and self.degree == 2:
            c2_var = (self.paired_coef[:, 2].var(axis=0, ddof=1) / len(self.paired_coef)
                      if self.paired is not None else max(self.cov_unit[2, 2], 0.0) * self.scatter ** 2)
            with np.errstate(divide="ignore", invalid="ignore"):
                t2 = self.coef[2] ** 2 / c2_var
            t2 = np.where(np.isfinite(t2), t2, 0.0)
            # the scatter is estimated (scatter_dof): F rather than chi^2, or seed noise in the
            # scatter calls straight lines curved (chi^2: 2-6 of 60 synthetic lines at p < 0.01)
            self.curvature_p = float(stats.f.sf(t2.sum() / len(t2), len(t2), dof) if dof > 0
                                     else stats.chi2.sf(t2.sum(), len(t2)))
            self.untested = self.curvature_p < P_CURVED

    @property
    def var_dof(self):
        """The dof of the prediction variances: they all scale with the pooled scatter (a level's
        own is moderated toward it), so its scatter_dof; inf when no level repeats and the given
        scatter stands in."""
        return float(self.scatter_dof) if self.scatter_dof > 0 else np.inf

    def shapes(self):
        """Per observable: "quadratic", "linear" (two strengths), "monotone band", "between
        levels" (four or more strengths, the quadratic refuted by the level means) or "quadratic,
        shape untested" (three strengths, curved: the interval also allows a step between them)."""
        if self.degree < 2:
            return ["linear"] * len(self.banded)
        return ["monotone band" if f else "between levels" if p else
                "quadratic, shape untested" if self.untested else "quadratic"
                for f, p in zip(self.banded, self.piecewise)]

    def _segment_line(self, k, s):
        """Value at ``s`` of the straight line through level means k and k + 1."""
        lv, y = self.levels, self.level_means
        return y[k] + (y[k + 1] - y[k]) * (float(s) - lv[k]) / (lv[k + 1] - lv[k])

    def _quadratic(self, s):
        g = (float(s) - self.s0) ** np.arange(self.degree + 1)
        if self.paired is not None:      # the spread of the packings' own curves at s
            per = np.einsum("d,ndj->nj", g, self.paired_coef)
            return g @ self.coef, per.var(axis=0, ddof=1) / len(per)
        return g @ self.coef, (g @ self.cov_unit @ g) * self.scatter ** 2

    def _interpolated(self, s):
        """(k, w, chord, var): the segment k of ``s`` (the end one outside the explored range),
        its weight w, the straight line through level means k and k + 1 at ``s`` and that line's
        variance from the level means' seed scatter."""
        lv = self.levels
        k = int(np.clip(np.searchsorted(lv, s, side="right") - 1, 0, len(lv) - 2))
        w = (float(s) - lv[k]) / (lv[k + 1] - lv[k])
        n, v = self.level_counts, self.level_var
        if self.paired is not None:      # the packings' own chords: levels k, k + 1 correlate
            per = (1 - w) * self.paired[:, k] + w * self.paired[:, k + 1]
            return k, w, self._segment_line(k, s), per.var(axis=0, ddof=1) / len(per)
        var = (1 - w) ** 2 * v[k] / n[k] + w ** 2 * v[k + 1] / n[k + 1]
        return k, w, self._segment_line(k, s), var

    def _shape_band(self, s):
        """Band of a monotone response of one curvature sign through the level means at ``s``."""
        y = self.level_means
        k, w, chord, var = self._interpolated(s)
        if not 0.0 < w < 1.0:
            return chord, chord, var
        outer = [self._segment_line(n, s) for n in (k - 1, k + 1) if 0 <= n <= len(self.levels) - 2]
        far = outer[0]
        for o in outer[1:]:                      # the tighter neighbour bound: closest to the chord
            far = np.where(np.abs(o - chord) < np.abs(far - chord), o, far)
        far = np.clip(far, np.minimum(y[k], y[k + 1]), np.maximum(y[k], y[k + 1]))
        return np.minimum(chord, far), np.maximum(chord, far), var

    def band(self, s, between=None, banded=True):
        """(lo, hi, var), J each: the values the response can take at ``s`` and the variance
        (from the seed scatter) of that range's ends. ``between``: a mask of observables to take
        "between levels" (default: those the level means refute the quadratic for); ``banded``
        False: no monotone band either (its one sign of curvature is a shape assumption too).

        Quadratic observables: lo = hi = the quadratic. Banded ones (monotone level means): the
        response is assumed monotone with one sign of curvature between the explored strengths
        (a saturating response is); such a curve lies between the chord of its segment and the
        neighbouring segments' lines extended into it (a secant lies on the far side of a convex
        or concave curve outside its own interval) and between the two level means (monotone).
        Outside the explored range the end segment's line is extended (no band). "Between
        levels" observables: between two level means anything between them (a response monotone
        in the segment, of unknown shape), the variance the larger of the two level means'; at a
        level its mean; outside the explored range the end segment's line."""
        lo, var = self._quadratic(s)
        hi = lo
        piecewise = self.piecewise if between is None else between
        if piecewise.any():
            k, w, chord, c_var = self._interpolated(s)
            y, n = self.level_means, self.level_counts
            inside = 0.0 < w < 1.0
            p_lo = np.minimum(y[k], y[k + 1]) if inside else chord
            p_hi = np.maximum(y[k], y[k + 1]) if inside else chord
            v = self.level_var
            p_var = np.maximum(v[k] / n[k], v[k + 1] / n[k + 1]) if inside else c_var
            lo, hi = np.where(piecewise, p_lo, lo), np.where(piecewise, p_hi, hi)
            var = np.where(piecewise, p_var, var)
        if not (banded and self.banded.any()):
            return lo, hi, var
        b_lo, b_hi, b_var = self._shape_band(s)
        return (np.where(self.banded, b_lo, lo), np.where(self.banded, b_hi, hi),
                np.where(self.banded, b_var, var))

    def predict(self, s):
        """Mean (J) and variance (J) of the observables at strength ``s``: the quadratic fit, or
        the middle of the band for banded observables (see band())."""
        lo, hi, var = self.band(s)
        return 0.5 * (lo + hi), var


def p_value(chi2, dof):
    """P(chi^2_dof > chi2); 1 for dof <= 0."""
    return float(stats.chi2.sf(chi2, dof)) if dof > 0 else 1.0


def _chi2_terms(pred, var, meas, sigma, sigma_dof=None, var_dof=np.inf):
    """(pred - meas)^2 / (sigma^2 + var) per point, as the square of the t-calibrated deviate of
    :func:`scoria.compare.t_calibrated`: ``sigma_dof`` the measured sigmas' dof (None or inf:
    exact), ``var_dof`` the prediction variance's (a response model's pooled seed scatter,
    ``ResponseModel.var_dof``; inf: exact), as compare treats the baseline's seed scatter.

    >>> float(_chi2_terms(3.0, 1.0, 0.0, 0.0))          # both exact: the plain chi^2 term
    9.0
    >>> round(float(_chi2_terms(3.0, 1.0, 0.0, 0.0, var_dof=3)), 2)   # t_3: P(T > 3) = 0.029
    3.6
    """
    exact = (sigma_dof is None or np.all(np.isinf(sigma_dof))) and np.all(np.isinf(var_dof))
    if exact:
        return (pred - meas) ** 2 / (sigma ** 2 + var)
    from .compare import t_calibrated
    r = (pred - meas) / np.sqrt(sigma ** 2 + var)
    return t_calibrated(r, sigma ** 2, np.inf if sigma_dof is None else sigma_dof, var, var_dof)[0] ** 2


def _band_terms(lo, hi, var, meas, sigma, sigma_dof=None, var_dof=np.inf):
    """chi^2 terms of measurements against a band of predictions: zero inside it."""
    return _chi2_terms(np.clip(meas, lo, hi), var, meas, sigma, sigma_dof, var_dof)


def search_grid(model, mode, bounds, points):
    """The strengths searched for one candidate (see fit_candidate): the plan's range plus a
    modest extrapolation, inside ``bounds``; one point (s = 1) for a categorical candidate."""
    lo, hi = model.range
    # Allow a modest extrapolation (EXTRAPOLATE x the explored span) beyond the strength farthest
    # from "effect absent", so a truth just past the plan's largest strength is still found.
    if mode == "categorical":
        lo = hi = 1.0
    elif mode == "unanchored":
        span = hi - lo
        lo, hi = lo - EXTRAPOLATE * span, hi + EXTRAPOLATE * span
    elif abs(hi - model.s0) >= abs(lo - model.s0):
        hi = hi + EXTRAPOLATE * (hi - lo)
    else:
        lo = lo - EXTRAPOLATE * (hi - lo)
    if bounds is not None and mode != "categorical":
        lo = lo if bounds[0] is None else max(lo, bounds[0])
        hi = hi if bounds[1] is None else min(hi, bounds[1])
    return np.linspace(lo, hi, points if hi > lo else 1)


def fit_candidate(model, meas, sigma, mode="anchored", bounds=None, sigma_dof=None):
    """Best strength of one candidate: dict with ``strength``, ``strength_sigma``, ``interval``,
    ``chi2``, ``terms`` (per point), ``at_edge`` (the interval touches the explored range).

    ``mode``: "anchored" (the baseline is the strength s0: extrapolate away from it),
    "unanchored" (a candidate with context, fitted to its own runs: extrapolate both ways) or
    "categorical" (judged at its level, s = 1, only). ``bounds`` (lo, hi), either None: the
    physical range the search never leaves (an effect's range; >= 0 for a key whose values are).
    ``sigma_dof``: the measured sigmas' dof (None: exact), see :func:`_chi2_terms`."""
    grid = search_grid(model, mode, bounds, GRID_POINTS)
    vd = model.var_dof
    chi = np.array([_band_terms(*model.band(s), meas, sigma, sigma_dof, vd).sum() for s in grid])
    # a band can make chi2 flat over a stretch: the best strength is the middle of the minima
    ties = np.flatnonzero(chi <= chi.min() + 1e-9 * max(1.0, chi.min()))
    k = int(ties[len(ties) // 2])
    inside = chi <= chi[k] + 1.0
    # The Delta chi2 = 1 set can be disjoint when the response is not monotonic (noise, quadratic
    # fits): its envelope is reported, so the uncertainty is never narrower than the data allow.
    left, right = int(np.argmax(inside)), int(len(grid) - 1 - np.argmax(inside[::-1]))
    disjoint = bool(not inside[left:right + 1].all())
    inside95 = chi <= chi[k] + 4.0
    untested = bool(mode != "categorical" and model.untested)
    if untested:
        # the same intervals with every observable "between levels" once one is curved
        # (ResponseModel.untested): one effect has one shape, and the observables it moves little
        # are curved as much but not beyond their noise; the monotone band's one sign of
        # curvature is a shape too, which a step breaks (a synthetic step: with the curved
        # observables alone, or the bands kept, the truth stayed outside the 95 % interval in 90
        # of 90 trials). Joined, so the interval never rests on a shape 3 levels cannot test.
        every = np.ones(len(meas), bool)
        free = np.array([_band_terms(*model.band(s, every, banded=False), meas, sigma, sigma_dof, vd).sum()
                         for s in grid])
        inside, inside95 = inside | (free <= free.min() + 1.0), inside95 | (free <= free.min() + 4.0)
        left, right = int(np.argmax(inside)), int(len(grid) - 1 - np.argmax(inside[::-1]))
    left95, right95 = int(np.argmax(inside95)), int(len(grid) - 1 - np.argmax(inside95[::-1]))
    best = grid[k]
    lo_b, hi_b, var = model.band(best)
    extrapolated = bool(best < model.range[0] or best > model.range[1])
    # the best strength is where the search stopped, past every run (the plan's last strength
    # outside its 1-sigma interval too), and not at a physical bound
    past = grid[left] > model.range[1] if best > model.range[1] else grid[right] < model.range[0]
    beyond = bool(len(grid) > 1 and k in (0, len(grid) - 1) and extrapolated and past
                  and not any(b is not None and np.isclose(best, b) for b in (bounds or ())))
    pred = np.clip(meas, lo_b, hi_b)         # the band's value nearest to each measurement
    return {"strength": float(best), "interval": [float(grid[left]), float(grid[right])],
            "interval_95": [float(grid[left95]), float(grid[right95])],
            "at_edge_95": bool(len(grid) > 1 and (left95 == 0 or right95 == len(grid) - 1)),
            "extrapolated": extrapolated, "beyond_plan": beyond,
            "disjoint": disjoint, "shape_untested": untested,
            "strength_sigma": float(abs(grid[right] - grid[left]) / 2),
            "at_edge": bool(len(grid) > 1 and (left == 0 or right == len(grid) - 1)),
            "chi2": float(chi[k]), "terms": _chi2_terms(pred, var, meas, sigma, sigma_dof, vd), "prediction": pred,
            "prediction_var": var}


def diagnose_arrays(meas, sigma, labels, baseline, candidates, neutral, observable_of=None,
                    extra=None, categorical=(), bounds=None, sigma_dof=None, replicated=()):
    """Rank candidate effects by how well each explains the measurements (see module doc).

    Parameters
    ----------
    meas, sigma : arrays J, measured points and their sigmas.
    labels : list of J point labels.
    baseline : array (n_seeds, J), the baseline runs.
    candidates : {name: [(strength, y[J]), ...]} plan runs of each candidate.
    neutral : {name: s0}, the strength of each candidate at which it equals the baseline (None:
        the baseline is not on the candidate's curve, which is fitted to its own runs).
    categorical : names of on/off candidates: their runs are at s = 1 (neutral 0), judged there.
    replicated : names of readings: their runs are the baseline runs read at each strength
        (``ResponseModel(..., replicates=len(baseline))``).
    bounds : {name: (lo, hi)} physical ranges of the strengths (None ends: open), see fit_candidate.
    sigma_dof : optional array J, the dof each measured sigma was estimated on (inf: exact); the
        baseline's terms are then those of ``scoria compare`` (Student's t with the measured and
        the baseline's seed-scatter dof), the candidates' with the measured dof.
    observable_of : list of J observable names (groups points into observables for the
        fixes/worsens lists; default = labels).
    extra : optional (labels_x, baseline_x (n, K), {name: [(s, x[K])]}) of observables the runs
        produce but nobody measured, used to name the measurement that separates candidates.

    Returns a dict: ``baseline`` {chi2, dof, p_value}, ``candidates`` (sorted, best first),
    ``verdict``, ``message``, ``separating`` (when cannot_tell_apart).
    """
    meas = np.asarray(meas, float)
    sigma = np.asarray(sigma, float)
    baseline = np.atleast_2d(np.asarray(baseline, float))
    J = meas.size
    observable_of = list(observable_of or labels)
    b_scatter = baseline.std(axis=0, ddof=1) if len(baseline) >= 2 else np.zeros(J)
    b_mean = baseline.mean(axis=0)
    sigma_dof = None if sigma_dof is None else np.broadcast_to(np.asarray(sigma_dof, float), meas.shape)
    # the same terms as scoria compare's on the baseline runs (its seed scatter on n - 1 dof), so
    # nothing_missing here is a compare that passes
    from .compare import t_calibrated
    b_var = b_scatter ** 2 / len(baseline)
    b_terms = t_calibrated((b_mean - meas) / np.sqrt(sigma ** 2 + b_var), sigma ** 2,
                           np.inf if sigma_dof is None else sigma_dof, b_var,
                           len(baseline) - 1 if len(baseline) >= 2 else np.inf)[0] ** 2
    chi2_base = float(b_terms.sum())
    p_base = p_value(chi2_base, J)
    results = []
    for name, pts in candidates.items():
        s0 = neutral.get(name, 0.0)
        if s0 is None:
            mode = "unanchored"
            model = ResponseModel(list(pts), min(p[0] for p in pts), b_scatter)
        else:
            mode = "categorical" if name in categorical else "anchored"
            model = ResponseModel([(float(s0), y) for y in baseline] + list(pts), float(s0), b_scatter,
                                  replicates=len(baseline) if name in replicated else None)
        fit = fit_candidate(model, meas, sigma, mode, (bounds or {}).get(name), sigma_dof)
        fixes, worsens = [], []
        for obs in dict.fromkeys(observable_of):
            idx = [j for j in range(J) if observable_of[j] == obs]
            before, after = b_terms[idx].sum(), fit["terms"][idx].sum()
            if after < before - 1.0:
                fixes.append(obs)
            elif after > before + 1.0:
                worsens.append(obs)
        p = p_value(fit["chi2"], J - 1)
        results.append({"candidate": name, "neutral": s0, "model": model, "mode": mode, **fit,
                        "dof": J - 1, "chi2_per_dof": fit["chi2"] / max(J - 1, 1), "p_value": p,
                        "acceptable": p >= P_ACCEPT,
                        "explained": 1.0 - fit["chi2"] / chi2_base if chi2_base > 0 else 0.0,
                        "fixes": fixes, "worsens": worsens, "n_runs": len(pts),
                        "levels": model.levels.tolist(), "level_runs": model.level_counts.astype(int).tolist(),
                        "response_shape": dict(zip(labels, model.shapes()))})
    results.sort(key=lambda r: r["chi2"])
    out = {"baseline": {"chi2": chi2_base, "dof": J, "chi2_per_dof": chi2_base / J,
                        "p_value": p_base, "acceptable": p_base >= P_ACCEPT, "terms": b_terms.tolist()},
           "candidates": results, "labels": list(labels), "separating": None,
           "thresholds": {"p_accept": P_ACCEPT, "dchi2_decisive": DCHI2_DECISIVE}}
    # two changes together (scoria.pairs), only when the baseline fails: a proposal for the next run
    from .pairs import fit_pairs, pair_verdict
    out["pairs"] = [] if p_base >= P_ACCEPT else fit_pairs(results, b_mean, meas, sigma, bounds, sigma_dof)
    out["pair_verdict"], out["pair_message"] = pair_verdict(out["pairs"], results[0]["chi2"] if results else chi2_base)
    good = [r for r in results if r["acceptable"]]
    dofs = [r["model"].scatter_dof for r in results]
    out["scatter_dof"] = min(dofs) if dofs else 0
    out["warnings"] = []
    if out["scatter_dof"] < MIN_SCATTER_DOF:
        out["warnings"].append(
            f"the seed scatter is estimated from {out['scatter_dof']} degree(s) of freedom only (runs "
            f"repeated at the same strength): chi2 and the strength uncertainties may be too optimistic; "
            f"run more baseline seeds (>= {MIN_SCATTER_DOF + 1})")
    if p_base >= P_ACCEPT:
        out["verdict"] = "nothing_missing"
        out["message"] = (f"the baseline is consistent with the measurements (chi2/dof = "
                          f"{chi2_base / J:.3g}, p = {p_base:.2g} >= {P_ACCEPT}): no effect is "
                          "missing at this measurement precision")
    elif not good:
        best = results[0] if results else None
        out["verdict"] = "not_in_library"
        if best and _borderline(best):
            out["rerun_advised"] = {"candidate": best["candidate"], "strength": float(best["strength"])}
        out["message"] = ("no candidate explains the misfit: the missing effect is not in the library "
                          f"(acceptable means p >= {P_ACCEPT} for chi2 with J-1 = {J - 1} dof"
                          + (f"; best is {best['candidate']} with chi2/dof = {best['chi2_per_dof']:.3g},"
                             f" p = {best['p_value']:.2g})" if best else ")")
                          + (f"; its best strength, {best['strength']:.4g}, is where the search stopped past "
                             "the plan's strengths: a plan level beyond it may explain the misfit"
                             if best and best.get("beyond_plan") else "")
                          + (f"; that is borderline (p >= {P_BORDERLINE:g}, inside the plan): rerun the "
                             f"model at {best['strength']:.4g} with fresh seeds and give the runs as --rerun"
                             if out.get("rerun_advised") else ""))
    elif len(good) >= 2 and good[1]["chi2"] - good[0]["chi2"] < DCHI2_DECISIVE:
        a, b = good[0], good[1]
        d0 = (a["prediction"] - b_mean) / sigma
        d1 = (b["prediction"] - b_mean) / sigma
        cos = float(d0 @ d1 / (np.linalg.norm(d0) * np.linalg.norm(d1) + 1e-300))
        sep = _separating(a, b, labels, sigma, extra, neutral)
        out["verdict"] = "cannot_tell_apart"
        out["separating"] = sep
        out["message"] = (f"{a['candidate']} and {b['candidate']} cannot be told apart with these "
                          f"observables: both fit (chi2 {a['chi2']:.3g} vs {b['chi2']:.3g}, "
                          f"difference < {DCHI2_DECISIVE:g}); their fingerprints are "
                          f"{'nearly collinear' if abs(cos) > 0.9 else 'similar on these data'} "
                          f"(cosine {cos:.2f}). The measurement that would separate them: "
                          f"{sep['observable']} (predicted difference {sep['difference']:.3g} = "
                          f"{sep['in_sigma']:.2g} sigma)")
        out["cosine"] = cos
    elif good[0].get("beyond_plan"):
        a = good[0]
        lo, hi = a["model"].range
        nxt = (hi + 2 * EXTRAPOLATE * (hi - lo)) if a["strength"] > hi else (lo - 2 * EXTRAPOLATE * (hi - lo))
        bound = (bounds or {}).get(a["candidate"]) or (None, None)
        nxt = np.clip(nxt, -np.inf if bound[0] is None else bound[0], np.inf if bound[1] is None else bound[1])
        out["verdict"] = "beyond_plan"
        out["next_level"] = float(nxt)
        out["message"] = (f"{a['candidate']} fits best (chi2/dof {chi2_base / J:.3g} -> {a['chi2_per_dof']:.3g}, "
                          f"p = {a['p_value']:.2g}) at the end of the searched range, {a['strength']:.4g}, past "
                          f"the plan's strengths [{lo:.4g}, {hi:.4g}]: no run supports the response there; "
                          f"add a plan level at about {nxt:.4g} and diagnose again")
    else:
        a = good[0]
        out["verdict"] = "match"
        lo, hi = a["interval_95"]
        where = ("" if a["mode"] == "categorical" else
                 f" at strength {a['strength']:.4g} ± {a['strength_sigma']:.2g}, 95 % interval [{lo:.4g}, {hi:.4g}]"
                 + (" (reaches the edge of the searched range: a bound, not an estimate)"
                    if a["at_edge_95"] else ""))
        head = a["candidate"].split(".", 1)[0]
        # an effect the baseline has unbounded is no missing effect: its fitted strength caps what
        # the baseline has without limit
        what = ("a cap on an effect the baseline has unbounded" if _uncapped(a["candidate"], a["neutral"]) else
                "missing effect" if head in EFFECTS else
                "another reading of the measurement" if head == "reading" else "model change")
        out["message"] = (f"{what}: {a['candidate']}{where}"
                          + f" (chi2/dof {chi2_base / J:.3g} -> {a['chi2_per_dof']:.3g}, "
                          f"p = {a['p_value']:.2g})")
        if a.get("shape_untested"):
            nxt = refine_level(a)
            out["shape_level"] = None if nxt is None else float(nxt)
            out["message"] += ("; the plan's 3 strengths cannot test the curved response between them, so the "
                               "interval allows a step anywhere between two levels"
                               + (f": a plan level at about {nxt:.4g} (with the rerun's runs) would test it"
                                  if nxt is not None else ""))
    return out


def _borderline(best):
    """True when the best candidate of a ``not_in_library`` deserves a rerun: a strength (not an
    on/off switch) inside the plan's levels, not at the search's edge past them, and p >=
    P_BORDERLINE. Its misfit may then be the plan's (few seeds a level), not the physics'.

    >>> b = {"mode": "anchored", "beyond_plan": False, "strength": 0.838, "p_value": 0.002,
    ...      "levels": [0.81, 0.9, 1.0]}
    >>> _borderline(b), _borderline({**b, "p_value": 1e-4}), _borderline({**b, "strength": 0.7})
    (True, False, False)
    """
    levels = best.get("levels") or []      # inside them: never ``beyond_plan``, which lies past them
    return (best.get("mode") != "categorical" and len(levels) >= 2
            and min(levels) <= best["strength"] <= max(levels) and best["p_value"] >= P_BORDERLINE)


def _uncapped(name, neutral):
    """True for the candidate of an effect the baseline has at an unbounded strength
    (candidates.UNCAPPED_WITH: twisting beside rolling resistance): an effect's own candidate, no
    context, and no neutral strength (a context candidate has none either, but has '@')."""
    return name.split(".", 1)[0] in EFFECTS and "@" not in name and neutral is None


def _separating(a, b, labels, sigma, extra, neutral):
    """The observable with the largest predicted difference between candidates a and b, in sigmas."""
    diff = np.abs(a["prediction"] - b["prediction"]) / np.sqrt(
        sigma ** 2 + a["prediction_var"] + b["prediction_var"])
    j = int(np.argmax(diff))
    best = {"observable": labels[j], "difference": float(abs(a["prediction"][j] - b["prediction"][j])),
            "in_sigma": float(diff[j]), "measured": True}
    if extra is not None:
        xlabels, xbase, xcands = extra
        xbase = np.atleast_2d(np.asarray(xbase, float))
        if a["candidate"] in xcands and b["candidate"] in xcands and xbase.shape[1]:
            scat = xbase.std(axis=0, ddof=1) if len(xbase) >= 2 else np.ones(xbase.shape[1])
            preds = []
            for r in (a, b):
                s0, pts = neutral.get(r["candidate"], 0.0), list(xcands[r["candidate"]])
                m = (ResponseModel(pts, min(p[0] for p in pts), scat) if s0 is None else
                     ResponseModel([(float(s0), y) for y in xbase] + pts, float(s0), scat))
                preds.append(m.predict(r["strength"]))
            var = m.scatter ** 2 + preds[0][1] + preds[1][1]
            # an observable without seed scatter (a model input such as Gs) separates nothing
            dx = np.where(var > 0, np.abs(preds[0][0] - preds[1][0]) / np.sqrt(np.maximum(var, 1e-300)), 0.0)
            k = int(np.argmax(dx))
            if dx[k] > best["in_sigma"]:
                best = {"observable": xlabels[k] + " (not measured yet)",
                        "difference": float(abs(preds[0][0][k] - preds[1][0][k])),
                        "in_sigma": float(dx[k]), "measured": False}
    return best


#: A plan segment narrower than this fraction of the plan's span is refined enough (refine_level).
REFINE_MIN_SEGMENT = 0.02


def refine_level(candidate, rerun_strength=None):
    """The plan level that splits the segment the fit of ``candidate`` lies in, or None.

    The levels are the candidate's plan ``levels`` and the strength of its rerun (default: the
    fitted ``strength``, where a rerun is made), which stands for a plan level closer to it than
    REFINE_MIN_SEGMENT (2 %) of the span (the same place: a fit on a plan level, whose rerun
    failed, is not refined by splitting the sliver between the two); the segment is the one
    holding the middle of the fit's 1-sigma ``interval``, the level its midpoint: between two
    runs the plan did not resolve the response (a threshold), and the fit's runs, now a level,
    bound the segment on one side. None when that segment is narrower than REFINE_MIN_SEGMENT of
    the span: refined enough, the miss is not the plan's.

    >>> c = {"strength": 14950.0, "interval": [14760.0, 15140.0], "levels": [0.0, 5000.0, 15000.0]}
    >>> refine_level(c)
    9975.0
    >>> refine_level({"strength": 20.0, "interval": [9.95, 10.05], "levels": [0.0, 9.9, 10.05, 20.0]}) is None
    True
    """
    import bisect
    s = float(candidate["strength"] if rerun_strength is None else rerun_strength)
    plan = [float(v) for v in candidate.get("levels") or []]
    span = max(plan + [s]) - min(plan + [s])
    levels = sorted({s} | {v for v in plan if abs(v - s) >= REFINE_MIN_SEGMENT * span})
    if len(levels) < 2:
        return None
    mid = 0.5 * (candidate["interval"][0] + candidate["interval"][1])
    k = min(max(bisect.bisect_left(levels, mid) - 1, 0), len(levels) - 2)
    lo, hi = levels[k], levels[k + 1]
    if hi - lo < REFINE_MIN_SEGMENT * (levels[-1] - levels[0]):
        return None
    return 0.5 * (lo + hi)


def judge_rerun(result, rerun, strength):
    """The diagnosis ``result`` after its rerun: ``rerun`` is ``scoria.compare.compare`` of the
    runs made at ``strength`` of the top candidate against the measurements. Records
    ``result["rerun"]``; a ``match`` whose rerun fails (p < P_FAIL of scoria.compare) becomes
    ``refine`` with ``next_level`` (:func:`refine_level`, None: refined enough, the verdict then
    stays ``match`` and the message says that its rerun fails). A borderline ``not_in_library``
    (``rerun_advised``) is judged alike: its failing rerun gives ``refine`` with the level
    splitting the segment (the rerun showed the response between the plan's levels is not the
    interpolated one), its passing rerun ``refine`` with ``next_level`` None (the rerun's runs are
    the level to add: the fresh seeds fit where the plan's interpolation did not). Returns ``result``.

    >>> r = {"verdict": "match", "message": "m", "candidates": [{"candidate": "cohesion",
    ...      "strength": 14950.0, "interval": [14550.0, 15330.0], "levels": [0.0, 5000.0, 15000.0]}]}
    >>> judge_rerun(r, {"chi2_per_dof": 3.26, "p_value": 1e-4, "fails": True, "runs": ["a"]}, 14950.0)["verdict"]
    'refine'
    >>> r["next_level"]
    9975.0
    >>> b = {"verdict": "not_in_library", "message": "m", "rerun_advised": {"candidate": "clumps"},
    ...      "candidates": [{"candidate": "clumps", "strength": 0.838, "p_value": 0.002}]}
    >>> judge_rerun(b, {"chi2_per_dof": 1.2, "p_value": 0.3, "fails": False, "runs": ["a"]}, 0.838)["verdict"]
    'refine'
    >>> b["next_level"] is None
    True
    """
    result["rerun"] = {"strength": float(strength), "chi2_per_dof": rerun["chi2_per_dof"],
                       "p_value": rerun["p_value"], "fails": bool(rerun["fails"]), "runs": list(rerun["runs"])}
    borderline = result["verdict"] == "not_in_library" and bool(result.get("rerun_advised"))
    if result["verdict"] != "match" and not borderline:
        return result
    top = result["candidates"][0]
    what = (f"its rerun at {strength:.4g} ({len(rerun['runs'])} runs) "
            f"{'fails' if rerun['fails'] else 'passes'}: chi2/dof {rerun['chi2_per_dof']:.3g}, p = {rerun['p_value']:.2g}")
    if not rerun["fails"] and not borderline:
        result["message"] += "; " + what
        return result           # a shape_level stays: the passing rerun does not test the shape
    nxt = refine_level(top, strength) if rerun["fails"] else None
    if rerun["fails"] and nxt is None:
        result["message"] += "; " + what + (" although the plan is refined to within "
                                            f"{100 * REFINE_MIN_SEGMENT:g} % of its span there: the miss is not the plan's")
        return result
    # refine: a failed rerun adds the level splitting the segment; a borderline fit's passing
    # rerun is itself the level the plan lacked
    was = (f"was borderline at {top['strength']:.4g} (p = {top['p_value']:.2g})" if borderline
           else f"matched at {top['strength']:.4g}")
    add = f"add a plan level at about {nxt:.4g}, join" if nxt is not None else "join"
    result["verdict"] = "refine"
    result["next_level"] = None if nxt is None else float(nxt)
    result["message"] = (f"{top['candidate']} {was}, but {what}: the plan's runs did not resolve the "
                         f"response there; {add} the rerun's runs to the plan (--runs) and diagnose again")
    return result


def as_json(result):
    """The diagnosis without internal objects (for ``diagnosis.json``)."""
    out = {k: v for k, v in result.items() if k not in ("candidates", "pairs")}
    out["pairs"] = [{k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in r.items()}
                    for r in result.get("pairs", [])]
    out["candidates"] = []
    for r in result["candidates"]:
        out["candidates"].append({k: (v.tolist() if isinstance(v, np.ndarray) else v)
                                  for k, v in r.items() if k != "model"})
    return out


# ---------------------------------------------------------------- from run folders


def _rows(runs):
    """Runs as replicates: row i holds the i-th run (by seed) of every (test, sample) group."""
    from .runs import group_by_test
    groups = group_by_test(runs)
    n = min(len(g) for g in groups.values())
    ordered = {k: sorted(g, key=lambda r: (r["seed"] is None, r["seed"], r["id"])) for k, g in groups.items()}
    return [[ordered[k][i] for k in sorted(ordered)] for i in range(n)]


def _vector(observables, row):
    """Measured and simulated point vectors of one replicate (a list of runs, one per group):
    ``(sim, meas, sigma, labels, observable names, (test, sample) per point, sigma_dof)``."""
    from .compare import simulated_points
    from .runs import group_by_test
    groups = group_by_test(row)
    sim, meas, sigma, labels, names, where, dof = [], [], [], [], [], [], []
    from .observables import key_label, observable_key
    for obs in observables:
        pts = simulated_points(obs, groups.get((obs["test"], obs["sample"])))
        if isinstance(pts, str):
            continue
        lab = key_label(observable_key(obs))
        sim.extend(pts["sim"])
        meas.extend(pts["meas"])
        sigma.extend(pts["sigma_meas"])
        dof.extend(pts["dof_meas"])
        if pts["x"] is None:
            labels.append(lab)
        else:
            labels.extend(f"{lab} at {v:g} {obs.get('x_units', '')}".rstrip() for v in pts["x"])
        names.extend([lab] * len(pts["sim"]))
        where.extend([(obs["test"], obs["sample"])] * len(pts["sim"]))
    return np.array(sim), np.array(meas), np.array(sigma), labels, names, where, np.array(dof, float)


def _extra_vector(row, measured):
    """Catalogue scalars the runs produce that are not measured: labels and values (for
    'separating'; bookkeeping numbers of the analysis JSON, e.g. Monte Carlo point counts, are no
    measurement)."""
    labels, values = [], []
    for r in row:
        for k, v in sorted({a: b for a, b in r["values"].items() if not isinstance(b, tuple)}.items()):
            lab = f"{k} [{r['kind']} {r['sample']}]"
            if lab not in measured:
                labels.append(lab)
                values.append(v)
    return labels, np.array(values, float)


def _baseline_of(baseline_runs):
    """{(test, sample): one baseline run}, after checking that the baseline is one model: the
    same effects everywhere and the same model settings within each test and sample."""
    from .candidates import model_diff
    from .errors import ScoriaInputError
    from .runs import group_by_test
    import json
    sets = {json.dumps(r["effects"], sort_keys=True) for r in baseline_runs}
    if len(sets) != 1:
        raise ScoriaInputError("--baseline: the runs have different effects: " + "; ".join(sorted(sets)))
    first = {}
    for key, group in group_by_test(baseline_runs).items():
        first[key] = group[0]
        for r in group[1:]:
            d = model_diff(r, group[0])
            if d:
                k = next(iter(d))
                raise ScoriaInputError(f"--baseline: {r['dir']} and {group[0]['dir']} are different "
                                       f"models ({k}: {d[k]!r} vs {model_diff(group[0], r)[k]!r})")
    return first


def rerun_strength(result, baseline_runs, rerun_runs, candidates=None):
    """The strength of the top candidate of ``result`` that the runs ``rerun_runs`` were made at
    (``scoria diagnose --rerun``); ScoriaInputError naming the first run that is not of that
    candidate, or when they are at different strengths (more than POOL_LEVELS of the plan's span
    apart)."""
    from .candidates import candidates_of, default_candidates, model_diff
    from .errors import ScoriaInputError
    top = result["candidates"][0] if result["candidates"] else None
    if top is None or top.get("kind") == "categorical":
        raise ScoriaInputError("--rerun: the diagnosis has no candidate with a strength to rerun")
    base_of = _baseline_of(baseline_runs)
    cands = list(candidates) if candidates is not None else default_candidates(baseline_runs[0]["effects"])
    strengths = []
    for r in rerun_runs:
        base = base_of.get((r["kind"], r["sample"]))
        hits = candidates_of(model_diff(r, base), cands, base) if base is not None else []
        s = [v for c, v in hits if c.name == top["candidate"]]
        if not s:
            raise ScoriaInputError(f"--rerun {r['dir']}: not a run of {top['candidate']} (the diagnosis's best "
                                   "candidate) one change away from the baseline")
        strengths.append(float(s[0]))
    lo, hi = top["model"].range
    if max(strengths) - min(strengths) > POOL_LEVELS * max(hi - lo, 1e-300):
        raise ScoriaInputError(f"--rerun: the runs are at different strengths of {top['candidate']} "
                               f"({min(strengths):.4g} to {max(strengths):.4g}): a rerun is one strength")
    return float(np.mean(strengths))


def _evidence(point_groups, base_terms, terms):
    """Per (test, sample): the chi^2 of the baseline and of the candidate there, and which test
    carried the evidence (the largest drop of chi^2)."""
    rows = {}
    for g, b, c in zip(point_groups, base_terms, terms):
        row = rows.setdefault(g, {"test": g[0], "sample": g[1], "points": 0, "chi2_baseline": 0.0,
                                  "chi2_candidate": 0.0})
        row["points"] += 1
        row["chi2_baseline"] += float(b)
        row["chi2_candidate"] += float(c)
    out = sorted(rows.values(), key=lambda r: r["chi2_candidate"] - r["chi2_baseline"])
    for r in out:
        r["delta_chi2"] = r["chi2_baseline"] - r["chi2_candidate"]
    return out


def diagnose_runs(observables, baseline_runs, plan_runs, candidates=None):
    """:func:`diagnose_arrays` on run folders (as loaded by :func:`scoria.runs.load_all`).

    The baseline runs must be one model (:func:`_baseline_of`); each plan run belongs to the
    candidate its model differs by (:func:`scoria.candidates.candidate_of`); plan runs with the
    baseline's model join it. ``candidates``: list of :class:`scoria.candidates.Candidate`
    (default: the library's effects the baseline lacks). Runs of no candidate go to ``ignored``.
    A reading candidate's runs are the baseline runs read at its levels (:mod:`scoria.readings`;
    they count in ``n_read``, not in ``n_simulations``).
    Every test and sample measured counts in one chi^2; each candidate's ``evidence`` says how
    much each (test, sample) contributed, ``carried_by`` the one that contributed most.
    """
    from .candidates import candidates_of, default_candidates, model_diff, neutral_of, strength_bounds
    from .errors import ScoriaInputError
    base_of = _baseline_of(baseline_runs)
    base_fx = baseline_runs[0]["effects"]
    cand_list = list(candidates) if candidates is not None else default_candidates(base_fx)
    known = {r["dir"] for r in baseline_runs}
    baseline_runs = list(baseline_runs)
    by_level, ignored, neutral, of_name, used = {}, [], {}, {c.name: c for c in cand_list}, set()
    for r in plan_runs:
        if r["dir"] in known:
            continue
        base = base_of.get((r["kind"], r["sample"]))
        diff = model_diff(r, base) if base is not None else None
        if diff == {}:
            baseline_runs.append(r)
            continue
        hits = candidates_of(diff, cand_list, base) if diff else []
        if not hits:
            ignored.append(r["id"])
            continue
        used.add(r["dir"])
        for c, s in hits:
            by_level.setdefault(c.name, {}).setdefault(s, []).append(r)
            neutral[c.name] = neutral_of(c, base)
    derived = 0
    cache = {}
    for c in cand_list:                     # a reading: the baseline's runs read another way
        if c.kind != "reading":
            continue
        from .readings import reading_runs
        for r in reading_runs(baseline_runs, c, cache):
            base = base_of[(r["kind"], r["sample"])]
            for cand, s in candidates_of(model_diff(r, base), [c], base):
                by_level.setdefault(cand.name, {}).setdefault(s, []).append(r)
                neutral[cand.name] = neutral_of(cand, base)
            derived += 1
    brows = _rows(baseline_runs)
    bvecs = [_vector(observables, row) for row in brows]
    _, meas, sigma, labels, names = bvecs[0][:5]
    point_groups = bvecs[0][5]
    if not labels:
        raise ScoriaInputError("the baseline runs produce none of the measured observables")
    cands, xcands = {}, {}
    xlabels, _ = _extra_vector(brows[0], set(labels))
    for name, levels in by_level.items():
        pts, xpts = [], []
        for s, runs in sorted(levels.items()):
            for row in _rows(runs):
                v = _vector(observables, row)
                if v[3] != labels:
                    raise ScoriaInputError(f"plan runs of {name} at {s:g} do not produce the same "
                                           f"observables as the baseline (every measured test and "
                                           f"sample needs its runs): {', '.join(r['id'] for r in row)}")
                pts.append((s, v[0]))
                xl, xv = _extra_vector(row, set(labels))
                if xl == xlabels:
                    xpts.append((s, xv))
        if neutral[name] is None and len(levels) < 2:
            raise ScoriaInputError(f"candidate {name}: its curve is fitted to its own runs (it has context, "
                                   f"or the baseline is no point of its axis) "
                                   f"and they are at one level only ({next(iter(levels)):g}): run two or more")
        cands[name] = pts
        xcands[name] = xpts
    xbase = [(_extra_vector(row, set(labels))) for row in brows]
    xbase = np.array([v for lab, v in xbase if lab == xlabels]) if xlabels else np.zeros((len(brows), 0))
    bounds = {n: strength_bounds(of_name[n], neutral[n]) for n in cands}
    for n in cands:
        # an effect the baseline has unbounded (UNCAPPED_WITH): past the strongest level the response
        # must return to the baseline's, at infinity, which a line through the levels does not do, so
        # the search stops at that level (the paper-gap diagnosis on smoke, results/paper_gap/
        # twist_free_smoke, had extrapolated noise to eta_twist 0.625 before)
        if _uncapped(n, neutral[n]):
            lo, hi = bounds[n] or (None, None)
            top = max(by_level[n])
            bounds[n] = (lo, top if hi is None else min(hi, top))
    result = diagnose_arrays(meas, sigma, labels, np.array([v[0] for v in bvecs]), cands, neutral,
                             observable_of=names,
                             extra=(xlabels, xbase, xcands) if xlabels and len(xbase) else None,
                             categorical={n for n in cands if of_name[n].kind == "categorical"},
                             replicated={n for n in cands if of_name[n].kind == "reading"},
                             bounds=bounds, sigma_dof=bvecs[0][6])
    for r in result["candidates"]:
        c = of_name[r["candidate"]]
        r.update(key=c.key, param=c.key.split(".", 1)[1] if c.kind == "effect" else c.key,
                 kind=c.kind, context=c.context,
                 level=c.levels[0] if c.kind == "categorical" else None,
                 evidence=_evidence(point_groups, result["baseline"]["terms"], r["terms"]))
        top = max(r["evidence"], key=lambda e: e["delta_chi2"])
        r["carried_by"] = f"{top['test']} {top['sample']}" if top["delta_chi2"] > 0 else None
    for r in result["pairs"]:
        r["evidence"] = _evidence(point_groups, result["baseline"]["terms"], r["terms"])
    result["ignored"] = ignored
    result["baseline_effects"] = base_fx
    result["n_simulations"] = len(baseline_runs) + len(used)
    result["n_read"] = derived              # runs read another way (readings): no simulations
    return result
