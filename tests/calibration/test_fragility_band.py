"""The calibrated fragility band's physics-only curve against a direct average over every pane-boom pair of the
study's nested design by the physics layer's risk (sharing no calibration code), and the band's order."""

import numpy as np
import pytest

from boomrisk.calibration.predict import fragility_band
from boomrisk.physics.breakage import log_risk
from boomrisk.study.campaign_design import nested_design, pane_durations
from boomrisk.study.scenario import load_scenario


@pytest.fixture(scope="module")
def study():
    return load_scenario("config/scenarios/residential-breakage.yaml")


def _direct(scenario, psf, share, factor, panes=256):
    design = nested_design(scenario, panes=panes)
    total = 0.0
    for k, pane in enumerate(scenario.panes):
        rows = design["pane_class"] == k
        load = psf * 47.88 * design["dmf"][rows]
        duration = pane_durations(scenario, design, pane)[rows]
        sound = -np.expm1(-np.exp(log_risk(load, duration, pane)))
        weak = -np.expm1(-np.exp(log_risk(load, duration, pane, weakened_factor=factor)))
        total += pane.share * np.mean((1 - share) * sound + share * weak)
    return total


def test_physics_only_curve_against_every_pair(study):
    draws = np.array([[0.02, 0.2, 0.5], [0.001, 0.5, 0.0], [0.01, 0.3, 0.2]])
    band = fragility_band(study, draws, ["weak_share", "weak_median", "weak_spread"], study.weakened,
                          grid_psf=[1.0, 2.0, 5.0])
    for row in band.itertuples():
        direct = _direct(study, row.overpressure_psf, study.weakened.share, study.weakened.strength_factor)
        # the band picks 256 of each pane's sampled booms at random (a few % of sampling error), and reads its
        # table linearly in y (at most 0.8% high)
        assert row.physics_only == pytest.approx(direct, rel=0.08)
        assert row.sound == pytest.approx(_direct(study, row.overpressure_psf, 0.0, 1.0), rel=0.08)
        assert row.calibrated_q05 <= row.calibrated_median <= row.calibrated_q95
    assert np.all(np.diff(band["physics_only"]) > 0) and np.all(band["physics_only"] > band["sound"])
