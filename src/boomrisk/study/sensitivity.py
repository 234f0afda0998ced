"""Variance-based (Sobol) sensitivity of DMF, DMF over the envelope and breakage to the scenario's inputs.

Design (Saltelli [1]): two independent n-point designs A and B over the d inputs (one
scrambled Sobol design of 2d dimensions, stream :data:`boomrisk.study.streams.SENSITIVITY`), and for each input i the
design AB_i, A with column i taken from B. Its n (d + 2) rows are, in order, A, B, AB_0, ...,
AB_{d-1}; they are solved by the same code as a study's shards (:func:`solve_rows`) and written in
shards of the same size cap. First-order and total indices come from
``scipy.stats.sobol_indices`` given f_A, f_B and f_AB (Saltelli 2010 estimators on outputs
centred by the mean over A and B [2]); their intervals from a percentile bootstrap over the n
rows, in batches (scipy's BCa bootstrap holds O(d n^2) values).

Inputs: each sampled parameter of the scenario, in design order. An optional effect with a
``probability`` q is one input: U < 1 - q means absent, otherwise the value is
F^-1((U - 1 + q) / q); its index therefore measures incidence and magnitude together. The pane
class is one input (inverse CDF over the shares). ``boom.amp`` acts only through a delayed
wave: most of its effect shows in its total index, not its first-order one.

Outputs: ``dmf``, ``dmf / envelope``, and with breakage ``log p_break`` (smooth, the one to read
for breakage) and ``p_break`` (flagged noisy when few samples carry its mean: a rare outcome's
variance is carried by a handful of rows). The exceedance indicator is reported only with at
least :data:`MIN_EVENTS` events in A and B. An output that is constant over the design (the DMF
when only breakage inputs are sampled) has no index and is left out with a note. With a single
sampled input the output is a function of that input alone: both its indices are 1 by definition,
reported as such (``scipy.stats.sobol_indices`` is not called: it fails for one input).

References
----------
.. [1] A. Saltelli et al., "Variance based sensitivity analysis of model output. Design and
   estimator for the total sensitivity index", Comput. Phys. Commun. 181, 259-270, 2010.
.. [2] scipy.stats.sobol_indices (SciPy 1.11 and later).
.. [3] T. Ishigami and T. Homma, "An importance quantification technique in uncertainty
   analysis for computer models", ISUMA 1990 (the test function with known indices).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from boomrisk.study.parameter import BREAKAGE_FIELDS, OPTIONAL_EFFECTS
from boomrisk.study.sampling import (
    COLUMNS,
    add_effect_flags,
    damped_frequency_hz,
    pane_classes,
    pane_frequency_hz,
    parameter_values,
    unit_design,
)
from boomrisk.study.scenario import Scenario
from boomrisk.study.streams import SENSITIVITY, SENSITIVITY_BOOTSTRAP_KEY

__all__ = ["MIN_EVENTS", "sensitivity_inputs", "saltelli_rows", "sample_rows", "inputs_from_uniforms",
           "sobol_table",
           "bootstrap_indices", "ishigami"]

#: Fewest events of an indicator output (exceedance) for its indices to be reported.
MIN_EVENTS = 500
#: p_break's indices are flagged noisy when its effective sample size in A and B is below this.
MIN_EFFECTIVE = 500.0


def sensitivity_inputs(scenario: Scenario) -> list[str]:
    """The inputs of the sensitivity design: sampled fields (an optional effect with its presence), the pane class."""
    inputs = [f for f, p in scenario.parameters.items()
              if (p.sampled or (f in OPTIONAL_EFFECTS and p.probability < 1))]
    if len(scenario.panes) > 1:
        inputs.append("pane_class")
    return inputs


def saltelli_rows(scenario: Scenario) -> int:
    """Rows of the Saltelli design: n (d + 2)."""
    return scenario.analysis["sensitivity"]["n"] * (len(sensitivity_inputs(scenario)) + 2)


def _unit_rows(scenario, lo, hi):
    """Rows [lo, hi) of the design's uniforms (A, B, AB_0, ... in order), d columns."""
    n = scenario.analysis["sensitivity"]["n"]
    d = len(sensitivity_inputs(scenario))
    base = unit_design("sobol", scenario.seed, n, 2 * d, 0, n, SENSITIVITY)
    a, b = base[:, :d], base[:, d:]
    out = np.empty((hi - lo, d))
    for block in range(lo // n, (hi - 1) // n + 1):
        if block == 0:
            values = a
        elif block == 1:
            values = b
        else:
            values = a.copy()
            values[:, block - 2] = b[:, block - 2]
        start, stop = max(lo, block * n), min(hi, (block + 1) * n)
        out[start - lo:stop - lo] = values[start - block * n:stop - block * n]
    return out


def sample_rows(scenario: Scenario, lo: int, hi: int) -> dict:
    """The inputs of rows [lo, hi) of the Saltelli design as the columns of a study's sample table."""
    return inputs_from_uniforms(scenario, _unit_rows(scenario, lo, hi), lo)


def inputs_from_uniforms(scenario: Scenario, u, first_row=0) -> dict:
    """A study's sample-table columns from uniforms, one column per :func:`sensitivity_inputs` entry.

    The encoding of every input as one uniform (module docstring); also what
    ``benchmarks/bench_rare.py`` hands to other libraries' samplers.
    """
    inputs = sensitivity_inputs(scenario)
    column = {name: u[:, k] for k, name in enumerate(inputs)}
    rows = u.shape[0]
    table = {"sample": np.arange(first_row, first_row + rows, dtype=np.int64)}
    for field, parameter in scenario.parameters.items():
        if field in BREAKAGE_FIELDS:
            continue
        table[COLUMNS[field]] = _value(field, parameter, column.get(field), rows)
    add_effect_flags(table)
    if scenario.flight:
        from boomrisk.study.sampling import apply_flight

        apply_flight(scenario, table)
    if scenario.breakage:
        pressure, to_pa = scenario.overpressure
        scale = table["overpressure_nominal_pa"] if scenario.flight else to_pa
        table["overpressure_pa"] = _value(pressure.field, pressure, column.get(pressure.field), rows) * scale
        index = pane_classes(scenario.panes, column.get("pane_class"), rows)
        table["pane_class"] = index.astype(np.int16)
        if scenario.frequency_from_pane:
            factor = scenario.parameters["window.frequency_factor"]
            table["frequency_factor"] = _value(factor.field, factor, column.get(factor.field), rows)
            table["frequency_hz"] = pane_frequency_hz(scenario.panes, index, table["frequency_factor"])
        table["broken_uniform"] = np.full(rows, np.nan)  # p_break is the output; nothing is drawn
    table["nu"] = damped_frequency_hz(table["frequency_hz"], table["damping"]) * table["positive_duration_s"]
    return table


def _value(field, parameter, uniform, rows):
    """An input's values: F^-1(U), or for an optional effect present with probability q, absent below 1 - q."""
    if uniform is None:
        return parameter_values(parameter, None, rows).astype(float)
    q = parameter.probability
    if field in OPTIONAL_EFFECTS and q < 1:
        present = uniform >= 1.0 - q
        inner = np.clip((uniform - 1.0 + q) / q, 2.0**-53, 1.0 - 2.0**-53)
        values = parameter_values(parameter, inner, rows)
        return np.where(present, values, OPTIONAL_EFFECTS[field]).astype(float)
    return parameter.ppf(uniform).astype(float)


def _saltelli(f_a, f_b, f_ab):
    """First-order and total indices, as scipy computes them (outputs centred by the mean over A and B).

    f_a, f_b: (..., n); f_ab: (d, ..., n). Returns (first, total), each (d, ...).
    """
    mean = 0.5 * (f_a.mean(axis=-1) + f_b.mean(axis=-1))
    f_a, f_b, f_ab = f_a - mean[..., None], f_b - mean[..., None], f_ab - mean[..., None]
    var = 0.5 * (np.mean(f_a**2, axis=-1) + np.mean(f_b**2, axis=-1))  # the variance over A and B (mean 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        first = np.mean(f_b * (f_ab - f_a), axis=-1) / var
        total = 0.5 * np.mean((f_a - f_ab) ** 2, axis=-1) / var
    return np.nan_to_num(first), np.nan_to_num(total)


def bootstrap_indices(f_a, f_b, f_ab, resamples, confidence, seed, batch=25):
    """Percentile-bootstrap intervals of the indices: rows resampled with replacement, in batches.

    Returns (first_low, first_high, total_low, total_high), each (d,), and the bootstrap
    standard errors (first_se, total_se). Memory: d x batch x n values at a time.
    """
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=SENSITIVITY_BOOTSTRAP_KEY))
    n = f_a.size
    first, total = [], []
    for start in range(0, resamples, batch):
        idx = rng.integers(0, n, size=(min(batch, resamples - start), n))
        s, t = _saltelli(f_a[idx], f_b[idx], f_ab[:, idx])
        first.append(s.T)
        total.append(t.T)
    first, total = np.concatenate(first), np.concatenate(total)
    alpha = (1.0 - confidence) / 2.0
    q = [alpha, 1.0 - alpha]
    f_low, f_high = np.quantile(first, q, axis=0)
    t_low, t_high = np.quantile(total, q, axis=0)
    return (f_low, f_high, t_low, t_high), (first.std(axis=0, ddof=1), total.std(axis=0, ddof=1))


#: Columns of the index table (also when every output is left out and it has no rows).
TABLE_COLUMNS = {"output": str, "input": str, "first_order": float, "first_low": float, "first_high": float,
                 "total_order": float, "total_low": float, "total_high": float, "variance": float, "flag": str,
                 "method": str}

#: The method of the indices of a study with one sampled input: no estimate is needed.
SINGLE_INPUT_METHOD = ("exact: one sampled input, so the output is a function of it alone and carries all of its "
                       "variance, S_1 = S_T = Var(E[Y | X]) / Var(Y) = 1 by definition (no estimate, no bootstrap)")


def sobol_table(outputs: dict, inputs, n, analysis, seed) -> tuple[pd.DataFrame, dict]:
    """Indices with intervals per output, and the notes (flags, outputs left out).

    ``outputs``: {name: values over the n (d + 2) rows in design order}. Columns
    :data:`TABLE_COLUMNS`: output, input, first_order, first_low, first_high, total_order,
    total_low, total_high, variance, flag, method. An output that takes one value only has no
    index (its variance is 0) and is left out with a note. With a single input (d = 1) both
    indices of a varying output are 1 by definition (:data:`SINGLE_INPUT_METHOD`); scipy's
    ``sobol_indices`` is called for d >= 2 only (it fails for d = 1).
    """
    from scipy.stats import sobol_indices

    d = len(inputs)
    confidence = analysis["confidence"]
    resamples = analysis["sensitivity"]["bootstrap"]
    rows, notes = [], {}
    for name, values in outputs.items():
        values = np.asarray(values, dtype=float)
        f_a, f_b = values[:n], values[n:2 * n]
        f_ab = values[2 * n:].reshape(d, n)
        flag = ""
        if name == "exceeds":
            events = int(np.count_nonzero(f_a) + np.count_nonzero(f_b))
            if events < MIN_EVENTS:
                notes[name] = (f"left out: {events} exceedances in A and B (fewer than {MIN_EVENTS}); the indices "
                               f"of a rare indicator are noise")
                continue
        if name == "p_break":
            both = np.concatenate([f_a, f_b])
            effective = float(both.sum() ** 2 / np.sum(both**2)) if np.any(both > 0) else 0.0
            if effective < MIN_EFFECTIVE:
                flag = f"noisy: effective sample size {effective:.0f} in A and B; read log p_break"
                notes[name] = flag
        if not np.all(np.isfinite(values)):
            notes[name] = "left out: non-finite values"
            continue
        if values.min() == values.max():
            notes[name] = (f"left out: the output is constant ({values[0]:.6g} in every row): its variance is 0, "
                           f"so no index is defined")
            continue
        if d == 1:  # the definition, not an estimate (module docstring; scipy fails here): never noisy
            first = total = f_low = f_high = t_low = t_high = np.ones(1)
            method, flag = SINGLE_INPUT_METHOD, ""
            notes.pop(name, None)
        else:
            result = sobol_indices(func={"f_A": f_a[None, :], "f_B": f_b[None, :], "f_AB": f_ab[:, None, :]}, n=n)
            (f_low, f_high, t_low, t_high), _ = bootstrap_indices(f_a, f_b, f_ab, resamples, confidence, seed)
            first, total = np.atleast_1d(result.first_order), np.atleast_1d(result.total_order)
            method = (f"scipy.stats.sobol_indices (Saltelli 2010), n = {n}; {confidence:.0%} percentile "
                      f"bootstrap over rows, {resamples} resamples")
        variance = float(np.var(np.concatenate([f_a, f_b])))
        for k, input_name in enumerate(inputs):
            rows.append({"output": name, "input": input_name, "first_order": float(first[k]),
                         "first_low": float(f_low[k]), "first_high": float(f_high[k]),
                         "total_order": float(total[k]), "total_low": float(t_low[k]),
                         "total_high": float(t_high[k]), "variance": variance, "flag": flag, "method": method})
    if not rows:  # every output left out: the same columns, no rows (the notes say why)
        return pd.DataFrame({column: pd.Series(dtype=dtype) for column, dtype in TABLE_COLUMNS.items()}), notes
    return pd.DataFrame(rows), notes


def top_total(table: pd.DataFrame, k=3) -> dict:
    """The k largest total indices per output, with their intervals."""
    out = {}
    for name, rows in table.groupby("output", sort=False):
        best = rows.sort_values("total_order", ascending=False).head(k)
        out[name] = [{"input": r.input, "total_order": r.total_order, "ci_low": r.total_low, "ci_high": r.total_high,
                      "first_order": r.first_order} for r in best.itertuples()]
    return out


def ishigami(x, a=7.0, b=0.1):
    """The Ishigami function on [-pi, pi]^3 (test of the index code; its indices are known in closed form)."""
    x = np.asarray(x)
    return np.sin(x[..., 0]) + a * np.sin(x[..., 1]) ** 2 + b * x[..., 2] ** 4 * np.sin(x[..., 0])


def ishigami_indices(a=7.0, b=0.1):
    """Analytic first-order and total indices of :func:`ishigami` (Ishigami and Homma [3])."""
    v1 = 0.5 * (1 + b * math.pi**4 / 5) ** 2
    v2 = a**2 / 8
    v13 = b**2 * math.pi**8 * (1 / 18 - 1 / 50)
    v = v1 + v2 + v13
    return np.array([v1, v2, 0.0]) / v, np.array([v1 + v13, v2, v13]) / v


# ----------------------------------------------------------------------------- shards of the design

#: The entries of the sensitivity step's JSON that go into the study's summary.json.
SUMMARY_KEYS = ("sensitivity_top", "sensitivity")


def sensitivity_shards(scenario: Scenario) -> int:
    """Shards of the Saltelli design, at most the study's row cap each."""
    from boomrisk.study.scenario import ROWS_PER_SHARD_BREAKAGE

    return max(1, -(-saltelli_rows(scenario) // ROWS_PER_SHARD_BREAKAGE))


def shard_rows(scenario: Scenario, shard: int) -> tuple[int, int]:
    """Rows [lo, hi) of a shard of the Saltelli design (contiguous, sizes differing by at most one)."""
    from boomrisk.study.scenario import split_range

    return split_range(saltelli_rows(scenario), sensitivity_shards(scenario), shard)


def solve_rows(scenario: Scenario, lo: int, hi: int) -> dict:
    """The outputs of rows [lo, hi): solved by the study's own code (:func:`boomrisk.study.model.solve_samples`)."""
    from boomrisk.study.model import solve_samples

    columns = solve_samples(scenario, sample_rows(scenario, lo, hi))
    out = {"row": columns["sample"], "dmf": columns["dmf"], "dmf / envelope": columns["dmf"] / columns["envelope"],
           "exceeds": columns["exceeds"].astype(float)}
    if scenario.breakage:
        out["log p_break"] = columns["log_p_break"]
        out["p_break"] = columns["p_break"]
    return out


def write_shard(scenario: Scenario, shard: int, path) -> int:
    """Solve one shard of the Saltelli design and write its outputs (Parquet, with provenance)."""
    import pyarrow as pa

    from boomrisk.io import write_parquet
    from boomrisk.study.shards import provenance

    if "sensitivity" not in scenario.analysis:
        raise ValueError(f"{scenario.source}: the scenario has no analysis.sensitivity")
    lo, hi = shard_rows(scenario, shard)
    columns = solve_rows(scenario, lo, hi)
    table = pa.table({k: pa.array(v) for k, v in columns.items()})
    write_parquet(table, path, {**provenance(scenario), "table": "sensitivity", "shard": shard,
                                "shards": sensitivity_shards(scenario), "row_range": [lo, hi]})
    return table.num_rows


def read_shards(scenario: Scenario, paths) -> dict:
    """The outputs of every row in design order, after checking the shards are exactly this design's."""
    import pyarrow.parquet as pq

    from boomrisk.io import read_parquet_metadata
    from boomrisk.study.shards import ShardError

    parts = []
    for path in paths:
        meta = read_parquet_metadata(path, "sensitivity shard")
        if meta.get("table") != "sensitivity" or meta.get("scenario_sha256") != scenario.sha256():
            raise ShardError(f"{path}: not a sensitivity shard of scenario {scenario.name!r}")
        parts.append((tuple(meta["row_range"]), path))
    parts.sort()
    expected = 0
    for (lo, hi), path in parts:
        if lo != expected:
            raise ShardError(f"{path}: rows [{lo}, {hi}) do not follow row {expected} (a missing or repeated shard)")
        expected = hi
    if expected != saltelli_rows(scenario):
        raise ShardError(f"rows [{expected}, {saltelli_rows(scenario)}) of the sensitivity design are in no shard")
    tables = [pq.read_table(path) for _, path in parts]
    return {name: np.concatenate([t.column(name).to_numpy() for t in tables]) for name in tables[0].column_names}


def write_sensitivity(scenario: Scenario, paths, table_path, summary_path) -> tuple[dict, pd.DataFrame]:
    """Write the index table (Parquet) and the summary entries (JSON: the top inputs per output, notes); return both."""
    import pyarrow as pa

    from boomrisk.io import write_json, write_parquet
    from boomrisk.study.shards import provenance

    outputs = read_shards(scenario, paths)
    outputs.pop("row")
    inputs = sensitivity_inputs(scenario)
    n = scenario.analysis["sensitivity"]["n"]
    table, notes = sobol_table(outputs, inputs, n, scenario.analysis, scenario.seed)
    meta = provenance(scenario)
    write_parquet(pa.Table.from_pandas(table, preserve_index=False).replace_schema_metadata({}), table_path, meta)
    entries = {"sensitivity_top": top_total(table), "sensitivity": {
        "n": n, "inputs": inputs, "solver_runs": saltelli_rows(scenario), "notes": notes,
        "method": table["method"].iloc[0] if len(table) else "",
        "reading": ("an optional effect's index measures its incidence and magnitude together; boom.amp acts "
                    "only through the delayed wave (total, not first-order, index)")},
        "provenance": meta}
    write_json(entries, summary_path)
    return entries, table
