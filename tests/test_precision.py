"""Precision: replicate intervals, the overpressure quadrature, importance sampling, against closed forms."""

import copy
import dataclasses
import math

import numpy as np
import pytest
from scipy import special, stats

from boomrisk.physics.breakage import pane_class
from boomrisk.physics.quadrature import integrated_break_probability, strength_integral
from boomrisk.study._binning import fragility_moments, fragility_terms
from boomrisk.study.designs import unit_design
from boomrisk.study.estimate import Estimate, Interval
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
from boomrisk.study.scenario import validate_config

# sigma_D 0.1: the upper tail of the default study's DMF (its 99.9th percentile is 1.53 times its median, a
# log-normal with sigma 0.14 there; its 99th, 1.14 times, sigma 0.06).
SIGMA_P, SIGMA_D, SIGMA_R = 0.3, 0.1, 0.25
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


def test_quadrature_matches_the_lognormal_closed_form_per_sample():
    pressure = parse_parameter("boom.overpressure_psf", {"dist": "lognorm", "s": SIGMA_P, "scale": 1.5})
    table = strength_integral(False, SIGMA_R, pressure, 47.880)
    t = np.linspace(-60, 8, 200)
    exact = special.ndtr(t / math.sqrt(1 + (SIGMA_P / SIGMA_R) ** 2))
    keep = exact > 1e-30
    got = integrated_break_probability(t, table)
    assert np.max(np.abs(got[keep] / exact[keep] - 1)) <= table.error <= 1e-5
    # a Weibull strength in its linear regime: G = w E[y^beta] = w exp(beta^2 sigma^2 / 2) exactly
    weibull = strength_integral(True, 7.0, pressure, 47.880)
    w = np.array([1e-40, 1e-30, 1e-20, 1e-15])
    np.testing.assert_allclose(integrated_break_probability(w, weibull), w * math.exp(49 * SIGMA_P**2 / 2),
                               rtol=1e-9)


@pytest.mark.parametrize("spec", [{"dist": "uniform", "loc": 0.5, "scale": 2.0},
                                  {"dist": "gamma", "a": 2.0, "scale": 1.0},
                                  {"dist": "lognorm", "s": 0.3, "scale": 1.5, "bounds": [0.8, 4.0]}])
def test_quadrature_for_other_overpressure_laws_against_adaptive_integration(spec):
    from scipy import integrate

    pressure = parse_parameter("boom.overpressure_psf", spec)
    table = strength_integral(True, 7.0, pressure, 47.880)
    median = float(pressure.ppf(np.array([0.5]))[0])
    lo, hi = pressure.support()
    mass = pressure.cdf_range[1] - pressure.cdf_range[0]
    for w in (1e-6, 0.3, 5.0):
        exact = integrate.quad(lambda x: -math.expm1(-w * (x / median) ** 7) * pressure.dist.pdf(x) / mass,
                               lo, hi, epsabs=0, epsrel=1e-12, limit=400)[0]
        assert integrated_break_probability(w, table) == pytest.approx(exact, rel=max(table.error, 1e-9) * 2)


def test_quadrature_and_sampled_estimates_agree_where_both_are_precise(example_config):
    # An overpressure where P_b is about 1e-2: both conditional estimates are precise and agree
    # within their intervals.
    from boomrisk.study.breakage_summary import breakage_aggregates
    from boomrisk.study.shards import simulate_shard

    config = copy.deepcopy(example_config)
    config.update(name="both", samples=2**15)
    config["boom"]["overpressure_psf"] = {"dist": "lognorm", "s": 0.3, "scale": 25.0}
    config["glass"] = {"panes": [{"name": "p", "share": 1.0, "width_m": 0.9, "height_m": 0.6, "thickness_mm": 3,
                                  "type": "annealed", "strength": {"model": "weibull", "load_resistance_pa": 2300}}]}
    scenario = validate_config(config)
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        simulate_shard(scenario, 0, f"{folder}/s.parquet")
        _, entries = breakage_aggregates(scenario, [f"{folder}/s.parquet"])
    a, b = entries["p_break"], entries["p_break_sampled"]
    assert b["effective_n"] / 16 > 50 and 1e-3 < a["p"] < 1e-1, (a, b)
    assert b["ci_low"] <= a["p"] <= b["ci_high"], (a, b)
    assert a["relative_half_width"] < b["relative_half_width"]  # integrating p out is the more precise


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


def _estimate(p, relative_half_width, **fields):
    return Estimate(value=p, ci_low=0.0, ci_high=1.0, method="m", half_width=relative_half_width * p, **fields)


def test_target_and_samples_needed():
    est = _estimate(1e-3, 0.2).with_target(0.1, n=10_000, design="sobol")
    # ceil(n (h / e)^2) = 10,000 x (0.2 / 0.1)^2, written out
    assert not est.target_met and est.samples_needed == 40_000 and "conservative for QMC" in est.samples_needed_note
    assert _estimate(1e-3, 0.05).with_target(0.1, n=10_000, design="random").target_met
    assert "samples_needed" not in _estimate(1e-3, 0.05).with_target(0.1, n=10_000, design="random").to_dict()
    assert _estimate(1.0, 0.1).with_target(None, n=10, design="random") == _estimate(1.0, 0.1)
    # an infinite half-width cannot be met by any number of samples
    assert _estimate(0.0, 0.0).replace(half_width=math.inf).with_target(0.1, n=10, design="lhs").samples_needed is None


def test_estimate_fields_round_trip_and_the_relative_half_width_is_derived():
    second = Interval("prediction", 3, 12, "binomial counts")
    est = Estimate(value=6.0, ci_low=5.5, ci_high=6.5, half_width=0.5, method="bootstrap", n=100, k=None,
                   second=second, details={"flagged": False})
    assert est.relative_half_width == 0.5 / 6.0 and est.p == 6.0
    entry = est.to_dict(value_key="expected_broken", method_key="interval")
    assert entry == {"expected_broken": 6.0, "ci_low": 5.5, "ci_high": 6.5, "n": 100,
                     "relative_half_width": 0.5 / 6.0, "flagged": False, "interval": "bootstrap",
                     "prediction_low": 3, "prediction_high": 12, "prediction": "binomial counts"}
    back = Estimate.from_dict(est.to_dict())
    assert (back.value, back.ci_low, back.ci_high, back.n, back.details) == (6.0, 5.5, 6.5, 100, {"flagged": False})
    assert Estimate.from_dict(entry, value_key="expected_broken", method_key="interval").second == second
    assert back.relative_half_width == pytest.approx(est.relative_half_width, rel=1e-15)
    # a zero estimate has an infinite relative half-width; no estimate (no samples), NaN
    assert _estimate(0.0, 0.0).relative_half_width == math.inf
    assert math.isnan(Estimate(value=math.nan, ci_low=math.nan, ci_high=math.nan, half_width=math.nan,
                               method="m").relative_half_width)
    with pytest.raises(dataclasses.FrozenInstanceError):
        est.value = 1.0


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


def test_summaries_are_strict_json(tmp_path):
    # A zero estimate has an infinite relative half-width; strict JSON has no Infinity, so it is null.
    import json

    from boomrisk.io import write_json

    write_json({"rhw": math.inf, "nan": math.nan, "x": np.float64(1.5), "a": np.arange(2)}, tmp_path / "s.json")
    text = (tmp_path / "s.json").read_text()
    assert json.loads(text) == {"rhw": None, "nan": None, "x": 1.5, "a": [0, 1]} and "Infinity" not in text


def _untruncated_interval(values, replicates, confidence=0.95):
    """p -+ z se (one replicate) or p -+ t se over the replicate means: the interval before truncation."""
    if replicates == 1:
        return values.mean(), special.ndtri(0.5 + confidence / 2) * values.std(ddof=1) / math.sqrt(values.size)
    means = values.reshape(replicates, -1).mean(axis=1)
    return means.mean(), stats.t.ppf(0.5 + confidence / 2, replicates - 1) * means.std(ddof=1) / math.sqrt(
        replicates)


@pytest.mark.parametrize("replicates", [1, 4, 16])
def test_mean_intervals_stay_in_the_unit_interval_brute_force(replicates):
    # Means of probabilities near 1 (and near 0) over few samples: p + z se passed 1 (the P_b interval reached
    # 1.000124). Every interval is now truncated to [0, 1], and says so; by brute force over 2,000 data sets, the
    # truncated interval holds the true mean exactly when the untruncated one does (coverage unchanged).
    from boomrisk.study.fragility import mean_estimate

    rng = np.random.default_rng(replicates)
    outside, covered, covered_before = 0, 0, 0
    for trial in range(2000):
        a, b = (50.0, 0.05) if trial % 2 else (0.05, 50.0)  # Beta: mass piled at 1, or at 0
        values = rng.beta(a, b, size=replicates * 16)
        truth = a / (a + b)
        est = mean_estimate(values, confidence=0.95, min_effective=100, replicates=replicates)
        p, half = _untruncated_interval(values, replicates)
        outside += (p + half > 1) or (p - half < 0)
        assert 0.0 <= est.ci_low <= est.p <= est.ci_high <= 1.0, (trial, est)
        assert "truncated to [0, 1]" in est.method
        covered += est.ci_low <= truth <= est.ci_high
        covered_before += p - half <= truth <= p + half
    assert outside > 0 and covered == covered_before  # (the brute force met untruncated limits outside [0, 1])


def test_replicate_and_importance_sampling_intervals_are_truncated_at_one():
    est = replicate_interval(np.array([15.9, 16.0, 15.7, 16.0]), np.full(4, 16.0))
    assert est.p < 1.0 < est.p + est.half_width and est.ci_high == 1.0
    assert "truncated to [0, 1]" in est.method
    assert replicate_interval(np.array([16.0]), np.array([16.0])).ci_high == 1.0  # one replicate: [0, 1]
    values = np.r_[np.ones(9), 0.2]
    est = importance_sampling_estimate(values, np.zeros(10))
    assert est.ci_high == 1.0 and "truncated to [0, 1]" in est.method
    assert importance_sampling_estimate(values, np.zeros(10), upper=None).ci_high > 1.0  # other values: at 0 only


def test_fragility_intervals_stay_below_one(example_config, tmp_path):
    # Weak panes under a strong boom: P(break) near 1 at the curves' top. The nominal curve's interval, widened by
    # the quadrature's error bound, passed 1 by that bound; it is truncated at 1.
    from boomrisk.study.breakage_summary import breakage_aggregates
    from boomrisk.study.shards import simulate_shard

    config = copy.deepcopy(example_config)
    config.update(name="weak", samples=256, design="random", seed=3)
    config["boom"] = {"s": 2.0, "positive_duration_s": 0.15,
                      "overpressure_psf": {"dist": "lognorm", "s": 0.4, "scale": 30.0}}
    config["window"] = {"damping": {"dist": "lognorm", "s": 0.5, "scale": 0.02, "bounds": [0.005, 0.1]},
                        "frequency_hz": 15.0}
    config["glass"] = {"panes": [{"name": "p", "share": 1.0, "width_m": 0.9, "height_m": 0.6, "thickness_mm": 3,
                                  "type": "annealed", "strength": {"model": "lognormal", "median_pa": 300.0,
                                                                   "sigma_ln": 0.3, "duration_s": 1.0}}],
                       "load_duration": 1.0}
    scenario = validate_config(config)
    simulate_shard(scenario, 0, tmp_path / "s.parquet")
    tables, entries = breakage_aggregates(scenario, [tmp_path / "s.parquet"])
    fragility = tables["fragility"]
    assert fragility["p"].max() > 0.999 and fragility["ci_high"].max() <= 1.0 and fragility["ci_low"].min() >= 0.0
    assert (fragility["ci_low"] <= fragility["p"]).all() and (fragility["p"] <= fragility["ci_high"]).all()
    for key in ("p_break", "p_break_sampled", "p_break_plain"):
        assert 0.0 <= entries[key]["ci_low"] <= entries[key]["ci_high"] <= 1.0, key
    breakage = tables["breakage"]
    assert breakage["ci_high"].max() <= 1.0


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
