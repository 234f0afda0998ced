"""Precision (boomrisk.study.precision): binomial intervals against exact coverage and scipy, the replicate
interval of the all-log-normal P_b against its closed form, importance sampling, intervals truncated to [0, 1]."""

import math

import numpy as np
import pytest
from helpers import SIGMA_P, SIGMA_R
from scipy import special, stats

from boomrisk.physics.breakage import pane_class
from boomrisk.physics.quadrature import strength_integral
from boomrisk.study._binning import fragility_moments, fragility_terms
from boomrisk.study.designs import unit_design
from boomrisk.study.fragility import estimate_from_replicates
from boomrisk.study.parameter import parse_parameter
from boomrisk.study.precision import (
    binomial_estimate,
    binomial_interval,
    importance_sampling_estimate,
    lognormal_proposal,
    proposal_draws,
    replicate_interval,
    replicate_means,
    rqmc_proportion,
)

# sigma_D 0.1: the upper tail of the default study's DMF (its 99.9th percentile is 1.53 times its median, a
# log-normal with sigma 0.14 there; its 99th, 1.14 times, sigma 0.06). SIGMA_P and SIGMA_R: helpers.py.
SIGMA_D = 0.1

MEDIAN_P = 1.5 * 47.880  # Pa


def _lognormal_pane(median_pa):
    return pane_class({"name": "p", "share": 1.0, "width_m": 0.9, "height_m": 0.6, "thickness_mm": 3,
                       "type": "annealed", "strength": {"model": "lognormal", "median_pa": median_pa,
                                                        "sigma_ln": SIGMA_R, "duration_s": 1.0}})


def _all_lognormal(p_target, seed, n=2**16, replicates=16, table=None, design="sobol"):
    """P_b estimated by boomrisk's estimator for ln DMF ~ N(0.4, 0.1^2), ln p ~ N(ln 71.8, 0.3^2), ln R ~
    N(mu_R, 0.25^2), with mu_R chosen so that the closed form (breakage.md 3) is p_target.

    ln DMF is the scaled sum of four standard normal inputs, since a study's DMF depends on several
    inputs (a one-input DMF puts its whole tail in the design's last stratum). p is integrated out by
    quadrature and R by the conditional estimator, as in a study."""
    total_sd = math.sqrt(SIGMA_P**2 + SIGMA_D**2 + SIGMA_R**2)
    mu_r = math.log(MEDIAN_P) + 0.4 - special.ndtri(p_target) * total_sd
    pane = _lognormal_pane(math.exp(mu_r))
    u = unit_design(design, seed, n, 4, 0, n, replicates=replicates)
    dmf = np.exp(0.4 + SIGMA_D * special.ndtri(u).sum(axis=1) / 2.0)
    group = np.zeros(n, dtype=np.int16)
    terms = fragility_terms(dmf, np.ones(n), 1.0, group, [pane])
    pressure = parse_parameter("boom.overpressure_pa", {"dist": "lognorm", "s": SIGMA_P, "scale": MEDIAN_P})
    table = table or strength_integral(False, SIGMA_R, pressure)
    moments = fragility_moments(terms, group, [(False, SIGMA_R)], MEDIAN_P, 0.0, 1.0, [table], replicates)
    estimate = estimate_from_replicates(moments[:, 0], confidence=0.95, min_effective=100.0, replicates=replicates)
    bound = estimate.p * table.error  # the quadrature's bound, as the fragility table adds it
    return estimate.p, estimate.ci_low - bound, estimate.ci_high + bound, table


@pytest.mark.parametrize("p_target", [1e-4, 1e-7, 1e-10])
def test_all_lognormal_closed_form_down_to_1e_minus_10(p_target):
    # 2^18 samples (at most 1e6, as asked), 16 Sobol replicates: the estimate is inside its interval of
    # the exact value, and at 1e-10 within 5% of it (measured: 0.9%, its interval 1.7% wide).
    p, low, high, table = _all_lognormal(p_target, seed=3, n=2**18)
    assert table.error < 1e-5
    assert low <= p_target <= high, (p, low, high)
    assert abs(p / p_target - 1) < 0.05
    assert (high - low) / 2 / p < 0.05  # the interval itself is that narrow


def test_replicate_t_interval_covers_the_closed_form():
    # Estimator-level coverage at 1e-4: 200 seeds of 16 replicates of 256 points. The 95% t-interval
    # covers the exact value in 95% of seeds; with 200 seeds the binomial sd is 1.5%, so [0.89, 0.99]
    # is a 4-sigma band. (benchmarks/coverage.py runs 1000 seeds at 1e-4, 1e-7 and 1e-10 and a
    # discontinuous 10-dimensional integrand.)
    table = None
    covered = 0
    for seed in range(200):
        p, low, high, table = _all_lognormal(1e-4, seed=1000 + seed, n=16 * 256, table=table)
        covered += low <= 1e-4 <= high
    assert 0.89 <= covered / 200 <= 0.99, covered


def test_replicate_interval_and_fallbacks():
    rng = np.random.default_rng(0)
    x = rng.random(16 * 100)
    est = replicate_interval(*replicate_means(x, 16))
    means = x.reshape(16, -1).mean(axis=1)
    half = stats.t.ppf(0.975, 15) * means.std(ddof=1) / 4
    assert est.p == pytest.approx(x.mean()) and est.ci_high - est.p == pytest.approx(half)
    assert est.half_width == pytest.approx(half) and est.relative_half_width == pytest.approx(half / x.mean())
    assert est.replicates == 16 and "Student-t over 16" in est.method
    # fewer events than replicates: the binomial interval
    events = np.zeros(1600, dtype=bool)
    events[[3, 500]] = True
    fallback = rqmc_proportion(events, 16, confidence=0.95, wilson_low=0.0001, wilson_high=0.004)
    assert fallback.ci_low == 0.0001 and "fewer events" in fallback.method
    assert (fallback.k, fallback.n) == (2, 1600) and fallback.relative_half_width == pytest.approx(
        (0.004 - 0.0001) / 2 / (2 / 1600))
    # the t interval is truncated at 0 and at 1
    events[::7] = True
    rq = rqmc_proportion(events, 16, confidence=0.95, wilson_low=0.0, wilson_high=1.0)
    assert 0.0 <= rq.ci_low <= rq.p <= rq.ci_high <= 1.0 and rq.k == events.sum() and rq.n == 1600


def test_binomial_estimate_is_k_over_n_with_the_named_interval():
    est = binomial_estimate(3, 1000, confidence=0.95, interval="clopper-pearson")
    low, high = binomial_interval(3, 1000, confidence=0.95, method="clopper-pearson")
    assert (est.p, est.k, est.n, est.ci_low, est.ci_high) == (0.003, 3, 1000, low, high)
    assert est.relative_half_width == pytest.approx((high - low) / 2 / 0.003) and "clopper-pearson" in est.method


def test_importance_sampling_weights_average_to_one_and_estimate_a_tail():
    # P(X > 3) for a median-1 log-normal scatter factor, sigma 0.25: exact 1 - Phi(ln 3 / 0.25) = 5.6e-6.
    sigma, n = 0.25, 20_000
    proposal = lognormal_proposal(sigma, math.log(3.0))
    u = unit_design("random", 5, n, 1, 0, n)[:, 0]
    x, log_w = proposal_draws(proposal, u)
    est = importance_sampling_estimate(x > 3.0, log_w, proposal=proposal)
    exact = special.ndtr(-math.log(3.0) / sigma)
    assert est.ci_low <= exact <= est.ci_high and est.relative_half_width < 0.05
    assert abs(est.details["weights_mean"] - 1.0) < 4 * est.details["weights_mean_se"]
    assert 0 < est.effective_n < n and est.details["proposal"] == proposal


def test_replicate_and_importance_sampling_intervals_are_truncated_at_one():
    est = replicate_interval(np.array([15.9, 16.0, 15.7, 16.0]), np.full(4, 16.0))
    assert est.p < 1.0 < est.p + est.half_width and est.ci_high == 1.0
    assert "truncated to [0, 1]" in est.method
    assert replicate_interval(np.array([16.0]), np.array([16.0])).ci_high == 1.0  # one replicate: [0, 1]
    values = np.r_[np.ones(9), 0.2]
    est = importance_sampling_estimate(values, np.zeros(10))
    assert est.ci_high == 1.0 and "truncated to [0, 1]" in est.method
    assert importance_sampling_estimate(values, np.zeros(10), upper=None).ci_high > 1.0  # other values: at 0 only


def test_one_replicate_is_named_as_such_not_as_fewer_events():
    # With R = 1 (a random design) there is no replicate interval: the binomial one, said so (it read
    # "fewer events, 50, than replicates, 1" whatever the count).
    events = np.zeros(1000, dtype=bool)
    events[:50] = True
    est = rqmc_proportion(events, 1, confidence=0.95, wilson_low=0.038, wilson_high=0.065)
    assert est.method == "binomial interval (one replicate: no replicate interval)"
    assert (est.k, est.n, est.ci_low, est.ci_high) == (50, 1000, 0.038, 0.065)
    with pytest.raises(ValueError, match="does not divide the 10 values"):
        replicate_means(np.ones(10), 3)


def coverage(n, method):
    k = np.arange(n + 1)
    low, high = binomial_interval(k, np.full(n + 1, n), confidence=0.95, method=method)
    ps = np.linspace(0.001, 0.999, 999)
    return np.array([stats.binom.pmf(k, n, p)[(low <= p) & (p <= high)].sum() for p in ps])


@pytest.mark.parametrize("n", [20, 100, 1000])
def test_clopper_pearson_covers_at_least_nominal(n):
    assert coverage(n, "clopper-pearson").min() >= 0.95 - 1e-9


@pytest.mark.parametrize("n", [20, 100, 1000])
def test_wilson_covers_nominal_on_average(n):
    # Wilson's interval is not conservative everywhere, but its coverage averaged over p is
    # within half a percent of nominal (Brown, Cai & DasGupta 2001).
    assert abs(coverage(n, "wilson").mean() - 0.95) < 0.005


@pytest.mark.parametrize("k,n", [(0, 10), (0, 1000000), (3, 50), (50, 50), (1234, 262144)])
@pytest.mark.parametrize("method,scipy_name", [("wilson", "wilson"), ("clopper-pearson", "exact")])
def test_intervals_match_scipy(k, n, method, scipy_name):
    expected = stats.binomtest(k, n).proportion_ci(0.95, method=scipy_name)
    low, high = binomial_interval(k, n, confidence=0.95, method=method)
    assert low == pytest.approx(expected.low, abs=1e-12)
    assert high == pytest.approx(expected.high, rel=1e-9)


def test_zero_exceedances_give_a_finite_upper_bound():
    low, high = binomial_interval(0, 3000, confidence=0.95, method="clopper-pearson")
    assert low == 0.0 and high == pytest.approx(1 - 0.025 ** (1 / 3000))  # about 3.7 / n
    low, high = binomial_interval(0, 3000)
    assert low == 0.0 and 0 < high < 2e-3


def test_bad_counts_are_refused():
    with pytest.raises(ValueError):
        binomial_interval(5, 3)
