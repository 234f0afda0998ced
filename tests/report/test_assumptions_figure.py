"""The tornado chart of the one-at-a-time table (boomrisk.report.plots.plot_assumptions, issue 21.3)."""

import matplotlib.patches
import pandas as pd
import pytest

import boomrisk.report.plots as plots


@pytest.fixture
def drawn(monkeypatch):
    """The figures plot_assumptions saves, kept open instead of written."""
    figures = []
    monkeypatch.setattr(plots, "save_figure", lambda fig, path, formats=(): figures.append(fig))
    return figures


#: (assumption, value, ratio of the count, ratio of P_b per boom): the facade factor and the panes per region do not
#: move P_b.
ROWS = [("facade factor", "0.5", 0.03, 1.0), ("facade factor", "2", 16.0, 1.0), ("panes per region", "x0.5", 0.5, 1.0),
        ("panes per region", "x2", 2.0, 1.0), ("load duration", "equivalent", 0.3, 0.4),
        ("weakened share", "x2", 1.9, 1.95)]


def _table(campaigns=("town",)):
    return pd.DataFrame([{"campaign": c, "assumption": a, "value": v, "expected_broken": 10 * r, "baseline": 10.0,
                          "ratio": r, "p_break": 1e-6 * q, "p_break_baseline": 1e-6, "p_break_ratio": q}
                         for c in campaigns for a, v, r, q in ROWS])


def _spans(ax):
    bars = [p for p in ax.patches if isinstance(p, matplotlib.patches.Rectangle) and abs(p.get_height() - 0.6) < 1e-9]
    return sorted((round(min(b.get_x(), b.get_x() + b.get_width()), 12), round(max(b.get_x(), b.get_x() +
                                                                                       b.get_width()), 12))
                  for b in bars)


SUMMARY = {"town": {"expected_broken": 10.0, "ci_low": 9.0, "ci_high": 11.0}}


def test_each_setting_is_a_bar_from_the_baseline_to_its_ratio_widest_on_top(drawn):
    old = _table().drop(columns=["p_break", "p_break_baseline", "p_break_ratio"])  # a table without P_b's columns
    plots.plot_assumptions(old, SUMMARY, "t", "x.png")
    (ax,) = drawn[0].axes
    assert _spans(ax) == sorted([(0.03, 1.0), (1.0, 16.0), (0.5, 1.0), (1.0, 2.0), (0.3, 1.0), (1.0, 1.9)])
    labels = [t.get_text() for t in ax.get_yticklabels()]
    # the widest span from the baseline (1) on top: an assumption of one setting too (the load duration's x0.3 is
    # wider than the weakened share's x1.9)
    assert labels == ["weakened share", "load duration", "panes per region", "facade factor"]
    assert ax.get_xscale() == "log"


def test_p_b_per_boom_has_its_own_panel_with_what_moves_it(drawn):
    band = {"p": 1e-6, "ci_low": 0.8e-6, "ci_high": 1.25e-6, "panes": 256, "booms_per_pane": 64}
    plots.plot_assumptions(_table(("town", "city")), {**SUMMARY, "city": SUMMARY["town"]}, "t", "x.png", band)
    p_b, town, city = drawn[0].axes
    assert _spans(p_b) == [(0.4, 1.0), (1.0, 1.95)]  # once, though each campaign's rows repeat it
    assert [t.get_text() for t in p_b.get_yticklabels()] == ["weakened share", "load duration"]
    assert "not moved (not in P_b): facade factor, panes per region" in p_b.get_title()
    (shaded,) = [p for p in p_b.patches if abs(p.get_height() - 0.6) > 1e-9]  # the baseline's interval, relative to it
    assert (round(shaded.get_x(), 12), round(shaded.get_x() + shaded.get_width(), 12)) == (0.8, 1.25)
    assert "1e-06 per boom on 256 panes x 64 booms" in " ".join(t.get_text() for t in p_b.get_legend().get_texts())
    assert _spans(town) == _spans(city) and len(_spans(town)) == 6 and town.get_title() == "campaign town"


def test_without_a_table_the_figure_says_why(drawn, tmp_path):
    empty = _table().iloc[0:0]
    plots.plot_assumptions(empty, {}, "t", tmp_path / "a.png")
    text = " ".join(t.get_text() for t in drawn[0].axes[0].texts).replace("\n", " ")
    assert "one_at_a_time: true" in text
