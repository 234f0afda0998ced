"""The result object of every estimate: a value with its Monte Carlo interval, the interval's method, the
samples behind it, and, for campaigns and calibration, a second named interval.

In the manner of scipy's ``BinomTestResult`` and ``ConfidenceInterval``: the estimators of
:mod:`boomrisk.study.precision` and :mod:`boomrisk.study.fragility` return an :class:`Estimate`, and its
:meth:`Estimate.to_dict` is the entry written to ``summary.json`` and ``campaign.json``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

__all__ = ["Estimate", "Interval", "SECOND_INTERVALS"]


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
