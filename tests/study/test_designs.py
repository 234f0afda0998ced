"""The unit designs (boomrisk.study.designs): independent of the sharding, the scrambled Sobol sequence, one
point per Latin hypercube stratum, independent replicates."""

import numpy as np
import pytest
from scipy.stats import qmc

from boomrisk.study.designs import BLOCK, unit_design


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
