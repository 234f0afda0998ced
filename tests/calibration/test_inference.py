"""The samplers and their diagnostics against closed forms: the split R-hat of independent and of shifted chains,
emcee ensembles on a correlated Gaussian (mean and covariance recovered, every limit met), dynesty's ln Z on a
Gaussian likelihood under a uniform prior (analytic), Kish's size, and the tempered start."""

import math

import numpy as np
import pytest

from boomrisk.calibration.inference import (
    Limits,
    evidence,
    kish_size,
    sample_posterior,
    split_rhat,
    tempered_start,
)
from boomrisk.calibration.priors import Prior


def test_split_rhat_of_iid_and_of_shifted_chains():
    rng = np.random.default_rng(0)
    iid = rng.standard_normal((8, 2000))
    assert split_rhat(iid) == pytest.approx(1.0, abs=0.005)
    shifted = iid + np.arange(8)[:, None] * 0.5
    assert split_rhat(shifted) > 1.2
    trend = iid + np.linspace(0, 3, 2000)[None, :]  # a drift within every chain: only the split sees it
    assert split_rhat(trend) > 1.2
    wide_tail = iid.copy()
    wide_tail[0] *= 4.0  # one chain with the right centre and the wrong spread: the folded R-hat sees it
    assert split_rhat(wide_tail) > 1.05


def test_kish_size():
    assert kish_size(np.zeros(50)) == pytest.approx(50)
    assert kish_size(np.log([1.0, 1.0, 2.0])) == pytest.approx(16 / 6)


COVARIANCE = np.array([[1.0, 0.8, 0.0], [0.8, 1.0, -0.3], [0.0, -0.3, 2.0]])
MEAN = np.array([1.0, -2.0, 0.5])


def _gaussian(z):
    precision = np.linalg.inv(COVARIANCE)
    d = np.atleast_2d(z) - MEAN
    return -0.5 * np.einsum("wi,ij,wj->w", d, precision, d)


def test_ensembles_recover_a_correlated_gaussian():
    limits = Limits(block=500, burn_in=300, de_scale=1.0)  # the DE step of a Gaussian target
    posterior = sample_posterior(_gaussian, lambda rng, w: 5.0 * rng.standard_normal((w, 3)), ["a", "b", "c"],
                                 lambda z: z, seed=4, limits=limits)
    assert posterior.converged, posterior.failures
    assert np.all(posterior.rhat <= 1.01) and np.all(posterior.ess >= 1000)
    assert posterior.steps >= 50 * posterior.tau.max()
    error = np.sqrt(np.diag(COVARIANCE) / posterior.ess)
    assert np.all(np.abs(posterior.draws.mean(axis=0) - MEAN) < 5 * error)
    np.testing.assert_allclose(np.cov(posterior.draws.T), COVARIANCE, atol=0.15)
    assert np.all((posterior.acceptance.mean(axis=1) > 0.2) & (posterior.acceptance.mean(axis=1) < 0.5))


def test_short_chains_fail_and_name_the_parameter():
    limits = Limits(block=20, burn_in=20, max_steps=40)
    posterior = sample_posterior(_gaussian, lambda rng, w: 5.0 * rng.standard_normal((w, 3)), ["a", "b", "c"],
                                 lambda z: z, seed=4, limits=limits)
    assert not posterior.converged
    assert any(f.startswith(("a:", "b:", "c:")) and "tau" in f for f in posterior.failures)


def test_evidence_of_a_gaussian_under_a_uniform_prior():
    """ln Z = -3 ln 10 for a normalised Gaussian likelihood well inside a uniform prior on [-5, 5]^3."""
    priors = [Prior(f"x{i}", "uniform", (-5.0, 5.0)) for i in range(3)]
    sd = np.array([0.5, 1.0, 0.3])

    def log_likelihood(x):
        return float(-0.5 * np.sum((x / sd) ** 2) - np.sum(np.log(sd)) - 1.5 * math.log(2 * math.pi))

    result = evidence(log_likelihood, priors, seed=3, live=300, runs=2)
    assert result.runs_agree()
    assert abs(result.value + 3 * math.log(10.0)) < 4 * result.error + 0.05
    assert min(result.kish) > 500


def test_tempered_start_is_wider_than_the_posterior_and_finite():
    rng = np.random.default_rng(1)

    def draw(r, n):
        return 10.0 * r.standard_normal((n, 3))

    start = tempered_start(draw, _gaussian, rng, 16)
    assert start.shape == (16, 3) and np.all(np.isfinite(start))
    assert np.mean(np.std(start, axis=0) / np.sqrt(np.diag(COVARIANCE))) > 1.0
