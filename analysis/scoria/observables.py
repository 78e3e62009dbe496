"""The observable catalogue: every quantity a measurement can give and a run is compared on.

Definition: an observable is a field of the analysis JSON (``scoria analyze``, ``scoria repose``)
named in :data:`SCALARS` (units, uncertainty sibling) or :data:`CURVES` (x and y keys and
units); its identity in a comparison is ``(name, test, sample)`` (:func:`observable_key`).
Used by the measurements files, ``compare``, ``diagnose`` and ``history``.

>>> expected_units("porosity"), expected_units("gamma_alpha")
(('1', None), ('1/sr', 'deg'))
>>> key_label(("porosity", "specimen", "sample1"))
'porosity [specimen sample1]'
"""
import math

import numpy as np

#: Scalar observables: analysis-JSON key -> (units, key of its uncertainty sibling or None).
SCALARS = {
    "porosity": ("1", "porosity_ci95"),
    "coordination_number": ("1", None),
    "coordination_number_no_rattlers": ("1", None),
    "coordination_number_with_walls": ("1", None),
    # all spheres of the specimen, not only the cmc: analysis JSON coordination_all.coordination_number
    "coordination_number_all": ("1", None),
    "fabric_anisotropy": ("1", None),
    "rattler_fraction": ("1", None),          # spheres of the cmc with < 2 sphere contacts
    "rattler_fraction_all": ("1", None),      # the same over all spheres
    # scoria.depth: exact for the packing, so their uncertainty is the seed scatter
    "porosity_lower_half": ("1", None),
    "floor_load_fraction": ("1", None),       # floor's normal forces / grains' weight (Janssen)
    "psd_mean_over_dmax": ("1", None),
    "psd_median_over_dmax": ("1", None),
    "cmc_edge_over_dmax": ("1", None),
    "S3": ("1/m", None),
    "sigma_n_empirical": ("1", None),
    "angle_of_repose_deg": ("deg", "angle_of_repose_ci95"),
    "heap_height": ("m", None),
    "heap_base_diameter": ("m", None),
    # heap height / the filled column's height (1 - the slump ratio): ~1 when the column stood
    "height_retained": ("1", None),
    # the grains' mean downward force on the rising cylinder over their weight, first 30 % of the
    # lift (scoria.repose.lift_drag): the wall friction at its limit
    "cylinder_drag_fraction": ("1", None),
    # A model input rather than an output: compared with the grain density the run used
    # (meta.yaml params material.density / 1000 kg/m^3), a check that the model matches the lab.
    "Gs": ("1", None),
}

#: Curve observables: analysis-JSON key -> (x key, y key, x units, y units).
CURVES = {
    "gamma_alpha": ("alpha_deg", "gamma", "deg", "1/sr"),
    "gsd": ("sieve_mm", "passing_sim", "mm", "%"),
    "homogeneity": ("z_over_dmin", "grains_per_area", "1", "1/m^2"),
    "psd": ("p", "F3V", "m", "1"),
    "intrusion": ("p", "volume_fraction", "m", "1"),
    "porosity_profile": ("z_over_dmax", "porosity", "1", "1"),
    "coordination_profile": ("z_over_dmax", "coordination_number", "1", "1"),
}

OBSERVABLES = tuple(SCALARS) + tuple(CURVES)
#: Physical range of the values (scalars) or y (curves) where the observable has one: a value
#: outside is a unit or typing error (porosity 41 is a percentage, not a fraction).
VALUE_RANGES = {
    "porosity": (0.0, 1.0), "coordination_number": (0.0, None),
    "coordination_number_no_rattlers": (0.0, None), "coordination_number_with_walls": (0.0, None),
    "coordination_number_all": (0.0, None), "fabric_anisotropy": (0.0, None),
    "psd_mean_over_dmax": (0.0, None), "psd_median_over_dmax": (0.0, None),
    "cmc_edge_over_dmax": (0.0, None), "S3": (0.0, None), "sigma_n_empirical": (0.0, None),
    "angle_of_repose_deg": (0.0, 90.0), "heap_height": (0.0, None), "heap_base_diameter": (0.0, None),
    "height_retained": (0.0, None), "cylinder_drag_fraction": (None, None), "Gs": (0.0, None), "gamma_alpha": (0.0, None), "gsd": (0.0, 100.0),
    "homogeneity": (0.0, None),
    "psd": (0.0, 1.0), "intrusion": (0.0, 1.0),
    "rattler_fraction": (0.0, 1.0), "rattler_fraction_all": (0.0, 1.0), "porosity_lower_half": (0.0, 1.0),
    "floor_load_fraction": (0.0, None), "porosity_profile": (0.0, 1.0), "coordination_profile": (0.0, None),
}

def is_finite_number(v):
    """True for an int or float (not a bool) that is neither NaN nor infinite: what every
    observable value, sigma and residual must be.

    >>> is_finite_number(0.39), is_finite_number(float("nan")), is_finite_number(True)
    (True, False, False)
    """
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def expected_units(name):
    """``(units, x_units)`` of observable ``name`` from the catalogue (x_units None for scalars)."""
    if name in CURVES:
        return CURVES[name][3], CURVES[name][2]
    return SCALARS[name][0], None


def observable_key(entry):
    """The identity of an observable: ``(name, test, sample)``, e.g. ``('porosity', 'specimen', 'sample1')``."""
    return (entry["name"], entry["test"], entry["sample"])


def key_label(key):
    """Human label of an observable key, e.g. ``'porosity [specimen sample1]'``."""
    return f"{key[0]} [{key[1]} {key[2]}]"


def simulated_statistic(group, name):
    """Mean and uncertainty of observable ``name`` over a group of runs of one test and sample.

    Returns ``(x, mean, scatter, sigma_of_mean)`` (``x`` is None for scalars) or None when no run
    of the group has the observable. ``scatter`` is the seed-to-seed standard deviation when
    there are >= 2 runs, else the run's own Monte Carlo sigma (0 if it has none); the uncertainty
    of the mean is ``scatter / sqrt(n)`` (for one run: its Monte Carlo sigma).
    """
    values = [r["values"][name] for r in group if name in r["values"]]
    if not values:
        return None
    if name in CURVES:
        x = np.asarray(values[0][0], float)
        ys = np.array([np.interp(x, np.asarray(v[0], float), np.asarray(v[1], float)) for v in values])
    else:
        x = None
        ys = np.array(values, float)
    mean = ys.mean(axis=0)
    if len(ys) >= 2:
        scatter = ys.std(axis=0, ddof=1)
        return x, mean, scatter, scatter / math.sqrt(len(ys))
    mc = [r["sigmas"].get(name, 0.0) for r in group if name in r["values"]][0]
    scatter = np.broadcast_to(np.asarray(mc, float), mean.shape).copy() if x is not None else float(mc)
    return x, mean, scatter, scatter
