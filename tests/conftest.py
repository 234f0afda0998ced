import copy
import os
from pathlib import Path

import pytest
import yaml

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


def write_yaml(path, data):
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path
