"""An independent reference for the solver, used only by the tests.

It shares no code with ``boomrisk.physics.response``: X(t) is a Duhamel superposition
of the closed-form step and ramp responses of the damped oscillator, one per
breakpoint of the load (its jump and its change of slope), and the extrema are found by brute force (a dense grid of
256 points per period, then golden-section refinement of the best candidates).
"""

import numpy as np

GOLDEN = (np.sqrt(5.0) - 1.0) / 2.0


def step_response(tau, om, damping):
    """X for a unit step of load at tau = 0 (from rest)."""
    alpha = damping * om
    omd = om * np.sqrt(1.0 - damping**2)
    tau = np.maximum(tau, 0.0)
    return np.where(
        tau > 0,
        1.0 - np.exp(-alpha * tau) * (np.cos(omd * tau) + alpha / omd * np.sin(omd * tau)),
        0.0,
    )


def ramp_response(tau, om, damping):
    """X for a unit ramp of load, p = tau, starting at tau = 0 (the integral of the step response)."""
    alpha = damping * om
    omd = om * np.sqrt(1.0 - damping**2)
    tau = np.maximum(tau, 0.0)
    e = np.exp(-alpha * tau)
    integral = (2 * alpha + e * (-2 * alpha * np.cos(omd * tau) + (omd - alpha**2 / omd) * np.sin(omd * tau))) / om**2
    return np.where(tau > 0, tau - integral, 0.0)


def events(segments):
    """Jumps in value and changes in slope at each segment start."""
    seg_t, seg_p, seg_b = segments
    end_values = np.concatenate([[0.0], seg_p[:-1] + seg_b[:-1] * np.diff(seg_t)])
    return seg_t, seg_p - end_values, np.diff(np.concatenate([[0.0], seg_b]))


def displacement(segments, om, damping, t):
    """X(t) of the load given by segments (start, value, slope)."""
    ev_t, ev_dp, ev_db = events(segments)
    t = np.asarray(t, dtype=float)
    x = np.zeros_like(t)
    for te, dp, db in zip(ev_t, ev_dp, ev_db):
        x += dp * step_response(t - te, om, damping) + db * ramp_response(t - te, om, damping)
    return x


def _refine(f, t_lo, t_hi, maximise, iterations=70):
    sign = 1.0 if maximise else -1.0
    a, b = np.array(t_lo, float), np.array(t_hi, float)
    c = b - GOLDEN * (b - a)
    d = a + GOLDEN * (b - a)
    fc, fd = sign * f(c), sign * f(d)
    for _ in range(iterations):
        left = fc > fd
        b = np.where(left, d, b)
        a = np.where(left, a, c)
        c_new = b - GOLDEN * (b - a)
        d_new = a + GOLDEN * (b - a)
        c, d = c_new, d_new
        fc, fd = sign * f(c), sign * f(d)
    return sign * np.maximum(fc, fd)


def _grid_extreme(f, t0, t1, period, maximise, candidates=6):
    n = max(64, int(np.ceil((t1 - t0) / period * 256)) + 1)
    t = np.linspace(t0, t1, n)
    x = f(t)
    best = np.max(x) if maximise else np.min(x)
    order = np.argsort(-x if maximise else x)[:candidates]
    lo = t[np.maximum(order - 1, 0)]
    hi = t[np.minimum(order + 1, n - 1)]
    refined = _refine(f, lo, hi, maximise)
    return max(best, refined.max()) if maximise else min(best, refined.min())


def extremes(segments, omd, damping):
    """(max X, min X) during forcing and sup |X| after it, by brute force."""
    om = omd / np.sqrt(1.0 - damping**2)
    period = 2 * np.pi / omd
    t0, t_end = segments[0][0], segments[0][-1]
    f = lambda t: displacement(segments, om, damping, t)  # noqa: E731
    fmax = max(0.0, _grid_extreme(f, t0, t_end, period, True))
    fmin = min(0.0, _grid_extreme(f, t0, t_end, period, False))
    free_max = _grid_extreme(f, t_end, t_end + 1.5 * period, period, True)
    free_min = _grid_extreme(f, t_end, t_end + 1.5 * period, period, False)
    return fmax, fmin, max(free_max, -free_min)
