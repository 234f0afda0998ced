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


def _table():
    rows = [("facade factor", "0.5", 0.03), ("facade factor", "2", 16.0), ("panes per region", "x0.5", 0.5),
            ("panes per region", "x2", 2.0), ("load duration", "equivalent", 0.55)]
    return pd.DataFrame([{"campaign": "town", "assumption": a, "value": v, "expected_broken": 10 * r,
                          "baseline": 10.0, "ratio": r} for a, v, r in rows])


def test_each_setting_is_a_bar_from_the_baseline_to_its_ratio_widest_on_top(drawn):
    plots.plot_assumptions(_table(), {"town": {"expected_broken": 10.0, "ci_low": 9.0, "ci_high": 11.0}}, "t", "x.png")
    (ax,) = drawn[0].axes
    bars = [p for p in ax.patches if isinstance(p, matplotlib.patches.Rectangle) and abs(p.get_height() - 0.6) < 1e-9]
    spans = sorted((round(min(b.get_x(), b.get_x() + b.get_width()), 12), round(max(b.get_x(), b.get_x() +
                                                                                         b.get_width()), 12))
                   for b in bars)
    assert spans == sorted([(0.03, 1.0), (1.0, 16.0), (0.5, 1.0), (1.0, 2.0), (0.55, 1.0)])
    labels = [t.get_text() for t in ax.get_yticklabels()]
    assert labels == ["load duration", "panes per region", "facade factor"]  # widest (log span) at the top
    assert ax.get_xscale() == "log"


def test_without_a_table_the_figure_says_why(drawn, tmp_path):
    empty = _table().iloc[0:0]
    plots.plot_assumptions(empty, {}, "t", tmp_path / "a.png")
    text = " ".join(t.get_text() for t in drawn[0].axes[0].texts).replace("\n", " ")
    assert "one_at_a_time: true" in text
