"""Boom signatures: the paper's formulas (eq 4, 16, 23, section 7) as breakpoints."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import boomrisk as br
from boomrisk.physics.signatures import n_wave


def test_sharp_asymmetric_n_wave_eq4():
    sig = n_wave(s=1.8)
    assert_allclose(sig.times, [0, 0, 1.8, 1.8])
    assert_allclose(sig.pressures, [0, 1, -0.8, 0])
    t = np.linspace(0.01, 1.79, 50)
    assert_allclose(sig.pressure(t), 1 - t, atol=1e-15)
    assert sig.positive_duration == 1.0
    assert sig.end_time == 1.8


def test_rise_time_eq16():
    s, r = 2.0, 0.5
    sig = n_wave(s=s, r=r)
    assert_allclose(sig.times, [0, r, r + s, 2 * r + s])
    t1 = np.linspace(0.0, r, 20)
    t2 = np.linspace(r, r + s, 20)
    t3 = np.linspace(r + s, 2 * r + s - 1e-9, 20)
    assert_allclose(sig.pressure(t1), t1 / r, atol=1e-14)
    assert_allclose(sig.pressure(t2), 1 + r - t2, atol=1e-14)
    assert_allclose(sig.pressure(t3), (1 - s) * ((2 * r + s) - t3) / r, atol=1e-12)
    assert sig.positive_duration == pytest.approx(1 + r)


def test_reflection_spikes_eq23():
    u = 0.2
    sig = n_wave(s=2.0, u=u)
    assert_allclose(sig.times, [0, 0, u, 2, 2, 2 + u])
    t = np.linspace(1e-6, u - 1e-6, 30)
    assert_allclose(sig.pressure(t), 0.5 * (1 - t) + 0.5 * (1 - t / u), atol=1e-14)
    t = np.linspace(u, 2 - 1e-9, 30)
    assert_allclose(sig.pressure(t), 0.5 * (1 - t), atol=1e-14)
    t = np.linspace(2, 2 + u - 1e-9, 30)
    assert_allclose(sig.pressure(t), 0.5 * (1 - (t - 2) / u), atol=1e-12)
    assert sig.pressure(0.0) == 1.0


def test_spikes_with_rise_time_breakpoints_of_spec_2_3():
    s, r, u = 2.1, 0.3, 0.15
    sig = n_wave(s=s, r=r, u=u, h=0.4)
    assert_allclose(np.unique(sig.times), [0, r, r + u, s + r, s + 2 * r, s + 2 * r + u])
    assert sig.pressure(r) == pytest.approx(1.0)


def test_share_zero_is_the_plain_wave_and_s_one_has_no_rear_jump():
    assert_allclose(n_wave(s=2.2, u=0.3, h=0.0).pressures, n_wave(s=2.2).pressures)
    sig = n_wave(s=1.0, r=0.4)
    assert_allclose(sig.times, [0, 0.4, 1.4])
    assert_allclose(sig.pressures, [0, 1, 0], atol=1e-15)


def test_repeated_wave_is_the_sum_section7():
    first = n_wave(s=2.0, r=0.2, u=0.1)
    both = n_wave(s=2.0, r=0.2, u=0.1, delay=1.1, amp=0.6)
    t = np.linspace(-0.5, 5, 997)
    assert_allclose(both.pressure(t), first.pressure(t) + 0.6 * first.pressure(t - 1.1), atol=1e-12)
    assert both.end_time == pytest.approx(1.1 + 2.0 + 0.4 + 0.1)
    assert both.peak == 1.0


def test_user_load_positive_phase_and_peak():
    sig = br.from_breakpoints([0, 0, 1, 2, 2], [0, 2, 0, -1, 0])
    assert sig.positive_duration == pytest.approx(1.0)
    assert sig.peak == 2.0
    ramp = br.from_breakpoints([0, 0.5, 2.0, 3.0], [0, 1, -0.5, 0])
    assert ramp.positive_duration == pytest.approx(0.5 + 1.5 * 1 / 1.5)


def test_sine_pulse_samples_the_sine():
    sig = br.sine_pulse()
    t = np.linspace(0, 2, 1001)
    assert np.max(np.abs(sig.pressure(t) - np.sin(np.pi * t))) < (np.pi / 2048) ** 2
    assert sig.impulse() == pytest.approx(2 / np.pi, rel=1e-6)


@pytest.mark.parametrize(
    "times,pressures,match",
    [([0, 2, 1], [0, 1, 0], "non-decreasing"), ([0, 1], [0, 1, 0], "same length"), ([0, np.nan], [0, 1], "times")],
)
def test_bad_breakpoints(times, pressures, match):
    with pytest.raises(ValueError, match=match):
        br.from_breakpoints(times, pressures)


@pytest.mark.parametrize("name,value", [("s", 0.5), ("u", 1.2), ("h", -0.1), ("r", -1), ("delay", -2.0), ("amp", -1)])
def test_bad_signature_parameters(name, value):
    with pytest.raises(br.ParameterError, match=f"^{name} = "):
        n_wave(**{name: value})


def test_plot_draws_the_load():
    ax = n_wave(s=2.2, r=0.2, u=0.1, delay=1.0, amp=0.5).plot()
    x, y = ax.lines[0].get_data()
    assert x[0] == 0 and y.max() == pytest.approx(1.0)
