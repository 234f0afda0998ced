"""A scenario's flight: section (boomrisk.study.flight_checks): every bad flight refused with one line naming
the field."""

import pytest
from helpers import _flight_config


@pytest.mark.parametrize("change,message", [
    ({"boom": {"positive_duration_s": 0.15}}, "boom.positive_duration_s: the flight gives the overpressure"),
    ({"flight": {"mach": 1.0}}, "flight.mach.value = 1 is outside the allowed range (1, 50]"),
    ({"flight": {"mach": 1.1}}, "flight.mach reaches 1.1, outside the allowed range [1.2, 50]"),
    ({"flight": {"altitude_m": -100.0}}, "flight.altitude_m reaches -100 m, not above flight.ground_elevation_m"),
    ({"flight": {"aircraft": {"length_m": -1.0, "weight_kg": 1.0, "class": "large-fighter"}}},
     "flight.aircraft.length_m.value = -1 is outside the allowed range"),
    ({"flight": {"aircraft": {"length_m": 17.0, "weight_kg": 1.0, "class": "airliner"}}},
     "flight.aircraft.class = 'airliner'"),
    ({"flight": {"aircraft": {"length_m": 17.0, "weight_kg": 1.0, "weight_n": 9.8, "class": "large-fighter"}}},
     "flight.aircraft: give weight_n or weight_kg (exactly one)"),
    ({"flight": {"aircraft": {"length_m": 17.0, "weight_kg": 1.0}}},
     "flight.aircraft: give class or shape_factor (exactly one)"),
    ({"flight": {"flight_path_angle_deg": 5.0}}, "a climbing or descending flight is predicted on the track only"),
    ({"flight": {"beyond_chart": "keep"}}, "flight.beyond_chart = 'keep'"),
])
def test_bad_flights_in_a_scenario(example_config, tmp_path, capsys, change, message):
    from conftest import write_yaml

    from boomrisk.cli import main

    config = _flight_config(example_config)
    for section, values in change.items():
        config[section] = {**config.get(section, {}), **values}
    path = write_yaml(tmp_path / "s.yaml", config)
    assert main(["simulate", str(path), "--shard", "0", "-o", str(tmp_path / "x.parquet")]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
    assert not (tmp_path / "x.parquet").exists()
