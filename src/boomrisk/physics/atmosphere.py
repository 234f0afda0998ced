"""The US 1976 standard atmosphere up to 84.852 km geopotential: temperature, pressure, speed of sound.

Seven layers of constant lapse rate in geopotential altitude H (U.S. Standard Atmosphere 1976; ISO 2533):
base altitudes 0, 11, 20, 32, 47, 51 and 71 km, lapse rates -6.5, 0, +1, +2.8, 0, -2.8 and
-2.0 K/km, sea level 288.15 K and 101,325 Pa. Each layer's base pressure is derived from the layer
below (hydrostatic equation, ideal gas), so the profile is continuous to rounding; the usual
rounded base pressures (22,632.06, 5,474.889 and 868.019 Pa) are reproduced to 4e-7.
A geometric altitude z above mean sea level is converted with H = r0 z / (r0 + z),
r0 = 6,356,766 m.

References
----------
.. [1] U.S. Standard Atmosphere, 1976 (NOAA, NASA, USAF), section 1.2.
.. [2] docs/sources.md, Standard atmosphere (the constants and the check values).
"""

from __future__ import annotations

import numpy as np

from boomrisk._validation import range_message
from boomrisk.constants import STANDARD_GRAVITY

__all__ = ["geopotential_altitude", "geometric_altitude", "temperature", "pressure", "speed_of_sound",
           "standard_atmosphere", "TOP_GEOPOTENTIAL_M", "BOTTOM_GEOPOTENTIAL_M", "ALTITUDE_RANGE_M", "G0", "R_AIR",
           "GAMMA_AIR"]

#: Standard gravity, m/s^2 (:data:`boomrisk.constants.STANDARD_GRAVITY`).
G0 = STANDARD_GRAVITY
#: Specific gas constant of dry air, J/(kg K): the standard's R* = 8.31432 J/(mol K) over its molar mass
#: M0 = 28.9644 g/mol (287.053 rounded; docs/sources.md, Standard atmosphere).
R_AIR = 8.31432 / 0.0289644
#: Ratio of specific heats of air.
GAMMA_AIR = 1.4
#: Earth radius of the geopotential conversion, m.
EARTH_RADIUS_M = 6_356_766.0
#: Top of the tabulated standard, geopotential m.
TOP_GEOPOTENTIAL_M = 84_852.0
#: Bottom of the range served (the standard's tables start at -5 km geopotential), geopotential m.
BOTTOM_GEOPOTENTIAL_M = -5_000.0

_BASE_H = np.array([0.0, 11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0])
_LAPSE = np.array([-0.0065, 0.0, 0.001, 0.0028, 0.0, -0.0028, -0.002])  # K per geopotential m


def _layer_bases():
    """Base temperature and pressure of each layer, each derived from the layer below."""
    t = [288.15]
    p = [101_325.0]
    for k in range(len(_BASE_H) - 1):
        dh = _BASE_H[k + 1] - _BASE_H[k]
        t_top = t[k] + _LAPSE[k] * dh
        p.append(float(_pressure_in_layer(p[k], t[k], _LAPSE[k], dh)))
        t.append(t_top)
    return np.array(t), np.array(p)


def _pressure_in_layer(p_base, t_base, lapse, dh):
    """Hydrostatic pressure dh above a layer's base: exponential where isothermal, a power law otherwise."""
    isothermal = p_base * np.exp(-G0 * dh / (R_AIR * t_base))
    safe = np.where(lapse == 0.0, 1.0, lapse)
    graded = p_base * ((t_base + lapse * dh) / t_base) ** (-G0 / (safe * R_AIR))
    return np.where(lapse == 0.0, isothermal, graded)


_BASE_T, _BASE_P = _layer_bases()


def geopotential_altitude(z_m):
    """H = r0 z / (r0 + z): geopotential altitude (m) of a geometric altitude z (m) above mean sea level.

    r0 = 6,356,766 m (U.S. Standard Atmosphere 1976, section 1.2). Not range-checked.

    Parameters
    ----------
    z_m : array_like
        Geometric altitude z above mean sea level. [m]

    Returns
    -------
    h_m : ndarray or numpy.float64
        Geopotential altitude H, the shape of ``z_m`` (a NumPy scalar for a scalar). [m]
    """
    z = np.asarray(z_m, dtype=float)
    return EARTH_RADIUS_M * z / (EARTH_RADIUS_M + z)


def geometric_altitude(h_m):
    """z = r0 H / (r0 - H): geometric altitude (m above mean sea level) of a geopotential altitude H (m).

    The inverse of :func:`geopotential_altitude` (U.S. Standard Atmosphere 1976, section 1.2). Not
    range-checked.

    Parameters
    ----------
    h_m : array_like
        Geopotential altitude H (below r0 = 6,356,766 m). [m]

    Returns
    -------
    z_m : ndarray or numpy.float64
        Geometric altitude z above mean sea level, the shape of ``h_m`` (a NumPy scalar for a scalar). [m]
    """
    h = np.asarray(h_m, dtype=float)
    return EARTH_RADIUS_M * h / (EARTH_RADIUS_M - h)


#: The geometric altitudes served, m above mean sea level: the geopotential range
#: [-5000, 84852] m converted (-4996.0703 to 85999.9529 m) and rounded inward to the centimetre,
#: so that every altitude inside is served whatever the rounding.
ALTITUDE_RANGE_M = (float(np.ceil(geometric_altitude(BOTTOM_GEOPOTENTIAL_M) * 100.0) / 100.0),
                    float(np.floor(geometric_altitude(TOP_GEOPOTENTIAL_M) * 100.0) / 100.0))


def _layers(z_m):
    h = geopotential_altitude(z_m)
    if np.any(~np.isfinite(h)) or np.any(h < BOTTOM_GEOPOTENTIAL_M) or np.any(h > TOP_GEOPOTENTIAL_M):
        bad = np.asarray(z_m, dtype=float)[~((h >= BOTTOM_GEOPOTENTIAL_M) & (h <= TOP_GEOPOTENTIAL_M))].ravel()
        raise ValueError(range_message("altitude", float(bad[0]), *ALTITUDE_RANGE_M,
                                       note="the standard atmosphere's, geometric m (-5,000 to 84,852 m geopotential)"))
    k = np.clip(np.searchsorted(_BASE_H, h, side="right") - 1, 0, len(_BASE_H) - 1)
    return h, k


def temperature(z_m):
    """T (K) at geometric altitude z (m) above mean sea level.

    T = T_b + L_b (H - H_b) in the layer of geopotential altitude H (U.S. Standard Atmosphere 1976,
    section 1.2; the module docstring lists the layers).

    Parameters
    ----------
    z_m : array_like
        Geometric altitude z above mean sea level, inside :data:`ALTITUDE_RANGE_M`. [m]

    Returns
    -------
    temperature_k : ndarray or numpy.float64
        Air temperature T, the shape of ``z_m`` (a NumPy scalar for a scalar). [K]

    Raises
    ------
    ValueError
        An altitude that is not finite or is outside :data:`ALTITUDE_RANGE_M`.
    """
    h, k = _layers(z_m)
    return _BASE_T[k] + _LAPSE[k] * (h - _BASE_H[k])


def pressure(z_m):
    """p (Pa) at geometric altitude z (m) above mean sea level.

    Hydrostatic in each layer: p = p_b exp(-g0 (H - H_b) / (R T_b)) where the layer is isothermal,
    p = p_b (T / T_b)^(-g0 / (L_b R)) otherwise (U.S. Standard Atmosphere 1976, section 1.2).

    Parameters
    ----------
    z_m : array_like
        Geometric altitude z above mean sea level, inside :data:`ALTITUDE_RANGE_M`. [m]

    Returns
    -------
    pressure_pa : ndarray
        Static air pressure p, the shape of ``z_m`` (0-d for a scalar). [Pa]

    Raises
    ------
    ValueError
        An altitude that is not finite or is outside :data:`ALTITUDE_RANGE_M`.
    """
    h, k = _layers(z_m)
    return _pressure_in_layer(_BASE_P[k], _BASE_T[k], _LAPSE[k], h - _BASE_H[k])


def speed_of_sound(z_m):
    """a = sqrt(gamma R T) (m/s) at geometric altitude z (m) above mean sea level.

    gamma = :data:`GAMMA_AIR`, R = :data:`R_AIR` (U.S. Standard Atmosphere 1976, section 1.2).

    Parameters
    ----------
    z_m : array_like
        Geometric altitude z above mean sea level, inside :data:`ALTITUDE_RANGE_M`. [m]

    Returns
    -------
    speed_m_s : ndarray or numpy.float64
        Speed of sound a, the shape of ``z_m`` (a NumPy scalar for a scalar). [m/s]

    Raises
    ------
    ValueError
        An altitude that is not finite or is outside :data:`ALTITUDE_RANGE_M`.
    """
    return np.sqrt(GAMMA_AIR * R_AIR * temperature(z_m))


def standard_atmosphere(z_m):
    """(T in K, p in Pa, a in m/s) at geometric altitudes z (m), arrays in, arrays out.

    :func:`temperature`, :func:`pressure` and :func:`speed_of_sound` together (U.S. Standard
    Atmosphere 1976, section 1.2).

    Parameters
    ----------
    z_m : array_like
        Geometric altitude z above mean sea level, inside :data:`ALTITUDE_RANGE_M`. [m]

    Returns
    -------
    temperature_k : ndarray or numpy.float64
        Air temperature T, the shape of ``z_m``. [K]
    pressure_pa : ndarray
        Static air pressure p, the shape of ``z_m``. [Pa]
    speed_m_s : ndarray or numpy.float64
        Speed of sound a, the shape of ``z_m``. [m/s]

    Raises
    ------
    ValueError
        An altitude that is not finite or is outside :data:`ALTITUDE_RANGE_M`.
    """
    return temperature(z_m), pressure(z_m), speed_of_sound(z_m)
