"""The breakage statistics of a study: P_b per boom (conditional and plain) with its precision, the fragility
curves, the breakage table, and their summary entries (``docs/user-guide/breakage.md``, per boom and fragility
curves; the estimators are :mod:`boomrisk.study.fragility`'s)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from boomrisk.study.estimate import Estimate
from boomrisk.study.precision import binomial_estimate
from boomrisk.study.sampling import COLUMNS, design_dimensions
from boomrisk.study.scenario import Scenario
from boomrisk.study.sections import Overpressure
from boomrisk.study.shards import check_shards, read_columns

__all__ = ["breakage_aggregates", "breakage_tables", "write_breakage"]


def breakage_aggregates(scenario: Scenario, shard_paths):
    """P_b per boom (conditional and plain), fragility curves and the breakage table; their summary entries.

    Parameters
    ----------
    scenario : Scenario
        The study's scenario, with a ``glass:`` section.
    shard_paths : iterable of str or path-like
        The study's solved shard files, in any order (checked and put in sample order by
        :func:`boomrisk.study.shards.check_shards`).

    Returns
    -------
    tables : dict
        pandas.DataFrame by the names of :data:`boomrisk.layout.BREAKAGE_TABLES`: ``breakage``
        (:func:`boomrisk.study.breakage_drivers.breakage_table`), ``fragility``
        (:func:`boomrisk.study.fragility.fragility_table`; with ``analysis.target_relative_error``
        also ``target_met`` and ``samples_needed``) and ``failure_shift``
        (:func:`boomrisk.study.breakage_drivers.failure_shift`).
    entries : dict
        The summary entries: ``p_break`` (P_b per boom, the overpressure integrated out),
        ``p_break_per_boom_heard`` (a flight only), ``p_break_sampled``, ``p_break_plain`` (the count
        of broken panes), ``fragility_fixed`` and ``fragility_nominal`` (an estimate at each
        ``analysis.fragility.at_psf``, keyed by its value in psf), ``overpressure_median_pa`` [Pa]
        (NaN when no sample hears a boom), ``glass`` (the pane classes, load duration, weakened share
        and frequency), ``warnings`` (list of str) and ``notes`` (dict of str).

    Raises
    ------
    boomrisk.study.shards.ShardError
        When the files are not exactly this study's shards.
    """
    return breakage_tables(scenario, check_shards(scenario, shard_paths))


def breakage_tables(scenario: Scenario, paths):
    """:func:`breakage_aggregates` of shards already checked, in sample order.

    Parameters
    ----------
    scenario : Scenario
        The study's scenario, with a ``glass:`` section.
    paths : list of str or path-like
        The study's shard files, checked (:func:`boomrisk.study.shards.check_shards`), in sample order.

    Returns
    -------
    tables, entries : dict
        As :func:`breakage_aggregates` returns them.
    """
    from boomrisk.study.breakage_drivers import breakage_table, failure_shift
    from boomrisk.study.fragility import coverage_note, fragility_table, mean_estimate

    analysis = scenario.analysis
    replicates, target = scenario.replicates, analysis.target_relative_error
    options = {"confidence": analysis.confidence, "min_effective": analysis.min_effective_samples}
    categories = {"pane_class": [p.name for p in scenario.panes]}
    # Two passes over the columns, so that at most five whole columns are held at once (1 GB at 10M rows).
    data = read_columns(paths, ["dmf", "load_duration_s", "pane_class"], categories=categories)
    weakened = scenario.weakened
    pressure, to_pa = scenario.overpressure.parameter, scenario.overpressure.to_pa
    heard = None
    if scenario.flight:  # the scatter about each sample's nominal overpressure is integrated out
        nominal = read_columns(paths, ["overpressure_nominal_pa"])["overpressure_nominal_pa"]
        heard = nominal > 0
        to_pa = float(np.median(nominal[heard])) if heard.any() else 1.0
        data["pressure_scale"] = nominal / to_pa
        del nominal
    median_pa = float(pressure.ppf(np.array([0.5]))[0]) * to_pa
    fragility, integrated_weights = fragility_table(data, scenario.panes, weakened, Overpressure(pressure, to_pa), analysis,
                                                    replicates, per_sample=True)
    del data
    n = scenario.samples
    coverage = coverage_note(scenario.design, replicates)
    nominal = fragility[(fragility["curve"] == "nominal") & (fragility["pane_class"] == "all")]
    at_median = nominal.iloc[int(np.argmin(np.abs(nominal["overpressure_pa"] - median_pa)))]
    integrated = Estimate.from_dict({key: _plain(at_median[key]) for key in (
        "p", "ci_low", "ci_high", "n", "relative_half_width", "effective_n", "flagged", "method", "quadrature_error")})
    no_load = median_pa <= 0 and not pressure.sampled  # a constant overpressure of 0: P_b is 0, not a grid point's
    if no_load:
        integrated = integrated.replace(value=0.0, ci_low=0.0, ci_high=0.0, half_width=math.inf, effective_n=0.0,
                                        details={"flagged": False, "quadrature_error": 0.0},
                                        method="exact: the overpressure is a constant 0 (no load, no break)")
    integrated = integrated.replace(coverage=coverage).with_target(target, n=n, design=scenario.design)
    per_boom_heard = None
    if heard is not None:
        per_boom_heard = mean_estimate(integrated_weights, replicates=replicates, mask=heard, **options)
        per_boom_heard = per_boom_heard.replace(
            method=per_boom_heard.method + ", overpressure scatter integrated out by quadrature; samples with a boom "
                                           "only", details={"heard_share": float(heard.mean())}
        ).with_target(target, n=n, design=scenario.design)
    no_boom_heard = heard is not None and not heard.any()
    del heard
    data = read_columns(paths, ["p_break", "broken", "overpressure_pa", "pane_class", "nu", "peaked", "repeated"],
                        categories=categories)
    conditional = mean_estimate(data["p_break"], replicates=replicates, **options)
    conditional = conditional.replace(coverage=coverage).with_target(target, n=n, design=scenario.design)
    k = int(np.count_nonzero(data["broken"]))
    plain = binomial_estimate(k, n, confidence=analysis.confidence, interval=analysis.interval,
                              method=f"{analysis.interval} interval on the count of broken panes"
                              ).with_target(target, n=n, design=scenario.design)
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
        for x in analysis.fragility.at_psf:
            row = rows.iloc[int(np.argmin(np.abs(rows["overpressure_psf"] - x)))]
            point = Estimate.from_dict({key: _plain(row[key]) for key in ("p", "ci_low", "ci_high",
                                                                          "relative_half_width", "effective_n",
                                                                          "method")})
            out[f"{x:g}"] = point.with_target(target, n=n, design=scenario.design).to_dict()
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
        if conditional.details["flagged"] and not integrated.details["flagged"]:
            warnings.append(f"P_b from the sampled overpressure (p_break_sampled) rests on "
                            f"{conditional.effective_n:.0f} effective samples "
                            f"({conditional.effective_n / replicates:.0f} per replicate): its interval may "
                            f"undercover; read p_break, with the overpressure integrated out")
        if target is not None:
            missed = fragility[fragility["relative_half_width"] > target]
            if len(missed):
                warnings.append(f"{len(missed)} of {len(fragility)} fragility points miss the target relative "
                                f"error {target:g} (target_met false in tables/fragility.parquet)")
        if integrated.details["flagged"]:
            warnings.append(_effective_n_warning(integrated.effective_n, replicates,
                                                 analysis.min_effective_samples))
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
        integrated = integrated.replace(details={"per": "flight-pane pair (no boom heard: no break)"})
    if weak_share is not None:
        integrated = integrated.replace(details={
            "weakened_share_of_p_break": weak_share,
            "note": (f"{100 * weak_share:.0f}% of P_b comes from the weakened share ({100 * weakened.share:g}% of "
                     f"panes at strength factor {weakened.strength_factor:g}, an assumption)")})
    entries = {
        "p_break": integrated.to_dict(),
        **({"p_break_per_boom_heard": per_boom_heard.to_dict()} if per_boom_heard is not None else {}),
        "p_break_sampled": conditional.to_dict(),
        "p_break_plain": plain.to_dict(),
        "fragility_fixed": curve_points("fixed"),
        "fragility_nominal": curve_points("nominal"),
        "overpressure_median_pa": math.nan if no_boom_heard else median_pa,  # (of the booms heard; none: null)
        "glass": {"panes": panes, "load_duration": scenario.glass.load_duration,
                  "load_duration_note": ("positive phase tau' [uncertain; conservative: the static-fatigue-equivalent "
                                         "duration of the response is shorter]")
                  if scenario.glass.load_duration == "positive_phase" else "a constant duration (s)",
                  "weakened": dataclasses.asdict(weakened),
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
    share = scenario.weakened.share
    total = float(np.sum(p_break))
    if share <= 0 or not total > 0:
        return None
    weak = read_columns(paths, ["p_break_weakened"])["p_break_weakened"]
    return float(share * np.sum(weak) / total)


def _plain(value):
    """A table cell as a JSON value (numpy scalars to Python)."""
    return value.item() if hasattr(value, "item") else value


def write_breakage(scenario: Scenario, shard_paths, tables_dir, summary_path) -> dict:
    """Write the breakage and fragility tables and the breakage summary entries (merged into summary.json later).

    Parameters
    ----------
    scenario : Scenario
        The study's scenario, with a ``glass:`` section.
    shard_paths : iterable of str or path-like
        The study's solved shard files, in any order.
    tables_dir : str or path-like
        The folder of the tables, ``<name>.parquet`` for breakage, fragility and failure_shift, with
        the provenance in their metadata.
    summary_path : str or path-like
        The JSON file of the entries and ``provenance``.

    Returns
    -------
    dict
        The entries of :func:`breakage_aggregates` (without the provenance).

    Raises
    ------
    boomrisk.study.shards.ShardError
        When the files are not exactly this study's shards.
    """

    from boomrisk.io import write_json, write_table
    from boomrisk.study.shards import provenance

    tables, entries = breakage_aggregates(scenario, shard_paths)
    meta = provenance(scenario)
    for name, table in tables.items():
        write_table(table, f"{tables_dir}/{name}.parquet", meta)
    write_json({**entries, "provenance": meta}, summary_path)
    return entries
