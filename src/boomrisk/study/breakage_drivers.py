"""Where P_b comes from: P_b by pane class, nu band, effect group and overpressure band with the share of P_b
each carries, and how the inputs of broken panes differ from all samples'.

Both are read off the samples' P(break | sample) with no solver call: a group's P_b is the mean of
its samples' values (:func:`boomrisk.study.fragility.mean_estimate`), and the law of an input given a
break is the samples' law reweighted by P(break | sample) (Bayes).

References
----------
.. [1] The breakage guide, ``docs/user-guide/breakage.md`` (the tables of a study with breakage).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from boomrisk.constants import PSF_PA
from boomrisk.study.fragility import mean_estimate

__all__ = ["breakage_table", "failure_shift", "FAILURE_SHIFT_COLUMNS"]


#: Columns of the failure-shift table (also when it has no rows).
FAILURE_SHIFT_COLUMNS = {"parameter": str, "n": np.int64, "mean": float, "mean_given_break": float,
                         "shift_sd": float, "median": float, "median_given_break": float, "q90_given_break": float,
                         "effective_n": float, "weights": str}


def breakage_table(data, panes, analysis, replicates=1, integrated=None) -> pd.DataFrame:
    """P_b by pane class, nu band, effect group and overpressure band, and the share of P_b each carries.

    Columns: grouping, label, the fields of :func:`mean_estimate`, ``share_of_p_break`` (the
    group's sum of the values over the study's), ``k_broken`` (the plain count), ``sampled_share``
    and ``values``: the per-sample probabilities with the overpressure integrated out
    (``integrated``, the more precise) for every grouping but the overpressure bands, which
    need the sampled overpressure (``p_break``).

    Parameters
    ----------
    data : dict of ndarray, shape (n,) each
        Per sample, in sample order: ``p_break``, ``broken``, ``overpressure_pa`` [Pa], ``pane_class``
        (index into ``panes``), ``nu`` [-], ``peaked`` and ``repeated``.
    panes : sequence of boomrisk.physics.breakage.PaneClass
        The scenario's pane classes.
    analysis : boomrisk.study.sections.Analysis
        The scenario's analysis settings: ``confidence``, ``min_effective_samples``, ``nu_bands`` (edges
        [-]) and ``overpressure_bands_psf`` (edges [psf]).
    replicates : int, default 1
        R, the design's independent replicates (:func:`mean_estimate`).
    integrated : array_like, shape (n,), optional
        Each sample's P(break) with the overpressure integrated out (the second return of
        :func:`boomrisk.study.fragility.fragility_table`); None: ``p_break`` everywhere.

    Returns
    -------
    pandas.DataFrame
        One row per non-empty group, in the order: overall (``all``), each pane class, each nu band
        (``"a <= nu < b"``), the four effect groups (``plain``, ``peaked``, ``repeated``, ``peaked and
        repeated``), each overpressure band (``"a <= p < b psf"``). Columns ``grouping``, ``label``,
        the entries of :meth:`boomrisk.study.estimate.Estimate.to_dict` of :func:`mean_estimate` (``p``, ``ci_low``,
        ``ci_high``, ``n``, ``relative_half_width``, ``effective_n``, ``flagged``, ``method``, and
        ``replicates`` when R > 1), ``share_of_p_break`` (NaN when the study's sum is 0),
        ``k_broken``, ``sampled_share`` (the group's share of the samples) and ``values``.
    """
    sampled = data["p_break"]
    integrated = sampled if integrated is None else np.asarray(integrated, dtype=float)
    confidence, min_effective = analysis.confidence, analysis.min_effective_samples

    def groups():  # one mask at a time (memory)
        yield "overall", "all", np.ones(sampled.size, dtype=bool)
        for k, pane in enumerate(panes):
            yield "pane class", pane.name, data["pane_class"] == k
        edges = analysis.nu_bands
        for a, b in zip(edges[:-1], edges[1:]):
            yield "nu band", f"{a:g} <= nu < {'inf' if b >= 1e8 else f'{b:g}'}", (data["nu"] >= a) & (data["nu"] < b)
        peaked, repeated = data["peaked"], data["repeated"]
        yield "effect group", "plain", ~peaked & ~repeated
        yield "effect group", "peaked", peaked & ~repeated
        yield "effect group", "repeated", ~peaked & repeated
        yield "effect group", "peaked and repeated", peaked & repeated
        edges = np.asarray(analysis.overpressure_bands_psf) * PSF_PA
        for a, b in zip(edges[:-1], edges[1:]):
            label = f"{a / PSF_PA:g} <= p < {'inf' if b >= 1e8 * PSF_PA else f'{b / PSF_PA:g}'} psf"
            yield "overpressure band", label, (data["overpressure_pa"] >= a) & (data["overpressure_pa"] < b)

    rows = []
    for grouping, label, mask in groups():
        if not mask.any():
            continue
        p = sampled if grouping == "overpressure band" else integrated
        total = float(np.sum(p))
        est = mean_estimate(p, confidence=confidence, min_effective=min_effective, replicates=replicates, mask=mask)
        rows.append({"grouping": grouping, "label": label, **est.to_dict(),
                     "share_of_p_break": float(np.sum(p[mask])) / total if total > 0 else math.nan,
                     "k_broken": int(np.count_nonzero(data["broken"][mask])),
                     "sampled_share": float(mask.mean()),
                     "values": "p_break (sampled overpressure)" if p is sampled else "overpressure integrated out"})
    return pd.DataFrame(rows)


def failure_shift(column, names, weights, integrated=None, sampled_only=("overpressure_pa",)) -> pd.DataFrame:
    """How the inputs of broken panes differ from all samples': each input's law weighted by P(break | sample).

    The law of an input X given a break is the sample's law reweighted by P(break | X) (Bayes: the
    density of X given a break is f(x) P(break | x) / P_b), so no solver run is needed. The
    weights are ``integrated`` (the overpressure integrated out: the more precise) for every
    input but those in ``sampled_only``, which take ``weights`` (p_break at the sampled
    overpressure), and the rows say which (``weights`` column). Per
    input, over the rows where it is defined (a delay only where the wave is repeated): mean
    and median, their values given a break, the shift of the mean in standard deviations of X,
    and the weights' effective sample size (sum w)^2 / sum w^2, which says how many samples
    carry the conditional law. ``column(name)`` returns one input's values. Two more rows give
    the presence of the effects (``peaked``, ``repeated``) as 0/1 variables. An input that takes
    one value only, or whose weights are all 0 (no sample can break), has no row; with none left
    the table is empty, with the columns :data:`FAILURE_SHIFT_COLUMNS`.

    Parameters
    ----------
    column : callable
        ``column(name)``: one input's values over the samples, in sample order.
    names : sequence of str
        The inputs (sample-table columns).
    weights : array_like
        P(break | sample) at the sampled overpressure (``p_break``).
    integrated : array_like, optional
        P(break | sample) with the overpressure integrated out; used for every input but
        ``sampled_only``.
    sampled_only : tuple of str, default ("overpressure_pa",)
        The inputs weighted by ``weights`` (the overpressure itself, integrated out in the others).

    Returns
    -------
    pandas.DataFrame
        One row per input: :data:`FAILURE_SHIFT_COLUMNS` (means and medians in the input's units,
        ``shift_sd`` in standard deviations of the input, ``effective_n``, the ``weights`` used).
    """
    weights = np.asarray(weights, dtype=float)
    rows = []
    for name in names:
        values = np.asarray(column(name), dtype=float)
        defined = np.isfinite(values)
        use_integrated = integrated is not None and name not in sampled_only
        x, w = values[defined], (integrated if use_integrated else weights)[defined].astype(float)
        if x.size == 0 or x.min() == x.max() or not w.sum() > 0:
            continue
        mean, sd = float(x.mean()), float(x.std())
        w_mean = float(np.dot(w, x) / w.sum())
        order = np.argsort(x, kind="stable")
        cumulative = np.cumsum(w[order])
        rows.append({"parameter": name, "n": int(x.size), "mean": mean, "mean_given_break": w_mean,
                     "shift_sd": (w_mean - mean) / sd if sd > 0 else 0.0, "median": float(np.median(x)),
                     "median_given_break": float(x[order][np.searchsorted(cumulative, 0.5 * cumulative[-1])]),
                     "q90_given_break": float(x[order][np.searchsorted(cumulative, 0.9 * cumulative[-1])]),
                     "effective_n": float(w.sum() ** 2 / np.sum(w * w)),
                     "weights": "overpressure integrated out" if use_integrated else "p_break (sampled overpressure)"})
        del values, x, w, order, cumulative
    if not rows:
        return pd.DataFrame({name: pd.Series(dtype=dtype) for name, dtype in FAILURE_SHIFT_COLUMNS.items()})
    return pd.DataFrame(rows)
