"""The paper's checks and reproduction, and the computed envelope shipped with the package
(boomrisk.report.paper)."""

import numpy as np
import pytest

from boomrisk.physics.envelope import computed_envelope
from boomrisk.report.paper import checks_table, reproduce


def test_paper_checks_agree():
    table = checks_table()
    checks = table[table["kind"] == "check"]
    failed = checks[~checks["agrees"].astype(bool)]
    assert failed.empty, failed[["check", "paper", "ours"]].to_string()
    assert len(checks) >= 25


@pytest.mark.slow  # 15 s, mostly figures; `make paper` (CI) runs the whole reproduction with its checks too
def test_reproduction_target_on_a_small_grid(tmp_path):
    checks = reproduce(tmp_path, quick=True)
    assert checks["agrees"].all()
    names = {p.name for p in (tmp_path / "figures").iterdir()}
    for stem in ("fig03-06_asymmetry", "fig07-10_rise_time", "fig11_time_history", "fig12-15_damping",
                 "fig16-19_spikes", "section7_two_waves", "section7_free_factor", "section4_sine_pulse",
                 "fig20_envelope"):
        assert f"{stem}.png" in names and f"{stem}.svg" in names
    assert (tmp_path / "checks.csv").is_file() and (tmp_path / "computed_envelope.csv").is_file()


def test_shipped_bound_is_made_by_the_current_code_and_search():
    # The paper job reads the computed envelope shipped with the package; a change to the solver or the search
    # without `make paper-data` would serve a bound other code made, so the shipped record's hash must be current.
    from boomrisk.report.paper import BOUND_SEARCH, bound_inputs_sha256, shipped_bound

    shipped, reason = shipped_bound()
    assert shipped is not None, reason
    assert list(shipped.columns) == ["nu"] + [f"grid_{m}" for m in BOUND_SEARCH["levels"]] + ["dmf", "s", "r", "u"]
    assert len(shipped) == BOUND_SEARCH["nu"][2]
    # the polished bound is at least every grid level's maximum, and the grids rise with their level
    assert (shipped["dmf"] >= shipped[[c for c in shipped.columns if c.startswith("grid_")]].max(axis=1)).all()
    assert bound_inputs_sha256() != bound_inputs_sha256({**BOUND_SEARCH, "polish_starts": 5})


def test_shipped_bound_agrees_with_a_fresh_search_at_a_few_nu():
    # `make paper` (CI) searches the whole grid afresh; here three of its nu, the peak among them, by the same search.
    from boomrisk.report.paper import BOUND_SEARCH, shipped_bound

    shipped, _ = shipped_bound()
    rows = shipped.iloc[[5, int(np.argmax(shipped["dmf"].to_numpy())), 140]]
    fresh = computed_envelope(rows["nu"].to_numpy(), levels=BOUND_SEARCH["levels"],
                              polish_starts=BOUND_SEARCH["polish_starts"])
    np.testing.assert_allclose(fresh["dmf"].to_numpy(), rows["dmf"].to_numpy(), rtol=0, atol=1e-9)


def test_check_bound_refuses_a_changed_bound():
    from boomrisk.report.paper import StaleBoundError, check_bound, shipped_bound

    shipped, _ = shipped_bound()
    assert check_bound(shipped.copy(), shipped) == 0.0
    moved = shipped.copy()
    moved.loc[7, "dmf"] += 1e-6
    with pytest.raises(StaleBoundError, match="differs from data/computed_envelope.csv by up to 1e-06"):
        check_bound(moved, shipped)
    with pytest.raises(StaleBoundError, match="grid differs"):
        check_bound(shipped.iloc[:-1], shipped)


def test_the_paper_job_reads_the_shipped_bound_and_says_so(tmp_path):
    from boomrisk.report.paper import _bound

    bound, origin = _bound(quick=False, recompute=False)
    assert origin.startswith("shipped with the package") and len(bound) == 150


def test_the_parameter_studies_are_legible_at_report_width(monkeypatch, tmp_path):
    # Each parameter study's panels in rows of at most three (two for four panels), the figure at most 11.2 in
    # wide (about 1,100 px at the PNGs' 100 dpi, the report's width: shown near its own size, not shrunk), every
    # text at 7 pt or more, and the three curves' legend once (it was in every panel, over the peaks).
    import matplotlib.pyplot as plt
    import numpy as np

    import boomrisk.report.plots as plots
    from boomrisk.report import paper

    assert [paper.panel_grid(n) for n in (2, 3, 4, 5, 6, 7)] == [(1, 2), (2, 2), (2, 2), (2, 3), (2, 3), (3, 3)]
    drawn = []
    monkeypatch.setattr(plots, "save_figure", lambda fig, path, formats=(): drawn.append(fig))
    for key, (_, panels) in paper.FIGURES.items():
        plots.styled(paper._plot_study)(key, np.linspace(0.01, 2.5, 40), tmp_path)
        fig = drawn[-1]
        width, _ = fig.get_size_inches()
        assert width <= 11.2, key
        shown = [ax for ax in fig.axes if ax.axison]
        assert len(shown) == len(panels) + 1, key
        assert len({round(ax.get_position().x0, 3) for ax in shown}) <= 3, key
        texts = [t for t in fig.findobj(plt.Text) if t.get_text().strip() and t.get_visible()]
        assert min(t.get_fontsize() for t in texts) >= 7, key
        legends = [ax.get_legend() for ax in fig.axes if ax.get_legend()] + fig.legends
        curve_legends = [lg for lg in legends if "free motion" in [t.get_text() for t in lg.get_texts()]]
        assert len(curve_legends) == 1, key
        plt.close(fig)
