"""Reading and writing tables and files: formats by extension, writes atomic."""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

__all__ = ["atomic_path", "read_table", "write_table", "write_json", "write_parquet"]

TABLE_FORMATS = (".csv", ".parquet")


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; rename it onto ``path`` on success.

    On any exception the temporary file is removed and ``path`` is untouched,
    so a failed or interrupted write leaves nothing partial behind.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def _format(path) -> str:
    suffix = Path(path).suffix.lower()
    if suffix not in TABLE_FORMATS:
        raise ValueError(f"unsupported table format {suffix!r} for {path}; use .csv or .parquet")
    return suffix


def read_table(path) -> pd.DataFrame:
    """Read a CSV or Parquet table, by extension."""
    fmt = _format(path)
    if not Path(path).is_file():
        raise FileNotFoundError(f"input file not found: {path}")
    try:
        return pd.read_csv(path) if fmt == ".csv" else pd.read_parquet(path)
    except Exception as exc:  # parser errors differ by engine; report them uniformly
        raise ValueError(f"cannot read {path}: {exc}") from exc


def write_parquet(table: pa.Table, path, metadata: dict | None = None) -> None:
    """Write an Arrow table to Parquet atomically, adding ``metadata`` (JSON-encoded values)."""
    if metadata:
        merged = dict(table.schema.metadata or {})
        merged.update({k.encode(): json.dumps(v, sort_keys=True).encode() for k, v in metadata.items()})
        table = table.replace_schema_metadata(merged)
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp, compression="zstd")


def write_table(frame: pd.DataFrame, path, metadata: dict | None = None) -> None:
    """Write a DataFrame as CSV or Parquet (by extension), atomically."""
    fmt = _format(path)
    if fmt == ".parquet":
        write_parquet(pa.Table.from_pandas(frame, preserve_index=False), path, metadata)
        return
    with atomic_path(path) as tmp:
        frame.to_csv(tmp, index=False, float_format="%.17g")


def write_json(obj, path) -> None:
    """Write JSON atomically (sorted keys, indented)."""
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(obj, indent=2, sort_keys=True, default=float) + "\n")


def read_parquet_metadata(path) -> dict:
    """The JSON-decoded key/value metadata of a Parquet file written by :func:`write_parquet`."""
    raw = pq.read_schema(path).metadata or {}
    out = {}
    for key, value in raw.items():
        key = key.decode()
        if key == "pandas":
            continue
        try:
            out[key] = json.loads(value)
        except ValueError:
            out[key] = value.decode()
    return out
