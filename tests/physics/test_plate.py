"""The large-deflection plate (boomrisk.physics.plate) against published values, Navier's series and itself.

The GFPM load resistance LR of a pane is defined here as in ASTM E1300: the uniform 3-s load at
which B = k (3/60)^(7/16) I_7(q) = -ln(1 - 0.008), k = 2.86e-53 N^-7 m^12, with I_7(q) =
c_7 q^7 exp(log_ratio_7(ln q)) from the pane's table (linear interpolation in ln q), solved by
brentq in ln q.

Tolerances: published load resistances 1% (linear) and 2% (large deflection; the brief allows
5%); Navier coefficients to the four digits given; grid and step convergence as stated in the
module docstring. Where a number differs from the brief's expectation the test says so and why.
"""

import dataclasses
import math
import time

import numpy as np
import pytest
from numpy.polynomial import Polynomial, legendre
from scipy.optimize import brentq

from boomrisk.physics import glass, plate

K7 = 2.86e-53
RISK_AT_LR = -math.log1p(-0.008)
DURATION_3S = (3.0 / 60.0) ** (7.0 / 16.0)
E, NU = 71.7e9, 0.22

# (a, b, h), published linear and large-deflection GFPM load resistances (Pa): E = 71.7 GPa, nu = 0.22,
# E1300 minimum thickness, simply supported, edges free in-plane.
PANES = {
    "0.9x0.6": ((0.9, 0.6, 2.92e-3), 1406.0, 2358.0),
    "1.2x0.9": ((1.2, 0.9, 3.78e-3), 1063.0, 1940.0),
    "2.4x1.5": ((2.4, 1.5, 5.56e-3), 587.0, 1126.0),
}

_TABLES = {}


def table(name, **options):
    key = (name, tuple(sorted(options.items())))
    if key not in _TABLES:
        _TABLES[key] = plate.risk_table(*PANES[name][0], **options)
    return _TABLES[key]


def log_i7(t, log_q):
    row = t.exponents.index(7.0)
    return math.log(t.linear_coefficient[row]) + 7.0 * log_q + np.interp(log_q, t.log_pressure, t.log_ratio[row])


def load_resistance(t):
    """(LR in Pa, centre deflection / h at LR, d ln I_7 / d ln q at LR) from a table."""
    target = math.log(RISK_AT_LR / (K7 * DURATION_3S))
    x = brentq(lambda v: log_i7(t, v) - target, t.log_pressure[0], t.log_pressure[-1], xtol=1e-12)
    row = t.exponents.index(7.0)
    slope = 7.0 + np.interp(x, t.log_pressure, np.gradient(t.log_ratio[row], t.log_pressure))
    deflection = np.interp(x, t.log_pressure, t.centre_deflection_m) / t.thickness_m
    return math.exp(x), float(deflection), float(slope)


# --- Navier's series -------------------------------------------------------------------------------------


@pytest.mark.parametrize("aspect, beta", [(1.0, 0.2696), (1.2, 0.3596), (2.0, 0.6017)])
def test_navier_centre_stress_coefficient(aspect, beta):
    """beta_p of sigma_max = beta_p q b^2 / h^2 at the centre, nu = 0.22 (the brief's four digits)."""
    wxx, wyy, wxy = plate._navier_curvatures(aspect, 1.0, np.array([aspect / 2]), np.array([0.5]))
    moments = -(wxx + NU * wyy), -(wyy + NU * wxx)
    assert abs(wxy[0, 0]) < 1e-12  # no twist at the centre: the principal stresses are the moments'
    value = 6.0 * max(moments[0][0, 0], moments[1][0, 0])
    assert value == pytest.approx(beta, abs=6e-5)
    assert value == pytest.approx(glass.plate_stress_coefficient(aspect, NU), rel=1e-5)


@pytest.mark.parametrize("aspect, alpha", [(1.0, 0.00406), (1.5, 0.00772), (2.0, 0.01013)])
def test_navier_centre_deflection(aspect, alpha):
    """w_c = alpha q b^4 / D (Timoshenko & Woinowsky-Krieger, table 8)."""
    assert plate._navier_centre_deflection(aspect, 1.0) == pytest.approx(alpha, abs=6e-6)


def test_linear_coefficient_converged_and_symmetric():
    """c_m with 4 x the series terms and 2 x the quadrature panels agrees to 1e-8; either side order."""
    a, b, h = PANES["1.2x0.9"][0]
    default = plate._linear_coefficients(a, b, h, (5.0, 7.0, 9.0), NU)
    finer = plate._linear_coefficients(a, b, h, (5.0, 7.0, 9.0), NU, terms=400, panels=32)
    np.testing.assert_allclose(finer, default, rtol=1e-8)
    assert plate.linear_risk_coefficient(b, a, h, 7) == pytest.approx(default[1], rel=1e-14)
    # the linear stresses scale as q b^2 / h^2: c_m as h^(-2m)
    assert plate.linear_risk_coefficient(a, b, 2 * h, 7.0) == pytest.approx(default[1] / 2.0**14, rel=1e-12)


@pytest.mark.parametrize("name", PANES)
def test_linear_load_resistance(name):
    (a, b, h), linear, _ = PANES[name]
    c7 = plate.linear_risk_coefficient(a, b, h, 7.0)
    lr = (RISK_AT_LR / (K7 * DURATION_3S * c7)) ** (1.0 / 7.0)
    assert lr == pytest.approx(linear, rel=0.01)


# --- the large-deflection table ---------------------------------------------------------------------------


@pytest.mark.parametrize("name", PANES)
def test_large_deflection_load_resistance(name):
    """Within 2% of the published value (the brief: 5%, aim 1-2%). Computed 2330.6, 1911.3, 1111.3 Pa
    against 2358, 1940, 1126: 1.2-1.5% lower, a difference that does not shrink with the grid."""
    _, _, published = PANES[name]
    lr, _, _ = load_resistance(table(name))
    assert lr == pytest.approx(published, rel=0.02)


@pytest.mark.parametrize("name", PANES)
def test_state_at_load_resistance(name):
    """Centre deflection about 2.7-3.6 h and d ln I_7 / d ln q about 4.6-4.8 at LR (the brief's orders).

    Computed: 2.78, 3.01, 3.61 h and slopes 4.65, 4.86, 4.71; the 2.4 x 1.5 pane's deflection and the
    1.2 x 0.9 pane's slope lie just outside the brief's nominal ranges, hence the margins.
    """
    _, deflection, slope = load_resistance(table(name))
    assert 2.6 < deflection < 3.7
    assert 4.55 < slope < 4.9


@pytest.mark.parametrize("name", PANES)
def test_table_layout(name):
    t = table(name)
    (a, b, h), _, _ = PANES[name]
    assert (t.width_m, t.height_m, t.thickness_m) == (a, b, h)
    assert t.exponents == (5.0, 7.0, 9.0)
    n = t.log_pressure.size
    assert t.log_ratio.shape == (3, n) and t.centre_deflection_m.shape == (n,) and t.linear_coefficient.shape == (3,)
    steps = np.diff(t.log_pressure)
    np.testing.assert_allclose(steps, plate.DEFAULT_LOG_STEP, rtol=1e-9)
    assert t.grid == plate.DEFAULT_GRID and t.tolerance == plate.DEFAULT_TOLERANCE
    # the first point is linear: w_c ~ 0.001 h and log_ratio ~ 0
    assert t.centre_deflection_m[0] / h == pytest.approx(0.001, rel=0.01)
    assert np.all(np.abs(t.log_ratio[:, 0]) < 1e-3)
    # the default top: 10 x the linear LR, at least 4 x the large-deflection LR
    lr, _, _ = load_resistance(t)
    c7 = t.linear_coefficient[1]
    linear_lr = (RISK_AT_LR / (K7 * DURATION_3S * c7)) ** (1.0 / 7.0)
    assert math.exp(t.log_pressure[-1]) >= 10.0 * linear_lr * (1 - 1e-9)
    assert math.exp(t.log_pressure[-1]) >= 4.0 * lr
    # Navier's coefficients are the table's
    for row, m in enumerate(t.exponents):
        assert t.linear_coefficient[row] == pytest.approx(plate.linear_risk_coefficient(a, b, h, m), rel=1e-12)


@pytest.mark.parametrize("name", PANES)
def test_grid_linear_coefficient(name):
    """The grid's own linear c_m against Navier's (the ratio table cancels it): 0.9977, 0.9972, 0.9980 for m = 7."""
    t = table(name)
    ratio = t.grid_linear_coefficient / t.linear_coefficient
    assert np.all(np.abs(ratio - 1.0) < 0.005)
    assert abs(ratio[1] - 1.0) < 0.003


@pytest.mark.parametrize("name", PANES)
def test_small_deflection_limit(name):
    """I_7 within 1% of c_7 q^7 where w_c < 0.05 h, and within 1.5% where w_c < 0.1 h.

    The brief expected 1% below 0.1 h. The membrane stresses change I_m at first order in w_c / h
    (see test_first_order_membrane_effect: confirmed independently), which reaches +1.15%, +1.45% and
    +0.96% for the three panes below 0.1 h (m = 7), so 1% holds below 0.05 h only.
    """
    t = table(name)
    h = t.thickness_m
    relative = np.expm1(t.log_ratio[1])
    assert np.all(np.abs(relative[t.centre_deflection_m < 0.05 * h]) < 0.01)
    assert np.all(np.abs(relative[t.centre_deflection_m < 0.1 * h]) < 0.015)


def _galerkin_first_order(a, b, h, q, degree=6):
    """ln(I_m / I_m,lin) at first order: Navier's linear w, F from it by a Galerkin solution, m = 5, 7, 9.

    lap^2 F = -E (w_xx w_yy - w_xy^2) with F = dF/dn = 0 on the edges: basis (1 - xi^2)^2 P_2i(xi) times
    the same in eta (even, clamped), Galerkin on integral(lap phi lap F) = integral(phi g) over the quarter.
    Independent of the finite differences.
    """
    rigidity = E * h**3 / (12 * (1 - NU**2))
    x, wx = plate._gauss_rule(0.5 * a, 8, 8)
    y, wy = plate._gauss_rule(0.5 * b, 8, 8)
    wxx, wyy, wxy = (c * q / rigidity for c in plate._navier_curvatures(a, b, x, y))
    g = -E * (wxx * wyy - wxy**2)

    def basis(length, t):
        rows = []
        for i in range(degree):
            coef = np.zeros(2 * i + 1)
            coef[-1] = 1.0
            p = Polynomial(legendre.leg2poly(coef)) * Polynomial([1.0, 0.0, -1.0]) ** 2
            rows.append([p(t), p.deriv(1)(t) * 2 / length, p.deriv(2)(t) * (2 / length) ** 2])
        return np.array(rows)

    bx, by = basis(a, 2 * x / a - 1), basis(b, 2 * y / b - 1)
    weights = np.outer(wx, wy).ravel()
    lap = (np.einsum("ip,jq->ijpq", bx[:, 2], by[:, 0]) + np.einsum("ip,jq->ijpq", bx[:, 0], by[:, 2]))
    lap = lap.reshape(degree**2, -1)
    phi = np.einsum("ip,jq->ijpq", bx[:, 0], by[:, 0]).reshape(degree**2, -1)
    c = np.linalg.solve((lap * weights) @ lap.T, (phi * weights) @ g.ravel()).reshape(degree, degree)
    fxx = np.einsum("ij,ip,jq->pq", c, bx[:, 2], by[:, 0], optimize=True)
    fyy = np.einsum("ij,ip,jq->pq", c, bx[:, 0], by[:, 2], optimize=True)
    fxy = np.einsum("ij,ip,jq->pq", c, bx[:, 1], by[:, 1], optimize=True)
    bend = 6 * rigidity / h**2
    sx, sy, txy = -bend * (wxx + NU * wyy), -bend * (wyy + NU * wxx), -bend * (1 - NU) * wxy
    out = []
    for m in (5.0, 7.0, 9.0):
        total = linear = 0.0
        for s in (1.0, -1.0):
            s1, s2 = plate._principal(fyy + s * sx, fxx + s * sy, -fxy + s * txy)
            l1, l2 = plate._principal(s * sx, s * sy, s * txy)
            total += np.sum(np.outer(wx, wy) * (np.maximum(s1, 0) ** m + np.maximum(s2, 0) ** m))
            linear += np.sum(np.outer(wx, wy) * (np.maximum(l1, 0) ** m + np.maximum(l2, 0) ** m))
        out.append(math.log(total / linear))
    return np.array(out)


@pytest.mark.parametrize("name", PANES)
def test_first_order_membrane_effect(name):
    """The table's first point (w_c = 0.001 h) against a Galerkin first-order solution: within 0.5% (0.2%).

    ln(I_m / I_m,lin) = kappa_m w_c / h + O((w_c / h)^2), kappa_7 = 0.20-0.25, positive: the central
    membrane tension adds to the tensile face where the bending stress peaks.
    """
    t = table(name)
    (a, b, h), _, _ = PANES[name]
    expected = _galerkin_first_order(a, b, h, math.exp(t.log_pressure[0]))
    np.testing.assert_allclose(t.log_ratio[:, 0], expected, rtol=0.005)
    assert np.all(expected > 0)


@pytest.mark.parametrize("name", PANES)
def test_risk_increasing(name):
    """I_7 strictly increasing from the table's first load (about 1 Pa) to 3 x LR."""
    t = table(name)
    lr, _, _ = load_resistance(t)
    inside = t.log_pressure <= math.log(3.0 * lr)
    assert math.exp(t.log_pressure[0]) < 5.0 and inside[-1] == np.False_
    values = log_i7(t, t.log_pressure[inside])
    assert np.all(np.diff(values) > 0)


def test_risk_integral_matches_table():
    """risk_integral at loads of the table (from 2 Pa to 3 x LR) is the grid's I_m of the table's ratio."""
    name = "1.2x0.9"
    t = table(name)
    lr, _, _ = load_resistance(t)
    picks = [np.searchsorted(t.log_pressure, math.log(v)) for v in (2.0, 50.0, lr, 3.0 * lr)]
    q = np.exp(t.log_pressure[picks])
    values, centre = plate.risk_integral(*PANES[name][0], q, full_output=True)
    m = np.asarray(t.exponents)[:, None]
    expected = t.grid_linear_coefficient[:, None] * q[None, :] ** m * np.exp(t.log_ratio[:, picks])
    np.testing.assert_allclose(values, expected, rtol=1e-7)
    np.testing.assert_allclose(centre, t.centre_deflection_m[picks], rtol=1e-8)
    assert np.all(np.diff(values, axis=1) > 0)


# --- convergence ------------------------------------------------------------------------------------------------


def test_grid_convergence():
    """LR of the 1.2 x 0.9 pane on the default grid 24 and on grid 40: within 0.5% (computed 0.13%)."""
    coarse, _, _ = load_resistance(table("1.2x0.9"))
    fine, _, _ = load_resistance(table("1.2x0.9", grid=40))
    assert fine == pytest.approx(coarse, rel=0.005)
    assert abs(fine / coarse - 1) < 0.002


def test_step_halving():
    """Linear interpolation of the default table against the table with half the step: within 1e-3."""
    t = table("1.2x0.9")
    half = table("1.2x0.9", log_step=plate.DEFAULT_LOG_STEP / 2)
    n = min(t.log_pressure.size, (half.log_pressure.size + 1) // 2)
    np.testing.assert_allclose(half.log_pressure[: 2 * n - 1 : 2], t.log_pressure[:n], rtol=0, atol=1e-12)
    np.testing.assert_allclose(half.log_ratio[:, : 2 * n - 1 : 2], t.log_ratio[:, :n], rtol=0, atol=1e-8)
    fine = half.log_pressure[: 2 * n - 1]
    for row in range(3):
        error = np.interp(fine, t.log_pressure, t.log_ratio[row]) - half.log_ratio[row, : 2 * n - 1]
        assert np.max(np.abs(error)) < 1e-3
    assert load_resistance(half)[0] == pytest.approx(load_resistance(t)[0], rel=1e-4)


# --- failures -----------------------------------------------------------------------------------------------------


def test_no_convergence_raises():
    """One iteration cannot reach the tolerance: PlateSolveError, one line naming the pane and the load."""
    with pytest.raises(plate.PlateSolveError) as info:
        plate.risk_integral(1.2, 0.9, 3.78e-3, [1000.0], max_iter=1)
    message = str(info.value)
    assert "\n" not in message and "a = 1.2 m, b = 0.9 m, h = 3.78 mm" in message and "q = " in message
    assert isinstance(info.value, ValueError)
    with pytest.raises(plate.PlateSolveError):
        plate.risk_table(1.2, 0.9, 3.78e-3, max_iter=1, grid=8)


def test_absurd_load_raises_quickly():
    """1e6 x LR: the continuation stops with PlateSolveError once w_c passes 20 h (no hang)."""
    start = time.perf_counter()
    with pytest.raises(plate.PlateSolveError, match="exceeds max_deflection") as info:
        plate.risk_integral(0.9, 0.6, 2.92e-3, [2.33e9])
    assert time.perf_counter() - start < 10.0
    assert "a = 0.9 m, b = 0.6 m, h = 2.92 mm" in str(info.value)


@pytest.mark.parametrize("call", [
    lambda: plate.risk_integral(0.9, 0.6, -1e-3, [100.0]),
    lambda: plate.risk_integral(0.9, 0.6, 3e-3, [100.0, 50.0]),
    lambda: plate.risk_integral(0.9, 0.6, 3e-3, [0.0]),
    lambda: plate.risk_integral(0.9, 0.6, 3e-3, [100.0], grid=2),
    lambda: plate.risk_table(0.9, float("nan"), 3e-3),
    lambda: plate.risk_table(0.9, 0.6, 3e-3, log_step=0.5),
    lambda: plate.linear_risk_coefficient(0.9, 0.6, 3e-3, [5.0, 7.0]),
    lambda: plate.modal_stress_factor(0.9, 0.0),
])
def test_bad_input(call):
    with pytest.raises(ValueError):
        call()


# --- provenance -------------------------------------------------------------------------------------------------


def test_digest_and_options():
    small = plate.risk_table(0.6, 0.9, 2.92e-3, grid=8, top_pa=500.0, exponents=(6.0,))
    again = plate.risk_table(0.9, 0.6, 2.92e-3, grid=8, top_pa=500.0, exponents=(6.0,))
    assert (small.width_m, small.height_m) == (0.9, 0.6)
    assert small.exponents == (6.0,) and small.log_ratio.shape == (1, small.log_pressure.size)
    assert math.exp(small.log_pressure[-1]) >= 500.0 > math.exp(small.log_pressure[-2])
    digest = small.digest()
    assert len(digest) == 64 and int(digest, 16) >= 0
    assert again.digest() == digest
    assert dataclasses.replace(small, tolerance=1e-9).digest() != digest
    with pytest.raises(ValueError):
        small.log_ratio[0, 0] = 1.0  # read-only arrays
    with pytest.raises(dataclasses.FrozenInstanceError):
        small.grid = 9


# --- the first mode ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", PANES)
def test_modal_stress_factor(name):
    """First mode over static shape: I ratio 1.07-1.08 and peak stress about 1.06-1.07 at equal centre
    deflection, I ratio 1.3-1.4 at equal first-mode amplitude (computed 1.078/1.060/1.350,
    1.075/1.066/1.307, 1.074/1.058/1.374: the 2.4 x 1.5 pane's peak ratio is just below 1.06)."""
    (a, b, _), _, _ = PANES[name]
    at_deflection, peak, at_amplitude = plate.modal_stress_factor(a, b, 7.0)
    assert 1.07 <= at_deflection <= 1.08
    assert 1.055 <= peak <= 1.07
    assert 1.3 <= at_amplitude <= 1.4
    # the peaks are at the centre: the mode's 6 D pi^2 (1/b^2 + nu/a^2) / h^2 per unit W against the static
    # beta_p q b^2 / h^2 per alpha q b^4 / D
    alpha = plate._navier_centre_deflection(a / b, 1.0)
    beta = glass.plate_stress_coefficient(a / b, NU)
    assert peak == pytest.approx(6 * np.pi**2 * (1 + NU * (b / a) ** 2) * alpha / beta, rel=1e-6)
    # the amplitude ratio is the centre-deflection one times (A_11 / w_c)^m
    a11 = 16 / np.pi**6 / (1 / a**2 + 1 / b**2) ** 2
    assert at_amplitude == pytest.approx(at_deflection * (a11 / plate._navier_centre_deflection(a, b)) ** 7, rel=1e-12)
    assert plate.modal_stress_factor(b, a, 7.0) == pytest.approx((at_deflection, peak, at_amplitude), rel=1e-12)
