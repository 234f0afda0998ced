"""The aggregates of a study, written with their provenance: the exceedance tables (:mod:`boomrisk.study.exceedance`), a
flight's entries (:mod:`boomrisk.study.flight_report`) and the breakage statistics (:mod:`boomrisk.study.breakage_summary`), from shards
checked once (:func:`boomrisk.study.shards.check_shards`), in sample order; and the headline numbers of
summary.json.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import stats

from boomrisk.layout import BREAKAGE_TABLES, TABLES
from boomrisk.study.breakage_summary import breakage_tables
from boomrisk.study.exceedance import (
    DENSITY_BINS,
    QUANTILES,
    RANK_ROWS,
    by_bins,
    convergence,
    dmf_density,
    drivers,
    exceedance_curve,
    exceedance_groups,
    no_varying_input,
    quantile_curves,
)
from boomrisk.study.flight_report import NO_BOOM_HEARD, flight_study_entries
from boomrisk.study.precision import proportion_table
from boomrisk.study.sampling import COLUMNS, design_dimensions
from boomrisk.study.scenario import Scenario
from boomrisk.study.shards import check_shards, read_columns

__all__ = ["aggregate", "write_aggregates", "dmf_inputs_constant", "exact_by_construction"]


def dmf_inputs_constant(scenario: Scenario) -> bool:
    """Whether every input that acts on the DMF is a constant of the scenario (not only of the samples drawn).

    The DMF's inputs are the design's dimensions (sampled fields but the breakage ones, and each
    optional effect's presence) and, where the frequency comes from the pane, the pane class and
    the frequency factor. With none sampled every sample has the same DMF and envelope.

    Parameters
    ----------
    scenario : Scenario
        The study's scenario.

    Returns
    -------
    bool
        True when the design has no dimension and, with breakage and the frequency from the pane,
        there is one pane class and ``window.frequency_factor`` is not sampled.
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

    Parameters
    ----------
    p : float
        The share of samples that exceed (population mode) or whose curve crosses the envelope
        (spectrum mode), 0 or 1 [-].
    spectrum : bool, default False
        Whether the study is in spectrum mode.

    Returns
    -------
    str
        The note (summary.json ``notes.p_exceed``).
    """
    what = (f"P(DMF > envelope) is {p:g}" if not spectrum else
            f"P(the curve crosses the envelope) is {p:g} and P(DMF > envelope) is the share of the grid where the "
            f"one curve exceeds it")
    return (f"exact: every sample has the same DMF and envelope (every input that acts on the DMF is constant), so "
            f"{what} by construction; more samples change nothing (the interval stated is the binomial one of the "
            f"sample count, conservative here)")


def aggregate(scenario: Scenario, shard_paths) -> dict:
    """Every aggregate table of a study, and the headline numbers for its summary.

    Parameters
    ----------
    scenario : Scenario
        The study's scenario.
    shard_paths : iterable of str or path-like
        The study's solved shard files, in any order (checked and put in sample order by
        :func:`boomrisk.study.shards.check_shards`).

    Returns
    -------
    dict
        ``tables``: a dict of pandas.DataFrame by the names of :data:`boomrisk.layout.TABLES`
        (exceedance, exceedance_nu, exceedance_curve, quantiles, drivers, rank_correlation,
        convergence, dmf_density); ``summary``: the headline entries of summary.json (scenario,
        description, mode, design, samples, rows, p_exceed, p_exceed_rqmc, replicates,
        design_version, interval, p_dmf_gt_2.0, p_dmf_gt_2.5, dmf_quantiles, dmf_max,
        relative_half_width, density_grid, warnings, notes; p_curve_crosses_envelope in spectrum
        mode; with a flight, the ``flight`` entry of
        :func:`boomrisk.study.flight_report.flight_study_entries`).

    Raises
    ------
    boomrisk.study.shards.ShardError
        When the files are not exactly this study's shards.
    """
    return aggregate_checked(scenario, check_shards(scenario, shard_paths))


def aggregate_checked(scenario: Scenario, shard_paths) -> dict:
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
        k, n = by_bins(nu, exceeds, edges)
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
    flight_entries, flight_warnings = flight_study_entries(scenario, shard_paths) if scenario.flight else ({}, [])
    if scenario.flight and flight_entries["flight"]["heard"] == 0:
        dropped = flight_entries["flight"]["dropped"]
        notes["p_exceed"] = NO_BOOM_HEARD.format(
            dropped=f" or, {dropped} of them, dropped beyond its chart-valid edge by beyond_chart: drop" if dropped
            else "")
        warnings.append(notes["p_exceed"])
    elif deterministic:
        notes["p_exceed"] = exact_by_construction(k_boom / per_boom.size, scenario.mode == "spectrum")
    elif k_boom < analysis.min_exceedances:
        warnings.append(
            f"only {k_boom} exceedance(s) in {per_boom.size} samples (fewer than {analysis.min_exceedances}): "
            f"the estimate means little beyond its upper bound; run more samples"
        )
    last = out["convergence"].iloc[-1]

    from boomrisk.study.estimate import Estimate
    from boomrisk.study.precision import rqmc_proportion

    target = analysis.target_relative_error

    def estimate(row):
        low, high = float(row["ci_low"]), float(row["ci_high"])
        return Estimate(value=float(row["p"]), ci_low=low, ci_high=high, half_width=(high - low) / 2, k=int(row["k"]),
                        n=int(row["n"]), method=f"{analysis.interval} interval on the count"
                        ).with_target(target, n=int(row["n"]), design=scenario.design).to_dict()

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
        "p_exceed_rqmc": rqmc_proportion(exceeds, scenario.replicates, confidence=analysis.confidence,
                                         wilson_low=float(overall["ci_low"]), wilson_high=float(overall["ci_high"])
                                         ).with_target(target, n=exceeds.size, design=scenario.design).to_dict(),
        "replicates": scenario.replicates,
        "design_version": scenario.design_version,
        "interval": {"method": analysis.interval, "confidence": analysis.confidence},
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


def write_aggregates(scenario: Scenario, shard_paths, tables_dir, summary_path, breakage=False,
                     extra=None) -> dict:
    """Compute the aggregates and write them (Parquet tables, summary JSON), with provenance.

    ``breakage``: also the breakage tables and entries
    (:func:`boomrisk.study.breakage_summary.breakage_aggregates`), in the same process. ``extra``:
    entries computed elsewhere (the sensitivity step's) added to the summary.

    Parameters
    ----------
    scenario : Scenario
        The study's scenario.
    shard_paths : iterable of str or path-like
        The study's solved shard files, in any order (checked once for both passes).
    tables_dir : str or path-like
        The folder the tables are written to, ``<name>.parquet`` each (:data:`boomrisk.layout.TABLES`,
        and with ``breakage`` :data:`boomrisk.layout.BREAKAGE_TABLES`), with the provenance (and a
        degenerate table's ``note``) in their metadata.
    summary_path : str or path-like
        The summary JSON file written.
    breakage : bool, default False
        Also compute and write the breakage tables and summary entries.
    extra : dict, optional
        Entries added to the summary.

    Returns
    -------
    dict
        The summary as written: the ``summary`` of :func:`aggregate`, the breakage entries of
        :func:`boomrisk.study.breakage_summary.breakage_tables` with ``breakage``, ``extra``, and
        ``provenance`` (:func:`boomrisk.study.shards.provenance`).

    Raises
    ------
    boomrisk.study.shards.ShardError
        When the files are not exactly this study's shards.
    """

    from boomrisk.io import write_json, write_table
    from boomrisk.study.shards import provenance

    paths = check_shards(scenario, shard_paths)  # once for both passes (it reads every shard's ids)
    result = aggregate_checked(scenario, paths)
    meta = provenance(scenario)
    if breakage:
        tables, entries = breakage_tables(scenario, paths)
        result["tables"].update(tables)
        result["summary"]["warnings"] += entries.pop("warnings")
        result["summary"]["notes"].update(entries.pop("notes"))
        result["summary"].update(entries)
    notes = result["summary"]["notes"]
    for name in TABLES + (tuple(BREAKAGE_TABLES) if breakage else ()):
        write_table(result["tables"][name], f"{tables_dir}/{name}.parquet",
                    {**meta, **({"note": notes[name]} if name in notes else {})})
    summary = {**result["summary"], **(extra or {}), "provenance": meta}
    write_json(summary, summary_path)
    return summary
