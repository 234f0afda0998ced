"""Shard tables of a study: explicit Arrow schemas, provenance, and the solve step.

A study writes two Parquet files per shard: the design (sampled inputs) and
the results (inputs, nu, DMF, envelope value, exceedance). Both carry the
provenance of :func:`provenance` in their metadata.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from boomrisk import __version__
from boomrisk.io import read_parquet_metadata, write_parquet
from boomrisk.sampling import sample_shard
from boomrisk.scenario import Scenario

__all__ = ["SCHEMA_VERSION", "design_schema", "result_schema", "provenance", "write_design", "solve_design",
           "read_columns"]

SCHEMA_VERSION = 1

_PARAMETERS = [
    ("s", "total to positive duration ratio [-]"),
    ("r", "rise time over tau [-]"),
    ("u", "reflection spike duration over tau (0: none) [-]"),
    ("h", "share of the peak in the spikes [-]"),
    ("delay", "delay of the repeated wave, null if none [tau]"),
    ("amp", "amplitude of the repeated wave [-]"),
]


def _field(name, dtype, doc):
    # delay is null (NaN in pandas) where there is no second wave; nothing else may be missing.
    return pa.field(name, dtype, nullable=name == "delay", metadata={"description": doc})


def design_schema(mode: str) -> pa.Schema:
    """Arrow schema of a design shard (``population`` or ``spectrum`` mode)."""
    fields = [_field("sample", pa.int64(), "global sample id")]
    fields += [_field(n, pa.float64(), d) for n, d in _PARAMETERS]
    if mode == "population":
        fields.append(_field("positive_duration_s", pa.float64(), "positive-phase duration tau' [s]"))
    fields.append(_field("damping", pa.float64(), "viscous damping ratio [-]"))
    if mode == "population":
        fields.append(_field("frequency_hz", pa.float64(), "undamped natural frequency [Hz]"))
    fields += [
        _field("peaked", pa.bool_(), "reflection spikes present"),
        _field("repeated", pa.bool_(), "second wave present"),
    ]
    if mode == "population":
        fields.append(_field("nu", pa.float64(), "f_d * tau' [-]"))
    return pa.schema(fields)


def result_schema(mode: str) -> pa.Schema:
    """Arrow schema of a result shard: the design columns, nu, DMFs, envelope and exceedance."""
    fields = [f for f in design_schema(mode) if f.name != "nu"]
    fields += [
        _field("nu", pa.float64(), "f_d * tau' [-]"),
        _field("dmf_forced", pa.float64(), "max |X| during forcing [-]"),
        _field("dmf_free", pa.float64(), "sup |X| after the load [-]"),
        _field("dmf", pa.float64(), "dynamic magnification factor, sup |X| [-]"),
        _field("envelope", pa.float64(), "envelope DMF at nu [-]"),
        _field("exceeds", pa.bool_(), "dmf > envelope"),
    ]
    return pa.schema(fields)


def provenance(scenario: Scenario) -> dict:
    """What every output of a study records: package version, scenario, its hash, seed."""
    return {
        "boomrisk_version": __version__,
        "schema_version": SCHEMA_VERSION,
        "scenario_name": scenario.name,
        "scenario_sha256": scenario.sha256(),
        "scenario": scenario.science(),
        "seed": scenario.seed,
        "design": scenario.design,
        "mode": scenario.mode,
    }


def _shard_metadata(scenario, shard):
    lo, hi = scenario.shard_range(shard)
    return {**provenance(scenario), "shard": shard, "shards": scenario.shards, "sample_range": [lo, hi]}


def write_design(scenario: Scenario, shard: int, path) -> int:
    """Sample one shard's design and write it; returns the number of rows."""
    frame = sample_shard(scenario, shard)
    table = pa.Table.from_pandas(frame, schema=design_schema(scenario.mode), preserve_index=False)
    write_parquet(table, path, _shard_metadata(scenario, shard))
    return table.num_rows


def solve_design(scenario: Scenario, design_path, path) -> int:
    """Solve a design shard (every row, or every row at every grid nu) and write the results."""
    from boomrisk.response import dmf

    meta = read_parquet_metadata(design_path)
    if meta.get("scenario_sha256") != scenario.sha256():
        raise ValueError(f"{design_path} was sampled from another scenario (hash {meta.get('scenario_sha256')})")
    design = pd.read_parquet(design_path)
    if scenario.mode == "spectrum":
        grid = scenario.nu_grid
        design = design.loc[design.index.repeat(grid.size)].reset_index(drop=True)
        design["nu"] = np.tile(grid, len(design) // grid.size)
    result = dmf(
        design["nu"].to_numpy(),
        **{k: design[k].to_numpy() for k in ("s", "r", "u", "h", "delay", "amp", "damping")},
    )
    design["dmf_forced"] = result.forced
    design["dmf_free"] = result.free
    design["dmf"] = result.total
    design["envelope"] = scenario.envelope()(design["nu"].to_numpy())
    design["exceeds"] = design["dmf"] > design["envelope"]
    table = pa.Table.from_pandas(design, schema=result_schema(scenario.mode), preserve_index=False)
    write_parquet(table, path, _shard_metadata(scenario, int(meta["shard"])))
    return table.num_rows


def read_columns(paths, columns) -> dict:
    """Named columns of all shards, concatenated in shard order, as numpy arrays.

    Each column is filled into one preallocated array, shard by shard, so
    reading costs little more memory than the result.
    """
    paths = list(paths)
    sizes = [pq.ParquetFile(p).metadata.num_rows for p in paths]
    schema = pq.read_schema(paths[0]) if paths else None
    out = {}
    for c in columns:
        dtype = schema.field(c).type.to_pandas_dtype() if schema is not None else float
        out[c] = np.empty(sum(sizes), dtype=dtype)
    start = 0
    for path, size in zip(paths, sizes):
        table = pq.read_table(path, columns=list(columns))
        for c in columns:
            out[c][start:start + size] = table.column(c).to_numpy()
        start += size
        del table
    return out
