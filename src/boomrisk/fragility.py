"""Breakage statistics of a study: P_b per boom with its precision, fragility curves, where the risk comes from.

The per-boom breakage probability is the mean of the samples' ``p_break`` (conditional Monte
Carlo, breakage.md 3), reported with a normal interval on the mean (the sample standard
deviation over sqrt(n)), its relative half-width and its effective sample size
(sum p)^2 / sum p^2, which says how many samples carry the mean: below
``analysis.min_effective_samples`` (default 100) the interval is flagged, since a mean carried
by a handful of samples has an interval that undercovers. The interval assumes independent
samples: exact in the limit for the random design, and usually conservative for Latin
hypercube and scrambled Sobol designs (not guaranteed for Sobol). The plain count of ``broken``
panes, with the study's binomial interval, stands beside it.

Fragility curves need no solver call: DMF does not depend on p, so P(break | p = x) =
E[F_R(x DMF)] is an average over the same samples for every x ("fixed"), and the curve "at
nominal overpressure" scales each sample's p by x / median(p), keeping the scenario's scatter.

References
----------
.. [1] ``shared/docs/breakage.md``, section 3.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy import special

from boomrisk.breakage import PaneClass
from boomrisk.glass import PSF

__all__ = ["mean_estimate", "fragility_grid", "fragility_table", "breakage_table", "MEAN_METHOD"]

MEAN_METHOD = "normal interval on the mean of p_break (conditional Monte Carlo)"
#: What the interval's coverage is for each design (said beside every such estimate).
COVERAGE_NOTE = {"random": "near-nominal for independent samples",
                 "lhs": "usually conservative for a Latin hypercube design",
                 "sobol": "usually conservative for a scrambled Sobol design (not guaranteed)"}


def _z(confidence):
    return float(special.ndtri(0.5 + confidence / 2.0))


def mean_estimate(values, confidence=0.95, min_effective=100.0) -> dict:
    """Mean of probabilities with a normal interval, relative half-width and effective sample size.

    Returns ``{p, ci_low, ci_high, n, relative_half_width, effective_n, flagged, method}``; the
    lower limit is truncated at 0. ``flagged``: effective_n below ``min_effective``.
    """
    values = np.asarray(values, dtype=float)
    n = values.size
    if n == 0:
        return {"p": math.nan, "ci_low": math.nan, "ci_high": math.nan, "n": 0, "relative_half_width": math.nan,
                "effective_n": 0.0, "flagged": True, "method": MEAN_METHOD}
    total = float(np.sum(values))
    mean = total / n
    sd = float(np.std(values, ddof=1)) if n > 1 else math.inf
    half = _z(confidence) * sd / math.sqrt(n)
    squares = float(np.sum(values * values))
    effective = total * total / squares if squares > 0 else 0.0
    return {"p": mean, "ci_low": max(0.0, mean - half), "ci_high": mean + half, "n": int(n),
            "relative_half_width": half / mean if mean > 0 else math.inf, "effective_n": effective,
            "flagged": bool(effective < min_effective), "method": MEAN_METHOD}


def fragility_grid(analysis, median_psf) -> np.ndarray:
    """Overpressures (psf) of the fragility curves: log-spaced, plus ``at_psf`` and the scenario's median."""
    grid = analysis["fragility"]
    points = np.geomspace(grid["start_psf"], grid["stop_psf"], grid["num"])
    return np.unique(np.concatenate([points, grid["at_psf"], [median_psf]]))


def _unit_terms(unit_load, pane: PaneClass):
    """Per-sample factors of the class's CDF that do not depend on x: w = (L1 / q0)^beta (Weibull),
    or (ln L1 - ln median) / sigma (log-normal), L1 the duration-normalised load per Pa."""
    with np.errstate(divide="ignore", over="ignore"):
        if pane.model == "weibull":
            return np.exp(pane.shape * (np.log(unit_load) - math.log(pane.scale_pa)))
        return (np.log(unit_load) - math.log(pane.scale_pa)) / pane.shape


def _class_probability(terms, x_pa, pane: PaneClass, share, factor):
    """Mixture F at loads x * L1 from :func:`_unit_terms` (one multiplication and one or two expm1 a sample)."""
    if pane.model == "weibull":
        z = terms * x_pa**pane.shape
        normal = -np.expm1(-z)
        weak = -np.expm1(-z * factor ** (-pane.shape)) if share > 0 else 0.0
    else:
        arg = terms + math.log(x_pa) / pane.shape
        normal = special.ndtr(arg)
        weak = special.ndtr(arg - math.log(factor) / pane.shape) if share > 0 else 0.0
    return (1.0 - share) * normal + share * weak


def fragility_table(data, panes, prestressed, median_pa, analysis) -> pd.DataFrame:
    """Both fragility curves per pane class and for the mix, with intervals, over :func:`fragility_grid`.

    ``data`` holds per-sample ``dmf``, ``overpressure_pa``, ``load_duration_s`` and ``pane_class``
    (index). Columns: curve (fixed | nominal), pane_class (a name or "all"), overpressure_psf,
    overpressure_pa, and the fields of :func:`mean_estimate`.
    """
    share, factor = prestressed["share"], prestressed["strength_factor"]
    confidence, min_effective = analysis["confidence"], analysis["min_effective_samples"]
    grid_psf = fragility_grid(analysis, median_pa / PSF)
    rows = []
    groups = [("all", slice(None))] + [(p.name, data["pane_class"] == k) for k, p in enumerate(panes)]
    for curve in ("fixed", "nominal"):
        units = []
        for k, pane in enumerate(panes):
            mask = data["pane_class"] == k
            gain = (data["load_duration_s"][mask] / pane.reference_s) ** (1.0 / pane.duration_exponent)
            unit = data["dmf"][mask] * gain
            if curve == "nominal":
                unit = unit * data["overpressure_pa"][mask] / median_pa
            units.append((mask, _unit_terms(unit, pane)))
        values = np.empty(data["dmf"].size)  # one grid point at a time: memory of one column
        for x in grid_psf:
            for (mask, unit), pane in zip(units, panes):
                values[mask] = _class_probability(unit, x * PSF, pane, share, factor)
            for name, mask in groups:
                est = mean_estimate(values[mask], confidence, min_effective)
                rows.append({"curve": curve, "pane_class": name, "overpressure_psf": float(x),
                             "overpressure_pa": float(x * PSF), **est})
    return pd.DataFrame(rows)


def breakage_table(data, panes, analysis) -> pd.DataFrame:
    """P_b by pane class, nu band, effect group and overpressure band, and the share of P_b each carries.

    Columns: grouping, label, the fields of :func:`mean_estimate`, ``share_of_p_break`` (the
    group's sum of p_break over the study's), ``k_broken`` (the plain count) and ``sampled_share``.
    """
    p = data["p_break"]
    total = float(np.sum(p))
    confidence, min_effective = analysis["confidence"], analysis["min_effective_samples"]
    groups = [("overall", "all", np.ones(p.size, dtype=bool))]
    groups += [("pane class", pane.name, data["pane_class"] == k) for k, pane in enumerate(panes)]
    edges = analysis["nu_bands"]
    for a, b in zip(edges[:-1], edges[1:]):
        groups.append(("nu band", f"{a:g} <= nu < {'inf' if b >= 1e8 else f'{b:g}'}", (data["nu"] >= a) & (data["nu"] < b)))
    peaked, repeated = data["peaked"], data["repeated"]
    for label, mask in (("plain", ~peaked & ~repeated), ("peaked", peaked & ~repeated),
                        ("repeated", ~peaked & repeated), ("peaked and repeated", peaked & repeated)):
        groups.append(("effect group", label, mask))
    psf = data["overpressure_pa"] / PSF
    edges = analysis["overpressure_bands_psf"]
    for a, b in zip(edges[:-1], edges[1:]):
        label = f"{a:g} <= p < {'inf' if b >= 1e8 else f'{b:g}'} psf"
        groups.append(("overpressure band", label, (psf >= a) & (psf < b)))
    rows = []
    for grouping, label, mask in groups:
        if not mask.any():
            continue
        est = mean_estimate(p[mask], confidence, min_effective)
        rows.append({"grouping": grouping, "label": label, **est,
                     "share_of_p_break": float(np.sum(p[mask])) / total if total > 0 else math.nan,
                     "k_broken": int(np.count_nonzero(data["broken"][mask])),
                     "sampled_share": float(mask.mean())})
    return pd.DataFrame(rows)
