"""The command line: boomrisk dmf, boomrisk spectrum and boomrisk boom, including bad input."""

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from conftest import DRAWN_PNG_BYTES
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


def test_boom_command_prints_the_carpet(capsys, tmp_path):
    from boomrisk.cli import main

    args = ["boom", "--mach", "1.4", "--altitude-m", "9754", "--length-m", "17.1", "--weight-kg", "15000", "--class",
            "large-fighter", "--reflection-factor", "2.0"]
    assert main(args) == 0
    out = capsys.readouterr().out.splitlines()
    assert "7,574 m chart-valid" in out[0] and "10,815 m to the cutoff" in out[0]
    first = out[2].split()
    assert first[0] == "0" and first[3] == "1.843" and first[4] == "0.1137"  # the track: 1.84 psf, 114 ms
    assert main(args + ["-o", str(tmp_path / "c.csv"), "--plot", str(tmp_path / "c.png"), "--points", "5"]) == 0
    import pandas as pd

    table = pd.read_csv(tmp_path / "c.csv")
    assert len(table) == 5 and table["lateral_offset_m"].iloc[-1] == pytest.approx(10815.42, abs=0.1)
    assert (tmp_path / "c.png").stat().st_size > DRAWN_PNG_BYTES


BOOM_FLAGS = ["boom", "--mach", "1.4", "--altitude-m", "9754", "--length-m", "17.1", "--class", "large-fighter"]


def test_boom_command_climb_and_descent_differ_on_the_track_only(capsys, tmp_path):
    from boomrisk.cli import main

    rows = {}
    for angle in ("3", "-3"):
        out = tmp_path / f"b{angle}.csv"
        assert main(BOOM_FLAGS + ["--weight-kg", "15000", f"--flight-path-deg={angle}", "-o", str(out)]) == 0
        assert "on the track only" in capsys.readouterr().out
        import pandas as pd

        rows[angle] = pd.read_csv(out)
    assert len(rows["3"]) == len(rows["-3"]) == 1
    assert rows["-3"]["overpressure_pa"][0] > rows["3"]["overpressure_pa"][0]  # a descent booms louder
    assert rows["-3"]["effective_mach"][0] > 1.4 > rows["3"]["effective_mach"][0]


@pytest.mark.parametrize("extra,message", [
    (["--weight-kg", "-5"], "weight_kg = -5 is outside the allowed range (0, "),
    (["--weight-kg", "0"], "weight_kg = 0 is outside the allowed range (0, "),
    (["--weight-kg", "1e308"], "weight_kg = 1e+308 is outside the allowed range (0, 1.8331368355782207e+307]"),
    (["--weight-n", "-5"], "weight_n = -5 is outside the allowed range (0, inf)"),
    (["--weight-kg", "15000", "--points", "1e9"], "--points = 1e+09 is outside the allowed range [2, 100000]"),
    (["--weight-kg", "15000", "--points", "100001"], "--points = 100001 is outside the allowed range [2, 100000]"),
    (["--weight-kg", "15000", "--points", "1"], "--points = 1 is outside the allowed range [2, 100000]"),
    (["--weight-kg", "15000", "--flight-path-deg=-50"], "flight_path_deg = -50 is outside the allowed range [-45, 45]"),
])
def test_boom_command_refuses_weights_in_their_unit_and_bounds_the_points(capsys, tmp_path, extra, message):
    from boomrisk.cli import main

    assert main(BOOM_FLAGS + extra + ["-o", str(tmp_path / "c.csv")]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
    assert list(tmp_path.iterdir()) == []


def test_boom_command_bounds_the_rows_of_a_flights_file(capsys, tmp_path):
    from boomrisk.cli import main

    (tmp_path / "f.csv").write_text("mach,altitude_m,length_m,weight_kg,class\n" +
                                    "1.4,9754,17.1,15000,large-fighter\n" * 11)
    assert main(["boom", "--flights", str(tmp_path / "f.csv"), "--points", "100000"]) == 2
    err = capsys.readouterr().err
    assert "11 flights of --points 100,000 make 1,100,000 rows, more than the 1,000,000 allowed" in err, err


@pytest.mark.parametrize("text,message", [
    ("mach,altitude_m,length_m,weight_kg,class\n1.4,9754,17.1,15000,jumbo\n", "row 1 (line 2), column 'class': 'jumbo' is not one of"),
    ("mach,altitude_m,length_m,weight_kg,class\n1.4,9754,x,15000,large-fighter\n", "row 1 (line 2), column 'length_m': 'x' is not a number"),
    ("mach,altitude_m,length_m,class\n1.4,9754,17.1,large-fighter\n", "row 1 (line 2): give weight_kg or weight_n"),
    ("mach,altitude_m,length_m,weight_kg,class,speed\n1.4,9754,17,1,large-fighter,3\n", "unknown column 'speed'"),
    ("mach,altitude_m,length_m,weight_kg,class\n1.4,9754,17.1,15000,large-fighter\n0.9,9754,17.1,15000,"
     "large-fighter\n", "f.csv, row 2 (line 3): mach = 0.9 is outside the allowed range (1, inf)"),
])
def test_boom_command_refuses_bad_flight_files(tmp_path, capsys, text, message):
    from boomrisk.cli import main

    (tmp_path / "f.csv").write_text(text)
    assert main(["boom", "--flights", str(tmp_path / "f.csv"), "-o", str(tmp_path / "out.csv")]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
    assert not (tmp_path / "out.csv").exists()
