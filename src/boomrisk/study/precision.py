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

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd
from scipy import special

__all__ = ["Estimate", "Interval", "binomial_interval", "proportion_table", "replicate_means", "replicate_interval",
           "rqmc_proportion", "binomial_estimate", "with_target", "importance_sampling_estimate", "lognormal_proposal",
           "t_method"]


#: The kinds of second interval an estimate may carry (:class:`Interval`).
SECOND_INTERVALS = ("prediction", "credible")


@dataclasses.dataclass(frozen=True)
class Interval:
    """A second named interval of an estimate, beside its Monte Carlo one.

    Attributes
    ----------
    kind : str
        What it is an interval of, and the prefix of its keys in the JSON files: ``"prediction"``
        (the realised count of a campaign, given the booms) or ``"credible"`` (a calibrated
        posterior).
    low, high : float or None
        Its limits (None: not computed, and ``method`` says why).
    method : str
        How it was made, said beside it.
    """

    kind: str
    low: float | None
    high: float | None
    method: str

    def to_dict(self) -> dict:
        """``{<kind>_low, <kind>_high, <kind>: method}``, the keys of ``campaign.json``."""
        return {f"{self.kind}_low": self.low, f"{self.kind}_high": self.high, self.kind: self.method}


@dataclasses.dataclass(frozen=True, kw_only=True)
class Estimate:
    """An estimated probability (or expected count) with its interval and the interval's method.

    The result object of every estimator of this module and of :mod:`boomrisk.study.fragility`
    (in the manner of scipy's ``BinomTestResult`` and ``ConfidenceInterval``): what is estimated,
    how precisely, by which method, from how many samples, and how the precision compares with a
    target. :meth:`to_dict` gives the entry of ``summary.json`` and ``campaign.json``.

    Attributes
    ----------
    value : float
        The estimate: a probability (also ``p``) or an expected count.
    ci_low, ci_high : float
        The Monte Carlo interval (limits truncated to the quantity's range; ``method`` says so).
    method : str
        The interval's method, said beside it.
    half_width : float
        Half the width of the interval before truncation (inf: no interval; NaN: no estimate).
    n, k : int or None
        Samples, and events among them for a count.
    effective_n : float or None
        The effective sample size of a weighted or conditional mean, (sum w)^2 / sum w^2.
    replicates : int or None
        Independent replicates behind a Student-t interval.
    coverage : str or None
        What the interval's coverage is for the study's design.
    second : Interval or None
        A second named interval (a campaign's prediction interval, a credible interval).
    target_relative_error : float or None
        The target set by :meth:`with_target`; then ``target_met`` and, when it is not met,
        ``samples_needed`` (None when the half-width is infinite) with its note.
    details : mapping
        Other named facts of the estimator, written beside the fields (``flagged``,
        ``quadrature_error``, ``weights_mean`` ...).
    """

    value: float
    ci_low: float
    ci_high: float
    method: str
    half_width: float
    n: int | None = None
    k: int | None = None
    effective_n: float | None = None
    replicates: int | None = None
    coverage: str | None = None
    second: Interval | None = None
    target_relative_error: float | None = None
    target_met: bool | None = None
    samples_needed: int | None = None
    samples_needed_note: str | None = None
    details: Mapping[str, Any] = dataclasses.field(default_factory=dict)

    @classmethod
    def from_dict(cls, entry: Mapping, *, value_key: str = "p", method_key: str = "method") -> Estimate:
        """The estimate an entry of :meth:`to_dict` (or a row of a table built from them) describes.

        The half-width is read back as ``relative_half_width * value`` (so that the relative one
        may differ from the entry's in its last bit).
        """
        fields = {f.name for f in dataclasses.fields(cls)} - {"value", "method", "half_width", "details", "second"}
        value, relative = float(entry[value_key]), float(entry.get("relative_half_width", math.nan))
        half = relative * value if value > 0 and math.isfinite(relative) else relative
        known = {name: entry[name] for name in fields if name in entry}
        taken = {value_key, method_key, "relative_half_width", *fields}
        second = None
        for kind in SECOND_INTERVALS:
            if kind in entry:
                second = Interval(kind, entry.get(f"{kind}_low"), entry.get(f"{kind}_high"), entry[kind])
                taken |= {kind, f"{kind}_low", f"{kind}_high"}
        details = {key: v for key, v in entry.items() if key not in taken}
        return cls(value=value, method=entry[method_key], half_width=half, second=second, details=details, **known)

    @property
    def p(self) -> float:
        """The estimate, when it is a probability."""
        return self.value

    @property
    def relative_half_width(self) -> float:
        """``half_width / value``: inf when the value is 0 or there is no interval, NaN with no estimate."""
        if math.isnan(self.value) or math.isnan(self.half_width):
            return math.nan
        return self.half_width / self.value if self.value > 0 else math.inf

    def replace(self, **changes) -> Estimate:
        """A copy with ``changes`` (fields; ``details`` merged with the given ones)."""
        if "details" in changes:
            changes["details"] = {**self.details, **changes["details"]}
        return dataclasses.replace(self, **changes)

    def with_target(self, target: float | None, *, n: int, design: str) -> Estimate:
        """The estimate with ``target_met`` and ``samples_needed`` for a target relative error (None: unchanged).

        samples_needed = ceil(n (h / target)^2) for relative half-width h and ``n`` samples, the
        Monte Carlo rate n^(-1/2); for lhs and sobol designs it is conservative (their error falls
        faster), and the note says so.
        """
        if target is None:
            return self
        h = self.relative_half_width
        met = bool(h <= target)
        needed, note = None, None
        if not met:
            needed = int(math.ceil(n * (h / target) ** 2)) if math.isfinite(h) else None
            note = "at the Monte Carlo rate n^-1/2" + ("; conservative for QMC" if design != "random" else "")
        return dataclasses.replace(self, target_relative_error=float(target), target_met=met,
                                   samples_needed=needed, samples_needed_note=note)

    def to_dict(self, *, value_key: str = "p", method_key: str = "method") -> dict:
        """The entry of the JSON files: the fields that are set, ``relative_half_width``, and the details.

        ``value_key`` and ``method_key`` name the value and the method (a campaign writes
        ``expected_broken`` and ``interval``).
        """
        out = {value_key: self.value, "ci_low": self.ci_low, "ci_high": self.ci_high}
        # (the order of the columns of the tables built from these entries: fragility, breakage)
        for name in ("n", "k"):
            if getattr(self, name) is not None:
                out[name] = getattr(self, name)
        out["relative_half_width"] = self.relative_half_width
        if self.effective_n is not None:
            out["effective_n"] = self.effective_n
        out.update(self.details)
        out[method_key] = self.method
        for name in ("replicates", "coverage"):
            if getattr(self, name) is not None:
                out[name] = getattr(self, name)
        if self.second is not None:
            out.update(self.second.to_dict())
        if self.target_relative_error is not None:
            out.update(target_relative_error=self.target_relative_error, target_met=self.target_met)
            if not self.target_met:
                out.update(samples_needed=self.samples_needed, samples_needed_note=self.samples_needed_note)
        return out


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
    """
    low, high = binomial_interval(k, n, confidence=confidence, method=interval)
    low, high = float(low), float(high)
    return Estimate(value=k / n, ci_low=low, ci_high=high, half_width=(high - low) / 2, k=int(k), n=int(n),
                    method=method or f"{interval} interval on the count")


def rqmc_proportion(events, replicates: int, *, confidence, wilson_low, wilson_high) -> Estimate:
    """P(event) with the replicate t-interval, or the binomial one when there are fewer events than replicates.

    ``wilson_low``, ``wilson_high``: the study's binomial interval on the same count, the fallback
    (with few events the replicate proportions are mostly 0 and their spread says little).
    """
    events = np.asarray(events)
    k = int(np.count_nonzero(events))
    n = int(events.size)
    if k < replicates or replicates < 2:
        return Estimate(value=k / n, k=k, n=n, ci_low=float(wilson_low), ci_high=float(wilson_high),
                        half_width=(wilson_high - wilson_low) / 2.0, replicates=replicates,
                        method=f"binomial interval (fewer events, {k}, than replicates, {replicates})")
    return replicate_interval(*replicate_means(events, replicates), confidence=confidence).replace(k=k, n=n)


def with_target(estimate: Estimate, n: int, target, design: str) -> Estimate:
    """:meth:`Estimate.with_target`, as a function."""
    return estimate.with_target(target, n=n, design=design)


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


def importance_sampling_estimate(values, log_weights, *, confidence=0.95, proposal=None, upper=1.0) -> Estimate:
    """Mean of ``values`` under the nominal law from draws of a proposal, with likelihood-ratio weights.

    The unbiased estimate mean(w f) with its normal interval, truncated to [0, ``upper``] (the
    values are probabilities, whose mean cannot pass 1; ``upper=None`` for other values); the
    weights' mean (1 within its error when the proposal is right) and the effective sample size
    (sum w)^2 / sum w^2 (Owen [3]), with the proposal, in ``details``.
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
    """Rows of (label, n, k, p, ci_low, ci_high, method, confidence); empty groups dropped."""
    k = np.asarray(k, dtype=np.int64)
    n = np.asarray(n, dtype=np.int64)
    keep = n > 0
    low, high = binomial_interval(k[keep], n[keep], confidence=analysis["confidence"], method=analysis["interval"])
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
