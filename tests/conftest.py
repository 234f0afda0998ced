import copy
import os
from pathlib import Path

import pytest
import yaml
from helpers import PANE

REPO = Path(__file__).resolve().parents[1]
os.chdir(REPO)  # scenario files name the envelope relative to the repository root

EXAMPLE = REPO / "config" / "scenarios" / "sst-residential.yaml"

#: More bytes than a figure without content takes: the package's PNGs are indexed at 100 dpi (a blank 7 x 3 in
#: figure with its axes is about 3 KB), so a file above this holds what was drawn.
DRAWN_PNG_BYTES = 3500


@pytest.fixture
def example_config():
    """The issue's example scenario as a dict (a fresh copy each time)."""
    return copy.deepcopy(yaml.safe_load(EXAMPLE.read_text()))


@pytest.fixture
def breakage_config(example_config):
    """A breakage study of the example: two pane classes (Weibull, plate), a weakened share, one campaign."""
    config = copy.deepcopy(example_config)
    config.update(name="brk", samples=4096)
    config["boom"]["overpressure_psf"] = {"dist": "lognorm", "s": 0.3, "scale": 1.5}
    config["glass"] = {"panes": [{**PANE, "share": 0.6}, {**PANE, "name": "q", "share": 0.4, "thickness_mm": 5,
                                                          "strength": {"model": "plate"}}],
                       "weakened": {"share": 0.02, "strength_factor": 0.3}}
    config["campaigns"] = [{"name": "c", "regions": [{"name": "r", "panes": 1000, "phases": [{"booms": 10}]}]}]
    config["analysis"] = {"campaign_design": {"panes": 64, "booms": 32, "bootstrap": 50}}
    return config


def write_yaml(path, data):
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path
