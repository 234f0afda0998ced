"""The standard atmosphere (boomrisk.physics.atmosphere): the data sheet's values, continuity at the layer
boundaries, the geopotential conversion and the top."""

import numpy as np
import pytest

from boomrisk.physics import atmosphere


def test_sea_level_values():
    t, p, a = atmosphere.standard_atmosphere(0.0)
    assert t == 288.15 and p == 101_325.0
    assert a == pytest.approx(340.294, abs=1e-3)  # the standard's sea-level speed of sound, 340.294 m/s


def test_data_sheet_base_pressures_to_1e_minus_6():
    # flight.md 3: 22632.06 Pa at 11 km, 5474.889 at 20 km, 868.019 at 32 km (geopotential)
    for h, p in ((11_000, 22_632.06), (20_000, 5_474.889), (32_000, 868.019)):
        z = h * atmosphere.EARTH_RADIUS_M / (atmosphere.EARTH_RADIUS_M - h)
        assert atmosphere.pressure(z) == pytest.approx(p, rel=1e-6)


def test_continuous_at_every_layer_boundary():
    for h in (11_000, 20_000, 32_000, 47_000, 51_000, 71_000):
        z = h * atmosphere.EARTH_RADIUS_M / (atmosphere.EARTH_RADIUS_M - h)
        below, above = np.nextafter(z, 0.0), np.nextafter(z, 1e9)
        for f in (atmosphere.temperature, atmosphere.pressure):
            assert f(below) == pytest.approx(f(above), rel=1e-12), (h, f.__name__)


def test_geopotential_conversion_and_the_top():
    assert atmosphere.geopotential_altitude(20_000.0) == pytest.approx(6_356_766 * 20_000 / 6_376_766)
    top = atmosphere.TOP_GEOPOTENTIAL_M * atmosphere.EARTH_RADIUS_M / (atmosphere.EARTH_RADIUS_M -
                                                                        atmosphere.TOP_GEOPOTENTIAL_M)
    assert atmosphere.temperature(top) == pytest.approx(186.946, abs=1e-9)  # the standard's T_M at 84.852 km
    with pytest.raises(ValueError, match="is outside the allowed range \\[-4996.07, 85999.95\\]; the standard atmosphere's"):
        atmosphere.pressure(top + 10.0)
