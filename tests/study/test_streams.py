"""No two seed streams of a study share a spawn key (issue 19: the campaign bootstrap's key (2, 99) was the Latin
hypercube jitter key of the study's block 99, so an LHS study with campaigns above 811,008 samples drew
correlated numbers)."""

from itertools import combinations

import numpy as np
import pytest

from boomrisk.study import designs, streams


def _can_be_equal(a, b) -> bool:
    """Whether a key of pattern ``a`` can equal one of pattern ``b`` (fixed leading entries, then any numbers)."""
    (fixed_a, free_a), (fixed_b, free_b) = a, b
    if len(fixed_a) + free_a != len(fixed_b) + free_b:
        return False
    return all(x == y for x, y in zip(fixed_a, fixed_b))


def _collisions(patterns):
    return [(p[0], q[0]) for p, q in combinations(patterns, 2) if _can_be_equal(p[1:], q[1:])]


@pytest.mark.parametrize("design", ["random", "lhs", "sobol"])
def test_no_two_keys_a_scenario_can_use_are_equal(design):
    assert not _collisions(streams.key_patterns(design))


def test_the_check_finds_the_old_collision():
    # The check can fail: the campaign bootstrap's old key against the study's LHS jitter blocks.
    old = streams.key_patterns("lhs") + [("campaign bootstrap, before", (2, 99), 0)]
    assert ("study design: a Latin hypercube block's jitter (its block number)", "campaign bootstrap, before") \
        in _collisions(old)


def test_the_designs_draw_with_the_registered_keys(monkeypatch):
    # Every key unit_design asks numpy for is one of its stream's registered patterns.
    seen = []
    original = np.random.SeedSequence

    def recording(seed, spawn_key=()):
        seen.append(tuple(spawn_key))
        return original(seed, spawn_key=spawn_key)

    monkeypatch.setattr(designs.np.random, "SeedSequence", recording)
    for design in ("random", "lhs", "sobol"):
        for replicates in (1, 4):
            for stream in (streams.STUDY, streams.BREAKAGE):
                seen.clear()
                designs.unit_design(design, 7, 64, 3, 0, 64, stream, replicates)
                patterns = [p for p in streams.key_patterns(design) if p[0].startswith(
                    "study design" if stream == streams.STUDY else "breakage design")]
                for key in seen:
                    assert any(len(key) == len(fixed) + free and key[:len(fixed)] == fixed
                               for _, fixed, free in patterns), (design, replicates, stream, key)
                assert seen
