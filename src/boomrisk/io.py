"""Reading and writing tables and files: formats by extension, strict numeric tables, atomic writes.

Every output goes through :func:`atomic_path`: it is written to a temporary file
beside its target (created with the mode a plain ``open()`` would give, so the
umask applies) and renamed onto the target only when complete. Inside
:func:`all_or_nothing` the renames wait until the whole block has succeeded, so
a command that fails part-way writes nothing at all and leaves earlier outputs
untouched.
"""

from __future__ import annotations

import contextlib
import contextvars
import csv
import json
import math
import os
import secrets
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

__all__ = ["InputError", "NumericTable", "all_or_nothing", "atomic_path", "check_output_path", "read_numeric_table",
           "write_table", "write_json", "write_parquet", "read_parquet_metadata"]

TABLE_FORMATS = (".csv", ".parquet")


class InputError(ValueError):
    """An input file that cannot be used as it is; the message names the file, row or column."""


# The transaction of the innermost all_or_nothing block: (temporary, target) pairs to rename
# on success, and the folders it created (removed again, if empty, on failure).
_PENDING = contextvars.ContextVar("boomrisk_pending_outputs", default=None)


def _make_parents(folder: Path, created: list | None) -> None:
    missing = []
    for parent in (folder, *folder.parents):
        if parent.exists():
            break
        missing.append(parent)
    folder.mkdir(parents=True, exist_ok=True)
    if created is not None:
        created.extend(reversed(missing))


def _new_temporary(path: Path) -> Path:
    """An empty new file beside ``path``, mode 0666 less the umask (as ``open(path, 'w')`` gives)."""
    while True:
        tmp = path.with_name(f".{path.name}.{secrets.token_hex(6)}.tmp")
        try:
            os.close(os.open(tmp, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o666))
            return tmp
        except FileExistsError:
            continue


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; rename it onto ``path`` on success.

    On any exception the temporary file is removed and ``path`` is untouched,
    so a failed or interrupted write leaves nothing partial behind. Inside
    :func:`all_or_nothing` the rename waits for the end of that block.
    """
    path = Path(path)
    pending = _PENDING.get()
    _make_parents(path.parent, None if pending is None else pending["folders"])
    tmp = _new_temporary(path)
    try:
        yield tmp
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
    if pending is None:
        os.replace(tmp, path)
    else:
        pending["files"].append((tmp, path))


@contextlib.contextmanager
def all_or_nothing():
    """Every file written inside the block appears when it ends without error, or none does.

    Nested blocks join the outermost one. Folders the block created are removed
    again on failure when they are empty.
    """
    if _PENDING.get() is not None:
        yield
        return
    pending = {"files": [], "folders": []}
    token = _PENDING.set(pending)
    try:
        yield
    except BaseException:
        for tmp, _ in pending["files"]:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
        for folder in reversed(pending["folders"]):
            with contextlib.suppress(OSError):
                folder.rmdir()
        raise
    finally:
        _PENDING.reset(token)
    for tmp, path in pending["files"]:
        os.replace(tmp, path)


def _format(path) -> str:
    suffix = Path(path).suffix.lower()
    if suffix not in TABLE_FORMATS:
        raise InputError(f"{path}: unsupported table format {suffix or '(no extension)'!r}; use .csv or .parquet")
    return suffix


def check_output_path(output, *inputs) -> None:
    """Refuse an output table path with an unknown extension, or one that is one of the inputs."""
    _format(output)
    for source in inputs:
        if os.path.exists(output) and os.path.exists(source) and os.path.samefile(output, source):
            raise InputError(f"output {output} is the input {source}; choose another output path")


def _csv_line_of_row(path, row: int) -> int:
    """The file line (counted from 1, header included) of data row ``row`` (counted from 1)."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        seen = -1
        for record in reader:
            if record:
                seen += 1
                if seen == row:
                    return reader.line_num
    return row + 1


def _row_label(path, fmt, index: int) -> str:
    """'row N (line L)' for CSV, 'row N' for Parquet; ``index`` counts data rows from 0."""
    if fmt == ".csv":
        return f"row {index + 1} (line {_csv_line_of_row(path, index + 1)})"
    return f"row {index + 1}"


def _check_field_counts(path) -> None:
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if not header:
            raise InputError(f"{path}: empty file; a table needs a header line of column names")
        for record in reader:
            if record and len(record) != len(header):
                raise InputError(f"{path}, line {reader.line_num}: {len(record)} fields, but the header has "
                                 f"{len(header)} ({', '.join(header)}); every row needs one value per column")


def _check_unique_names(path, names) -> None:
    duplicated = sorted({n for n in names if names.count(n) > 1})
    if duplicated:
        raise InputError(f"{path}: column {duplicated[0]!r} appears {names.count(duplicated[0])} times; "
                         f"each column name once")


def _read_arrow(path, fmt) -> pa.Table:
    if fmt == ".parquet":
        try:
            _check_unique_names(path, pq.read_schema(path).names)
            return pq.read_table(path)
        except InputError:
            raise
        except Exception as exc:  # corrupt or not Parquet at all
            raise InputError(f"{path}: not a readable Parquet file ({exc})") from None
    from pyarrow import csv as pa_csv

    _check_field_counts(path)
    try:
        return pa_csv.read_csv(path, convert_options=pa_csv.ConvertOptions(strings_can_be_null=True))
    except pa.ArrowInvalid as exc:
        raise InputError(f"{path}: not a readable CSV table ({exc})") from None


@dataclass(frozen=True)
class NumericTable:
    """Columns of real numbers read from a file, and how to name a row of it in a message."""

    path: str
    format: str
    columns: dict

    def __len__(self) -> int:
        return len(next(iter(self.columns.values()))) if self.columns else 0

    def row_label(self, index: int) -> str:
        """'row N (line L)' for CSV, 'row N' for Parquet; ``index`` counts data rows from 0."""
        return _row_label(self.path, self.format, index)


def read_numeric_table(path, allowed, nullable=()) -> NumericTable:
    """A table of real numbers, read strictly: float64 columns in file order.

    Parameters
    ----------
    path : path-like
        ``.csv`` (a header line, then one value per column on every row) or ``.parquet``.
    allowed : sequence of str
        The column names that may appear.
    nullable : sequence of str
        Columns in which an empty value is allowed (it becomes NaN).

    Raises
    ------
    InputError
        Naming the file and the column or row: unknown or duplicated column names, a row
        whose field count differs from the header's, a value that is not a real number
        (booleans, dates, text, complex), or an empty value where one is needed.
        Integers are accepted and converted to float64.
    """
    fmt = _format(path)
    if not Path(path).is_file():
        raise InputError(f"input file not found: {path}")
    table = _read_arrow(path, fmt)
    names = table.column_names
    _check_unique_names(path, names)
    unknown = [n for n in names if n not in allowed]
    if unknown:
        raise InputError(f"{path}: unknown column {unknown[0]!r}; allowed columns: {', '.join(allowed)}")
    out = {}
    for name in names:
        column = table.column(name)
        kind = column.type
        if pa.types.is_null(kind) or pa.types.is_integer(kind) or pa.types.is_floating(kind):
            values = column.cast(pa.float64()).to_numpy(zero_copy_only=False)
        elif pa.types.is_string(kind) or pa.types.is_large_string(kind):
            values = np.full(len(column), np.nan)
            for i, text in enumerate(column.to_pylist()):
                if text is None:
                    continue
                try:
                    values[i] = float(text)
                except ValueError:
                    raise InputError(f"{path}, {_row_label(path, fmt, i)}, column {name!r}: {text!r} is not a "
                                     f"number") from None
        else:
            example = next((v for v in column.to_pylist() if v is not None), None)
            raise InputError(f"{path}: column {name!r} holds {kind} values (e.g. {example!r}); it needs real "
                             f"numbers (int or float)")
        if name not in nullable and np.isnan(values).any():
            i = int(np.flatnonzero(np.isnan(values))[0])
            raise InputError(f"{path}, {_row_label(path, fmt, i)}, column {name!r}: empty or NaN value; "
                             f"a number is needed")
        out[name] = values
    return NumericTable(str(path), fmt, out)


def write_parquet(table: pa.Table, path, metadata: dict | None = None, row_group_size=None) -> None:
    """Write an Arrow table to Parquet atomically, adding ``metadata`` (JSON-encoded values)."""
    if metadata:
        merged = dict(table.schema.metadata or {})
        merged.update({k.encode(): json.dumps(v, sort_keys=True).encode() for k, v in metadata.items()})
        table = table.replace_schema_metadata(merged)
    with atomic_path(path) as tmp:
        # Dictionary encoding buys nothing on continuous floats and costs half the write time.
        pq.write_table(table, tmp, compression="zstd", use_dictionary=False, row_group_size=row_group_size)


def write_table(frame, path, metadata: dict | None = None) -> None:
    """Write a DataFrame as CSV or Parquet (by extension), atomically."""
    fmt = _format(path)
    if fmt == ".parquet":
        write_parquet(pa.Table.from_pandas(frame, preserve_index=False), path, metadata)
        return
    with atomic_path(path) as tmp:
        frame.to_csv(tmp, index=False, float_format="%.17g")


def _strict(obj):
    """The object with every non-finite float as None: strict JSON has no NaN or Infinity."""
    if isinstance(obj, dict):
        return {k: _strict(v) for k, v in obj.items()}
    if isinstance(obj, np.ndarray):
        return _strict(obj.tolist())
    if isinstance(obj, (list, tuple)):
        return [_strict(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if hasattr(obj, "item") and not isinstance(obj, (str, bytes)):  # numpy scalars
        return _strict(obj.item())
    return obj


def write_json(obj, path) -> None:
    """Write strict JSON atomically (sorted keys, indented; a non-finite number, such as the relative
    half-width of a zero estimate, is written as null)."""
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(_strict(obj), indent=2, sort_keys=True, allow_nan=False) + "\n")


def read_parquet_metadata(path) -> dict:
    """The JSON-decoded key/value metadata of a Parquet file written by :func:`write_parquet`."""
    try:
        raw = pq.read_schema(path).metadata or {}
    except FileNotFoundError:
        raise InputError(f"file not found: {path}") from None
    except Exception as exc:
        raise InputError(f"{path}: not a readable Parquet file ({exc})") from None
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
