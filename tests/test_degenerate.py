"""Degenerate but valid studies run end to end (issue 20): constant inputs, one input, one sample, no boom heard,
no load, huge regions. A table that needs a varying input is written empty (its columns kept) with a note, and
its figure says why; a probability that is 0 by construction says so instead of asking for more samples."""

import copy
import json

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from conftest import DRAWN_PNG_BYTES

from boomrisk.api import Study
from boomrisk.layout import BREAKAGE_FIGURES, BREAKAGE_TABLES, FIGURES, TABLES

ENVELOPE = "config/envelopes/crocker_hudson_1969_fig20.csv"
SMALL_PANE = {"name": "small-3mm", "share": 1.0, "width_m": 0.9, "height_m": 0.6, "thickness_mm": 3,
              "type": "annealed"}
#: Small campaign and sensitivity designs (the schema's least bootstrap), so that each study takes seconds.
SMALL_ANALYSIS = {"campaign_design": {"panes": 64, "booms": 16, "bootstrap": 10}}


def constant_dmf_config(**changes):
    """Every input of the DMF a constant, the overpressure log-normal: the all-log-normal closed-form check's
    study (tests/study/test_breakage_summary.py), with the default GFPM panes."""
    config = {"name": "constant-dmf", "samples": 1024, "seed": 11, "design": "sobol",
              "boom": {"s": 2.0, "positive_duration_s": 0.15,
                       "overpressure_psf": {"dist": "lognorm", "s": 0.3, "scale": 1.5}},
              "window": {"damping": 0.02, "frequency_hz": 15.0},
              "glass": {"panes": [dict(SMALL_PANE)]},
              "analysis": copy.deepcopy(SMALL_ANALYSIS), "envelope": ENVELOPE}
    config.update(changes)
    return config


def run(config, tmp_path):
    return Study.from_dict(config).run(folder=tmp_path, progress=False)


def asks_for_more_samples(summary):
    return [w for w in summary["warnings"] if "more samples" in w and "change nothing" not in w]


def check_outputs(result, breakage=False):
    """Every table of the study written, every figure drawn."""
    for name in TABLES + (BREAKAGE_TABLES if breakage else ()):
        assert name in result.tables, name
    for name in FIGURES + (BREAKAGE_FIGURES if breakage else ()):
        assert result.figures[name].stat().st_size > DRAWN_PNG_BYTES, name


def test_every_dmf_input_constant_writes_empty_drivers_with_a_note(tmp_path):
    # Before: "No objects to concatenate" in aggregate (nothing varies to bin), then sensitivity's TypeError.
    config = constant_dmf_config(analysis={**SMALL_ANALYSIS, "sensitivity": {"n": 64, "bootstrap": 20}})
    result = run(config, tmp_path)
    check_outputs(result, breakage=True)
    summary = result.summary
    for name in ("drivers", "rank_correlation"):
        table = result.tables[name]
        assert table.empty and "no varying input" in summary["notes"][name]
        meta = pq.read_schema(result.folder / "tables" / f"{name}.parquet").metadata
        assert "no varying input" in json.loads(meta[b"note"])
    assert list(result.tables["drivers"].columns) == ["parameter", "bin_low", "bin_high", "label", "n", "k", "p",
                                                      "ci_low", "ci_high", "method", "confidence"]
    assert list(result.tables["rank_correlation"].columns) == ["parameter", "n", "spearman_dmf", "spearman_ratio"]
    # P(DMF > envelope) is 0 by construction (every sample the same boom and window): said, not "run more samples"
    assert summary["p_exceed"]["k"] == 0 and "by construction" in summary["notes"]["p_exceed"]
    assert not [w for w in summary["warnings"] if "exceedance" in w]
    # one sampled input (the overpressure): its indices are 1 by definition; the constant DMF has none
    sensitivity = summary["sensitivity"]
    assert "dmf" in sensitivity["notes"] and "constant" in sensitivity["notes"]["dmf"]
    assert summary["sensitivity_top"]["log p_break"][0]["total_order"] == 1.0
    assert result.figures["sensitivity"].stat().st_size > DRAWN_PNG_BYTES


def test_every_input_constant_without_glass(tmp_path):
    config = {"name": "all-constant", "samples": 256, "seed": 1, "design": "random",
              "boom": {"s": 2.0, "positive_duration_s": 0.15}, "window": {"damping": 0.02, "frequency_hz": 15.0},
              "envelope": ENVELOPE}
    result = run(config, tmp_path)
    check_outputs(result)
    assert result.tables["drivers"].empty and not asks_for_more_samples(result.summary)
    assert "by construction" in result.summary["notes"]["p_exceed"]


def test_spectrum_of_one_boom_is_exact(tmp_path):
    # Spectrum mode with nothing sampled: every sample is the same curve. This one crosses the envelope (a
    # repeated wave, delay 1 tau, amp 1: about half the grid above it): the curve-crossing probability is 1
    # exactly, P(DMF > envelope) over the rows the share of the grid above the envelope, and neither asks for
    # more samples.
    config = {"name": "one-curve", "samples": 16, "seed": 1, "design": "random",
              "boom": {"s": 2.0, "delay": 1.0, "amp": 1.0}, "window": {"damping": 0.0},
              "nu_grid": {"start": 0.1, "stop": 3.0, "num": 60, "spacing": "linear"}, "envelope": ENVELOPE}
    result = run(config, tmp_path)
    check_outputs(result)
    summary = result.summary
    crossing, share = summary["p_curve_crosses_envelope"]["p"], summary["p_exceed"]["p"]
    assert crossing == 1.0 and 0 < share < 1 and result.tables["drivers"].empty
    assert "P(the curve crosses the envelope) is 1" in summary["notes"]["p_exceed"]
    assert not asks_for_more_samples(summary)


def test_only_breakage_inputs_random(tmp_path):
    # The DMF constant; the pane class, the weakened share and the overpressure sampled; a campaign.
    config = constant_dmf_config(name="breakage-only")
    config["glass"] = {"panes": [{**SMALL_PANE, "share": 0.5},
                                 {**SMALL_PANE, "name": "picture-6mm", "share": 0.5, "width_m": 2.4, "height_m": 1.5,
                                  "thickness_mm": 6}],
                       "weakened": {"share": 0.01, "strength_factor": 0.3}}
    config["campaigns"] = [{"name": "c", "regions": [{"name": "town", "panes": 1000, "phases": [{"booms": 10}]}]}]
    result = run(config, tmp_path)
    check_outputs(result, breakage=True)
    assert result.tables["drivers"].empty
    shift = result.tables["failure_shift"]
    assert set(shift["parameter"]) == {"overpressure_pa"}  # the only input that varies and acts
    assert result.summary["p_break"]["p"] > 0 and result.figures["campaign"].stat().st_size > DRAWN_PNG_BYTES


def test_a_single_varying_input_with_sensitivity(tmp_path):
    config = {"name": "one-input", "samples": 512, "seed": 3, "design": "sobol",
              "boom": {"s": 2.0, "positive_duration_s": 0.15},
              "window": {"damping": {"dist": "lognorm", "s": 0.5, "scale": 0.02, "bounds": [0.005, 0.1]},
                         "frequency_hz": 15.0},
              "analysis": {"sensitivity": {"n": 64, "bootstrap": 20}}, "envelope": ENVELOPE}
    result = run(config, tmp_path)
    check_outputs(result)
    assert set(result.tables["drivers"]["parameter"]) == {"damping", "nu"}  # (nu = f sqrt(1 - damping^2) tau')
    table = result.tables["sensitivity"]
    assert set(table["input"]) == {"window.damping"}
    assert np.all(table[["first_order", "total_order", "first_low", "total_high"]].to_numpy() == 1.0)


@pytest.mark.parametrize("samples", [1, 8])
def test_one_sample_one_replicate_one_pane_class(tmp_path, monkeypatch, samples):
    # The smallest study: one sample (samples: 1 is the schema's minimum; scenario validation's own floor of
    # samples per replicate is set aside here, see the report), one replicate, one pane class, a campaign
    # of one pane and one boom on the schema's least nested design.
    import boomrisk.study.checks as scenario_module

    monkeypatch.setattr(scenario_module, "MIN_PER_REPLICATE", 1)
    config = constant_dmf_config(name="smallest", samples=samples, design="random")
    config["boom"]["s"] = {"dist": "uniform", "loc": 1.6, "scale": 0.6}
    config["analysis"] = {"replicates": 1, "campaign_design": {"panes": 2, "booms": 2, "bootstrap": 10}}
    config["campaigns"] = [{"name": "c", "regions": [{"name": "house", "panes": 1, "phases": [{"booms": 1}]}]}]
    result = run(config, tmp_path)
    check_outputs(result, breakage=True)
    summary = result.summary
    assert summary["p_exceed"]["n"] == samples and 0 <= summary["p_break"]["ci_low"] <= summary["p_break"]["ci_high"] <= 1
    assert result.figures["campaign"].stat().st_size > DRAWN_PNG_BYTES


def no_boom_config():
    """A flight whose houses are all 100 km from the track, beyond the carpet's cutoff (about 11 km)."""
    return {"name": "no-boom", "samples": 1024, "seed": 1, "design": "sobol",
            "flight": {"mach": 1.4, "altitude_m": 9754,
                       "aircraft": {"length_m": 17.1, "weight_kg": 15000, "class": "large-fighter"},
                       "lateral_offset_m": 100000},
            "boom": {"s": {"dist": "triang", "c": 0.6667, "loc": 1.6, "scale": 0.6}},
            "window": {"damping": 0.02, "frequency_hz": {"dist": "lognorm", "s": 0.4, "scale": 15.0,
                                                         "bounds": [4.0, 60.0]}},
            "glass": {"panes": [dict(SMALL_PANE)]}, "analysis": {"target_relative_error": 0.1},
            "envelope": ENVELOPE}


def test_a_flight_whose_boom_reaches_no_house(tmp_path):
    # Before: "run more samples" twice, then matplotlib's "Data cannot be log-scaled" in the fragility figure.
    result = run(no_boom_config(), tmp_path)
    check_outputs(result, breakage=True)
    summary = result.summary
    assert summary["flight"]["heard"] == 0 and summary["p_exceed"]["k"] == 0 and summary["p_break"]["p"] == 0
    assert not asks_for_more_samples(summary), summary["warnings"]
    assert any("no sample hears a boom" in w and "by construction" in w for w in summary["warnings"])
    assert "no sample hears a boom" in summary["notes"]["p_break"]
    assert summary["overpressure_median_pa"] is None  # no boom heard: no median overpressure
    shift = result.tables["failure_shift"]
    assert shift.empty and "effective_n" in shift.columns and "no sample hears a boom" in summary["notes"]["failure_shift"]
    assert result.figures["carpet"].stat().st_size > DRAWN_PNG_BYTES


def test_no_load_is_refused_with_the_median_range(tmp_path):
    # A constant overpressure of 0: before, "math domain error" (ln 0) in aggregate and in the campaign. Breakage
    # is integrated in ln p about the median, so validation refuses a median of 0 with its range (a boom of 0
    # breaks no pane); below validation the compiled kernels give ln P = -inf at no load (physics/breakage.py).
    from boomrisk.study.scenario import ScenarioError

    config = constant_dmf_config(name="no-load")
    config["boom"]["overpressure_pa"] = 0.0
    del config["boom"]["overpressure_psf"]
    with pytest.raises(ScenarioError, match=r"boom.overpressure_pa.value = 0 is outside the allowed range \[0.004788, 4.788e\+06\]; the overpressure's "
                                                 r"median, in Pa"):
        Study.from_dict(config)


def test_a_region_of_1e300_panes_is_refused_and_the_largest_allowed_runs(tmp_path):
    # Before: OverflowError (a Python int of 1e300 panes into numpy's binomial). Validation bounds a region's panes
    # (1e12); the binomial's limits beyond 2^62 panes are tested on the function (tests/study/test_campaign.py).
    from boomrisk.study.scenario import ScenarioError

    config = constant_dmf_config(name="huge-region")
    config["boom"]["s"] = {"dist": "uniform", "loc": 1.6, "scale": 0.6}
    config["campaigns"] = [{"name": "c", "regions": [{"name": "town", "panes": 1e300, "phases": [{"booms": 10}]}]}]
    with pytest.raises(ScenarioError, match="panes"):
        Study.from_dict(config)
    config["campaigns"][0]["regions"][0]["panes"] = 1e12
    result = run(config, tmp_path)
    c = json.loads((result.folder / "campaign.json").read_text())["campaigns"]["c"]
    values = [c[k] for k in ("expected_broken", "ci_low", "ci_high", "prediction_low", "prediction_high")]
    assert all(np.isfinite(values)) and c["ci_low"] <= c["expected_broken"] <= c["ci_high"] <= 1e12
    assert c["prediction_low"] <= c["expected_broken"] <= c["prediction_high"]
    assert result.figures["campaign"].stat().st_size > DRAWN_PNG_BYTES


def null_interval_study(tmp_path):
    """A small study whose every interval bound is then set to null (summary) and NaN (tables), as a confidence
    too near 1 gives them (Wilson's z is infinite)."""
    config = constant_dmf_config(name="null-bounds", samples=256, design="random")
    config["window"]["frequency_hz"] = {"dist": "lognorm", "s": 0.4, "scale": 15.0, "bounds": [4.0, 60.0]}
    config["campaigns"] = [{"name": "c", "regions": [{"name": "town", "panes": 1000, "phases": [{"booms": 10}]}]}]
    result = run(config, tmp_path)

    def null(entry):
        if isinstance(entry, dict):
            return {k: None if k in ("ci_low", "ci_high") else null(v) for k, v in entry.items()}
        return [null(v) for v in entry] if isinstance(entry, list) else entry

    for name in ("summary.json", "campaign.json"):
        path = result.folder / name
        path.write_text(json.dumps(null(json.loads(path.read_text()))))
    for path in (result.folder / "tables").glob("*.parquet"):
        table = pq.read_table(path)
        frame = table.to_pandas()
        for column in frame.columns:
            if column.startswith("ci_") or column.endswith(("_low", "_high")):
                frame[column] = np.nan
        pq.write_table(pa.Table.from_pandas(frame, preserve_index=False).replace_schema_metadata(
            table.schema.metadata), path)
    return result


def test_null_intervals_are_drawn_without_their_band(tmp_path, capsys):
    # Before: "unsupported format string passed to NoneType.__format__" in plot, a TypeError in compare.
    from boomrisk.cli import main

    result = null_interval_study(tmp_path)
    folder = result.folder
    result.summary = json.loads((folder / "summary.json").read_text())
    assert "[null, null]" in repr(result)
    scenario = str(folder / "scenario.json")
    figures = tmp_path / "figures"
    figures.mkdir()
    assert main(["plot", scenario, "--tables", str(folder / "tables"), "--figures", str(figures),
                 "--precision", str(tmp_path / "precision.csv")]) == 0
    assert main(["plot", scenario, "--breakage", "--tables", str(folder / "tables"), "--figures", str(figures)]) == 0
    for name in FIGURES + BREAKAGE_FIGURES:
        assert (figures / f"{name}.png").stat().st_size > DRAWN_PNG_BYTES, name
    from boomrisk.report.plots import plot_campaign

    campaign = json.loads((folder / "campaign.json").read_text())["campaigns"]
    plot_campaign(pd.read_parquet(folder / "tables" / "campaign_curve.parquet"), campaign, "null", figures / "c.png")
    assert (figures / "c.png").stat().st_size > DRAWN_PNG_BYTES
    summary = str(folder / "summary.json")
    assert main(["compare", summary, summary, "--table", str(tmp_path / "cmp.csv"), "--figure",
                 str(tmp_path / "cmp.png")]) == 0, capsys.readouterr().err
    assert pd.read_csv(tmp_path / "cmp.csv")["p_exceed_ci_low"].isna().all()
    assert (tmp_path / "cmp.png").stat().st_size > DRAWN_PNG_BYTES
