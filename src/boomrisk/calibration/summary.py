"""The calibration's ``summary.json``: the posteriors' parameters with their diagnostics, every record's
observed counts against their posterior predictive intervals, the model comparison, the prior-sensitivity
row, the posterior correlations, the checks, the SBC, and the provenance."""

from __future__ import annotations

import hashlib

import numpy as np

from boomrisk.calibration.inference import ConvergenceError, Evidence
from boomrisk.calibration.model import FORMS, PRIMARY_FORM, PRODUCTION, VALIDATION, WIDEN, build_model
from boomrisk.calibration.predict import (
    LPD_METHOD,
    PREDICTIVE_METHOD,
    band,
    in_service_check,
    log_predictive_density,
    predictive,
)

__all__ = ["build_summary", "MIN_KISH"]

#: The nested samplers' smallest Kish effective size of the weights (issue 17's limit).
MIN_KISH = 1000.0


def _parameters(model, posterior):
    out = {}
    for k, (name, prior) in enumerate(zip(model.names, model.priors)):
        out[name] = {**band(posterior.draws[:, k]), "rhat": float(posterior.rhat[k]), "ess": float(posterior.ess[k]),
                     "tau_steps": float(posterior.tau[k]), "prior": prior.text()}
    return out


def _diagnostics(posterior, seconds=None):
    return {"ensembles": int(posterior.acceptance.shape[0]), "walkers": int(posterior.acceptance.shape[1]),
            "steps": int(posterior.steps), "discarded": int(posterior.discard), "tau_max": float(posterior.tau.max()),
            "rhat_max": float(posterior.rhat.max()), "ess_min": float(posterior.ess.min()),
            "acceptance": [float(a) for a in posterior.acceptance.mean(axis=1)], "converged": posterior.converged,
            "failures": list(posterior.failures),
            "method": ("emcee ensembles (DE, snooker and stretch moves) from tempered prior draws; split R-hat "
                       "rank-normalised across the ensembles; tau by emcee's integrated_time; ESS = walkers x kept "
                       "steps / tau summed over ensembles")}


def _correlations(model, posterior):
    x = posterior.draws.copy()
    for k, prior in enumerate(model.priors):
        if prior.law in ("loguniform", "lognorm", "halfnorm"):
            with np.errstate(divide="ignore"):
                x[:, k] = np.log(x[:, k])
    x = x[np.all(np.isfinite(x), axis=1)]
    return {"names": list(model.names), "matrix": np.round(np.corrcoef(x.T), 4).tolist(),
            "scale": "Pearson correlations of ln x for the positive laws, of x for the others"}


def _combined(runs) -> Evidence | None:
    if not runs:
        return None
    return Evidence(tuple(r.log_z[0] for r in runs), tuple(r.log_z_error[0] for r in runs),
                    tuple(r.kish[0] for r in runs), sum(r.calls for r in runs), runs[0].dlogz,
                    tuple(r.samples[0] for r in runs), tuple(r.log_weights[0] for r in runs))


def _evidence_entry(evidence: Evidence | None, form, widen, min_kish=MIN_KISH, sigmas=2.0):
    if evidence is None:
        return {"log_evidence": None, "log_evidence_error": None, "note": "no nested sampling run (evidence_runs: 0)"}
    if min(evidence.kish) < min_kish:
        raise ConvergenceError(f"nested sampling of the {form} form{' (widened priors)' if widen != 1 else ''}: "
                               f"the Kish effective size {min(evidence.kish):.0f} < {min_kish:.0f}")
    if len(evidence.log_z) > 1 and not evidence.runs_agree(sigmas):
        raise ConvergenceError(f"nested sampling of the {form} form: the runs' ln Z {evidence.log_z[0]:.3f} and "
                               f"{evidence.log_z[1]:.3f} differ by more than {sigmas:g} times their combined error")
    return {"log_evidence": evidence.value, "log_evidence_error": evidence.error,
            "runs": [float(v) for v in evidence.log_z], "run_errors": [float(v) for v in evidence.log_z_error],
            "kish": [float(v) for v in evidence.kish], "likelihood_calls": int(evidence.calls),
            "dlogz": evidence.dlogz}


def build_summary(records, tables, posteriors, evidences, sbc, settings, rng) -> dict:
    """The summary (module docstring) from :func:`boomrisk.calibration.run.calibrate`'s results.

    Parameters
    ----------
    records : FieldRecords
        The records file.
    tables : dict
        :func:`boomrisk.calibration.forward.record_tables`.
    posteriors : dict
        {(form, roles, widen): Posterior}.
    evidences : dict
        {(form, widen): [Evidence of each run]}.
    sbc : dict or None
        :func:`boomrisk.calibration.sbc.sbc_summary`, with its wall time.
    settings : Settings
        The sizes.
    rng : numpy.random.Generator
        Draws the predictive simulations.

    Returns
    -------
    dict

    Raises
    ------
    ConvergenceError
        When a form's nested sampling misses its Kish size or its runs disagree.
    """
    from boomrisk import __version__

    validation_model = build_model(records, PRIMARY_FORM, VALIDATION, tables)
    production_model = build_model(records, PRIMARY_FORM, PRODUCTION, tables)
    validation = posteriors[PRIMARY_FORM, VALIDATION, 1.0]
    production = posteriors[PRIMARY_FORM, PRODUCTION, 1.0]
    held_out = records.by_role("validation")

    def draws_of(posterior, n):
        return posterior.draws[rng.choice(posterior.draws.shape[0], size=min(n, posterior.draws.shape[0]),
                                          replace=False)]

    summary = {
        "name": records.name,
        "parameters": _parameters(production_model, production),
        "validation_parameters": _parameters(validation_model, validation),
        "posteriors": {"production": {"records": [r.name for r in production_model.records],
                                      **_diagnostics(production)},
                       "validation": {"records": [r.name for r in validation_model.records],
                                      **_diagnostics(validation)}},
        "records": {},
        "model_comparison": [],
        "correlations": {"validation": _correlations(validation_model, validation),
                         "production": _correlations(production_model, production)},
        "checks": {},
    }
    v_draws = draws_of(validation, settings.predictive_draws)
    p_draws = draws_of(production, settings.predictive_draws)
    for record in records.records:
        if record.role == "check":
            summary["checks"][record.name] = {
                "role": "check", "validation": in_service_check(validation_model, v_draws, record),
                "production": in_service_check(production_model, p_draws, record)}
            continue
        summary["records"][record.name] = {
            "role": record.role, "description": record.description, "observed": record.observed,
            "predictive": predictive(validation_model, v_draws, record, rng),
            "predictive_posterior": ("validation (calibration records only): held out" if record.role == "validation"
                                     else "validation (calibration records only): fitted"),
            "production_predictive": predictive(production_model, p_draws, record, rng),
            "method": PREDICTIVE_METHOD}
    nested = {key: _combined(runs) for key, runs in evidences.items()}
    for form, description in FORMS.items():
        model = build_model(records, form, VALIDATION, tables)
        evidence = nested.get((form, 1.0))
        entry = {"form": form, "description": description,
                 **_evidence_entry(evidence, form, 1.0, settings.min_kish, settings.evidence_sigmas),
                 "evidence_method": "dynesty static nested sampling (multi-ellipsoid bound, random walks), "
                                    "the runs' inverse-variance weighted ln Z",
                 "heldout_method": LPD_METHOD + "; the draws: the nested sampler's weighted draws, resampled"}
        if evidence is not None:
            draws = evidence.draws(settings.predictive_draws, rng)
            entry["heldout_lpd"] = {r.name: log_predictive_density(model, draws, r, rng) for r in held_out}
            entry["heldout_lpd_total"] = float(sum(entry["heldout_lpd"].values()))
        else:
            entry["heldout_lpd"], entry["heldout_lpd_total"] = {}, None
        if form == PRIMARY_FORM:
            entry["heldout_lpd_emcee"] = {r.name: log_predictive_density(model, v_draws, r, rng) for r in held_out}
        summary["model_comparison"].append(entry)
    wide_model = build_model(records, PRIMARY_FORM, VALIDATION, tables, WIDEN)
    wide = nested.get((PRIMARY_FORM, WIDEN))
    summary["prior_sensitivity"] = {
        "form": PRIMARY_FORM, "widen": WIDEN,
        "description": f"every prior {WIDEN:g} times as wide (Prior.widened): the nested sampler's posterior",
        **_evidence_entry(wide, PRIMARY_FORM, WIDEN, settings.min_kish, settings.evidence_sigmas)}
    if wide is not None:
        wide_draws = wide.draws(settings.predictive_draws, rng)
        summary["prior_sensitivity"].update(
            heldout_lpd={r.name: log_predictive_density(wide_model, wide_draws, r, rng) for r in held_out},
            records={r.name: predictive(wide_model, wide_draws, r, rng) for r in held_out},
            parameters={name: band(wide_draws[:, k]) for k, name in enumerate(wide_model.names)})
    if sbc is not None:
        summary["sbc"] = sbc
    summary["provenance"] = {
        "records_file": str(records.path), "records_sha256": records.sha256, "seed": records.seed,
        "boomrisk_version": __version__,
        "physics": {str(r.physics): hashlib.sha256(r.physics.read_bytes()).hexdigest()
                    for r in records.records if r.physics is not None},
        "settings": {k: getattr(settings, k) for k in settings.__dataclass_fields__}}
    return summary
