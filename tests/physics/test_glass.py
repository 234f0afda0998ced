"""The glass of boomrisk.physics.glass: the glass failure prediction model evaluated as itself (gfpm_*), and the
pane's closed forms (plate stress coefficient and frequency, Weibull and log-normal strength).

Checks: the small-deflection limit (centre deflection below 0.05 h) against Navier's series written
here (no code shared with the package's plate solver), E1300-type load resistances of the large-deflection plate against
independent values, monotonicity, glass type factors, the in-service record, bad input; the plate coefficients against
the data sheet, the strength CDFs in their tails.
Tolerances: 1% where the deflection is below 0.05 h (near 0.1 h membrane tension at the centre adds 1.2-1.5%), 5% on
the large-deflection load resistances (independent values at their own discretisation); plate coefficients 1e-4 (the
data sheet's four digits); strength CDFs 1e-12 (double rounding of a few operations).
"""

import math

import numpy as np
import pytest
from scipy import special

from boomrisk.physics import glass

K, M = 2.86e-53, 7.0

PANES = [  # sides (m), nominal thickness (mm), independent linear and large-deflection LRs (Pa)
    (0.9, 0.6, 3, 1406.0, 2358.0),
    (1.2, 0.9, 4, 1063.0, 1940.0),
    (2.4, 1.5, 6, 587.0, 1126.0),
]


def _navier_risk_integral(a, b, h, exponent=M, terms=60, points=96):
    """I_m per unit pressure^m of the small-deflection plate: both faces, principal stresses, Gauss-Legendre."""
    nu, young = 0.22, 71.7e9
    rigidity = young * h**3 / (12 * (1 - nu**2))
    x, wx = np.polynomial.legendre.leggauss(points)
    xs, ys = a / 2 * (x + 1), b / 2 * (x + 1)
    weights = np.outer(wx, wx) * a * b / 4
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    wxx = np.zeros_like(X)
    wyy = np.zeros_like(X)
    wxy = np.zeros_like(X)
    for m in range(1, 2 * terms, 2):
        for n in range(1, 2 * terms, 2):
            am, bn = m * math.pi / a, n * math.pi / b
            c = 16 / (math.pi**6 * rigidity) / (m * n * (m**2 / a**2 + n**2 / b**2) ** 2)
            s = np.sin(am * X) * np.sin(bn * Y)
            wxx -= c * am**2 * s
            wyy -= c * bn**2 * s
            wxy += c * am * bn * np.cos(am * X) * np.cos(bn * Y)
    total = 0.0
    for sign in (1.0, -1.0):  # the two faces: bending stress -+ 6 M / h^2 = -+ E z / (1 - nu^2) curvature
        factor = sign * young * (h / 2) / (1 - nu**2)
        sx = factor * (wxx + nu * wyy)
        sy = factor * (wyy + nu * wxx)
        txy = factor * (1 - nu) * wxy
        centre, radius = (sx + sy) / 2, np.hypot((sx - sy) / 2, txy)
        for principal in (centre + radius, centre - radius):
            total += np.sum(weights * np.maximum(principal, 0.0) ** exponent)
    return total


@pytest.mark.parametrize("a,b,nominal,linear_lr,large_lr", PANES)
def test_small_deflection_limit_is_navier(a, b, nominal, linear_lr, large_lr):
    h = glass.minimum_thickness(nominal)
    coefficient = _navier_risk_integral(a, b, h)
    rigidity = 71.7e9 * h**3 / (12 * (1 - 0.22**2))
    # Centre deflection 0.05 h or less (Navier's alpha < 0.0102). Membrane tension at the centre (edges free
    # in-plane) first raises the risk, as 0.2 w_c / h on ln B: +1.2-1.5% near 0.1 h, so the 1% holds below 0.05 h.
    q_small = 0.05 * h * rigidity / (0.0102 * b**4)
    for duration in (3.0, 0.004):
        q = np.geomspace(q_small / 100, q_small, 5)
        linear = -np.expm1(-K * (duration / 60.0) ** (M / 16) * coefficient * q**M)
        got = glass.gfpm_probability(q, width_m=a, height_m=b, thickness_mm=nominal, duration_s=duration)
        np.testing.assert_allclose(got, linear, rtol=0.01)
    # the linear load resistance of the same series, against the independent values
    lr_linear = (glass.RISK_AT_LOAD_RESISTANCE / (K * (3 / 60) ** (M / 16) * coefficient)) ** (1 / M)
    assert lr_linear == pytest.approx(linear_lr, rel=0.01)


@pytest.mark.parametrize("a,b,nominal,linear_lr,large_lr", PANES)
def test_large_deflection_load_resistance(a, b, nominal, linear_lr, large_lr):
    lr = glass.gfpm_load_resistance(width_m=a, height_m=b, thickness_mm=nominal)
    assert lr == pytest.approx(large_lr, rel=0.05)
    p = glass.gfpm_probability(lr, width_m=b, height_m=a, thickness_mm=nominal, duration_s=3.0)  # sides swapped
    assert p == pytest.approx(0.008, rel=1e-9)
    q = np.geomspace(2.0, 3 * lr, 400)
    risk = glass.gfpm_probability(q, width_m=a, height_m=b, thickness_mm=nominal, duration_s=3.0)
    assert np.all(np.diff(risk) > 0)
    law = glass.gfpm_law(width_m=a, height_m=b, thickness_mm=nominal)
    slope = (law.log_risk_60(math.log(lr) + 1e-3) - law.log_risk_60(math.log(lr) - 1e-3)) / 2e-3
    assert 4.3 < slope < 5.2  # membrane action: well below m = 7 at the load resistance


def test_glass_type_factor_and_duration():
    kw = dict(width_m=1.2, height_m=0.9, thickness_mm=4)
    annealed = glass.gfpm_load_resistance(**kw)
    assert glass.gfpm_load_resistance(**kw, glass_type="heat-strengthened") == pytest.approx(2 * annealed, rel=1e-9)
    assert glass.gfpm_load_resistance(**kw, glass_type="fully-tempered") == pytest.approx(4 * annealed, rel=1e-9)
    # duration multiplies B by (t / 60)^(m / 16) at every load
    q = np.array([50.0, 500.0, 5000.0])
    b3 = -np.log1p(-glass.gfpm_probability(q, **kw, duration_s=3.0))
    b01 = -np.log1p(-glass.gfpm_probability(q, **kw, duration_s=0.1))
    np.testing.assert_allclose(b01 / b3, (0.1 / 3.0) ** (7 / 16), rtol=1e-9)
    # heat-treated glass: the type factor at 3 s and the type's own static-fatigue exponent below it
    for kind, n in (("heat-strengthened", 31.7), ("fully-tempered", 47.5)):
        b3 = -np.log1p(-glass.gfpm_probability(q, **kw, duration_s=3.0, glass_type=kind))
        b01 = -np.log1p(-glass.gfpm_probability(q, **kw, duration_s=0.1, glass_type=kind))
        np.testing.assert_allclose(b01 / b3, (0.1 / 3.0) ** (7 / n), rtol=1e-9)


def test_in_service_record():
    # NRC Canada: 47 fifteen-year-old windows, failure load / the P_f = 8/1000 design load: mean 2.51, SD 0.62,
    # none below 1. The GFPM's own failure-load distribution over its LR (same duration), per class: its local
    # shape at large deflection (4.6-4.8) gives a mean of about 2.5-2.6 and a COV near 0.24; a constant shape 7
    # through LR would give 1.86 and 0.17. P(none of 47 below 1) = 0.992^47 = 0.69.
    for a, b, nominal, _, _ in PANES:
        law = glass.gfpm_law(width_m=a, height_m=b, thickness_mm=nominal)
        lr = law.load_resistance()
        ratio = np.geomspace(0.05, 20, 20001)
        cdf = -np.expm1(-np.exp(law.log_risk(ratio * lr, 3.0)))
        density = np.gradient(cdf, ratio)
        mean = np.trapezoid(ratio * density, ratio)
        sd = math.sqrt(np.trapezoid((ratio - mean) ** 2 * density, ratio))
        assert 2.2 < mean < 2.9 and 0.18 < sd / mean < 0.30, (a, b, mean, sd)
        below_one = float(-np.expm1(-np.exp(law.log_risk(lr, 3.0))))
        assert below_one == pytest.approx(0.008, rel=1e-9) and (1 - below_one) ** 47 > 0.5


@pytest.mark.parametrize("kw,message", [
    (dict(thickness_mm=7), "is not a nominal thickness of the E1300 table"),
    (dict(glass_type="bulletproof"), "glass_type = 'bulletproof'"),
    (dict(width_m=-1.0), "pane sides must be finite and > 0"),
])
def test_bad_gfpm_input(kw, message):
    args = dict(width_m=0.9, height_m=0.6, thickness_mm=3) | kw
    with pytest.raises(ValueError, match=message):
        glass.gfpm_load_resistance(**args)
    with pytest.raises(ValueError, match="durations must be finite and > 0"):
        glass.gfpm_probability(1.0, width_m=0.9, height_m=0.6, thickness_mm=3, duration_s=0.0)


def test_plate_tables_from_the_disk_cache_are_the_solved_ones(tmp_path, monkeypatch):
    monkeypatch.setenv(glass.CACHE_VARIABLE, str(tmp_path))
    glass._plate_table.cache_clear()
    solved = glass.gfpm_law(width_m=0.9, height_m=0.6, thickness_mm=3)
    assert len(list(tmp_path.glob("plate-*.npz"))) == 1
    glass._plate_table.cache_clear()
    cached = glass.gfpm_law(width_m=0.9, height_m=0.6, thickness_mm=3)
    assert cached.digest == solved.digest and np.array_equal(cached.table, solved.table)
    next(tmp_path.glob("plate-*.npz")).write_bytes(b"not a table")  # a damaged file is solved again
    glass._plate_table.cache_clear()
    assert glass.gfpm_law(width_m=0.9, height_m=0.6, thickness_mm=3).digest == solved.digest
    glass._plate_table.cache_clear()


@pytest.mark.parametrize("poisson,values", [(0.3, (0.2873, 0.3761, 0.6101, 0.7477, 0.7500)),
                                             (0.22, (0.2696, 0.3596, 0.6017, 0.7476, 0.7500))])
def test_plate_stress_coefficient_matches_the_data_sheet(poisson, values):
    got = [glass.plate_stress_coefficient(r, poisson) for r in (1, 1.2, 2, 5, 50)]
    np.testing.assert_allclose(got, values, atol=1e-4)


def test_plate_frequency_is_the_formula():
    # Independently: omega = pi^2 (1/a^2 + 1/b^2) sqrt(D / (rho h)) (Kirchhoff plate, mode (1, 1)).
    a, b, h = 0.9, 0.6, glass.minimum_thickness(3)
    rigidity = 71.7e9 * h**3 / (12 * (1 - 0.22**2))
    omega = math.pi**2 * (1 / a**2 + 1 / b**2) * math.sqrt(rigidity / (2500 * h))
    assert glass.plate_frequency(a, b, h) == pytest.approx(omega / (2 * math.pi), rel=1e-14)
    assert glass.minimum_thickness(3) == 2.92e-3 and glass.minimum_thickness(22) == 21.44e-3


def test_weibull_strength_at_the_load_resistance_and_its_duration_gain():
    lr, beta = 2000.0, 7.0
    q0 = glass.weibull_scale(lr, 3.0, beta)
    assert abs(math.exp(glass.weibull_log_cdf(lr, q0, beta)) - 0.008) < 1e-12
    # breakage.md 2.2: x1.24 at 0.1 s, x1.43 at 0.01 s (n = 16)
    assert glass.weibull_scale(lr, 0.1, beta) / q0 == pytest.approx(30 ** (1 / 16), rel=1e-14)
    assert round(30 ** (1 / 16), 2) == 1.24 and round(300 ** (1 / 16), 2) == 1.43


@pytest.mark.parametrize("q", [1e-300, 1e-200, 1e-40, 1e-5, 0.3, 3.0, 30.0])
def test_strength_cdfs_keep_their_precision_in_the_tail(q):
    # ln F against its exact expressions: beta ln q (q0 = 1) where F is below double precision, ln(1 - e^-z) else.
    beta = 7.0
    z = q**beta
    exact = beta * math.log(q) if z < 1e-200 else math.log(-math.expm1(-z)) if z > 0 else beta * math.log(q)
    assert glass.weibull_log_cdf(q, 1.0, beta) == pytest.approx(exact, rel=1e-12)
    assert glass.lognormal_log_cdf(q, 1.0, 0.5) == pytest.approx(special.log_ndtr(math.log(q) / 0.5), rel=1e-12)
