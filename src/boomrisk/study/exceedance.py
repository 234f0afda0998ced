"""Exceedance of the envelope: counts by band with their binomial intervals, curves, quantiles, the (nu, DMF)
density, the drivers and rank correlations, and the running estimate.

Every estimate is a count k of exceedances in n trials with its interval
(:func:`boomrisk.study.precision.binomial_interval`: Wilson's by default, Clopper-Pearson's on request). Counts
are integers and quantiles are taken over the full columns in sample order, so the tables do not depend on the
shard count. For Latin hypercube and Sobol designs the samples are not independent; the binomial intervals are
then usually conservative.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy import stats

from boomrisk.study.precision import proportion_table

__all__ = ["exceedance_groups", "exceedance_curve", "quantile_curves", "dmf_density", "drivers", "convergence",
           "QUANTILES"]


QUANTILES = (0.5, 0.9, 0.99, 0.999)

#: Cells of the (nu, DMF) density table along nu and along DMF.
DENSITY_BINS = (160, 120)

#: Rank correlations, and the decile edges of the conditional tables, use at most this many
#: rows (the first, in design order), which bounds the aggregation's time and memory;
#: Spearman's rho then has a standard error near 1e-3. The conditional counts use every row.
RANK_ROWS = 1 << 20

#: Columns of the drivers table and of the rank-correlation table (also when they are empty).
DRIVERS_COLUMNS = {"parameter": str, "bin_low": float, "bin_high": float, "label": str, "n": np.int64,
                   "k": np.int64, "p": float, "ci_low": float, "ci_high": float, "method": str,
                   "confidence": float}
RANK_COLUMNS = {"parameter": str, "n": np.int64, "spearman_dmf": float, "spearman_ratio": float}


def no_varying_input(names) -> str:
    """The note of a study none of whose binned inputs varies: its drivers tables are written empty."""
    checked = f"none of {', '.join(names)} takes more than one value" if names else "no input is sampled"
    return (f"no varying input: {checked}, so there is nothing to bin the exceedance by (the drivers and "
            f"rank-correlation tables are empty)")


def _band_labels(edges, name):
    fmt = lambda v: "inf" if v >= 1e8 else f"{v:g}"  # noqa: E731
    return [f"{fmt(a)} <= {name} < {fmt(b)}" for a, b in zip(edges[:-1], edges[1:])]


def by_bins(values, exceeds, edges):
    """Exceedances k and trials n in each bin [edges[i], edges[i+1]) (integer counts)."""
    from boomrisk.study._binning import bin_counts

    return bin_counts(values, exceeds, edges)


def _group_counts(data, analysis, lo=0, hi=None):
    """(grouping, labels, k, n) per grouping of the exceedance table, over rows [lo, hi)."""
    rows = slice(lo, hi)
    exceeds = data["exceeds"][rows]
    out = [("overall", ["all"], np.array([exceeds.sum()]), np.array([exceeds.size]))]
    for name in ("nu", "damping"):
        edges = getattr(analysis, f"{name}_bands")
        k, n = by_bins(data[name][rows], exceeds, edges)
        out.append((f"{name} band", _band_labels(edges, name), k, n))
    peaked, repeated = data["peaked"][rows], data["repeated"][rows]
    groups = {
        "plain": ~peaked & ~repeated,
        "peaked": peaked & ~repeated,
        "repeated": ~peaked & repeated,
        "peaked and repeated": peaked & repeated,
    }
    out.append(("effect group", list(groups), np.array([exceeds[m].sum() for m in groups.values()]),
                np.array([m.sum() for m in groups.values()])))
    return out


def exceedance_groups(data, analysis, replicates=1) -> pd.DataFrame:
    """P(DMF > envelope) overall, by nu band, by damping band and by effect group (rows in that order).

    With R > 1 replicates (rows in sample order) each row also carries ``ci_low_rqmc``,
    ``ci_high_rqmc`` and ``method_rqmc``: the Student-t interval over the replicates'
    proportions (truncated to [0, 1]: :func:`boomrisk.study.precision.replicate_interval`), or the
    binomial interval when the group has fewer events than replicates.

    Parameters
    ----------
    data : dict of ndarray
        Per row, in sample order: ``exceeds`` (bool), ``nu`` [-], ``damping`` [-], ``peaked`` and
        ``repeated`` (bool).
    analysis : boomrisk.study.sections.Analysis
        The scenario's ``analysis``: its ``confidence`` and ``interval`` (wilson or clopper-pearson), and
        the band edges ``nu_bands`` and ``damping_bands``.
    replicates : int, default 1
        The design's replicates R, consecutive blocks of rows / R rows.

    Returns
    -------
    pandas.DataFrame
        Rows grouped by ``grouping``: overall ("all"), nu band, damping band, effect group (plain,
        peaked, repeated, peaked and repeated); a group with no rows is left out. Columns grouping,
        label, n, k, p (k / n [-]), ci_low, ci_high (the binomial interval), method, confidence; with
        R > 1 also ci_low_rqmc, ci_high_rqmc (the Student-t interval over the replicates,
        :func:`boomrisk.study.precision.replicate_interval`, truncated to [0, 1]) and method_rqmc.

    References
    ----------
    .. [1] E. B. Wilson, "Probable inference, the law of succession, and statistical inference",
       J. Am. Stat. Assoc. 22(158), 209-212, 1927.
    .. [2] C. J. Clopper and E. S. Pearson, "The use of confidence or fiducial limits illustrated in the
       case of the binomial", Biometrika 26(4), 404-413, 1934.
    .. [3] docs/user-guide/designs.md, "Replicates" and "Which interval each number carries".
    """
    from boomrisk.study.precision import replicate_interval

    if replicates > 1:  # one pass per replicate; the whole study's counts are their sums
        size = data["exceeds"].size // replicates
        parts = [_group_counts(data, analysis, r * size, (r + 1) * size) for r in range(replicates)]
        whole = [(grouping, labels, sum(part[g][2] for part in parts), sum(part[g][3] for part in parts))
                 for g, (grouping, labels, _, _) in enumerate(parts[0])]
    else:
        whole = _group_counts(data, analysis)
    tables = [proportion_table(labels, k, n, analysis).assign(grouping=grouping) for grouping, labels, k, n in whole]
    if replicates > 1:
        for g, (table, (_, _, k, n)) in enumerate(zip(tables, whole)):
            kept = np.flatnonzero(n > 0)
            k_r = np.array([parts[r][g][2] for r in range(replicates)])[:, kept]
            n_r = np.array([parts[r][g][3] for r in range(replicates)])[:, kept]
            low, high, method = [], [], []
            for j in range(kept.size):
                if k[kept[j]] < replicates:
                    low.append(table["ci_low"].iloc[j])
                    high.append(table["ci_high"].iloc[j])
                    method.append(f"{analysis.interval} (fewer events than replicates)")
                    continue
                interval = replicate_interval(k_r[:, j], n_r[:, j], confidence=analysis.confidence)
                low.append(interval.ci_low)
                high.append(interval.ci_high)
                method.append(interval.method)
            table["ci_low_rqmc"], table["ci_high_rqmc"], table["method_rqmc"] = low, high, method
    table = pd.concat(tables, ignore_index=True)
    return table[["grouping"] + [c for c in table.columns if c != "grouping"]]


def exceedance_curve(values, levels, analysis, quantity) -> pd.DataFrame:
    """P(value > x) over levels x, with intervals (the complementary CDF).

    Parameters
    ----------
    values : ndarray of float, shape (n,)
        The samples' values (the DMF, or DMF / envelope) [-].
    levels : array_like of float, shape (m,)
        The levels x [-].
    analysis : boomrisk.study.sections.Analysis
        The scenario's ``analysis``: its ``confidence`` and ``interval`` (wilson or clopper-pearson).
    quantity : str
        What the values are, written in the ``quantity`` column.

    Returns
    -------
    pandas.DataFrame
        One row per level: columns x, n (every sample), k (samples with value > x), p, ci_low, ci_high
        (the binomial interval), method, confidence and quantity.

    References
    ----------
    .. [1] E. B. Wilson, "Probable inference, the law of succession, and statistical inference",
       J. Am. Stat. Assoc. 22(158), 209-212, 1927.
    .. [2] C. J. Clopper and E. S. Pearson, "The use of confidence or fiducial limits illustrated in the
       case of the binomial", Biometrika 26(4), 404-413, 1934.
    """
    ordered = np.sort(values)
    n = ordered.size
    k = n - np.searchsorted(ordered, levels, side="right")
    table = proportion_table(np.asarray(levels, float), k, np.full(len(levels), n), analysis)
    return table.rename(columns={"label": "x"}).assign(quantity=quantity, x=lambda t: t["x"].astype(float))


def quantile_curves(nu, values, edges=None, grid=None) -> pd.DataFrame:
    """DMF quantiles (50, 90, 99, 99.9%) against nu: per grid point, or per nu bin.

    Parameters
    ----------
    nu : ndarray of float, shape (n,)
        Each sample's nu = f_d tau' [-].
    values : ndarray of float, shape (n,)
        Each sample's DMF [-].
    edges : ndarray of float, optional
        The nu bin edges [edges[i], edges[i+1]) (positive, increasing), used without ``grid``.
    grid : ndarray of float, optional
        The spectrum-mode grid of nu (increasing): each sample is taken at the first grid point at or
        above its nu.

    Returns
    -------
    pandas.DataFrame
        One row per grid point or bin with samples: columns nu (the grid point, or the bin's
        geometric centre), n, q50, q90, q99, q99.9 (the DMF's quantiles, :data:`QUANTILES`) and max.
    """
    rows = []
    if grid is not None:
        index = np.searchsorted(grid, nu)
        centres = grid
    else:
        index = np.digitize(nu, edges) - 1
        centres = np.sqrt(edges[:-1] * edges[1:])
    # A stable sort of small integers is a radix sort in numpy: linear in the rows.
    order = np.argsort(index.astype(np.int16), kind="stable")
    sorted_index = index[order]
    bounds = np.searchsorted(sorted_index, np.arange(len(centres) + 1))
    for j, centre in enumerate(centres):
        chunk = values[order[bounds[j]:bounds[j + 1]]]
        if chunk.size == 0:
            continue
        q = np.quantile(chunk, QUANTILES)
        rows.append({"nu": float(centre), "n": int(chunk.size), **{f"q{100 * p:g}": v for p, v in zip(QUANTILES, q)},
                     "max": float(chunk.max())})
    return pd.DataFrame(rows)


def dmf_density(nu, dmf, nu_max, dmf_top, bins=DENSITY_BINS) -> pd.DataFrame:
    """Counts of samples per (nu, DMF) cell on [0, nu_max] x [0, dmf_top], non-empty cells only.

    Cells are [edge_i, edge_i+1), the last closed; rows beyond nu_max are not counted (the
    figure shows nu up to its 99.9% quantile). Columns: nu_bin, dmf_bin, their edges, count.

    Parameters
    ----------
    nu, dmf : ndarray of float, shape (n,)
        Each sample's nu [-] and DMF [-].
    nu_max : float
        The top of the nu range (> 0) [-].
    dmf_top : float
        The top of the DMF range (> 0) [-]; samples above it (or with a negative nu or DMF) are not
        counted either.
    bins : tuple of int, default DENSITY_BINS
        The number of cells along nu and along DMF (equal widths from 0).

    Returns
    -------
    pandas.DataFrame
        One row per non-empty cell: columns nu_bin and dmf_bin (the cell's indices), nu_low, nu_high,
        dmf_low, dmf_high (its edges) and count.
    """
    nu_edges = np.linspace(0.0, nu_max, bins[0] + 1)
    dmf_edges = np.linspace(0.0, dmf_top, bins[1] + 1)
    inside = (nu >= 0) & (nu <= nu_max) & (dmf >= 0) & (dmf <= dmf_top)
    ix = np.minimum((nu[inside] * (bins[0] / nu_max)).astype(np.int64), bins[0] - 1)
    iy = np.minimum((dmf[inside] * (bins[1] / dmf_top)).astype(np.int64), bins[1] - 1)
    counts = np.bincount(ix * bins[1] + iy, minlength=bins[0] * bins[1])
    cell = np.flatnonzero(counts)
    i, j = np.divmod(cell, bins[1])
    return pd.DataFrame({"nu_bin": i, "dmf_bin": j, "nu_low": nu_edges[i], "nu_high": nu_edges[i + 1],
                         "dmf_low": dmf_edges[j], "dmf_high": dmf_edges[j + 1], "count": counts[cell]})


def _rank_correlation(rank_a, rank_b) -> float:
    """Pearson correlation of two rank arrays, by dot products (no centred copies); NaN (not defined) where
    either takes one value only (a DMF that no input moves)."""
    n = rank_a.size
    mean_a, mean_b = rank_a.mean(), rank_b.mean()
    cov = np.dot(rank_a, rank_b) / n - mean_a * mean_b
    var_a = np.dot(rank_a, rank_a) / n - mean_a * mean_a
    var_b = np.dot(rank_b, rank_b) / n - mean_b * mean_b
    if rank_a.min() == rank_a.max() or rank_b.min() == rank_b.max():
        return math.nan
    return float(cov / np.sqrt(var_a * var_b))


def drivers(column, names, exceeds, rank_dmf, rank_ratio, analysis, bins=10):
    """Which parameters drive exceedance.

    ``column(name)`` returns one parameter's values (read one at a time, to bound
    memory); ``rank_dmf`` and ``rank_ratio`` are the average ranks of the DMF and
    of DMF / envelope. Returns two tables: the exceedance probability conditional
    on deciles of each parameter (with intervals), and Spearman's rank
    correlation of each parameter with the DMF and with DMF / envelope, over the
    rows where the parameter is defined (delay: repeated booms only) among the
    rows that ``rank_dmf`` covers (the first :data:`RANK_ROWS`). A parameter that
    takes one value only is left out; when none varies, both tables are empty, with
    the columns :data:`DRIVERS_COLUMNS` and :data:`RANK_COLUMNS`.

    Parameters
    ----------
    column : callable
        ``column(name)``: the parameter's values in every row, in sample order (NaN where it is not
        defined).
    names : list of str
        The parameters (sample-table columns) to examine.
    exceeds : ndarray of bool, shape (rows,)
        Whether each row's DMF exceeds the envelope.
    rank_dmf, rank_ratio : ndarray of float, shape (r,)
        Average ranks of the DMF and of DMF / envelope over the first r rows (r <= :data:`RANK_ROWS`).
    analysis : boomrisk.study.sections.Analysis
        The scenario's ``analysis``: its ``confidence`` and ``interval`` (wilson or clopper-pearson).
    bins : int, default 10
        Quantile bins of each parameter (deciles), their edges from the first r rows where it is
        defined, duplicate edges merged, the end edges widened to every row's range.

    Returns
    -------
    conditional : pandas.DataFrame
        Columns :data:`DRIVERS_COLUMNS`: parameter, bin_low, bin_high, label, n, k, p, ci_low, ci_high
        (the binomial interval), method, confidence; a bin with no rows is left out.
    ranks : pandas.DataFrame
        Columns :data:`RANK_COLUMNS`: parameter, n (the rows ranked), spearman_dmf and spearman_ratio
        (NaN where the DMF or the ratio takes one value only).

    References
    ----------
    .. [1] C. Spearman, "The proof and measurement of association between two things", Am. J. Psychol.
       15(1), 72-101, 1904.
    """
    conditional, ranks = [], []
    for name in names:
        values = column(name)
        finite = np.isfinite(values)
        defined = values[finite]
        if defined.size == 0 or defined.min() == defined.max():
            continue
        head = values[: rank_dmf.size]
        head = head[np.isfinite(head)]
        edges = np.unique(np.quantile(head if head.size else defined, np.linspace(0, 1, bins + 1)))
        edges[0] = min(edges[0], defined.min())
        edges[-1] = np.nextafter(max(edges[-1], defined.max()), np.inf)
        del defined, head
        k, n = by_bins(values, exceeds, edges)  # NaN (an absent effect) falls in no bin
        table = proportion_table([f"[{a:.4g}, {b:.4g})" for a, b in zip(edges[:-1], edges[1:])], k, n, analysis)
        table.insert(0, "parameter", name)
        table.insert(1, "bin_low", edges[:-1][n > 0])
        table.insert(2, "bin_high", edges[1:][n > 0])
        conditional.append(table)
        values = values[: rank_dmf.size]
        finite = finite[: rank_dmf.size]
        everywhere = bool(finite.all())
        rank_values = stats.rankdata(values if everywhere else values[finite])
        del values
        # Ranks within a subset: ranking the global ranks keeps their order and ties.
        sub_dmf = rank_dmf if everywhere else stats.rankdata(rank_dmf[finite])
        sub_ratio = rank_ratio if everywhere else stats.rankdata(rank_ratio[finite])
        ranks.append({
            "parameter": name,
            "n": int(finite.sum()),
            "spearman_dmf": _rank_correlation(rank_values, sub_dmf),
            "spearman_ratio": _rank_correlation(rank_values, sub_ratio),
        })
        del rank_values, sub_dmf, sub_ratio
    if not conditional:  # no input varies: the same schema, no rows (the summary says why)
        return empty_table(DRIVERS_COLUMNS), empty_table(RANK_COLUMNS)
    return pd.concat(conditional, ignore_index=True), pd.DataFrame(ranks)


def empty_table(columns: dict) -> pd.DataFrame:
    """A table with no rows and the given column dtypes (the schema of its non-empty version)."""
    return pd.DataFrame({name: pd.Series(dtype=dtype) for name, dtype in columns.items()})


def convergence(indicator, analysis) -> pd.DataFrame:
    """Running estimate of P(exceed) and its interval at n = 64, 128, ... and the full n (sample order).

    Parameters
    ----------
    indicator : ndarray of bool, shape (n,)
        Each sample's event (it exceeds, or its curve crosses the envelope), in sample order.
    analysis : boomrisk.study.sections.Analysis
        The scenario's ``analysis``: its ``confidence`` and ``interval`` (wilson or clopper-pearson).

    Returns
    -------
    pandas.DataFrame
        One row per checkpoint (the powers of two from 64 below n, then n): columns samples, n, k, p,
        ci_low, ci_high (the binomial interval over the first ``samples`` samples), method,
        confidence and relative_half_width ((ci_high - ci_low) / 2 / p [-]; inf where p is 0).

    References
    ----------
    .. [1] E. B. Wilson, "Probable inference, the law of succession, and statistical inference",
       J. Am. Stat. Assoc. 22(158), 209-212, 1927.
    .. [2] C. J. Clopper and E. S. Pearson, "The use of confidence or fiducial limits illustrated in the
       case of the binomial", Biometrika 26(4), 404-413, 1934.
    """
    n_total = indicator.size
    checkpoints = [2**j for j in range(6, int(np.log2(max(n_total, 1))) + 1) if 2**j < n_total] + [n_total]
    counts = np.cumsum(indicator, dtype=np.int64)[np.array(checkpoints) - 1]
    table = proportion_table(np.array(checkpoints), counts, np.array(checkpoints), analysis)
    table = table.rename(columns={"label": "samples"}).astype({"samples": np.int64})
    half = (table["ci_high"] - table["ci_low"]).to_numpy() / 2
    p = table["p"].to_numpy()
    table["relative_half_width"] = np.divide(half, p, out=np.full_like(p, np.inf), where=p > 0)
    return table
