"""YAML as scenario files use it (boomrisk.study.yaml_loader): merge keys, YAML 1.2's floats, the canonical
scenario.json read back."""

import pytest

from boomrisk.cli import main
from boomrisk.study.scenario import load_scenario, validate_config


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
