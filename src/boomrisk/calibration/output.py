"""The calibration's files: ``summary.json``, the posterior draws as Parquet (with the provenance in their
metadata), and the model comparison as a table."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from boomrisk.calibration.model import PRIMARY_FORM, PRODUCTION, VALIDATION
from boomrisk.calibration.run import Calibration

__all__ = ["write_results", "comparison_table", "POSTERIOR_FILES", "read_posterior"]

#: The posterior draws a study may use: the production posterior (every record but the checks), which
#: ``glass.condition: calibrated`` reads, and the validation one (calibration records only).
POSTERIOR_FILES = {"production": "posterior.parquet", "validation": "posterior_validation.parquet"}


def comparison_table(summary) -> pd.DataFrame:
    """The model comparison as a table: a row per model form, and the prior-sensitivity row (every prior twice as
    wide); ln evidence with its error and the held-out log predictive density of the held-out records.

    Parameters
    ----------
    summary : dict
        The calibration's summary.

    Returns
    -------
    pandas.DataFrame
        ``form``, ``description``, ``ln_evidence``, ``ln_evidence_error``, ``heldout_lpd``, ``priors``.
    """
    rows = []
    for entry in summary["model_comparison"]:
        rows.append({"form": entry["form"], "description": entry["description"],
                     "ln_evidence": entry["log_evidence"], "ln_evidence_error": entry["log_evidence_error"],
                     "heldout_lpd": entry["heldout_lpd_total"], "priors": "as stated"})
    wide = summary["prior_sensitivity"]
    rows.append({"form": wide["form"], "description": wide["description"], "ln_evidence": wide["log_evidence"],
                 "ln_evidence_error": wide["log_evidence_error"],
                 "heldout_lpd": _total(wide.get("heldout_lpd")), "priors": f"x{wide['widen']:g} as wide"})
    return pd.DataFrame(rows)


def write_results(calibration: Calibration, out) -> dict:
    """Write the calibration's files under ``out`` and return their paths by name.

    Parameters
    ----------
    calibration : Calibration
        :func:`boomrisk.calibration.run.calibrate`'s result.
    out : str or Path
        The folder (``results/calibration``).

    Returns
    -------
    dict
        {"summary", "production", "validation", "comparison"}: the paths written.
    """
    from boomrisk.io import write_json, write_table

    out = Path(out)
    summary = calibration.summary
    metadata = {"boomrisk.provenance": summary["provenance"]}
    paths = {"summary": out / "summary.json", "comparison": out / "tables" / "model_comparison.csv"}
    for name, roles in (("production", PRODUCTION), ("validation", VALIDATION)):
        posterior = calibration.posteriors[PRIMARY_FORM, roles, 1.0]
        frame = pd.DataFrame(posterior.draws, columns=posterior.names)
        paths[name] = out / POSTERIOR_FILES[name]
        write_table(frame, paths[name], {**metadata, "boomrisk.posterior": {
            "name": name, "records": summary["posteriors"][name]["records"], "form": PRIMARY_FORM,
            "stored_every_steps": posterior.stored_every, "tau_max": float(posterior.tau.max())}})
    write_table(comparison_table(summary), paths["comparison"])
    write_json(summary, paths["summary"])
    return paths


def read_posterior(path) -> tuple[pd.DataFrame, dict]:
    """The draws of a posterior file and its metadata (the provenance, the records it was calibrated on).

    Parameters
    ----------
    path : str or Path
        ``posterior.parquet`` or ``posterior_validation.parquet``.

    Returns
    -------
    draws : pandas.DataFrame
        A column per parameter.
    metadata : dict
        ``boomrisk.provenance`` and ``boomrisk.posterior``.
    """
    from boomrisk.io import read_parquet_metadata

    return pd.read_parquet(path), read_parquet_metadata(path, "posterior file")


def _total(scores):
    """The sum of held-out scores (None where there are none: no nested-sampling run)."""
    return float(sum(scores.values())) if scores else None
