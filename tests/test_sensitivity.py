"""Sobol indices: the index code on the Ishigami function, SALib's estimators, the study's Saltelli design."""

import copy
import math

import numpy as np
import pytest
from conftest import DRAWN_PNG_BYTES

from boomrisk.study.designs import unit_design
from boomrisk.study.scenario import validate_config
from boomrisk.study.sections import Analysis, Sensitivity
from boomrisk.study.sensitivity import (
    saltelli_rows,
    sample_rows,
    sensitivity_inputs,
    solve_rows,
)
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


def _breakage_config(example_config, n=256):
    from test_breakage import PANE

    config = copy.deepcopy(example_config)
    config.update(name="sens", samples=1024)
    config["boom"]["overpressure_psf"] = {"dist": "lognorm", "s": 0.3, "scale": 1.5}
    del config["window"]["frequency_hz"]
    config["glass"] = {"panes": [dict(PANE), {**PANE, "name": "q", "thickness_mm": 6, "width_m": 2.4, "height_m": 1.5}]}
    config["glass"]["panes"][0]["share"] = 0.6
    config["glass"]["panes"][1]["share"] = 0.4
    config["analysis"] = {"sensitivity": {"n": n, "bootstrap": 30}}
    return config


def test_saltelli_rows_mix_a_and_b_column_by_column(example_config):
    scenario = validate_config(_breakage_config(example_config))
    inputs = sensitivity_inputs(scenario)
    assert inputs == ["boom.s", "boom.r", "boom.u", "boom.delay", "boom.amp", "boom.positive_duration_s",
                      "window.damping", "boom.overpressure_psf", "pane_class"]
    n, d = 256, len(inputs)
    assert saltelli_rows(scenario) == n * (d + 2)
    rows = sample_rows(scenario, 0, n * (d + 2))
    s = rows["s"].reshape(d + 2, n)
    assert np.array_equal(s[2], s[1]) and all(np.array_equal(s[2 + i], s[0]) for i in range(1, d))  # AB_0 takes s from B
    # the optional spike: present in about 30% of rows, its value drawn from the rest of the uniform
    assert 0.2 < np.mean(rows["u"][:n] > 0) < 0.4 and np.all((rows["u"] == 0) | (rows["u"] >= 0.05))
    # pane class by its shares, and the frequency from the class's plate
    assert 0.5 < np.mean(rows["pane_class"][:n] == 0) < 0.7
    # rows of a shard are the same rows of the whole design
    part = sample_rows(scenario, 300, 700)
    assert np.array_equal(part["s"], rows["s"][300:700]) and np.array_equal(part["nu"], rows["nu"][300:700])


def test_study_indices_have_sense(example_config):
    # The overpressure drives log p_break, not the DMF: its DMF indices are 0 (within bootstrap noise)
    scenario = validate_config(_breakage_config(example_config, n=512))
    out = solve_rows(scenario, 0, saltelli_rows(scenario))
    out.pop("row")
    inputs = sensitivity_inputs(scenario)
    table, notes = sobol_table(out, inputs, 512, scenario.analysis, scenario.seed)
    row = lambda o, i: table[(table["output"] == o) & (table["input"] == i)].iloc[0]  # noqa: E731
    assert abs(row("dmf", "boom.overpressure_psf")["total_order"]) < 1e-12
    assert "exceeds" in notes and "fewer than 500" in notes["exceeds"]


def test_study_indices_of_log_p_break_equal_their_closed_form(example_config):
    # Every DMF input constant, two Weibull classes of one shape beta and load resistances L_1, L_2 (equal
    # shares), a constant load duration, a log-normal overpressure of log-sd sigma far below the panes'
    # strength: P(break) = 1 - exp(-(p DMF / x_k)^beta) ~ (p DMF / x_k)^beta, with x_k proportional to L_k, so
    # log p_break = beta ln p - beta ln x_K + const is additive in the two inputs, and
    #   S_T(p) = S_1(p) = sigma^2 / (sigma^2 + Var(ln L_K)),  Var(ln L_K) = (ln(L_2 / L_1) / 2)^2,
    # the pane class's the rest (written out here, not read from the package). Measured: 0.686 and 0.314 within 1e-3.
    config = copy.deepcopy(example_config)
    config.update(name="closed-form", samples=1024)
    config["boom"] = {"s": 2.0, "r": 0.0, "positive_duration_s": 0.15,
                      "overpressure_psf": {"dist": "lognorm", "s": 0.3, "scale": 0.5}}
    config["window"] = {"damping": 0.02, "frequency_hz": 15.0}
    pane = {"width_m": 1.2, "height_m": 0.9, "thickness_mm": 4, "type": "annealed", "share": 0.5}
    config["glass"] = {"panes": [{**pane, "name": "a", "strength": {"model": "weibull", "load_resistance_pa": 2000}},
                                 {**pane, "name": "b", "strength": {"model": "weibull", "load_resistance_pa": 3000}}],
                       "load_duration": 60}
    config["analysis"] = {"sensitivity": {"n": 4096, "bootstrap": 100}}
    scenario = validate_config(config)
    inputs = sensitivity_inputs(scenario)
    assert inputs == ["boom.overpressure_psf", "pane_class"]
    out = solve_rows(scenario, 0, saltelli_rows(scenario))
    assert out["p_break"].max() < 1e-6  # far below the strength: the log of P is linear in ln p
    table, _ = sobol_table({"log p_break": out["log p_break"]}, inputs, 4096, scenario.analysis, scenario.seed)
    sigma2, var_class = 0.3**2, (math.log(3000 / 2000) / 2) ** 2
    exact = {"boom.overpressure_psf": sigma2 / (sigma2 + var_class), "pane_class": var_class / (sigma2 + var_class)}
    for name, value in exact.items():
        r = table[table["input"] == name].iloc[0]
        assert abs(r["total_order"] - value) < 0.01 and abs(r["first_order"] - value) < 0.01, (name, r, value)
        assert r["total_low"] <= value <= r["total_high"], (name, r, value)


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


def test_study_with_one_sampled_input(example_config, tmp_path):
    from boomrisk.report.plots import plot_sensitivity
    from boomrisk.study.sensitivity import write_sensitivity, write_shard

    config = copy.deepcopy(example_config)
    config.update(name="one", samples=256)
    config["boom"] = {"s": 2.0, "positive_duration_s": 0.15}
    config["window"]["frequency_hz"] = 15.0
    config["analysis"] = {"sensitivity": {"n": 64, "bootstrap": 20}}
    scenario = validate_config(config)
    assert sensitivity_inputs(scenario) == ["window.damping"]
    write_shard(scenario, 0, tmp_path / "s.parquet")
    entries, table = write_sensitivity(scenario, [tmp_path / "s.parquet"], tmp_path / "t.parquet", tmp_path / "s.json")
    assert set(table["output"]) == {"dmf", "dmf / envelope"} and np.all(table["total_order"] == 1.0)
    plot_sensitivity(table, entries["sensitivity"]["notes"], "one input", tmp_path / "s.png")
    assert (tmp_path / "s.png").stat().st_size > DRAWN_PNG_BYTES
