"""The glass failure prediction model evaluated as itself (boomrisk.physics.glass.gfpm_*).

Checks: the small-deflection limit (centre deflection below 0.05 h) against Navier's series written
here (no code shared with the package's plate solver), E1300-type load resistances of the large-deflection plate against
independent values, monotonicity, glass type factors, the in-service record, bad input.
Tolerances: 1% where the deflection is below 0.05 h (near 0.1 h membrane tension at the centre adds 1.2-1.5%), 5% on
the large-deflection load resistances (independent values at their own discretisation).
"""

import math

import numpy as np
import pytest

from boomrisk.constants import PSF_PA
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
