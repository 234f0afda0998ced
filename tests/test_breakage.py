"""Breakage: glass physics against the data sheet, p_break against closed forms, campaigns, bad input.

Tolerances: plate coefficients 1e-4 (the data sheet's four digits); strength CDFs 1e-12 (double
rounding of a few operations); Monte Carlo estimates within 3 of their own standard errors, or
their stated interval, at the stated design and sample size.
"""

import copy
import math

import numpy as np
import pandas as pd
import pytest
from conftest import write_yaml
from scipy import special, stats

from boomrisk.cli import main
from boomrisk.physics import glass
from boomrisk.physics.breakage import pane_class
from boomrisk.study.breakage_summary import breakage_aggregates
from boomrisk.study.campaign import campaign_curve, campaign_table, nested_design, pane_campaign_probability
from boomrisk.study.scenario import ScenarioError, validate_config
from boomrisk.study.shards import simulate_shard

PANE = {"name": "p", "share": 1.0, "width_m": 0.9, "height_m": 0.6, "thickness_mm": 3, "type": "annealed",
        "strength": {"model": "weibull", "load_resistance_pa": 2000.0, "shape": 7.0}}


@pytest.fixture
def breakage_config(example_config):
    config = copy.deepcopy(example_config)
    config.update(name="brk", samples=4096)
    config["boom"]["overpressure_psf"] = {"dist": "lognorm", "s": 0.3, "scale": 1.5}
    config["glass"] = {"panes": [{**PANE, "share": 0.6}, {**PANE, "name": "q", "share": 0.4, "thickness_mm": 5,
                                                          "strength": {"model": "plate"}}],
                       "weakened": {"share": 0.02, "strength_factor": 0.3}}
    config["campaigns"] = [{"name": "c", "regions": [{"name": "r", "panes": 1000, "phases": [{"booms": 10}]}]}]
    config["analysis"] = {"campaign_design": {"panes": 64, "booms": 32, "bootstrap": 50}}
    return config


# ------------------------------------------------------------------------------------ physics


@pytest.mark.parametrize("poisson,values", [(0.3, (0.2873, 0.3761, 0.6101, 0.7477, 0.7500)),
                                             (0.22, (0.2696, 0.3596, 0.6017, 0.7476, 0.7500))])
def test_plate_stress_coefficient_matches_the_data_sheet(poisson, values):
    got = [glass.plate_stress_coefficient(r, poisson) for r in (1, 1.2, 2, 5, 50)]
    np.testing.assert_allclose(got, values, atol=1e-4)


def test_plate_frequency_is_the_formula():
    # Independently: omega = pi^2 (1/a^2 + 1/b^2) sqrt(D / (rho h)) (Kirchhoff plate, mode (1, 1)).
    a, b, h = 0.9, 0.6, glass.minimum_thickness(3)
    rigidity = 71.7e9 * h**3 / (12 * (1 - 0.22**2))
    omega = math.pi**2 * (1 / a**2 + 1 / b**2) * math.sqrt(rigidity / (2500 * h))
    assert glass.plate_frequency(a, b, h) == pytest.approx(omega / (2 * math.pi), rel=1e-14)
    assert glass.minimum_thickness(3) == 2.92e-3 and glass.minimum_thickness(22) == 21.44e-3


def test_weibull_strength_at_the_load_resistance_and_its_duration_gain():
    lr, beta = 2000.0, 7.0
    q0 = glass.weibull_scale(lr, 3.0, beta)
    assert abs(math.exp(glass.weibull_log_cdf(lr, q0, beta)) - 0.008) < 1e-12
    # breakage.md 2.2: x1.24 at 0.1 s, x1.43 at 0.01 s (n = 16)
    assert glass.weibull_scale(lr, 0.1, beta) / q0 == pytest.approx(30 ** (1 / 16), rel=1e-14)
    assert round(30 ** (1 / 16), 2) == 1.24 and round(300 ** (1 / 16), 2) == 1.43


@pytest.mark.parametrize("q", [1e-300, 1e-200, 1e-40, 1e-5, 0.3, 3.0, 30.0])
def test_strength_cdfs_keep_their_precision_in_the_tail(q):
    # ln F against its exact expressions: beta ln q (q0 = 1) where F is below double precision, ln(1 - e^-z) else.
    beta = 7.0
    z = q**beta
    exact = beta * math.log(q) if z < 1e-200 else math.log(-math.expm1(-z)) if z > 0 else beta * math.log(q)
    assert glass.weibull_log_cdf(q, 1.0, beta) == pytest.approx(exact, rel=1e-12)
    assert glass.lognormal_log_cdf(q, 1.0, 0.5) == pytest.approx(special.log_ndtr(math.log(q) / 0.5), rel=1e-12)


def test_plate_preset_and_bad_thickness():
    plate = pane_class({**PANE, "strength": {"model": "plate"}})
    h = glass.minimum_thickness(3)
    assert plate.from_plate and plate.load_resistance_pa == pytest.approx(
        23.3e6 * h**2 / (glass.plate_stress_coefficient(1.5) * 0.6**2))
    with pytest.raises(ValueError, match="thickness_mm = 3.5 is not a nominal thickness"):
        pane_class({**PANE, "thickness_mm": 3.5})


# ------------------------------------------------------------------------ the study, exactly


def _lognormal_check(example_config, median_psf, samples=4096):
    """Constant boom and window (one DMF), log-normal p and strength: P_b has a closed form."""
    config = copy.deepcopy(example_config)
    config.update(name="ln", samples=samples, design="random", seed=11)
    config["boom"] = {"s": 2.0, "positive_duration_s": 0.15, "overpressure_psf": {"dist": "lognorm", "s": 0.4,
                                                                                   "scale": median_psf}}
    config["window"] = {"damping": 0.02, "frequency_hz": 15.0}
    config["glass"] = {"panes": [{**PANE, "strength": {"model": "lognormal", "median_pa": 3000.0, "sigma_ln": 0.3,
                                                        "duration_s": 1.0}}], "load_duration": 1.0}
    return validate_config(config)


def test_all_lognormal_closed_form_and_plain_count(tmp_path, example_config):
    import boomrisk as br

    scenario = _lognormal_check(example_config, median_psf=30.0)
    path = tmp_path / "shard.parquet"
    simulate_shard(scenario, 0, path)
    tables, entries = breakage_aggregates(scenario, [path])
    dmf = float(br.dmf(15.0 * math.sqrt(1 - 0.02**2) * 0.15, damping=0.02).total)
    exact = stats.norm.cdf((math.log(30.0 * 47.880 * dmf) - math.log(3000.0)) / math.hypot(0.4, 0.3))
    # One DMF: with p integrated out by quadrature the estimate has no sampling error, only the
    # quadrature's (measured, about 1e-6), which its interval holds.
    p = entries["p_break"]
    assert p["quadrature_error"] < 1e-5 and p["ci_low"] <= exact <= p["ci_high"], (p, exact)
    assert p["p"] == pytest.approx(exact, rel=2 * p["quadrature_error"])
    sampled = entries["p_break_sampled"]  # p sampled: conditional Monte Carlo over p
    standard_error = (sampled["ci_high"] - sampled["p"]) / 1.959964
    assert abs(sampled["p"] - exact) < 3 * standard_error, (sampled, exact)  # random design, n = 4096, P_b 0.35
    plain = entries["p_break_plain"]
    assert plain["k"] >= 100 and plain["ci_low"] <= exact <= plain["ci_high"]
    assert plain["ci_low"] <= sampled["p"] <= plain["ci_high"] and sampled["ci_low"] <= plain["p"] <= sampled["ci_high"]
    # the fragility curve at the scenario's own median equals P_b (the same loads)
    frag = tables["fragility"]
    at = frag[(frag["curve"] == "nominal") & (frag["pane_class"] == "all")]
    row = at.iloc[int(np.argmin(np.abs(at["overpressure_psf"] - 30.0)))]
    assert row["p"] == pytest.approx(p["p"], rel=1e-12)
    fixed = frag[(frag["curve"] == "fixed") & (frag["pane_class"] == "all")].sort_values("overpressure_psf")
    assert np.all(np.diff(fixed["p"]) >= 0) and np.all(np.diff(at.sort_values("overpressure_psf")["p"]) >= 0)


def test_dmf_columns_do_not_change_with_breakage_and_tables_do_not_depend_on_shards(tmp_path, example_config,
                                                                                      breakage_config):
    import pyarrow.parquet as pq

    plain = validate_config({**example_config, "name": "brk", "samples": 4096})
    with_glass = validate_config(breakage_config)
    simulate_shard(plain, 0, tmp_path / "plain.parquet")
    simulate_shard(validate_config({**breakage_config, "shards": 1}), 0, tmp_path / "one.parquet")
    a = pq.read_table(tmp_path / "plain.parquet")
    b = pq.read_table(tmp_path / "one.parquet")
    for name in a.column_names:
        assert a.column(name).equals(b.column(name)), name
    three = validate_config({**breakage_config, "shards": 3})
    paths = [tmp_path / f"three-{k}.parquet" for k in range(3)]
    for k, path in enumerate(paths):
        simulate_shard(three, k, path)
    one_tables, one_entries = breakage_aggregates(with_glass if with_glass.shards == 1 else validate_config(
        {**breakage_config, "shards": 1}), [tmp_path / "one.parquet"])
    three_tables, three_entries = breakage_aggregates(three, paths)
    for name in one_tables:
        pd.testing.assert_frame_equal(one_tables[name], three_tables[name], check_exact=True)
    assert one_entries["p_break"] == three_entries["p_break"]


# -------------------------------------------------------------------------------- campaigns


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


# -------------------------------------------------------------------------------- bad input


def _edit(config, path, value):
    config = copy.deepcopy(config)
    node = config
    for key in path[:-1]:
        node = node[key]
    if value is None:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return config


BAD = [
    (("glass", "panes", 0, "share"), 0.5, "the shares sum to 0.9"),
    (("glass", "panes", 0, "width_m"), -0.9, "glass.panes.0.width_m = -0.9 is outside the allowed range (0, 100]"),
    (("glass", "panes", 0, "thickness_mm"), 0.0, "thickness_mm = 0.0 is outside the allowed range (0, inf)"),
    (("glass", "panes", 0, "thickness_mm"), 7, "thickness_mm = 7 is not a nominal thickness"),
    (("glass", "panes", 0, "type"), "bulletproof", "type = 'bulletproof': must be one of annealed"),
    (("glass", "panes", 0, "strength", "model"), "magic", "model = 'magic': must be one of gfpm, weibull"),
    (("glass", "panes", 0, "strength", "load_resistance_pa"), 0, "load_resistance_pa = 0 is outside the allowed range (0, inf)"),
    (("glass", "panes", 0, "strength", "shape"), -1, "shape = -1 is outside the allowed range (0, inf)"),
    (("glass", "panes", 0, "strength"), {"model": "lognormal", "median_pa": 1e3, "sigma_ln": 0, "duration_s": 1},
     "sigma_ln = 0 is outside the allowed range (0, inf)"),
    (("glass", "panes", 0, "strength"), {"model": "weibull"}, "the weibull model needs load_resistance_pa"),
    (("glass", "panes", 0, "strength"), {"model": "plate", "median_pa": 1.0}, "not a parameter of the plate model"),
    (("glass", "weakened", "share"), 1.5, "weakened.share = 1.5 is outside the allowed range [0, 1]"),
    (("glass", "load_duration"), "sometimes", "load_duration = 'sometimes'"),
    (("boom", "overpressure_pa"), 100.0, "give boom.overpressure_pa or boom.overpressure_psf, not both"),
    (("boom", "overpressure_psf"), {"dist": "norm", "loc": 1.0, "scale": 1.0}, "boom.overpressure_psf: norm reaches -inf, outside the allowed range [0, inf)"),
    (("campaigns", 0, "regions", 0, "phases", 0, "booms"), 0, "booms = 0 is outside the allowed range [1, 1e+09]"),
    (("campaigns", 0, "regions", 0, "phases", 0, "booms"), 2.5, "booms = 2.5: must be a whole number"),
    (("campaigns", 0, "regions", 0, "phases", 0, "overpressure_psf"), {"value": 2.0}, "give one of"),
    (("window", "frequency_factor"), {"value": 1.1}, "with window.frequency_hz given it has no effect"),
    (("analysis", "campaign_design"), {"panes": 100}, "campaign_design.panes = 100 must be a power of two"),
]


@pytest.mark.parametrize("path,value,message", BAD, ids=[m[:40] for _, _, m in BAD])
def test_bad_breakage_input_names_the_field(tmp_path, capsys, breakage_config, path, value, message):
    config = _edit(breakage_config, path, value)
    if path[0] == "campaigns" and "overpressure_psf" in path:
        config["campaigns"][0]["regions"][0]["phases"][0]["overpressure_scale"] = 2.0
    scenario = write_yaml(tmp_path / "s.yaml", config)
    assert main(["simulate", str(scenario), "--shard", "0", "-o", str(tmp_path / "x.parquet")]) == 2
    err = capsys.readouterr().err
    assert message in err, err
    assert err.count("\n") == 1 and sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml"]


@pytest.mark.parametrize("change,message", [
    (lambda c: c.pop("glass"), "boom.overpressure_psf needs a glass: section"),
    (lambda c: c["boom"].pop("overpressure_psf"), "glass: needs boom.overpressure_pa or boom.overpressure_psf"),
    (lambda c: c.update(nu_grid={"start": 0.1, "stop": 2, "num": 5}) or c["boom"].pop("positive_duration_s")
     or c["window"].pop("frequency_hz"), "glass: is for population mode"),
])
def test_glass_and_overpressure_come_together(breakage_config, change, message):
    config = copy.deepcopy(breakage_config)
    change(config)
    if "glass" not in config:
        config.pop("campaigns")
    with pytest.raises(ScenarioError, match=message):
        validate_config(config)


@pytest.mark.parametrize("kw,nu", [(dict(s=1.8, r=0.05, damping=0.02), 1.5), (dict(s=2.0, damping=0.01), 0.45),
                                   (dict(s=2.2, r=0.1, u=0.1, delay=1.5, amp=0.7, damping=0.05), 3.0)])
def test_equivalent_duration_against_a_dense_trapezoid(kw, nu):
    # t_eq = int (|X| / X_max)^16 dt: the kernel (Gauss-Legendre, pruned pieces, exact geometric free decay)
    # against the trapezoid rule on 4000 points per period of the exact history, run until the free
    # decay has fallen below 1e-13 of its start. Tolerance 1e-6 relative (measured: 5e-12 to 3e-10).
    import boomrisk as br
    from boomrisk.physics.response import equivalent_duration
    from boomrisk.physics.signatures import n_wave

    sig = n_wave(**{k: v for k, v in kw.items() if k != "damping"})
    period = 2 * np.pi / (2 * np.pi * nu / (1 + kw.get("r", 0.0)))
    decay = 30.0 / (16 * kw["damping"] * 2 * np.pi / period)  # 16 alpha t = 30
    t = np.linspace(sig.times[0], sig.end_time + decay, int((sig.end_time + decay) / period * 4000))
    x = br.response_history(sig, nu, kw["damping"], t)
    reference = np.trapezoid((np.abs(x) / br.dmf(nu, **kw).total) ** 16, t)
    assert equivalent_duration(nu, **kw) == pytest.approx(reference, rel=1e-6)
    with pytest.raises(Exception, match="infinite"):
        equivalent_duration(nu, **{**kw, "damping": 0.0})


def test_equivalent_load_duration_in_a_study(tmp_path, breakage_config):
    config = copy.deepcopy(breakage_config)
    config["glass"]["load_duration"] = "equivalent"
    scenario = validate_config(config)
    simulate_shard(scenario, 0, tmp_path / "s.parquet")
    rows = pd.read_parquet(tmp_path / "s.parquet")
    assert np.all(rows["load_duration_s"] > 0) and np.all(rows["load_duration_s"] < rows["positive_duration_s"] * 10)
    assert rows["load_duration_s"].median() < rows["positive_duration_s"].median()  # shorter than tau', as stated
    config["window"]["damping"] = {"dist": "uniform", "loc": 0.0, "scale": 0.05}
    with pytest.raises(ScenarioError, match="needs window.damping >= 0.001"):
        validate_config(config)


def test_p_b_flag_prints_what_it_compares(tmp_path, example_config):
    # The flag compares the effective sample size per replicate (the t-interval holds when each replicate mean
    # is near-normal) with analysis.min_effective_samples; it printed the total beside "(< 100)" ("645.8 (< 100)").
    import re

    config = copy.deepcopy(example_config)
    config.update(name="flagged", samples=1024, design="sobol", seed=11)  # 16 replicates of 64
    config["boom"] = {"s": 2.0, "positive_duration_s": 0.15,
                      "overpressure_psf": {"dist": "lognorm", "s": 0.3, "scale": 1.5}}
    config["window"] = {"damping": 0.02, "frequency_hz": 15.0}
    small = {"name": "small-3mm", "share": 0.5, "width_m": 0.9, "height_m": 0.6, "thickness_mm": 3, "type": "annealed"}
    config["glass"] = {"panes": [small, {**small, "name": "picture-6mm", "width_m": 2.4, "height_m": 1.5,
                                         "thickness_mm": 6}]}
    scenario = validate_config(config)
    simulate_shard(scenario, 0, tmp_path / "s.parquet")
    _, entries = breakage_aggregates(scenario, [tmp_path / "s.parquet"])
    p_b, minimum = entries["p_break"], scenario.analysis.min_effective_samples
    per_replicate = p_b["effective_n"] / scenario.replicates
    assert p_b["flagged"] and per_replicate < minimum <= p_b["effective_n"]  # the case the message misread
    (warning,) = [w for w in entries["warnings"] if w.startswith("P_b's effective sample size")]
    printed = re.search(r"is ([0-9.]+) per replicate \(([0-9.]+) over all 16 replicates\), below "
                        r"analysis.min_effective_samples = 100", warning)
    assert printed, warning
    assert float(printed[1]) == pytest.approx(per_replicate, abs=0.05) and float(printed[1]) < minimum
    assert float(printed[2]) == pytest.approx(p_b["effective_n"], abs=0.05)
