"""Carlson's boom prediction (boomrisk.physics.flight): identities, scaling laws, worked numbers, charts, bad
flights."""

import math
import re

import numpy as np
import pytest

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
