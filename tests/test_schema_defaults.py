"""The defaults the schema states (and the docs' key table shows) are the ones the code fills in (issue 19.3)."""

import copy

import pytest

from boomrisk.study.scenario import validate_config
from boomrisk.study.schema import scenario_schema


def _defaults(properties, prefix=""):
    """(path, default) of every key of the schema with a default; ``[]`` marks the items of a list."""
    for key, spec in properties.items():
        path = prefix + key
        if "default" in spec:
            yield path, spec["default"]
        if spec.get("type") == "object" and "properties" in spec:
            yield from _defaults(spec["properties"], path + ".")
        if spec.get("type") == "array" and "properties" in spec.get("items", {}):
            yield from _defaults(spec["items"]["properties"], path + "[].")


def _values(config, path):
    """The values at ``path`` in a filled-in config (one per list item for ``[]``)."""
    nodes = [config]
    for part in path.split("."):
        many = part.endswith("[]")
        key = part[:-2] if many else part
        nodes = [n[key] for n in nodes if isinstance(n, dict) and key in n]
        if many:
            nodes = [item for n in nodes for item in n]
    return nodes


#: Defaults the code reads where it uses the key, rather than filling them into the scenario: the value it reads.
READ_AT_USE = {
    "nu_grid.spacing": "linear",  # Scenario.nu_grid: grid.get("spacing", "linear")
    "campaigns[].one_at_a_time": False,  # campaign.write_campaigns: c.get("one_at_a_time", False)
    "campaigns[].common_variance_share": None,  # campaign_prediction.COMMON_VARIANCE_SHARE (below)
}


def _configs(example_config):
    """Scenarios of each kind (breakage with a campaign and sensitivity, spectrum, flight), as written, without
    the keys that have defaults."""
    base = copy.deepcopy(example_config)
    base.pop("design", None)
    base.pop("shards", None)
    breakage = copy.deepcopy(base)
    breakage["boom"]["overpressure_psf"] = {"dist": "lognorm", "s": 0.3, "scale": 1.5}
    breakage["glass"] = {"panes": [{"name": "p", "share": 1.0, "width_m": 1.2, "height_m": 0.9, "thickness_mm": 4,
                                    "type": "annealed"}]}
    breakage["campaigns"] = [{"name": "c", "regions": [{"name": "r", "panes": 10, "phases": [{"booms": 2}]}]}]
    breakage["analysis"] = {"sensitivity": {"n": 64}}
    spectrum = copy.deepcopy(base)
    spectrum["boom"].pop("positive_duration_s", None)
    spectrum["window"].pop("frequency_hz", None)
    spectrum["nu_grid"] = {"start": 0.1, "stop": 2.0, "num": 8}
    flight = copy.deepcopy(base)
    flight["boom"].pop("positive_duration_s", None)
    flight["flight"] = {"mach": 1.4, "altitude_m": 12000, "aircraft": {"length_m": 17, "weight_kg": 15000,
                                                                        "class": "large-fighter"}}
    return [breakage, spectrum, flight]


@pytest.mark.parametrize("path, default", list(_defaults(scenario_schema()["properties"])))
def test_the_code_fills_in_the_schemas_default(example_config, path, default):
    if path in READ_AT_USE:
        from boomrisk.study.campaign_prediction import COMMON_VARIANCE_SHARE

        read = COMMON_VARIANCE_SHARE if path == "campaigns[].common_variance_share" else READ_AT_USE[path]
        assert read == default, (path, default, read)
        return
    configs = _configs(example_config)
    assert not any(_values(c, path) for c in configs), f"{path}: the test's scenarios should leave it out"
    values = [v for c in configs for v in _values(validate_config(c).config, path)]
    assert values, f"{path}: no scenario of the test has it once validated (the code fills in no default)"
    assert all(v == default for v in values), (path, default, values)
