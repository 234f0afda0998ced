"""Sobol indices of a study's outputs from a Saltelli design's f_A, f_B and f_AB, with bootstrap intervals.

First-order and total indices from ``scipy.stats.sobol_indices`` (Saltelli 2010's estimators on
outputs centred by the mean over A and B [1, 2]); their intervals from a percentile bootstrap over the
n rows, in batches (scipy's BCa bootstrap holds O(d n^2) values). The design, its shards and the
summary entries are :mod:`boomrisk.study.sensitivity`'s. :func:`ishigami` and :func:`ishigami_indices`
are the test function with known indices [3].

References
----------
.. [1] A. Saltelli et al., "Variance based sensitivity analysis of model output. Design and
   estimator for the total sensitivity index", Comput. Phys. Commun. 181, 259-270, 2010.
.. [2] scipy.stats.sobol_indices (SciPy 1.11 and later).
.. [3] T. Ishigami and T. Homma, "An importance quantification technique in uncertainty
   analysis for computer models", ISUMA 1990 (the test function with known indices).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from boomrisk.study.streams import SENSITIVITY_BOOTSTRAP_KEY

__all__ = ["MIN_EVENTS", "MIN_EFFECTIVE", "TABLE_COLUMNS", "SINGLE_INPUT_METHOD", "bootstrap_indices", "sobol_table",
           "top_total", "ishigami", "ishigami_indices"]


#: Fewest events of an indicator output (exceedance) for its indices to be reported.
MIN_EVENTS = 500


#: p_break's indices are flagged noisy when its effective sample size in A and B is below this.
MIN_EFFECTIVE = 500.0


def _saltelli(f_a, f_b, f_ab):
    """First-order and total indices, as scipy computes them (outputs centred by the mean over A and B).

    f_a, f_b: (..., n); f_ab: (d, ..., n). Returns (first, total), each (d, ...).
    """
    mean = 0.5 * (f_a.mean(axis=-1) + f_b.mean(axis=-1))
    f_a, f_b, f_ab = f_a - mean[..., None], f_b - mean[..., None], f_ab - mean[..., None]
    var = 0.5 * (np.mean(f_a**2, axis=-1) + np.mean(f_b**2, axis=-1))  # the variance over A and B (mean 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        first = np.mean(f_b * (f_ab - f_a), axis=-1) / var
        total = 0.5 * np.mean((f_a - f_ab) ** 2, axis=-1) / var
    return np.nan_to_num(first), np.nan_to_num(total)


def bootstrap_indices(f_a, f_b, f_ab, resamples, confidence, seed, batch=25):
    """Percentile-bootstrap intervals of the indices: rows resampled with replacement, in batches.

    Returns (first_low, first_high, total_low, total_high), each (d,), and the bootstrap
    standard errors (first_se, total_se). Memory: d x batch x n values at a time.
    Each resample's indices are those of ``scipy.stats.sobol_indices`` on outputs centred by the mean
    over A and B: first order S_i = mean(f_B (f_AB_i - f_A)) / V (Saltelli et al. 2010 [1]_), total
    S_Ti = mean((f_A - f_AB_i)^2) / (2 V) (Jansen 1999 [2]_), V the variance over A and B.

    Parameters
    ----------
    f_a, f_b : ndarray, shape (n,)
        The output on the rows of A and of B.
    f_ab : ndarray, shape (d, n)
        The output on the rows of each AB_i.
    resamples : int
        Bootstrap resamples of the n rows (the same rows of A, B and every AB_i in a resample).
    confidence : float
        Coverage of the percentile intervals, in (0, 1).
    seed : int
        The scenario's root seed; the draws are keyed by
        :data:`boomrisk.study.streams.SENSITIVITY_BOOTSTRAP_KEY`.
    batch : int, default 25
        Resamples computed at a time.

    Returns
    -------
    limits : tuple of ndarray
        ``(first_low, first_high, total_low, total_high)``, each shape (d,): the (1 - confidence) / 2
        and (1 + confidence) / 2 quantiles of the resampled indices.
    standard_errors : tuple of ndarray
        ``(first_se, total_se)``, each shape (d,): the standard deviations (ddof 1) of the resampled
        indices.

    References
    ----------
    .. [1] A. Saltelli et al., Comput. Phys. Commun. 181, 259-270, 2010.
    .. [2] M. J. W. Jansen, "Analysis of variance designs for model output", Comput. Phys. Commun.
       117, 35-43, 1999.
    """
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=SENSITIVITY_BOOTSTRAP_KEY))
    n = f_a.size
    first, total = [], []
    for start in range(0, resamples, batch):
        idx = rng.integers(0, n, size=(min(batch, resamples - start), n))
        s, t = _saltelli(f_a[idx], f_b[idx], f_ab[:, idx])
        first.append(s.T)
        total.append(t.T)
    first, total = np.concatenate(first), np.concatenate(total)
    alpha = (1.0 - confidence) / 2.0
    q = [alpha, 1.0 - alpha]
    f_low, f_high = np.quantile(first, q, axis=0)
    t_low, t_high = np.quantile(total, q, axis=0)
    return (f_low, f_high, t_low, t_high), (first.std(axis=0, ddof=1), total.std(axis=0, ddof=1))


#: Columns of the index table (also when every output is left out and it has no rows).
TABLE_COLUMNS = {"output": str, "input": str, "first_order": float, "first_low": float, "first_high": float,
                 "total_order": float, "total_low": float, "total_high": float, "variance": float, "flag": str,
                 "method": str}


#: The method of the indices of a study with one sampled input: no estimate is needed.
SINGLE_INPUT_METHOD = ("exact: one sampled input, so the output is a function of it alone and carries all of its "
                       "variance, S_1 = S_T = Var(E[Y | X]) / Var(Y) = 1 by definition (no estimate, no bootstrap)")


def sobol_table(outputs: dict, inputs, n, analysis, seed) -> tuple[pd.DataFrame, dict]:
    """Indices with intervals per output, and the notes (flags, outputs left out).

    ``outputs``: {name: values over the n (d + 2) rows in design order}. Columns
    :data:`TABLE_COLUMNS`: output, input, first_order, first_low, first_high, total_order,
    total_low, total_high, variance, flag, method. An output that takes one value only has no
    index (its variance is 0) and is left out with a note. With a single input (d = 1) both
    indices of a varying output are 1 by definition (:data:`SINGLE_INPUT_METHOD`); scipy's
    ``sobol_indices`` is called for d >= 2 only (it fails for d = 1).
    The indices are scipy's (first order Saltelli et al. 2010 [1]_, total Jansen 1999 [2]_, on outputs
    centred by the mean over A and B), their intervals those of :func:`bootstrap_indices`.

    Parameters
    ----------
    outputs : dict of array_like
        ``{name: values}``, each of n (d + 2) values over the rows in design order (A, B, AB_0, ...);
        ``exceeds`` needs :data:`MIN_EVENTS` events in A and B, ``p_break`` is flagged noisy below an
        effective sample size of :data:`MIN_EFFECTIVE` in A and B.
    inputs : sequence of str
        The d inputs (:func:`boomrisk.study.sensitivity.sensitivity_inputs`), in design order.
    n : int
        Rows of each of A, B and AB_i.
    analysis : boomrisk.study.sections.Analysis
        The scenario's analysis settings: ``confidence`` and ``sensitivity.bootstrap`` (resamples).
    seed : int
        The scenario's root seed (for :func:`bootstrap_indices`).

    Returns
    -------
    table : pandas.DataFrame
        A row per output kept and input, with the columns of :data:`TABLE_COLUMNS`: ``output``, ``input``,
        ``first_order``, ``first_low``, ``first_high``, ``total_order``, ``total_low``, ``total_high``,
        ``variance`` (the output's over A and B), ``flag`` (empty unless noisy) and ``method``; no rows
        (the same columns) when every output is left out.
    notes : dict of str
        ``{output: note}`` for the outputs left out (a rare exceedance, non-finite values, a constant)
        or flagged noisy.

    References
    ----------
    .. [1] A. Saltelli et al., "Variance based sensitivity analysis of model output. Design and
       estimator for the total sensitivity index", Comput. Phys. Commun. 181, 259-270, 2010.
    .. [2] M. J. W. Jansen, "Analysis of variance designs for model output", Comput. Phys. Commun.
       117, 35-43, 1999.
    """
    from scipy.stats import sobol_indices

    d = len(inputs)
    confidence = analysis.confidence
    resamples = analysis.sensitivity.bootstrap
    rows, notes = [], {}
    for name, values in outputs.items():
        values = np.asarray(values, dtype=float)
        f_a, f_b = values[:n], values[n:2 * n]
        f_ab = values[2 * n:].reshape(d, n)
        flag = ""
        if name == "exceeds":
            events = int(np.count_nonzero(f_a) + np.count_nonzero(f_b))
            if events < MIN_EVENTS:
                notes[name] = (f"left out: {events} exceedances in A and B (fewer than {MIN_EVENTS}); the indices "
                               f"of a rare indicator are noise")
                continue
        if name == "p_break":
            both = np.concatenate([f_a, f_b])
            effective = float(both.sum() ** 2 / np.sum(both**2)) if np.any(both > 0) else 0.0
            if effective < MIN_EFFECTIVE:
                flag = f"noisy: effective sample size {effective:.0f} in A and B; read log p_break"
                notes[name] = flag
        if not np.all(np.isfinite(values)):
            notes[name] = "left out: non-finite values"
            continue
        if values.min() == values.max():
            notes[name] = (f"left out: the output is constant ({values[0]:.6g} in every row): its variance is 0, "
                           f"so no index is defined")
            continue
        if d == 1:  # the definition, not an estimate (module docstring; scipy fails here): never noisy
            first = total = f_low = f_high = t_low = t_high = np.ones(1)
            method, flag = SINGLE_INPUT_METHOD, ""
            notes.pop(name, None)
        else:
            result = sobol_indices(func={"f_A": f_a[None, :], "f_B": f_b[None, :], "f_AB": f_ab[:, None, :]}, n=n)
            (f_low, f_high, t_low, t_high), _ = bootstrap_indices(f_a, f_b, f_ab, resamples, confidence, seed)
            first, total = np.atleast_1d(result.first_order), np.atleast_1d(result.total_order)
            method = (f"scipy.stats.sobol_indices (Saltelli 2010), n = {n}; {confidence:.0%} percentile "
                      f"bootstrap over rows, {resamples} resamples")
        variance = float(np.var(np.concatenate([f_a, f_b])))
        for k, input_name in enumerate(inputs):
            rows.append({"output": name, "input": input_name, "first_order": float(first[k]),
                         "first_low": float(f_low[k]), "first_high": float(f_high[k]),
                         "total_order": float(total[k]), "total_low": float(t_low[k]),
                         "total_high": float(t_high[k]), "variance": variance, "flag": flag, "method": method})
    if not rows:  # every output left out: the same columns, no rows (the notes say why)
        return pd.DataFrame({column: pd.Series(dtype=dtype) for column, dtype in TABLE_COLUMNS.items()}), notes
    return pd.DataFrame(rows), notes


def top_total(table: pd.DataFrame, k=3) -> dict:
    """The k largest total indices per output, with their intervals.

    Parameters
    ----------
    table : pandas.DataFrame
        The index table of :func:`sobol_table`.
    k : int, default 3
        How many inputs per output.

    Returns
    -------
    dict of str to list of dict
        By output, its k inputs of largest total index: ``input``, ``total_order``, ``ci_low``,
        ``ci_high`` (the total index's bootstrap interval) and ``first_order``.
    """
    out = {}
    for name, rows in table.groupby("output", sort=False):
        best = rows.sort_values("total_order", ascending=False).head(k)
        out[name] = [{"input": r.input, "total_order": r.total_order, "ci_low": r.total_low, "ci_high": r.total_high,
                      "first_order": r.first_order} for r in best.itertuples()]
    return out


def ishigami(x, a=7.0, b=0.1):
    """The Ishigami function on [-pi, pi]^3 (test of the index code; its indices are known in closed form).

    f(x) = sin x_1 + a sin^2 x_2 + b x_3^4 sin x_1 (Ishigami and Homma 1990 [1]_); its indices:
    :func:`ishigami_indices`.

    Parameters
    ----------
    x : array_like, shape (..., 3)
        Points of [-pi, pi]^3, the last axis (x_1, x_2, x_3).
    a : float, default 7.0
        Coefficient of sin^2 x_2.
    b : float, default 0.1
        Coefficient of x_3^4 sin x_1.

    Returns
    -------
    ndarray, shape (...)
        f at each point.

    References
    ----------
    .. [1] T. Ishigami and T. Homma, "An importance quantification technique in uncertainty analysis
       for computer models", ISUMA 1990.
    """
    x = np.asarray(x)
    return np.sin(x[..., 0]) + a * np.sin(x[..., 1]) ** 2 + b * x[..., 2] ** 4 * np.sin(x[..., 0])


def ishigami_indices(a=7.0, b=0.1):
    """Analytic first-order and total indices of :func:`ishigami` (Ishigami and Homma [3]).

    Parameters
    ----------
    a, b : float, default 7 and 0.1
        The function's constants.

    Returns
    -------
    first, total : ndarray, shape (3,)
        S_i and S_Ti of x1, x2, x3: V1 = (1 + b pi^4 / 5)^2 / 2, V2 = a^2 / 8,
        V13 = b^2 pi^8 (1/18 - 1/50), over V = V1 + V2 + V13.
    """
    v1 = 0.5 * (1 + b * math.pi**4 / 5) ** 2
    v2 = a**2 / 8
    v13 = b**2 * math.pi**8 * (1 / 18 - 1 / 50)
    v = v1 + v2 + v13
    return np.array([v1, v2, 0.0]) / v, np.array([v1 + v13, v2, v13]) / v
