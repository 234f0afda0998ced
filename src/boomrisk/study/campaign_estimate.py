"""A campaign's table and summary entry on a nested design: each region's P(a pane breaks at least once) per
design pane, expected broken panes per class and mix, the percentile bootstrap over the design's panes and the
prediction interval of the realised count (the estimator and its intervals: :mod:`boomrisk.study.campaign`)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from boomrisk.study.campaign_design import NestedDesign, mean_by_class, nested_design
from boomrisk.study.campaign_integral import LOWER_BOUND, SMOOTH, campaign_probabilities, counts_of, rule_step
from boomrisk.study.campaign_prediction import prediction_interval
from boomrisk.study.estimate import Estimate, Interval
from boomrisk.study.scenario import Scenario
from boomrisk.study.streams import CAMPAIGN_BOOTSTRAP_KEY

__all__ = ["campaign_table", "BOOTSTRAP_METHOD"]


BOOTSTRAP_METHOD = "percentile bootstrap over the nested design's panes"

def _bootstrap_mix(scenario, classes, values):
    """:func:`boomrisk.study.campaign_design.mean_by_class`'s mix for each row of a bootstrap (``classes``, ``values``: resamples x panes): the class
    means of the row's values (0 for a class the row lacks), weighted by the class shares."""
    mix = np.zeros(classes.shape[0])
    for k, pane in enumerate(scenario.panes):
        member = classes == k
        n = member.sum(axis=1)
        total = np.where(member, values, 0.0).sum(axis=1)
        mix += pane.share * np.divide(total, n, out=np.zeros_like(total), where=n > 0)
    return mix


def _region_table(scenario, design, campaign, region, extra_totals=(), step=None):
    """Per design pane P_j, P_j at each total number of booms in ``extra_totals`` (phases in proportion), whether
    the estimate is smooth, and the rule's step and measured relative error.

    The region's own counts are integrated in a call of their own, since the integral's range in
    ln E is set by the smallest N of a call (one boom needs the widest). ``step``: the rule's step, or
    None to choose it (:func:`boomrisk.study.campaign_integral.rule_step`). The region's P_j are kept in ``design`` under the scenario's
    hash, so that a second table of the same study on the same design does not integrate them again.
    """
    counts = counts_of(region)[None, :]
    key = ("campaign", scenario.sha256(), campaign["name"], region["name"], step)
    if key not in design:
        error = 0.0
        if step is None:
            step, error = rule_step(scenario, design, campaign, region, counts)
        main, smooth = campaign_probabilities(scenario, design, campaign, region, counts, step=step)
        design[key] = (main, smooth, step, error)
    main, smooth, step, error = design[key]
    at = np.empty((main.shape[0], 0))
    if len(extra_totals):
        at, _ = campaign_probabilities(scenario, design, campaign, region,
                                       np.array([counts_of(region, n) for n in extra_totals]), step=step)
    return main[:, 0], at, smooth, (step, error)


def _campaign_summary(scenario, design, campaign, confidence, resample, prediction=True, step=None):
    """Rows of one campaign's table and its summary entry, on a given design."""
    rows, per_pane_by_region, boot_by_region, rule_errors, steps = [], [], [], [], []
    classes = design["pane_class"]
    expected_total, smooth_all = 0.0, True
    n_boot = resample.shape[0]
    boot_total = np.zeros(n_boot)
    for region in campaign["regions"]:
        per_pane, _, smooth, (region_step, rule_error) = _region_table(scenario, design, campaign, region, step=step)
        rule_errors.append(rule_error)
        steps.append(region_step)
        smooth_all &= smooth
        by_class, mix = mean_by_class(scenario, design, per_pane)
        boot = _bootstrap_mix(scenario, classes[resample], per_pane[resample])
        low, high = np.quantile(boot, [(1 - confidence) / 2, (1 + confidence) / 2])
        booms = sum(phase["booms"] for phase in region["phases"])
        for name, p in [("all", mix)] + [(c.name, by_class[c.name]) for c in scenario.panes]:
            share = 1.0 if name == "all" else next(c.share for c in scenario.panes if c.name == name)
            rows.append({"campaign": campaign["name"], "region": region["name"], "pane_class": name,
                         "booms": booms, "panes": region["panes"] * share, "p_break_campaign": p,
                         "expected_broken": region["panes"] * share * p,
                         "ci_low": region["panes"] * low if name == "all" else math.nan,
                         "ci_high": region["panes"] * high if name == "all" else math.nan,
                         "interval": BOOTSTRAP_METHOD if name == "all" else "",
                         "estimate": SMOOTH if smooth else LOWER_BOUND})
        expected_total += region["panes"] * mix
        boot_total += region["panes"] * boot
        per_pane_by_region.append(per_pane)
        boot_by_region.append(boot)
    low, high = np.quantile(boot_total, [(1 - confidence) / 2, (1 + confidence) / 2])
    rule_error = max(rule_errors)  # the rule's measured error, added to the interval as the quadratures' elsewhere
    panes = sum(region["panes"] for region in campaign["regions"])  # no more can break
    low, high = max(0.0, low - rule_error * expected_total), min(panes, high + rule_error * expected_total)
    pred = (prediction_interval(scenario, design, campaign, per_pane_by_region, boot_by_region, confidence, steps)
            if prediction else (None, None, "not computed", None))
    estimate = Estimate(
        value=expected_total, ci_low=float(low), ci_high=float(high), half_width=float((high - low) / 2),
        method=BOOTSTRAP_METHOD + ", widened by the rule's measured error (within 0 and the panes)",
        second=Interval("prediction", pred[0], pred[1], pred[2]),
        details={"quadrature_error": rule_error, "rule_step": min(steps), "common_variance_share": pred[3],
                 "estimate": SMOOTH if smooth_all else LOWER_BOUND, "panes_in_design": int(classes.size),
                 "observed": campaign.get("observed", {})})
    return rows, estimate.to_dict(value_key="expected_broken", method_key="interval")


def _resample(scenario, m):
    n_boot = scenario.analysis.campaign_design.bootstrap
    rng = np.random.default_rng(np.random.SeedSequence(scenario.seed, spawn_key=CAMPAIGN_BOOTSTRAP_KEY))
    return rng.integers(0, m, size=(n_boot, m))


def campaign_table(scenario: Scenario, design: NestedDesign | None = None, prediction=True,
                   step=None) -> tuple[pd.DataFrame, dict]:
    """Every campaign's regions: P(break at least once) per class and mix, and expected broken panes.

    ``prediction``: also the prediction interval of the realised count (the costly part with a common
    share of the overpressure spread); the one-at-a-time table and the pane growth leave it out.
    ``step``: the campaign rule's step in ln E for every region (default: chosen per region).

    Returns the table (one row per campaign, region and pane class or "all") and a summary dict
    per campaign: expected broken panes with its bootstrap confidence interval and the prediction
    interval of the realised count.

    Parameters
    ----------
    scenario : Scenario
        The scenario, with ``glass:`` and ``campaigns:`` (none: an empty table and summary).
    design : NestedDesign, optional
        The nested design the campaigns are estimated on (default :func:`nested_design` of the
        scenario). The regions' per-pane P are cached in it.
    prediction : bool, default True
        Also the prediction interval of the realised count.
    step : float, optional
        The trapezoid rule's step in ln E [-] for every region (default: chosen per region by
        :func:`boomrisk.study.campaign_integral.rule_step`).

    Returns
    -------
    table : pandas.DataFrame
        Columns campaign, region, pane_class (a class name or "all"), booms (the region's total
        N), panes (the region's panes times the class share), p_break_campaign (P(break at least
        once) [-], the class mean or the share-weighted mix), expected_broken, ci_low and ci_high
        (the region's percentile-bootstrap interval of expected broken panes; NaN but for "all"),
        interval (its method; "" but for "all") and estimate (smooth or lower bound).
    summary : dict
        By campaign name, the :meth:`boomrisk.study.estimate.Estimate.to_dict` entry of its
        expected broken panes over all regions: expected_broken, ci_low and ci_high (the bootstrap
        interval widened by the rule's measured error, within 0 and the panes), relative_half_width,
        quadrature_error, rule_step, common_variance_share, estimate, panes_in_design, observed,
        interval, and prediction_low, prediction_high and prediction (the prediction interval of
        the realised count and its method; None and "not computed" without ``prediction``).

    References
    ----------
    .. [1] B. Efron, "Bootstrap methods: another look at the jackknife", Ann. Stat. 7(1), 1-26, 1979
       (the percentile bootstrap over the design's panes).
    .. [2] docs/user-guide/breakage.md, "Campaigns" (the campaign integral and both intervals).
    """
    design = nested_design(scenario) if design is None else design
    confidence = scenario.analysis.confidence
    resample = _resample(scenario, design["pane_class"].size)
    rows, summary = [], {}
    for campaign in scenario.config.get("campaigns", []):
        part, summary[campaign["name"]] = _campaign_summary(scenario, design, campaign, confidence, resample,
                                                            prediction, step)
        rows += part
    return pd.DataFrame(rows), summary
