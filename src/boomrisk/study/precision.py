"""The precision of every reported probability: replicate intervals, relative error, samples needed.

A mean-type estimate (P_b from ``p_break``, a fragility point, a group's mean) of a study with
R > 1 independent replicates (randomised QMC, :func:`boomrisk.study.designs.unit_design`) carries a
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
from scipy import special

from boomrisk.study.estimate import Estimate

__all__ = ["binomial_interval", "proportion_table", "replicate_means", "replicate_interval",
           "rqmc_proportion", "binomial_estimate", "importance_sampling_estimate", "lognormal_proposal",
           "t_method"]


def t_method(replicates: int) -> str:
    """The name of the replicate interval, said beside every number that carries it.

    Parameters
    ----------
    replicates : int
        R, the independent replicates whose means the Student-t interval is over.

    Returns
    -------
    str
        ``"Student-t over <R> independent replicate means (randomised QMC), truncated to [0, 1]"``.
    """
    return f"Student-t over {replicates} independent replicate means (randomised QMC), truncated to [0, 1]"


def replicate_means(values, replicates: int, mask=None):
    """(sums, counts) per replicate of ``values`` (rows in sample order, n / R per replicate).

    ``mask`` keeps a subset; a replicate with no row of the subset has count 0.
    Row i belongs to replicate i // (n / R), as :func:`boomrisk.study.designs.unit_design` lays them
    out (``docs/user-guide/designs.md``, replicates).

    Parameters
    ----------
    values : array_like, shape (n,)
        Per-sample values (0/1 events, probabilities), in sample order.
    replicates : int
        R, a divisor of n.
    mask : array_like of bool, shape (n,), optional
        The rows to keep (None: all).

    Returns
    -------
    sums : ndarray, shape (R,)
        Per replicate, the sum of its kept values.
    counts : ndarray, shape (R,)
        Per replicate, the number of its kept rows (as floats; 0 where none is kept).
    """
    values = np.asarray(values, dtype=float)
    if replicates < 1 or values.size % replicates:
        raise ValueError(f"replicates = {replicates} does not divide the {values.size} values into equal replicates")
    m = values.size // replicates
    which = np.arange(values.size) // m
    if mask is not None:
        which, values = which[mask], values[mask]
    sums = np.bincount(which, weights=values, minlength=replicates)
    counts = np.bincount(which, minlength=replicates).astype(float)
    return sums, counts


def replicate_interval(sums, counts, *, confidence=0.95) -> Estimate:
    """Point estimate (pooled mean) and Student-t interval over the replicate means of probabilities.

    Parameters
    ----------
    sums, counts : array_like
        Per replicate, the sum and the count of the values (count 0: the replicate is left out).
        The values are probabilities (0/1 events or P(break | sample)), so their mean is in [0, 1].
    confidence : float
        Coverage of the interval, in (0, 1).

    Returns
    -------
    Estimate
        ``value`` the pooled mean (sum of sums over sum of counts; the mean of the replicate means
        when they have equal counts), ``ci_low`` and ``ci_high`` p -+ t se truncated to [0, 1] (the
        truncated interval covers whenever the untruncated one does, and the method says so),
        ``half_width`` t se, ``replicates`` those with a count. Fewer than two replicates: the
        interval [0, 1] and an infinite half-width.
    """
    from scipy import stats

    sums, counts = np.asarray(sums, dtype=float), np.asarray(counts, dtype=float)
    keep = counts > 0
    means = sums[keep] / counts[keep]
    r = int(means.size)
    p = float(sums[keep].sum() / counts[keep].sum()) if r else math.nan
    if r < 2:
        half = math.inf
    else:
        half = float(stats.t.ppf(0.5 + confidence / 2.0, r - 1) * np.std(means, ddof=1) / math.sqrt(r))
    return Estimate(value=p, ci_low=max(0.0, p - half), ci_high=min(1.0, p + half), method=t_method(r),
                    half_width=half, replicates=r)


def binomial_estimate(k: int, n: int, *, confidence=0.95, interval="wilson", method=None) -> Estimate:
    """k / n with its binomial interval (:func:`binomial_interval`); the half-width is half the interval's width.

    ``method``: the text said beside it (default: the interval's name, "on the count").

    Parameters
    ----------
    k, n : int
        Events and trials, 0 <= k <= n, n >= 1.
    confidence : float, default 0.95
        Coverage of the interval, in (0, 1).
    interval : {'wilson', 'clopper-pearson'}, default 'wilson'
        The binomial interval (Wilson 1927 [1]_, Clopper and Pearson 1934 [2]_).
    method : str, optional
        The text said beside the estimate (None: ``"<interval> interval on the count"``).

    Returns
    -------
    Estimate
        ``value`` k / n, ``ci_low`` and ``ci_high`` the binomial interval, ``half_width`` half its
        width, ``k``, ``n`` and ``method``.

    Raises
    ------
    ValueError
        k or n outside 0 <= k <= n, n >= 1, or an unknown ``interval``.

    References
    ----------
    .. [1] E. B. Wilson, "Probable inference, the law of succession, and statistical inference",
       J. Am. Stat. Assoc. 22, 209-212, 1927.
    .. [2] C. J. Clopper and E. S. Pearson, "The use of confidence or fiducial limits illustrated in
       the case of the binomial", Biometrika 26, 404-413, 1934.
    """
    low, high = binomial_interval(k, n, confidence=confidence, method=interval)
    low, high = float(low), float(high)
    return Estimate(value=k / n, ci_low=low, ci_high=high, half_width=(high - low) / 2, k=int(k), n=int(n),
                    method=method or f"{interval} interval on the count")


def rqmc_proportion(events, replicates: int, *, confidence, wilson_low, wilson_high) -> Estimate:
    """P(event) with the replicate t-interval, or the binomial one when there are fewer events than replicates.

    ``wilson_low``, ``wilson_high``: the study's binomial interval on the same count, the fallback
    (with few events the replicate proportions are mostly 0 and their spread says little).
    The t-interval is Student's t with R - 1 degrees of freedom over the R replicate proportions of
    randomised QMC (:func:`replicate_interval`; Owen 2023 [1]_, L'Ecuyer et al. 2022 [2]_).

    Parameters
    ----------
    events : array_like of bool, shape (n,)
        Whether each sample is an event, in sample order (n / R rows per replicate).
    replicates : int
        R, a divisor of n; with R < 2 the binomial interval is taken.
    confidence : float
        Coverage of the t-interval, in (0, 1).
    wilson_low, wilson_high : float
        The binomial interval on the same count (the fallback).

    Returns
    -------
    Estimate
        ``value`` k / n, ``k``, ``n`` and ``replicates``; with k >= R >= 2 the t-interval of
        :func:`replicate_interval` (limits truncated to [0, 1]), else ``ci_low``, ``ci_high`` the
        binomial interval given, ``half_width`` half its width, and a ``method`` that says why.

    References
    ----------
    .. [1] A. B. Owen, "Practical Quasi-Monte Carlo Integration", 2023, chapter 17.
    .. [2] P. L'Ecuyer, F. Puchhammer, A. Ben Abdellah, "Monte Carlo and quasi-Monte Carlo density
       estimation via conditioning", INFORMS J. Computing 34, 2022, section 2.
    """
    events = np.asarray(events)
    k = int(np.count_nonzero(events))
    n = int(events.size)
    if k < replicates or replicates < 2:
        return Estimate(value=k / n, k=k, n=n, ci_low=float(wilson_low), ci_high=float(wilson_high),
                        half_width=(wilson_high - wilson_low) / 2.0, replicates=replicates,
                        method=("binomial interval (one replicate: no replicate interval)" if replicates < 2 else
                                f"binomial interval (fewer events, {k}, than replicates, {replicates})"))
    return replicate_interval(*replicate_means(events, replicates), confidence=confidence).replace(k=k, n=n)


def lognormal_proposal(sigma_ln: float, shift: float) -> dict:
    """A proposal for a median-1 log-normal scatter factor: ln X ~ N(shift, sigma^2) instead of N(0, sigma^2).

    ``shift`` moves the samples towards large factors (a break is a large load); the likelihood
    ratio of a draw x is w = exp((-2 shift ln x + shift^2) / (2 sigma^2)), whose mean under the
    proposal is 1 (the ratio of the nominal density to the proposal's; Owen 2013 [1]_).
    :func:`proposal_draws` draws from it.

    Parameters
    ----------
    sigma_ln : float
        sigma, the standard deviation of ln X (nominal and proposal alike). [-]
    shift : float
        The mean of ln X under the proposal. [-]

    Returns
    -------
    dict
        ``{"family": "lognormal scatter factor", "sigma_ln": sigma, "shift_ln": shift}`` (floats), the
        record :func:`importance_sampling_estimate` keeps as ``details["proposal"]``.

    References
    ----------
    .. [1] A. B. Owen, "Monte Carlo theory, methods and examples", 2013, chapter 9.
    """
    return {"family": "lognormal scatter factor", "sigma_ln": float(sigma_ln), "shift_ln": float(shift)}


def proposal_draws(proposal: dict, uniforms):
    """Scatter factors drawn from the proposal at the uniforms, and their log likelihood-ratio weights."""
    sigma, shift = proposal["sigma_ln"], proposal["shift_ln"]
    z = special.ndtri(np.asarray(uniforms, dtype=float))
    log_x = shift + sigma * z
    log_w = (-2.0 * shift * log_x + shift * shift) / (2.0 * sigma * sigma)
    return np.exp(log_x), log_w


def importance_sampling_estimate(values, log_weights, *, confidence=0.95, proposal=None, upper=1.0) -> Estimate:
    """Mean of ``values`` under the nominal law from draws of a proposal, with likelihood-ratio weights.

    The unbiased estimate mean(w f) with its normal interval, truncated to [0, ``upper``] (the
    values are probabilities, whose mean cannot pass 1; ``upper=None`` for other values); the
    weights' mean (1 within its error when the proposal is right) and the effective sample size
    (sum w)^2 / sum w^2 (Owen [3]), with the proposal, in ``details``.
    The interval is mean(w f) -+ z s / sqrt(n), s the sample standard deviation of w f and z the
    normal quantile at 1/2 + ``confidence`` / 2 (Owen [3]: A. B. Owen 2013, chapter 9, in the module's references).

    Parameters
    ----------
    values : array_like, shape (n,)
        f at each draw of the proposal (P(break | draw)).
    log_weights : array_like, shape (n,)
        ln w, the log likelihood ratio (nominal over proposal) of each draw (:func:`proposal_draws`).
    confidence : float, default 0.95
        Coverage of the interval, in (0, 1).
    proposal : dict, optional
        The proposal's record (:func:`lognormal_proposal`), kept in ``details``.
    upper : float or None, default 1.0
        Upper limit the interval is truncated to (None: truncated at 0 only).

    Returns
    -------
    Estimate
        ``value`` mean(w f), ``ci_low`` (at least 0) and ``ci_high`` (at most ``upper``),
        ``half_width`` z s / sqrt(n), ``n``, ``effective_n`` (sum w)^2 / sum w^2, ``method``, and
        ``details``: ``weights_mean``, ``weights_mean_se`` (its standard error) and ``proposal``.
    """
    w = np.exp(np.asarray(log_weights, dtype=float))
    f = np.asarray(values, dtype=float)
    terms = w * f
    n = terms.size
    mean = float(terms.mean())
    half = float(special.ndtri(0.5 + confidence / 2.0) * terms.std(ddof=1) / math.sqrt(n))
    high = mean + half if upper is None else min(float(upper), mean + half)
    return Estimate(value=mean, ci_low=max(0.0, mean - half), ci_high=high, half_width=half, n=n,
                    effective_n=float(w.sum() ** 2 / np.sum(w * w)),
                    details={"weights_mean": float(w.mean()), "weights_mean_se": float(w.std(ddof=1) / math.sqrt(n)),
                             "proposal": proposal},
                    method=("importance sampling, likelihood-ratio weights, normal interval on the weighted mean, "
                            + ("truncated at 0" if upper is None else f"truncated to [0, {float(upper):g}]")))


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


def binomial_interval(k, n, *, confidence=0.95, method="wilson"):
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
    from scipy import stats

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
    """Rows of (label, n, k, p, ci_low, ci_high, method, confidence); empty groups dropped.

    Each row's interval is :func:`binomial_interval`'s (Wilson 1927 [1]_ or Clopper and Pearson
    1934 [2]_).

    Parameters
    ----------
    labels : array_like, shape (G,)
        The group of each row (a name, a level, a nu).
    k, n : array_like of int, shape (G,)
        Events and samples per group, 0 <= k <= n.
    analysis : boomrisk.study.sections.Analysis
        The scenario's analysis settings: ``confidence`` (in (0, 1)) and ``interval``
        (``wilson`` or ``clopper-pearson``).

    Returns
    -------
    pandas.DataFrame
        One row per group with n > 0, in the order given: ``label``, ``n``, ``k``, ``p`` (k / n),
        ``ci_low``, ``ci_high``, ``method`` (the interval's name) and ``confidence``.

    References
    ----------
    .. [1] E. B. Wilson, J. Am. Stat. Assoc. 22, 209-212, 1927.
    .. [2] C. J. Clopper and E. S. Pearson, Biometrika 26, 404-413, 1934.
    """
    k = np.asarray(k, dtype=np.int64)
    n = np.asarray(n, dtype=np.int64)
    keep = n > 0
    low, high = binomial_interval(k[keep], n[keep], confidence=analysis.confidence, method=analysis.interval)
    return pd.DataFrame({
        "label": np.asarray(labels, dtype=object)[keep],
        "n": n[keep],
        "k": k[keep],
        "p": k[keep] / n[keep],
        "ci_low": low,
        "ci_high": high,
        "method": analysis.interval,
        "confidence": analysis.confidence,
    })
