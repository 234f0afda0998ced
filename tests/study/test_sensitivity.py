"""The study's Saltelli design and its Sobol indices (boomrisk.study.sensitivity), a flight study's among them."""

import copy
import math

import numpy as np
from conftest import DRAWN_PNG_BYTES
from helpers import _flight_config

from boomrisk.study.scenario import validate_config
from boomrisk.study.sensitivity import (
    saltelli_rows,
    sample_rows,
    sensitivity_inputs,
    solve_rows,
)
from boomrisk.study.sobol import sobol_table


def _breakage_config(example_config, n=256):
    from helpers import PANE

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


def test_sensitivity_of_a_flight_study(example_config, tmp_path):
    # The Saltelli design applies the flight to every row: the carpet position and the overpressure
    # scatter are inputs, and the scatter drives log p_break (it does not touch the DMF).
    from boomrisk import Study

    config = _flight_config(example_config)
    config.update(samples=256)
    config["analysis"] = {"sensitivity": {"n": 128, "bootstrap": 30}}
    result = Study.from_dict(config).run(folder=tmp_path, progress=False, figures=False)
    table = result.tables["sensitivity"]
    assert {"flight.carpet_position", "flight.overpressure_scatter"} <= set(table["input"])
    row = lambda o, i: table[(table["output"] == o) & (table["input"] == i)].iloc[0]  # noqa: E731
    assert row("dmf", "flight.overpressure_scatter")["total_order"] == 0.0
    assert row("log p_break", "flight.overpressure_scatter")["total_order"] > 0.2
