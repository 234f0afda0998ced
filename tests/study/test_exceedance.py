"""The exceedance tables (boomrisk.study.exceedance): the exceedance curve, convergence, quantiles, drivers."""

import numpy as np
import pytest
from scipy import stats

from boomrisk.study.exceedance import convergence, exceedance_curve, quantile_curves
from boomrisk.study.sections import Analysis

ANALYSIS = Analysis(confidence=0.95, interval="wilson")


def test_exceedance_curve_counts_strictly_greater():
    values = np.array([1.0, 2.0, 2.0, 3.0])
    table = exceedance_curve(values, np.array([0.5, 2.0, 2.5, 3.0]), ANALYSIS, "dmf")
    assert table["k"].tolist() == [4, 1, 1, 0]
    assert table["p"].tolist() == [1.0, 0.25, 0.25, 0.0]


def test_convergence_is_cumulative_in_sample_order():
    indicator = np.zeros(1000, dtype=bool)
    indicator[[10, 100, 500]] = True
    table = convergence(indicator, ANALYSIS)
    assert table["samples"].tolist() == [64, 128, 256, 512, 1000]
    assert table["k"].tolist() == [1, 2, 2, 3, 3]


def test_quantiles_per_grid_point():
    nu = np.tile([0.5, 1.0], 1000)
    values = np.concatenate([np.arange(1000.0), np.arange(1000.0) + 5000])[np.argsort(np.tile([0, 1], 1000), kind="stable").argsort()]
    table = quantile_curves(nu, values, grid=np.array([0.5, 1.0]))
    assert table["n"].tolist() == [1000, 1000]
    assert table["q50"].iloc[0] == pytest.approx(np.quantile(values[nu == 0.5], 0.5))


def test_drivers_without_a_varying_input_are_empty_with_their_columns():
    # Every input constant (only the overpressure random, or nothing at all): nothing to bin by. The tables keep
    # the columns of their non-empty version (Parquet readers and the figure rely on them).
    from boomrisk.study.exceedance import DRIVERS_COLUMNS, RANK_COLUMNS, drivers, no_varying_input

    n = 500
    columns = {"s": np.full(n, 2.0), "nu": np.full(n, 2.25), "delay": np.full(n, np.nan)}
    exceeds = np.zeros(n, dtype=bool)
    ranks = stats.rankdata(np.full(n, 1.73))
    conditional, rank_table = drivers(columns.__getitem__, list(columns), exceeds, ranks, ranks, ANALYSIS)
    assert conditional.empty and rank_table.empty
    assert list(conditional.columns) == list(DRIVERS_COLUMNS) and list(rank_table.columns) == list(RANK_COLUMNS)
    # the same columns as a table with a varying input
    columns["s"] = np.linspace(1.6, 2.2, n)
    varying, _ = drivers(columns.__getitem__, list(columns), exceeds, stats.rankdata(columns["s"]),
                         stats.rankdata(columns["s"]), ANALYSIS)
    assert list(varying.columns) == list(conditional.columns)
    assert dict(varying.dtypes) == dict(conditional.dtypes)
    import pyarrow as pa

    schema = lambda t: pa.Table.from_pandas(t, preserve_index=False).schema.remove_metadata()  # noqa: E731
    assert schema(conditional) == schema(varying)
    assert "no varying input" in no_varying_input(["s", "nu"]) and "s, nu" in no_varying_input(["s", "nu"])


def test_rank_correlation_with_a_constant_dmf_is_not_defined():
    from boomrisk.study.exceedance import _rank_correlation

    assert np.isnan(_rank_correlation(stats.rankdata(np.arange(10.0)), stats.rankdata(np.ones(10))))
    assert _rank_correlation(stats.rankdata(np.arange(10.0)), stats.rankdata(np.arange(10.0))) == pytest.approx(1.0)
