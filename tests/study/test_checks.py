"""A breakage scenario's checks (boomrisk.study.checks): every bad glass, boom, campaign or analysis key refused
with one line naming the field, the glass and the overpressure together, a pane the plate solve cannot cover."""

import copy

import pytest
from conftest import write_yaml

from boomrisk.cli import main
from boomrisk.study.scenario import ScenarioError, validate_config


def _edit(config, path, value):
    config = copy.deepcopy(config)
    node = config
    for key in path[:-1]:
        node = node[key]
    if value is None:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return config


BAD = [
    (("glass", "panes", 0, "share"), 0.5, "the shares sum to 0.9"),
    (("glass", "panes", 0, "width_m"), -0.9, "glass.panes.0.width_m = -0.9 is outside the allowed range (0, 100]"),
    (("glass", "panes", 0, "thickness_mm"), 0.0, "thickness_mm = 0.0 is outside the allowed range (0, inf)"),
    (("glass", "panes", 0, "thickness_mm"), 7, "thickness_mm = 7 is not a nominal thickness"),
    (("glass", "panes", 0, "type"), "bulletproof", "type = 'bulletproof': must be one of annealed"),
    (("glass", "panes", 0, "strength", "model"), "magic", "model = 'magic': must be one of gfpm, weibull"),
    (("glass", "panes", 0, "strength", "load_resistance_pa"), 0, "load_resistance_pa = 0 is outside the allowed range (0, inf)"),
    (("glass", "panes", 0, "strength", "shape"), -1, "shape = -1 is outside the allowed range (0, inf)"),
    (("glass", "panes", 0, "strength"), {"model": "lognormal", "median_pa": 1e3, "sigma_ln": 0, "duration_s": 1},
     "sigma_ln = 0 is outside the allowed range (0, inf)"),
    (("glass", "panes", 0, "strength"), {"model": "weibull"}, "the weibull model needs load_resistance_pa"),
    (("glass", "panes", 0, "strength"), {"model": "plate", "median_pa": 1.0}, "not a parameter of the plate model"),
    (("glass", "weakened", "share"), 1.5, "weakened.share = 1.5 is outside the allowed range [0, 1]"),
    (("glass", "load_duration"), "sometimes", "load_duration = 'sometimes'"),
    (("boom", "overpressure_pa"), 100.0, "give boom.overpressure_pa or boom.overpressure_psf, not both"),
    (("boom", "overpressure_psf"), {"dist": "norm", "loc": 1.0, "scale": 1.0}, "boom.overpressure_psf: norm reaches -inf, outside the allowed range [0, inf)"),
    (("campaigns", 0, "regions", 0, "phases", 0, "booms"), 0, "booms = 0 is outside the allowed range [1, 1e+09]"),
    (("campaigns", 0, "regions", 0, "phases", 0, "booms"), 2.5, "booms = 2.5: must be a whole number"),
    (("campaigns", 0, "regions", 0, "phases", 0, "overpressure_psf"), {"value": 2.0}, "give one of"),
    (("window", "frequency_factor"), {"value": 1.1}, "with window.frequency_hz given it has no effect"),
    (("analysis", "campaign_design"), {"panes": 100}, "campaign_design.panes = 100 must be a power of two"),
]


@pytest.mark.parametrize("path,value,message", BAD, ids=[m[:40] for _, _, m in BAD])
def test_bad_breakage_input_names_the_field(tmp_path, capsys, breakage_config, path, value, message):
    config = _edit(breakage_config, path, value)
    if path[0] == "campaigns" and "overpressure_psf" in path:
        config["campaigns"][0]["regions"][0]["phases"][0]["overpressure_scale"] = 2.0
    scenario = write_yaml(tmp_path / "s.yaml", config)
    assert main(["simulate", str(scenario), "--shard", "0", "-o", str(tmp_path / "x.parquet")]) == 2
    err = capsys.readouterr().err
    assert message in err, err
    assert err.count("\n") == 1 and sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml"]


@pytest.mark.parametrize("change,message", [
    (lambda c: c.pop("glass"), "boom.overpressure_psf needs a glass: section"),
    (lambda c: c["boom"].pop("overpressure_psf"), "glass: needs boom.overpressure_pa or boom.overpressure_psf"),
    (lambda c: c.update(nu_grid={"start": 0.1, "stop": 2, "num": 5}) or c["boom"].pop("positive_duration_s")
     or c["window"].pop("frequency_hz"), "glass: is for population mode"),
])
def test_glass_and_overpressure_come_together(breakage_config, change, message):
    config = copy.deepcopy(breakage_config)
    change(config)
    if "glass" not in config:
        config.pop("campaigns")
    with pytest.raises(ScenarioError, match=message):
        validate_config(config)


def test_a_pane_the_plate_solve_cannot_cover_is_refused(tmp_path, capsys, example_config):
    import copy

    from conftest import write_yaml

    from boomrisk.cli import main

    config = copy.deepcopy(example_config)
    config["boom"]["overpressure_psf"] = {"dist": "lognorm", "s": 0.3, "scale": 1.5}
    config["glass"] = {"panes": [{"name": "huge", "share": 1.0, "width_m": 60.0, "height_m": 40.0, "thickness_mm": 2.5,
                                  "type": "annealed"}]}
    path = write_yaml(tmp_path / "s.yaml", config)
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "glass.panes.0 (huge): plate solution out of range" in err and err.count("\n") == 1, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml"]
