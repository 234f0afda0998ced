"""Breakage statistics of a study: P_b per boom with its precision, fragility curves, where the risk comes from.

The per-boom breakage probability is a mean over the samples (conditional Monte Carlo,
docs/sources.md, Breakage probability): of ``p_break`` = F_R(p L), or, the headline number, of G(L1) with the
overpressure integrated out by quadrature (:mod:`boomrisk.physics.quadrature`), exact in the far tail
of p. Each carries its interval: the Student-t one over the design's R independent replicate
means (valid for every design, :mod:`boomrisk.study.precision`), or with R = 1 the normal one on the
mean (exact in the limit for the random design, usually conservative for a single Latin
hypercube or Sobol design). Beside it: the relative half-width and the effective sample size
(sum p)^2 / sum p^2, which says how many samples carry the mean; below
``analysis.min_effective_samples`` (default 100) the estimate is flagged, since a mean carried
by a handful of samples has an interval that undercovers. The plain count of ``broken``
panes, with the study's binomial interval, stands beside it.

Fragility curves need no solver call: DMF does not depend on p, so P(break | p = x) =
E[F_R(x L1)] is an average over the same samples for every x ("fixed"), and the curve "at
nominal overpressure" is P_b when the median of p is x, with the scenario's scatter of p
integrated out ("nominal").

References
----------
.. [1] docs/sources.md, Breakage probability.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy import special

from boomrisk.constants import PSF_PA
from boomrisk.study.estimate import Estimate

__all__ = ["mean_estimate", "estimate_from_moments", "estimate_from_replicates", "fragility_grid", "fragility_table",
           "coverage_note", "MEAN_METHOD"]

MEAN_METHOD = "normal interval on the mean (conditional Monte Carlo), truncated to [0, 1]"


def coverage_note(design: str, replicates: int) -> str:
    """What the interval's coverage is for a design (said beside every mean-type estimate).

    (``docs/user-guide/designs.md``, which interval each number carries.)

    Parameters
    ----------
    design : {'random', 'lhs', 'sobol'}
        The study's design (read only when ``replicates`` is 1; another name then raises ``KeyError``).
    replicates : int
        R, the design's independent replicates.

    Returns
    -------
    str
        With R > 1, ``"valid for any design: Student-t over <R> independent replicates"``; with R = 1,
        near-nominal (random) or usually conservative, not guaranteed (a single lhs or sobol design).
    """
    if replicates > 1:
        return f"valid for any design: Student-t over {replicates} independent replicates"
    return {"random": "near-nominal for independent samples",
            "lhs": "usually conservative for a single Latin hypercube design (not guaranteed)",
            "sobol": "usually conservative for a single scrambled Sobol design (not guaranteed)"}[design]


def _z(confidence):
    return float(special.ndtri(0.5 + confidence / 2.0))


def estimate_from_moments(n, mean, m2, *, confidence=0.95, min_effective=100.0) -> Estimate:
    """:func:`mean_estimate` from the count, mean and sum of squared deviations of the values.

    The normal interval mean -+ z s / sqrt(n), s = sqrt(m2 / (n - 1)) and z the normal quantile at
    1/2 + ``confidence`` / 2, and the effective sample size (sum p)^2 / sum p^2 = (n mean)^2 /
    (m2 + n mean^2) (``docs/user-guide/breakage.md``, per boom; A. B. Owen, "Monte Carlo theory,
    methods and examples", 2013, chapter 9).

    Parameters
    ----------
    n : int
        Count of the values.
    mean : float
        Their mean (probabilities: in [0, 1]).
    m2 : float
        Their sum of squared deviations from the mean.
    confidence : float, default 0.95
        Coverage of the interval, in (0, 1).
    min_effective : float, default 100.0
        Below this effective sample size the estimate is flagged.

    Returns
    -------
    Estimate
        ``value`` the mean, ``ci_low`` and ``ci_high`` truncated to [0, 1], ``half_width`` z s / sqrt(n)
        (inf for n = 1), ``n``, ``effective_n`` (0 when every value is 0), ``details["flagged"]``
        (effective_n < ``min_effective``) and ``method`` :data:`MEAN_METHOD`. For n = 0 the value, the
        limits and the half-width are NaN, ``effective_n`` 0 and the estimate flagged.
    """
    n = int(n)
    if n == 0:
        return Estimate(value=math.nan, ci_low=math.nan, ci_high=math.nan, half_width=math.nan, n=0,
                        effective_n=0.0, details={"flagged": True}, method=MEAN_METHOD)
    sd = math.sqrt(m2 / (n - 1)) if n > 1 else math.inf
    half = _z(confidence) * sd / math.sqrt(n)
    squares = m2 + n * mean * mean
    effective = (n * mean) ** 2 / squares if squares > 0 else 0.0
    return Estimate(value=mean, ci_low=max(0.0, mean - half), ci_high=min(1.0, mean + half), half_width=half, n=n,
                    effective_n=effective, details={"flagged": bool(effective < min_effective)}, method=MEAN_METHOD)


def mean_estimate(values, *, confidence=0.95, min_effective=100.0, replicates=1, mask=None) -> Estimate:
    """Mean of probabilities with its interval, relative half-width and effective sample size.

    Parameters
    ----------
    values : array_like
        Per-sample probabilities (P(break | sample), 0/1 events), in sample order.
    confidence : float
        Coverage of the interval, in (0, 1).
    min_effective : float
        Below this effective sample size (with replicates: per replicate) the estimate is flagged.
    replicates : int
        R > 1: ``values`` hold n / R samples per replicate, and the interval is the Student-t one
        over the replicate means (:func:`boomrisk.study.precision.replicate_interval`); otherwise
        the normal one on the mean.
    mask : array_like of bool, optional
        Keeps a subset of the rows.

    Returns
    -------
    Estimate
        With ``n``, ``effective_n`` (sum p)^2 / sum p^2, ``replicates`` when R > 1, and
        ``details["flagged"]``; the limits truncated to [0, 1] (a mean of probabilities; the
        method says so).
    """
    from boomrisk.study.precision import replicate_interval, replicate_means

    values = np.asarray(values, dtype=float)
    part = values if mask is None else values[mask]
    if part.size == 0:
        return estimate_from_moments(0, 0.0, 0.0, confidence=confidence, min_effective=min_effective)
    mean = float(np.mean(part))
    m2 = float(np.sum((part - mean) ** 2))
    estimate = estimate_from_moments(part.size, mean, m2, confidence=confidence, min_effective=min_effective)
    if replicates > 1:
        interval = replicate_interval(*replicate_means(values, replicates, mask), confidence=confidence)
        estimate = _with_replicate_interval(estimate, interval, replicates, min_effective)
    return estimate


def fragility_grid(analysis, median_psf) -> np.ndarray:
    """Overpressures (psf) of the fragility curves: log-spaced, plus ``at_psf`` and the scenario's median
    (when above 0: a constant overpressure of 0 has no point on the curves' log scale).

    Parameters
    ----------
    analysis : boomrisk.study.sections.Analysis
        The scenario's analysis settings; its ``fragility`` section holds ``start_psf``, ``stop_psf``
        and ``num`` (the log-spaced points, ends included) and ``at_psf`` (a list). [psf]
    median_psf : float
        The median overpressure of the scenario. [psf]

    Returns
    -------
    ndarray
        The overpressures, sorted and without duplicates. [psf]
    """
    grid = analysis.fragility
    points = np.geomspace(grid.start_psf, grid.stop_psf, grid.num)
    return np.unique(np.concatenate([points, grid.at_psf, [median_psf] if median_psf > 0 else []]))


def estimate_from_replicates(moments, *, confidence=0.95, min_effective=100.0, replicates=1) -> Estimate:
    """:func:`estimate_from_moments` of the pooled moments, with the replicate t-interval when R > 1.

    ``moments``: (R, 3) array of (count, mean, sum of squared deviations) per replicate.
    The replicates' moments are pooled by Chan, Golub and LeVeque's pairwise formula
    (:func:`boomrisk.study._binning.fragility_moments`); the t-interval is Student's t over the R
    replicate means (:func:`boomrisk.study.precision.replicate_interval`; Owen 2023 and L'Ecuyer et
    al. 2022, the references of :mod:`boomrisk.study.precision`).

    Parameters
    ----------
    moments : array_like, shape (R, 3)
        (count, mean, sum of squared deviations) per replicate (reshaped to rows of three).
    confidence : float, default 0.95
        Coverage of the interval, in (0, 1).
    min_effective : float, default 100.0
        Below this effective sample size (with R > 1: per replicate) the estimate is flagged.
    replicates : int, default 1
        R; with R > 1 (and at least one value) the interval is the replicate t-interval, else the normal one.

    Returns
    -------
    Estimate
        As :func:`estimate_from_moments` of the pooled moments; with R > 1 its ``ci_low``, ``ci_high``
        (truncated to [0, 1]), ``half_width``, ``replicates`` and ``method`` are the replicate interval's.
    """
    from boomrisk.study.precision import replicate_interval

    moments = np.asarray(moments, dtype=float).reshape(-1, 3)
    estimate = estimate_from_moments(*_merged(moments), confidence=confidence, min_effective=min_effective)
    if replicates > 1 and estimate.n > 0:
        interval = replicate_interval(moments[:, 0] * moments[:, 1], moments[:, 0], confidence=confidence)
        estimate = _with_replicate_interval(estimate, interval, replicates, min_effective)
    return estimate


def _with_replicate_interval(estimate, interval, replicates, min_effective):
    """Take the replicate interval; flag a mean carried by fewer than ``min_effective`` samples per replicate
    (each replicate mean must itself be near-normal for the t-interval to hold)."""
    return estimate.replace(ci_low=interval.ci_low, ci_high=interval.ci_high, half_width=interval.half_width,
                            replicates=interval.replicates, method=interval.method + ", conditional Monte Carlo",
                            details={"flagged": bool(estimate.effective_n / replicates < min_effective)})


def fragility_table(data, panes, weakened, overpressure, analysis, replicates=1, per_sample=False, dtype=np.float32,
                    strength_tables=None):
    """Both fragility curves per pane class and for the mix, with intervals, over :func:`fragility_grid`.

    ``data`` holds per-sample ``dmf``, ``load_duration_s`` and ``pane_class`` (index), in sample
    order; ``overpressure`` is the scenario's (:class:`boomrisk.study.parameter.Parameter`, factor to Pa).
    A flight's study also gives ``pressure_scale``, each sample's nominal overpressure over their
    median (0 where no boom is heard), with ``overpressure`` = (its scatter, that median in Pa):
    the scatter is integrated out, the flight's own variation sampled; both curves are then
    per flight-pane pair (no boom, no break).
    Curves: ``fixed``, P(break | p = x) = E[F_R(x L1)]; ``nominal``, P(break) when the median of p
    is x and its scatter is the scenario's, the overpressure integrated out by quadrature
    (:mod:`boomrisk.physics.quadrature`), so that the far tail of p is exact. Columns: curve,
    pane_class (a name or "all"), overpressure_psf, overpressure_pa, the fields of
    :func:`estimate_from_replicates` and ``quadrature_error`` (nominal). One compiled pass per grid
    point (:func:`boomrisk.study._binning.fragility_moments`): the memory of one column, and the same
    numbers whatever the number of threads. With ``per_sample``, also each sample's probability
    of breaking with the overpressure integrated out at the scenario's median (float32; the
    weights of :func:`boomrisk.study.breakage_drivers.failure_shift`; all 0 for a constant overpressure of 0; ``dtype``
    float64 keeps every digit and the values below float32's range).
    (``docs/user-guide/breakage.md``, fragility curves; ``docs/user-guide/precision.md``, the far tail.)

    Parameters
    ----------
    data : dict of ndarray, shape (n,) each
        ``dmf`` [-], ``load_duration_s`` [s] and ``pane_class`` (index into ``panes``), in sample order
        (n / R per replicate); a flight's study also ``pressure_scale`` [-].
    panes : sequence of boomrisk.physics.breakage.PaneClass
        The scenario's pane classes.
    weakened : boomrisk.study.sections.Weakened
        ``share`` (f, the weakened panes' share) and ``strength_factor`` (c) [-]
        (:attr:`boomrisk.study.scenario.Scenario.weakened`).
    overpressure : boomrisk.study.sections.Overpressure
        The overpressure parameter and its factor to Pa
        (:attr:`boomrisk.study.scenario.Scenario.overpressure`); a flight's study gives its scatter
        parameter with the median nominal overpressure [Pa] as the factor.
    analysis : boomrisk.study.sections.Analysis
        The scenario's analysis settings: ``confidence``, ``min_effective_samples`` and ``fragility``
        (:func:`fragility_grid`).
    replicates : int, default 1
        R, the design's independent replicates.
    per_sample : bool, default False
        Return the per-sample probabilities too.
    dtype : numpy dtype, default numpy.float32
        The type of the per-sample probabilities (float32 holds a 10-million-sample study in 40 MB).
    strength_tables : dict, optional
        Keeps the user models' strength tables (:func:`boomrisk.physics.quadrature.strength_integral`, which
        depend on the model, its shape and the overpressure's law only) across calls: calls that differ in
        other inputs (the samples, the weakened share, the load duration) build each table once.

    Returns
    -------
    table : pandas.DataFrame
        One row per curve (``fixed`` then ``nominal``), grid point and cell (``all``, then each pane
        class): ``curve``, ``pane_class``, ``overpressure_psf`` [psf], ``overpressure_pa`` [Pa], the
        entries of :meth:`boomrisk.study.estimate.Estimate.to_dict` (``p``, ``ci_low``, ``ci_high``, ``n``,
        ``relative_half_width``, ``effective_n``, ``flagged``, ``method``, and ``replicates`` when
        R > 1) and ``quadrature_error`` [-] (0 on the fixed curve; on the nominal one the interval is
        widened by p times it).
    probabilities : ndarray of ``dtype``, shape (n,)
        Only with ``per_sample``, which returns ``(table, probabilities)``: each sample's P(break)
        with the overpressure integrated out at the scenario's median. [-]
    """
    from boomrisk.physics.quadrature import strength_integral
    from boomrisk.study._binning import fragility_moments, fragility_terms

    share, factor = weakened.share, weakened.strength_factor
    confidence, min_effective = analysis.confidence, analysis.min_effective_samples
    pressure, to_pa = overpressure.parameter, overpressure.to_pa
    median_pa = float(pressure.ppf(np.array([0.5]))[0]) * to_pa
    grid_psf = fragility_grid(analysis, median_pa / PSF_PA)
    group = data["pane_class"]
    classes = [(p.model == "weibull", p.shape) for p in panes]
    gfpm = [k for k, p in enumerate(panes) if p.model == "gfpm"]
    kept = {} if strength_tables is None else strength_tables
    law = (pressure.field, sorted(pressure.spec.items()), pressure.bounds, to_pa)
    integrals = {}
    for k, c in enumerate(classes):  # one table per strength model and shape (user models)
        if c not in integrals and k not in gfpm:
            key = repr((c, law))
            if key not in kept:
                kept[key] = strength_integral(c[0], c[1], pressure, to_pa)
            integrals[c] = kept[key]
    tables = [integrals.get(c) for c in classes]
    scale = data.get("pressure_scale")  # a flight: each sample's nominal overpressure over their median
    loaded = median_pa > 0  # (a constant overpressure of 0: no load, no break)
    risk = _GfpmSamples(data, panes, gfpm, scale, share, factor, pressure, to_pa, grid_psf * PSF_PA,
                        median_pa if loaded else grid_psf[0] * PSF_PA, replicates)
    quadrature_error = max([t.error for t in tables if t is not None] + risk.errors)
    user = len(gfpm) < len(panes)
    if user:
        terms = fragility_terms(data["dmf"], data["load_duration_s"], 1.0 if scale is None else scale, group, panes)
        fixed_terms = terms if scale is None else fragility_terms(data["dmf"], data["load_duration_s"],
                                                                  (scale > 0).astype(float), group, panes)
        filler = next(t for t in tables if t is not None)  # a GFPM class's cells are replaced below
        user_tables = [filler if t is None else t for t in tables]
    rows = []
    for curve in ("fixed", "nominal"):
        for x in grid_psf:
            if user:  # the compiled pass over the user models' classes
                moments = fragility_moments(terms if curve == "nominal" else fixed_terms, group, classes, x * PSF_PA,
                                            share, factor, user_tables if curve == "nominal" else None, replicates)
            else:
                moments = np.zeros((replicates, len(panes), 3))
            for k in gfpm:
                moments[:, k] = risk.moments(k, x * PSF_PA, curve == "nominal", replicates)
            cells = [("all", moments.reshape(replicates, -1, 3))] + [(p.name, moments[:, k]) for k, p in
                                                                    enumerate(panes)]
            for name, m in cells:
                if m.ndim == 3:  # the mix: each replicate's classes merged
                    m = np.array([_merged(r) for r in m])
                estimate = estimate_from_replicates(m, confidence=confidence, min_effective=min_effective,
                                                    replicates=replicates)
                if curve == "nominal":  # the interval also holds the quadrature's error bound
                    bound = estimate.value * quadrature_error
                    estimate = estimate.replace(method=estimate.method + ", overpressure integrated out by quadrature",
                                                ci_low=max(0.0, estimate.ci_low - bound),
                                                ci_high=min(1.0, estimate.ci_high + bound),
                                                half_width=estimate.half_width + bound)
                rows.append({"curve": curve, "pane_class": name, "overpressure_psf": float(x),
                             "overpressure_pa": float(x * PSF_PA), **estimate.to_dict(),
                             "quadrature_error": quadrature_error if curve == "nominal" else 0.0})
    if not per_sample:
        return pd.DataFrame(rows)
    out = np.zeros(group.size, dtype=dtype)
    if not loaded:
        return pd.DataFrame(rows), out
    if user:
        out[:] = _integrated_per_sample(terms, group, panes, tables, median_pa, share, factor, dtype)
    for k in gfpm:
        rows_k = group == k
        out[rows_k] = risk.values(k, median_pa, True)
    return pd.DataFrame(rows), out


class _GfpmSamples:
    """The GFPM classes' per-sample variables of the fragility integrand: s offset ln L1 and v.

    The GFPM in pressure (docs/sources.md, Glass strength): ln B = Lambda(ln x + ln L1) + v, L1 = DMF (times a
    flight's nominal-overpressure scale), v = (m / n) ln(t / t_ref); the weakened share adds -m ln c to v. With
    the overpressure integrated out, G(ln x_m + ln L1, v) is read from a
    :class:`boomrisk.physics.quadrature.RiskIntegral` per class.
    """

    def __init__(self, data, panes, classes, scale, share, factor, pressure, to_pa, grid_pa, median_pa, replicates):
        from boomrisk.physics.quadrature import risk_integral

        self.panes, self.share, self.group = panes, share, data["pane_class"]
        self.offset, self.fixed_offset, self.v, self.shift, self.tables, self.errors = {}, {}, {}, {}, {}, []
        self.replicate = {}  # each class's samples' replicate index (samples in order, n / R per replicate)
        size = max(1, self.group.size // replicates)
        for k in classes:
            rows = self.group == k
            self.replicate[k] = np.minimum(np.flatnonzero(rows) // size, replicates - 1)
            law = panes[k].law
            dmf = np.asarray(data["dmf"], dtype=float)[rows]
            nominal = 1.0 if scale is None else np.asarray(scale, dtype=float)[rows]
            with np.errstate(divide="ignore"):
                self.offset[k] = np.log(dmf * nominal)
                self.fixed_offset[k] = np.log(dmf * (1.0 if scale is None else (nominal > 0)))
            self.v[k] = law.duration_coefficient * np.log(np.asarray(data["load_duration_s"], dtype=float)[rows] / law.reference_s)
            shift = -law.exponent * math.log(factor) if share > 0 else 0.0
            finite = self.offset[k][np.isfinite(self.offset[k])]
            if finite.size == 0:
                finite = np.zeros(1)
            s_range = (math.log(min(grid_pa.min(), median_pa)) + finite.min(),
                       math.log(max(grid_pa.max(), median_pa)) + finite.max())
            v_range = (self.v[k].min() if self.v[k].size else 0.0, (self.v[k].max() if self.v[k].size else 0.0) + shift)
            self.shift[k] = shift
            self.tables[k] = risk_integral(law, pressure, to_pa, s_range, v_range)
            self.errors.append(self.tables[k].error)

    def values(self, k, x_pa, integrated):
        """P(break | sample) of class k's samples at overpressure (or median) x: the mixture over the weakened share."""
        share, law = self.share, self.panes[k].law
        if integrated:
            s = math.log(x_pa) + self.offset[k]
            normal = self.tables[k].read(s, self.v[k])
            weak = self.tables[k].read(s, self.v[k] + self.shift[k]) if share > 0 else 0.0
        else:
            x = math.log(x_pa) + self.fixed_offset[k]
            with np.errstate(invalid="ignore"):
                log_b = np.where(np.isfinite(x), law.log_risk_60(np.nan_to_num(x, neginf=0.0)) + self.v[k], -np.inf)
            normal = -np.expm1(-np.exp(np.minimum(log_b, 700.0)))
            weak = -np.expm1(-np.exp(np.minimum(log_b + self.shift[k], 700.0))) if share > 0 else 0.0
        return (1.0 - share) * normal + share * weak

    def moments(self, k, x_pa, integrated, replicates):
        """(count, mean, sum of squared deviations) of :meth:`values` per replicate, shape (replicates, 3)."""
        values = self.values(k, x_pa, integrated)
        out = np.zeros((replicates, 3))
        which = self.replicate[k]
        for r in range(replicates):
            part = values[which == r]
            if part.size:
                mean = float(np.mean(part))
                out[r] = part.size, mean, float(np.sum((part - mean) ** 2))
        return out


def _integrated_per_sample(terms, group, panes, tables, median_pa, share, factor, dtype=np.float32):
    """(1 - f) G(L1) + f G_weak(L1) per sample at the median overpressure (user models; boomrisk.physics.quadrature)."""
    from boomrisk.physics.quadrature import integrated_break_probability

    out = np.zeros(terms.size, dtype=dtype)
    log_x = math.log(median_pa)
    for k, (pane, table) in enumerate(zip(panes, tables)):
        if table is None:  # a GFPM class (fragility_table fills it)
            continue
        rows = group == k
        normal = integrated_break_probability(terms[rows], table, log_x)
        if share > 0:
            weak_scale = log_x - math.log(factor)
            weak = integrated_break_probability(terms[rows], table, weak_scale)
            normal = (1.0 - share) * normal + share * weak
        out[rows] = normal
    return out


def _merged(moments):
    from boomrisk.study._binning import _merge

    total = (0.0, 0.0, 0.0)
    for m in moments:
        total = _merge(*total, *m)
    return total


