"""Campaigns without the cut-off bias: the campaign integral against closed forms and brute force.

The estimator (boomrisk.study.campaign) integrates the overpressure inside each boom's load
distribution and the pane's flaw state E ~ Exp(1) by quadrature. Checked against: a closed form
where every boom is alike but for its overpressure (a one-dimensional integral done here with
scipy.integrate.quad), and a brute force on the same panes, each under N fully sampled booms
(N larger than the B booms the estimator resamples), in which a pane breaks iff its largest
risk exceeds its flaw state: P_j = 1 - exp(-max_b B_jb). Tolerances: 1e-5 on the closed form
(the kernel's p tables and rule; measured 5e-6), two combined standard errors on the paired brute force.
Also: the campaign integral of given loads in closed form, the campaign table and curve against a formula.
"""

import copy
import math

import numpy as np
import pytest
from conftest import write_yaml
from scipy import integrate, special, stats

from boomrisk import dmf
from boomrisk.constants import PSF_PA
from boomrisk.physics import glass
from boomrisk.study import campaign as cp
from boomrisk.study import campaign_prediction as cpp
from boomrisk.study.campaign import campaign_curve, campaign_table, nested_design, pane_campaign_probability
from boomrisk.study.scenario import validate_config

BOOM = {"s": {"dist": "uniform", "loc": 1.6, "scale": 0.6}, "r": {"dist": "uniform", "loc": 0.0, "scale": 0.1},
        "u": {"dist": "uniform", "loc": 0.05, "scale": 0.15, "probability": 0.3}, "h": {"value": 0.5},
        "positive_duration_s": {"dist": "lognorm", "s": 0.1, "scale": 0.15},
        "overpressure_psf": {"dist": "lognorm", "s": 0.3, "scale": 1.5}}


def _scenario(example_config, panes, booms, n_booms, weakened=None):
    config = copy.deepcopy(example_config)
    config.update(name="campaign-test", samples=1024, design="sobol")
    config["boom"] = copy.deepcopy(BOOM)
    config["glass"] = {"panes": [{"name": "p", "share": 1.0, "width_m": 1.2, "height_m": 0.9, "thickness_mm": 4,
                                  "type": "annealed"}]}
    if weakened:
        config["glass"]["weakened"] = weakened
    config["campaigns"] = [{"name": "c", "regions": [{"name": "r", "panes": 1000, "phases": [{"booms": n_booms}]}]}]
    config["analysis"] = {"campaign_design": {"panes": panes, "booms": booms, "bootstrap": 100}}
    return validate_config(config)


def test_closed_form_when_only_the_overpressure_varies(example_config):
    # Every boom alike (constant signature, duration, window) on a Weibull class: B(p) = (p L1 g / q0)^beta, and
    # P = int_0^inf [1 - Phi((ln p(E) - mu) / sigma)^N] e^-E dE with p(E) = q0 E^(1/beta) / (L1 g).
    constants = {k: {"value": v} for k, v in dict(s=2.0, r=0.05, u=0.1, h=0.5, amp=1.0,
                                                      positive_duration_s=0.1).items()}
    config = copy.deepcopy(example_config)
    config["boom"] = {**constants, "overpressure_psf": {"dist": "lognorm", "s": 0.3, "scale": 1.5}}
    config["window"] = {"damping": {"value": 0.02}, "frequency_hz": {"value": 12.0}}
    config.update(name="cf", samples=1024, design="sobol")
    config["glass"] = {"panes": [{"name": "w", "share": 1.0, "width_m": 1.2, "height_m": 0.9, "thickness_mm": 4,
                                  "type": "annealed",
                                  "strength": {"model": "weibull", "load_resistance_pa": 2000.0, "shape": 7.0}}]}
    config["campaigns"] = [{"name": "c", "regions": [{"name": "r", "panes": 1, "phases": [{"booms": 1}]}]}]
    config["analysis"] = {"campaign_design": {"panes": 4, "booms": 4, "bootstrap": 10}}
    scenario = validate_config(config)
    design = cp.nested_design(scenario)
    pane = scenario.panes[0]
    load_per_pa = design["dmf"][0, 0] * (0.1 / pane.reference_s) ** (1 / pane.duration_exponent)
    mu, sigma = math.log(1.5 * PSF_PA), 0.3
    campaign, region = scenario.config["campaigns"][0], scenario.config["campaigns"][0]["regions"][0]
    for n in (1, 7, 730, 5000):
        def integrand(t):  # E = e^t
            log_p = math.log(pane.scale_pa) + t / pane.shape - math.log(load_per_pa)
            return -math.expm1(n * special.log_ndtr((log_p - mu) / sigma)) * math.exp(t - math.exp(t))
        exact = integrate.quad(integrand, -200, 5, points=[math.log(1e-9), -10, 0], limit=400, epsabs=0,
                               epsrel=1e-10)[0]
        got, smooth = cp.campaign_probabilities(scenario, design, campaign, region, np.array([[n]]))
        assert smooth and np.allclose(got[:, 0], exact, rtol=1e-5, atol=0), (n, got[:, 0], exact)


def _brute_force(scenario, design, n_booms, seed):
    """Per pane of the design: N fresh booms drawn here, P_j = 1 - exp(-max_b B_jb), mixed over the weakened state."""
    rng = np.random.default_rng(seed)
    m = design["pane_class"].size
    params = scenario.parameters
    def draw(field, size):
        return params[field].ppf(rng.random(size))
    s = draw("boom.s", (m, n_booms))
    r = draw("boom.r", (m, n_booms))
    u = np.where(rng.random((m, n_booms)) < params["boom.u"].probability, draw("boom.u", (m, n_booms)), 0.0)
    tau = draw("boom.positive_duration_s", (m, n_booms))
    p = stats.lognorm(0.3, scale=1.5 * PSF_PA).ppf(rng.random((m, n_booms)))
    nu = (design["frequency_hz"] * np.sqrt(1 - design["damping"] ** 2))[:, None] * tau
    total = dmf(nu, s=s, r=r, u=u, h=0.5, damping=np.broadcast_to(design["damping"][:, None], nu.shape)).total
    law = scenario.panes[0].law
    log_b = law.log_risk(p * total, tau)
    top = log_b.max(axis=1)
    share, c = scenario.weakened.share, scenario.weakened.strength_factor
    sound = -np.expm1(-np.exp(top))
    weak = -np.expm1(-np.exp(top - law.exponent * math.log(c)))
    return (1 - share) * sound + share * weak


@pytest.mark.slow
@pytest.mark.parametrize("weakened", [None, {"share": 0.05, "strength_factor": 0.4}])
def test_paired_brute_force_with_more_booms_than_sampled(example_config, weakened):
    n_booms, booms = 730, 64
    scenario = _scenario(example_config, panes=1024, booms=booms, n_booms=n_booms, weakened=weakened)
    design = cp.nested_design(scenario)
    campaign, region = scenario.config["campaigns"][0], scenario.config["campaigns"][0]["regions"][0]
    estimate, smooth = cp.campaign_probabilities(scenario, design, campaign, region, np.array([[n_booms]]))
    brute = _brute_force(scenario, design, n_booms, seed=11)
    difference = estimate[:, 0] - brute
    se = difference.std(ddof=1) / math.sqrt(difference.size)
    assert smooth and abs(difference.mean()) < 2 * se + 1e-3 * brute.mean(), (estimate.mean(), brute.mean(), se)
    _, summary = cp.campaign_table(scenario, design)
    c = summary["c"]
    brute_count = 1000 * brute.mean()
    half = 1.96 * 1000 * brute.std(ddof=1) / math.sqrt(brute.size)
    assert c["ci_low"] - half <= brute_count <= c["ci_high"] + half


def test_prediction_interval_respects_the_pane_count(example_config):
    scenario = _scenario(example_config, panes=64, booms=16, n_booms=10)
    config = copy.deepcopy(scenario.config)
    config["boom"]["overpressure_psf"] = {"dist": "lognorm", "s": 0.1, "scale": 400.0}  # every pane breaks
    sure = validate_config(config)
    _, summary = cp.campaign_table(sure)
    c = summary["c"]
    assert c["expected_broken"] == pytest.approx(1000, rel=1e-9)
    assert 938 <= c["prediction_low"] <= c["prediction_high"] <= 1000


@pytest.mark.parametrize("change,message", [
    (lambda c: c["glass"].__setitem__("prestressed", {"share": 0.01, "strength_factor": 0.3}),
     "glass.prestressed: renamed to 'weakened'"),
    (lambda c: c["campaigns"][0].__setitem__("fatigue", True), "campaigns.0.fatigue: removed"),
    (lambda c: c["campaigns"][0]["regions"][0].__setitem__("facade_factor", {"value": 0.0}),
     "campaigns.0.regions.0.facade_factor.value = 0 is outside the allowed range (0, 3]"),
    (lambda c: c["campaigns"][0]["regions"][0].__setitem__("facade_factor", {"value": 3.5}),
     "facade_factor.value = 3.5 is outside the allowed range (0, 3]"),
    (lambda c: c["campaigns"][0]["regions"][0]["phases"].append({"booms": 3, "overpressure_psf": 2.0}),
     "give every phase a distributed overpressure or none"),
])
def test_retired_and_bad_campaign_keys(tmp_path, capsys, example_config, change, message):
    from boomrisk.cli import main

    config = copy.deepcopy(_scenario(example_config, panes=64, booms=16, n_booms=10).config)
    for key in ("shards",):
        config.pop(key, None)
    config["glass"].pop("dynamic_stress", None)
    config["glass"].pop("load_duration", None)
    change(config)
    path = write_yaml(tmp_path / "s.yaml", config)
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err


@pytest.mark.slow
def test_common_cause_against_a_brute_force_sharing_each_booms_draw(example_config, monkeypatch):
    # The booms' common parts (a share phi of the variance of ln p and the positive-phase duration, one draw per
    # boom for every pane) against a brute force: per draw of the N booms' common parts, every pane under N fully
    # sampled booms with its own local factors; P-bar = mean_j [1 - exp(-max_b B_jb)]. The 5%, 50% and 95% points of P-bar agree within 10%
    # (1,200 draws each: the sampling error of a 5% point is about 3% on either side).
    monkeypatch.setattr(cpp, "COMMON_DRAWS", 1200)
    monkeypatch.setattr(cpp, "COMMON_PANES", 256)  # every pane of the design, as in the brute force
    n_booms, share = 50, 0.6
    scenario = _scenario(example_config, panes=256, booms=32, n_booms=n_booms,
                         weakened={"share": 0.05, "strength_factor": 0.4})
    design = cp.nested_design(scenario)
    campaign, region = scenario.config["campaigns"][0], scenario.config["campaigns"][0]["regions"][0]
    split = cpp.common_split(scenario, region, share)
    estimate, subset = cpp.common_probabilities(scenario, design, campaign, region, split,
                                                np.random.default_rng(5))
    assert subset.all()
    rng = np.random.default_rng(17)
    params, law = scenario.parameters, scenario.panes[0].law
    sigma_c, sigma_l = 0.3 * math.sqrt(share), 0.3 * math.sqrt(1 - share)
    weak_share, c = scenario.weakened.share, scenario.weakened.strength_factor
    m = design["pane_class"].size
    brute = np.empty(cpp.COMMON_DRAWS)
    for d in range(cpp.COMMON_DRAWS):
        common = sigma_c * rng.standard_normal(n_booms)
        def draw(field):
            return params[field].ppf(rng.random((m, n_booms)))
        u = np.where(rng.random((m, n_booms)) < params["boom.u"].probability, draw("boom.u"), 0.0)
        tau = np.broadcast_to(params["boom.positive_duration_s"].ppf(rng.random(n_booms)), (m, n_booms))  # common
        nu = (design["frequency_hz"] * np.sqrt(1 - design["damping"] ** 2))[:, None] * tau
        total = dmf(nu, s=draw("boom.s"), r=draw("boom.r"), u=u, h=0.5,
                    damping=np.broadcast_to(design["damping"][:, None], nu.shape)).total
        p = 1.5 * PSF_PA * np.exp(common[None, :] + sigma_l * rng.standard_normal((m, n_booms)))
        top = law.log_risk(p * total, tau).max(axis=1)
        brute[d] = np.mean((1 - weak_share) * -np.expm1(-np.exp(top))
                           + weak_share * -np.expm1(-np.exp(top - law.exponent * math.log(c))))
    for q in (0.05, 0.5, 0.95):
        assert np.quantile(estimate, q) == pytest.approx(np.quantile(brute, q), rel=0.10), q
    assert estimate.std() > 0.2 * estimate.mean()  # the common part moves P-bar: the test can fail


def test_large_region_counts_follow_the_binomial_limits():
    # A region may have any number of panes (1e300): numpy's binomial takes a 64-bit count (it raised
    # OverflowError); beyond 2^62 panes the realised count comes from the binomial's limits.
    from boomrisk.study.campaign_prediction import BINOMIAL_MAX_PANES, binomial_counts

    rng = np.random.default_rng(1)
    p = np.array([[1e-302], [1e-290], [0.3], [1.0]])
    counts = binomial_counts(rng, 1e300, p, (4, 20000))
    assert np.all(np.isfinite(counts)) and np.all(counts >= 0)
    mean = 1e300 * p[:, 0]
    np.testing.assert_allclose(counts.mean(axis=1)[1:], mean[1:], rtol=1e-6)  # N p = 1e10, 3e299, 1e300: normal
    assert counts[0].mean() == pytest.approx(mean[0], rel=0.25)  # N p = 0.01: Poisson, a few ones among zeros
    assert set(np.unique(counts[0])) <= {0.0, 1.0, 2.0}
    assert counts[3].min() == counts[3].max() == 1e300  # p = 1: every pane breaks
    # up to 2^62 panes the count is numpy's binomial itself
    exact = binomial_counts(np.random.default_rng(2), BINOMIAL_MAX_PANES, p, (4, 3))
    assert np.array_equal(exact, np.random.default_rng(2).binomial(BINOMIAL_MAX_PANES, p, size=(4, 3)))


def test_the_one_at_a_time_table_holds_the_campaigns_that_ask_for_it(example_config):
    # One of two campaigns sets one_at_a_time: the table has its rows only (it had both campaigns').
    from helpers import PANE

    from boomrisk.study.campaign import one_at_a_time
    from boomrisk.study.scenario import validate_config

    config = copy.deepcopy(example_config)
    config.update(name="oat", samples=1024)
    config["boom"]["overpressure_psf"] = {"dist": "lognorm", "s": 0.3, "scale": 1.5}
    # the default strength (the GFPM): a user model's strength tables, one per variant of P_b, take a second each
    config["glass"] = {"panes": [{k: v for k, v in PANE.items() if k != "strength"}]}
    config["campaigns"] = [
        {"name": "asked", "one_at_a_time": True, "regions": [{"name": "r", "panes": 1000, "phases": [{"booms": 5}]}]},
        {"name": "not-asked", "regions": [{"name": "r", "panes": 1000, "phases": [{"booms": 5}]}]}]
    config["analysis"] = {"campaign_design": {"panes": 32, "booms": 8, "bootstrap": 10}}
    table = one_at_a_time(validate_config(config))
    assert set(table["campaign"]) == {"asked"} and len(table) > 4


def _gfpm_campaign_scenario(example_config, campaigns):
    # The default strength (the GFPM, two classes) with a weakened share; a small nested design.
    config = copy.deepcopy(example_config)
    config.update(name="oat-pb", samples=1024)
    config["boom"] = copy.deepcopy(BOOM)
    config["glass"] = {"panes": [
        {"name": "small", "share": 0.7, "width_m": 0.9, "height_m": 0.6, "thickness_mm": 3, "type": "annealed"},
        {"name": "large", "share": 0.3, "width_m": 1.8, "height_m": 1.2, "thickness_mm": 5, "type": "annealed"}],
        "weakened": {"share": 0.02, "strength_factor": 0.3}}
    config["campaigns"] = campaigns
    config["analysis"] = {"campaign_design": {"panes": 16, "booms": 8, "bootstrap": 20}}
    return validate_config(config)


def test_per_boom_probability_is_the_campaign_of_one_boom(example_config):
    # Two estimators of P(a boom breaks a pane) on the same pane-boom pairs: the breakage summary's (the
    # fragility quadrature at the median, per pair) and the campaign integral at N = 1 (the flaw state and the
    # overpressure integrated by the campaign kernel), equal within the summary quadrature's stated error bound
    # (its quadrature_error, 1.3e-3 here; measured 2.4e-4 from a 200-point Gauss-Hermite sum over the same pairs,
    # the kernel's 2e-5).
    scenario = _gfpm_campaign_scenario(example_config, [
        {"name": "one", "regions": [{"name": "r", "panes": 1000, "phases": [{"booms": 1}]}]}])
    design = nested_design(scenario)
    per_pane = cp.per_boom_probability(scenario, design)
    assert per_pane.shape == (16,) and np.all(per_pane > 0)
    table, _ = campaign_table(scenario, design, prediction=False, step=1 / 16)
    one = table[table["pane_class"] == "all"]["p_break_campaign"].iloc[0]
    assert cp.mean_by_class(scenario, design, per_pane)[1] == pytest.approx(one, rel=1e-3)


def test_the_one_at_a_time_table_moves_p_b_per_boom(example_config):
    scenario = _gfpm_campaign_scenario(example_config, [
        {"name": "a", "one_at_a_time": True, "regions": [{"name": "r", "panes": 1000, "phases": [{"booms": 5}]}]},
        {"name": "b", "one_at_a_time": True, "regions": [{"name": "r", "panes": 50, "phases": [{"booms": 20}]}]}])
    design = nested_design(scenario)
    table, entry = cp._one_at_a_time(scenario, design)
    assert list(table.columns) == cp.ONE_AT_A_TIME_COLUMNS
    base = cp.mean_by_class(scenario, design, cp.per_boom_probability(scenario, design))[1]
    assert np.all(table["p_break_baseline"] == base) and entry["p"] == base
    assert entry["ci_low"] < base < entry["ci_high"] and entry["panes"] == 16 and entry["booms_per_pane"] == 8
    np.testing.assert_allclose(table["p_break_ratio"], table["p_break"] / base, rtol=1e-15)
    # P_b is per boom: the same in every campaign's rows, and not moved by what belongs to a campaign's region
    by_setting = table.groupby(["assumption", "value"])["p_break"].nunique()
    assert by_setting.max() == 1 and len(by_setting) == len(table) // 2
    regional = table["assumption"].isin(["panes per region", "facade factor"])
    assert np.all(table.loc[regional, "p_break_ratio"] == 1.0) and np.all(table.loc[~regional, "p_break_ratio"] != 1.0)
    # the weakened share enters as the mixture (1 - f) P(sound) + f P(weak): linear in f, so that the changes
    # from x0.5 to x1 and from x1 to x2 are 1 : 2
    share = table[(table["assumption"] == "weakened share") & (table["campaign"] == "a")].set_index("value")["p_break"]
    assert share["x2"] - base == pytest.approx(2 * (base - share["x0.5"]), rel=1e-9)
    weaker = table[(table["assumption"] == "weakened strength factor") & (table["campaign"] == "a")]
    assert weaker.set_index("value")["p_break_ratio"]["x0.75"] > 1 > weaker.set_index("value")["p_break_ratio"]["x1.25"]


def test_campaign_integral_has_its_closed_forms():
    # Two loads L1 < L2 of one pane, each half the booms, N booms: P = F(L1) + (F(L2) - F(L1)) (1 - 2^-N).
    log_cdf = lambda v: glass.weibull_log_cdf(v, 1.0, 5.0)  # noqa: E731
    F = lambda v: math.exp(log_cdf(v))  # noqa: E731
    loads = np.array([[[0.6, 0.9, 0.6, 0.9]]])
    for n in (1, 2, 7, 100):
        got = pane_campaign_probability(loads, [n], log_cdf)[0]
        assert got == pytest.approx(F(0.6) + (F(0.9) - F(0.6)) * (1 - 2.0**-n), rel=1e-12)
    same = np.full((1, 2, 8), 0.8)
    assert pane_campaign_probability(same, [3, 50], log_cdf)[0] == pytest.approx(F(0.8), rel=1e-12)
    rng = np.random.default_rng(3)
    loads = rng.lognormal(-0.5, 0.4, size=(5, 1, 64))
    one = pane_campaign_probability(loads, [1], log_cdf)
    np.testing.assert_allclose(one, np.exp(log_cdf(loads)).mean(axis=(1, 2)), rtol=1e-12)
    values = [pane_campaign_probability(loads, [n], log_cdf) for n in (1, 5, 25, 125)]
    assert all(np.all(b >= a) for a, b in zip(values, values[1:]))
    per_boom = np.exp(log_cdf(loads)).mean(axis=(1, 2))
    assert np.all(values[2] <= 1 - (1 - per_boom) ** 25 + 1e-15)


def _weibull_break(load_pa, duration_s, load_resistance_pa, beta=7.0, n=16.0, weak_share=0.02, factor=0.3):
    """P(break) of a Weibull class, written out (breakage guide; ASTM E1300's 8/1000 at the load resistance
    over 3 s): q0 = LR / (-ln 0.992)^(1/beta), L* = L (t / 3 s)^(1/n), F(L*) = 1 - exp(-(L* / q0)^beta), a share
    of panes at strength factor c breaking at F(L* / c)."""
    q0 = load_resistance_pa / (-math.log(1.0 - 0.008)) ** (1.0 / beta)
    star = load_pa * (duration_s / 3.0) ** (1.0 / n)
    strength = lambda x: -np.expm1(-((x / q0) ** beta))  # noqa: E731
    return (1.0 - weak_share) * strength(star) + weak_share * strength(star / factor)


def test_campaign_table_and_curve(breakage_config):
    config = copy.deepcopy(breakage_config)  # two Weibull classes, so that the check below is a formula
    config["glass"]["panes"][1]["strength"] = {"model": "weibull", "load_resistance_pa": 3000.0, "shape": 7.0}
    scenario = validate_config(config)
    design = nested_design(scenario)
    table, summary = campaign_table(scenario, design)
    mix = table[table["pane_class"] == "all"].iloc[0]
    assert 0 < mix["p_break_campaign"] < 1
    c = summary["c"]
    assert c["ci_low"] <= c["expected_broken"] <= c["ci_high"] and c["prediction_low"] <= c["prediction_high"]
    curve = campaign_curve(scenario, design)
    assert np.all(np.diff(curve["expected_broken"]) >= 0) and curve["booms"].iloc[-1] == 10
    one = copy.deepcopy(config)
    one["campaigns"][0]["regions"][0]["phases"] = [{"booms": 1}]
    one_table, _ = campaign_table(validate_config(one), design)
    # N = 1: the mean over the design's pane-boom pairs of P(break) with the overpressure (log-normal, median
    # 1.5 psf, log-sd 0.3) integrated out by Gauss-Hermite quadrature in ln p, weighted by the class shares
    z, w = np.polynomial.hermite_e.hermegauss(120)
    w = w / w.sum()
    p = 1.5 * 47.880 * np.exp(0.3 * z)
    expected = 0.0
    for k, (share, resistance) in enumerate([(0.6, 2000.0), (0.4, 3000.0)]):
        rows = design["pane_class"] == k
        load = design["dmf"][rows][..., None] * p
        expected += share * (_weibull_break(load, design["positive_duration_s"][rows][..., None], resistance) @ w).mean()
    assert one_table[one_table["pane_class"] == "all"]["p_break_campaign"].iloc[0] == pytest.approx(expected,
                                                                                                    rel=1e-5)
