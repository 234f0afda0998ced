"""Pane classes (boomrisk.physics.breakage.pane_class): the plate preset, and a thickness outside the E1300 table."""

import pytest
from helpers import PANE

from boomrisk.physics import glass
from boomrisk.physics.breakage import pane_class


def test_plate_preset_and_bad_thickness():
    plate = pane_class({**PANE, "strength": {"model": "plate"}})
    h = glass.minimum_thickness(3)
    assert plate.from_plate and plate.load_resistance_pa == pytest.approx(
        23.3e6 * h**2 / (glass.plate_stress_coefficient(1.5) * 0.6**2))
    with pytest.raises(ValueError, match="thickness_mm = 3.5 is not a nominal thickness"):
        pane_class({**PANE, "thickness_mm": 3.5})
