"""Constants and builders that test files of several folders share (``from helpers import ...``: tests/ is on
pytest's pythonpath, see pyproject.toml)."""

# A Weibull pane class of the breakage tests (physics/test_breakage.py, study/test_breakage_summary.py,
# study/test_campaign.py, study/test_sensitivity.py, and the breakage_config fixture of conftest.py).
PANE = {"name": "p", "share": 1.0, "width_m": 0.9, "height_m": 0.6, "thickness_mm": 3, "type": "annealed",
        "strength": {"model": "weibull", "load_resistance_pa": 2000.0, "shape": 7.0}}

# The log-sds of the overpressure and of the strength in the all-log-normal checks (study/test_precision.py,
# physics/test_quadrature.py).
SIGMA_P, SIGMA_R = 0.3, 0.25


# A flight study (study/test_sampling.py, study/test_flight_checks.py, study/test_sensitivity.py).
def _flight_config(example_config, **flight):
    import copy

    config = copy.deepcopy(example_config)
    config.update(name="fl", samples=2048, seed=3)
    del config["boom"]["positive_duration_s"]
    config["flight"] = {"mach": 1.4, "altitude_m": 9754.0,
                        "aircraft": {"length_m": 17.1, "weight_kg": 15000.0, "class": "large-fighter"}, **flight}
    config["glass"] = {"panes": [{"name": "p", "share": 1.0, "width_m": 1.2, "height_m": 0.9, "thickness_mm": 4,
                                  "type": "annealed", "strength": {"model": "weibull", "load_resistance_pa": 2000}}]}
    return config
