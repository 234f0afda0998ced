"""Variance-based (Sobol) sensitivity of DMF, DMF over the envelope and breakage to the scenario's inputs.

Design (Saltelli [1]): two independent n-point designs A and B over the d inputs (one
scrambled Sobol design of 2d dimensions, stream :data:`boomrisk.study.streams.SENSITIVITY`), and for each input i the
design AB_i, A with column i taken from B. Its n (d + 2) rows are, in order, A, B, AB_0, ...,
AB_{d-1}; they are solved by the same code as a study's shards (:func:`solve_rows`) and written in
shards of the same size cap. First-order and total indices and their bootstrap intervals come from
:mod:`boomrisk.study.sobol` given f_A, f_B and f_AB (Saltelli 2010 estimators [1]).

Inputs: each sampled parameter of the scenario, in design order. An optional effect with a
``probability`` q is one input: U < 1 - q means absent, otherwise the value is
F^-1((U - 1 + q) / q); its index therefore measures incidence and magnitude together. The pane
class is one input (inverse CDF over the shares). ``boom.amp`` acts only through a delayed
wave: most of its effect shows in its total index, not its first-order one.

Outputs: ``dmf``, ``dmf / envelope``, and with breakage ``log p_break`` (smooth, the one to read
for breakage) and ``p_break`` (flagged noisy when few samples carry its mean: a rare outcome's
variance is carried by a handful of rows). The exceedance indicator is reported only with at
least :data:`boomrisk.study.sobol.MIN_EVENTS` events in A and B. An output that is constant over the design (the DMF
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

import numpy as np
import pandas as pd

from boomrisk.study.designs import unit_design
from boomrisk.study.parameter import BREAKAGE_FIELDS, OPTIONAL_EFFECTS
from boomrisk.study.sampling import (
    COLUMNS,
    add_effect_flags,
    damped_frequency_hz,
    pane_classes,
    pane_frequency_hz,
    parameter_values,
)
from boomrisk.study.scenario import Scenario
from boomrisk.study.sobol import sobol_table, top_total
from boomrisk.study.streams import SENSITIVITY

__all__ = ["sensitivity_inputs", "saltelli_rows", "sample_rows", "inputs_from_uniforms", "sensitivity_shards",
           "shard_rows", "solve_rows", "write_shard", "read_shards", "write_sensitivity", "SUMMARY_KEYS"]


def sensitivity_inputs(scenario: Scenario) -> list[str]:
    """The inputs of the sensitivity design: sampled fields (an optional effect with its presence), the pane class.

    Parameters
    ----------
    scenario : Scenario
        The study.

    Returns
    -------
    list of str
        In sampling order, every field that is sampled or is an optional effect with ``probability``
        below 1 (breakage fields included), then ``pane_class`` when there is more than one pane class:
        d names, one per column of the design.
    """
    inputs = [f for f, p in scenario.parameters.items()
              if (p.sampled or (f in OPTIONAL_EFFECTS and p.probability < 1))]
    if len(scenario.panes) > 1:
        inputs.append("pane_class")
    return inputs


def saltelli_rows(scenario: Scenario) -> int:
    """Rows of the Saltelli design: n (d + 2).

    A, B and the d designs AB_i of n rows each (Saltelli et al. 2010 [1]_).

    Parameters
    ----------
    scenario : Scenario
        The study, with ``analysis.sensitivity`` (its ``n``); d is the count of :func:`sensitivity_inputs`.

    Returns
    -------
    int
        n (d + 2).

    References
    ----------
    .. [1] A. Saltelli et al., "Variance based sensitivity analysis of model output. Design and
       estimator for the total sensitivity index", Comput. Phys. Commun. 181, 259-270, 2010.
    """
    return scenario.analysis.sensitivity.n * (len(sensitivity_inputs(scenario)) + 2)


def _unit_rows(scenario, lo, hi):
    """Rows [lo, hi) of the design's uniforms (A, B, AB_0, ... in order), d columns."""
    n = scenario.analysis.sensitivity.n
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
    """The inputs of rows [lo, hi) of the Saltelli design as the columns of a study's sample table.

    Rows in the order A, B, AB_0, ..., AB_{d-1} (n each), from one scrambled Sobol design of 2d
    dimensions (stream :data:`boomrisk.study.streams.SENSITIVITY`): A its first d columns, B the
    others, AB_i A with column i from B.

    Parameters
    ----------
    scenario : Scenario
        The study, with ``analysis.sensitivity``.
    lo, hi : int
        The rows wanted, in [0, :func:`saltelli_rows`).

    Returns
    -------
    dict of ndarray, shape (hi - lo,) each
        The columns of :func:`inputs_from_uniforms`, ``sample`` numbering the design's rows from ``lo``.
    """
    return inputs_from_uniforms(scenario, _unit_rows(scenario, lo, hi), lo)


def inputs_from_uniforms(scenario: Scenario, u, first_row=0) -> dict:
    """A study's sample-table columns from uniforms, one column per :func:`sensitivity_inputs` entry.

    The encoding of every input as one uniform (module docstring); also what
    ``benchmarks/bench_rare.py`` hands to other libraries' samplers.

    Parameters
    ----------
    scenario : Scenario
        The study (population mode).
    u : ndarray, shape (rows, d)
        Uniforms in (0, 1), column k for ``sensitivity_inputs(scenario)[k]``.
    first_row : int, default 0
        The ``sample`` id of the first row.

    Returns
    -------
    dict of ndarray, shape (rows,) each
        ``sample`` (int64, from ``first_row``), the signature and window columns (``s``, ``r``, ``u``,
        ``h``, ``delay`` (NaN: no second wave), ``amp``, ``positive_duration_s`` [s], ``damping``, and
        ``frequency_hz`` [Hz] when the scenario gives it), ``peaked`` and ``repeated``, with a flight its inputs and
        :data:`boomrisk.study.sampling.FLIGHT_COLUMNS`, with breakage ``overpressure_pa`` [Pa],
        ``pane_class`` (int16), ``frequency_factor`` and ``frequency_hz`` when the frequency comes from
        the pane, and ``broken_uniform`` (NaN: nothing is drawn), and ``nu`` [-].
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
        pressure, to_pa = scenario.overpressure.parameter, scenario.overpressure.to_pa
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


# ----------------------------------------------------------------------------- shards of the design

#: The entries of the sensitivity step's JSON that go into the study's summary.json.
SUMMARY_KEYS = ("sensitivity_top", "sensitivity")


def sensitivity_shards(scenario: Scenario) -> int:
    """Shards of the Saltelli design, at most the study's row cap each.

    Parameters
    ----------
    scenario : Scenario
        The study (with ``analysis.sensitivity``).

    Returns
    -------
    int
        ceil(n (d + 2) / :data:`boomrisk.study.scenario.ROWS_PER_SHARD_BREAKAGE`), at least 1.
    """
    from boomrisk.study.scenario import ROWS_PER_SHARD_BREAKAGE

    return max(1, -(-saltelli_rows(scenario) // ROWS_PER_SHARD_BREAKAGE))


def shard_rows(scenario: Scenario, shard: int) -> tuple[int, int]:
    """Rows [lo, hi) of a shard of the Saltelli design (contiguous, sizes differing by at most one).

    Parameters
    ----------
    scenario : Scenario
        The study (with ``analysis.sensitivity``).
    shard : int
        The shard, in [0, :func:`sensitivity_shards`).

    Returns
    -------
    lo, hi : int
        Its first row and one past its last (:func:`boomrisk.study.designs.split_range`).
    """
    from boomrisk.study.designs import split_range

    return split_range(saltelli_rows(scenario), sensitivity_shards(scenario), shard)


def solve_rows(scenario: Scenario, lo: int, hi: int) -> dict:
    """The outputs of rows [lo, hi): solved by the study's own code (:func:`boomrisk.study.model.solve_samples`).

    Parameters
    ----------
    scenario : Scenario
        The study (with ``analysis.sensitivity``).
    lo, hi : int
        The rows of the Saltelli design (A, B, AB_0, ... in order).

    Returns
    -------
    dict of ndarray
        ``row``, ``dmf`` [-], ``dmf / envelope`` [-], ``exceeds`` (0/1), and with breakage
        ``log p_break`` and ``p_break``.
    """
    from boomrisk.study.model import solve_samples

    columns = solve_samples(scenario, sample_rows(scenario, lo, hi))
    out = {"row": columns["sample"], "dmf": columns["dmf"], "dmf / envelope": columns["dmf"] / columns["envelope"],
           "exceeds": columns["exceeds"].astype(float)}
    if scenario.breakage:
        out["log p_break"] = columns["log_p_break"]
        out["p_break"] = columns["p_break"]
    return out


def write_shard(scenario: Scenario, shard: int, path) -> int:
    """Solve one shard of the Saltelli design and write its outputs (Parquet, with provenance).

    Parameters
    ----------
    scenario : Scenario
        The study (with ``analysis.sensitivity``).
    shard : int
        The shard, in [0, :func:`sensitivity_shards`).
    path : str or os.PathLike
        The Parquet file to write.

    Returns
    -------
    int
        The rows written.

    Raises
    ------
    ValueError
        The scenario has no ``analysis.sensitivity``.
    """
    import pyarrow as pa

    from boomrisk.io import write_parquet
    from boomrisk.study.shards import provenance

    if scenario.analysis.sensitivity is None:
        raise ValueError(f"{scenario.source}: the scenario has no analysis.sensitivity")
    lo, hi = shard_rows(scenario, shard)
    columns = solve_rows(scenario, lo, hi)
    table = pa.table({k: pa.array(v) for k, v in columns.items()})
    write_parquet(table, path, {**provenance(scenario), "table": "sensitivity", "shard": shard,
                                "shards": sensitivity_shards(scenario), "row_range": [lo, hi]})
    return table.num_rows


def read_shards(scenario: Scenario, paths) -> dict:
    """The outputs of every row in design order, after checking the shards are exactly this design's.

    Parameters
    ----------
    scenario : Scenario
        The study (with ``analysis.sensitivity``).
    paths : sequence of path-like
        The shards written by :func:`write_shard`, in any order.

    Returns
    -------
    dict of ndarray
        The columns of :func:`solve_rows`, every row of the design once, in order.

    Raises
    ------
    boomrisk.study.shards.ShardError
        A file of another table or scenario, or shards that miss or repeat rows.
    """
    import pyarrow.parquet as pq

    from boomrisk.io import read_parquet_metadata
    from boomrisk.study.shards import ShardError, check_coverage

    parts = []
    for path in paths:
        meta = read_parquet_metadata(path, "sensitivity shard")
        if meta.get("table") != "sensitivity" or meta.get("scenario_sha256") != scenario.sha256():
            raise ShardError(f"{path}: not a sensitivity shard of scenario {scenario.name!r}")
        lo, hi = (int(v) for v in meta["row_range"])
        parts.append((lo, hi, str(path)))
    total = saltelli_rows(scenario)
    ordered = check_coverage(parts, total, "rows of the sensitivity design", f"the design has {total}")
    tables = [pq.read_table(path) for path in ordered]
    return {name: np.concatenate([t.column(name).to_numpy() for t in tables]) for name in tables[0].column_names}


def write_sensitivity(scenario: Scenario, paths, table_path, summary_path) -> tuple[dict, pd.DataFrame]:
    """Write the index table (Parquet) and the summary entries (JSON: the top inputs per output, notes); return both.

    Parameters
    ----------
    scenario : Scenario
        The study (with ``analysis.sensitivity``).
    paths : sequence of path-like
        The design's shards (:func:`read_shards` checks them).
    table_path, summary_path : str or os.PathLike
        The Parquet table of indices (:data:`boomrisk.study.sobol.TABLE_COLUMNS`) and the JSON entries.

    Returns
    -------
    entries : dict
        ``sensitivity_top`` (:func:`boomrisk.study.sobol.top_total`) and ``sensitivity`` (n, inputs,
        solver runs, notes, method), with the provenance.
    table : pandas.DataFrame
        The indices with their bootstrap intervals.
    """

    from boomrisk.io import write_json, write_table
    from boomrisk.study.shards import provenance

    outputs = read_shards(scenario, paths)
    outputs.pop("row")
    inputs = sensitivity_inputs(scenario)
    n = scenario.analysis.sensitivity.n
    table, notes = sobol_table(outputs, inputs, n, scenario.analysis, scenario.seed)
    meta = provenance(scenario)
    write_table(table, table_path, meta)
    entries = {"sensitivity_top": top_total(table), "sensitivity": {
        "n": n, "inputs": inputs, "solver_runs": saltelli_rows(scenario), "notes": notes,
        "method": table["method"].iloc[0] if len(table) else "",
        "reading": ("an optional effect's index measures its incidence and magnitude together; boom.amp acts "
                    "only through the delayed wave (total, not first-order, index)")},
        "provenance": meta}
    write_json(entries, summary_path)
    return entries, table
