"""One sample computed (boomrisk.study.model): the static-fatigue-equivalent load duration in a study."""

import copy

import numpy as np
import pandas as pd
import pytest

from boomrisk.study.scenario import ScenarioError, validate_config
from boomrisk.study.shards import simulate_shard


def test_equivalent_load_duration_in_a_study(tmp_path, breakage_config):
    config = copy.deepcopy(breakage_config)
    config["glass"]["load_duration"] = "equivalent"
    scenario = validate_config(config)
    simulate_shard(scenario, 0, tmp_path / "s.parquet")
    rows = pd.read_parquet(tmp_path / "s.parquet")
    assert np.all(rows["load_duration_s"] > 0) and np.all(rows["load_duration_s"] < rows["positive_duration_s"] * 10)
    assert rows["load_duration_s"].median() < rows["positive_duration_s"].median()  # shorter than tau', as stated
    config["window"]["damping"] = {"dist": "uniform", "loc": 0.0, "scale": 0.05}
    with pytest.raises(ScenarioError, match="needs window.damping >= 0.001"):
        validate_config(config)
