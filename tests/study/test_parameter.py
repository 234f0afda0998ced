"""Truncated distributions (boomrisk.study.parameter): draws against a brute-force truncated normal, and an
upper-tail truncation drawn finite by the design."""

import pytest

from boomrisk.study.scenario import validate_config


def _truncated_normal_quantile(u, a, b):
    """Brute force: bisection for x in [a, b] with P(a < Z <= x) = u P(a < Z < b) (Z standard normal), each
    probability summed from normal tail areas (no inverse function), the upper one solved where u > 1/2."""
    from scipy.special import ndtr

    def between(lo, hi):  # P(lo < Z < hi) from tail areas, exact in both tails
        if lo >= 0:
            return ndtr(-lo) - ndtr(-hi)
        if hi <= 0:
            return ndtr(hi) - ndtr(lo)
        return (0.5 - ndtr(lo)) + (0.5 - ndtr(-hi))

    total = between(a, b)
    lo, hi = a, b
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        below = between(a, mid) < u * total if u <= 0.5 else between(mid, b) > (1.0 - u) * total
        lo, hi = (mid, hi) if below else (lo, mid)
    return 0.5 * (lo + hi)


@pytest.mark.parametrize("bounds", [(0.075, 0.5), (-0.5, -0.075), (0.36, 0.5), (-0.5, -0.36), (0.3, 0.35), (0.0, 0.5),
                                    (-0.5, 0.0), (-0.02, 0.5), (-0.5, 0.02), (0.01, 0.02)])
def test_truncation_draws_agree_with_a_brute_force_truncated_normal(bounds):
    # The upper-tail interval (0.075, 0.5) drew inf (the CDF is 1 - 3e-14 there, 1 at 0.5); its mirror worked.
    import numpy as np
    from scipy import stats

    from boomrisk.study.parameter import parse_parameter

    scale = 0.01
    parameter = parse_parameter("flight.lateral_offset_m", {"dist": "norm", "loc": 0.0, "scale": scale,
                                                       "bounds": list(bounds)})
    u = np.array([2.0**-53, 1e-12, 1e-6, 0.01, 0.25, 0.5, 0.75, 0.99, 1 - 1e-6, 1 - 1e-12, 1 - 2.0**-53])
    a, b = bounds[0] / scale, bounds[1] / scale
    reference = scale * np.array([_truncated_normal_quantile(x, a, b) for x in u])
    drawn = parameter.ppf(u)
    assert np.all(np.isfinite(drawn)) and np.all((drawn >= bounds[0]) & (drawn <= bounds[1]))
    np.testing.assert_allclose(drawn, reference, rtol=1e-12, atol=1e-15 * scale)
    np.testing.assert_allclose(parameter.isf(1.0 - u[3:-3]), reference[3:-3], rtol=1e-12, atol=1e-15 * scale)
    if a >= 0 or b <= 0:  # both bounds in one tail: scipy's truncnorm inverts these on the side with precision too
        np.testing.assert_allclose(drawn, stats.truncnorm(a, b, scale=scale).ppf(u), rtol=1e-12, atol=1e-15 * scale)


def test_an_upper_tail_truncation_is_drawn_finite_by_the_design(example_config):
    import numpy as np

    from boomrisk.study.sampling import sample_shard

    example_config.update(samples=1024, design="random")
    example_config["boom"]["r"] = {"dist": "norm", "loc": 0.0, "scale": 0.01, "bounds": [0.075, 0.5]}
    scenario = validate_config(example_config)
    assert scenario.parameters["boom.r"].attainable()[1] == pytest.approx(0.11354, rel=1e-4)
    r = sample_shard(scenario, 0)["r"]
    assert np.all(np.isfinite(r)) and r.min() >= 0.075 and r.max() < 0.12
