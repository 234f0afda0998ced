"""Scenario validation: every invalid scenario is refused with a message naming the field."""

import pytest
from conftest import EXAMPLE, write_yaml

from boomrisk.cli import main
from boomrisk.study.scenario import ScenarioError, load_scenario, validate_config


def test_the_example_validates_as_written():
    scenario = load_scenario(EXAMPLE)
    assert scenario.mode == "population"
    assert scenario.samples == 262144 and scenario.shards == 1 and scenario.design == "sobol"
    assert scenario.parameters["boom.u"].probability == 0.3
    lo, hi = scenario.parameters["window.damping"].support()
    assert (lo, hi) == pytest.approx((0.005, 0.10))


def test_hash_ignores_the_shard_count(example_config):
    a = validate_config(example_config)
    example_config["shards"] = 3
    b = validate_config(example_config)
    assert a.sha256() == b.sha256()
    example_config["seed"] += 1
    assert validate_config(example_config).sha256() != a.sha256()


def edit(config, path, value):
    *parents, last = path
    node = config
    for key in parents:
        node = node[key]
    if value is DELETE:
        del node[last]
    else:
        node[last] = value
    return config


DELETE = object()

BAD = [
    (("boom", "s", "dist"), "fancy", "boom.s.dist: 'fancy' is not a scipy.stats continuous distribution"),
    (("boom", "s", "cc"), 0.5, "boom.s.cc: not a parameter of triang"),
    (("boom", "s", "c"), DELETE, "boom.s: triang needs its shape parameter(s) c"),
    (("boom", "x"), {"value": 1}, "boom.x: unknown key (allowed here: amp, delay, h, overpressure_pa, overpressure_psf, positive_duration_s, r, s, u)"),
    (("window", "damping", "bounds"), [0.1, 0.05], "window.damping.bounds: need low < high"),
    (("window", "damping", "bounds"), [0.05, 1.5], "window.damping: lognorm reaches 1.5, outside the allowed range [0, 0.99]"),
    (("window", "damping"), {"dist": "uniform", "loc": 0.5, "scale": 1.0}, "window.damping: uniform reaches 1.5, outside the allowed range [0, 0.99]"),
    (("boom", "s"), {"dist": "norm", "loc": 2.0, "scale": 0.2}, "boom.s: norm reaches -inf, outside the allowed range [1, 1000]"),
    (("boom", "u", "probability"), 1.5, "boom.u.probability = 1.5 is outside the allowed range [0, 1]"),
    (("boom", "s", "probability"), 0.5, "boom.s.probability: only the optional effects"),
    (("boom", "h"), {"value": 2.0}, "boom.h.value = 2 is outside the allowed range [0, 1]"),
    (("samples",), 1000, "samples = 1000 must be a power of two for design: sobol"),
    (("design",), "halton", "design = 'halton': must be one of random, lhs, sobol"),
    (("envelope",), "config/envelopes/missing.csv", "envelope: envelope file not found"),
    (("window", "frequency_hz"), DELETE, "window.frequency_hz is required (population mode)"),
    (("shards",), 0, "shards = 0 is outside the allowed range [1, 100000]"),
    (("seed",), -1, "seed = -1 is outside the allowed range [0, 9223372036854775807]"),
]


@pytest.mark.parametrize("path,value,message", BAD, ids=[m.split(":")[0] + f"-{i}" for i, (_, _, m) in enumerate(BAD)])
def test_invalid_scenarios_name_the_field(example_config, path, value, message):
    with pytest.raises(ScenarioError) as info:
        validate_config(edit(example_config, path, value))
    assert message in str(info.value)


def test_spectrum_mode_refuses_population_fields(example_config):
    example_config["nu_grid"] = {"start": 0.1, "stop": 2.0, "num": 10}
    with pytest.raises(ScenarioError, match="boom.positive_duration_s: not used with nu_grid"):
        validate_config(example_config)
    del example_config["boom"]["positive_duration_s"], example_config["window"]["frequency_hz"]
    scenario = validate_config(example_config)
    assert scenario.mode == "spectrum" and scenario.nu_grid.size == 10


def test_cli_validate(tmp_path, capsys, example_config):
    assert main(["validate", str(EXAMPLE)]) == 0
    assert "valid" in capsys.readouterr().out
    bad = write_yaml(tmp_path / "bad.yaml", edit(example_config, ("boom", "u", "probability"), -0.2))
    assert main(["validate", str(bad)]) == 2
    assert "boom.u.probability = -0.2 is outside the allowed range [0, 1]" in capsys.readouterr().err
    (tmp_path / "broken.yaml").write_text("name: [unclosed")
    assert main(["validate", str(tmp_path / "broken.yaml")]) == 2
    assert "not valid YAML" in capsys.readouterr().err


# ------------------------------------------------------------------- YAML as scenario files use it


def _scenario_text(tmp_path, text):
    path = tmp_path / "s.yaml"
    path.write_text(text)
    return path


TINY = """\
name: tiny
samples: 1024
seed: 1
envelope: config/envelopes/crocker_hudson_1969_fig20.csv
"""


def test_yaml_merge_keys_work(tmp_path):
    # A mapping merged in (<<:), a key beside it overriding the merged one, and a merged mapping that
    # overrides its own merge (PyYAML's flattening gave that one the overridden value).
    text = """\
defaults: &defaults {damping: 0.02, frequency_hz: 15.0}
stiff: &stiff {<<: *defaults, frequency_hz: 30.0}
window: {<<: *stiff, damping: 0.03}
"""
    import yaml

    from boomrisk.study.yaml_loader import ScenarioLoader

    config = yaml.load(text, Loader=ScenarioLoader)
    assert config["window"] == {"damping": 0.03, "frequency_hz": 30.0}
    assert config["stiff"] == {"damping": 0.02, "frequency_hz": 30.0}
    inline = TINY + "boom: {positive_duration_s: 0.15}\nwindow: {<<: {damping: 0.02}, frequency_hz: 15.0}\n"
    scenario = load_scenario(_scenario_text(tmp_path, inline))
    assert scenario.parameters["window.damping"].value == 0.02
    assert scenario.parameters["window.frequency_hz"].value == 15.0


@pytest.mark.parametrize("text,message", [
    ("window: {<<: {damping: 0.02, damping: 0.03}, frequency_hz: 15.0}\n", "key 'damping' appears twice"),
    ("window: &w {damping: 0.02, <<: *w}\n", "a mapping merges itself"),
    ("window: {<<: 0.02}\n", "expected a mapping or list of mappings for merging"),
])
def test_yaml_merge_keys_refused_where_wrong(tmp_path, capsys, text, message):
    assert main(["validate", str(_scenario_text(tmp_path, TINY + "boom: {positive_duration_s: 0.15}\n" + text))]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err


def test_yaml_1_2_floats_are_numbers(tmp_path):
    # YAML 1.1 (PyYAML) reads 2e-2 and 1e-1 (no decimal point) and 1.5e1 (no exponent sign) as text.
    text = TINY + """\
boom:
  positive_duration_s: {dist: lognorm, s: 1e-1, scale: 1.5e-1}
window: {damping: 2e-2, frequency_hz: 1.5e1}
"""
    scenario = load_scenario(_scenario_text(tmp_path, text))
    assert scenario.parameters["window.damping"].value == 0.02
    assert scenario.parameters["window.frequency_hz"].value == 15.0
    assert scenario.config["boom"]["positive_duration_s"] == {"dist": "lognorm", "s": 0.1, "scale": 0.15}
    assert scenario.samples == 1024 and isinstance(scenario.samples, int) and isinstance(scenario.seed, int)


def test_canonical_scenario_json_reads_back_small_numbers(tmp_path, example_config):
    # JSON writes 0.00001 as 1e-05, which YAML 1.1 read back as text: the jobs then refused the study.
    example_config["boom"]["r"] = {"dist": "uniform", "loc": 0.0, "scale": 0.00001}
    scenario = validate_config(example_config)
    scenario.write_json(tmp_path / "scenario.json")
    assert '"scale": 1e-05' in (tmp_path / "scenario.json").read_text()
    again = load_scenario(tmp_path / "scenario.json")
    assert again.config == scenario.config and again.sha256() == scenario.sha256()


# ------------------------------------------------------------------------ truncated distributions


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
