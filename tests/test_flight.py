"""Carlson's boom prediction and the standard atmosphere: identities, scaling laws, worked numbers, charts."""

import math
import re

import numpy as np
import pytest
from conftest import DRAWN_PNG_BYTES

from boomrisk.physics import atmosphere
from boomrisk.physics.flight import (
    AIRCRAFT_CLASSES,
    WEIGHT_KG_TO_N,
    carlson_boom,
    carpet_half_widths,
    chart,
    duration_factor,
    effective_mach,
    positive_phase_duration,
    pressure_factor,
    shape_factor,
)

# ----------------------------------------------------------------------------- atmosphere

def test_sea_level_values():
    t, p, a = atmosphere.standard_atmosphere(0.0)
    assert t == 288.15 and p == 101_325.0
    assert a == pytest.approx(340.294, abs=1e-3)  # the standard's sea-level speed of sound, 340.294 m/s


def test_data_sheet_base_pressures_to_1e_minus_6():
    # flight.md 3: 22632.06 Pa at 11 km, 5474.889 at 20 km, 868.019 at 32 km (geopotential)
    for h, p in ((11_000, 22_632.06), (20_000, 5_474.889), (32_000, 868.019)):
        z = h * atmosphere.EARTH_RADIUS_M / (atmosphere.EARTH_RADIUS_M - h)
        assert atmosphere.pressure(z) == pytest.approx(p, rel=1e-6)


def test_continuous_at_every_layer_boundary():
    for h in (11_000, 20_000, 32_000, 47_000, 51_000, 71_000):
        z = h * atmosphere.EARTH_RADIUS_M / (atmosphere.EARTH_RADIUS_M - h)
        below, above = np.nextafter(z, 0.0), np.nextafter(z, 1e9)
        for f in (atmosphere.temperature, atmosphere.pressure):
            assert f(below) == pytest.approx(f(above), rel=1e-12), (h, f.__name__)


def test_geopotential_conversion_and_the_top():
    assert atmosphere.geopotential_altitude(20_000.0) == pytest.approx(6_356_766 * 20_000 / 6_376_766)
    top = atmosphere.TOP_GEOPOTENTIAL_M * atmosphere.EARTH_RADIUS_M / (atmosphere.EARTH_RADIUS_M -
                                                                        atmosphere.TOP_GEOPOTENTIAL_M)
    assert atmosphere.temperature(top) == pytest.approx(186.946, abs=1e-9)  # the standard's T_M at 84.852 km
    with pytest.raises(ValueError, match="is outside the allowed range \\[-4996.07, 85999.95\\]; the standard atmosphere's"):
        atmosphere.pressure(top + 10.0)


# ----------------------------------------------------------------------------- Carlson's method

FIGHTER = dict(mach=1.4, altitude_m=9754.0, length_m=17.1, weight_n=15_000 * WEIGHT_KG_TO_N,
               aircraft_class="large-fighter", reflection_factor=2.0)


def test_worked_numbers_of_the_data_sheet():
    # flight.md 4 (the same charts): to 1%
    f15 = carlson_boom(2.5, 15_240.0, 19.43, 131_660.0, "large-fighter", ground_m=760.0, reflection_factor=2.0)
    for got, want in ((f15.lift, 0.0079), (f15.shape, 0.095), (f15.pressure, 1.106), (f15.duration, 0.838),
                      (f15.overpressure_pa, 59.6), (f15.duration_s, 0.126)):
        assert float(got) == pytest.approx(want, rel=0.01)
    fighter = carlson_boom(**FIGHTER)
    for got, want in ((fighter.lift, 0.0065), (fighter.shape, 0.093), (fighter.pressure, 1.058),
                      (fighter.duration, 0.907), (fighter.overpressure_pa / 47.880, 1.84), (fighter.duration_s, 0.114)):
        assert float(got) == pytest.approx(want, rel=0.01)
    assert fighter.flags == 0 and fighter.heard


def test_on_track_level_flight_is_the_plain_geometry():
    b = carlson_boom(**FIGHTER)
    assert float(b.effective_mach) == 1.4 and float(b.effective_altitude_m) == 9754.0 and float(b.azimuth_deg) == 0
    assert effective_mach(2.0, 0.0, 0.0) == pytest.approx(2.0, rel=1e-15)


def test_whitham_identity_at_unit_factors():
    # flight.md 2: with K_p = K_t = 1, dt K_R sqrt(p_v p_g) / dp = 3.42 M h_e / (beta a_v), to 1e-12
    for mach, h_v, h_g, y in ((1.4, 9754.0, 0.0, 0.0), (2.2, 16_000.0, 500.0, 7000.0), (1.8, 12_000.0, 0.0, 3000.0)):
        b = carlson_boom(mach, h_v, 20.0, 2e5, shape=0.1, ground_m=h_g, lateral_offset_m=y, reflection_factor=1.9)
        dp = b.overpressure_pa / b.pressure
        dt = b.duration_s / b.duration
        _, p_v, a_v = atmosphere.standard_atmosphere(h_v)
        p_g = atmosphere.pressure(h_g)
        lhs = dt * 1.9 * math.sqrt(p_v * p_g) / dp
        rhs = 3.42 * mach * float(b.effective_altitude_m) / (math.sqrt(mach**2 - 1) * a_v)
        assert float(lhs) == pytest.approx(rhs, rel=1e-12)


def test_scaling_laws_with_the_effective_altitude():
    # At fixed aircraft and Mach (shape factor fixed): dp ~ K_p sqrt(p_v) h_e^(-3/4), dt ~ K_t h_e^(1/4) / a_v
    a = carlson_boom(1.6, 12_000.0, 20.0, 2e5, shape=0.1)
    b = carlson_boom(1.6, 18_000.0, 20.0, 2e5, shape=0.1)
    _, pa, aa = atmosphere.standard_atmosphere(12_000.0)
    _, pb, ab = atmosphere.standard_atmosphere(18_000.0)
    ratio_p = (b.pressure / a.pressure) * math.sqrt(pb / pa) * (18_000 / 12_000) ** -0.75
    ratio_t = (b.duration / a.duration) * (18_000 / 12_000) ** 0.25 * aa / ab
    assert float(b.overpressure_pa / a.overpressure_pa) == pytest.approx(float(ratio_p), rel=1e-12)
    assert float(b.duration_s / a.duration_s) == pytest.approx(float(ratio_t), rel=1e-12)


def test_lateral_offsets_use_straight_rays():
    y = np.array([0.0, 2000.0, 5000.0])
    b = carlson_boom(**FIGHTER, lateral_offset_m=y)
    np.testing.assert_allclose(b.effective_altitude_m, np.hypot(9754.0, y), rtol=1e-15)
    np.testing.assert_allclose(np.tan(np.radians(b.azimuth_deg)) * 9754.0, y, rtol=1e-12, atol=1e-9)
    assert np.all(np.diff(b.overpressure_pa) < 0)  # weaker away from the track


def test_carpet_edges_and_the_uncharted_band():
    valid, cutoff = carpet_half_widths(1.4, 9754.0)
    assert 0 < valid < cutoff
    assert 1 - valid / cutoff == pytest.approx(0.30, abs=0.02)  # about 30% of the carpet is uncharted
    edge = carlson_boom(**FIGHTER, lateral_offset_m=np.array([valid * 0.999, valid * 1.001, cutoff * 0.999,
                                                              cutoff * 1.001]))
    np.testing.assert_allclose(edge.effective_mach[:2], 1.2, rtol=1e-3)
    assert list(edge.flags) == [0, 1, 1, 3] and list(edge.heard) == [True, True, True, False]
    assert edge.overpressure_pa[3] == 0.0
    # cutoff: M_e a_v = a_g at the edge
    a_v, a_g = atmosphere.speed_of_sound(9754.0), atmosphere.speed_of_sound(0.0)
    at_cutoff = carlson_boom(**FIGHTER, lateral_offset_m=float(cutoff))
    assert float(at_cutoff.effective_mach) * a_v == pytest.approx(a_g, rel=1e-9)


def test_climbing_on_the_track_uses_the_general_effective_mach():
    # gamma > 0 lowers M_e on the track; gamma -> 0 joins the level result
    up = carlson_boom(**{**FIGHTER, "flight_path_deg": 5.0})
    level = carlson_boom(**FIGHTER)
    assert float(up.effective_mach) < 1.4
    almost = carlson_boom(**{**FIGHTER, "flight_path_deg": 1e-9})
    assert float(almost.overpressure_pa) == pytest.approx(float(level.overpressure_pa), rel=1e-6)


def test_climb_and_descent_keep_their_sign_and_differ_as_carlson_says():
    # On the track the Mach cone tilts with the flight path: its lower generator leaves the aircraft
    # mu + gamma below the horizontal (mu = asin(1/M)), so Carlson's general M_e is 1 / sin(mu + gamma),
    # and h_e = h cos(gamma) + d sin(gamma) with d = K_d h / sqrt(M_e^2 - 1) (flight.md 1). A climb
    # (+) lowers M_e and lengthens h_e (a weaker, longer boom); a descent (-) the reverse.
    level = carlson_boom(**FIGHTER)
    up, down = (carlson_boom(**{**FIGHTER, "flight_path_deg": g}) for g in (3.0, -3.0))
    mu, h = math.asin(1 / 1.4), 9754.0
    for boom, g in ((up, 3.0), (down, -3.0)):
        gamma = math.radians(g)
        m_e = float(boom.effective_mach)
        assert m_e == pytest.approx(1 / math.sin(mu + gamma), rel=1e-12)
        d = float(boom.distance) * h / math.sqrt(m_e**2 - 1)
        assert float(boom.effective_altitude_m) == pytest.approx(h * math.cos(gamma) + d * math.sin(gamma), rel=1e-12)
    assert float(level.effective_mach) == pytest.approx(1.4, rel=1e-15)
    assert float(down.effective_mach) > 1.4 > float(up.effective_mach)
    assert float(down.effective_altitude_m) < h < float(up.effective_altitude_m)
    assert float(down.overpressure_pa) > float(level.overpressure_pa) > float(up.overpressure_pa)
    assert float(down.duration_s) < float(level.duration_s) < float(up.duration_s)


@pytest.mark.parametrize("angle", [-50.0, 50.0])
def test_a_steep_flight_path_is_refused_with_its_sign(angle):
    with pytest.raises(ValueError) as info:
        carlson_boom(**{**FIGHTER, "flight_path_deg": angle})
    assert f"flight_path_deg = {angle:g} is outside the allowed range [-45, 45]" in str(info.value)


def test_charts_interpolate_through_their_points_and_are_monotone():
    kp = chart("kp")
    for j, m in enumerate(kp.curves):
        keep = np.isfinite(kp.values[:, j])
        got, _ = pressure_factor(kp.x[keep], np.full(keep.sum(), m))
        np.testing.assert_array_equal(got, kp.values[keep, j])
    kt = chart("kt")
    for j, m in enumerate(kt.curves):
        got, _ = duration_factor(kt.x, np.full(kt.x.size, m))
        np.testing.assert_array_equal(got, kt.values[:, j])
    ks = chart("ks")
    for name, code in AIRCRAFT_CLASSES.items():
        got, outside = shape_factor(ks.x, name)
        np.testing.assert_array_equal(got, ks.values[:, int(np.flatnonzero(ks.curves == list(AIRCRAFT_CLASSES).index(name))[0])])
        assert not outside.any()
        fine, _ = shape_factor(np.linspace(0, 0.05, 501), name)
        assert np.all(np.diff(fine) >= 0)  # the K_S charts rise with K_L
    # K_p rises with altitude below 40 km on every curve, and falls with M_e between the curves
    h = np.linspace(0, 40, 81)
    for m in (1.2, 1.25, 1.4, 1.7, 3.0):
        assert np.all(np.diff(pressure_factor(h, np.full(h.size, m))[0]) >= 0)
    assert np.all(np.diff(pressure_factor(np.full(6, 20.0), np.array([1.2, 1.3, 1.5, 2.0, 4.0, 1e6]))[0]) <= 0)


def test_positive_phase_mapping():
    assert positive_phase_duration(0.114, 2.0, 0.0) == pytest.approx(0.057)
    s, r = 1.8, 0.05
    tau_prime = positive_phase_duration(0.2, s, r)
    tau = tau_prime / (1 + r)
    assert (s + 2 * r) * tau == pytest.approx(0.2)


@pytest.mark.parametrize("change,message", [
    ({"mach": 1.0}, "mach = 1 is outside the allowed range (1, inf)"),
    ({"altitude_m": -10.0}, "altitude_m = -10 is not above ground_m = 0"),
    ({"length_m": -1.0}, "length_m = -1 is outside the allowed range"),
    ({"weight_n": 0.0}, "weight_n = 0 is outside the allowed range"),
    ({"aircraft_class": "airliner"}, "aircraft class = 'airliner' is not one of large-fighter"),
    ({"flight_path_deg": 3.0, "lateral_offset_m": 100.0}, "off-track cases need level flight"),
    ({"altitude_m": 1e6}, "is outside the allowed range [-4996.07, 85999.95]; the standard atmosphere's"),
])
def test_bad_flights_are_refused(change, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        carlson_boom(**{**FIGHTER, **change})


def test_lift_outside_the_chart_is_flagged_not_extrapolated():
    heavy = carlson_boom(**{**FIGHTER, "weight_n": 1e7})
    assert float(heavy.lift) > 0.05 and int(heavy.flags) & 4
    assert float(heavy.shape) == pytest.approx(float(shape_factor(0.05, "large-fighter")[0]))


# ----------------------------------------------------------------------------- a study from a flight

def _flight_config(example_config, **flight):
    import copy

    config = copy.deepcopy(example_config)
    config.update(name="fl", samples=2048, seed=3)
    del config["boom"]["positive_duration_s"]
    config["flight"] = {"mach": 1.4, "altitude_m": 9754.0,
                        "aircraft": {"length_m": 17.1, "weight_kg": 15000.0, "class": "large-fighter"}, **flight}
    config["glass"] = {"panes": [{"name": "p", "share": 1.0, "width_m": 1.2, "height_m": 0.9, "thickness_mm": 4,
                                  "type": "annealed", "strength": {"model": "weibull", "load_resistance_pa": 2000}}]}
    return config


def test_flight_fills_overpressure_and_positive_phase(example_config, tmp_path):
    import pandas as pd

    from boomrisk.study.breakage_summary import breakage_aggregates
    from boomrisk.study.scenario import validate_config
    from boomrisk.study.shards import simulate_shard

    config = _flight_config(example_config, lateral_offset_m={"dist": "uniform", "loc": -13000, "scale": 26000})
    scenario = validate_config(config)
    simulate_shard(scenario, 0, tmp_path / "s.parquet")
    t = pd.read_parquet(tmp_path / "s.parquet")
    expected = (1 + t["r"]) * t["boom_duration_s"] * t["duration_scatter"] / (t["s"] + 2 * t["r"])
    np.testing.assert_allclose(t["positive_duration_s"], expected, rtol=1e-15)
    np.testing.assert_allclose(t["overpressure_pa"], t["overpressure_nominal_pa"] * t["overpressure_scatter"],
                               rtol=1e-15)
    one = carlson_boom(1.4, 9754.0, 17.1, 15000 * WEIGHT_KG_TO_N, "large-fighter",
                       lateral_offset_m=t["lateral_offset_m"].to_numpy(), reflection_factor=1.9)
    np.testing.assert_allclose(t["boom_duration_s"], one.duration_s, rtol=1e-15)
    silent = ~t["boom_heard"]
    _, cutoff = carpet_half_widths(1.4, 9754.0)
    assert silent.any() and np.all(np.abs(t.loc[silent, "lateral_offset_m"]) >= cutoff * 0.999)
    assert not t.loc[silent, "exceeds"].any() and (t.loc[silent, "p_break"] == 0).all()
    _, entries = breakage_aggregates(scenario, [tmp_path / "s.parquet"])
    share = entries["p_break_per_boom_heard"]["heard_share"]
    assert share == pytest.approx(1 - silent.mean())
    assert entries["p_break"]["p"] == pytest.approx(entries["p_break_per_boom_heard"]["p"] * share, rel=1e-6)


def test_carpet_offsets_stay_on_the_charted_carpet(example_config, tmp_path):
    import pandas as pd

    from boomrisk.study.scenario import validate_config
    from boomrisk.study.shards import simulate_shard

    scenario = validate_config(_flight_config(example_config))  # lateral_offset_m: carpet (the default)
    simulate_shard(scenario, 0, tmp_path / "s.parquet")
    t = pd.read_parquet(tmp_path / "s.parquet")
    valid, _ = carpet_half_widths(1.4, 9754.0)
    assert np.abs(t["lateral_offset_m"]).max() <= valid and (t["boom_flags"] == 0).all() and t["boom_heard"].all()
    assert t["lateral_offset_m"].min() < -0.9 * valid and t["lateral_offset_m"].max() > 0.9 * valid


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


def test_boom_command_prints_the_carpet(capsys, tmp_path):
    from boomrisk.cli import main

    args = ["boom", "--mach", "1.4", "--altitude-m", "9754", "--length-m", "17.1", "--weight-kg", "15000", "--class",
            "large-fighter", "--reflection-factor", "2.0"]
    assert main(args) == 0
    out = capsys.readouterr().out.splitlines()
    assert "7,574 m chart-valid" in out[0] and "10,815 m to the cutoff" in out[0]
    first = out[2].split()
    assert first[0] == "0" and first[3] == "1.843" and first[4] == "0.1137"  # the track: 1.84 psf, 114 ms
    assert main(args + ["-o", str(tmp_path / "c.csv"), "--plot", str(tmp_path / "c.png"), "--points", "5"]) == 0
    import pandas as pd

    table = pd.read_csv(tmp_path / "c.csv")
    assert len(table) == 5 and table["lateral_offset_m"].iloc[-1] == pytest.approx(10815.42, abs=0.1)
    assert (tmp_path / "c.png").stat().st_size > DRAWN_PNG_BYTES


BOOM_FLAGS = ["boom", "--mach", "1.4", "--altitude-m", "9754", "--length-m", "17.1", "--class", "large-fighter"]


def test_boom_command_climb_and_descent_differ_on_the_track_only(capsys, tmp_path):
    from boomrisk.cli import main

    rows = {}
    for angle in ("3", "-3"):
        out = tmp_path / f"b{angle}.csv"
        assert main(BOOM_FLAGS + ["--weight-kg", "15000", f"--flight-path-deg={angle}", "-o", str(out)]) == 0
        assert "on the track only" in capsys.readouterr().out
        import pandas as pd

        rows[angle] = pd.read_csv(out)
    assert len(rows["3"]) == len(rows["-3"]) == 1
    assert rows["-3"]["overpressure_pa"][0] > rows["3"]["overpressure_pa"][0]  # a descent booms louder
    assert rows["-3"]["effective_mach"][0] > 1.4 > rows["3"]["effective_mach"][0]


@pytest.mark.parametrize("extra,message", [
    (["--weight-kg", "-5"], "weight_kg = -5 is outside the allowed range (0, "),
    (["--weight-kg", "0"], "weight_kg = 0 is outside the allowed range (0, "),
    (["--weight-kg", "1e308"], "weight_kg = 1e+308 is outside the allowed range (0, 1.8331368355782207e+307]"),
    (["--weight-n", "-5"], "weight_n = -5 is outside the allowed range (0, inf)"),
    (["--weight-kg", "15000", "--points", "1e9"], "--points = 1e+09 is outside the allowed range [2, 100000]"),
    (["--weight-kg", "15000", "--points", "100001"], "--points = 100001 is outside the allowed range [2, 100000]"),
    (["--weight-kg", "15000", "--points", "1"], "--points = 1 is outside the allowed range [2, 100000]"),
    (["--weight-kg", "15000", "--flight-path-deg=-50"], "flight_path_deg = -50 is outside the allowed range [-45, 45]"),
])
def test_boom_command_refuses_weights_in_their_unit_and_bounds_the_points(capsys, tmp_path, extra, message):
    from boomrisk.cli import main

    assert main(BOOM_FLAGS + extra + ["-o", str(tmp_path / "c.csv")]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
    assert list(tmp_path.iterdir()) == []


def test_boom_command_bounds_the_rows_of_a_flights_file(capsys, tmp_path):
    from boomrisk.cli import main

    (tmp_path / "f.csv").write_text("mach,altitude_m,length_m,weight_kg,class\n" +
                                    "1.4,9754,17.1,15000,large-fighter\n" * 11)
    assert main(["boom", "--flights", str(tmp_path / "f.csv"), "--points", "100000"]) == 2
    err = capsys.readouterr().err
    assert "11 flights of --points 100,000 make 1,100,000 rows, more than the 1,000,000 allowed" in err, err


@pytest.mark.parametrize("text,message", [
    ("mach,altitude_m,length_m,weight_kg,class\n1.4,9754,17.1,15000,jumbo\n", "row 1 (line 2), column 'class': 'jumbo' is not one of"),
    ("mach,altitude_m,length_m,weight_kg,class\n1.4,9754,x,15000,large-fighter\n", "row 1 (line 2), column 'length_m': 'x' is not a number"),
    ("mach,altitude_m,length_m,class\n1.4,9754,17.1,large-fighter\n", "row 1 (line 2): give weight_kg or weight_n"),
    ("mach,altitude_m,length_m,weight_kg,class,speed\n1.4,9754,17,1,large-fighter,3\n", "unknown column 'speed'"),
    ("mach,altitude_m,length_m,weight_kg,class\n1.4,9754,17.1,15000,large-fighter\n0.9,9754,17.1,15000,"
     "large-fighter\n", "f.csv, row 2 (line 3): mach = 0.9 is outside the allowed range (1, inf)"),
])
def test_boom_command_refuses_bad_flight_files(tmp_path, capsys, text, message):
    from boomrisk.cli import main

    (tmp_path / "f.csv").write_text(text)
    assert main(["boom", "--flights", str(tmp_path / "f.csv"), "-o", str(tmp_path / "out.csv")]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
    assert not (tmp_path / "out.csv").exists()


def test_sensitivity_of_a_flight_study(example_config, tmp_path):
    # The Saltelli design applies the flight to every row: the carpet position and the overpressure
    # scatter are inputs, and the scatter drives log p_break (it does not touch the DMF).
    from boomrisk import Study

    config = _flight_config(example_config)
    config.update(samples=256)
    config["analysis"] = {"sensitivity": {"n": 128, "bootstrap": 30}}
    result = Study.from_dict(config).run(folder=tmp_path, progress=False, figures=False)
    table = result.tables["sensitivity"]
    assert {"flight.carpet_position", "flight.overpressure_scatter"} <= set(table["input"])
    row = lambda o, i: table[(table["output"] == o) & (table["input"] == i)].iloc[0]  # noqa: E731
    assert row("dmf", "flight.overpressure_scatter")["total_order"] == 0.0
    assert row("log p_break", "flight.overpressure_scatter")["total_order"] > 0.2
