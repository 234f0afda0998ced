"""The quadratures of boomrisk.physics.quadrature: the overpressure integrated out of the strength laws and of the
GFPM risk, against closed forms, adaptive integration and the sum written out term by term."""

import math

import numpy as np
import pytest
from helpers import SIGMA_P, SIGMA_R
from scipy import special

from boomrisk.constants import PSF_PA
from boomrisk.physics import glass
from boomrisk.physics.quadrature import integrated_break_probability, strength_integral
from boomrisk.study.parameter import parse_parameter


def test_overpressure_integrated_out_against_quad():
    # G(s, v) = E_p[1 - exp(-exp(Lambda(ln p + l) + v))], s = ln(x_m L1): the table read bilinearly against
    # scipy's adaptive quadrature over the log-normal p, in the linear and the large-deflection regime.
    from scipy import integrate, stats

    from boomrisk.physics.quadrature import risk_integral
    from boomrisk.study.parameter import parse_parameter

    law = glass.gfpm_law(width_m=2.4, height_m=1.5, thickness_mm=6)
    sigma, median = 0.3, 1.5
    parameter = parse_parameter("boom.overpressure_psf", {"dist": "lognorm", "s": sigma, "scale": median})
    table = risk_integral(law, parameter, PSF_PA, (math.log(20.0), math.log(5000.0)), (-6.0, 6.0))
    assert table.error < 5e-3
    for load, v in ((40.0, -3.0), (150.0, -1.7), (600.0, -1.0), (1500.0, 0.5), (3000.0, 4.0)):
        s = math.log(load)
        def integrand(z):
            log_b = law.log_risk_60(s + sigma * z) + v
            return -math.expm1(-math.exp(min(log_b, 700.0))) * stats.norm.pdf(z)
        exact = integrate.quad(integrand, -38, 38, points=[-5, 0, 5], limit=500, epsabs=0, epsrel=1e-9)[0]
        got = float(table.read(s, v))
        assert got == pytest.approx(exact, rel=table.error + 1e-6), (load, v, got, exact)
    assert float(table.read(-math.inf, 0.0)) == 0.0


def test_risk_g_against_the_sum_term_by_term():
    # The GFPM table's inner sum takes 1 - exp(-B) as B below B = e^-32 and as 1 above B = 40; against the sum
    # written out term by term, over rows wholly in either range, across both ends and between.
    from boomrisk.physics.quadrature import _risk_g

    rng = np.random.default_rng(5)
    lam = np.sort(rng.uniform(-80.0, 20.0, size=(40, 300)), axis=1)
    lam[0] = np.linspace(-90.0, -60.0, 300)  # every term linear
    lam[1] = np.linspace(10.0, 30.0, 300)  # every term 1
    weight = rng.uniform(0.0, 1.0, 300)
    weight /= weight.sum()
    v = np.linspace(-40.0, 40.0, 33)
    got = _risk_g(lam, v, weight)
    for j, vj in enumerate(v):
        expected = np.array([math.fsum(w * -math.expm1(-math.exp(min(x + vj, 700.0))) for x, w in zip(row, weight))
                             for row in lam])
        np.testing.assert_allclose(got[:, j], expected, rtol=1e-13, atol=0.0)


def test_quadrature_matches_the_lognormal_closed_form_per_sample():
    pressure = parse_parameter("boom.overpressure_psf", {"dist": "lognorm", "s": SIGMA_P, "scale": 1.5})
    table = strength_integral(False, SIGMA_R, pressure, 47.880)
    t = np.linspace(-60, 8, 200)
    exact = special.ndtr(t / math.sqrt(1 + (SIGMA_P / SIGMA_R) ** 2))
    keep = exact > 1e-30
    got = integrated_break_probability(t, table)
    assert np.max(np.abs(got[keep] / exact[keep] - 1)) <= table.error <= 1e-5
    # a Weibull strength in its linear regime: G = w E[y^beta] = w exp(beta^2 sigma^2 / 2) exactly
    weibull = strength_integral(True, 7.0, pressure, 47.880)
    w = np.array([1e-40, 1e-30, 1e-20, 1e-15])
    np.testing.assert_allclose(integrated_break_probability(w, weibull), w * math.exp(49 * SIGMA_P**2 / 2),
                               rtol=1e-9)


@pytest.mark.parametrize("spec", [{"dist": "uniform", "loc": 0.5, "scale": 2.0},
                                  {"dist": "gamma", "a": 2.0, "scale": 1.0},
                                  {"dist": "lognorm", "s": 0.3, "scale": 1.5, "bounds": [0.8, 4.0]}])
def test_quadrature_for_other_overpressure_laws_against_adaptive_integration(spec):
    from scipy import integrate

    pressure = parse_parameter("boom.overpressure_psf", spec)
    table = strength_integral(True, 7.0, pressure, 47.880)
    median = float(pressure.ppf(np.array([0.5]))[0])
    lo, hi = pressure.support()
    mass = pressure.cdf_range[1] - pressure.cdf_range[0]
    for w in (1e-6, 0.3, 5.0):
        exact = integrate.quad(lambda x: -math.expm1(-w * (x / median) ** 7) * pressure.dist.pdf(x) / mass,
                               lo, hi, epsabs=0, epsrel=1e-12, limit=400)[0]
        assert integrated_break_probability(w, table) == pytest.approx(exact, rel=max(table.error, 1e-9) * 2)
