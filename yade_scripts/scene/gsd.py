"""Grain size distributions (GSD) as sieve curves, and sphere sizes sampled by mass from them.

Definition: a sieve curve is the cumulative MASS fraction passing, P(D) in %, given at sieve
sizes D (mm). Between sieves P is interpolated linearly in log(D) (the usual semi-log plot of a
sieve curve), so D_x (the size with x % passing) is found by inverse log-linear interpolation.
Cu = D60 / D10 and Cc = D30^2 / (D10 * D60).

Pure Python + numpy (no yade import): used by the launcher, the yade scripts and the tests.

Example
-------
>>> sizes, passing = [2.0, 4.75, 9.5, 19.05], [0.0, 20.0, 60.0, 100.0]
>>> round(diameter_at(sizes, passing, 60.0), 2)
9.5
"""
import math

import numpy as np


def check_curve(sizes_mm, passing_percent, where="gsd"):
    """Return (sizes, passing) as float arrays sorted by size, or raise ValueError naming ``where``.

    A valid curve has >= 2 points, strictly increasing positive sizes, non-decreasing passing
    from 0 % at Dmin (first sieve) to 100 % at Dmax (last sieve).
    """
    d = np.asarray(sizes_mm, dtype=float)
    p = np.asarray(passing_percent, dtype=float)
    if d.ndim != 1 or d.shape != p.shape or d.size < 2:
        raise ValueError(f"{where}: sieve_mm and passing_percent must be lists of equal length >= 2")
    order = np.argsort(d)
    d, p = d[order], p[order]
    if not np.all(np.isfinite(d)) or not np.all(np.isfinite(p)) or d[0] <= 0:
        raise ValueError(f"{where}.sieve_mm: sizes must be finite and > 0")
    if np.any(np.diff(d) <= 0):
        raise ValueError(f"{where}.sieve_mm: sieve sizes must be distinct")
    if np.any(np.diff(p) < 0):
        bad = int(np.argmax(np.diff(p) < 0))
        raise ValueError(f"{where}.passing_percent: not monotone (passing decreases from "
                         f"{p[bad]:g} % at {d[bad]:g} mm to {p[bad + 1]:g} % at {d[bad + 1]:g} mm)")
    if abs(p[0]) > 1e-9:
        raise ValueError(f"{where}.passing_percent: no Dmin (the smallest sieve must have 0 % passing,"
                         f" got {p[0]:g} % at {d[0]:g} mm)")
    if abs(p[-1] - 100.0) > 1e-9:
        raise ValueError(f"{where}.passing_percent: no Dmax (the largest sieve must have 100 % passing,"
                         f" got {p[-1]:g} % at {d[-1]:g} mm)")
    return d, p


def passing_at(sizes_mm, passing_percent, d_mm):
    """% passing at size(s) ``d_mm`` (log-linear interpolation; 0 below Dmin, 100 above Dmax)."""
    d, p = check_curve(sizes_mm, passing_percent)
    return np.interp(np.log(np.asarray(d_mm, dtype=float)), np.log(d), p)


def diameter_at(sizes_mm, passing_percent, percent):
    """D_x in mm: the size with ``percent`` % passing (inverse log-linear interpolation)."""
    d, p = check_curve(sizes_mm, passing_percent)
    # flat stretches (equal passing) would make the inverse ambiguous: take the first size
    keep = np.concatenate([[True], np.diff(p) > 0])
    return float(np.exp(np.interp(percent, p[keep], np.log(d[keep]))))


def coefficients(sizes_mm, passing_percent):
    """Dict with Dmin, D10, D30, D60, Dmax (mm), Cu and Cc of a sieve curve.

    >>> c = coefficients([1.0, 10.0], [0.0, 100.0]); round(c["D60"], 3), round(c["Cu"], 3)
    (3.981, 3.162)
    """
    d, p = check_curve(sizes_mm, passing_percent)
    d10, d30, d60 = (diameter_at(d, p, x) for x in (10.0, 30.0, 60.0))
    return {"Dmin": float(d[0]), "D10": d10, "D30": d30, "D60": d60, "Dmax": float(d[-1]),
            "Cu": d60 / d10, "Cc": d30 ** 2 / (d10 * d60)}


def truncate_below(sizes_mm, passing_percent, dcut_mm):
    """The curve of the material retained above ``dcut_mm`` (fines removed), renormalised to 100 %.

    Definition: P'(D) = (P(D) - P(dcut)) / (100 - P(dcut)) * 100 for D >= dcut.
    ``dcut_mm`` <= Dmin returns the curve unchanged.
    """
    d, p = check_curve(sizes_mm, passing_percent)
    if dcut_mm is None or dcut_mm <= d[0]:
        return d.tolist(), p.tolist()
    if dcut_mm >= d[-1]:
        raise ValueError(f"gsd truncation at {dcut_mm} mm removes the whole curve (Dmax {d[-1]} mm)")
    pc = float(passing_at(d, p, dcut_mm))
    keep = d > dcut_mm
    d2 = np.concatenate([[dcut_mm], d[keep]])
    p2 = (np.concatenate([[pc], p[keep]]) - pc) / (100.0 - pc) * 100.0
    return d2.tolist(), p2.tolist()


def spheres_per_solid_volume(sizes_mm, passing_percent):
    """Expected number of spheres per m^3 of solid for a curve (sizes in mm), as sampled here."""
    return _mass_mean(sizes_mm, passing_percent, _mean_inverse_volume)


def intercepts_per_area(sizes_mm, passing_percent, porosity):
    """Expected number of grains a plane cuts per m^2 of a packing of this curve (1/m^2).

    Definition (Auvinet 1986, the paper's Figure 11): N_A = N_V E[D], the spheres per m^3 of
    packing times their number-mean diameter, with N_V = (1 - n) / E[V] for porosity n. With the
    mass uniform in log D inside each sieve interval, N_A = (1 - n) (6 / pi) E_mass[1 / D^2].

    Example: a near-uniform 10 mm curve at n = 0.4 gives (1 - n) 6 / (pi D^2) ~ 11,459 /m^2.

    >>> round(intercepts_per_area([9.999, 10.001], [0.0, 100.0], 0.4))
    11459
    """
    if not 0.0 <= porosity < 1.0:
        raise ValueError(f"porosity {porosity!r}: must be in [0, 1)")
    e_inv_d2 = _mass_mean(sizes_mm, passing_percent,
                          lambda d1, d2: (d1 ** -2 - d2 ** -2) / (2.0 * math.log(d2 / d1)))
    return (1.0 - porosity) * 6.0 / math.pi * e_inv_d2


def _mass_mean(sizes_mm, passing_percent, interval_mean):
    """E_mass[f(D)] of a curve: each sieve interval's mass fraction times ``interval_mean(d1, d2)``,
    the mean of f over [d1, d2] (m) with the mass uniform in log D."""
    d, p = check_curve(sizes_mm, passing_percent)
    dm = d * 1e-3
    return sum((p[i + 1] - p[i]) / 100.0 * interval_mean(dm[i], dm[i + 1])
               for i in range(d.size - 1) if p[i + 1] > p[i])


def _mean_inverse_volume(d1, d2):
    """E[1 / (pi/6 D^3)] when the MASS in [d1, d2] is uniform in log D."""
    return (d1 ** -3 - d2 ** -3) / (3.0 * math.log(d2 / d1)) * 6.0 / math.pi


def _draw_in_interval(rng, d1, d2, n):
    """``n`` diameters in [d1, d2] whose number density makes the MASS uniform in log D.

    Mass uniform in log D means number density per log D proportional to D^-3, i.e. u = D^-3 is
    uniform between d2^-3 and d1^-3 (inverse transform sampling).
    """
    u = rng.uniform(0.0, 1.0, n)
    return (d1 ** -3 + u * (d2 ** -3 - d1 ** -3)) ** (-1.0 / 3.0)


def sample_diameters(sizes_mm, passing_percent, solid_volume, seed):
    """Sphere diameters (m) whose total volume is ``solid_volume`` (m^3), sampled BY MASS.

    Each sieve interval [D_i, D_i+1] receives the volume quota (P_i+1 - P_i)/100 * solid_volume
    and is filled with spheres drawn from that interval (mass uniform in log D, matching the
    log-linear interpolation) until the quota is reached, the last sphere being kept only if that
    brings the interval's volume closer to its quota. So the mass GSD follows the sieve curve
    interval by interval; reproducible from ``seed`` (numpy PCG64).

    >>> d = sample_diameters([2.0, 4.0], [0.0, 100.0], 1e-5, seed=1)
    >>> bool(d.min() >= 2e-3 and d.max() <= 4e-3)
    True
    """
    d, p = check_curve(sizes_mm, passing_percent)
    dm = d * 1e-3
    rng = np.random.default_rng(int(seed))
    out = []
    for i in range(d.size - 1):
        quota = (p[i + 1] - p[i]) / 100.0 * solid_volume
        if quota <= 0:
            continue
        expected = quota * _mean_inverse_volume(dm[i], dm[i + 1])
        batch = max(16, int(expected * 1.3) + 16)
        got, vol = [], 0.0
        while True:
            for x in _draw_in_interval(rng, dm[i], dm[i + 1], batch):
                v = math.pi / 6.0 * x ** 3
                if vol + v > quota:
                    if (vol + v - quota) < (quota - vol):
                        got.append(x)
                        vol += v
                    break
                got.append(x)
                vol += v
            else:
                continue
            break
        out.extend(got)
    return np.array(out)


def mass_passing(diameters_m, sieve_mm):
    """% of the spheres' mass (volume) passing each sieve: sum of D^3 with D <= sieve."""
    dd = np.asarray(diameters_m, dtype=float) * 1e3
    w = dd ** 3
    total = w.sum()
    return np.array([w[dd <= s * (1 + 1e-9)].sum() / total * 100.0 for s in sieve_mm])
