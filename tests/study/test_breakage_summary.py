"""The study's breakage statistics (boomrisk.study.breakage_summary): P_b against closed forms, its tables
independent of the shards, the effective-sample-size flag, intervals inside [0, 1].

Tolerances: Monte Carlo estimates within 3 of their own standard errors, or their stated interval, at the stated
design and sample size.
"""

import copy
import math

import numpy as np
import pandas as pd
import pytest
from helpers import PANE
from scipy import stats

from boomrisk.study.breakage_summary import breakage_aggregates
from boomrisk.study.scenario import validate_config
from boomrisk.study.shards import simulate_shard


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
