"""Sobol indices (boomrisk.study.sobol): the index code on the Ishigami function, SALib's and scipy's estimators,
one input, a constant output."""

import math

import numpy as np
import pytest

from boomrisk.study.designs import unit_design
from boomrisk.study.sections import Analysis, Sensitivity
from boomrisk.study.sobol import bootstrap_indices, ishigami, ishigami_indices, sobol_table
from boomrisk.study.streams import SENSITIVITY

ANALYSIS = Analysis(confidence=0.95, sensitivity=Sensitivity(n=2**14, bootstrap=100))


def _ishigami_sample(n=2**14, seed=1):
    base = unit_design("sobol", seed, n, 6, 0, n, SENSITIVITY)
    a, b = (base[:, :3] * 2 - 1) * math.pi, (base[:, 3:] * 2 - 1) * math.pi
    ab = np.stack([np.where(np.arange(3) == i, b, a) for i in range(3)])
    return ishigami(a), ishigami(b), ishigami(ab)


def test_ishigami_indices_are_reproduced():
    # Fixed seed, n = 2^14: the analytic indices (S1 = 0.314, 0.442, 0; ST = 0.558, 0.442, 0.244) to an
    # absolute 0.02 (the bootstrap standard errors are about 0.007), each inside its 95% interval or
    # within 0.02 of it.
    f_a, f_b, f_ab = _ishigami_sample()
    values = np.concatenate([f_a, f_b, f_ab.ravel()])
    table, notes = sobol_table({"ishigami": values}, ["x1", "x2", "x3"], 2**14, ANALYSIS, seed=1)
    first, total = ishigami_indices()
    np.testing.assert_allclose(table["first_order"], first, atol=0.02)
    np.testing.assert_allclose(table["total_order"], total, atol=0.02)
    assert np.all(table["first_low"] - 0.02 <= first) and np.all(first <= table["first_high"] + 0.02)
    assert np.all(table["total_low"] <= table["total_order"]) and np.all(table["total_order"] <= table["total_high"])
    assert not notes


def test_salib_estimators_agree_on_the_same_sample():
    # SALib (a test dependency only) on the same A, B, AB_i: its Saltelli 2010 first-order and Jansen total
    # estimators standardise Y over every row, scipy centres by the mean over A and B. They agree to well
    # within Monte Carlo error (measured: below 1e-9 absolute here; bootstrap standard errors about 7e-3).
    from SALib.analyze import sobol
    from scipy.stats import sobol_indices

    f_a, f_b, f_ab = _ishigami_sample()
    n, d = f_a.size, 3
    ours = sobol_indices(func={"f_A": f_a[None], "f_B": f_b[None], "f_AB": f_ab[:, None, :]}, n=n)
    y = np.empty((n, d + 2))
    y[:, 0], y[:, 1:d + 1], y[:, d + 1] = f_a, f_ab.T, f_b
    problem = {"num_vars": d, "names": ["x1", "x2", "x3"], "bounds": [[-math.pi, math.pi]] * d}
    theirs = sobol.analyze(problem, y.ravel(), calc_second_order=False, print_to_console=False, seed=1)
    _, (first_se, total_se) = bootstrap_indices(f_a, f_b, f_ab, 100, 0.95, seed=1)
    assert np.all(np.abs(theirs["S1"] - ours.first_order) < first_se)
    assert np.all(np.abs(theirs["ST"] - ours.total_order) < total_se)


def test_our_point_estimates_are_scipys():
    from scipy.stats import sobol_indices

    from boomrisk.study.sobol import _saltelli

    f_a, f_b, f_ab = _ishigami_sample(n=2**10, seed=4)
    ours = _saltelli(f_a, f_b, f_ab)
    theirs = sobol_indices(func={"f_A": f_a[None], "f_B": f_b[None], "f_AB": f_ab[:, None, :]}, n=2**10)
    np.testing.assert_allclose(ours[0], theirs.first_order, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(ours[1], theirs.total_order, rtol=1e-12, atol=1e-15)


def test_one_input_indices_are_one_by_definition():
    # One input: the output is a function of it alone, so S_1 = S_T = Var(E[Y | X]) / Var(Y) = 1 by definition.
    # scipy's sobol_indices raises a TypeError for d = 1; the table reports the definition, and Saltelli's
    # estimators on the same design (AB_0 = B) agree with it within their bootstrap error.
    from boomrisk.study.sobol import SINGLE_INPUT_METHOD, _saltelli

    n = 2**10
    base = unit_design("sobol", 2, n, 2, 0, n, SENSITIVITY)
    f_a, f_b = np.exp(3.0 * base[:, 0]), np.exp(3.0 * base[:, 1])
    f_ab = f_b[None, :]
    table, notes = sobol_table({"y": np.concatenate([f_a, f_b, f_ab.ravel()])}, ["x"], n, ANALYSIS, seed=1)
    assert len(table) == 1 and not notes
    row = table.iloc[0]
    for key in ("first_order", "first_low", "first_high", "total_order", "total_low", "total_high"):
        assert row[key] == 1.0, key
    assert row["method"] == SINGLE_INPUT_METHOD and row["variance"] == pytest.approx(np.var(np.r_[f_a, f_b]))
    first, total = _saltelli(f_a, f_b, f_ab)
    _, (first_se, total_se) = bootstrap_indices(f_a, f_b, f_ab, 100, 0.95, seed=1)
    assert abs(first[0] - 1.0) < 4 * first_se[0] and abs(total[0] - 1.0) < 4 * total_se[0]


def test_a_constant_output_has_no_index():
    # Var(Y) = 0: no index is defined (scipy reports 0, which reads as "no influence"); the output is left out
    # with a note, and with every output left out the table keeps its columns.
    from boomrisk.study.sobol import TABLE_COLUMNS

    n = 64
    table, notes = sobol_table({"dmf": np.full(n * 4, 1.7)}, ["x1", "x2"], n, ANALYSIS, seed=1)
    assert table.empty and list(table.columns) == list(TABLE_COLUMNS)
    assert "constant" in notes["dmf"]
