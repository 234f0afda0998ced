"""Mean estimates (boomrisk.study.fragility.mean_estimate): truncated to [0, 1] without changing their coverage
(brute force)."""

import math

import numpy as np
import pytest
from scipy import special, stats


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


def test_strength_tables_are_kept_across_calls_that_share_the_law(breakage_config, monkeypatch):
    # fragility_table's strength_tables: a user model's table depends on its model, shape and the overpressure's
    # law only, so that a second call with another weakened share builds none (and uses the share); another
    # overpressure law builds its own. (Each build takes about a second.)
    import dataclasses

    import boomrisk.physics.quadrature as quadrature
    from boomrisk.study.fragility import fragility_table
    from boomrisk.study.scenario import validate_config
    from boomrisk.study.sections import Fragility

    scenario = validate_config(breakage_config)
    analysis = dataclasses.replace(scenario.analysis, fragility=Fragility(1.0, 2.0, 2, ()))  # two points suffice
    rng = np.random.default_rng(5)
    data = {"dmf": rng.uniform(1.0, 2.0, 600), "load_duration_s": rng.uniform(0.1, 0.2, 600),
            "pane_class": rng.integers(0, 2, 600)}
    built = []
    original = quadrature.strength_integral
    monkeypatch.setattr(quadrature, "strength_integral", lambda *a, **k: built.append(a) or original(*a, **k))
    kept = {}
    args = (data, scenario.panes)
    first = fragility_table(*args, scenario.weakened, scenario.overpressure, analysis, strength_tables=kept)
    assert len(built) == len(kept) == 1  # a Weibull class and the plate preset: both of shape 7, one table
    weaker = dataclasses.replace(scenario.weakened, share=0.1)
    table = fragility_table(*args, weaker, scenario.overpressure, analysis, strength_tables=kept)
    assert len(built) == 1 and not np.allclose(first["p"], table["p"])
    wider = validate_config({**breakage_config, "boom": {**breakage_config["boom"], "overpressure_psf": {
        "dist": "lognorm", "s": 0.4, "scale": 1.5}}})
    fragility_table(*args, weaker, wider.overpressure, analysis, strength_tables=kept)
    assert len(built) == 2 and len(kept) == 2
