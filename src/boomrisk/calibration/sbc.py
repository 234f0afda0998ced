"""Simulation-based calibration of the calibration (Talts et al. 2018): parameters drawn from the prior,
counts of the calibration records simulated from the same forward model (breakage, exposure, observation),
each data set calibrated by the same sampler, and the rank of every true value among posterior draws thinned
to one per autocorrelation time. If the sampler and the likelihood are right, the ranks are uniform and the
90% intervals cover the truth 90% of the time.

References
----------
.. [1] S. Talts, M. Betancourt, D. Simpson, A. Vehtari, A. Gelman, "Validating Bayesian inference algorithms
   with simulation-based calibration", arXiv:1804.06788 (2018).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy import stats

from boomrisk.calibration.inference import Limits, sample_posterior
from boomrisk.calibration.model import Model

__all__ = ["simulate_records", "sbc_dataset", "sbc_summary", "SBC_RANK_BINS", "SBC_LEVEL"]

#: Bins of the ranks' chi-square uniformity test, and its level.
SBC_RANK_BINS, SBC_LEVEL = 10, 0.01


def simulate_records(model: Model, truth, rng) -> tuple:
    """The model's records with their counts replaced by one simulation at the parameters ``truth`` (D,).

    Parameters
    ----------
    model : Model
        The model (its records are simulated).
    truth : array_like of float, shape (D,)
        The parameters.
    rng : numpy.random.Generator
        The simulation's generator.

    Returns
    -------
    tuple of Record
    """
    values = model.values(np.asarray(truth, dtype=float)[None, :])
    out = []
    for record in model.records:
        simulated = model.simulate(record, values, rng)
        if record.region_counts:
            counts = {region: {label: int(simulated[f"{region}: {label}"][0]) for label in labels}
                      for region, labels in record.region_counts.items()}
            out.append(dataclasses.replace(record, region_counts=counts))
        else:
            out.append(dataclasses.replace(record, counts={k: int(simulated[k][0]) for k in record.counts}))
    return tuple(out)


def sbc_dataset(model: Model, seed, draws=100, limits=None, candidates=4096) -> dict:
    """One data set of the SBC: a prior draw, its simulated records, their posterior and the ranks.

    Parameters
    ----------
    model : Model
        The model form over the calibration records.
    seed : int or sequence of int
        The data set's seed (truth, counts, sampler).
    draws : int
        Posterior draws the ranks are among, one autocorrelation time apart.
    limits : Limits, optional
        The sampler's sizes (one ensemble, shorter chains than a calibration's: ranks need about ``draws``
        independent draws, not 1,000).
    candidates : int
        Prior draws of the tempered start (:func:`boomrisk.calibration.inference.tempered_start`).

    Returns
    -------
    dict
        ``rank`` (D,) among ``len_draws`` draws, ``covered`` (D,) whether the truth lies in the draws' 5%-95%
        interval, ``len_draws``, ``converged_rhat`` (the largest split R-hat).
    """
    rng = np.random.default_rng(seed)
    truth = np.array([p.rvs(rng, 1)[0] for p in model.priors])
    sim = dataclasses.replace(model, records=simulate_records(model, truth, rng))
    limits = limits or Limits(ensembles=1, block=200, burn_in=300, max_steps=600, chain_taus=0.0, ess=draws)

    posterior = sample_posterior(sim.log_posterior_real, lambda r, w: sim.starting_points(r, w, candidates),
                                 sim.names, lambda z: sim.from_real(z)[0], int(rng.integers(2 ** 31)), limits)
    index = posterior.thinned(draws, rng)
    kept = posterior.draws[index]
    rank = np.sum(kept < truth[None, :], axis=0)
    low, high = np.quantile(kept, [0.05, 0.95], axis=0)
    return {"rank": rank, "covered": (truth >= low) & (truth <= high), "len_draws": kept.shape[0],
            "rhat": float(np.max(posterior.rhat))}


def sbc_summary(names, results) -> dict:
    """Pooled and per-parameter 90% coverage and the ranks' chi-square uniformity p-values.

    Pass: the pooled coverage in [0.85, 0.95] and no parameter's p-value below :data:`SBC_LEVEL`.

    Parameters
    ----------
    names : list of str
        The parameters.
    results : list of dict
        :func:`sbc_dataset`'s results.

    Returns
    -------
    dict
    """
    ranks = np.stack([r["rank"] for r in results])
    sizes = np.array([r["len_draws"] for r in results])
    covered = np.stack([r["covered"] for r in results])
    p_values = {}
    for k, name in enumerate(names):
        u = (ranks[:, k] + 0.5) / (sizes + 1)  # the rank's position in (0, 1), for any number of draws
        counts = np.histogram(u, bins=SBC_RANK_BINS, range=(0.0, 1.0))[0]
        p_values[name] = float(stats.chisquare(counts).pvalue)
    coverage = float(covered.mean())
    return {"datasets": len(results), "draws_per_dataset": int(np.min(sizes)),
            "coverage_90": coverage, "coverage_90_by_parameter": dict(zip(names, covered.mean(axis=0).tolist())),
            "uniformity_p": p_values, "uniformity_test": f"chi-square of the ranks in {SBC_RANK_BINS} bins",
            "passed": bool(0.85 <= coverage <= 0.95 and min(p_values.values()) >= SBC_LEVEL),
            "largest_rhat": float(max(r["rhat"] for r in results))}
