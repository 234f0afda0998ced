"""The comparison of studies (``boomrisk compare``): their headline probabilities side by side, and each
campaign's expected broken panes beside the counts its field record states.

The field comparison puts the model's expected count and its intervals beside a stated count with the
record's source and caveat (claims are not broken panes); ``stated_over_model`` is their ratio, a
reading aid, not a calibration.
"""

from __future__ import annotations

import pandas as pd

from boomrisk.io import InputError, read_json

__all__ = ["COMPARED", "FIELD_COLUMNS", "read_summary", "read_campaign_summary", "comparison_table", "field_table"]

#: What the comparison reads from each summary: a top-level field (None), or an estimate's fields.
COMPARED = {"scenario": None, "mode": None, "design": None, "samples": None,
            **{key: ("k", "n", "p", "ci_low", "ci_high") for key in ("p_exceed", "p_dmf_gt_2.0", "p_dmf_gt_2.5")}}
#: Columns of the field comparison (also when it has no rows).
FIELD_COLUMNS = ["scenario", "campaign", "expected_broken_panes", "ci_low", "ci_high", "interval", "prediction_low",
                 "prediction_high", "stated", "stated_count", "stated_over_model", "source", "caveat"]


def read_summary(path) -> dict:
    """A study's ``summary.json``, checked to hold every field of :data:`COMPARED` (naming the file and field).

    Parameters
    ----------
    path : str or path-like
        The summary file.

    Returns
    -------
    dict
        The summary as read.

    Raises
    ------
    boomrisk.io.InputError
        When the file cannot be read as JSON (:func:`boomrisk.io.read_json`), is not a JSON object, or
        lacks a field of :data:`COMPARED`.
    """
    summary = read_json(path, "summary")
    if not isinstance(summary, dict):
        raise InputError(f"{path}: a study summary is a JSON object")
    for key, fields in COMPARED.items():
        if key not in summary:
            raise InputError(f"{path}: no field {key!r}; is it a boomrisk summary.json?")
        for field in fields or ():
            if not isinstance(summary[key], dict) or field not in summary[key]:
                raise InputError(f"{path}: no field {key}.{field}; is it a boomrisk summary.json?")
    return summary


def read_campaign_summary(path) -> tuple[str, dict]:
    """(scenario name, campaigns) of a ``campaign.json`` written by ``boomrisk campaign``.

    Parameters
    ----------
    path : str or path-like
        The campaign summary file.

    Returns
    -------
    scenario_name : str
        Its ``provenance.scenario_name``.
    campaigns : dict
        Its ``campaigns``: each campaign's entry by name
        (:func:`boomrisk.study.campaign.campaign_table`'s summary).

    Raises
    ------
    boomrisk.io.InputError
        When the file cannot be read as JSON or lacks provenance.scenario_name or campaigns.
    """
    entries = read_json(path, "campaign summary")
    try:
        return entries["provenance"]["scenario_name"], entries["campaigns"]
    except (KeyError, TypeError):
        raise InputError(f"{path}: not a campaign summary of boomrisk campaign (it needs the fields "
                         f"provenance.scenario_name and campaigns)") from None


def comparison_table(summaries) -> pd.DataFrame:
    """One row per study: the fields of :data:`COMPARED`, an estimate's as ``<key>_<field>`` columns.

    Parameters
    ----------
    summaries : iterable of dict
        The studies' summaries (:func:`read_summary`).

    Returns
    -------
    pandas.DataFrame
        Columns scenario, mode, design, samples, then ``<key>_k``, ``<key>_n``, ``<key>_p``,
        ``<key>_ci_low`` and ``<key>_ci_high`` for p_exceed, p_dmf_gt_2.0 and p_dmf_gt_2.5.
    """
    rows = []
    for s in summaries:
        row = {key: s[key] for key, fields in COMPARED.items() if fields is None}
        for key, fields in COMPARED.items():
            row.update({f"{key}_{k}": s[key][k] for k in fields or ()})
        rows.append(row)
    return pd.DataFrame(rows)


def field_table(summaries, campaigns: dict) -> pd.DataFrame:
    """One row per study, campaign and stated count: the model's expected broken panes beside the count.

    ``campaigns``: by scenario name, the campaigns of its ``campaign.json``
    (:func:`read_campaign_summary`). Columns :data:`FIELD_COLUMNS`.

    Parameters
    ----------
    summaries : iterable of dict
        The studies' summaries (:func:`read_summary`); their ``scenario`` names the campaigns.
    campaigns : dict
        By scenario name, a dict of its campaigns' entries by campaign name. A campaign's
        ``observed.counts`` (label: stated count) gives its rows; ``observed.source`` and
        ``observed.caveat`` are copied ("" when absent).

    Returns
    -------
    pandas.DataFrame
        Columns :data:`FIELD_COLUMNS`: scenario, campaign, expected_broken_panes, ci_low, ci_high,
        interval, prediction_low, prediction_high, stated (the count's label), stated_count,
        stated_over_model (stated_count / expected_broken_panes; None where the model expects 0),
        source and caveat. No rows (the same columns) when no campaign states a count.
    """
    rows = []
    for s in summaries:
        for name, c in campaigns.get(s["scenario"], {}).items():
            for label, count in c.get("observed", {}).get("counts", {}).items():
                rows.append({"scenario": s["scenario"], "campaign": name, "expected_broken_panes": c["expected_broken"],
                             "ci_low": c["ci_low"], "ci_high": c["ci_high"], "interval": c["interval"],
                             "prediction_low": c["prediction_low"], "prediction_high": c["prediction_high"],
                             "stated": label, "stated_count": count,
                             "stated_over_model": count / c["expected_broken"] if c["expected_broken"] > 0 else None,
                             "source": c["observed"].get("source", ""), "caveat": c["observed"].get("caveat", "")})
    return pd.DataFrame(rows, columns=FIELD_COLUMNS)
