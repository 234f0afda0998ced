"""The exact solver against the paper's closed forms (spec section 5) and independent references.

Tolerances:
* closed forms: 1e-11 absolute. Both sides are double-precision evaluations of
  the same exact solution; the solver's stationary points are accepted at a
  Newton step below 2e-4 rad with a third-order value correction (about 1e-11),
  and rounding across a few segments adds ~1e-14.
* the brute-force reference (tests/reference.py, Duhamel superposition on a
  256-points-per-period grid with golden-section refinement): 1e-9, the
  accuracy target of the solver over its whole domain.
* the ODE cross-check (DOP853, rtol 1e-12, atol 1e-13): 1e-8, set by the
  integrator's global error over up to ~100 periods.
* the static-fatigue-equivalent load duration against a dense trapezoid rule: 1e-6 relative.
"""

import numpy as np
import pytest
import reference
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import boomrisk as br
from boomrisk.physics.signatures import n_wave

CLOSED = 1e-11


def omega_tau(nu, r=0.0):
    return 2 * np.pi * nu / (1 + r)


def eq9(t, Om):
    """Eq 9: forced response of the undamped system to the sharp N wave (t in tau)."""
    return 1 - t - np.cos(Om * t) + np.sin(Om * t) / Om


def eq14(t, Om, s):
    """Eq 14: free response after the sharp N wave (t in tau, t >= s)."""
    return (1 - s) * np.cos(Om * (s - t)) + np.sin(Om * (s - t)) / Om - np.cos(Om * t) + np.sin(Om * t) / Om


def free_amplitude(Om, s):
    """Amplitude of eq 14 written as A cos(Om t) + B sin(Om t)."""
    A = (1 - s) * np.cos(Om * s) + np.sin(Om * s) / Om - 1
    B = (1 - s) * np.sin(Om * s) - np.cos(Om * s) / Om + 1 / Om
    return np.hypot(A, B)


@pytest.mark.parametrize("s", [1.6, 2.0, 2.2, 2.5])
def test_time_history_matches_eq9_and_eq14(s):
    nu = 1.37
    Om = omega_tau(nu)
    t_forced = np.linspace(0, s, 301)
    t_free = np.linspace(s, s + 5, 301)
    sig = n_wave(s)
    assert_allclose(br.response_history(sig, nu, 0.0, t_forced), eq9(t_forced, Om), atol=CLOSED)
    assert_allclose(br.response_history(sig, nu, 0.0, t_free), eq14(t_free, Om, s), atol=CLOSED)


@pytest.mark.parametrize("s", [1.6, 2.0, 2.2, 2.5])
def test_forced_extremes_match_eq12_and_eq13(s):
    nu = np.geomspace(0.02, 8.0, 400)
    Om = omega_tau(nu)
    res = br.dmf(nu, s=s, extremes=True)
    end_value = eq9(s, Om)
    # eq 10 and 12: the greatest maximum at Om t = 2 arctan(Om), if it falls before s.
    t_max = 2 * np.arctan(Om) / Om
    eq12 = np.where(t_max <= s, 2 * (1 - np.arctan(Om) / Om), -np.inf)
    assert_allclose(res.forced_max, np.maximum.reduce([eq12, end_value, np.zeros_like(Om)]), atol=CLOSED)
    # eq 11 and 13: minima -2 pi n / Om at Om t = 2 pi n, largest n with 2 pi n / Om <= s.
    n = np.floor(s * Om / (2 * np.pi))
    eq13 = 2 * np.pi * n / Om
    assert_allclose(res.forced_min, np.maximum.reduce([eq13, -end_value, np.zeros_like(Om)]), atol=CLOSED)


@pytest.mark.parametrize("s", [1.6, 2.0, 2.2, 2.5])
def test_free_motion_matches_eq14_amplitude(s):
    nu = np.geomspace(0.02, 8.0, 400)
    res = br.dmf(nu, s=s)
    assert_allclose(res.free, free_amplitude(omega_tau(nu), s), atol=CLOSED)


def test_symmetric_wave_free_nulls_where_tan_equals_argument():
    # tan(Omega) = Omega: exact nulls of free motion for s = 2 (section 3.5).
    roots = [brentq(lambda x: np.tan(x) - x, (k + 0.5) * np.pi - 1.2, (k + 0.5) * np.pi - 1e-9) for k in (1, 2, 3)]
    nu = np.array(roots) / (2 * np.pi)
    assert_allclose(nu, [0.71515, 1.22951, 1.73544], atol=5e-6)
    assert np.all(br.dmf(nu).free < 1e-12)
    # The paper's approximation f tau = (2n + 1)/4 improves with n.
    assert np.all(np.abs(nu - (2 * np.arange(1, 4) + 1) / 4) < [0.04, 0.025, 0.02])


def test_rise_time_one_maximum_near_2_68():
    # Figure 9: greatest DMF about 2.68 near f tau' = 0.5-0.6. The paper gives three
    # figures read off a plot, so 0.015 on the value and the band on nu.
    nu = np.linspace(0.3, 1.0, 7001)
    total = br.dmf(nu, r=1.0).total
    peak = total.argmax()
    assert abs(total[peak] - 2.68) < 0.015
    assert 0.5 <= nu[peak] <= 0.65


@pytest.mark.parametrize("delay", [0.0, 0.7, 2.5, 3.3, 9.1])
@pytest.mark.parametrize("amp", [0.3, 1.0, 1.7])
def test_two_wave_free_factor_B(delay, amp):
    # Section 7: free amplitude of two equal-shape waves is B times the single wave's,
    # B = sqrt(1 + A^2 + 2 A cos(omega delta)), exactly (undamped).
    nu = np.geomspace(0.05, 6.0, 200)
    kw = dict(s=2.2, r=0.25, u=0.15)
    single = br.dmf(nu, **kw).free
    double = br.dmf(nu, delay=delay, amp=amp, **kw).free
    B = np.sqrt(1 + amp**2 + 2 * amp * np.cos(omega_tau(nu, kw["r"]) * delay))
    assert_allclose(double, B * single, atol=CLOSED)


def test_coincident_repeat_is_linear_scaling():
    nu = np.geomspace(0.05, 6.0, 100)
    kw = dict(s=1.8, r=0.3, u=0.2, h=0.4, damping=0.05)
    single = br.dmf(nu, **kw)
    double = br.dmf(nu, delay=0.0, amp=1.5, **kw)
    assert_allclose(double.total, 2.5 * single.total, rtol=1e-12)
    assert_allclose(double.forced, 2.5 * single.forced, rtol=1e-12)


def test_superposition_of_histories():
    nu, damping = 1.3, 0.04
    first = n_wave(2.1, 0.2, 0.1)
    second = first.shifted(1.7, 0.6)
    t = np.linspace(0, 8, 500)
    combined = br.response_history(first + second, nu, damping, t)
    parts = br.response_history(first, nu, damping, t) + br.response_history(second, nu, damping, t)
    assert_allclose(combined, parts, atol=1e-12)


def test_continuity_in_r_damping_and_h():
    nu = np.geomspace(0.05, 5.0, 300)
    base = br.dmf(nu, s=2.1, u=0.1, h=0.5, delay=1.3, amp=0.7, damping=0.02).total
    # r -> 0: the ramps shrink to jumps and the DMF moves by O(r) (|dDMF/dr| < 50
    # here). Ramps of slope 1e12 test the cancellation-free path for steep segments.
    for r in (1e-12, 1e-9, 1e-6):
        near = br.dmf(nu, s=2.1, r=r, u=0.1, h=0.5, delay=1.3, amp=0.7, damping=0.02).total
        assert np.max(np.abs(near - base)) < 50 * r + 1e-10
    # damping -> 0
    d0 = br.dmf(nu, s=2.1, u=0.1, delay=1.3, amp=0.7, damping=0.0).total
    d_small = br.dmf(nu, s=2.1, u=0.1, delay=1.3, amp=0.7, damping=1e-10).total
    assert np.max(np.abs(d_small - d0)) < 1e-7
    # h -> 0 is the plain N wave whatever u (spec 2.2); u -> 0 at h = 1/2 is not.
    plain = br.dmf(nu, s=2.1).total
    assert np.max(np.abs(br.dmf(nu, s=2.1, u=0.3, h=1e-12).total - plain)) < 1e-9
    assert np.max(np.abs(br.dmf(nu, s=2.1, u=0.3, h=0.0).total - plain)) == 0.0


def test_vanishing_spike_halves_the_low_frequency_dmf():
    # Spec 2.2: u -> 0+ at h = 1/2 keeps the peak but loses half the impulse;
    # at low nu the DMF is impulse-driven, so it tends to half the plain wave's.
    nu = np.array([0.02, 0.04])
    ratio = br.dmf(nu, u=1e-7).total / br.dmf(nu).total
    assert_allclose(ratio, 0.5, atol=0.01)


def test_broadcasting_matches_elementwise():
    nu = np.array([0.3, 0.9, 2.4, 7.0])[None, :]
    s = np.array([1.6, 2.0, 2.7])[:, None]
    res = br.dmf(nu, s=s, r=0.2, u=0.1, damping=0.03)
    assert res.total.shape == (3, 4)
    for i in range(3):
        for j in range(4):
            one = br.dmf(nu[0, j], s=s[i, 0], r=0.2, u=0.1, damping=0.03)
            assert np.ndim(one.total) == 0
            assert res.total[i, j] == one.total
            assert res.forced[i, j] == one.forced
            assert res.free[i, j] == one.free


def test_read_only_inputs_reuse_the_compiled_kernel():
    # A read-only array (a table's column, a broadcast view) gives the same numbers through the kernel already
    # compiled for writeable arrays: numba would otherwise compile it again for each read-only combination
    # (about 3 s each; the suite used to compile five such variants in each process).
    from boomrisk.physics.response import _nwave_kernel

    nu, s = np.linspace(0.2, 3.0, 7), np.linspace(1.5, 2.5, 7)
    expected = br.dmf(nu, s=s, r=0.1, damping=0.02, extremes=True)
    compiled = len(_nwave_kernel.signatures)
    for array in (nu, s):
        array.flags.writeable = False
    again = br.dmf(nu, s=s, r=np.full(7, 0.1), damping=np.broadcast_to(0.02, (7,)), extremes=True)
    assert len(_nwave_kernel.signatures) == compiled
    for field in ("total", "forced", "free", "forced_max", "forced_min"):
        assert np.array_equal(getattr(again, field), getattr(expected, field))


def test_signed_and_unsigned_modes_agree():
    rng = np.random.default_rng(7)
    n = 3000
    kw = dict(
        s=rng.uniform(1, 3, n), r=rng.uniform(0, 1, n), u=rng.uniform(0, 0.5, n), h=rng.uniform(0, 1, n),
        delay=np.where(rng.random(n) < 0.5, rng.uniform(0, 10, n), np.nan), amp=rng.uniform(0, 2, n),
        damping=rng.uniform(0, 0.3, n),
    )
    nu = np.exp(rng.uniform(np.log(0.005), np.log(10), n))
    fast = br.dmf(nu, **kw)
    full = br.dmf(nu, extremes=True, **kw)
    assert_allclose(fast.forced, np.maximum(full.forced_max, full.forced_min), atol=1e-11)
    assert_allclose(fast.total, full.total, atol=1e-11)


def _random_case(rng):
    return dict(
        s=rng.uniform(1, 3),
        r=rng.uniform(0, 1) if rng.random() < 0.7 else 0.0,
        u=rng.uniform(0, 0.5) if rng.random() < 0.7 else 0.0,
        h=rng.uniform(0, 1),
        delay=rng.uniform(0, 10) if rng.random() < 0.6 else np.nan,
        amp=rng.uniform(0, 2),
        damping=rng.uniform(0, 0.3) if rng.random() < 0.8 else 0.0,
    ), float(np.exp(rng.uniform(np.log(0.005), np.log(10))))


def test_against_brute_force_reference_over_the_domain():
    rng = np.random.default_rng(2026)
    worst = 0.0
    for _ in range(60):
        kw, nu = _random_case(rng)
        res = br.dmf(nu, extremes=True, **kw)
        fmax, fmin, free = reference.extremes(n_wave(**{k: kw[k] for k in ("s", "r", "u", "h", "delay", "amp")}).segments,
                                              omega_tau(nu, kw["r"]), kw["damping"])
        err = max(abs(res.forced_max - fmax), abs(res.forced_min + fmin), abs(res.free - free),
                  abs(res.total - max(fmax, -fmin, free)))
        worst = max(worst, err)
    assert worst < 1e-9


def test_against_ode_integration():
    rng = np.random.default_rng(11)
    for _ in range(6):
        kw, nu = _random_case(rng)
        nu = min(nu, 3.0)
        sig = n_wave(**{k: kw[k] for k in ("s", "r", "u", "h", "delay", "amp")})
        damping = kw["damping"]
        omd = omega_tau(nu, kw["r"])
        om = omd / np.sqrt(1 - damping**2)

        def rhs(t, y):
            return [y[1], om**2 * (sig.pressure(np.array(t)) - y[0]) - 2 * damping * om * y[1]]

        # Integrate piece by piece so that no step straddles a kink of the load.
        t_end = sig.end_time + 2 * np.pi / omd * 1.5
        knots = np.unique(np.concatenate([sig.times, [t_end]]))
        y = [0.0, 0.0]
        times, values = [], []
        for a, b in zip(knots[:-1], knots[1:]):
            t_eval = np.linspace(a, b, 50)
            sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=1e-12, atol=1e-13, t_eval=t_eval)
            times.append(sol.t)
            values.append(sol.y[0])
            y = sol.y[:, -1]
        t = np.concatenate(times)
        assert_allclose(br.response_history(sig, nu, damping, t), np.concatenate(values), atol=1e-8)


def test_explicit_load_equals_parametric_signature():
    nu = np.geomspace(0.05, 5, 50)
    sig = n_wave(2.2, 0.3, 0.2, 0.5, 2.0, 0.8)
    user = br.from_breakpoints(sig.times, sig.pressures, positive_duration=1.3)
    a = br.dmf(nu, s=2.2, r=0.3, u=0.2, h=0.5, delay=2.0, amp=0.8, damping=0.03)
    b = br.dmf_signature(user, nu, damping=0.03)
    assert_allclose(b.total, a.total, atol=1e-12)
    assert_allclose(b.forced, a.forced, atol=1e-12)


def test_sine_pulse_maximum_3_25_and_ratio_1_22():
    # Section 4 (citing Jacobsen & Ayre): full-cycle sine pulse max DMF 3.25 near
    # f T = 0.5; against the r = 1 N wave the ratio is 1.22 (impulses 1.27 : 1).
    nu = np.linspace(0.3, 0.9, 3001)
    sine = br.dmf_signature(br.sine_pulse(), nu).total
    nwave = br.dmf(nu, r=1.0).total
    assert abs(sine.max() - 3.25) < 0.01
    assert 0.5 <= nu[sine.argmax()] <= 0.6
    assert abs(sine.max() / nwave.max() - 1.22) < 0.005
    per_duration = lambda sig: sig.impulse() / sig.positive_duration  # noqa: E731
    assert abs(per_duration(br.sine_pulse()) / per_duration(n_wave(r=1.0)) - 1.27) < 0.005


BAD_INPUTS = [
    ("damping", 1.0, "[0, 0.99]"),
    ("damping", 0.99 + 1e-12, "[0, 0.99]"),
    ("damping", -0.1, "[0, 0.99]"),
    ("s", 0.9, "[1, 1000]"),
    ("s", 1000.5, "[1, 1000]"),
    ("u", 1.0, "[0, 1)"),
    ("r", -0.5, "[0, 1000]"),
    ("r", 1e300, "[0, 1000]"),
    ("h", 1.5, "[0, 1]"),
    ("amp", np.inf, "[0, 1000]"),
    ("amp", 1e300, "[0, 1000]"),
    ("delay", -1.0, "[0, 1e+06]"),
    ("delay", 1e20, "[0, 1e+06]"),
    ("nu", 0.0, "(0, 1e+06]"),
    ("nu", -5e-324, "(0, 1e+06]"),
    ("nu", 1e19, "(0, 1e+06]"),
    ("nu", np.nan, "(0, 1e+06]"),
]


@pytest.mark.parametrize("name,value,interval", BAD_INPUTS)
def test_bad_input_names_parameter_value_and_range(name, value, interval):
    kwargs = {"nu": 1.0, name: value}
    with pytest.raises(br.ParameterError) as info:
        br.dmf(kwargs.pop("nu"), **kwargs)
    message = str(info.value)
    assert message.startswith(f"{name} = ")
    assert interval in message


# The corners of the documented domain (boomrisk._validation.PARAMETER_RANGES): every value
# there is solved without an exception, and against a closed form or the reference.

def _sharp_moments(s):
    """max |P2| over the sharp N wave and its impulse P1(s) (P1, P2: single, double integrals of p)."""
    t = np.linspace(0.0, s, 200001)
    p2 = t**2 / 2 - t**3 / 6
    return np.max(np.abs(p2)), s - s**2 / 2


@pytest.mark.parametrize("nu", [5e-324, 1e-310, 1e-300, 1e-200, 1e-155, 1e-100, 1e-30, 1e-22])
@pytest.mark.parametrize("s", [1.6, 2.0, 2.5])
def test_tiny_nu_is_the_impulsive_limit(nu, s):
    # omega -> 0: X = omega^2 P2(t) (eq 2), free amplitude sqrt(x^2 + (X'/omega)^2) = omega |P1(s)| + O(omega^2).
    # Relative tolerance 1e-9 (the grid maximum of P2); where the exact value is below the
    # smallest normal double the result carries only the precision of subnormal numbers.
    om = 2 * np.pi * nu
    p2_max, p1_end = _sharp_moments(s)
    res = br.dmf(nu, s=s)
    forced = om * (om * p2_max)
    free = np.hypot(om * (om * (s**2 / 2 - s**3 / 6)), om * p1_end)
    atol = 2 * 5e-324 / 1e-9 * 1e-9 if om < 2.3e-308 else 0.0
    assert_allclose(res.forced, forced, rtol=1e-9, atol=atol + 5e-324)
    assert_allclose(res.free, free, rtol=1e-9, atol=atol + 5e-324)
    assert np.isfinite(res.total) and res.total >= 0.0


def test_impulsive_limit_joins_the_exact_solution():
    # Across the switch at omega_d T = 1e-20 the DMF scales as nu (free, with net impulse) or
    # nu^2 (forced): the scaled values on both sides agree to rounding (1e-12 relative).
    from boomrisk.physics.response import _TINY_PHASE

    for kw in (dict(s=1.6), dict(s=1.8, r=0.1, u=0.1, damping=0.05),
               dict(s=2.2, r=0.3, u=0.2, delay=1.5, amp=0.7, damping=0.3), dict(s=1.7, damping=0.99)):
        sig = n_wave(**{k: v for k, v in kw.items() if k != "damping"})
        nu_switch = _TINY_PHASE / (sig.end_time - sig.times[0]) * (1 + kw.get("r", 0.0)) / (2 * np.pi)
        below = br.dmf(nu_switch * (1 - 1e-6), extremes=True, **kw)
        above = br.dmf(nu_switch * (1 + 1e-6), extremes=True, **kw)
        assert_allclose(below.forced_max / (1 - 1e-6) ** 2, above.forced_max / (1 + 1e-6) ** 2, rtol=1e-12)
        assert_allclose(below.free / (1 - 1e-6), above.free / (1 + 1e-6), rtol=1e-12)


def test_large_nu_matches_the_closed_forms_up_to_the_bound():
    # eq 12/13 and the eq 14 amplitude at nu up to the bound 1e6. Tolerance 1e-9: the phase
    # omega t of a double is good to about 1e-16 * omega t = 1e-9 at the bound.
    nu = np.geomspace(8.0, 1e6, 200)
    Om = omega_tau(nu)
    s = 1.8
    res = br.dmf(nu, s=s, extremes=True)
    eq12 = 2 * (1 - np.arctan(Om) / Om)
    assert_allclose(res.forced_max, np.maximum(eq12, eq9(s, Om)), atol=1e-9)
    assert_allclose(res.free, free_amplitude(Om, s), atol=1e-9)
    assert abs(br.dmf(1e6).total - 2.0) < 1e-9


@pytest.mark.parametrize("damping", [0.5, 0.9, 0.99])
def test_heavy_damping_up_to_the_bound_against_the_reference(damping):
    for nu in (0.05, 0.5, 3.0):
        kw = dict(s=1.8, r=0.1, u=0.1)
        res = br.dmf(nu, extremes=True, damping=damping, **kw)
        fmax, fmin, free = reference.extremes(n_wave(**kw).segments, omega_tau(nu, 0.1), damping)
        assert abs(res.forced_max - fmax) < 1e-9 and abs(res.forced_min + fmin) < 1e-9 and abs(res.free - free) < 1e-9


@pytest.mark.parametrize("kw", [dict(s=1000.0), dict(r=1000.0), dict(delay=1000.0, amp=1000.0),
                                dict(u=1 - 2**-53), dict(u=0.999999, h=1.0)])
def test_parameter_corners_against_the_reference(kw):
    nu = 0.5
    res = br.dmf(nu, extremes=True, **kw)
    fmax, fmin, free = reference.extremes(n_wave(**kw).segments, omega_tau(nu, kw.get("r", 0.0)), 0.0)
    scale = max(1.0, abs(fmin), fmax)
    assert abs(res.forced_max - fmax) < 1e-9 * scale and abs(res.forced_min + fmin) < 1e-9 * scale
    assert abs(res.free - free) < 1e-9 * scale


@pytest.mark.parametrize("tiny", [5e-324, 1e-310, 1e-200, 0.99e-100])
def test_vanishing_rise_time_and_spike_are_their_limits(tiny):
    # Below NEGLIGIBLE_DURATION a ramp is a jump and a spike has no duration (the wave scaled by
    # 1 - h); the solver's own continuity test holds r = 1e-12 against r = 0 to 5e-12.
    nu = np.geomspace(0.05, 5.0, 40)
    assert np.array_equal(br.dmf(nu, r=tiny, damping=0.02).total, br.dmf(nu, damping=0.02).total)
    assert_allclose(br.dmf(nu, u=tiny, h=0.4).total, 0.6 * br.dmf(nu).total, rtol=1e-14)
    assert_allclose(br.dmf(nu, u=1e-99, h=0.4, r=1e-99).total, 0.6 * br.dmf(nu).total, rtol=1e-12)


def test_largest_delay_keeps_the_second_wave():
    # Undamped, the free motion after two waves is |1 + amp e^(i Om delay)| times one wave's (B factor).
    # Tolerance 1e-9: the phase Om * delay of a double at delay = 1e6.
    nu, delay, amp = 0.37, 1e6, 0.8
    Om = omega_tau(nu)
    one = br.dmf(nu).free
    two = br.dmf(nu, delay=delay, amp=amp).free
    assert abs(two - abs(1 + amp * np.exp(1j * Om * delay)) * one) < 1e-9


def test_one_bad_element_never_loses_a_batch_silently():
    nu = np.array([0.5, 1e-300, 1e6, 5e-324])
    res = br.dmf(nu, damping=np.array([0.0, 0.99, 0.5, 0.0]))
    assert np.all(np.isfinite(res.total))
    with pytest.raises(br.ParameterError, match="nu = 2e\\+06 is outside"):
        br.dmf(np.array([0.5, 2e6]))


def test_mismatched_shapes_name_the_parameters():
    with pytest.raises(br.ParameterError, match="s has shape \\(2,\\).*nu"):
        br.dmf(np.ones(3), s=np.array([1.6, 2.0]))


@pytest.mark.parametrize("value", [True, "0.5", None, 1 + 2j, np.array(["a"])])
def test_non_numeric_values_are_refused(value):
    with pytest.raises(br.ParameterError, match="nu must be real numbers"):
        br.dmf(value)


@pytest.mark.parametrize("times", [[0.0, np.nan], [np.inf], [-np.inf, 1.0]])
def test_response_history_refuses_non_finite_times(times):
    with pytest.raises(br.ParameterError, match="times"):
        br.response_history(n_wave(), 0.5, 0.02, times)


@pytest.mark.parametrize("kw,nu", [(dict(s=1.8, r=0.05, damping=0.02), 1.5), (dict(s=2.0, damping=0.01), 0.45),
                                   (dict(s=2.2, r=0.1, u=0.1, delay=1.5, amp=0.7, damping=0.05), 3.0)])
def test_equivalent_duration_against_a_dense_trapezoid(kw, nu):
    # t_eq = int (|X| / X_max)^16 dt: the kernel (Gauss-Legendre, pruned pieces, exact geometric free decay)
    # against the trapezoid rule on 4000 points per period of the exact history, run until the free
    # decay has fallen below 1e-13 of its start. Tolerance 1e-6 relative (measured: 5e-12 to 3e-10).
    import boomrisk as br
    from boomrisk.physics.response import equivalent_duration
    from boomrisk.physics.signatures import n_wave

    sig = n_wave(**{k: v for k, v in kw.items() if k != "damping"})
    period = 2 * np.pi / (2 * np.pi * nu / (1 + kw.get("r", 0.0)))
    decay = 30.0 / (16 * kw["damping"] * 2 * np.pi / period)  # 16 alpha t = 30
    t = np.linspace(sig.times[0], sig.end_time + decay, int((sig.end_time + decay) / period * 4000))
    x = br.response_history(sig, nu, kw["damping"], t)
    reference = np.trapezoid((np.abs(x) / br.dmf(nu, **kw).total) ** 16, t)
    assert equivalent_duration(nu, **kw) == pytest.approx(reference, rel=1e-6)
    with pytest.raises(Exception, match="infinite"):
        equivalent_duration(nu, **{**kw, "damping": 0.0})
