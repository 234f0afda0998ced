"""Input and output (boomrisk.io): the summaries are strict JSON."""

import math

import numpy as np


def test_summaries_are_strict_json(tmp_path):
    # A zero estimate has an infinite relative half-width; strict JSON has no Infinity, so it is null.
    import json

    from boomrisk.io import write_json

    write_json({"rhw": math.inf, "nan": math.nan, "x": np.float64(1.5), "a": np.arange(2)}, tmp_path / "s.json")
    text = (tmp_path / "s.json").read_text()
    assert json.loads(text) == {"rhw": None, "nan": None, "x": 1.5, "a": [0, 1]} and "Infinity" not in text
