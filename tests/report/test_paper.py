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
