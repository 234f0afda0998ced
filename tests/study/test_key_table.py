"""The scenario-key table (boomrisk.study.key_table): generated from the schema, current in config/README.md, and
stating the defaults and domains validation applies (issue 19.3)."""

import copy
import math

import pytest
from conftest import REPO

from boomrisk.study.key_table import BEGIN, END, key_rows, key_table, main, replace_generated
from boomrisk.study.scenario import ScenarioError, validate_config


def test_config_readme_holds_the_current_table():
    text = (REPO / "config/README.md").read_text()
    assert replace_generated(text, key_table()) == text, "config/README.md is stale: run `make config-readme`"


def test_every_key_has_a_meaning_and_allowed_values():
    rows = list(key_rows())
    assert len(rows) > 90
    for key, allowed, _default, meaning in rows:
        if key in ("boom", "window"):  # the two groups: their keys are the rows below them
            continue
        assert meaning and allowed, key


def _row(key):
    return next(row for row in key_rows() if row[0] == key)


@pytest.mark.parametrize("key, value", [("boom.s", 2.0), ("boom.r", 0.0), ("boom.h", 0.5), ("boom.amp", 1.0),
                                        ("flight.reflection_factor", 1.9), ("flight.ground_elevation_m", 0.0)])
def test_a_parameters_stated_default_is_the_one_validation_fills_in(example_config, key, value):
    config = copy.deepcopy(example_config)
    config["boom"] = {k: v for k, v in config["boom"].items() if f"boom.{k}" != key and k != "positive_duration_s"}
    config["flight"] = {"mach": 1.4, "altitude_m": 12000, "aircraft": {"length_m": 17, "weight_kg": 15000,
                                                                        "class": "large-fighter"}}
    parameters = validate_config(config).parameters
    field = key if key in parameters else key.replace("flight.aircraft.", "flight.")
    filled = parameters[field].value if not parameters[field].sampled else None
    assert filled == value and float(_row(key)[2]) == value, (key, filled, _row(key))


@pytest.mark.parametrize("key, inside, outside", [("boom.s", 1.0, 0.999), ("boom.u", 0.999, 1.0),
                                                  ("window.damping", 0.99, 0.991), ("flight.mach", 50.0, 50.5)])
def test_a_parameters_stated_domain_is_the_one_validation_checks(example_config, key, inside, outside):
    # The table says "parameter in [1, 1000]" etc.; the end it states is where validation starts refusing.
    allowed = _row(key)[1]
    low, high = (float(v) for v in allowed.split(" in ")[1].strip("[]()").split(", "))
    closed = allowed.endswith("]") if inside > low else allowed.split(" in ")[1].startswith("[")
    end = high if inside > low else low
    assert math.isclose(inside, end, rel_tol=1e-2) and (closed == (inside == end)), (allowed, inside)
    group, name = key.split(".")

    def config_with(value):
        config = copy.deepcopy(example_config)
        if group == "flight":
            config["boom"].pop("positive_duration_s")
            config["flight"] = {"mach": 1.4, "altitude_m": 12000,
                                "aircraft": {"length_m": 17, "weight_kg": 15000, "class": "large-fighter"}}
        config[group][name] = value
        return config

    if key != "flight.mach":  # (a flight's Mach number must also give a boom: 50 is valid for the domain only)
        validate_config(config_with(inside))
    with pytest.raises(ScenarioError, match=key.split(".")[1]):
        validate_config(config_with(outside))


def test_the_markers_are_needed_and_the_command_rewrites_in_place(tmp_path):
    with pytest.raises(ValueError, match="markers"):
        replace_generated("no table here\n", key_table())
    page = tmp_path / "keys.md"
    page.write_text(f"# Keys\n\n{BEGIN}\nOLD-TABLE-LINE\n{END}\n\nafter\n")
    assert main([str(page)]) == 0
    text = page.read_text()
    assert text.startswith(f"# Keys\n\n{BEGIN}\n| key |") and text.endswith(f"{END}\n\nafter\n") and "OLD-TABLE-LINE" not in text
    assert main([str(tmp_path / "missing.md")]) == 2
