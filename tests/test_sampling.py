"""Designs: marginals against their distributions (KS), stratification, shard invariance."""

import numpy as np
import pandas as pd
import pytest
from scipy import stats
from scipy.stats import qmc

from boomrisk.study.designs import BLOCK, unit_design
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


@pytest.mark.parametrize("design", ["random", "lhs", "sobol"])
def test_design_is_independent_of_sharding(design):
    n, d = 2 * BLOCK + 4096, 5  # spans three random blocks
    if design == "sobol":
        n = 2**15
    whole = unit_design(design, 12345, n, d, 0, n)
    cuts = [0, 1, 1000, 8191, 8192, 20000, n]
    pieces = np.concatenate([unit_design(design, 12345, n, d, a, b) for a, b in zip(cuts[:-1], cuts[1:])])
    assert np.array_equal(whole, pieces)


def test_sobol_slices_equal_the_scrambled_sequence():
    engine = qmc.Sobol(3, scramble=True, rng=np.random.default_rng(np.random.SeedSequence(7, spawn_key=(3,))))
    assert np.array_equal(unit_design("sobol", 7, 1024, 3, 0, 1024), np.clip(engine.random(1024), 2**-53, 1 - 2**-53))


def test_lhs_has_one_point_per_stratum():
    n = 5000
    u = unit_design("lhs", 99, n, 4, 0, n)
    for j in range(4):
        assert np.array_equal(np.sort(np.floor(u[:, j] * n)), np.arange(n))


def test_shard_tables_concatenate_to_the_one_design(example_config):
    import pandas as pd

    one = pd.DataFrame(sample_shard(scenario(example_config, "lhs", 3200, shards=1), 0))
    parts = scenario(example_config, "lhs", 3200, shards=7)
    many = pd.concat([pd.DataFrame(sample_shard(parts, k)) for k in range(7)], ignore_index=True)
    pd.testing.assert_frame_equal(one, many, check_exact=True)


@pytest.mark.parametrize("design", ["lhs", "sobol"])
def test_replicates_are_independent_designs_whatever_the_cuts(design):
    n, d, r = 2**14, 4, 16
    m = n // r
    whole = unit_design(design, 5, n, d, 0, n, replicates=r)
    cuts = [0, 1, 1000, m, m + 3, 5 * m - 1, 9000, n]
    pieces = np.concatenate([unit_design(design, 5, n, d, a, b, replicates=r) for a, b in zip(cuts[:-1], cuts[1:])])
    assert np.array_equal(whole, pieces)
    blocks = whole.reshape(r, m, d)
    if design == "lhs":  # each replicate is a Latin hypercube of m points of its own
        for k in range(r):
            assert np.array_equal(np.sort(np.floor(blocks[k] * m), axis=0), np.tile(np.arange(m)[:, None], (1, d)))
    else:  # each replicate is a whole scrambled Sobol design: its first m points fill each 1/m stratum once
        for k in (0, 7, 15):
            assert np.array_equal(np.sort(np.floor(blocks[k] * m), axis=0), np.tile(np.arange(m)[:, None], (1, d)))
    # different scrambles: no two replicates share a point
    assert not np.array_equal(blocks[0], blocks[1])
    # one replicate is version 1's design of its own seed tag only when R = 1
    assert np.array_equal(unit_design(design, 5, n, d, 0, n, replicates=1), unit_design(design, 5, n, d, 0, n))


def test_replicate_means_are_independent():
    # 64 replicates of a smooth integrand: their means scatter like independent draws (the
    # lag-1 correlation of consecutive replicate means is within 4 / sqrt(64) of 0).
    n, r = 2**16, 64
    u = unit_design("sobol", 9, n, 3, 0, n, replicates=r)
    f = np.exp(u.sum(axis=1))
    means = f.reshape(r, -1).mean(axis=1)
    c = np.corrcoef(means[:-1], means[1:])[0, 1]
    assert abs(c) < 4 / np.sqrt(r)
    assert np.std(means) > 0
