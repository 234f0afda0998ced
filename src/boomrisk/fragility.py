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


def estimate_from_moments(n, mean, m2, confidence=0.95, min_effective=100.0) -> dict:
    """:func:`mean_estimate` from the count, mean and sum of squared deviations of the values."""
    n = int(n)
    if n == 0:
        return {"p": math.nan, "ci_low": math.nan, "ci_high": math.nan, "n": 0, "relative_half_width": math.nan,
                "effective_n": 0.0, "flagged": True, "method": MEAN_METHOD}
    sd = math.sqrt(m2 / (n - 1)) if n > 1 else math.inf
    half = _z(confidence) * sd / math.sqrt(n)
    squares = m2 + n * mean * mean
    effective = (n * mean) ** 2 / squares if squares > 0 else 0.0
    return {"p": mean, "ci_low": max(0.0, mean - half), "ci_high": mean + half, "n": n,
            "relative_half_width": half / mean if mean > 0 else math.inf, "effective_n": effective,
            "flagged": bool(effective < min_effective), "method": MEAN_METHOD}


def mean_estimate(values, confidence=0.95, min_effective=100.0) -> dict:
    """Mean of probabilities with a normal interval, relative half-width and effective sample size.

    Returns ``{p, ci_low, ci_high, n, relative_half_width, effective_n, flagged, method}``; the
    lower limit is truncated at 0. ``flagged``: effective_n below ``min_effective``.
    """
    values = np.asarray(values, dtype=float)
    if values.size == 0:
        return estimate_from_moments(0, 0.0, 0.0, confidence, min_effective)
    mean = float(np.mean(values))
    m2 = float(np.sum((values - mean) ** 2))
    return estimate_from_moments(values.size, mean, m2, confidence, min_effective)


def fragility_grid(analysis, median_psf) -> np.ndarray:
    """Overpressures (psf) of the fragility curves: log-spaced, plus ``at_psf`` and the scenario's median."""
    grid = analysis["fragility"]
    points = np.geomspace(grid["start_psf"], grid["stop_psf"], grid["num"])
    return np.unique(np.concatenate([points, grid["at_psf"], [median_psf]]))


def fragility_table(data, panes, prestressed, median_pa, analysis) -> pd.DataFrame:
    """Both fragility curves per pane class and for the mix, with intervals, over :func:`fragility_grid`.

    ``data`` holds per-sample ``dmf``, ``overpressure_pa``, ``load_duration_s`` and ``pane_class``
    (index). Columns: curve (fixed | nominal), pane_class (a name or "all"), overpressure_psf,
    overpressure_pa, and the fields of :func:`mean_estimate`. One compiled pass per grid point
    (:func:`boomrisk._binning.fragility_moments`): the memory of one column, and the same
    numbers whatever the number of threads.
    """
    from boomrisk._binning import _merge, fragility_moments, fragility_terms

    share, factor = prestressed["share"], prestressed["strength_factor"]
    confidence, min_effective = analysis["confidence"], analysis["min_effective_samples"]
    grid_psf = fragility_grid(analysis, median_pa / PSF)
    group = data["pane_class"]
    classes = [(p.model == "weibull", p.shape) for p in panes]
    rows = []
    for curve in ("fixed", "nominal"):
        pressure = 1.0 if curve == "fixed" else data["overpressure_pa"] / median_pa
        terms = fragility_terms(data["dmf"], data["load_duration_s"], pressure, group, panes)
        del pressure
        for x in grid_psf:
            moments = fragility_moments(terms, group, classes, x * PSF, share, factor)
            total = (0.0, 0.0, 0.0)
            for m in moments:
                total = _merge(*total, *m)
            for name, m in [("all", total)] + [(p.name, moments[k]) for k, p in enumerate(panes)]:
                rows.append({"curve": curve, "pane_class": name, "overpressure_psf": float(x),
                             "overpressure_pa": float(x * PSF),
                             **estimate_from_moments(*m, confidence, min_effective)})
    return pd.DataFrame(rows)


def breakage_table(data, panes, analysis) -> pd.DataFrame:
    """P_b by pane class, nu band, effect group and overpressure band, and the share of P_b each carries.

    Columns: grouping, label, the fields of :func:`mean_estimate`, ``share_of_p_break`` (the
    group's sum of p_break over the study's), ``k_broken`` (the plain count) and ``sampled_share``.
    """
    p = data["p_break"]
    total = float(np.sum(p))
    confidence, min_effective = analysis["confidence"], analysis["min_effective_samples"]

    def groups():  # one mask at a time (memory)
        yield "overall", "all", np.ones(p.size, dtype=bool)
        for k, pane in enumerate(panes):
            yield "pane class", pane.name, data["pane_class"] == k
        edges = analysis["nu_bands"]
        for a, b in zip(edges[:-1], edges[1:]):
            yield "nu band", f"{a:g} <= nu < {'inf' if b >= 1e8 else f'{b:g}'}", (data["nu"] >= a) & (data["nu"] < b)
        peaked, repeated = data["peaked"], data["repeated"]
        yield "effect group", "plain", ~peaked & ~repeated
        yield "effect group", "peaked", peaked & ~repeated
        yield "effect group", "repeated", ~peaked & repeated
        yield "effect group", "peaked and repeated", peaked & repeated
        edges = np.asarray(analysis["overpressure_bands_psf"]) * PSF
        for a, b in zip(edges[:-1], edges[1:]):
            label = f"{a / PSF:g} <= p < {'inf' if b >= 1e8 * PSF else f'{b / PSF:g}'} psf"
            yield "overpressure band", label, (data["overpressure_pa"] >= a) & (data["overpressure_pa"] < b)

    rows = []
    for grouping, label, mask in groups():
        if not mask.any():
            continue
        est = mean_estimate(p[mask], confidence, min_effective)
        rows.append({"grouping": grouping, "label": label, **est,
                     "share_of_p_break": float(np.sum(p[mask])) / total if total > 0 else math.nan,
                     "k_broken": int(np.count_nonzero(data["broken"][mask])),
                     "sampled_share": float(mask.mean())})
    return pd.DataFrame(rows)
