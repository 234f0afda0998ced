# Configuration, validation and file names. Every scenario is validated in full here,
# before any job runs: a bad field stops the workflow with a message naming it, and
# nothing is written. Then each scenario's canonical results/<name>/scenario.json is
# (re)written only when the parsed scenario changes, so that a comment-only edit of a
# YAML file, or a touched envelope file, re-runs nothing; the jobs read that file.
import re
import sys
from pathlib import Path

import boomrisk
from boomrisk.physics.envelope import fig20_path
from boomrisk.layout import (
    BREAKAGE_FIGURES,
    BREAKAGE_TABLES,
    CAMPAIGN_TABLES,
    FIGURES,
    TABLES,
    shard_file,
    study_figures,
)
from boomrisk.study.scenario import ScenarioError, load_scenario, schema_path
from snakemake.utils import validate

validate(config, schema="../schemas/config.schema.yaml")

SCENARIOS = {}
for _path in config["scenarios"]:
    try:
        _scenario = load_scenario(_path)
        # (load_scenario has validated it already; this only checks, it fills in no default)
        validate(_scenario.config, schema=schema_path(), set_default=False)
    except ScenarioError as _error:
        sys.exit(f"boomrisk: invalid scenario: {_error}")
    if _scenario.name in SCENARIOS:
        sys.exit(
            f"boomrisk: two scenarios are named {_scenario.name!r}: "
            f"{SCENARIOS[_scenario.name][0]} and {_path}"
        )
    SCENARIOS[_scenario.name] = (_path, _scenario)


for _name, (_path, _scenario) in SCENARIOS.items():
    _scenario.write_json(f"results/{_name}/scenario.json")

VERSION = boomrisk.__version__
FIG20 = str(fig20_path())


wildcard_constraints:
    scenario="|".join(SCENARIOS) or "none",
    shard=r"\d{4}",


def scenario_json(wildcards):
    return f"results/{wildcards.scenario}/scenario.json"


def study_shards(name):
    scenario = SCENARIOS[name][1]
    return [f"results/{name}/samples/{shard_file(i)}" for i in range(scenario.shards)]


def shard_files(wildcards):
    return study_shards(wildcards.scenario)


def _alternation(names):
    # A pattern matching exactly these names (or nothing): a rule for scenarios of one kind.
    return "|".join(re.escape(n) for n in names) or "(?!)"


PLAIN_SCENARIOS = _alternation(
    [n for n, (_, sc) in SCENARIOS.items() if not sc.breakage]
)
GLASS_SCENARIOS = _alternation([n for n, (_, sc) in SCENARIOS.items() if sc.breakage])
FLIGHT_SCENARIOS = _alternation([n for n, (_, sc) in SCENARIOS.items() if sc.flight])


def sensitivity_shard_files(wildcards):
    from boomrisk.study.sensitivity import sensitivity_shards

    scenario = SCENARIOS[wildcards.scenario][1]
    return [
        f"results/{wildcards.scenario}/sensitivity/{shard_file(i)}"
        for i in range(sensitivity_shards(scenario))
    ]


def sensitivity_summary(wildcards):
    """The study's sensitivity.json, when it asks for sensitivity (its top inputs go into summary.json)."""
    if "sensitivity" in SCENARIOS[wildcards.scenario][1].analysis:
        return f"results/{wildcards.scenario}/sensitivity.json"
    return []


def sensitivity_flag(wildcards, input):
    return f"--sensitivity {input.sensitivity}" if input.sensitivity else ""


def campaign_summaries():
    """The campaign.json of every scenario with campaigns."""
    return [
        f"results/{name}/campaign.json"
        for name, (_, sc) in SCENARIOS.items()
        if sc.config.get("campaigns")
    ]


def tables_folder(wildcards, output):
    return str(Path(output.tables[0]).parent)


def input_tables_folder(wildcards, input):
    return str(Path(input.tables[0]).parent)


def figures_folder(wildcards, output):
    return str(Path(output[0]).parent)


STUDY_TABLES = list(TABLES)
STUDY_FIGURES = list(FIGURES)


def final_targets():
    # Every shard is a target, so that a deleted shard is rebuilt (Snakemake does not rebuild
    # a missing intermediate whose consumers are newer).
    targets = []
    for name in SCENARIOS:
        targets += study_shards(name)
        targets.append(f"results/{name}/summary.json")
        targets.append(f"results/{name}/precision.csv")
        targets += [
            f"results/{name}/figures/{fig}.png"
            for fig in study_figures(SCENARIOS[name][1])
        ]
        if SCENARIOS[name][1].config.get("campaigns"):
            targets.append(f"results/{name}/campaign.json")
    if len(SCENARIOS) > 1:
        targets.append("results/comparison/comparison.png")
    if config.get("paper", False):
        targets.append("results/paper/checks.csv")
    return targets
