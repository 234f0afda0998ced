"""Campaigns of booms on fixed panes: P(a pane breaks at least once) and expected broken panes.

A pane's strength is not redrawn between booms (docs/sources.md, Breakage probability), and neither are
its frequency, damping, frequency factor, weakened state or facade factor, so a campaign is estimated on a
**nested design**: M panes (pane-level inputs from one design), each under B booms (boom-level
inputs from another), both of the scenario's design type with their own seed tags.

Each pane's strength is a flaw state E ~ Exp(1): it breaks at the first boom whose risk B exceeds
E (F_R = 1 - e^-B, the GFPM or a user model: :func:`boomrisk.physics.breakage.log_risk`). The
overpressure is integrated **inside** each boom's load distribution, so that the per-boom CDF of
the risk is smooth and not cut off at the pane's largest sampled load: with p_b(r) the overpressure
at which boom b's risk reaches r, G_k(r) = mean_b F_p,k(p_b(r)) for phase k, and

    P_j = E_E[1 - prod_k G_k(E)^N_k]

by quadrature in ln E (:mod:`boomrisk.study._campaign_kernel`). What stays sampled (DMF,
duration, signature over the B booms) is still raised to the power N, which biases P_j low for
small B (x^N is convex); ``benchmarks/records/campaign_convergence.md`` measures the bias in B at
every shipped campaign's N. With a fixed overpressure nothing smooths G: the same formula over the
booms' empirical risks is then a **lower bound** and says so. The weakened share f enters as the
mixture (1 - f) P_j(sound) + f P_j(weak) of the pane's two states.

Expected broken panes sum panes x P over regions (per class, weighted by the class shares). Its confidence
interval is a percentile bootstrap over the design's panes (each pane with its B booms resampled whole). The
prediction interval of the realised count: given the booms, each pane breaks or not independently, so the count
of a region is binomial (never above its pane count). The booms are shared: a share ``common_variance_share`` of
the variance of ln p (flight-to-flight variation, weather) is one draw per boom for every pane under it
[uncertain: default 0.5], the rest local (turbulence, site), and so is the positive-phase duration. The expected
count is the same for every share (each pane's marginal); the common part enters the prediction interval only,
through draws of the booms' common factors (:func:`boomrisk.study.campaign_prediction.common_probabilities`,
tested against a brute force in which all panes share each boom's draw). Static fatigue across booms is not
modelled: a pane breaks at the largest risk it sees (cumulative fatigue would add about x1.0-1.6 to the count).

References
----------
.. [1] W. L. Beason and J. R. Morgan, "Glass failure prediction model", J. Struct. Eng. 110(2),
   197-212, 1984 (the risk B and its flaw-state reading).
.. [2] docs/sources.md, Glass strength and Breakage probability; docs/user-guide/breakage.md, Campaigns.
"""

from __future__ import annotations

import copy
import dataclasses
import math

import numpy as np
import pandas as pd

from boomrisk.constants import PSF_PA
from boomrisk.study.campaign_design import (
    MAX_PANES,
    NestedDesign,
    first_panes,
    mean_by_class,
    nested_design,
    pane_durations,
)
from boomrisk.study.campaign_estimate import _bootstrap_mix, _region_table, _resample, campaign_table
from boomrisk.study.campaign_integral import SMOOTH, campaign_probabilities, pane_campaign_probability
from boomrisk.study.estimate import Estimate
from boomrisk.study.fragility import fragility_table
from boomrisk.study.scenario import Scenario, validate_config
from boomrisk.study.sections import CampaignDefaults, Fragility

__all__ = ["NestedDesign", "nested_design", "pane_campaign_probability", "campaign_probabilities", "campaign_table",
           "grown_design", "campaign_curve", "one_at_a_time", "per_boom_probability", "write_campaigns", "MAX_PANES"]


#: Panes of the design the one-at-a-time table is computed on (the baseline on the same panes: paired ratios).
ONE_AT_A_TIME_PANES = 256


def grown_design(scenario: Scenario) -> NestedDesign:
    """The nested design, its panes doubled until every campaign's expected count reaches
    ``analysis.target_relative_error`` (relative half-width of its confidence interval), up to MAX_PANES.

    A campaign whose expected count is 0 counts as reached. Without ``analysis.target_relative_error``
    the design is :func:`nested_design`'s as it is.

    Parameters
    ----------
    scenario : Scenario
        The scenario, with ``glass:`` and ``campaigns:``.

    Returns
    -------
    NestedDesign
        The design, of ``analysis.campaign_design.panes`` panes or a doubling of it up to
        :data:`MAX_PANES`, each pane under ``analysis.campaign_design.booms`` booms.
    """
    design = nested_design(scenario)
    target = scenario.analysis.target_relative_error
    if target is None:
        return design
    while design["pane_class"].size < MAX_PANES:
        _, summary = campaign_table(scenario, design, prediction=False)
        if all(s["relative_half_width"] <= target or s["expected_broken"] == 0 for s in summary.values()):
            break
        design = nested_design(scenario, panes=min(2 * design["pane_class"].size, MAX_PANES))
    return design


def campaign_curve(scenario: Scenario, design: NestedDesign, points=16) -> pd.DataFrame:
    """Expected broken panes against the number of booms N, each phase scaled in proportion (N = 1 to its total).

    Parameters
    ----------
    scenario : Scenario
        The scenario, with ``glass:`` and ``campaigns:``.
    design : NestedDesign
        The nested design the campaigns are estimated on.
    points : int, default 16
        Values of N, geometrically spaced from 1 to the campaign's total booms and rounded (the
        duplicates dropped, so there may be fewer). Each region takes its share of N in proportion
        to its own total, each phase in proportion within the region
        (:func:`boomrisk.study.campaign_integral.counts_of`).

    Returns
    -------
    pandas.DataFrame
        Columns campaign, booms (N) and expected_broken (summed over the regions' panes), one row
        per campaign and N.
    """
    rows = []
    for campaign in scenario.config.get("campaigns", []):
        total = sum(phase["booms"] for region in campaign["regions"] for phase in region["phases"])
        totals = np.unique(np.round(np.geomspace(1, max(total, 1), points)).astype(int))
        expected = np.zeros(totals.size)
        for region in campaign["regions"]:
            region_total = sum(phase["booms"] for phase in region["phases"])
            _, at, _, _ = _region_table(scenario, design, campaign, region,
                                        [n * region_total / max(total, 1) for n in totals])
            for i in range(totals.size):
                expected[i] += region["panes"] * mean_by_class(scenario, design, at[:, i])[1]
        rows += [{"campaign": campaign["name"], "booms": int(n), "expected_broken": float(e)}
                 for n, e in zip(totals, expected)]
    return pd.DataFrame(rows)


def _variant(config, change):
    config = copy.deepcopy(config)
    change(config)
    return config


#: The columns of the one-at-a-time table (:func:`one_at_a_time`).
ONE_AT_A_TIME_COLUMNS = ["campaign", "assumption", "value", "expected_broken", "baseline", "ratio", "p_break",
                         "p_break_baseline", "p_break_ratio"]
P_BREAK_METHOD = "percentile bootstrap over the one-at-a-time table's panes (each with its booms)"


def per_boom_probability(scenario: Scenario, design: NestedDesign, strength_tables=None) -> np.ndarray:
    """P_b per boom on the nested design: for each pane, the mean over its booms of P(a boom breaks it), the
    overpressure integrated out at the study's median, as the breakage summary's P_b.

    The design's pane-boom pairs are samples of the study's inputs (a pane's and a boom's inputs drawn
    independently), so that each pair's probability is the breakage summary's per-sample one
    (:func:`boomrisk.study.fragility.fragility_table` at the study's median overpressure: the weakened
    share as a mixture, the load duration the study's; no facade factor, which belongs to a campaign's
    region) and their class-share-weighted mean (:func:`boomrisk.study.campaign_design.mean_by_class`) is
    P_b. The load durations are read from the design's cache (the campaign's own).

    Parameters
    ----------
    scenario : Scenario
        The scenario, with ``glass:``.
    design : NestedDesign
        The nested design (:func:`nested_design`).
    strength_tables : dict, optional
        Keeps the user models' strength tables across calls (the variants of :func:`one_at_a_time`;
        :func:`boomrisk.study.fragility.fragility_table`).

    Returns
    -------
    ndarray of float, shape (M,)
        Per pane, the mean over its B booms of P(break) per boom [-].
    """
    m, b = design["dmf"].shape
    classes = design["pane_class"]
    duration = np.empty((m, b))
    for k, pane in enumerate(scenario.panes):
        rows = classes == k
        if rows.any():
            duration[rows] = pane_durations(scenario, design, pane)[rows]
    data = {"dmf": design["dmf"].ravel(), "load_duration_s": duration.ravel(), "pane_class": np.repeat(classes, b)}
    overpressure = scenario.overpressure
    median_psf = float(overpressure.parameter.ppf(np.array([0.5]))[0]) * overpressure.to_pa / PSF_PA
    # the curves' grid cut to the one point the per-pair probabilities are read at (the median)
    analysis = dataclasses.replace(scenario.analysis, fragility=Fragility(median_psf, median_psf, 1, ()))
    _, pairs = fragility_table(data, scenario.panes, scenario.weakened, overpressure, analysis, per_sample=True,
                               dtype=np.float64, strength_tables=strength_tables)
    return pairs.reshape(m, b).mean(axis=1)


def one_at_a_time(scenario: Scenario, design: NestedDesign | None = None) -> pd.DataFrame:
    """Expected broken panes of each campaign, and P_b per boom, as each uncertain assumption moves over a stated range.

    The assumptions and ranges: panes per region x0.5 and x2; the overpressure spread (sigma of a
    log-normal ``s``) -0.1 and +0.1; the weakened share x0.5 and x2 and its strength factor x0.75
    and x1.25 (capped at 1); the strength shape: the GFPM's m 5 and 9 with k refitted so that each
    class's load resistance is kept (a Weibull class's shape 5 and 9); the facade factor fixed at
    0.5 (walls facing away) and 2 (facing the boom); the dynamic-stress factor off (or on); the load
    duration: the static-fatigue-equivalent duration of the response instead of the positive phase
    (or the reverse). One nested design serves every variant, since none changes a pane's or a
    boom's inputs. The table is computed on the design's first ONE_AT_A_TIME_PANES panes, the baseline
    on the same panes, so that each ratio is paired (its ``baseline`` column is that of those panes).
    P_b per boom (:func:`per_boom_probability`) is computed on the same panes and booms under each
    setting; the panes per region and the facade factor do not enter it (its ratio is exactly 1 there).

    Only the assumptions that apply are moved: the overpressure spread with a log-normal
    overpressure, the weakened share and strength factor with ``glass.weakened``, the dynamic-stress
    factor with a GFPM class, and the equivalent load duration only with damping of at least 1e-3.
    Every variant takes the baseline's rule step.

    Parameters
    ----------
    scenario : Scenario
        The scenario, with ``glass:`` and ``campaigns:``.
    design : NestedDesign, optional
        The nested design (default :func:`nested_design` of the scenario), cut to its first
        ONE_AT_A_TIME_PANES panes.

    Returns
    -------
    pandas.DataFrame
        One row per assumption, value and campaign (those that set ``one_at_a_time``; every campaign
        when none does): columns (:data:`ONE_AT_A_TIME_COLUMNS`)
        campaign, assumption, value (the setting, as text), expected_broken (the campaign's
        expected broken panes under it), baseline (the same at the scenario's own assumptions),
        ratio (expected_broken / baseline; NaN where the baseline is 0), p_break (P_b per boom under
        the setting, the same in every campaign's row), p_break_baseline (at the scenario's own
        assumptions) and p_break_ratio (p_break / p_break_baseline; NaN where the baseline is 0).
    """
    return _one_at_a_time(scenario, design)[0]


def _one_at_a_time(scenario, design=None):
    """:func:`one_at_a_time`'s table, and the summary entry of its baseline P_b with a bootstrap interval over
    the table's panes."""
    base_config = {k: v for k, v in scenario.config.items()}
    flagged = [c for c in base_config.get("campaigns", []) if c.get("one_at_a_time", CampaignDefaults.one_at_a_time)]
    if flagged and len(flagged) < len(base_config["campaigns"]):  # the campaigns that ask for the table only
        base_config["campaigns"] = flagged
        scenario = validate_config(copy.deepcopy(base_config), scenario.source)
    design = nested_design(scenario) if design is None else design  # one design serves every variant
    design = first_panes(design, ONE_AT_A_TIME_PANES)
    baseline, summary = campaign_table(scenario, design, prediction=False)
    step = min(s["rule_step"] for s in summary.values())  # the baseline's step serves every variant
    base = baseline[baseline["pane_class"] == "all"].groupby("campaign")["expected_broken"].sum()
    kept = {}  # the user models' strength tables, built once for the variants that keep them
    per_pane = per_boom_probability(scenario, design, kept)
    base_p = mean_by_class(scenario, design, per_pane)[1]

    def ratio(value, of):
        return float(value / of) if of > 0 else math.nan

    def row(name, assumption, value, moved, moved_p):
        return {"campaign": name, "assumption": assumption, "value": value, "expected_broken": float(moved),
                "baseline": float(base[name]), "ratio": ratio(moved, base[name]), "p_break": float(moved_p),
                "p_break_baseline": float(base_p), "p_break_ratio": ratio(moved_p, base_p)}

    # The panes per region scale every region's count and leave each pane's P alone: the count moves in
    # proportion (x0.5 and x2 are exact in doubles), with no campaign to integrate again; P_b is the baseline's.
    rows = [row(name, "panes per region", f"x{factor:g}", base[name] * factor, base_p)
            for factor in (0.5, 2.0) for name in base.index]
    variants = []
    pressure = scenario.overpressure.parameter
    if pressure.spec.get("dist") == "lognorm":
        key = pressure.field.split(".")[1]
        for delta in (-0.1, 0.1):
            def change(c, delta=delta):
                # the study's overpressure and every phase's own log-normal one
                specs = [c["boom"][key]] + [phase[k] for campaign in c.get("campaigns", [])
                                            for region in campaign["regions"] for phase in region["phases"]
                                            for k in ("overpressure_pa", "overpressure_psf")
                                            if isinstance(phase.get(k), dict) and phase[k].get("dist") == "lognorm"]
                for spec in specs:
                    spec["s"] = max(0.01, spec["s"] + delta)
            variants.append(("overpressure spread (sigma_ln)", f"{delta:+.1f}", change))
    if scenario.glass.weakened is not None:
        for factor in (0.5, 2.0):
            def change(c, factor=factor):
                c["glass"]["weakened"]["share"] = min(1.0, c["glass"]["weakened"]["share"] * factor)
            variants.append(("weakened share", f"x{factor:g}", change))
        for factor in (0.75, 1.25):
            def change(c, factor=factor):
                p = c["glass"]["weakened"]
                p["strength_factor"] = min(1.0, p["strength_factor"] * factor)
            variants.append(("weakened strength factor", f"x{factor:g}", change))
    for shape in (5, 9):
        def change(c, shape=shape):
            for pane in c["glass"]["panes"]:
                strength = pane.setdefault("strength", {"model": "gfpm"})
                if strength["model"] == "gfpm":
                    strength["exponent"] = shape
                elif strength["model"] in ("weibull", "plate"):
                    strength["shape"] = float(shape)  # a log-normal class keeps its sigma
        variants.append(("strength shape (GFPM m, k refitted at LR)", f"{shape:g}", change))
    for value in (0.5, 2.0):
        def change(c, value=value):
            for campaign in c.get("campaigns", []):
                for region in campaign["regions"]:
                    region["facade_factor"] = {"value": value}
        variants.append(("facade factor", f"{value:g}", change))
    if any(p.model == "gfpm" for p in scenario.panes):
        on = scenario.glass.dynamic_stress
        variants.append(("dynamic-stress factor", "off" if on else "on",
                         lambda c: c["glass"].__setitem__("dynamic_stress", not on)))
    alternative = "equivalent" if scenario.glass.load_duration != "equivalent" else "positive_phase"
    if alternative != "equivalent" or scenario.parameters["window.damping"].attainable()[0] >= 1e-3:
        variants.append(("load duration", alternative,
                         lambda c: c["glass"].__setitem__("load_duration", alternative)))
    for assumption, value, change in variants:
        variant = validate_config(_variant(base_config, change), scenario.source)
        table, _ = campaign_table(variant, design, prediction=False, step=step)
        moved = table[table["pane_class"] == "all"].groupby("campaign")["expected_broken"].sum()
        # the facade factor is a campaign region's: P_b per boom is the baseline's
        moved_p = base_p if assumption == "facade factor" else mean_by_class(
            variant, design, per_boom_probability(variant, design, kept))[1]
        rows += [row(name, assumption, value, moved[name], moved_p) for name in base.index]
    resample = _resample(scenario, per_pane.size)
    low, high = np.quantile(_bootstrap_mix(scenario, design["pane_class"][resample], per_pane[resample]),
                            [(1 - scenario.analysis.confidence) / 2, (1 + scenario.analysis.confidence) / 2])
    entry = Estimate(value=float(base_p), ci_low=float(low), ci_high=float(high), half_width=float((high - low) / 2),
                     method=P_BREAK_METHOD, details={"panes": int(per_pane.size), "booms_per_pane":
                                                     int(design["dmf"].shape[1])})
    return pd.DataFrame(rows, columns=ONE_AT_A_TIME_COLUMNS), entry.to_dict()


def write_campaigns(scenario: Scenario, tables_dir, summary_path) -> tuple[dict, dict]:
    """Write the campaign tables (campaign, campaign_curve, one_at_a_time) and their summary; return the
    summary entries and the tables (the figure is drawn from them by :func:`boomrisk.report.plots.plot_campaign`).

    The tables are computed on :func:`grown_design`; the one-at-a-time table only when a campaign
    sets ``one_at_a_time`` (else it is written empty, with its columns), and then also its baseline P_b
    per boom with a bootstrap interval over the table's panes.

    Parameters
    ----------
    scenario : Scenario
        The scenario, with ``glass:`` and ``campaigns:``.
    tables_dir : str or path-like
        The folder of the tables, ``<name>.parquet`` each, with the provenance in their metadata.
    summary_path : str or path-like
        The JSON file the entries are written to (``campaign.json``).

    Returns
    -------
    entries : dict
        As written: ``campaigns`` (the summary of :func:`campaign_table`), ``campaign_design``
        (panes, panes_requested, panes_cap, booms_per_pane, bootstrap, strength), with the
        one-at-a-time table ``one_at_a_time`` (``p_break``: its baseline P_b per boom, an
        :meth:`boomrisk.study.estimate.Estimate.to_dict` entry with ``panes`` and ``booms_per_pane``) and
        ``provenance``.
    tables : dict
        pandas.DataFrame by name: ``campaign`` (:func:`campaign_table`), ``campaign_curve``
        (:func:`campaign_curve`) and ``one_at_a_time`` (:func:`one_at_a_time`).
    """

    from boomrisk.io import write_json, write_table
    from boomrisk.study.shards import provenance

    design = grown_design(scenario)
    table, summary = campaign_table(scenario, design)
    oat = [c for c in scenario.config.get("campaigns", []) if c.get("one_at_a_time", CampaignDefaults.one_at_a_time)]
    oat_table, oat_p_break = _one_at_a_time(scenario, design) if oat else (
        pd.DataFrame(columns=ONE_AT_A_TIME_COLUMNS), None)
    tables = {"campaign": table, "campaign_curve": campaign_curve(scenario, design), "one_at_a_time": oat_table}
    meta = provenance(scenario)
    for name, frame in tables.items():
        write_table(frame, f"{tables_dir}/{name}.parquet", meta)
    sizes = scenario.analysis.campaign_design
    entries = {"campaigns": summary,
               "campaign_design": {"panes": int(design["pane_class"].size), "panes_requested": sizes.panes,
                                   "panes_cap": MAX_PANES, "booms_per_pane": sizes.booms,
                                   "bootstrap": sizes.bootstrap,
                                   "strength": "flaw state per pane integrated by quadrature in ln E; " + SMOOTH},
               **({"one_at_a_time": {"p_break": oat_p_break}} if oat_p_break is not None else {}),
               "provenance": meta}
    write_json(entries, summary_path)
    return entries, tables
