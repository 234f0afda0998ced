"""The command line: boomrisk dmf and boomrisk spectrum, including bad input."""

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

import boomrisk as br
from boomrisk.cli import main


def combined_cases():
    return pd.DataFrame(
        {
            "s": [1.6, 2.0, 2.2, 1.9],
            "r": [0.0, 0.1, 0.5, 0.05],
            "u": [0.0, 0.2, 0.1, 0.0],
            "delay": [np.nan, 1.5, 0.3, np.nan],
            "amp": [1.0, 0.8, 1.0, 1.0],
            "damping": [0.0, 0.02, 0.05, 0.01],
            "nu": [0.5, 1.2, 2.4, 0.1],
        }
    )


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_dmf_appends_exact_values(tmp_path, suffix):
    cases = combined_cases()
    src = tmp_path / f"cases{suffix}"
    out = tmp_path / f"out{suffix}"
    cases.to_csv(src, index=False) if suffix == ".csv" else cases.to_parquet(src)
    assert main(["dmf", str(src), "-o", str(out)]) == 0
    table = pd.read_csv(out) if suffix == ".csv" else pd.read_parquet(out)
    expected = br.dmf(cases["nu"].to_numpy(), **{c: cases[c].to_numpy() for c in ["s", "r", "u", "delay", "amp", "damping"]})
    assert list(table.columns) == list(cases.columns) + ["dmf_forced", "dmf_free", "dmf"]
    assert_allclose(table["dmf"], expected.total, rtol=0, atol=0)
    assert_allclose(table["dmf_forced"], expected.forced, rtol=0, atol=0)
    assert_allclose(table["dmf_free"], expected.free, rtol=0, atol=0)


def test_dmf_empty_delay_means_no_second_wave_and_defaults_apply(tmp_path):
    src = tmp_path / "in.csv"
    src.write_text("nu,delay\n0.8,\n0.8,1.0\n")
    out = tmp_path / "out.csv"
    assert main(["dmf", str(src), "-o", str(out)]) == 0
    table = pd.read_csv(out)
    assert table["dmf"][0] == pytest.approx(float(br.dmf(0.8).total), abs=1e-15)
    assert table["dmf"][1] == pytest.approx(float(br.dmf(0.8, delay=1.0).total), abs=1e-15)


def test_dmf_unreadable_or_missing_file(tmp_path, capsys):
    out = tmp_path / "out.csv"
    assert main(["dmf", str(tmp_path / "missing.csv"), "-o", str(out)]) == 2
    assert "not found" in capsys.readouterr().err
    bad = tmp_path / "bad.parquet"
    bad.write_bytes(b"not parquet")
    assert main(["dmf", str(bad), "-o", str(out)]) == 2
    assert "not a readable Parquet file" in capsys.readouterr().err
    assert main(["dmf", str(bad), "-o", str(tmp_path / "out.txt")]) == 2
    assert not out.exists()


def test_spectrum_prints_and_plots(tmp_path, capsys):
    png = tmp_path / "curve.png"
    assert main(["spectrum", "--r", "1.0", "--nu-min", "0.4", "--nu-max", "0.8", "--num", "401", "--plot", str(png)]) == 0
    captured = capsys.readouterr()
    table = pd.read_csv(pd.io.common.StringIO(captured.out))
    assert table["dmf"].max() == pytest.approx(2.668, abs=0.002)
    assert "max DMF" in captured.err
    assert png.stat().st_size > 10_000


def test_console_entry_point_runs(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "boomrisk.cli", "spectrum", "--damping", "2"], capture_output=True, text=True
    )
    assert result.returncode == 2
    assert "--damping: damping = 2 is outside the allowed range [0, 0.99]" in result.stderr


def test_the_library_computes_what_the_commands_print(tmp_path):
    # Issue 19.5: the CLI parses, calls one library function and prints. The dmf table and the flights
    # reader are the library's (boomrisk.physics.cases, boomrisk.io), and give what the commands write.
    from boomrisk.io import InputError, read_flights, read_numeric_table
    from boomrisk.physics.cases import CASE_COLUMNS, dmf_table
    from boomrisk.physics.flight import AIRCRAFT_CLASSES, flight_carpet

    src = tmp_path / "cases.csv"
    combined_cases().to_csv(src, index=False)
    done = []
    columns = dmf_table(read_numeric_table(src, CASE_COLUMNS, nullable=("delay",)), progress=done.append)
    assert main(["dmf", str(src), "-o", str(tmp_path / "out.csv")]) == 0
    assert_allclose(columns["dmf"], pd.read_csv(tmp_path / "out.csv")["dmf"], rtol=1e-9) and sum(done) == 4
    flights = tmp_path / "flights.csv"
    flights.write_text("mach,altitude_m,length_m,weight_kg,class\n1.4,12000,17,15000,large-fighter\n")
    (where, flight), = read_flights(flights, classes=AIRCRAFT_CLASSES)
    assert where == f"{flights}, row 1 (line 2)" and flight["class"] == "large-fighter"
    table, valid, cutoff = flight_carpet(flight, 11)
    assert len(table) == 11 and 0 < valid < cutoff
    flights.write_text("mach,altitude_m,length_m,weight_kg,weight_n,class\n1.4,12000,17,15000,1e5,large-fighter\n")
    with pytest.raises(InputError, match="row 1 .line 2.: give weight_kg or weight_n .exactly one."):
        read_flights(flights, classes=AIRCRAFT_CLASSES)


def test_plot_needs_its_tables_except_for_a_flight(tmp_path, capsys, example_config):
    from conftest import write_yaml

    scenario = tmp_path / "s.yaml"
    write_yaml(scenario, example_config)
    assert main(["plot", str(scenario), "--figures", str(tmp_path / "f")]) == 2
    assert capsys.readouterr().err.strip() == ("boomrisk: error: --tables is required (the study's tables folder), "
                                               "except with --flight")
    assert not (tmp_path / "f").exists()


def test_validate_lists_the_outputs_the_study_writes(tmp_path, capsys, example_config):
    # One answer to "what does this scenario produce" (boomrisk.layout.study_outputs): validate --outputs
    # prints it, and a study run writes exactly those results (Study checks it; here, against the folder).
    from conftest import write_yaml

    from boomrisk import Study

    config = {**example_config, "name": "outputs", "samples": 1024}
    write_yaml(tmp_path / "s.yaml", config)
    assert main(["validate", "--outputs", str(tmp_path / "s.yaml")]) == 0
    listed = capsys.readouterr().out.split()
    assert listed[0] == "results/outputs/summary.json" and "results/outputs/figures/exceedance_curve.png" in listed
    Study.from_dict(config).run(folder=tmp_path / "results", progress=False)
    written = {f"results/{p.relative_to(tmp_path / 'results').as_posix()}"
               for p in (tmp_path / "results" / "outputs").rglob("*")
               if p.is_file() and p.parent.name != "samples" and p.name != "scenario.json"}
    assert written == set(listed)
