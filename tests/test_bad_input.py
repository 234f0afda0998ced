"""Bad and unusual input across the four surfaces: the API, `boomrisk dmf` tables, scenario files,
and shards, summaries and envelopes.

Every case asserts the exception type (API) or exit status 2 (CLI, run in-process through
``main``), a one-line message naming the field, row or file, no traceback, and that nothing
new was written.
"""

import codecs
import copy
import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from conftest import REPO, write_yaml

import boomrisk as br
from boomrisk.cli import main
from boomrisk.study.scenario import load_scenario, validate_config
from boomrisk.study.shards import simulate_shard, write_design

# --------------------------------------------------------------------------------------- API

API = [
    (lambda: br.dmf(0.5, damping=0.995), "damping = 0.995"),
    (lambda: br.dmf(0.5, damping=1 - 1e-12), "damping = 0.999999999999"),
    (lambda: br.dmf(1e19), "nu = 1e+19"),
    (lambda: br.dmf(-0.0), "nu = -0 is outside the allowed range (0, 1e+06]"),
    (lambda: br.dmf(np.array([0.5, np.inf])), "nu = inf"),
    (lambda: br.dmf(0.5, s=np.nan), "s = nan"),
    (lambda: br.dmf(0.5, delay=-np.inf), "delay = -inf"),
    (lambda: br.dmf(0.5, amp=1001.0), "amp = 1001 is outside the allowed range [0, 1000]"),
    (lambda: br.dmf(0.5, u=1.0), "u = 1 is outside the allowed range [0, 1)"),
    (lambda: br.dmf(0.5, h=-1e-300), "h = -1e-300"),
    (lambda: br.dmf(np.ones(3), damping=np.zeros(2)), "damping has shape (2,)"),
    (lambda: br.dmf(np.array([True])), "nu must be real numbers"),
    (lambda: br.dmf("1.0"), "nu must be real numbers"),
    (lambda: br.dmf(np.array([1 + 1j])), "nu must be real numbers"),
    (lambda: br.dmf_signature(br.n_wave(), 0.5, damping=0.999), "damping = 0.999"),
    (lambda: br.dmf_signature(br.n_wave(), np.ones(2), damping=np.zeros(3)), "damping has shape (3,)"),
    (lambda: br.response_history(br.n_wave(), 0.5, 0.0, [0.1, np.nan]), "times = nan"),
    (lambda: br.response_history(br.n_wave(), np.array([0.5, 0.6]), 0.0, [0.1]), "nu must be a single number"),
    (lambda: br.n_wave(s=2000.0), "s = 2000 is outside the allowed range [1, 1000]"),
    (lambda: br.from_breakpoints([0, 1], [1, np.nan]), "pressures = nan"),
]


@pytest.mark.parametrize("call,message", API, ids=[m for _, m in API])
def test_api_refuses_with_the_parameter_named(call, message):
    with pytest.raises(br.ParameterError) as info:
        call()
    assert message in str(info.value)
    assert "\n" not in str(info.value)


# ----------------------------------------------------------------------------- dmf tables


def _parquet(path, table):
    pq.write_table(table, path)


def _csv(text):
    return lambda path: path.write_text(text)


TABLES = [
    ("in.csv", _csv("nu,s\n0.5,2.0,1.0\n"), "line 2: 3 fields, but the header has 2"),
    ("in.csv", _csv("nu,s\n0.5,2.0\n0.7\n"), "line 3: 1 fields, but the header has 2"),
    ("in.csv", _csv("nu,damping\n0.5,True\n"), "row 1 (line 2), column 'damping': 'True' is not a number"),
    ("in.csv", _csv("nu,nu\n0.5,0.6\n"), "column 'nu' appears 2 times"),
    ("in.csv", _csv("nu,s\n0.5,2.0\n0.6,abc\n"), "row 2 (line 3), column 's': 'abc' is not a number"),
    ("in.csv", _csv("nu,s\n0.5,2.0\n\n0.6,\n"), "row 2 (line 4), column 's': empty or NaN value"),
    ("in.csv", _csv("nu\n0.5\nnan\n"), "row 2 (line 3), column 'nu': empty or NaN value"),
    ("in.csv", _csv("nu\n0.5\n2e6\n"), "row 2 (line 3), column 'nu': 2000000.0 is outside the allowed range"),
    ("in.csv", _csv("nu,when\n0.5,2026-01-01\n"), "unknown column 'when'"),
    ("in.csv", _csv("nu,s\n2026-01-01,2\n"), "row 1 (line 2), column 'nu': '2026-01-01' is not a number"),
    ("in.csv", _csv(""), "empty file"),
    ("in.csv", _csv("nu,s\n"), "no data rows"),
    ("in.csv", _csv("s\n2.0\n"), "column 'nu' is required"),
    ("in.csv", _csv("nu,damping\n0.5,0.995\n"), "row 1 (line 2), column 'damping': 0.995 is outside the allowed range [0, 0.99]"),
    ("in.parquet", lambda p: _parquet(p, pa.table({"nu": [0.5], "r": np.array(["2026-01-01"], "datetime64[ns]")})),
     "column 'r' holds timestamp[ns] values"),
    ("in.parquet", lambda p: _parquet(p, pa.table({"nu": [0.5], "peaked": [True]})), "unknown column 'peaked'"),
    ("in.parquet", lambda p: _parquet(p, pa.table({"nu": [0.5], "s": [True]})), "column 's' holds bool values"),
    ("in.parquet", lambda p: _parquet(p, pa.table({"nu": [0.5], "s": ["2.0"]}).rename_columns(["nu", "nu"])),
     "column 'nu' appears 2 times"),
    ("in.parquet", lambda p: _parquet(p, pa.table({"nu": pa.array([0.5, None])})), "row 2, column 'nu': empty or NaN"),
    ("in.parquet", lambda p: p.write_bytes(b"PAR1 but not really"), "not a readable Parquet file"),
    ("in.txt", _csv("nu\n0.5\n"), "unsupported table format '.txt'"),
    ("in.csv", _csv("nu,u\n1,1.0\n"), "column 'u': 1.0 is outside the allowed range [0, 1)"),
    ("in.csv", _csv("nu,s\n1,0.5\n"), "column 's': 0.5 is outside the allowed range [1, 1000]"),
    ("in.csv", _csv("nu,r\n1,-0.1\n"), "column 'r': -0.1 is outside the allowed range [0, 1000]"),
    ("in.csv", _csv("nu\n-1\n"), "column 'nu': -1.0 is outside the allowed range (0, 1e+06]"),
    ("in.csv", _csv("nu,amp\n1,inf\n"), "column 'amp': inf is outside"),
    ("in.csv", _csv("nu,delay\n1,-inf\n"), "column 'delay': -inf is outside the allowed range [0, 1e+06] or NaN"),
    ("in.csv", _csv("nu\n0.5\n9007199254740993\n"),
     "row 2 (line 3), column 'nu': the integer 9007199254740993 has no exact float64 value"),
    ("in.parquet", lambda p: _parquet(p, pa.table({"nu": pa.array([1, 2**53 + 1], pa.int64())})),
     "row 2, column 'nu': the integer 9007199254740993 has no exact float64 value"),
    ("in.parquet", lambda p: _parquet(p, pa.table({"nu": pa.array([2**64 - 1], pa.uint64())})),
     "row 1, column 'nu': the integer 18446744073709551615 has no exact float64 value"),
]


@pytest.mark.parametrize("name,make,message", TABLES, ids=[m[:40] for _, _, m in TABLES])
def test_dmf_tables_are_read_strictly(tmp_path, capsys, name, make, message):
    src = tmp_path / name
    make(src)
    before = sorted(tmp_path.iterdir())
    assert main(["dmf", str(src), "-o", str(tmp_path / "out.csv")]) == 2
    err = capsys.readouterr().err
    assert message in err and str(src) in err, err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert sorted(tmp_path.iterdir()) == before


def test_dmf_accepts_integers_and_empty_delay(tmp_path, capsys):
    src = tmp_path / "in.csv"
    src.write_text("nu,s,delay\n1,2,\n0.5,2,1.5\n")
    assert main(["dmf", str(src), "-o", str(tmp_path / "out.parquet")]) == 0
    out = pd.read_parquet(tmp_path / "out.parquet")
    assert out["s"].dtype == np.float64 and np.isnan(out["delay"][0])
    assert out["dmf"][0] == br.dmf(1.0).total


def test_dmf_output_must_not_be_the_input(tmp_path, capsys):
    src = tmp_path / "in.csv"
    src.write_text("nu\n0.5\n")
    assert main(["dmf", str(src), "-o", str(tmp_path / "." / "in.csv")]) == 2
    assert "is the input" in capsys.readouterr().err
    assert src.read_text() == "nu\n0.5\n"


def test_outputs_get_the_mode_of_a_plain_open(tmp_path):
    src = tmp_path / "in.csv"
    src.write_text("nu\n0.5\n")
    old = os.umask(0o022)
    try:
        assert main(["dmf", str(src), "-o", str(tmp_path / "out.csv")]) == 0
        os.umask(0o077)
        assert main(["dmf", str(src), "-o", str(tmp_path / "private.csv")]) == 0
    finally:
        os.umask(old)
    assert (tmp_path / "out.csv").stat().st_mode & 0o777 == 0o644
    assert (tmp_path / "private.csv").stat().st_mode & 0o777 == 0o600


def test_a_failing_spectrum_writes_no_plot(tmp_path, capsys):
    png = tmp_path / "curve.png"
    assert main(["spectrum", "--plot", str(png), "-o", str(tmp_path / "curve.xlsx")]) == 2
    assert "unsupported table format" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_real_subprocesses_print_one_line_and_exit_2(tmp_path):
    src = tmp_path / "in.csv"
    src.write_text("nu,s\n0.5,2,3\n")
    for argv in (["dmf", str(src), "-o", str(tmp_path / "o.csv")], ["spectrum", "--nu-max", "1e7"]):
        result = subprocess.run([sys.executable, "-m", "boomrisk.cli", *argv], capture_output=True, text=True)
        assert result.returncode == 2 and result.stderr.count("\n") == 1, result.stderr
        assert "Traceback" not in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["in.csv"]


# ---------------------------------------------------------------------------- scenarios


@pytest.fixture(scope="module")
def base():
    import yaml

    config = yaml.safe_load((REPO / "config/scenarios/sst-residential.yaml").read_text())
    return {**config, "name": "tiny", "samples": 1024, "shards": 2}


def _set(config, path, value):
    config = copy.deepcopy(config)
    node = config
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return config


SCENARIOS = [
    (("samples",), 4096.0, "samples = 4096.0: must be a whole number written without a decimal point"),
    (("shards",), 2.0, "shards = 2.0: must be a whole number"),
    (("shards",), "many", "shards = 'many'"),
    (("seed",), 12345.0, "seed = 12345.0: must be a whole number"),
    (("seed",), True, "seed = true: must be of type integer"),
    (("samples",), 0, "samples = 0 is outside the allowed range [1, 1e+09]"),
    (("nu_grid",), {"start": 0.1, "stop": 2.0, "num": 10.0}, "nu_grid.num = 10.0: must be a whole number"),
    (("boom", "u", "probability"), float("nan"), "boom.u.probability = .nan: a finite number is needed"),
    (("analysis",), {"confidence": float("nan")}, "analysis.confidence = .nan: a finite number is needed"),
    (("analysis",), {"nu_bands": [0.0, float("nan"), 1.0]}, "analysis.nu_bands.1 = .nan: a finite number"),
    (("analysis",), {"damping_bands": [0.0, 0.02, 0.01]}, "analysis.damping_bands must be strictly increasing"),
    (("boom", "s", "loc"), float("inf"), "boom.s.loc = .inf: a finite number is needed"),
    (("window", "damping", "bounds"), [0.005, float("inf")], "window.damping.bounds.1 = .inf"),
    (("boom", "r", "bouds"), [0.0, 0.1], "boom.r.bouds: unknown key 'bouds'; did you mean 'bounds'?"),
    (("boom", "rr"), 0.1, "boom.rr: unknown key; did you mean 'r'?"),
    (("windw",), {}, "windw: unknown key; did you mean 'window'?"),
    (("name",), "tiny\n", "name = 'tiny\\n': use 1 to 64 letters"),
    (("name",), "../escape", "name = '../escape'"),
    (("name",), "paper", "name = 'paper' is reserved"),
    (("name",), "comparison", "name = 'comparison' is reserved"),
    (("name",), "report.html", "name = 'report.html' is reserved"),
    (("name",), "logs", "name = 'logs' is reserved"),
    (("window", "frequency_hz"), {"dist": "lognorm", "s": 3.0, "scale": 1000.0}, "nu (the window frequency x boom.positive_duration_s) reaches"),
    (("boom", "delay"), {"dist": "lognorm", "s": 1.0, "scale": 1.0}, "boom.delay: lognorm reaches inf, outside the allowed range [0, 1e+06]"),
    (("window", "damping"), {"value": 0.995}, "window.damping.value = 0.995 is outside the allowed range [0, 0.99]"),
    (("design",), "halton", "design = 'halton': must be one of random, lhs, sobol"),
    (("analysis",), {"replicates": 0}, "analysis.replicates = 0 is outside the allowed range [1, 4096]"),
    (("analysis",), {"replicates": 3}, "analysis.replicates = 3 does not divide samples = 1024"),
    (("analysis",), {"replicates": 256}, "analysis.replicates = 256 leaves 4 samples per replicate; at least 8"),
    (("analysis",), {"replicates": 4097}, "analysis.replicates = 4097 is outside the allowed range [1, 4096]"),
    (("analysis",), {"replicates": 2.0}, "analysis.replicates = 2.0: must be a whole number"),
    (("analysis",), {"target_relative_error": 0}, "analysis.target_relative_error = 0 is outside the allowed range [1e-06, 1)"),
    (("analysis",), {"target_relative_error": 1e-300}, "analysis.target_relative_error = 1e-300 is outside the allowed range [1e-06, 1)"),
    (("analysis",), {"confidence": 0.9999999999999999},
     "analysis.confidence = 0.9999999999999999 is outside the allowed range [0.5, 0.999999999]"),
    (("analysis",), {"confidence": 1e-300}, "analysis.confidence = 1e-300 is outside the allowed range [0.5, 0.999999999]"),
    (("analysis",), {"min_exceedances": 10**400}, "analysis.min_exceedances = an integer of 401 digits is outside "
                                                  "the allowed range [0, 1e+09]"),
    (("seed",), 10**400, "seed = an integer of 401 digits is outside the allowed range [0, 9223372036854775807]"),
    (("boom", "s", "loc"), 10**400, "boom.s.loc = an integer of 401 digits: too large; must be a number of "
                                    "magnitude at most 1.798e+308"),
    (("boom", "positive_duration_s"), -10**400, "boom.positive_duration_s = an integer of 401 digits: too large"),
    (("window", "damping"), "0.02", "window.damping = '0.02': must be of type number or object ('0.02' is text"),
    (("boom", "r"), {"dist": "norm", "loc": 0.0, "scale": 0.01, "bounds": [0.5, 0.6]},
     "boom.r.bounds: [0.5, 0.6] holds no probability of norm in floating point"),
    (("boom", "r"), {"dist": "norm", "loc": 0.0, "scale": 0.01, "bounds": [0.37, 0.5]},
     "boom.r.bounds: [0.37, 0.5] holds a probability of only 5.73e-300 of norm, too little to draw from"),
    (("name",), "run-" + "x" * 20, "name = 'run-xxxxxxxxxxxxxxxxxxxx' ends in 'x' repeated 20 times; the workflow "
                                   "(Snakemake) refuses"),
    (("name",), "s" + "ab" * 20, "ends in 'ab' repeated 20 times"),
    (("name",), "a-" * 32, "ends in 'a-' repeated 32 times"),
    (("analysis",), {"target_relative_error": 1.0}, "analysis.target_relative_error = 1.0 is outside the allowed range [1e-06, 1)"),
    (("analysis",), {"target_relative_error": -0.1}, "analysis.target_relative_error = -0.1"),
    (("analysis",), {"sensitivity": {"n": 1000}}, "analysis.sensitivity.n = 1000 is not a power of two (nearest: 1024)"),
    (("analysis",), {"sensitivity": {"n": 32}}, "analysis.sensitivity.n = 32 is outside the allowed range [64, 65536]"),
    (("analysis",), {"sensitivity": {}}, "analysis.sensitivity"),
]


@pytest.mark.parametrize("path,value,message", SCENARIOS, ids=[m[:40] for _, _, m in SCENARIOS])
def test_scenario_files_refused_by_field(tmp_path, capsys, base, path, value, message):
    scenario = write_yaml(tmp_path / "s.yaml", _set(base, path, value))
    out = tmp_path / "shard.parquet"
    assert main(["simulate", str(scenario), "--shard", "0", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err, err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml"]


@pytest.mark.parametrize("text,message", [
    ("name: a\nname: b\n", "key 'name' appears twice"),
    ("- just\n- a list\n", "a scenario is a mapping of fields"),
    ("name: [unclosed", "not valid YAML"),
])
def test_scenario_files_that_are_not_scenarios(tmp_path, capsys, text, message):
    (tmp_path / "s.yaml").write_text(text)
    assert main(["validate", str(tmp_path / "s.yaml")]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def _yaml_with(config, path, literal):
    """The scenario as YAML text with the value at ``path`` written as ``literal`` (text, as typed)."""
    import yaml

    marker = 987654321012345
    text = yaml.safe_dump(_set(config, path, marker), sort_keys=False)
    assert text.count(str(marker)) == 1
    return text.replace(str(marker), literal)


@pytest.mark.parametrize("path,literal,message", [
    (("seed",), "9" * 401, "seed = an integer of 401 digits is outside the allowed range [0, 9223372036854775807]"),
    (("seed",), "9" * 5000, "seed = an integer of 5000 digits: too large; must be at most 9223372036854775807"),
    (("boom", "positive_duration_s"), "9" * 5000, "boom.positive_duration_s = an integer of 5000 digits: too large"),
    (("boom", "s", "loc"), "9" * 401, "boom.s.loc = an integer of 401 digits: too large"),
    (("seed",), "010", "010 is an integer in octal to YAML 1.1 (8) but not to YAML 1.2; write the number without"),
    (("seed",), "12:30", "12:30 is an integer in base 60 to YAML 1.1 (750) but not to YAML 1.2"),
    (("boom", "s", "scale"), "'2e-2'", "boom.s.scale = '2e-2': must be a number ('2e-2' is text here"),
    (("boom", "s", "sclae"), "'2e-2'", "boom.s.sclae: unknown key 'sclae'; did you mean 'scale'?"),
    (("window", "damping"), "1e999", "window.damping = .inf: a finite number is needed"),
    (("description",), "[" * 3000 + "]" * 3000, "nested too deeply to read"),
])
def test_scenario_numbers_as_written(tmp_path, capsys, base, path, literal, message):
    # Typed literals: huge integers (a 401-digit one crashed validate with OverflowError), YAML 1.1's
    # octal and base-60 integers (silently 8 and 750), quoted numbers and typos.
    (tmp_path / "s.yaml").write_text(_yaml_with(base, path, literal))
    assert main(["validate", str(tmp_path / "s.yaml")]) == 2
    err = capsys.readouterr().err
    assert message in err and str(tmp_path / "s.yaml") in err, err
    assert err.count("\n") == 1 and "Traceback" not in err


@pytest.fixture(scope="module")
def glass_base():
    import yaml

    config = yaml.safe_load((REPO / "config/scenarios/residential-breakage.yaml").read_text())
    del config["analysis"]["sensitivity"]
    return {**config, "name": "tiny", "samples": 1024, "shards": 1}


@pytest.fixture(scope="module")
def flight_base():
    import yaml

    config = yaml.safe_load((REPO / "config/scenarios/fighter-overflight-breakage.yaml").read_text())
    return {**config, "name": "tiny", "samples": 64, "shards": 1, "design": "random"}


GLASS_SCENARIOS = [
    (("boom", "overpressure_psf"), 0, "boom.overpressure_psf.value = 0 is outside the allowed range [0.0001, 100000]; "
                                      "the overpressure's median, in psf"),
    (("boom", "overpressure_psf"), 1e-300, "boom.overpressure_psf.value = 1e-300 is outside the allowed range [0.0001, 100000]"),
    (("boom", "overpressure_psf"), {"dist": "lognorm", "s": 0.3, "scale": 1e6},
     "boom.overpressure_psf = 1e+06 is outside the allowed range [0.0001, 100000]"),
    (("campaigns", 0, "regions", 0, "phases"), [{"booms": 10, "overpressure_scale": 1e300}],
     "campaigns.0.regions.0.phases.0: overpressure_scale 1e+300 times the median of boom.overpressure_psf = 1.5e+300 is outside the allowed range [0.0001, 100000]"),
    (("campaigns", 0, "regions", 0, "panes"), 1e300, "campaigns.0.regions.0.panes = 1e+300 is outside the allowed range (0, 1e+12]"),
    (("glass", "panes", 0, "width_m"), 1e300, "glass.panes.0.width_m = 1e+300 is outside the allowed range (0, 100]"),
    (("glass", "panes", 0, "width_m"), 100.0, "glass.panes.0 (small-3mm): 100 m x 0.6 m: the long side may be at most "
                                              "20 times the short one"),
    (("glass", "weakened"), {"share": 0.01, "strength_factor": 1e-300},
     "glass.weakened.strength_factor = 1e-300 is outside the allowed range [0.01, 1]"),
    (("analysis", "fragility"), {"start_psf": 1e-300}, "analysis.fragility.start_psf = 1e-300 is outside the allowed range [0.0001, 100000]"),
    (("analysis", "fragility"), {"at_psf": [1.0, 1e300]}, "analysis.fragility.at_psf.1 = 1e+300 is outside the allowed range [0.0001, 100000]"),
    (("campaigns", 0, "regions", 0, "phases"), [{"booms": 10, "overpressure_psf": 0.0}],
     "campaigns.0.regions.0.phases.0: boom.overpressure_psf.value = 0 is outside the allowed range [0.0001, 100000]"),
    (("campaigns", 0, "regions"), [{"name": "town", "panes": 10, "phases": [{"booms": 1}]},
                                   {"name": "farm", "panes": 10, "phases": [{"booms": 1}]},
                                   {"name": "town", "panes": 5, "phases": [{"booms": 2}]}],
     "campaigns.0.regions.2.name = 'town' is also the name of campaigns.0.regions.0; the regions of a campaign need "
     "names of their own"),
    (("campaigns", 1), {"name": "town-year", "regions": [{"name": "town", "panes": 10, "phases": [{"booms": 1}]}]},
     "campaigns.1.name = 'town-year' is also the name of campaigns.0"),
    (("glass", "panes", 2, "name"), "small-3mm", "glass.panes.2.name = 'small-3mm' is also the name of glass.panes.0"),
]


@pytest.mark.parametrize("path,value,message", GLASS_SCENARIOS, ids=[m[:40] for _, _, m in GLASS_SCENARIOS])
def test_breakage_scenarios_refused_by_field(tmp_path, capsys, glass_base, path, value, message):
    config = copy.deepcopy(glass_base)
    if path == ("campaigns", 1):
        config["campaigns"].append(value)
    else:
        config = _set(config, path, value)
    assert main(["validate", str(write_yaml(tmp_path / "s.yaml", config))]) == 2
    err = capsys.readouterr().err
    assert message in err, err
    assert err.count("\n") == 1 and "Traceback" not in err


def _flight(config, **changes):
    config = copy.deepcopy(config)
    for key, value in changes.items():
        node = config["flight"]
        *parents, last = key.split("__")
        for parent in parents:
            node = node[parent]
        node[last] = value
    return config


FLIGHTS = [
    ({"altitude_m": 86000}, "flight.altitude_m.value = 86000 is outside the allowed range [-4996.07, 85999.95]"),
    ({"altitude_m": 85999.96}, "flight.altitude_m.value = 85999.96 is outside the allowed range [-4996.07, 85999.95]"),
    ({"ground_elevation_m": -5000}, "flight.ground_elevation_m.value = -5000 is outside the allowed range "
                                    "[-4996.07, 85999.95]"),
    ({"altitude_m": {"dist": "uniform", "loc": 9000, "scale": 80000}},
     "flight.altitude_m: uniform reaches 89000, outside the allowed range [-4996.07, 85999.95]"),
    ({"altitude_m": 30000, "flight_path_angle_deg": -10, "lateral_offset_m": 0},
     "flight.altitude_m reaches 30000, outside the allowed range [-4996.07, 28750]; a climbing or descending flight "
     "(flight_path_angle_deg not 0) needs K_d"),
    ({"mach": 1.2, "flight_path_angle_deg": 10, "lateral_offset_m": 0},
     "flight.flight_path_angle_deg reaches 10 deg at flight.mach 1.2: the boom's effective Mach number is 1.09, "
     "below the charts' 1.2"),
    ({"mach": 50, "flight_path_angle_deg": -45, "lateral_offset_m": 0},
     "flight.flight_path_angle_deg reaches -45 deg with flight.mach up to 50: the on-track geometry of so steep and "
     "fast a descent gives no positive effective altitude"),
    ({"aircraft__length_m": 1e300}, "nu (the window frequency x the flight's positive-phase duration (bounded over "
                                    "the flight inputs the design can draw)) reaches "),
    ({"duration_scatter": 1e300}, "outside the allowed range (0, 1e+06]; the solver's range"),
    ({"lateral_offset_m": 1e300}, "outside the allowed range (0, 1e+06]; the solver's range"),
    ({"aircraft": {"length_m": 17.1, "weight_kg": 15000, "shape_factor": 1e300}},
     "outside the allowed range (0, 1e+06]; the solver's range"),
    # (these hung the aggregate: breakage tabulates the overpressure in ln p about its median)
    ({"reflection_factor": 1e-300}, "the flight's median overpressure [psf] reaches 4.8e-301, outside the allowed "
                                    "range [0.0001, 100000]; its nominal boom, bounded over the flight inputs the "
                                    "design can draw, times the median of flight.overpressure_scatter"),
    ({"overpressure_scatter": 1e300}, "the flight's median overpressure [psf] reaches 9.11e+299"),
    ({"aircraft__length_m": 1e-300}, "the flight's median overpressure [psf] reaches 1.08e-226"),
]


@pytest.mark.parametrize("changes,message", FLIGHTS, ids=[m[:40] for _, m in FLIGHTS])
def test_flights_the_simulation_cannot_run_are_refused(tmp_path, capsys, flight_base, changes, message):
    # Each of these validated before, then failed in the simulate job (or gave NaN booms).
    scenario = write_yaml(tmp_path / "s.yaml", _flight(flight_base, **changes))
    assert main(["simulate", str(scenario), "--shard", "0", "-o", str(tmp_path / "shard.parquet")]) == 2
    err = capsys.readouterr().err
    assert message in err, err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml"]


@pytest.mark.parametrize("changes", [
    {"altitude_m": 85999.95, "ground_elevation_m": -4996.07},
    {"mach": 50},
    {"mach": 3, "flight_path_angle_deg": -45, "lateral_offset_m": 0},
    {"mach": 1.5, "altitude_m": 28750, "flight_path_angle_deg": 5, "lateral_offset_m": 0},
    {"duration_scatter": 1e-300},
])
def test_flights_at_the_edges_of_their_ranges_run(tmp_path, flight_base, changes):
    out = tmp_path / "shard.parquet"
    assert main(["simulate", str(write_yaml(tmp_path / "s.yaml", _flight(flight_base, **changes))), "--shard", "0",
                 "-o", str(out)]) == 0
    table = pd.read_parquet(out)
    assert len(table) == 64 and np.isfinite(table["nu"]).all() and np.isfinite(table["overpressure_pa"]).all()


def test_scenario_names_are_refused_exactly_as_snakemake_refuses_wildcards():
    import random

    from snakemake.io import PeriodicityDetector

    from boomrisk.study.checks import check_name
    from boomrisk.study.scenario import ScenarioError

    detector, rng = PeriodicityDetector(), random.Random(20)
    names = ["a" * 19, "a" * 20, "x" + "ab" * 19 + "a", "sst-residential", "run-" + "0" * 19, "run-" + "0" * 20]
    for _ in range(3000):
        unit = "".join(rng.choice("ab-0.") for _ in range(rng.randint(1, 3)))
        names.append(("x" + "".join(rng.choice("ab-0.") for _ in range(rng.randint(0, 8))) +
                      unit * rng.randint(17, 64 // len(unit)))[:64])
    refused = 0
    for name in names:
        try:
            check_name(name, "s.yaml")
            accepted = True
        except ScenarioError:
            accepted = False
        assert accepted == (detector.is_periodic(name) is None), name
        refused += not accepted
    assert 0 < refused < len(names)


def test_one_sample_and_one_replicate_is_a_study(tmp_path, capsys, base):
    # samples: 1 was refused as "analysis.replicates = 1 ... leaves 1 samples per replicate"; a single design
    # has no interval over replicates to need 8 of them.
    for design, extra in (("random", {}), ("lhs", {"replicates": 1}), ("sobol", {"replicates": 1})):
        config = {**base, "samples": 1, "shards": 1, "design": design, "analysis": extra}
        scenario = write_yaml(tmp_path / f"{design}.yaml", config)
        assert main(["validate", str(scenario)]) == 0
        out = tmp_path / f"{design}.parquet"
        assert main(["simulate", str(scenario), "--shard", "0", "-o", str(out)]) == 0
        assert len(pd.read_parquet(out)) == 1
    capsys.readouterr()
    config = {**base, "samples": 4, "shards": 1, "design": "random", "analysis": {"replicates": 2}}
    assert main(["validate", str(write_yaml(tmp_path / "r2.yaml", config))]) == 2
    assert ("analysis.replicates = 2 leaves 2 samples per replicate; at least 8 are needed for the interval over "
            "replicates") in capsys.readouterr().err


def test_the_extreme_allowed_precision_settings_run(tmp_path, base):
    # The largest confidence and the smallest target allowed: finite intervals and a samples_needed.
    config = {**base, "name": "edges", "analysis": {"confidence": 0.999999999, "target_relative_error": 1e-6}}
    scenario = write_yaml(tmp_path / "s.yaml", config)
    shards = [tmp_path / f"shard-{k}.parquet" for k in range(2)]
    for k, path in enumerate(shards):
        assert main(["simulate", str(scenario), "--shard", str(k), "-o", str(path)]) == 0
    summary = tmp_path / "summary.json"
    assert main(["aggregate", str(scenario), *map(str, shards), "--tables", str(tmp_path / "t"),
                 "--summary", str(summary)]) == 0
    p = json.loads(summary.read_text())["p_exceed"]
    assert 0 <= p["ci_low"] <= p["p"] <= p["ci_high"] <= 1 and p["target_met"] is False and p["samples_needed"] > 0


def test_study_from_dict_takes_numpy_numbers(base):
    config = copy.deepcopy(base)
    config.update(samples=np.int64(1024), seed=np.uint32(config["seed"]), shards=np.int16(2))
    config["window"]["damping"]["bounds"] = np.array([0.005, 0.10])
    config["window"]["frequency_hz"]["s"] = np.float32(0.5)
    study = br.Study.from_dict(config)
    plain = copy.deepcopy(base)
    plain["window"]["frequency_hz"]["s"] = float(np.float32(0.5))
    assert study.scenario.sha256() == validate_config(plain).sha256()
    assert type(study.scenario.samples) is int and study.scenario.shards == 2


def test_shard_index_outside_the_scenario(tmp_path, capsys, base):
    scenario = write_yaml(tmp_path / "s.yaml", base)
    assert main(["simulate", str(scenario), "--shard", "2", "-o", str(tmp_path / "x.parquet")]) == 2
    assert "--shard 2: the scenario has shards 0 to 1" in capsys.readouterr().err


def test_shards_auto_is_decided_by_the_scenario_alone(base):
    sc = validate_config({**base, "shards": "auto", "samples": 1 << 23})
    assert sc.shards == 4 and validate_config({**base, "shards": "auto"}).shards == 1 and sc.sha256() == validate_config({**base, "samples": 1 << 23}).sha256()


# ----------------------------------------------------------------- shards, summaries, envelopes


@pytest.fixture(scope="module")
def study(tmp_path_factory, base):
    folder = tmp_path_factory.mktemp("study")
    scenario_path = write_yaml(folder / "tiny.yaml", base)
    scenario = load_scenario(scenario_path)
    shards = [folder / "samples" / f"shard-{k:04d}.parquet" for k in range(2)]
    for k, path in enumerate(shards):
        simulate_shard(scenario, k, path)
    write_design(scenario, 0, folder / "design-0000.parquet")
    other = load_scenario(write_yaml(folder / "other.yaml", {**base, "seed": base["seed"] + 1}))
    simulate_shard(other, 1, folder / "other-0001.parquet")
    return folder, scenario_path, shards


SHARD_CASES = [
    (lambda f, s: [s[0], s[0]], "given twice"),
    (lambda f, s: [s[0]], "samples [512, 1024) are in no shard given"),
    (lambda f, s: [s[1]], "samples [0, 512) are in no shard given"),
    (lambda f, s: [f / "design-0000.parquet", s[1]], "not a solved shard (its table kind is design)"),
    (lambda f, s: [s[0], f / "other-0001.parquet"], "belongs to another study"),
    (lambda f, s: [s[0], f / "missing.parquet"], "shard file not found"),
    (lambda f, s: [s[0], f / "tiny.yaml"], "not a readable Parquet file"),
    (lambda f, s: [s[0], f / "samples"], "shard file is a directory, not a file"),
    (lambda f, s: [s[0], _empty_file(f / "empty.parquet")], "empty.parquet: not a readable Parquet file"),
]


def _empty_file(path):
    path.write_bytes(b"")
    return path


@pytest.mark.parametrize("pick,message", SHARD_CASES, ids=[m[:30] for _, m in SHARD_CASES])
def test_aggregate_checks_every_shard(tmp_path, capsys, study, pick, message):
    folder, scenario_path, shards = study
    paths = [str(p) for p in pick(folder, shards)]
    tables, summary = tmp_path / "tables", tmp_path / "summary.json"
    assert main(["aggregate", str(scenario_path), *paths, "--tables", str(tables), "--summary", str(summary)]) == 2
    err = capsys.readouterr().err
    assert message in err, err
    assert err.count("\n") == 1 and list(tmp_path.iterdir()) == []


def test_aggregate_names_a_copied_shard(tmp_path, capsys, study):
    folder, scenario_path, shards = study
    copy_path = tmp_path / "shard-0000.parquet"
    shutil.copy(shards[1], copy_path)
    args = ["aggregate", str(scenario_path), str(copy_path), str(shards[1]), "--tables", str(tmp_path / "t"),
            "--summary", str(tmp_path / "summary.json")]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "samples [512, 1024) are also in" in err and "copied or stale" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["shard-0000.parquet"]


def test_aggregate_in_any_order_is_the_same(tmp_path, study):
    folder, scenario_path, shards = study
    for name, order in (("a", shards), ("b", shards[::-1])):
        assert main(["aggregate", str(scenario_path), *map(str, order), "--tables", str(tmp_path / name),
                     "--summary", str(tmp_path / name / "summary.json")]) == 0
    assert (tmp_path / "a/exceedance.parquet").read_bytes() == (tmp_path / "b/exceedance.parquet").read_bytes()


@pytest.mark.parametrize("content,message", [
    ({"scenario": "x"}, "no field 'mode'"),
    ({"scenario": "x", "mode": "population", "design": "sobol", "samples": 1, "p_exceed": {"k": 1}},
     "no field p_exceed.n"),
    ("not json", "not valid JSON"),
    ([1, 2], "a study summary is a JSON object"),
])
def test_compare_refuses_what_is_not_a_summary(tmp_path, capsys, content, message):
    path = tmp_path / "summary.json"
    path.write_text(content if isinstance(content, str) else json.dumps(content))
    assert main(["compare", str(path), "--table", str(tmp_path / "c.csv"), "--figure", str(tmp_path / "c.png")]) == 2
    err = capsys.readouterr().err
    assert message in err and str(path) in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["summary.json"]


@pytest.mark.parametrize("text,message", [
    ("# provenance\nnu,dmf\n0,1\n0,2\n", "nu must be strictly increasing (line 4: 0 after 0)"),
    ("nu,value\n0,1\n1,2\n", "lacks column(s) ['dmf']"),
    ("nu,dmf\n0,1\n1,nan\n", "dmf must be finite"),
    ("nu,dmf\n0,1\n", "needs at least two points"),
])
def test_envelope_files_are_checked(tmp_path, capsys, text, message):
    path = tmp_path / "env.csv"
    path.write_text(text)
    assert main(["envelope", "check", str(path)]) == 2
    err = capsys.readouterr().err
    assert message in err and str(path) in err


def test_paper_finds_its_envelope_from_any_folder_and_writes_all_or_nothing(tmp_path, monkeypatch):
    # The packaged reconstruction is found from the package (the .test workflow run reproduces the
    # paper in a folder without config/envelopes); a failing reproduction writes nothing.
    from boomrisk.physics.envelope import EnvelopeError, fig20_path
    from boomrisk.report.paper import reproduce

    monkeypatch.chdir(tmp_path)
    assert fig20_path().is_absolute() and fig20_path().read_text().startswith("#")
    with pytest.raises(EnvelopeError):
        reproduce(tmp_path / "paper", quick=True, envelope_path=tmp_path / "missing.csv")
    calls = []

    def fail_after_the_first_figure(label):
        calls.append(label)
        raise RuntimeError("interrupted")

    with pytest.raises(RuntimeError):
        reproduce(tmp_path / "paper", quick=True, progress=fail_after_the_first_figure)
    assert len(calls) == 1 and list(tmp_path.iterdir()) == []


# ------------------------------------------------- every input file through one reader (boomrisk.io.read_text)

_SUMMARY = {"scenario": "x", "mode": "population", "design": "sobol", "samples": 8,
            **{key: {"k": 1, "n": 8, "p": 0.125, "ci_low": 0.01, "ci_high": 0.5}
               for key in ("p_exceed", "p_dmf_gt_2.0", "p_dmf_gt_2.5")}}

#: Each command's input file: (name, a valid text, its text with a header and no data, the argv
#: that reads it (file, output folder), what the header-only file is refused with).
READERS = {
    "dmf table": ("in.csv", "nu,s\n0.5,2\n0.7,2.1\n", "nu,s\n",
                  lambda f, out: ["dmf", str(f), "-o", str(out / "o.csv")], "no data rows"),
    "envelope": ("env.csv", "# provenance\nnu,dmf\n0,1\n1,2\n", "# provenance\nnu,dmf\n",
                 lambda f, out: ["envelope", "check", str(f)], "needs at least two points, has 0"),
    "flights": ("f.csv", "mach,altitude_m,length_m,weight_kg,class\n1.4,9754,17.1,15000,large-fighter\n",
                "mach,altitude_m,length_m,weight_kg,class\n",
                lambda f, out: ["boom", "--flights", str(f), "--points", "3", "-o", str(out / "o.csv")], "no flights"),
    "summary": ("summary.json", json.dumps(_SUMMARY, indent=1) + "\n", "{}\n",
                lambda f, out: ["compare", str(f), "--table", str(out / "c.csv"), "--figure", str(out / "c.png")],
                "no field 'scenario'"),
}

ACCEPTED = {
    "utf-8 byte-order mark": lambda text: codecs.BOM_UTF8 + text.encode(),
    "CRLF line ends": lambda text: text.replace("\n", "\r\n").encode(),
    "CR line ends": lambda text: text.replace("\n", "\r").encode(),
    "mark and CRLF": lambda text: codecs.BOM_UTF8 + text.replace("\n", "\r\n").encode(),
    "blank lines": lambda text: ("\n" + text.replace("\n", "\n\n")).encode(),
    "spaces around values": lambda text: text.replace(",", " , ").encode(),
}

REFUSED = {
    "utf-16": (lambda text, header: text.encode("utf-16"), "UTF-16 text (it starts with a UTF-16 byte-order mark)"),
    "utf-16 without a mark": (lambda text, header: text.encode("utf-16-le"), "line 1: a NUL byte, so not a text file"),
    "latin-1": (lambda text, header: text.encode() + "\u00e9\n".encode("latin-1"), "byte 0xe9 is not UTF-8 text"),
    "empty": (lambda text, header: b"", "empty file"),
    "header only": (lambda text, header: header.encode(), None),
}


def _output_of(argv, capsys, folder):
    """What a successful command made of its input: its output files' bytes (or its stdout)."""
    assert main(argv) == 0, capsys.readouterr().err
    out = capsys.readouterr().out
    made = {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.suffix != ".png"}
    return made or out.replace(str(argv[2]), "FILE")


@pytest.mark.parametrize("variant", ACCEPTED)
@pytest.mark.parametrize("reader", READERS)
def test_every_reader_takes_a_byte_order_mark_and_any_line_ends(tmp_path, capsys, reader, variant):
    name, text, _, argv, _ = READERS[reader]
    plain, other = tmp_path / "plain", tmp_path / "other"
    for folder, data in ((plain, text.encode()), (other, ACCEPTED[variant](text))):
        (folder / "out").mkdir(parents=True)
        (folder / name).write_bytes(data)
    expected = _output_of(argv(plain / name, plain / "out"), capsys, plain / "out")
    got = _output_of(argv(other / name, other / "out"), capsys, other / "out")
    assert got == (expected if isinstance(expected, dict) else expected.replace(str(plain), str(other)))


@pytest.mark.parametrize("variant", [*REFUSED, "a directory"])
@pytest.mark.parametrize("reader", READERS)
def test_every_reader_refuses_the_same_files_the_same_way(tmp_path, capsys, reader, variant):
    name, text, header, argv, header_message = READERS[reader]
    path, out = tmp_path / name, tmp_path / "out"
    out.mkdir()
    if variant == "a directory":
        path.mkdir()
        message = "is a directory, not a file"
    else:
        make, message = REFUSED[variant]
        path.write_bytes(make(text, header))
        message = message or header_message
    assert main(argv(path, out)) == 2
    err = capsys.readouterr().err
    assert message in err and str(path) in err, err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert list(out.iterdir()) == []


def test_an_unreadable_input_is_one_line_naming_it(tmp_path, capsys, monkeypatch):
    # As root every file is readable, so the refusal is simulated where it would come from.
    import pathlib

    src = tmp_path / "in.csv"
    src.write_text("nu\n0.5\n")

    def refuse(path):
        raise PermissionError(13, "Permission denied", str(path))

    monkeypatch.setattr(pathlib.Path, "read_bytes", refuse)
    assert main(["dmf", str(src), "-o", str(tmp_path / "out.csv")]) == 2
    assert capsys.readouterr().err == f"boomrisk: error: cannot read input file {src}: Permission denied\n"


def test_a_long_table_names_the_row_and_line_of_a_bad_value(tmp_path, capsys):
    # Spaces around the numbers: read value by value (not by Arrow), in chunks of rows.
    src = tmp_path / "in.csv"
    src.write_text("nu\n" + " 0.5\n" * 69_999 + " abc\n")
    assert main(["dmf", str(src), "-o", str(tmp_path / "out.csv")]) == 2
    assert "in.csv, row 70000 (line 70001), column 'nu': 'abc' is not a number" in capsys.readouterr().err


# ---------------------------------------------------- outputs: checked up front, all or nothing, one line


@pytest.mark.parametrize("argv,message", [
    (lambda t: ["dmf", str(t / "in.csv"), "-o", str(t / "in.csv" / "x.csv")], "cannot write {t}/in.csv/x.csv: {t}/in.csv is a file, not a folder"),
    (lambda t: ["dmf", str(t / "in.csv"), "-o", str(t / "d.csv")], "cannot write {t}/d.csv: it is a directory"),
    (lambda t: ["spectrum", "-o", str(t / "c.csv"), "--plot", str(t / "d.csv")], "cannot write {t}/d.csv: it is a directory"),
    (lambda t: ["spectrum", "-o", str(t / "c.csv"), "--plot", str(t / "c.csv")], "--plot {t}/c.csv: also given as --output"),
    (lambda t: ["envelope", "fig20", "-o", str(t / "d.csv")], "cannot write {t}/d.csv: it is a directory"),
    (lambda t: ["paper", "--quick", "--out-dir", str(t / "in.csv")], "cannot write into {t}/in.csv: it is a file, not a folder"),
    (lambda t: ["plot", str(t / "s.yaml"), "--tables", str(t), "--figures", str(t / "in.csv" / "f")], "{t}/in.csv is a file, not a folder"),
])
def test_outputs_are_checked_before_anything_runs(tmp_path, capsys, argv, message):
    (tmp_path / "in.csv").write_text("nu\n0.5\n")
    (tmp_path / "d.csv").mkdir()
    before = sorted(tmp_path.rglob("*"))
    assert main(argv(tmp_path)) == 2
    err = capsys.readouterr().err
    assert message.format(t=tmp_path) in err, err
    assert err.count("\n") == 1 and sorted(tmp_path.rglob("*")) == before


def _old_outputs(folder):
    """An earlier run's outputs in ``folder``: {path: bytes}."""
    from boomrisk.layout import TABLES

    (folder / "tables").mkdir(parents=True)
    for name in TABLES[:2]:
        (folder / "tables" / f"{name}.parquet").write_bytes(b"earlier " + name.encode())
    return {p: p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def test_aggregate_onto_a_directory_writes_nothing(tmp_path, capsys, study):
    folder, scenario_path, shards = study
    old = _old_outputs(tmp_path)
    (tmp_path / "summary.json").mkdir()
    args = ["aggregate", str(scenario_path), *map(str, shards), "--tables", str(tmp_path / "tables"),
            "--summary", str(tmp_path / "summary.json")]
    assert main(args) == 2
    captured = capsys.readouterr()
    assert f"cannot write {tmp_path / 'summary.json'}: it is a directory" in captured.err and captured.out == ""
    assert captured.err.count("\n") == 1
    assert {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()} == old  # no table, no .tmp


def test_aggregate_puts_everything_back_when_a_final_rename_fails(tmp_path, capsys, study):
    # A target that is a folder is found only when its temporary is renamed onto it, after the
    # other tables have been renamed: they are put back as they were (or removed), and nothing is printed.
    from boomrisk.layout import TABLES

    folder, scenario_path, shards = study
    old = _old_outputs(tmp_path)
    (tmp_path / "tables" / f"{TABLES[-1]}.parquet").mkdir()
    args = ["aggregate", str(scenario_path), *map(str, shards), "--tables", str(tmp_path / "tables"),
            "--summary", str(tmp_path / "summary.json")]
    assert main(args) == 2
    captured = capsys.readouterr()
    assert f"cannot write {tmp_path / 'tables' / TABLES[-1]}.parquet: it is a directory" in captured.err
    assert captured.err.count("\n") == 1 and captured.out == ""
    assert {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()} == old


def test_a_failing_rename_puts_back_the_targets_already_renamed(tmp_path, monkeypatch):
    from boomrisk import io as bio

    (tmp_path / "a.txt").write_text("earlier a")
    real_replace, calls = os.replace, []

    def replace_once_then_refuse(src, dst):
        calls.append(dst)
        if len(calls) == 3:  # a.txt, b.txt renamed; c.txt refused
            raise PermissionError(13, "Permission denied", str(dst))
        return real_replace(src, dst)

    monkeypatch.setattr(bio.os, "replace", replace_once_then_refuse)
    with pytest.raises(bio.OutputError) as info:
        with bio.all_or_nothing():
            for name in ("a.txt", "b.txt", "c.txt"):
                with bio.atomic_path(tmp_path / name) as tmp:
                    tmp.write_text(f"new {name}")
    monkeypatch.undo()
    assert str(info.value) == f"cannot write {tmp_path / 'c.txt'}: permission denied (the folder {tmp_path} is read-only or not yours)"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"] and (tmp_path / "a.txt").read_text() == "earlier a"


@pytest.mark.parametrize("where", ["temporary", "write", "rename"])
def test_a_permission_error_names_the_output_on_one_line(tmp_path, capsys, monkeypatch, where):
    # As root a read-only folder is still writable, so the refusal is simulated where it would come from.
    from boomrisk import io as bio

    src = tmp_path / "in.csv"
    src.write_text("nu\n0.5\n")
    results = tmp_path / "results"
    results.mkdir()
    out = results / "out.parquet"

    def refuse(path, *args, **kwargs):
        raise PermissionError(13, "Permission denied", str(path))

    if where == "temporary":
        monkeypatch.setattr(bio, "_new_temporary", refuse)
    elif where == "write":
        monkeypatch.setattr(bio.pq, "write_table", lambda table, path, **kw: refuse(path))
    else:
        monkeypatch.setattr(bio.os, "replace", refuse)
    assert main(["dmf", str(src), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err == f"boomrisk: error: cannot write {out}: permission denied (the folder {results} is read-only or not yours)\n"
    assert list(results.iterdir()) == []  # no temporary left


def test_atomic_path_under_a_file_names_the_target(tmp_path):
    from boomrisk.io import OutputError, atomic_path

    (tmp_path / "file").write_text("x")
    with pytest.raises(OutputError, match="cannot write .*/file/sub/out.csv: .*/file is a file, not a folder"):
        with atomic_path(tmp_path / "file" / "sub" / "out.csv"):
            pass


@pytest.mark.parametrize("change,message", [
    ({"design": "lhs", "samples": 1000}, "analysis.replicates = 16 (the default for design: lhs) does not divide "
                                         "samples = 1000"),
    ({"samples": 64}, "analysis.replicates = 16 (the default for design: sobol) leaves 4 samples per replicate"),
    ({"nu_grid": {"start": 0.1, "stop": 2.0, "num": 10}, "analysis": {"sensitivity": {"n": 64}}},
     "analysis.sensitivity: population mode only"),
    ({"boom": {"s": 2.0, "positive_duration_s": 0.15}, "window": {"damping": 0.02, "frequency_hz": 15.0},
      "analysis": {"sensitivity": {"n": 64}}}, "analysis.sensitivity: every input is a constant"),
])
def test_replicates_and_sensitivity_refused(tmp_path, capsys, base, change, message):
    config = {**copy.deepcopy(base), **change}
    if "nu_grid" in config:
        del config["boom"]["positive_duration_s"], config["window"]["frequency_hz"]
    scenario = write_yaml(tmp_path / "s.yaml", config)
    assert main(["validate", str(scenario)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err


def test_aggregate_names_a_shard_damaged_past_its_footer(tmp_path, capsys, study):
    # A complete footer, corrupted data pages: the aggregation's one line names the file and the fix
    # (Arrow's own message, such as "ZSTD decompression failed", named none).
    folder, scenario_path, shards = study
    data = bytearray(shards[1].read_bytes())
    footer = int.from_bytes(data[-8:-4], "little")
    for i in range(4, len(data) - 8 - footer, 7):
        data[i] ^= 0x5A
    damaged = tmp_path / "shard-0001.parquet"
    damaged.write_bytes(bytes(data))
    args = ["aggregate", str(scenario_path), str(shards[0]), str(damaged), "--tables", str(tmp_path / "t"),
            "--summary", str(tmp_path / "summary.json")]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert f"{damaged}: damaged, its data cannot be read" in err and "delete it and run again" in err, err
    assert err.count("\n") == 1 and sorted(p.name for p in tmp_path.iterdir()) == ["shard-0001.parquet"]


def test_a_design_shard_of_another_shard_count_is_refused(study, base, tmp_path, capsys):
    # The scenario hash leaves out `shards` (results do not depend on it), so a design written for 2 shards
    # passed the hash check when solved as shard 0 of 4: samples [0, 512) taken for [0, 256). Refused now.
    folder, _, _ = study
    four = write_yaml(tmp_path / "tiny.yaml", {**base, "shards": 4})
    out = tmp_path / "solved.parquet"
    assert main(["solve", str(four), str(folder / "design-0000.parquet"), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "design shard 0 of 2 (samples [0, 512)) is not shard 0 of this scenario's 4 (samples [0, 256))" in err
    assert err.count("\n") == 1 and not out.exists()


def test_one_coverage_check_for_every_kind_of_shard():
    # check_coverage: the study's samples and the sensitivity design's rows, one rule and one message shape.
    from boomrisk.study.shards import ShardError, check_coverage

    assert check_coverage([(4, 8, "b"), (0, 4, "a")], 8, "samples", "the scenario has 8") == ["a", "b"]
    for ranges, message in [
        ([(0, 4, "a"), (2, 8, "b")], "b: samples [2, 8) are also in a (a copied or stale shard)"),
        ([(0, 2, "a"), (4, 8, "b")], "samples [2, 4) are in no shard given (before b)"),
        ([(0, 4, "a")], "samples [4, 8) are in no shard given (the scenario has 8)"),
    ]:
        with pytest.raises(ShardError) as caught:
            check_coverage(ranges, 8, "samples", "the scenario has 8")
        assert str(caught.value) == message
