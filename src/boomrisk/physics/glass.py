"""Window glass: pane frequency, plate stress, and strength distributions with load duration.

Small pure functions, arrays in and arrays out (numpy broadcasting). Pressures in Pa,
lengths in m unless a name says otherwise, durations in s. The strength R of a pane is the
uniform static-equivalent pressure at which it breaks under a load of duration t; its CDF
F_R(q) is the probability that a load q breaks it. CDFs are evaluated without underflow or
loss of precision down to 1e-300 (``-expm1`` and logarithms for the Weibull, ``log_ndtr``
for the log-normal), and each has a log form for probabilities below the smallest double.

References
----------
.. [1] W. L. Beason and J. R. Morgan, "Glass failure prediction model", J. Struct. Eng. 110(2), 197-212,
   1984, and ASTM E1300-09a (as written out in the Drasil GlassBR requirements); the NCSEA Structural Glass
   Design Guide values; docs/sources.md, Glass strength, Glass types, Plate stress and frequency.
.. [2] docs/sources.md, Plate stress and frequency (the plate frequency formula and its constants).
.. [3] S. Timoshenko and S. Woinowsky-Krieger, *Theory of Plates and Shells*, 2nd ed., 1959,
   section 30 (Navier's solution for the simply supported rectangular plate).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np
from scipy import special

from boomrisk.constants import GLASS_DENSITY, GLASS_POISSON, GLASS_YOUNG_MODULUS

__all__ = [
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
    "GFPM_EXPONENT",
    "GFPM_K",
    "GfpmLaw",
    "gfpm_law",
    "gfpm_probability",
    "gfpm_load_resistance",
]

#: ASTM E1300 nominal -> minimum thickness, mm (docs/sources.md, Glass strength) [stated].
MINIMUM_THICKNESS_MM = {2.5: 2.16, 2.7: 2.59, 3.0: 2.92, 4.0: 3.78, 5.0: 4.57, 6.0: 5.56, 8.0: 7.42, 10.0: 9.02,
                        12.0: 11.91, 16.0: 15.09, 19.0: 18.26, 22.0: 21.44}

#: Per glass type (NCSEA; docs/sources.md, Glass types) [stated]: surface stress at 3 s for 8 breaks in 1000 (Pa),
#: the static-fatigue duration exponent n, the strength COV; and the GFPM glass type factor (ASTM E1300).
GLASS_TYPES = {
    "annealed": {"surface_stress_pa": 23.3e6, "duration_exponent": 16.0, "cov": 0.22, "type_factor": 1.0},
    "heat-strengthened": {"surface_stress_pa": 46.6e6, "duration_exponent": 31.7, "cov": 0.15, "type_factor": 2.0},
    "fully-tempered": {"surface_stress_pa": 93.1e6, "duration_exponent": 47.5, "cov": 0.10, "type_factor": 4.0},
}

#: E1300's load resistance is the uniform 3-s load at which 8 panes in 1000 break (Blanchet, Norville & Morse
#: 2018; docs/sources.md, Glass strength).
BREAKS_AT_LOAD_RESISTANCE = 0.008
LOAD_RESISTANCE_DURATION_S = 3.0


def minimum_thickness(nominal_mm) -> float:
    """Minimum thickness (m) of a nominal thickness in mm, from the E1300 table (docs/sources.md, Glass strength).

    Parameters
    ----------
    nominal_mm : float
        Nominal thickness, a key of :data:`MINIMUM_THICKNESS_MM` (2.5 to 22). [mm]

    Returns
    -------
    float
        ASTM E1300's minimum thickness of that nominal thickness. [m]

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


def plate_frequency(width_m, height_m, thickness_m, young=GLASS_YOUNG_MODULUS, poisson=GLASS_POISSON, density=GLASS_DENSITY):
    """Fundamental frequency f11 (Hz) of a simply supported rectangular plate.

    f11 = (pi / 2) (1/a^2 + 1/b^2) sqrt(D / (rho h)), D = E h^3 / (12 (1 - nu^2)) (standard plate theory;
    docs/sources.md, Plate stress and frequency).

    Parameters
    ----------
    width_m, height_m : array_like
        Sides a and b of the pane. [m]
    thickness_m : array_like
        Thickness h (the minimum thickness of a nominal one). [m]
    young : float, default :data:`boomrisk.constants.GLASS_YOUNG_MODULUS` (71.7e9)
        Young's modulus E. [Pa]
    poisson : float, default :data:`boomrisk.constants.GLASS_POISSON` (0.22)
        Poisson's ratio nu. [-]
    density : float, default :data:`boomrisk.constants.GLASS_DENSITY` (2500)
        Density rho. [kg/m^3]

    Returns
    -------
    ndarray or numpy.float64
        f11, the broadcast shape of the sides and thickness. [Hz]
    """
    a, b, h = (np.asarray(v, dtype=float) for v in (width_m, height_m, thickness_m))
    rigidity = young * h**3 / (12.0 * (1.0 - poisson**2))
    return 0.5 * np.pi * (1.0 / a**2 + 1.0 / b**2) * np.sqrt(rigidity / (density * h))


def plate_stress_coefficient(aspect, poisson=GLASS_POISSON, terms=101) -> float:
    """beta_p of sigma_max = beta_p q b^2 / h^2 at the centre of a simply supported plate, a/b = ``aspect`` >= 1.

    Navier's double sine series (Timoshenko & Woinowsky-Krieger section 30; docs/sources.md, Plate stress and frequency)
    for the bending moments at the centre,
    M_x = 16 q / pi^4 sum_{m,n odd} (-1)^((m+n)/2 - 1) (m^2/a^2 + nu n^2/b^2) / (m n (m^2/a^2 + n^2/b^2)^2)
    and M_y alike, summed over ``terms`` odd m and n; sigma_max = 6 max(M_x, M_y) / h^2.
    With 101 x 101 terms: 0.2873, 0.3761, 0.6101, 0.7477, 0.7500 at a/b = 1, 1.2, 2, 5, 50 for
    nu = 0.3 (the handbook table's values).

    Parameters
    ----------
    aspect : float
        Aspect ratio a/b of the sides, >= 1. [-]
    poisson : float, default :data:`boomrisk.constants.GLASS_POISSON` (0.22)
        Poisson's ratio nu. [-]
    terms : int, default 101
        Odd m and odd n summed (``terms`` of each).

    Returns
    -------
    float
        beta_p, the centre stress coefficient. [-]

    Raises
    ------
    ValueError
        ``aspect`` below 1 (or NaN).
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


def plate_load_resistance(width_m, height_m, thickness_m, glass_type="annealed", poisson=GLASS_POISSON) -> float:
    """A 3-s load resistance (Pa) from small-deflection plate stress: LR = sigma_3s h^2 / (beta_p b^2).

    sigma_3s is the NCSEA surface stress at 3 s for 8 breaks in 1000 of the glass type
    (NCSEA; docs/sources.md, Glass types), beta_p from :func:`plate_stress_coefficient`, b the shorter side.
    Membrane action at large deflection lowers the real stress, so this is a **lower bound** on
    the load resistance (conservative), and at it the deflection is many thicknesses.

    Parameters
    ----------
    width_m, height_m : float
        Pane sides, either order (b is the shorter). [m]
    thickness_m : float
        Thickness h (the minimum thickness of a nominal one). [m]
    glass_type : str, default "annealed"
        A key of :data:`GLASS_TYPES` (its ``surface_stress_pa`` is sigma_3s).
    poisson : float, default :data:`boomrisk.constants.GLASS_POISSON` (0.22)
        Poisson's ratio nu. [-]

    Returns
    -------
    float
        The small-deflection 3-s load resistance LR. [Pa]
    """
    a, b = max(width_m, height_m), min(width_m, height_m)
    sigma = GLASS_TYPES[glass_type]["surface_stress_pa"]
    return sigma * thickness_m**2 / (plate_stress_coefficient(a / b, poisson) * b**2)


def weibull_scale(load_resistance_pa, duration_s, shape, duration_exponent=16.0):
    """Scale q0 (Pa) of the Weibull strength at load duration t (docs/sources.md, Glass strength).

    q0 = LR (3 s / t)^(1/n) / (-ln(1 - 0.008))^(1/beta): F_R(LR) = 0.008 at t = 3 s, and
    strength grows as t^(-1/n) for shorter loads (n = 16 for annealed glass).

    Parameters
    ----------
    load_resistance_pa : array_like
        The 3-s load resistance LR. [Pa]
    duration_s : array_like
        Load duration t, broadcast with ``load_resistance_pa``. [s]
    shape : float
        Weibull shape beta. [-]
    duration_exponent : float, default 16.0
        Static-fatigue exponent n. [-]

    Returns
    -------
    ndarray or numpy.float64
        q0 at duration t, the broadcast shape. [Pa]
    """
    lr, t = np.asarray(load_resistance_pa, dtype=float), np.asarray(duration_s, dtype=float)
    gain = (LOAD_RESISTANCE_DURATION_S / t) ** (1.0 / duration_exponent)
    return lr * gain / (-math.log1p(-BREAKS_AT_LOAD_RESISTANCE)) ** (1.0 / shape)


def weibull_log_cdf(load, scale, shape):
    """ln F_R(q) of the Weibull strength, F_R(q) = 1 - exp(-(q / q0)^beta) (docs/sources.md, Glass strength).

    Exact to rounding for every q >= 0: z = (q/q0)^beta is formed in logs, ln F = ln(-expm1(-z))
    for z >= 1e-8 and beta ln(q/q0) + ln1p(-z/2 + z^2/6) below (the series of (1 - e^-z) / z,
    whose next term is below 1e-25). F = 0 (ln F = -inf) at q = 0.

    Parameters
    ----------
    load : array_like
        Load q >= 0. [Pa]
    scale : array_like
        Weibull scale q0, broadcast with ``load``. [Pa]
    shape : float
        Weibull shape beta. [-]

    Returns
    -------
    ndarray
        ln F_R(q), the broadcast shape of ``load`` and ``scale``. [-]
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
    """ln F_R(q) of a log-normal strength, ln R ~ N(ln median, sigma_ln^2), by ``log_ndtr`` (exact in the tail).

    F_R(q) = Phi((ln q - ln median) / sigma_ln) (docs/user-guide/breakage.md, the ``lognormal`` user model).

    Parameters
    ----------
    load : array_like
        Load q >= 0. [Pa]
    median : array_like
        Median strength, broadcast with ``load``. [Pa]
    sigma_ln : array_like
        Standard deviation of ln R, > 0. [-]

    Returns
    -------
    ndarray or numpy.float64
        ln F_R(q), the broadcast shape (-inf at q = 0). [-]
    """
    q = np.asarray(load, dtype=float)
    with np.errstate(divide="ignore"):
        return special.log_ndtr((np.log(q) - np.log(median)) / sigma_ln)



# --- The glass failure prediction model (GFPM), evaluated as itself ---------------------------------------

#: GFPM surface-flaw parameters (Beason & Morgan 1984; ASTM E1300): m [-] and k [N^-7 m^12] for m = 7.
GFPM_EXPONENT = 7.0
GFPM_K = 2.86e-53
#: The GFPM's load-duration factor is (t / 60 s)^(m / 16): static fatigue with n = 16 (ASTM E1300). Heat-treated
#: glass is anchored at 3 s (where E1300's glass type factors 2 and 4 hold) with its own exponent n (31.7, 47.5).
GFPM_REFERENCE_S = 60.0
GFPM_DURATION_EXPONENT = 16.0
#: Exponents m the plate tables carry: 7 (the GFPM) and the one-at-a-time range 5 and 9.
GFPM_EXPONENTS = (5.0, 7.0, 9.0)
#: -ln(1 - 0.008): the risk B at E1300's load resistance.
RISK_AT_LOAD_RESISTANCE = -math.log1p(-BREAKS_AT_LOAD_RESISTANCE)


@dataclass(frozen=True)
class GfpmLaw:
    """The GFPM risk of one pane class against the uniform load, on a table: ln B(q, t).

    ln B(q, t) = ln B_ref(q) + (m / n) ln(t / t_ref). Annealed glass: t_ref = 60 s, n = 16 (the GFPM's
    load-duration factor) and B_60(q) = f_dyn k I_m(q); heat-strengthened and fully tempered glass:
    E1300's glass type factor GTF on the load at t_ref = 3 s, B_3(q) = B_annealed,3s(q / GTF), and the
    type's own static-fatigue exponent n (31.7, 47.5) for other durations (the residual compression makes
    treated glass less duration-sensitive; E1300's short/long GTFs say the same). I_m is
    the integral over both faces of (sigma_1+^m + sigma_2+^m) dA, the risk integral of the
    large-deflection plate (:mod:`boomrisk.physics.plate`): Navier's small-deflection value
    c_m q^m times the plate table's ratio I_m / I_m,lin, linear in ln q between its points. Below
    the table B is exactly the linear-theory law (slope m in ln q); above it ln B goes on with the
    table's last local slope. P_b = 1 - exp(-B) (Beason & Morgan 1984; ASTM E1300).

    Attributes
    ----------
    width_m, height_m, thickness_m : float
        Sides (a >= b) and E1300 minimum thickness of the pane. [m]
    glass_type : str
    exponent, k : float
        The GFPM's m [-] and k [N^-m m^(2m-2)]; for m != 7, k is refitted so that the 3-s load
        resistance of the m = 7 law is kept.
    type_factor : float
        ASTM E1300's glass type factor GTF on the load (1, 2, 4). [-]
    reference_s, duration_exponent : float
        t_ref of the table (60 s annealed, 3 s heat-treated) and the static-fatigue exponent n. [s], [-]
    dynamic_factor : float
        f_dyn, the factor on B for the first mode's stress at equal centre deflection (1: the
        static deflection shape). [-]
    log_q0, step : float
        ln q (q in Pa) of the first table point, and the table's step in ln q.
    table : ndarray
        ln B at t_ref at the table points.
    slope_high : float
        d ln B / d ln q beyond the table.
    digest : str
        SHA-256 of the plate table (provenance), with its ``grid`` and ``tolerance``.
    """

    width_m: float
    height_m: float
    thickness_m: float
    glass_type: str
    exponent: float
    k: float
    type_factor: float
    reference_s: float
    duration_exponent: float
    dynamic_factor: float
    log_q0: float
    step: float
    table: np.ndarray = field(repr=False, compare=False)
    slope_high: float
    digest: str
    grid: int
    tolerance: float

    @property
    def duration_coefficient(self) -> float:
        """kappa of ln B = ln B_ref + kappa ln(t / t_ref): m / n. [-]"""
        return self.exponent / self.duration_exponent

    @property
    def log_q_top(self) -> float:
        """ln q of the last table point."""
        return self.log_q0 + (self.table.size - 1) * self.step

    def log_risk_60(self, log_q):
        """ln B at t_ref at ln q (q in Pa): the table linearly, linear theory below it, the last slope above it."""
        x = np.asarray(log_q, dtype=float)
        inside = np.interp(x, self.log_q0 + self.step * np.arange(self.table.size), self.table)
        below = self.table[0] + self.exponent * (x - self.log_q0)
        above = self.table[-1] + self.slope_high * (x - self.log_q_top)
        return np.where(x < self.log_q0, below, np.where(x > self.log_q_top, above, inside))

    def log_risk(self, pressure_pa, duration_s):
        """ln B(q, t) for uniform loads q (Pa) of durations t (s); -inf at q = 0."""
        q = np.asarray(pressure_pa, dtype=float)
        with np.errstate(divide="ignore"):
            x = np.log(q)
        duration = self.duration_coefficient * np.log(np.asarray(duration_s, dtype=float) / self.reference_s)
        return np.where(q > 0, self.log_risk_60(np.where(q > 0, x, 0.0)), -np.inf) + duration

    def log_pressure_at(self, log_risk_60):
        """The inverse of :meth:`log_risk_60`: ln q at which ln B_60 reaches the given values."""
        y = np.asarray(log_risk_60, dtype=float)
        inside = np.interp(y, self.table, self.log_q0 + self.step * np.arange(self.table.size))
        below = self.log_q0 + (y - self.table[0]) / self.exponent
        above = self.log_q_top + (y - self.table[-1]) / self.slope_high
        return np.where(y < self.table[0], below, np.where(y > self.table[-1], above, inside))

    def load_resistance(self) -> float:
        """The 3-s load at which B = -ln(1 - 0.008) (ASTM E1300's load resistance), static shape. [Pa]"""
        target = math.log(RISK_AT_LOAD_RESISTANCE) + math.log(self.dynamic_factor) - self.duration_coefficient * math.log(
            LOAD_RESISTANCE_DURATION_S / self.reference_s)
        return float(np.exp(self.log_pressure_at(target)))

    def provenance(self) -> dict:
        """What the table is: plate grid, solver tolerance, table hash, the GFPM constants."""
        return {"model": "gfpm", "exponent": self.exponent, "k": self.k, "type_factor": self.type_factor,
                "reference_s": self.reference_s, "duration_exponent": self.duration_exponent,
                "dynamic_factor": self.dynamic_factor, "grid": self.grid, "tolerance": self.tolerance,
                "table_sha256": self.digest, "log_q_range": [self.log_q0, self.log_q_top], "step": self.step}


#: Where plate tables are kept between processes (every workflow job would otherwise solve them again):
#: ``$BOOMRISK_CACHE``, else ``$XDG_CACHE_HOME/boomrisk``, else ``~/.cache/boomrisk``; "off" disables it.
CACHE_VARIABLE = "BOOMRISK_CACHE"


def _cache_folder():
    import os
    from pathlib import Path

    value = os.environ.get(CACHE_VARIABLE)
    if value == "off":
        return None
    if value:
        return Path(value)
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "boomrisk"


@functools.lru_cache(maxsize=64)
def _plate_table(a, b, h):
    """The plate table of a pane, from the disk cache when the same solver made it (key: the sides, thickness,
    exponents and the SHA-256 of ``plate.py``), else solved and stored there (atomically; a failed write is
    ignored). The table is the same either way: the solve is deterministic."""
    import hashlib
    import os
    import tempfile
    from pathlib import Path

    from boomrisk.physics import plate

    folder = _cache_folder()
    key = hashlib.sha256(Path(plate.__file__).read_bytes() + repr((a, b, h, GFPM_EXPONENTS)).encode()).hexdigest()
    path = folder / f"plate-{key[:32]}.npz" if folder is not None else None
    if path is not None and path.is_file():
        try:
            with np.load(path) as data:
                table = plate.RiskTable(width_m=a, height_m=b, thickness_m=h, exponents=GFPM_EXPONENTS,
                                        log_pressure=data["log_pressure"], log_ratio=data["log_ratio"],
                                        linear_coefficient=data["linear_coefficient"],
                                        centre_deflection_m=data["centre_deflection_m"], grid=int(data["grid"]),
                                        tolerance=float(data["tolerance"]),
                                        grid_linear_coefficient=data["grid_linear_coefficient"])
                stored = str(data["digest"])
            if table.digest() == stored:
                return table
        except (OSError, KeyError, ValueError):
            pass
    table = plate.risk_table(a, b, h, exponents=GFPM_EXPONENTS)
    if path is not None:
        try:
            folder.mkdir(parents=True, exist_ok=True)
            with tempfile.NamedTemporaryFile(dir=folder, suffix=".npz", delete=False) as handle:
                np.savez(handle, log_pressure=table.log_pressure, log_ratio=table.log_ratio,
                         linear_coefficient=table.linear_coefficient, centre_deflection_m=table.centre_deflection_m,
                         grid=table.grid, tolerance=table.tolerance,
                         grid_linear_coefficient=table.grid_linear_coefficient, digest=table.digest())
            os.replace(handle.name, path)
        except OSError:
            pass
    return table


@functools.lru_cache(maxsize=64)
def _modal_factor(a, b, exponent):
    from boomrisk.physics import plate

    return float(plate.modal_stress_factor(a, b, exponent)[0])


def _sides(width_m, height_m):
    a, b = float(width_m), float(height_m)
    if not (a > 0 and b > 0 and math.isfinite(a) and math.isfinite(b)):
        raise ValueError(f"width_m = {width_m!r}, height_m = {height_m!r}: pane sides must be finite and > 0")
    return max(a, b), min(a, b)


def gfpm_law(*, width_m, height_m, thickness_mm, glass_type="annealed", exponent=GFPM_EXPONENT,
             dynamic_stress=False) -> GfpmLaw:
    """The :class:`GfpmLaw` of a pane: a >= b in either order, the E1300 minimum of a nominal thickness.

    Parameters
    ----------
    width_m, height_m : float
        Pane sides. [m]
    thickness_mm : float
        Nominal thickness, one of the E1300 table (:data:`MINIMUM_THICKNESS_MM`). [mm]
    glass_type : {'annealed', 'heat-strengthened', 'fully-tempered'}
        Heat-treated glass takes E1300's glass type factor on the load, B(q) = B_annealed(q / GTF)
        (GTF 2 and 4, for loads of 3 s and shorter).
    exponent : {5, 7, 9}
        The GFPM's m (7); 5 and 9 with k refitted so that the pane's 3-s load resistance is the
        m = 7 one (the one-at-a-time range of the strength shape).
    dynamic_stress : bool
        Multiply B by the first mode's risk over the static shape's at equal centre deflection
        (:func:`boomrisk.physics.plate.modal_stress_factor`; about 1.07-1.08 for m = 7).

    Returns
    -------
    GfpmLaw
        The pane's risk table ln B at t_ref (60 s annealed, 3 s heat-treated) over ln q, with its
        sides (a >= b) [m], minimum thickness [m], m, k, GTF, n, f_dyn and the plate table's provenance.

    Raises
    ------
    ValueError
        A thickness outside the E1300 table, an unknown glass type or exponent, or a plate solve
        that does not converge over the table's range (:class:`boomrisk.physics.plate.PlateSolveError`).

    References
    ----------
    .. [1] W. L. Beason and J. R. Morgan, "Glass failure prediction model", J. Struct. Eng. 110(2),
       197-212, 1984.
    .. [2] ASTM E1300, Standard practice for determining load resistance of glass in buildings.
    """
    if glass_type not in GLASS_TYPES:
        raise ValueError(f"glass_type = {glass_type!r}: allowed {', '.join(GLASS_TYPES)}")
    if float(exponent) not in GFPM_EXPONENTS:
        raise ValueError(f"exponent = {exponent!r}: the plate tables carry m = 5, 7, 9")
    a, b = _sides(width_m, height_m)
    h = minimum_thickness(thickness_mm)
    table = _plate_table(a, b, h)
    m = float(exponent)
    row = table.exponents.index(m)
    gtf = GLASS_TYPES[glass_type]["type_factor"]
    log_q = table.log_pressure
    step = float(log_q[1] - log_q[0])

    def log_b60(m_row, k):  # ln k I_m(q) on the annealed plate's grid
        mm = table.exponents[m_row]
        return math.log(k) + math.log(table.linear_coefficient[m_row]) + mm * log_q + table.log_ratio[m_row]

    k = GFPM_K
    if m != GFPM_EXPONENT:  # refit k so that the m = 7 law's 3-s load resistance is kept
        seven = table.exponents.index(GFPM_EXPONENT)
        lr_log = float(np.interp(math.log(RISK_AT_LOAD_RESISTANCE) - (GFPM_EXPONENT / 16.0) * math.log(3.0 / 60.0),
                                 log_b60(seven, GFPM_K), log_q))
        at_lr = float(np.interp(lr_log, log_q, log_b60(row, 1.0)))
        k = math.exp(math.log(RISK_AT_LOAD_RESISTANCE) - (m / 16.0) * math.log(3.0 / 60.0) - at_lr)
    dynamic = _modal_factor(a, b, m) if dynamic_stress else 1.0
    values = log_b60(row, k) + math.log(dynamic)
    reference, n = GFPM_REFERENCE_S, GFPM_DURATION_EXPONENT
    if glass_type != "annealed":  # anchored at 3 s, where the glass type factor holds, with the type's own n
        reference, n = LOAD_RESISTANCE_DURATION_S, GLASS_TYPES[glass_type]["duration_exponent"]
        values = values + (m / GFPM_DURATION_EXPONENT) * math.log(reference / GFPM_REFERENCE_S)
    slope = float((values[-1] - values[-2]) / step)
    return GfpmLaw(width_m=a, height_m=b, thickness_m=h, glass_type=glass_type, exponent=m, k=k, type_factor=gtf,
                   reference_s=reference, duration_exponent=n, dynamic_factor=dynamic, log_q0=float(log_q[0] + math.log(gtf)), step=step, table=values,
                   slope_high=slope, digest=table.digest(), grid=int(table.grid), tolerance=float(table.tolerance))


def gfpm_probability(pressure_pa, *, width_m, height_m, thickness_mm, duration_s, glass_type="annealed"):
    """P_b = 1 - exp(-B(q, t)) of the GFPM for uniform loads q (Pa) lasting t (s), vectorised in q and t.

    B is the GFPM risk of the large-deflection plate (:class:`GfpmLaw`): simply supported, corners
    held down, edges free in-plane, E = 71.7 GPa, nu = 0.22, the E1300 minimum thickness,
    m = 7, k = 2.86e-53 N^-7 m^12, load-duration factor (t / 60 s)^(7/16) (heat-treated glass: the glass type
    factor at 3 s and the type's own static-fatigue exponent, :class:`GfpmLaw`). Computed as
    ``-expm1(-B)``: exact to rounding for P_b far below 1e-16. The static deflection shape
    (no dynamic-stress factor): the load is a static-equivalent uniform pressure.

    Parameters
    ----------
    pressure_pa : array_like
        Uniform load q >= 0. [Pa]
    width_m, height_m : float
        Pane sides, either order. [m]
    thickness_mm : float
        Nominal thickness (E1300 table). [mm]
    duration_s : array_like
        Load duration t > 0, broadcast with q. [s]
    glass_type : str
        ``annealed``, ``heat-strengthened`` or ``fully-tempered`` (glass type factor on the load).

    Returns
    -------
    ndarray
        P_b per load. [-]

    References
    ----------
    .. [1] W. L. Beason and J. R. Morgan, J. Struct. Eng. 110(2), 197-212, 1984.
    .. [2] ASTM E1300 (load resistance at P_b = 8/1000 for 3 s; glass type factors).
    """
    law = gfpm_law(width_m=width_m, height_m=height_m, thickness_mm=thickness_mm, glass_type=glass_type)
    q = np.asarray(pressure_pa, dtype=float)
    t = np.asarray(duration_s, dtype=float)
    if np.any(~(q >= 0)) or np.any(~np.isfinite(q)):
        raise ValueError("pressure_pa: loads must be finite and >= 0 Pa")
    if np.any(~(t > 0)) or np.any(~np.isfinite(t)):
        raise ValueError("duration_s: durations must be finite and > 0 s")
    return -np.expm1(-np.exp(law.log_risk(q, t)))


def gfpm_load_resistance(*, width_m, height_m, thickness_mm, glass_type="annealed") -> float:
    """E1300's load resistance of the GFPM: the uniform 3-s load at which P_b = 8/1000. [Pa]

    The same model as :func:`gfpm_probability` (large-deflection plate, glass type factor on the load).
    Beason & Morgan 1984; ASTM E1300 (load resistance at P_b = 8/1000 for 3 s).

    Parameters
    ----------
    width_m, height_m : float
        Pane sides, either order. [m]
    thickness_mm : float
        Nominal thickness (E1300 table, :data:`MINIMUM_THICKNESS_MM`). [mm]
    glass_type : str, default "annealed"
        ``annealed``, ``heat-strengthened`` or ``fully-tempered`` (glass type factor on the load).

    Returns
    -------
    float
        The load resistance LR, static deflection shape (no dynamic-stress factor). [Pa]

    Raises
    ------
    ValueError
        As :func:`gfpm_law`.
    """
    return gfpm_law(width_m=width_m, height_m=height_m, thickness_mm=thickness_mm,
                    glass_type=glass_type).load_resistance()
