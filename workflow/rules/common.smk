# Configuration, validation and file names. Every scenario is validated in full here,
# before any job runs: a bad field stops the workflow with a message naming it.
import sys
from pathlib import Path

import boomrisk
from boomrisk.layout import FIGURES, TABLES, shard_file
from boomrisk.scenario import ScenarioError, load_scenario, schema_path
from snakemake.utils import validate

validate(config, schema="../schemas/config.schema.yaml")

SCENARIOS = {}
for _path in config["scenarios"]:
    try:
        _scenario = load_scenario(_path)
        validate(_scenario.config, schema=schema_path())
    except ScenarioError as _error:
        sys.exit(f"boomrisk: invalid scenario: {_error}")
    if _scenario.name in SCENARIOS:
        sys.exit(f"boomrisk: two scenarios are named {_scenario.name!r}: {SCENARIOS[_scenario.name][0]} and {_path}")
    SCENARIOS[_scenario.name] = (_path, _scenario)

VERSION = boomrisk.__version__


wildcard_constraints:
    scenario="|".join(SCENARIOS) or "none",
    shard=r"\d{4}",


def scenario_file(wildcards):
    return SCENARIOS[wildcards.scenario][0]


def scenario_envelope(wildcards):
    return SCENARIOS[wildcards.scenario][1].config["envelope"]


def scenario_hash(wildcards):
    return SCENARIOS[wildcards.scenario][1].sha256()


def shard_files(kind):
    def files(wildcards):
        scenario = SCENARIOS[wildcards.scenario][1]
        return [f"results/{wildcards.scenario}/{kind}/{shard_file(i)}" for i in range(scenario.shards)]

    return files


def tables_folder(wildcards, output):
    return str(Path(output.tables[0]).parent)


def input_tables_folder(wildcards, input):
    return str(Path(input.tables[0]).parent)


def figures_folder(wildcards, output):
    return str(Path(output[0]).parent)


STUDY_TABLES = list(TABLES)
STUDY_FIGURES = list(FIGURES)


def final_targets():
    targets = []
    for name in SCENARIOS:
        targets.append(f"results/{name}/summary.json")
        targets += [f"results/{name}/figures/{fig}.png" for fig in STUDY_FIGURES]
    if len(SCENARIOS) > 1:
        targets.append("results/comparison/comparison.png")
    if config.get("paper", False):
        targets.append("results/paper/checks.csv")
    return targets
