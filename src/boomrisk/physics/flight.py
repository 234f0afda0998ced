"""From a flight to its nominal ground boom: Carlson's simplified sonic-boom prediction (NASA TP-1122).

For a supersonic aircraft in steady level (or, on the track, moderately climbing or descending)
flight, the peak overpressure and total duration of the nominal ground N wave (Carlson 1978; docs/sources.md,
Boom prediction):

    K_L = sqrt(M^2 - 1) W cos(gamma) cos(theta) / (1.4 p_v M^2 l^2)
    dp  = K_p K_R sqrt(p_v p_g) (M^2 - 1)^(1/8) h_e^(-3/4) l^(3/4) K_S
    dt  = K_t (3.42 / a_v) M (M^2 - 1)^(-3/8) h_e^(1/4) l^(3/4) K_S

with p_v, a_v at the aircraft and p_g at the ground from the US 1976 atmosphere
(:mod:`boomrisk.physics.atmosphere`). K_S (against K_L, per aircraft class), K_p (against the vehicle
altitude, per effective Mach number M_e), K_t (against the vehicle altitude, per flight Mach
number) and K_d come from the report's charts as digitised in ``data/carlson_tp1122/``
(reading error about 0.005 on K_p, K_t, K_d and 0.003 on K_S), interpolated linearly in
altitude and in 1 / M^2 between the curves, as the data's README says. K_p is read at the
vehicle altitude h_v, as in the worked F-15 example over ground at 760 m (docs/sources.md, Boom prediction).

Geometry. Level flight (gamma = 0), straight rays: a point at lateral offset y from the ground
track is reached by the ray of azimuth theta = atan(y / h), h = h_v - h_g, with
M_e^2 = 1 + beta^2 cos^2(theta) / (1 + beta^2 sin^2(theta)), beta = sqrt(M^2 - 1), and
h_e = sqrt(h^2 + y^2). Climbing or descending (gamma != 0): on the track only, with the general
M_e of the method's transcription (docs/sources.md, Boom prediction) and h_e = h cos(gamma) + d sin(gamma),
d = K_d h / sqrt(M_e^2 - 1) (the transcription's on-track geometry, which needs K_d's chart); off-track cases
with gamma != 0 are refused. Accelerations and turns (focused booms) are outside the method.

The carpet. Chart-valid half-width: the largest abs(y) with M_e >= 1.2 (the charts stop there).
Cutoff half-width: the largest abs(y) whose ray reaches the ground, M_e a_v > a_g (derived from
Snell's law for a windless, stratified atmosphere with straight-ray geometry; an approximation,
wind ignored). Between the two the boom is computed with the M_e = 1.2 curve of K_p and flagged
``uncharted``; beyond the cutoff there is no boom (``heard`` false, overpressure 0).

Durations. dt is the wave's total length; the signature of Crocker & Hudson's eq 4 and 16 has total
(s + 2r) tau with tau' = (1 + r) tau, so a study's positive phase is tau' = (1 + r) dt / (s + 2r) per sample
(:func:`positive_phase_duration`); for the symmetric nominal wave (s = 2, r = 0) it is dt / 2.

References
----------
.. [1] H. W. Carlson, "Simplified Sonic-Boom Prediction", NASA TP-1122, 1978.
.. [2] docs/sources.md, Boom prediction and Standard atmosphere (equations, checks, worked numbers) and
   ``data/carlson_tp1122/README.md`` (the charts' provenance and reading error).
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import numpy as np

from boomrisk._validation import inside_range, range_message
from boomrisk.constants import GROUND_REFLECTION_FACTOR, PSF_PA, STANDARD_GRAVITY
from boomrisk.physics import atmosphere

__all__ = ["AIRCRAFT_CLASSES", "CarlsonBoom", "carlson_boom", "carpet", "flight_carpet", "weight_newtons", "carpet_half_widths", "positive_phase_duration",
           "shape_factor", "pressure_factor", "duration_factor", "distance_factor", "chart", "WEIGHT_KG_TO_N",
           "MIN_EFFECTIVE_MACH", "REFLECTION_FACTOR"]

#: The K_S chart's four curves (ks.csv columns), by scenario name.
AIRCRAFT_CLASSES = {"large-fighter": "LF", "small-fighter": "SF", "medium-bomber": "MB", "large-bomber": "LB"}
#: Weight in kg to N (standard gravity).
WEIGHT_KG_TO_N = STANDARD_GRAVITY
#: The charts stop at this effective Mach number.
MIN_EFFECTIVE_MACH = 1.2
#: The K_S chart's lift-parameter range.
LIFT_RANGE = (0.0, 0.05)
#: Default ground reflection factor [uncertain: 1.8-1.9 is common practice, not verified; 2.0 rigid ground]
#: (:data:`boomrisk.constants.GROUND_REFLECTION_FACTOR`).
REFLECTION_FACTOR = GROUND_REFLECTION_FACTOR
#: Whitham's far-field constant as Carlson writes it (2 (gamma + 1) / gamma = 3.4286).
DURATION_CONSTANT = 3.42

#: Validity flags (bit values of ``CarlsonBoom.flags``) and their reasons.
FLAGS = {
    1: "effective Mach number below 1.2 (uncharted band of the carpet: K_p read on its M_e = 1.2 curve)",
    2: "beyond the lateral cutoff: the ray does not reach the ground (no boom)",
    4: "lift parameter K_L outside the K_S chart [0, 0.05] (K_S read at the chart's edge)",
    8: "vehicle altitude outside the K_p or K_t chart (read at the chart's top)",
}


@dataclass(frozen=True)
class Chart:
    """One digitised chart: values[i, j] at altitude (or K_L) x[i] on the curve of parameter curves[j]."""

    x: np.ndarray
    curves: np.ndarray
    values: np.ndarray

    def top(self, j):
        """The greatest x at which curve j is charted."""
        return self.x[np.flatnonzero(np.isfinite(self.values[:, j]))[-1]]


@lru_cache(maxsize=None)
def chart(name: str) -> Chart:
    """A chart of ``data/carlson_tp1122`` (kp, kt, kd: curves by Mach number, inf as 1/M^2 = 0; ks: by class).

    Read by :func:`boomrisk.io.read_csv`, as every CSV is; an empty cell (the curve off the chart) is NaN.
    """
    from boomrisk.io import numeric_columns, read_csv

    with resources.as_file(resources.files("boomrisk").joinpath(f"data/carlson_tp1122/{name}.csv")) as path:
        text = read_csv(path, "chart file", comments=True)
        columns = numeric_columns(text, text.names, nullable=text.names).columns
    header = list(text.names)
    table = np.column_stack([columns[c] for c in header])
    if name == "ks":
        curves = np.array([list(AIRCRAFT_CLASSES.values()).index(c) for c in header[1:]], dtype=float)
    else:
        curves = np.array([float(c) for c in header[1:]])
    return Chart(table[:, 0], curves, table[:, 1:])


def _along(x, xs, ys):
    """Linear interpolation of one curve at x (x inside the curve's charted range)."""
    keep = np.isfinite(ys)
    return np.interp(x, xs[keep], ys[keep])


def _by_mach(name, altitude_km, mach):
    """A Mach-family chart at (h_v km, M): linear in h_v along each curve, linear in 1/M^2 between curves.

    Returns (value, outside) where outside says the altitude was above a curve's top (clamped there).
    """
    c = chart(name)
    inverse = 1.0 / c.curves**2  # inf -> 0
    order = np.argsort(inverse)
    inverse, columns = inverse[order], order
    h = np.asarray(altitude_km, dtype=float)
    q = 1.0 / np.asarray(mach, dtype=float) ** 2
    h, q = np.broadcast_arrays(h, q)
    value = np.empty(h.shape)
    outside = np.zeros(h.shape, dtype=bool)
    q = np.clip(q, inverse[0], inverse[-1])
    upper = np.clip(np.searchsorted(inverse, q, side="left"), 1, len(inverse) - 1)
    for k in np.unique(upper):
        rows = upper == k
        lo_col, hi_col = columns[k - 1], columns[k]
        tops = np.array([c.top(lo_col), c.top(hi_col)])
        hh = h[rows]
        outside[rows] = hh > tops.min()
        hh = np.minimum(hh, tops.min())
        a = _along(hh, c.x, c.values[:, lo_col])
        b = _along(hh, c.x, c.values[:, hi_col])
        f = (q[rows] - inverse[k - 1]) / (inverse[k] - inverse[k - 1])
        value[rows] = a + f * (b - a)
    return value, outside


def pressure_factor(altitude_km, effective_mach):
    """K_p at vehicle altitude (km) and effective Mach number (>= 1.2), and whether the altitude was off the chart.

    Carlson's K_p chart (NASA TP-1122, 1978), digitised in ``data/carlson_tp1122/``:
    linear in altitude along each curve, linear in 1 / M_e^2 between curves; M_e below 1.2 is read on
    the M_e = 1.2 curve.

    Parameters
    ----------
    altitude_km : array_like
        Vehicle altitude h_v above mean sea level. [km]
    effective_mach : array_like
        Effective Mach number M_e, broadcast with ``altitude_km``. [-]

    Returns
    -------
    value : ndarray
        K_p, the broadcast shape (read at the chart's top where the altitude is above it). [-]
    outside : ndarray of bool
        The altitude was above the chart's top for the two curves read (value clamped there).
    """
    return _by_mach("kp", altitude_km, np.maximum(effective_mach, MIN_EFFECTIVE_MACH))


def duration_factor(altitude_km, mach):
    """K_t at vehicle altitude (km) and flight Mach number (>= 1.2), and whether the altitude was off the chart.

    Carlson's K_t chart (NASA TP-1122, 1978), digitised in ``data/carlson_tp1122/``:
    linear in altitude along each curve, linear in 1 / M^2 between curves; M below 1.2 is read on the
    M = 1.2 curve.

    Parameters
    ----------
    altitude_km : array_like
        Vehicle altitude h_v above mean sea level. [km]
    mach : array_like
        Flight Mach number M, broadcast with ``altitude_km``. [-]

    Returns
    -------
    value : ndarray
        K_t, the broadcast shape (read at the chart's top where the altitude is above it). [-]
    outside : ndarray of bool
        The altitude was above the chart's top for the two curves read (value clamped there).
    """
    return _by_mach("kt", altitude_km, np.maximum(mach, MIN_EFFECTIVE_MACH))


def distance_factor(altitude_km, effective_mach):
    """K_d (the along-track impact distance factor) at vehicle altitude (km) and M_e; NaN off its chart (0-28.75 km).

    Carlson's K_d chart (NASA TP-1122, 1978), digitised in ``data/carlson_tp1122/``, read as
    :func:`pressure_factor` reads K_p.

    Parameters
    ----------
    altitude_km : array_like
        Vehicle altitude h_v above mean sea level. [km]
    effective_mach : array_like
        Effective Mach number M_e, broadcast with ``altitude_km``. [-]

    Returns
    -------
    ndarray
        K_d, the broadcast shape; NaN where the altitude is above the chart or M_e < 1.2. [-]
    """
    value, outside = _by_mach("kd", altitude_km, np.maximum(effective_mach, MIN_EFFECTIVE_MACH))
    return np.where(outside | (np.asarray(effective_mach) < MIN_EFFECTIVE_MACH), np.nan, value)


def shape_factor(lift, aircraft_class):
    """K_S of an aircraft class at lift parameter K_L, and whether K_L was outside the chart [0, 0.05].

    Along the digitised curve (first point K_L = 0.0002, last 0.0497), extended to the chart's
    edges 0 and 0.05 along its end segments (the change there is within the reading error).
    The K_S chart of Carlson, NASA TP-1122, 1978, digitised in ``data/carlson_tp1122/ks.csv``.

    Parameters
    ----------
    lift : array_like
        Lift parameter K_L. [-]
    aircraft_class : str
        One of :data:`AIRCRAFT_CLASSES` (``large-fighter``, ``small-fighter``, ``medium-bomber``,
        ``large-bomber``).

    Returns
    -------
    value : ndarray
        K_S, the shape of ``lift``; K_L outside [0, 0.05] is read at the nearer edge. [-]
    outside : ndarray of bool
        K_L was outside the chart [0, 0.05] (a NumPy bool for a scalar ``lift``).

    Raises
    ------
    ValueError
        An unknown aircraft class.
    """
    if aircraft_class not in AIRCRAFT_CLASSES:
        raise ValueError(f"aircraft class = {aircraft_class!r} is not one of {', '.join(AIRCRAFT_CLASSES)}")
    c = chart("ks")
    j = list(AIRCRAFT_CLASSES).index(aircraft_class)
    column = int(np.flatnonzero(c.curves == j)[0])
    x, y = c.x, c.values[:, column]
    lift = np.asarray(lift, dtype=float)
    outside = (lift < LIFT_RANGE[0]) | (lift > LIFT_RANGE[1])
    k = np.clip(lift, *LIFT_RANGE)
    slope_lo = (y[1] - y[0]) / (x[1] - x[0])
    slope_hi = (y[-1] - y[-2]) / (x[-1] - x[-2])
    value = np.where(k < x[0], y[0] + slope_lo * (k - x[0]),
                     np.where(k > x[-1], y[-1] + slope_hi * (k - x[-1]), np.interp(k, x, y)))
    return value, outside


def effective_mach(mach, azimuth_rad=0.0, flight_path_rad=0.0):
    """M_e of a ray: level flight by azimuth theta; climbing or descending (gamma) on the track (Carlson 1978)."""
    m = np.asarray(mach, dtype=float)
    theta = np.asarray(azimuth_rad, dtype=float)
    gamma = np.asarray(flight_path_rad, dtype=float)
    beta2 = m * m - 1.0
    level = np.sqrt(1.0 + beta2 * np.cos(theta) ** 2 / (1.0 + beta2 * np.sin(theta) ** 2))
    beta = np.sqrt(beta2)
    with np.errstate(divide="ignore", invalid="ignore"):
        a = 1.0 / (np.cos(gamma) * beta)
        b = 1.0 / beta
        general = np.sqrt(1.0 + (a * (1.0 - b * np.tan(gamma))) ** 2 / (a * (np.tan(gamma) + b)) ** 2)
    return np.where(gamma == 0.0, level, general)


def carpet_half_widths(mach, altitude_m, ground_m=0.0):
    """(chart-valid, cutoff) half-widths of the carpet (m) for level flight, straight rays.

    Chart-valid: M_e >= 1.2; cutoff: M_e a_v = a_g (derived criterion, wind ignored). With
    k = M_e^2 - 1 at the edge, cos^2(theta) = k M^2 / (beta^2 M_e^2) and y = h tan(theta). A flight
    below M 1.2 has no chart-valid part (0); one whose M a_v does not exceed a_g has no carpet.
    M_e as in Carlson, NASA TP-1122, 1978; the cutoff criterion is derived (docs/user-guide/flights.md,
    "The carpet").

    Parameters
    ----------
    mach : array_like
        Flight Mach number M. [-]
    altitude_m : array_like
        Aircraft altitude above mean sea level, broadcast with ``mach``. [m]
    ground_m : array_like, default 0.0
        Ground altitude above mean sea level. [m]

    Returns
    -------
    valid_m : ndarray
        Chart-valid half-width (largest lateral offset with M_e >= 1.2), the broadcast shape. [m]
    cutoff_m : ndarray
        Cutoff half-width (largest lateral offset whose ray reaches the ground). [m]

    Raises
    ------
    ValueError
        An altitude or ground altitude outside the standard atmosphere
        (:data:`boomrisk.physics.atmosphere.ALTITUDE_RANGE_M`).
    """
    m = np.asarray(mach, dtype=float)
    h = np.asarray(altitude_m, dtype=float) - np.asarray(ground_m, dtype=float)
    a_v = _once_if_constant(atmosphere.speed_of_sound, np.asarray(altitude_m, dtype=float))
    a_g = _once_if_constant(atmosphere.speed_of_sound, np.asarray(ground_m, dtype=float))
    beta2 = m * m - 1.0

    def half_width(edge_mach):
        k = edge_mach**2 - 1.0
        with np.errstate(divide="ignore", invalid="ignore"):
            cos2 = k * m * m / (beta2 * edge_mach**2)
        cos2 = np.clip(cos2, 0.0, 1.0)
        return np.where(edge_mach < m, h * np.sqrt(1.0 - cos2) / np.sqrt(np.maximum(cos2, 1e-300)), 0.0)

    cutoff_mach = np.maximum(a_g / a_v, 1.0 + 1e-12)
    return half_width(np.full(np.shape(m), MIN_EFFECTIVE_MACH)), half_width(cutoff_mach)


@dataclass(frozen=True)
class CarlsonBoom:
    """The nominal ground boom of flights, by case (numpy arrays of one shape).

    Attributes
    ----------
    overpressure_pa : peak overpressure dp (0 where no boom) [Pa]
    duration_s : total duration dt of the N wave [s]
    positive_duration_s : dt / 2, the symmetric nominal wave's positive phase [s]
    lift, shape, pressure, duration, distance : K_L, K_S, K_p, K_t, K_d (K_d NaN off its chart) [-]
    effective_mach : M_e [-]
    effective_altitude_m : h_e [m]
    azimuth_deg : ray azimuth theta [deg]
    heard : the ray reaches the ground (inside the cutoff)
    flags : bits of :data:`FLAGS` (0: charted and valid)
    """

    overpressure_pa: np.ndarray
    duration_s: np.ndarray
    positive_duration_s: np.ndarray
    lift: np.ndarray
    shape: np.ndarray
    pressure: np.ndarray
    duration: np.ndarray
    distance: np.ndarray
    effective_mach: np.ndarray
    effective_altitude_m: np.ndarray
    azimuth_deg: np.ndarray
    heard: np.ndarray
    flags: np.ndarray

    @property
    def valid(self):
        """Charted and heard: no flag."""
        return self.flags == 0

    def reasons(self):
        """The flags as text, one string per case ('' when valid)."""
        return np.array(["; ".join(text for bit, text in FLAGS.items() if f & bit) for f in np.ravel(self.flags)],
                        dtype=object).reshape(np.shape(self.flags))


def _once_if_constant(function, *arrays):
    """``function`` of arrays of one shape, evaluated once when every array is constant (a study's flight
    often is: one altitude, one Mach number), broadcast back; otherwise element by element."""
    flat = [np.ravel(a) for a in arrays]
    if not all(f.size and f[0] == f.min() == f.max() for f in flat):
        return function(*arrays)
    result = function(*(f[:1] for f in flat))
    shape = np.shape(arrays[0])
    if isinstance(result, tuple):
        return tuple(np.broadcast_to(np.ravel(v)[0], shape) for v in result)
    return np.broadcast_to(np.ravel(result)[0], shape)


def _check(name, values, low, low_open=True, high=math.inf):
    values = np.asarray(values, dtype=float)
    bad = ~inside_range(values, low, high, low_open)
    if np.any(bad):
        raise ValueError(range_message(name, float(values[bad].ravel()[0]), low, high, low_open))


def carlson_boom(mach, altitude_m, length_m, weight_n, aircraft_class=None, shape=None, ground_m=0.0,
                 lateral_offset_m=0.0, flight_path_deg=0.0, reflection_factor=REFLECTION_FACTOR,
                 distance=True) -> CarlsonBoom:
    """The nominal ground boom of flights by Carlson's method, vectorised over cases (arrays broadcast).

    Parameters
    ----------
    mach : array_like
        Flight Mach number M > 1.
    altitude_m, ground_m : array_like
        Aircraft and ground altitudes above mean sea level (ground below the aircraft). [m]
    length_m : array_like
        Aircraft length l > 0. [m]
    weight_n : array_like
        Aircraft weight W > 0 (kg times :data:`WEIGHT_KG_TO_N`). [N]
    aircraft_class : str, optional
        One of :data:`AIRCRAFT_CLASSES` (the K_S chart's curves); or give ``shape``.
    shape : array_like, optional
        A user K_S instead of the chart.
    lateral_offset_m : array_like
        Ground distance from the track (either side; 0 on the track). Level flight only when not 0. [m]
    flight_path_deg : array_like
        Climb (+) or descent (-) angle gamma; on the track only when not 0. [deg]
    reflection_factor : array_like
        K_R, 2 for rigid ground (default 1.9 [uncertain]).
    distance : bool
        Also read K_d for level flight (it only locates the boom; a study does not need it).

    Returns
    -------
    CarlsonBoom
        By case: the peak overpressure ``overpressure_pa`` [Pa] (0 where no boom reaches the ground), the
        N wave's ``duration_s`` and its positive phase ``positive_duration_s`` [s], the chart factors,
        the effective Mach number and altitude, the ray's azimuth, ``heard`` and the ``flags`` of
        :data:`FLAGS` (see :class:`CarlsonBoom`).

    Raises
    ------
    ValueError
        M <= 1, the aircraft at or below the ground, a non-positive length or weight, an unknown
        class, neither or both of class and shape, off-track cases with gamma != 0, or an altitude
        outside the standard atmosphere.

    Examples
    --------
    A 15-tonne large fighter, 17.1 m long, in level flight at Mach 1.4 and 12 km, on the track:

    >>> from boomrisk.physics.flight import carlson_boom
    >>> boom = carlson_boom(1.4, 12000.0, 17.1, 15000 * 9.80665, aircraft_class="large-fighter")
    >>> round(float(boom.overpressure_pa), 1), round(1000 * float(boom.positive_duration_s), 1)
    (65.6, 62.9)
    """
    if (aircraft_class is None) == (shape is None):
        raise ValueError("give an aircraft class or a shape factor K_S, not both and not neither")
    _check("mach", mach, 1.0)
    _check("length_m", length_m, 0.0)
    _check("weight_n", weight_n, 0.0)
    _check("reflection_factor", reflection_factor, 0.0)
    m, h_v, h_g, length, w, y, g_deg, k_r = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (
        mach, altitude_m, ground_m, length_m, weight_n, lateral_offset_m, flight_path_deg, reflection_factor)))
    h = h_v - h_g
    if np.any(~(h > 0)):
        bad = np.flatnonzero(~(h > 0).ravel())[0]
        raise ValueError(f"altitude_m = {h_v.ravel()[bad]:g} is not above ground_m = {h_g.ravel()[bad]:g}")
    _check("flight_path_deg", g_deg, -45.0, low_open=False, high=45.0)  # signed: climb (+), descent (-)
    if np.any((g_deg != 0) & (y != 0)):
        raise ValueError("lateral_offset_m: off-track cases need level flight (flight_path_deg = 0); a climbing or "
                         "descending flight is predicted on the track only")
    _, p_v, a_v = _once_if_constant(atmosphere.standard_atmosphere, h_v)
    p_g = _once_if_constant(atmosphere.pressure, h_g)
    a_g = _once_if_constant(atmosphere.speed_of_sound, h_g)
    gamma = np.radians(g_deg)
    theta = np.arctan2(np.abs(y), h)
    m_e = effective_mach(m, theta, gamma)
    beta2 = m * m - 1.0
    lift = np.sqrt(beta2) * w * np.cos(gamma) * np.cos(theta) / (1.4 * p_v * m * m * length * length)
    flags = np.zeros(m.shape, dtype=np.int64)
    if shape is None:
        k_s, lift_outside = shape_factor(lift, aircraft_class)
        flags |= np.where(lift_outside, 4, 0)
    else:
        k_s = np.broadcast_to(np.asarray(shape, dtype=float), m.shape)
        _check("shape_factor", k_s, 0.0)
    k_p, p_outside = pressure_factor(h_v / 1000.0, m_e)
    k_t, t_outside = _once_if_constant(duration_factor, h_v / 1000.0, m)
    climbing = gamma != 0.0
    k_d = distance_factor(h_v / 1000.0, m_e) if distance or np.any(climbing) else np.full(m.shape, np.nan)
    flags |= np.where(p_outside | t_outside, 8, 0)
    flags |= np.where(m_e < MIN_EFFECTIVE_MACH, 1, 0)
    heard = m_e * a_v > a_g
    flags |= np.where(heard, 0, 2)
    with np.errstate(invalid="ignore"):
        climbing = h * np.cos(gamma) + k_d * h / np.sqrt(m_e * m_e - 1.0) * np.sin(gamma)
    h_e = np.where(gamma == 0.0, np.sqrt(h * h + y * y), climbing)
    if np.any(~np.isfinite(h_e)):
        raise ValueError("flight_path_deg: a climbing or descending flight needs K_d, charted for vehicle altitudes "
                         "up to 28.75 km and M_e >= 1.2 only")
    scale = length**0.75 * k_s
    dp = k_p * k_r * np.sqrt(p_v * p_g) * beta2**0.125 * h_e**-0.75 * scale
    dt = k_t * (DURATION_CONSTANT / a_v) * m * beta2**-0.375 * h_e**0.25 * scale
    return CarlsonBoom(overpressure_pa=np.where(heard, dp, 0.0), duration_s=dt, positive_duration_s=dt / 2.0,
                       lift=lift, shape=k_s, pressure=k_p, duration=k_t, distance=k_d, effective_mach=m_e,
                       effective_altitude_m=h_e, azimuth_deg=np.degrees(theta), heard=heard, flags=flags)


def carpet(mach, altitude_m, length_m, weight_n, aircraft_class=None, shape=None, ground_m=0.0,
           flight_path_deg=0.0, reflection_factor=REFLECTION_FACTOR, points=101):
    """One flight's boom from the track (first row) to the carpet's cutoff edge, and the carpet's half-widths.

    Scalar inputs as :func:`carlson_boom`'s. Returns (table, chart-valid half-width, cutoff
    half-width; both 0 for a climbing or descending flight, predicted on the track only), the
    table a row per lateral offset (``points`` of them, evenly from 0 to the cutoff; one row, the
    track, for a climbing or descending flight or one with no carpet) with the offset, azimuth,
    M_e, h_e, K_L, K_S, K_p, K_t, K_d, overpressure (Pa, psf), total and positive-phase duration,
    ``valid`` and the ``flag`` reasons.

    Parameters
    ----------
    mach : float
        Flight Mach number M > 1. [-]
    altitude_m : float
        Aircraft altitude above mean sea level. [m]
    length_m : float
        Aircraft length l > 0. [m]
    weight_n : float
        Aircraft weight W > 0. [N]
    aircraft_class : str, optional
        One of :data:`AIRCRAFT_CLASSES`; or give ``shape``.
    shape : float, optional
        A user K_S instead of the chart. [-]
    ground_m : float, default 0.0
        Ground altitude above mean sea level, below the aircraft. [m]
    flight_path_deg : float, default 0.0
        Climb (+) or descent (-) angle gamma. [deg]
    reflection_factor : float, default :data:`REFLECTION_FACTOR`
        Ground reflection factor K_R. [-]
    points : int, default 101
        Lateral offsets in the table, evenly from 0 to the cutoff half-width.

    Returns
    -------
    table : pandas.DataFrame
        A row per lateral offset: ``lateral_offset_m`` [m], ``azimuth_deg`` [deg], ``effective_mach``
        [-], ``effective_altitude_m`` [m], ``K_L``, ``K_S``, ``K_p``, ``K_t``, ``K_d`` [-],
        ``overpressure_pa`` [Pa], ``overpressure_psf`` [psf], ``duration_s`` and
        ``positive_duration_s`` [s], ``valid`` (bool) and ``flag`` (the reasons, '' when valid).
    valid_m : float
        Chart-valid half-width (0 for a climbing or descending flight). [m]
    cutoff_m : float
        Cutoff half-width (0 for a climbing or descending flight). [m]

    Raises
    ------
    ValueError
        As :func:`carlson_boom`.
    """
    import pandas as pd

    common = dict(aircraft_class=aircraft_class, shape=shape, ground_m=ground_m, flight_path_deg=flight_path_deg,
                  reflection_factor=reflection_factor)
    carlson_boom(mach, altitude_m, length_m, weight_n, **common)  # the inputs checked before the carpet's edges
    valid, cutoff = (float(v) for v in carpet_half_widths(mach, altitude_m, ground_m))
    if flight_path_deg != 0.0:  # the half-widths are level flight's: not this flight's carpet
        valid = cutoff = 0.0
    y = np.linspace(0.0, cutoff, points) if cutoff > 0 else np.zeros(1)
    boom = carlson_boom(mach, altitude_m, length_m, weight_n, lateral_offset_m=y, **common)
    table = pd.DataFrame({
        "lateral_offset_m": y, "azimuth_deg": boom.azimuth_deg, "effective_mach": boom.effective_mach,
        "effective_altitude_m": boom.effective_altitude_m, "K_L": boom.lift, "K_S": boom.shape, "K_p": boom.pressure,
        "K_t": boom.duration, "K_d": boom.distance, "overpressure_pa": boom.overpressure_pa,
        "overpressure_psf": boom.overpressure_pa / PSF_PA, "duration_s": boom.duration_s,
        "positive_duration_s": boom.positive_duration_s, "valid": boom.valid, "flag": boom.reasons(),
    })
    return table, valid, cutoff


def positive_phase_duration(total_duration_s, s, r):
    """tau' = (1 + r) dt / (s + 2r): the positive phase of the load signature with total duration dt.

    The signature has total duration (s + 2r) tau and positive phase tau' = (1 + r) tau (Crocker &
    Hudson 1969, eq 4 and 16; docs/user-guide/flights.md).

    Parameters
    ----------
    total_duration_s : array_like
        Total duration dt of the wave (Carlson's). [s]
    s : array_like
        Total to positive duration ratio of the sharp wave. [-]
    r : array_like
        Rise time over tau. [-]

    Returns
    -------
    ndarray or numpy.float64
        tau', the broadcast shape of the arguments. [s]
    """
    s = np.asarray(s, dtype=float)
    r = np.asarray(r, dtype=float)
    return (1.0 + r) * np.asarray(total_duration_s, dtype=float) / (s + 2.0 * r)


def weight_newtons(flight: dict) -> float:
    """A flight record's weight W in N: ``weight_n``, or ``weight_kg`` times :data:`WEIGHT_KG_TO_N`.

    ``weight_kg`` is refused in its own unit when the product would overflow (``weight_n`` is
    checked by :func:`carlson_boom`).

    Parameters
    ----------
    flight : dict
        A flight record with ``weight_n`` [N] or ``weight_kg`` [kg] (``weight_n`` wins if both).

    Returns
    -------
    float
        W: ``weight_n`` as given, or ``weight_kg`` times :data:`WEIGHT_KG_TO_N`. [N]

    Raises
    ------
    ValueError
        ``weight_kg`` not in (0, largest float / g0].
    """
    if "weight_n" in flight:
        return float(flight["weight_n"])
    kg = flight["weight_kg"]
    largest = sys.float_info.max / WEIGHT_KG_TO_N
    if not 0.0 < kg <= largest:
        raise ValueError(range_message("weight_kg", kg, 0.0, largest, True))
    return kg * WEIGHT_KG_TO_N


def flight_carpet(flight: dict, points: int):
    """:func:`carpet` of a flight record (a row of :func:`boomrisk.io.read_flights`, or ``boomrisk boom``'s flags).

    Parameters
    ----------
    flight : dict
        ``mach``, ``altitude_m`` [m], ``length_m`` [m], ``weight_kg`` [kg] or ``weight_n`` [N],
        ``class`` or ``shape_factor``, and optionally ``ground_m`` [m], ``flight_path_deg`` [deg]
        and ``reflection_factor`` (default :data:`REFLECTION_FACTOR`, [uncertain]).
    points : int
        Lateral offsets from the track to the cutoff edge.

    Returns
    -------
    tuple
        :func:`carpet`'s (table, chart-valid half-width [m], cutoff half-width [m]).
    """
    return carpet(flight["mach"], flight["altitude_m"], flight["length_m"], weight_newtons(flight),
                  aircraft_class=flight.get("class"), shape=flight.get("shape_factor"),
                  ground_m=flight.get("ground_m", 0.0), flight_path_deg=flight.get("flight_path_deg", 0.0),
                  reflection_factor=flight.get("reflection_factor", REFLECTION_FACTOR), points=points)
