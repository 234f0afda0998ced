"""The start-here table (boomrisk.report.start_here, boomrisk summary): the headline numbers of a small .test/
breakage study, equal to its summary.json's and campaign.json's, at three significant figures."""

import json
import os

import pytest
from conftest import REPO

from boomrisk.cli import main
from boomrisk.report.start_here import (
    MONTE_CARLO,
    PREDICTION,
    format_value,
    start_here,
    start_here_html,
    start_here_markdown,
    start_here_text,
)

# One worker runs the module, so its study (the module fixture) is run once.
pytestmark = pytest.mark.xdist_group("start-here")

@pytest.fixture(scope="module")
def breakage_study(tmp_path_factory):
    from boomrisk import Study

    folder = tmp_path_factory.mktemp("start-here")
    here = os.getcwd()
    os.chdir(REPO / ".test")
    try:
        Study.from_yaml("config/scenarios/tiny-breakage.yaml").run(folder=folder, progress=False, figures=False)
    finally:
        os.chdir(here)
    return folder / "tiny-breakage"


def test_the_headlines_are_the_summaries_numbers(breakage_study):
    summary = json.loads((breakage_study / "summary.json").read_text())
    campaign = json.loads((breakage_study / "campaign.json").read_text())["campaigns"]["week"]
    rows = start_here([breakage_study])
    by_quantity = {h.quantity: h for h in rows}
    exceed = by_quantity["P(DMF > Figure 20 envelope), per boom"]
    assert (exceed.value, exceed.low, exceed.high) == (summary["p_exceed"]["p"], summary["p_exceed"]["ci_low"],
                                                       summary["p_exceed"]["ci_high"])
    p_b = by_quantity["P_b: a pane breaks under one boom"]
    assert (p_b.value, p_b.low, p_b.high, p_b.method) == (summary["p_break"]["p"], summary["p_break"]["ci_low"],
                                                          summary["p_break"]["ci_high"], summary["p_break"]["method"])
    assert p_b.interval == MONTE_CARLO and "weakened share" in p_b.note
    expected = next(h for h in rows if h.quantity.startswith("expected broken panes, campaign week"))
    # the exposure in words, from the scenario: 1,000 panes under 10 + 4 booms
    assert "1,000 panes under 14 booms in 2 phases (town)" in expected.quantity
    assert (expected.value, expected.low, expected.high) == (campaign["expected_broken"], campaign["ci_low"],
                                                             campaign["ci_high"])
    counted = next(h for h in rows if h.interval == PREDICTION)
    assert (counted.low, counted.high) == (campaign["prediction_low"], campaign["prediction_high"])
    assert all(h.default for h in rows) and all(h.scenario == "tiny-breakage" for h in rows)
    # every rendering shows the numbers at three significant figures, with the interval's kind
    text, markdown, page = start_here_text(rows), start_here_markdown(rows), start_here_html(rows)
    for shown in (format_value(summary["p_break"]["p"]), format_value(campaign["expected_broken"], "panes"),
                  f"[{campaign['prediction_low']:,}, {campaign['prediction_high']:,}]"):
        assert shown in text and shown in markdown and shown in page, shown
    assert "(default: start here)" in text and PREDICTION in page and "<table" in page


@pytest.mark.parametrize("value, unit, shown", [
    (0.0071907, "probability", "0.719%"), (9.025514e-7, "probability", "9.03e-7"), (0.0092, "probability", "0.920%"),
    (1.0, "probability", "100%"), (0.0, "probability", "0"), (6.0086, "panes", "6.01"), (532.8, "panes", "533"),
    (1234567.0, "panes", "1,230,000"), (12, "panes", "12"), (None, "panes", "\u2013"),
])
def test_three_significant_figures(value, unit, shown):
    assert format_value(value, unit) == shown


def test_summary_command_prints_and_writes_the_table(breakage_study, tmp_path, capsys):
    assert main(["summary", str(breakage_study), "--html", str(tmp_path / "s.html"),
                 "--markdown", str(tmp_path / "s.md")]) == 0
    out = capsys.readouterr().out
    assert out.startswith("tiny-breakage (default: start here)\n") and "P_b: a pane breaks under one boom" in out
    assert "<table" in (tmp_path / "s.html").read_text() and (tmp_path / "s.md").read_text().startswith("| study")
    # a folder that holds no study: one line, exit 2, nothing written
    assert main(["summary", str(tmp_path), "--html", str(tmp_path / "t.html")]) == 2
    assert capsys.readouterr().err.strip() == (f"boomrisk: error: {tmp_path}: no summary.json (is it a study's "
                                               f"results folder, results/<name>/?)")
    assert not (tmp_path / "t.html").exists()
