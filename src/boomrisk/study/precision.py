"""The precision of every reported probability: replicate intervals, relative error, samples needed.

A mean-type estimate (P_b from ``p_break``, a fragility point, a group's mean) of a study with
R > 1 independent replicates (randomised QMC, :func:`boomrisk.study.sampling.unit_design`) carries a
Student-t interval over the R replicate means: the replicate means are independent and
identically distributed, so the interval is valid for every design, QMC included (L'Ecuyer
[1], Owen [2]). With R = 1 the interval is the normal one on the sample mean, valid for
independent samples and usually conservative for a single QMC design.

Every estimate also carries its relative half-width; with a target relative error e the
number of samples that would reach it is n (h / e)^2, the Monte Carlo rate n^(-1/2): exact in
the limit for independent samples and conservative for QMC, whose error falls faster.

Importance sampling (:func:`importance_sampling_estimate`, :func:`lognormal_proposal`,
:func:`proposal_draws`) is a tested utility that no step of the workflow calls: a flight study
integrates its overpressure scatter out by quadrature (:mod:`boomrisk.study.breakage_summary`). It
is the estimator for a scatter that quadrature cannot integrate out, and records the proposal, the
weights' mean and the effective sample size.

References
----------
.. [1] P. L'Ecuyer, F. Puchhammer, A. Ben Abdellah, "Monte Carlo and quasi-Monte Carlo density
   estimation via conditioning", INFORMS J. Computing 34, 2022 (RQMC replicates and their
   Student-t intervals, section 2).
.. [2] A. B. Owen, "Practical Quasi-Monte Carlo Integration", 2023, chapter 17 (replicated
   randomised QMC; R independent replicates, t interval with R - 1 degrees of freedom).
.. [3] A. B. Owen, "Monte Carlo theory, methods and examples", 2013, chapter 9 (importance
   sampling, effective sample size (sum w)^2 / sum w^2).
.. [4] E. B. Wilson, "Probable inference, the law of succession, and statistical
   inference", J. Am. Stat. Assoc. 22, 209-212, 1927.
.. [5] C. J. Clopper and E. S. Pearson, "The use of confidence or fiducial limits
   illustrated in the case of the binomial", Biometrika 26, 404-413, 1934.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy import special, stats

__all__ = ["binomial_interval", "proportion_table", "replicate_means", "replicate_interval", "rqmc_proportion",
           "with_target", "importance_sampling_estimate", "lognormal_proposal", "t_method"]


def t_method(replicates: int) -> str:
    """The name of the replicate interval, said beside every number that carries it."""
    return f"Student-t over {replicates} independent replicate means (randomised QMC), truncated to [0, 1]"


def replicate_means(values, replicates: int, mask=None):
    """(sums, counts) per replicate of ``values`` (rows in sample order, n / R per replicate).

    ``mask`` keeps a subset; a replicate with no row of the subset has count 0.
    """
    values = np.asarray(values, dtype=float)
    m = values.size // replicates
    which = np.arange(values.size) // m
    if mask is not None:
        which, values = which[mask], values[mask]
    sums = np.bincount(which, weights=values, minlength=replicates)
    counts = np.bincount(which, minlength=replicates).astype(float)
    return sums, counts


def replicate_interval(sums, counts, confidence=0.95) -> dict:
    """Point estimate (pooled mean) and Student-t interval over the replicate means of probabilities.

    Parameters
    ----------
    sums, counts : array_like
        Per replicate, the sum and the count of the values (count 0: the replicate is left out).
        The values are probabilities (0/1 events or P(break | sample)), so their mean is in [0, 1].
    confidence : float

    Returns
    -------
    dict
        ``p`` (the pooled mean: sum of sums over sum of counts; the mean of the replicate means
        when they have equal counts), ``ci_low`` and ``ci_high`` (p -+ t se, truncated to [0, 1]:
        the truncated interval covers whenever the untruncated one does, and the method says so),
        ``relative_half_width`` (of the untruncated interval), ``replicates`` (those with a count)
        and ``method``. Fewer than two replicates: the interval [0, 1].
    """
    sums, counts = np.asarray(sums, dtype=float), np.asarray(counts, dtype=float)
    keep = counts > 0
    means = sums[keep] / counts[keep]
    r = int(means.size)
    p = float(sums[keep].sum() / counts[keep].sum()) if r else math.nan
    if r < 2:
        half = math.inf
    else:
        half = float(stats.t.ppf(0.5 + confidence / 2.0, r - 1) * np.std(means, ddof=1) / math.sqrt(r))
    return {"p": p, "ci_low": max(0.0, p - half), "ci_high": min(1.0, p + half),
            "relative_half_width": half / p if p > 0 else math.inf, "replicates": r, "method": t_method(r)}


def rqmc_proportion(events, replicates: int, confidence, wilson_low, wilson_high) -> dict:
    """P(event) with the replicate t-interval, or the binomial one when there are fewer events than replicates.

    ``wilson_low``, ``wilson_high``: the study's binomial interval on the same count, the fallback
    (with few events the replicate proportions are mostly 0 and their spread says little).
    """
    events = np.asarray(events)
    k = int(np.count_nonzero(events))
    if k < replicates or replicates < 2:
        n = events.size
        half = (wilson_high - wilson_low) / 2.0
        return {"p": k / n, "k": k, "n": n, "ci_low": float(wilson_low), "ci_high": float(wilson_high),
                "relative_half_width": half / (k / n) if k else math.inf, "replicates": replicates,
                "method": f"binomial interval (fewer events, {k}, than replicates, {replicates})"}
    interval = replicate_interval(*replicate_means(events, replicates), confidence)
    return {**interval, "k": k, "n": int(events.size), "ci_high": min(1.0, interval["ci_high"])}


def with_target(estimate: dict, n: int, target, design: str) -> dict:
    """``estimate`` with ``target_met`` and ``samples_needed`` for a target relative error (None: unchanged).

    samples_needed = ceil(n (h / target)^2), the Monte Carlo rate n^(-1/2); for lhs and sobol
    designs it is conservative (their error falls faster), and the estimate says so.
    """
    if target is None:
        return estimate
    h = estimate.get("relative_half_width", math.inf)
    met = bool(h <= target)
    out = {**estimate, "target_relative_error": float(target), "target_met": met}
    if not met:
        out["samples_needed"] = int(math.ceil(n * (h / target) ** 2)) if math.isfinite(h) else None
        out["samples_needed_note"] = ("at the Monte Carlo rate n^-1/2" +
                                      ("; conservative for QMC" if design != "random" else ""))
    return out


def lognormal_proposal(sigma_ln: float, shift: float) -> dict:
    """A proposal for a median-1 log-normal scatter factor: ln X ~ N(shift, sigma^2) instead of N(0, sigma^2).

    ``shift`` moves the samples towards large factors (a break is a large load); the likelihood
    ratio of a draw x is w = exp((-2 shift ln x + shift^2) / (2 sigma^2)), whose mean under the
    proposal is 1.
    """
    return {"family": "lognormal scatter factor", "sigma_ln": float(sigma_ln), "shift_ln": float(shift)}


def proposal_draws(proposal: dict, uniforms):
    """Scatter factors drawn from the proposal at the uniforms, and their log likelihood-ratio weights."""
    sigma, shift = proposal["sigma_ln"], proposal["shift_ln"]
    z = special.ndtri(np.asarray(uniforms, dtype=float))
    log_x = shift + sigma * z
    log_w = (-2.0 * shift * log_x + shift * shift) / (2.0 * sigma * sigma)
    return np.exp(log_x), log_w


def importance_sampling_estimate(values, log_weights, confidence=0.95, proposal=None, upper=1.0) -> dict:
    """Mean of ``values`` under the nominal law from draws of a proposal, with likelihood-ratio weights.

    The unbiased estimate mean(w f) with its normal interval, truncated to [0, ``upper``] (the
    values are probabilities, whose mean cannot pass 1; ``upper=None`` for other values); the
    weights' mean (1 within its error when the proposal is right) and the effective sample size
    (sum w)^2 / sum w^2 (Owen [3]).
    """
    w = np.exp(np.asarray(log_weights, dtype=float))
    f = np.asarray(values, dtype=float)
    terms = w * f
    n = terms.size
    mean = float(terms.mean())
    half = float(special.ndtri(0.5 + confidence / 2.0) * terms.std(ddof=1) / math.sqrt(n))
    w_mean = float(w.mean())
    high = mean + half if upper is None else min(float(upper), mean + half)
    return {"p": mean, "ci_low": max(0.0, mean - half), "ci_high": high,
            "relative_half_width": half / mean if mean > 0 else math.inf,
            "weights_mean": w_mean, "weights_mean_se": float(w.std(ddof=1) / math.sqrt(n)),
            "effective_n": float(w.sum() ** 2 / np.sum(w * w)), "n": n, "proposal": proposal,
            "method": ("importance sampling, likelihood-ratio weights, normal interval on the weighted mean, "
                       + ("truncated at 0" if upper is None else f"truncated to [0, {float(upper):g}]"))}


def precision_rows(summary: dict):
    """Every probability of a study summary as rows: estimate, interval, its method, relative half-width, target.

    The table the report shows (``results/<name>/precision.csv``): ``quantity``, ``p``,
    ``ci_low``, ``ci_high``, ``method``, ``relative_half_width``, ``target_met``,
    ``samples_needed``.
    """
    import pandas as pd

    entries = [(key, summary[key]) for key in ("p_exceed", "p_exceed_rqmc", "p_dmf_gt_2.0", "p_dmf_gt_2.5",
                                               "p_curve_crosses_envelope", "p_break", "p_break_sampled",
                                               "p_break_plain") if key in summary]
    for curve in ("fragility_fixed", "fragility_nominal"):
        for x, entry in summary.get(curve, {}).items():
            entries.append((f"{curve} at {x} psf", entry))
    rows = []
    for name, e in entries:
        rows.append({"quantity": name, "p": e["p"], "ci_low": e["ci_low"], "ci_high": e["ci_high"],
                     "method": e.get("method", ""), "relative_half_width": e.get("relative_half_width", math.nan),
                     "target_met": e.get("target_met"), "samples_needed": e.get("samples_needed")})
    return pd.DataFrame(rows)


def binomial_interval(k, n, confidence=0.95, method="wilson"):
    """Two-sided interval for a binomial proportion k / n.

    Parameters
    ----------
    k, n : array_like of int
        Successes and trials, 0 <= k <= n, n >= 1.
    confidence : float
        Coverage of the interval, e.g. 0.95.
    method : {'wilson', 'clopper-pearson'}

    Returns
    -------
    low, high : ndarray
        At k = 0 the lower limit is 0 and the upper limit is about z^2 / n
        (Wilson) or 1 - (alpha/2)^(1/n) (Clopper-Pearson).
    """
    k = np.asarray(k, dtype=float)
    n = np.asarray(n, dtype=float)
    if np.any(n < 1) or np.any(k < 0) or np.any(k > n):
        raise ValueError("binomial_interval needs 0 <= k <= n and n >= 1")
    alpha = 1.0 - confidence
    if method == "wilson":
        z = stats.norm.ppf(1 - alpha / 2)
        centre = (k + z * z / 2) / (n + z * z)
        half = z * np.sqrt(k * (n - k) / n + z * z / 4) / (n + z * z)
        return np.clip(centre - half, 0.0, 1.0), np.clip(centre + half, 0.0, 1.0)
    if method == "clopper-pearson":
        low = np.where(k > 0, stats.beta.ppf(alpha / 2, k, n - k + 1), 0.0)
        high = np.where(k < n, stats.beta.ppf(1 - alpha / 2, k + 1, n - k), 1.0)
        return low, high
    raise ValueError(f"method = {method!r} is not one of wilson, clopper-pearson")


def proportion_table(labels, k, n, analysis) -> pd.DataFrame:
    """Rows of (label, n, k, p, ci_low, ci_high, method, confidence); empty groups dropped."""
    k = np.asarray(k, dtype=np.int64)
    n = np.asarray(n, dtype=np.int64)
    keep = n > 0
    low, high = binomial_interval(k[keep], n[keep], analysis["confidence"], analysis["interval"])
    return pd.DataFrame({
        "label": np.asarray(labels, dtype=object)[keep],
        "n": n[keep],
        "k": k[keep],
        "p": k[keep] / n[keep],
        "ci_low": low,
        "ci_high": high,
        "method": analysis["interval"],
        "confidence": analysis["confidence"],
    })
