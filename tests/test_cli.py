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
    assert "--damping: damping = 2.0 is outside the allowed range [0, 0.99]" in result.stderr
