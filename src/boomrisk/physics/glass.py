"""Window glass: pane frequency, plate stress, and strength distributions with load duration.

Small pure functions, arrays in and arrays out (numpy broadcasting). Pressures in Pa,
lengths in m unless a name says otherwise, durations in s. The strength R of a pane is the
uniform static-equivalent pressure at which it breaks under a load of duration t; its CDF
F_R(q) is the probability that a load q breaks it. CDFs are evaluated without underflow or
loss of precision down to 1e-300 (``-expm1`` and logarithms for the Weibull, ``log_ndtr``
for the log-normal), and each has a log form for probabilities below the smallest double.

References
----------
.. [1] ``shared/docs/breakage.md``, sections 2.1-2.5 (ASTM E1300 / GFPM as written out in the
   Drasil GlassBR requirements; NCSEA design-guide values; small-deflection plate theory).
.. [2] ``shared/docs/literature.md``, section 3.1 (the plate frequency formula and its constants).
.. [3] S. Timoshenko and S. Woinowsky-Krieger, *Theory of Plates and Shells*, 2nd ed., 1959,
   section 30 (Navier's solution for the simply supported rectangular plate).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import special

__all__ = [
    "PSF",
    "YOUNG_MODULUS",
    "POISSON",
    "DENSITY",
    "MINIMUM_THICKNESS_MM",
    "GLASS_TYPES",
    "BREAKS_AT_LOAD_RESISTANCE",
    "minimum_thickness",
    "plate_frequency",
    "plate_stress_coefficient",
    "plate_load_resistance",
    "weibull_scale",
    "weibull_log_cdf",
    "lognormal_log_cdf",
]

#: One pound per square foot in Pa, as the data sheet and the issue state it (breakage.md 1).
PSF = 47.880

#: Glass constants of the plate formula (literature.md 3.1; breakage.md 2.1): Pa, -, kg/m^3.
YOUNG_MODULUS = 71.7e9
POISSON = 0.22
DENSITY = 2500.0

#: ASTM E1300 nominal -> minimum thickness, mm (breakage.md 2.1) [stated].
MINIMUM_THICKNESS_MM = {2.5: 2.16, 2.7: 2.59, 3.0: 2.92, 4.0: 3.78, 5.0: 4.57, 6.0: 5.56, 8.0: 7.42, 10.0: 9.02,
                        12.0: 11.91, 16.0: 15.09, 19.0: 18.26, 22.0: 21.44}

#: Per glass type (breakage.md 2.3, NCSEA) [stated]: surface stress at 3 s for 8 breaks in 1000 (Pa),
#: the static-fatigue duration exponent n, the strength COV; and the GFPM glass type factor (2.1).
GLASS_TYPES = {
    "annealed": {"surface_stress_pa": 23.3e6, "duration_exponent": 16.0, "cov": 0.22, "type_factor": 1.0},
    "heat-strengthened": {"surface_stress_pa": 46.6e6, "duration_exponent": 31.7, "cov": 0.15, "type_factor": 2.0},
    "fully-tempered": {"surface_stress_pa": 93.1e6, "duration_exponent": 47.5, "cov": 0.10, "type_factor": 4.0},
}

#: E1300's load resistance is the uniform 3-s load at which 8 panes in 1000 break (breakage.md 2.1).
BREAKS_AT_LOAD_RESISTANCE = 0.008
LOAD_RESISTANCE_DURATION_S = 3.0


def minimum_thickness(nominal_mm) -> float:
    """Minimum thickness (m) of a nominal thickness in mm, from the E1300 table (breakage.md 2.1).

    Raises
    ------
    ValueError
        A nominal thickness that is not in the table (the message lists the table).
    """
    try:
        return MINIMUM_THICKNESS_MM[float(nominal_mm)] * 1e-3
    except (KeyError, TypeError, ValueError):
        raise ValueError(f"thickness_mm = {nominal_mm!r} is not a nominal thickness of the E1300 table "
                         f"({', '.join(f'{k:g}' for k in MINIMUM_THICKNESS_MM)} mm)") from None


def plate_frequency(width_m, height_m, thickness_m, young=YOUNG_MODULUS, poisson=POISSON, density=DENSITY):
    """Fundamental frequency f11 (Hz) of a simply supported rectangular plate (literature.md 3.1).

    f11 = (pi / 2) (1/a^2 + 1/b^2) sqrt(D / (rho h)), D = E h^3 / (12 (1 - nu^2)).

    Parameters
    ----------
    width_m, height_m : array_like
        Sides a and b of the pane. [m]
    thickness_m : array_like
        Thickness h (the minimum thickness of a nominal one). [m]
    """
    a, b, h = (np.asarray(v, dtype=float) for v in (width_m, height_m, thickness_m))
    rigidity = young * h**3 / (12.0 * (1.0 - poisson**2))
    return 0.5 * np.pi * (1.0 / a**2 + 1.0 / b**2) * np.sqrt(rigidity / (density * h))


def plate_stress_coefficient(aspect, poisson=POISSON, terms=101) -> float:
    """beta_p of sigma_max = beta_p q b^2 / h^2 at the centre of a simply supported plate, a/b = ``aspect`` >= 1.

    Navier's double sine series (breakage.md 2.4; Timoshenko & Woinowsky-Krieger section 30)
    for the bending moments at the centre,
    M_x = 16 q / pi^4 sum_{m,n odd} (-1)^((m+n)/2 - 1) (m^2/a^2 + nu n^2/b^2) / (m n (m^2/a^2 + n^2/b^2)^2)
    and M_y alike, summed over ``terms`` odd m and n; sigma_max = 6 max(M_x, M_y) / h^2.
    With 101 x 101 terms: 0.2873, 0.3761, 0.6101, 0.7477, 0.7500 at a/b = 1, 1.2, 2, 5, 50 for
    nu = 0.3 (the handbook values), as the data sheet gives.
    """
    if not aspect >= 1.0:
        raise ValueError(f"aspect = {aspect!r}: give the sides with a >= b (aspect a/b >= 1)")
    k = 2 * np.arange(terms) + 1.0
    m, n = np.meshgrid(k, k, indexing="ij")
    sign = np.where(((m - 1) / 2 + (n - 1) / 2) % 2 == 0, 1.0, -1.0)
    x2 = (m / aspect) ** 2  # b = 1: m^2 / a^2
    y2 = n**2
    denominator = m * n * (x2 + y2) ** 2
    moment_x = 16.0 / np.pi**4 * np.sum(sign * (x2 + poisson * y2) / denominator)
    moment_y = 16.0 / np.pi**4 * np.sum(sign * (poisson * x2 + y2) / denominator)
    return 6.0 * max(moment_x, moment_y)


def plate_load_resistance(width_m, height_m, thickness_m, glass_type="annealed", poisson=POISSON) -> float:
    """A 3-s load resistance (Pa) from small-deflection plate stress: LR = sigma_3s h^2 / (beta_p b^2).

    sigma_3s is the NCSEA surface stress at 3 s for 8 breaks in 1000 of the glass type
    (breakage.md 2.3), beta_p from :func:`plate_stress_coefficient` (2.4), b the shorter side.
    Membrane action at large deflection lowers the real stress, so this is a **lower bound** on
    the load resistance (conservative), and at it the deflection is many thicknesses.
    """
    a, b = max(width_m, height_m), min(width_m, height_m)
    sigma = GLASS_TYPES[glass_type]["surface_stress_pa"]
    return sigma * thickness_m**2 / (plate_stress_coefficient(a / b, poisson) * b**2)


def weibull_scale(load_resistance_pa, duration_s, shape, duration_exponent=16.0):
    """Scale q0 (Pa) of the Weibull strength at load duration t (breakage.md 2.2).

    q0 = LR (3 s / t)^(1/n) / (-ln(1 - 0.008))^(1/beta): F_R(LR) = 0.008 at t = 3 s, and
    strength grows as t^(-1/n) for shorter loads (n = 16 for annealed glass).
    """
    lr, t = np.asarray(load_resistance_pa, dtype=float), np.asarray(duration_s, dtype=float)
    gain = (LOAD_RESISTANCE_DURATION_S / t) ** (1.0 / duration_exponent)
    return lr * gain / (-math.log1p(-BREAKS_AT_LOAD_RESISTANCE)) ** (1.0 / shape)


def weibull_log_cdf(load, scale, shape):
    """ln F_R(q) of the Weibull strength, F_R(q) = 1 - exp(-(q / q0)^beta) (breakage.md 2.2).

    Exact to rounding for every q >= 0: z = (q/q0)^beta is formed in logs, ln F = ln(-expm1(-z))
    for z >= 1e-8 and beta ln(q/q0) + ln1p(-z/2 + z^2/6) below (the series of (1 - e^-z) / z,
    whose next term is below 1e-25). F = 0 (ln F = -inf) at q = 0.
    """
    q, q0 = np.broadcast_arrays(np.asarray(load, dtype=float), np.asarray(scale, dtype=float))
    with np.errstate(divide="ignore"):
        log_z = shape * (np.log(q) - np.log(q0))
    z = np.exp(np.minimum(log_z, 700.0))
    small = log_z < math.log(1e-8)
    with np.errstate(divide="ignore", invalid="ignore"):
        big = np.log(-np.expm1(-z))
        tiny = log_z + np.log1p(-z / 2.0 + z * z / 6.0)
    return np.where(small, tiny, big)


def lognormal_log_cdf(load, median, sigma_ln):
    """ln F_R(q) of a log-normal strength, ln R ~ N(ln median, sigma_ln^2), by ``log_ndtr`` (exact in the tail)."""
    q = np.asarray(load, dtype=float)
    with np.errstate(divide="ignore"):
        return special.log_ndtr((np.log(q) - np.log(median)) / sigma_ln)

