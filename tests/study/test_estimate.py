"""The estimate record (boomrisk.study.estimate): the target and the samples it needs, the round trip through its
dict, the derived relative half-width."""

import dataclasses
import math

import pytest

from boomrisk.study.estimate import Estimate, Interval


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
