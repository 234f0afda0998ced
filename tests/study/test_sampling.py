"""Sampling (boomrisk.study.sampling): marginals against their distributions (KS), nu, shard invariance, and a
flight's boom on the samples."""

import numpy as np
import pandas as pd
import pytest
from helpers import _flight_config
from scipy import stats

from boomrisk.physics.flight import WEIGHT_KG_TO_N, carlson_boom, carpet_half_widths
from boomrisk.study.sampling import sample_shard
from boomrisk.study.scenario import validate_config


def scenario(config, design, samples, shards=1):
    config = dict(config, design=design, samples=samples, shards=shards)
    return validate_config(config)


def truncated_cdf(parameter):
    lo, hi = parameter.cdf_range
    return lambda x: (parameter.dist.cdf(x) - lo) / (hi - lo)


@pytest.mark.parametrize("design,samples,threshold", [("random", 20000, 0.001), ("lhs", 20000, None),
                                                      ("sobol", 16384, None)])
def test_marginals_follow_their_distributions(example_config, design, samples, threshold):
    sc = scenario(example_config, design, samples)
    table = pd.DataFrame(sample_shard(sc, 0))
    for field, column in (("boom.s", "s"), ("window.damping", "damping"), ("window.frequency_hz", "frequency_hz"),
                          ("boom.positive_duration_s", "positive_duration_s"), ("boom.amp", "amp")):
        result = stats.kstest(table[column], truncated_cdf(sc.parameters[field]))
        if threshold is None:
            # Stratified designs: the empirical CDF is far closer than iid sampling's ~1/sqrt(n).
            assert result.statistic < 2.0 / samples**0.75, (field, result.statistic)
        else:
            assert result.pvalue > threshold, (field, result.pvalue)
    # Optional effects: present with their probability (binomial 5-sigma band), absent as u = 0 / no delay.
    for column, p in (("peaked", 0.3), ("repeated", 0.05)):
        rate = table[column].mean()
        assert abs(rate - p) < 5 * np.sqrt(p * (1 - p) / samples), (column, rate)
    assert np.all(table.loc[~table["peaked"], "u"] == 0)
    assert np.all(np.isnan(table.loc[~table["repeated"], "delay"]))
    present = table.loc[table["peaked"], "u"]
    assert stats.kstest(present, stats.uniform(0.05, 0.15).cdf).pvalue > 1e-4 or threshold is None


def test_nu_is_damped_frequency_times_positive_duration(example_config):
    table = pd.DataFrame(sample_shard(scenario(example_config, "random", 1000), 0))
    expected = table["frequency_hz"] * np.sqrt(1 - table["damping"] ** 2) * table["positive_duration_s"]
    assert np.array_equal(table["nu"], expected)


def test_shard_tables_concatenate_to_the_one_design(example_config):
    import pandas as pd

    one = pd.DataFrame(sample_shard(scenario(example_config, "lhs", 3200, shards=1), 0))
    parts = scenario(example_config, "lhs", 3200, shards=7)
    many = pd.concat([pd.DataFrame(sample_shard(parts, k)) for k in range(7)], ignore_index=True)
    pd.testing.assert_frame_equal(one, many, check_exact=True)


def test_flight_fills_overpressure_and_positive_phase(example_config, tmp_path):
    import pandas as pd

    from boomrisk.study.breakage_summary import breakage_aggregates
    from boomrisk.study.scenario import validate_config
    from boomrisk.study.shards import simulate_shard

    config = _flight_config(example_config, lateral_offset_m={"dist": "uniform", "loc": -13000, "scale": 26000})
    scenario = validate_config(config)
    simulate_shard(scenario, 0, tmp_path / "s.parquet")
    t = pd.read_parquet(tmp_path / "s.parquet")
    expected = (1 + t["r"]) * t["boom_duration_s"] * t["duration_scatter"] / (t["s"] + 2 * t["r"])
    np.testing.assert_allclose(t["positive_duration_s"], expected, rtol=1e-15)
    np.testing.assert_allclose(t["overpressure_pa"], t["overpressure_nominal_pa"] * t["overpressure_scatter"],
                               rtol=1e-15)
    one = carlson_boom(1.4, 9754.0, 17.1, 15000 * WEIGHT_KG_TO_N, "large-fighter",
                       lateral_offset_m=t["lateral_offset_m"].to_numpy(), reflection_factor=1.9)
    np.testing.assert_allclose(t["boom_duration_s"], one.duration_s, rtol=1e-15)
    silent = ~t["boom_heard"]
    _, cutoff = carpet_half_widths(1.4, 9754.0)
    assert silent.any() and np.all(np.abs(t.loc[silent, "lateral_offset_m"]) >= cutoff * 0.999)
    assert not t.loc[silent, "exceeds"].any() and (t.loc[silent, "p_break"] == 0).all()
    _, entries = breakage_aggregates(scenario, [tmp_path / "s.parquet"])
    share = entries["p_break_per_boom_heard"]["heard_share"]
    assert share == pytest.approx(1 - silent.mean())
    assert entries["p_break"]["p"] == pytest.approx(entries["p_break_per_boom_heard"]["p"] * share, rel=1e-6)


def test_carpet_offsets_stay_on_the_charted_carpet(example_config, tmp_path):
    import pandas as pd

    from boomrisk.study.scenario import validate_config
    from boomrisk.study.shards import simulate_shard

    scenario = validate_config(_flight_config(example_config))  # lateral_offset_m: carpet (the default)
    simulate_shard(scenario, 0, tmp_path / "s.parquet")
    t = pd.read_parquet(tmp_path / "s.parquet")
    valid, _ = carpet_half_widths(1.4, 9754.0)
    assert np.abs(t["lateral_offset_m"]).max() <= valid and (t["boom_flags"] == 0).all() and t["boom_heard"].all()
    assert t["lateral_offset_m"].min() < -0.9 * valid and t["lateral_offset_m"].max() > 0.9 * valid
