"""Aggregates of a study: exceedance probabilities with binomial intervals, curves, drivers.

Every estimate is a count k of exceedances in n trials, reported with a 95%
(configurable) interval that behaves at k = 0 and k = n: Wilson's score
interval by default, Clopper-Pearson's exact interval on request. Counts are
integers and quantiles are taken over the full columns in sample order, so
the aggregates do not depend on the shard count.

The binomial intervals are exact (Clopper-Pearson) or near-nominal (Wilson)
for the random design. For Latin hypercube and Sobol designs the samples are
not independent; the same intervals are then usually conservative.

References
----------
.. [1] E. B. Wilson, "Probable inference, the law of succession, and statistical
   inference", J. Am. Stat. Assoc. 22, 209-212, 1927.
.. [2] C. J. Clopper and E. S. Pearson, "The use of confidence or fiducial limits
   illustrated in the case of the binomial", Biometrika 26, 404-413, 1934.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy import stats

from boomrisk.layout import BREAKAGE_TABLES, TABLES
from boomrisk.study.sampling import COLUMNS, design_dimensions
from boomrisk.study.scenario import Scenario
from boomrisk.study.shards import check_shards, read_columns

__all__ = [
    "binomial_interval",
    "proportion_table",
    "exceedance_groups",
    "exceedance_curve",
    "quantile_curves",
    "drivers",
    "convergence",
    "aggregate",
    "write_aggregates",
    "QUANTILES",
]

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


def dmf_inputs_constant(scenario: Scenario) -> bool:
    """Whether every input that acts on the DMF is a constant of the scenario (not only of the samples drawn).

    The DMF's inputs are the design's dimensions (sampled fields but the breakage ones, and each
    optional effect's presence) and, where the frequency comes from the pane, the pane class and
    the frequency factor. With none sampled every sample has the same DMF and envelope.
    """
    if design_dimensions(scenario):
        return False
    if scenario.breakage and scenario.frequency_from_pane:
        return len(scenario.panes) == 1 and not scenario.parameters["window.frequency_factor"].sampled
    return True


def exact_by_construction(p, spectrum=False) -> str:
    """The note of a study whose every sample is the same boom and window: its exceedance is exact.

    ``p``: the share of samples that exceed (population mode) or whose curve crosses the envelope
    (spectrum mode), 0 or 1; in spectrum mode each grid point's exceedance is 0 or 1 too, and
    P(DMF > envelope) over the rows is the share of the grid where the one curve is above it.
    """
    what = (f"P(DMF > envelope) is {p:g}" if not spectrum else
            f"P(the curve crosses the envelope) is {p:g} and P(DMF > envelope) is the share of the grid where the "
            f"one curve exceeds it")
    return (f"exact: every sample has the same DMF and envelope (every input that acts on the DMF is constant), so "
            f"{what} by construction; more samples change nothing (the interval stated is the binomial one of the "
            f"sample count, conservative here)")


#: What a flight study none of whose samples hears a boom says instead of "run more samples".
NO_BOOM_HEARD = ("no sample hears a boom: the flight's boom reaches no house (every sample is beyond the carpet's "
                 "cutoff{dropped}), so every exceedance and breakage probability is exactly 0 by construction; "
                 "there is nothing to estimate, and more samples change nothing")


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


def _band_labels(edges, name):
    fmt = lambda v: "inf" if v >= 1e8 else f"{v:g}"  # noqa: E731
    return [f"{fmt(a)} <= {name} < {fmt(b)}" for a, b in zip(edges[:-1], edges[1:])]


def _by_bins(values, exceeds, edges):
    """Exceedances k and trials n in each bin [edges[i], edges[i+1]) (integer counts)."""
    from boomrisk.study._binning import bin_counts

    return bin_counts(values, exceeds, edges)


def _group_counts(data, analysis, lo=0, hi=None):
    """(grouping, labels, k, n) per grouping of the exceedance table, over rows [lo, hi)."""
    rows = slice(lo, hi)
    exceeds = data["exceeds"][rows]
    out = [("overall", ["all"], np.array([exceeds.sum()]), np.array([exceeds.size]))]
    for name in ("nu", "damping"):
        edges = analysis[f"{name}_bands"]
        k, n = _by_bins(data[name][rows], exceeds, edges)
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
    """P(DMF > envelope) overall, by nu band, by effect group and by damping band.

    With R > 1 replicates (rows in sample order) each row also carries ``ci_low_rqmc``,
    ``ci_high_rqmc`` and ``method_rqmc``: the Student-t interval over the replicates'
    proportions (truncated at 0), or the binomial interval when the group has fewer events
    than replicates (:func:`boomrisk.study.precision.rqmc_proportion`).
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
                    method.append(f"{analysis['interval']} (fewer events than replicates)")
                    continue
                interval = replicate_interval(k_r[:, j], n_r[:, j], analysis["confidence"])
                low.append(interval["ci_low"])
                high.append(min(1.0, interval["ci_high"]))
                method.append(interval["method"])
            table["ci_low_rqmc"], table["ci_high_rqmc"], table["method_rqmc"] = low, high, method
    table = pd.concat(tables, ignore_index=True)
    return table[["grouping"] + [c for c in table.columns if c != "grouping"]]


def exceedance_curve(values, levels, analysis, quantity) -> pd.DataFrame:
    """P(value > x) over levels x, with intervals (the complementary CDF)."""
    ordered = np.sort(values)
    n = ordered.size
    k = n - np.searchsorted(ordered, levels, side="right")
    table = proportion_table(np.asarray(levels, float), k, np.full(len(levels), n), analysis)
    return table.rename(columns={"label": "x"}).assign(quantity=quantity, x=lambda t: t["x"].astype(float))


def quantile_curves(nu, values, edges=None, grid=None) -> pd.DataFrame:
    """DMF quantiles (50, 90, 99, 99.9%) against nu: per grid point, or per nu bin."""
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
        k, n = _by_bins(values, exceeds, edges)  # NaN (an absent effect) falls in no bin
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
        return _empty_table(DRIVERS_COLUMNS), _empty_table(RANK_COLUMNS)
    return pd.concat(conditional, ignore_index=True), pd.DataFrame(ranks)


def _empty_table(columns: dict) -> pd.DataFrame:
    """A table with no rows and the given column dtypes (the schema of its non-empty version)."""
    return pd.DataFrame({name: pd.Series(dtype=dtype) for name, dtype in columns.items()})


def convergence(indicator, analysis) -> pd.DataFrame:
    """Running estimate of P(exceed) and its interval at n = 64, 128, ... and the full n (sample order)."""
    n_total = indicator.size
    checkpoints = [2**j for j in range(6, int(np.log2(max(n_total, 1))) + 1) if 2**j < n_total] + [n_total]
    counts = np.cumsum(indicator, dtype=np.int64)[np.array(checkpoints) - 1]
    table = proportion_table(np.array(checkpoints), counts, np.array(checkpoints), analysis)
    table = table.rename(columns={"label": "samples"}).astype({"samples": np.int64})
    half = (table["ci_high"] - table["ci_low"]).to_numpy() / 2
    p = table["p"].to_numpy()
    table["relative_half_width"] = np.divide(half, p, out=np.full_like(p, np.inf), where=p > 0)
    return table


def aggregate(scenario: Scenario, shard_paths) -> dict:
    """Every aggregate table of a study, and the headline numbers for its summary."""
    return _aggregate(scenario, check_shards(scenario, shard_paths))


def _aggregate(scenario: Scenario, shard_paths) -> dict:
    """:func:`aggregate` of shards already checked (:func:`boomrisk.study.shards.check_shards`), in sample order."""
    analysis = scenario.analysis
    sampled = [COLUMNS[f] for f in design_dimensions(scenario) if not f.startswith("present:")]
    # Whole columns are read a few at a time and dropped when done, so that a study of
    # 10 million rows aggregates in under 1 GB.
    data = read_columns(shard_paths, ["nu", "exceeds", "damping", "peaked", "repeated"])
    n_rows = data["exceeds"].size
    out = {"exceedance": exceedance_groups(data, analysis, scenario.replicates)}
    nu, exceeds = data["nu"], data["exceeds"]
    del data
    dmf = read_columns(shard_paths, ["dmf"])["dmf"]
    if scenario.mode == "spectrum":
        grid = scenario.nu_grid
        k = exceeds.reshape(-1, grid.size).sum(axis=0)
        out["exceedance_nu"] = proportion_table(grid, k, np.full(grid.size, scenario.samples), analysis).rename(
            columns={"label": "nu"}).astype({"nu": float})
        per_boom = exceeds.reshape(-1, grid.size).any(axis=1)
        out["quantiles"] = quantile_curves(nu, dmf, grid=grid)
    else:
        edges = np.geomspace(max(nu.min(), 1e-3) * 0.999, nu.max() * 1.001, 41)
        k, n = _by_bins(nu, exceeds, edges)
        centres = np.sqrt(edges[:-1] * edges[1:])
        out["exceedance_nu"] = proportion_table(centres, k, n, analysis).rename(columns={"label": "nu"}).astype(
            {"nu": float})
        per_boom = exceeds
        out["quantiles"] = quantile_curves(nu, dmf, edges=edges)
    # Every input of the DMF a constant: every sample is the same boom and window, the exceedance 0 or 1 exactly.
    deterministic = dmf_inputs_constant(scenario)
    density_grid = {"nu_max": float(np.quantile(nu, 0.999)), "dmf_top": max(3.0, float(dmf.max()) * 1.02),
                    "bins": list(DENSITY_BINS)}
    out["dmf_density"] = dmf_density(nu, dmf, density_grid["nu_max"], density_grid["dmf_top"])
    del nu
    ratio = dmf / read_columns(shard_paths, ["envelope"])["envelope"]
    levels = np.round(np.arange(0.0, max(4.0, float(dmf.max()) + 0.05), 0.01), 2)
    out["exceedance_curve"] = pd.concat([
        exceedance_curve(dmf, levels, analysis, "dmf"),
        exceedance_curve(ratio, np.round(np.arange(0.5, 1.5001, 0.005), 3), analysis, "dmf / envelope"),
    ], ignore_index=True)
    dmf_quantiles = np.quantile(dmf, QUANTILES)
    dmf_max = float(dmf.max())
    rank_dmf = stats.rankdata(dmf[:RANK_ROWS])
    rank_ratio = stats.rankdata(ratio[:RANK_ROWS])
    del dmf, ratio
    names = sampled + (["nu"] if scenario.mode == "population" else [])
    column = lambda name: read_columns(shard_paths, [name])[name]  # noqa: E731
    out["drivers"], out["rank_correlation"] = drivers(column, names, exceeds, rank_dmf, rank_ratio, analysis)
    # notes: a table's or estimate's name -> what it says when degenerate (summary.json "notes"; a table's
    # metadata "note")
    notes = {}
    if out["drivers"].empty:
        notes["drivers"] = notes["rank_correlation"] = no_varying_input(names)
    out["convergence"] = convergence(per_boom, analysis)

    overall = out["exceedance"].iloc[0]
    curve = out["exceedance_curve"]
    warnings = []
    k_boom = int(per_boom.sum())
    flight_entries, flight_warnings = _flight_entries(scenario, shard_paths) if scenario.flight else ({}, [])
    if scenario.flight and flight_entries["flight"]["heard"] == 0:
        dropped = flight_entries["flight"]["dropped"]
        notes["p_exceed"] = NO_BOOM_HEARD.format(
            dropped=f" or, {dropped} of them, dropped beyond its chart-valid edge by beyond_chart: drop" if dropped
            else "")
        warnings.append(notes["p_exceed"])
    elif deterministic:
        notes["p_exceed"] = exact_by_construction(k_boom / per_boom.size, scenario.mode == "spectrum")
    elif k_boom < analysis["min_exceedances"]:
        warnings.append(
            f"only {k_boom} exceedance(s) in {per_boom.size} samples (fewer than {analysis['min_exceedances']}): "
            f"the estimate means little beyond its upper bound; run more samples"
        )
    last = out["convergence"].iloc[-1]

    from boomrisk.study.precision import rqmc_proportion, with_target

    target = analysis.get("target_relative_error")

    def estimate(row):
        p = float(row["p"])
        half = (float(row["ci_high"]) - float(row["ci_low"])) / 2
        return with_target({"k": int(row["k"]), "n": int(row["n"]), **{k: float(row[k]) for k in ("p", "ci_low", "ci_high")},
                            "relative_half_width": half / p if p > 0 else math.inf,
                            "method": f"{analysis['interval']} interval on the count"},
                           int(row["n"]), target, scenario.design)

    def level(x):
        return estimate(curve[(curve["quantity"] == "dmf") & np.isclose(curve["x"], x)].iloc[0])

    summary = {
        "scenario": scenario.name,
        "description": scenario.config.get("description", ""),
        "mode": scenario.mode,
        "design": scenario.design,
        "samples": scenario.samples,
        "rows": int(n_rows),
        "p_exceed": estimate(overall),
        "p_exceed_rqmc": with_target(rqmc_proportion(exceeds, scenario.replicates, analysis["confidence"],
                                                     float(overall["ci_low"]), float(overall["ci_high"])),
                                     exceeds.size, target, scenario.design),
        "replicates": scenario.replicates,
        "design_version": scenario.design_version,
        "interval": {"method": analysis["interval"], "confidence": analysis["confidence"]},
        "p_dmf_gt_2.0": level(2.0),
        "p_dmf_gt_2.5": level(2.5),
        "dmf_quantiles": {f"q{100 * q:g}": float(v) for q, v in zip(QUANTILES, dmf_quantiles)},
        "dmf_max": dmf_max,
        "relative_half_width": float(last["relative_half_width"]) if last["p"] > 0 else None,
        "density_grid": density_grid,
        "warnings": warnings,
        "notes": notes,
    }
    if scenario.mode == "spectrum":
        summary["p_curve_crosses_envelope"] = estimate(last)
    if scenario.flight:
        summary.update(flight_entries)
        summary["warnings"] += flight_warnings
        summary["p_exceed"]["per"] = "flight-window pair (no boom heard: no exceedance)"
    return {"tables": out, "summary": summary}


def nominal_flight(scenario: Scenario) -> dict:
    """The flight's inputs at their medians (the flight the carpet figure and the summary describe)."""
    from boomrisk.physics.flight import WEIGHT_KG_TO_N

    median = {}
    for field, parameter in scenario.parameters.items():
        if field.startswith("flight.") and field not in ("flight.overpressure_scatter", "flight.duration_scatter",
                                                         "flight.carpet_position", "flight.lateral_offset_m"):
            median[field.split(".")[1]] = float(parameter.ppf(np.array([0.5]))[0])
    if "weight_kg" in median:
        median["weight_n"] = median.pop("weight_kg") * WEIGHT_KG_TO_N
    return median


def flight_carpet(scenario: Scenario, points=101):
    """The nominal flight's boom across the carpet (:func:`boomrisk.physics.flight.carpet`); a climbing or
    descending flight is predicted on the track only, so its carpet half-widths are reported as 0."""
    from boomrisk.physics.flight import carpet

    f = nominal_flight(scenario)
    table, valid, cutoff = carpet(f["mach"], f["altitude_m"], f["length_m"], f["weight_n"],
                                  aircraft_class=scenario.aircraft_class, shape=f.get("shape_factor"),
                                  ground_m=f["ground_elevation_m"], flight_path_deg=f["flight_path_angle_deg"],
                                  reflection_factor=f["reflection_factor"], points=points)
    if f["flight_path_angle_deg"] != 0.0:
        valid = cutoff = 0.0
    return table, valid, cutoff


def _flight_entries(scenario: Scenario, paths) -> dict:
    """The flight's summary: its nominal boom on the track, the carpet, and how the samples fell on it."""
    from boomrisk.physics.flight import FLAGS

    table, valid, cutoff = flight_carpet(scenario, points=2)
    data = read_columns(paths, ["boom_heard", "boom_flags", "overpressure_nominal_pa", "positive_duration_s"])
    heard, flags = data["boom_heard"], data["boom_flags"]
    n = heard.size
    counts = {text: int(np.count_nonzero(flags & bit)) for bit, text in FLAGS.items()}
    nominal = data["overpressure_nominal_pa"][heard]
    entries = {"flight": {
        "nominal": nominal_flight(scenario), "aircraft_class": scenario.aircraft_class,
        "on_track": {"overpressure_pa": float(table["overpressure_pa"].iloc[0]),
                     "overpressure_psf": float(table["overpressure_psf"].iloc[0]),
                     "duration_s": float(table["duration_s"].iloc[0])},
        "carpet_half_width_chart_valid_m": valid, "carpet_half_width_cutoff_m": cutoff,
        "carpet_note": "chart-valid: M_e >= 1.2; cutoff: M_e a_v = a_g (derived criterion, straight rays, wind ignored)",
        "samples": n, "heard": int(heard.sum()), "flag_counts": counts,
        "beyond_chart": scenario.config["flight"]["beyond_chart"],
        "dropped": int(np.count_nonzero((flags & 1) & ~(flags & 2))) if scenario.config["flight"][
            "beyond_chart"] == "drop" else 0,
        "overpressure_nominal_psf_quantiles": {f"q{100 * q:g}": float(v) / 47.880 for q, v in
                                               zip((0.05, 0.5, 0.95), np.quantile(nominal, (0.05, 0.5, 0.95)))}
        if nominal.size else {},
        "positive_duration_s_quantiles": {f"q{100 * q:g}": float(v) for q, v in
                                          zip((0.05, 0.5, 0.95), np.quantile(data["positive_duration_s"],
                                                                              (0.05, 0.5, 0.95)))},
    }}
    warnings = []
    if counts[FLAGS[4]]:
        warnings.append(f"{counts[FLAGS[4]]} samples have a lift parameter outside the K_S chart (read at its edge)")
    if counts[FLAGS[8]]:
        warnings.append(f"{counts[FLAGS[8]]} samples have a vehicle altitude outside a chart (read at its top)")
    return entries, warnings


def breakage_aggregates(scenario: Scenario, shard_paths):
    """P_b per boom (conditional and plain), fragility curves and the breakage table; their summary entries."""
    return _breakage_aggregates(scenario, check_shards(scenario, shard_paths))


def _breakage_aggregates(scenario: Scenario, paths):
    """:func:`breakage_aggregates` of shards already checked, in sample order."""
    from boomrisk.study.fragility import breakage_table, coverage_note, failure_shift, fragility_table, mean_estimate
    from boomrisk.study.precision import with_target

    analysis = scenario.analysis
    replicates, target = scenario.replicates, analysis.get("target_relative_error")
    categories = {"pane_class": [p.name for p in scenario.panes]}
    # Two passes over the columns, so that at most five whole columns are held at once (1 GB at 10M rows).
    data = read_columns(paths, ["dmf", "load_duration_s", "pane_class"], categories=categories)
    weakened = scenario.weakened
    pressure, to_pa = scenario.overpressure
    heard = None
    if scenario.flight:  # the scatter about each sample's nominal overpressure is integrated out
        nominal = read_columns(paths, ["overpressure_nominal_pa"])["overpressure_nominal_pa"]
        heard = nominal > 0
        to_pa = float(np.median(nominal[heard])) if heard.any() else 1.0
        data["pressure_scale"] = nominal / to_pa
        del nominal
    median_pa = float(pressure.ppf(np.array([0.5]))[0]) * to_pa
    fragility, integrated_weights = fragility_table(data, scenario.panes, weakened, (pressure, to_pa), analysis,
                                                    replicates, per_sample=True)
    del data
    n = scenario.samples
    coverage = coverage_note(scenario.design, replicates)
    nominal = fragility[(fragility["curve"] == "nominal") & (fragility["pane_class"] == "all")]
    at_median = nominal.iloc[int(np.argmin(np.abs(nominal["overpressure_pa"] - median_pa)))]
    integrated = {key: _plain(at_median[key]) for key in ("p", "ci_low", "ci_high", "n", "relative_half_width",
                                                          "effective_n", "flagged", "method")}
    integrated["quadrature_error"] = float(at_median["quadrature_error"])
    no_load = median_pa <= 0 and not pressure.sampled  # a constant overpressure of 0: P_b is 0, not a grid point's
    if no_load:
        integrated.update(p=0.0, ci_low=0.0, ci_high=0.0, relative_half_width=math.inf, effective_n=0.0,
                          flagged=False, quadrature_error=0.0,
                          method="exact: the overpressure is a constant 0 (no load, no break)")
    integrated = with_target({**integrated, "coverage": coverage}, n, target, scenario.design)
    per_boom_heard = None
    if heard is not None:
        per_boom_heard = mean_estimate(integrated_weights, analysis["confidence"], analysis["min_effective_samples"],
                                       replicates, heard)
        per_boom_heard["method"] += ", overpressure scatter integrated out by quadrature; samples with a boom only"
        per_boom_heard = with_target({**per_boom_heard, "heard_share": float(heard.mean())}, n, target,
                                     scenario.design)
    no_boom_heard = heard is not None and not heard.any()
    del heard
    data = read_columns(paths, ["p_break", "broken", "overpressure_pa", "pane_class", "nu", "peaked", "repeated"],
                        categories=categories)
    conditional = mean_estimate(data["p_break"], analysis["confidence"], analysis["min_effective_samples"],
                                replicates)
    conditional = with_target({**conditional, "coverage": coverage}, n, target, scenario.design)
    k = int(np.count_nonzero(data["broken"]))
    low, high = binomial_interval(k, n, analysis["confidence"], analysis["interval"])
    plain = with_target({"p": k / n, "ci_low": float(low), "ci_high": float(high), "k": k, "n": n,
                         "relative_half_width": (float(high) - float(low)) / 2 / (k / n) if k else math.inf,
                         "method": f"{analysis['interval']} interval on the count of broken panes"},
                        n, target, scenario.design)
    if target is not None:
        half = fragility["relative_half_width"].to_numpy()
        fragility["target_met"] = half <= target
        fragility["samples_needed"] = np.where(half <= target, 0, np.ceil(n * (np.minimum(half, 1e6) / target) ** 2))
    tables = {"breakage": breakage_table(data, scenario.panes, analysis, replicates, integrated_weights),
              "fragility": fragility}
    weights = data["p_break"]
    weak_share = _weakened_share(scenario, paths, weights)
    del data
    names = [COLUMNS[f] for f in design_dimensions(scenario) if not f.startswith("present:")]
    names += ["nu", "overpressure_pa"] + (["frequency_hz"] if scenario.frequency_from_pane else [])
    names += ["peaked", "repeated"]
    tables["failure_shift"] = failure_shift(lambda name: read_columns(paths, [name])[name], names, weights,
                                            integrated_weights)
    no_break = not (np.any(weights > 0) or np.any(integrated_weights > 0))  # P(break) 0 in every sample
    del weights, integrated_weights

    def curve_points(curve):
        rows = fragility[(fragility["curve"] == curve) & (fragility["pane_class"] == "all")]
        out = {}
        for x in analysis["fragility"]["at_psf"]:
            row = rows.iloc[int(np.argmin(np.abs(rows["overpressure_psf"] - x)))]
            out[f"{x:g}"] = with_target({key: _plain(row[key]) for key in ("p", "ci_low", "ci_high",
                                                                             "relative_half_width", "effective_n",
                                                                             "method")}, n, target, scenario.design)
        return out

    warnings, notes = [], {}
    no_break = no_break or no_load
    if no_boom_heard or no_break:  # P_b is 0 exactly: nothing to estimate, and the flags' "run more samples" is wrong
        why = ("no sample hears a boom (the flight's boom reaches no house)" if no_boom_heard else
               "the overpressure is a constant 0 (no load)" if no_load else
               "P(break) is 0 in every sample to double precision (every load is far below the panes' strength)")
        notes["p_break"] = f"exactly 0: {why}; there is nothing to estimate, and more samples change nothing"
        notes["failure_shift"] = f"empty: {why}, so there is no law of the inputs given a break"
        if per_boom_heard is not None and no_boom_heard:
            notes["p_break_per_boom_heard"] = "nothing to estimate: no sample hears a boom"
        warnings.append(f"P_b = 0 exactly: {why}; there is nothing to estimate, and more samples change nothing")
    else:
        if tables["failure_shift"].empty:
            notes["failure_shift"] = ("empty: no input varies across the samples, so no input shifts given a "
                                      "break")
        if conditional["flagged"] and not integrated["flagged"]:
            warnings.append(f"P_b from the sampled overpressure (p_break_sampled) rests on "
                            f"{conditional['effective_n']:.0f} effective samples "
                            f"({conditional['effective_n'] / replicates:.0f} per replicate): its interval may "
                            f"undercover; read p_break, with the overpressure integrated out")
        if target is not None:
            missed = fragility[fragility["relative_half_width"] > target]
            if len(missed):
                warnings.append(f"{len(missed)} of {len(fragility)} fragility points miss the target relative "
                                f"error {target:g} (target_met false in tables/fragility.parquet)")
        if integrated["flagged"]:
            warnings.append(_effective_n_warning(integrated["effective_n"], replicates,
                                                 analysis["min_effective_samples"]))
    panes = [{"name": p.name, "share": p.share, "type": p.glass_type, "width_m": p.width_m, "height_m": p.height_m,
              "thickness_mm": p.thickness_mm, "min_thickness_mm": p.min_thickness_m * 1e3,
              "plate_frequency_hz": p.frequency_hz, "strength_model": "plate" if p.from_plate else p.model,
              "load_resistance_pa": p.load_resistance_pa,
              {"weibull": "weibull_shape", "lognormal": "sigma_ln", "gfpm": "gfpm_exponent"}[p.model]: p.shape,
              "duration_exponent": p.duration_exponent,
              **({"gfpm": p.law.provenance()} if p.model == "gfpm" else {}),
              **({"note": "plate preset: a lower bound on strength (small-deflection stress; conservative)"}
                 if p.from_plate else {})} for p in scenario.panes]
    if per_boom_heard is not None:
        integrated["per"] = "flight-pane pair (no boom heard: no break)"
    if weak_share is not None:
        integrated["weakened_share_of_p_break"] = weak_share
        integrated["note"] = (f"{100 * weak_share:.0f}% of P_b comes from the weakened share "
                              f"({100 * weakened['share']:g}% of panes at strength factor "
                              f"{weakened['strength_factor']:g}, an assumption)")
    entries = {
        "p_break": integrated,
        **({"p_break_per_boom_heard": per_boom_heard} if per_boom_heard is not None else {}),
        "p_break_sampled": conditional,
        "p_break_plain": plain,
        "fragility_fixed": curve_points("fixed"),
        "fragility_nominal": curve_points("nominal"),
        "overpressure_median_pa": math.nan if no_boom_heard else median_pa,  # (of the booms heard; none: null)
        "glass": {"panes": panes, "load_duration": scenario.config["glass"]["load_duration"],
                  "load_duration_note": ("positive phase tau' [uncertain; conservative: the static-fatigue-equivalent "
                                         "duration of the response is shorter]")
                  if scenario.config["glass"]["load_duration"] == "positive_phase" else "a constant duration (s)",
                  "weakened": weakened,
                  "frequency": ("the panes' plate frequency f11 times window.frequency_factor"
                                if scenario.frequency_from_pane else "window.frequency_hz as given (glass: sets "
                                                                     "the strength only)")},
        "warnings": warnings,
        "notes": notes,
    }
    return tables, entries


def _effective_n_warning(effective_n, replicates, min_effective) -> str:
    """The flag of P_b's interval, with the value it compares: the effective sample size per replicate.

    The interval is the Student-t one over the R replicate means, which holds when each replicate
    mean is near-normal, that is, carried by enough samples of its own: the flag compares the
    effective sample size of one replicate, (sum p)^2 / sum p^2 over all the samples divided by R,
    with ``analysis.min_effective_samples`` (with R = 1, the whole design's).
    """
    per = effective_n / replicates
    value = (f"{per:.1f} per replicate ({effective_n:.1f} over all {replicates} replicates)" if replicates > 1
             else f"{effective_n:.1f}")
    return (f"P_b's effective sample size is {value}, below analysis.min_effective_samples = {min_effective:g}: a mean "
            f"carried by a few samples; its interval undercovers. Run more samples")


def _weakened_share(scenario: Scenario, paths, p_break):
    """The share of P_b (sampled overpressure) that the weakened panes carry: f mean(F_weak) / mean(p_break)."""
    share = scenario.weakened["share"]
    total = float(np.sum(p_break))
    if share <= 0 or not total > 0:
        return None
    weak = read_columns(paths, ["p_break_weakened"])["p_break_weakened"]
    return float(share * np.sum(weak) / total)


def _plain(value):
    """A table cell as a JSON value (numpy scalars to Python)."""
    return value.item() if hasattr(value, "item") else value


def write_breakage(scenario: Scenario, shard_paths, tables_dir, summary_path) -> dict:
    """Write the breakage and fragility tables and the breakage summary entries (merged into summary.json later)."""
    import pyarrow as pa

    from boomrisk.io import write_json, write_parquet
    from boomrisk.study.shards import provenance

    tables, entries = breakage_aggregates(scenario, shard_paths)
    meta = provenance(scenario)
    for name, table in tables.items():
        write_parquet(pa.Table.from_pandas(table, preserve_index=False).replace_schema_metadata({}),
                      f"{tables_dir}/{name}.parquet", meta)
    write_json({**entries, "provenance": meta}, summary_path)
    return entries


def write_aggregates(scenario: Scenario, shard_paths, tables_dir, summary_path, breakage=False,
                     extra=None) -> dict:
    """Compute the aggregates and write them (Parquet tables, summary JSON), with provenance.

    ``breakage``: also the breakage tables and entries (:func:`breakage_aggregates`), in the same
    process. ``extra``: entries computed elsewhere (the sensitivity step's) added to the summary.
    """
    import pyarrow as pa

    from boomrisk.io import write_json, write_parquet
    from boomrisk.study.shards import provenance

    paths = check_shards(scenario, shard_paths)  # once for both passes (it reads every shard's ids)
    result = _aggregate(scenario, paths)
    meta = provenance(scenario)
    if breakage:
        tables, entries = _breakage_aggregates(scenario, paths)
        result["tables"].update(tables)
        result["summary"]["warnings"] += entries.pop("warnings")
        result["summary"]["notes"].update(entries.pop("notes"))
        result["summary"].update(entries)
    notes = result["summary"]["notes"]
    for name in TABLES + (tuple(BREAKAGE_TABLES) if breakage else ()):
        table = pa.Table.from_pandas(result["tables"][name], preserve_index=False)
        write_parquet(table.replace_schema_metadata({}), f"{tables_dir}/{name}.parquet",
                      {**meta, **({"note": notes[name]} if name in notes else {})})
    summary = {**result["summary"], **(extra or {}), "provenance": meta}
    write_json(summary, summary_path)
    return summary
