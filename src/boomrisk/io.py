"""Reading and writing tables and files: formats by extension, strict numeric tables, atomic writes.

Every input file goes through one reader: :func:`read_text` (a file, not a folder;
UTF-8, a byte-order mark allowed; any line ends), and for CSV :func:`read_csv` on
top of it (``#`` comment lines where allowed, blank lines skipped, names and
values stripped of surrounding spaces, one field per column on every row), so
every command takes the same files and refuses the others with the same one-line
message naming the file, line, row or column.

Every output goes through :func:`atomic_path`: it is written to a temporary file
beside its target (created with the mode a plain ``open()`` would give, so the
umask applies) and renamed onto the target only when complete. Inside
:func:`all_or_nothing` the renames wait until the whole block has succeeded, so
a command that fails part-way writes nothing at all and leaves earlier outputs
untouched; if one of the final renames fails, the targets already renamed are put
back as they were. :func:`check_output_file` and :func:`check_output_folder` refuse,
before anything is computed, an output that is a folder where a file is needed (or
the reverse), under a file, or in a folder that cannot be written.
"""

from __future__ import annotations

import codecs
import contextlib
import contextvars
import csv
import errno
import io
import itertools
import json
import math
import os
import re
import secrets
import shutil
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

__all__ = ["InputError", "OutputError", "CsvTable", "NumericTable", "all_or_nothing", "atomic_path",
           "check_input_file", "check_output_file", "check_output_folder", "check_output_path", "numeric_columns",
           "parse_real", "read_csv", "read_flights", "read_json", "read_numeric_csv", "read_numeric_table",
           "read_parquet_metadata", "read_text", "write_json", "write_parquet", "write_table", "FLIGHT_FILE_COLUMNS"]

TABLE_FORMATS = (".csv", ".parquet")

#: Integers beyond this magnitude do not all have an exact float64 value (2**53 + 1 has none).
EXACT_INTEGER_LIMIT = 2**53


class InputError(ValueError):
    """An input file that cannot be used as it is; the message names the file, row or column."""


class OutputError(OSError):
    """An output that cannot be written (a folder in the way, no permission, no space); the message names it."""


# The transaction of the innermost all_or_nothing block: (temporary, target) pairs to rename
# on success, and the folders it created (removed again, if empty, on failure).
_PENDING = contextvars.ContextVar("boomrisk_pending_outputs", default=None)


# ------------------------------------------------------------------------------------ outputs


def _nearest_existing(path: Path) -> Path:
    """``path`` itself or its nearest ancestor that exists (the working folder at the latest)."""
    for candidate in (path, *path.parents):
        if os.path.lexists(candidate):
            return candidate
    return Path(".")


def _why_unwritable(target: Path, exc: OSError) -> str:
    """Why ``target`` could not be written, in words, from the error an attempt raised."""
    code = getattr(exc, "errno", None)
    existing = _nearest_existing(target.parent)
    if code in (errno.EACCES, errno.EPERM):
        return f"permission denied (the folder {existing} is read-only or not yours)"
    if code == errno.EROFS:
        return f"the folder {existing} is on a read-only file system"
    if code == errno.EISDIR or target.is_dir():
        return "it is a directory; give the path of a file"
    if code in (errno.ENOTDIR, errno.EEXIST) and not existing.is_dir():
        return f"{existing} is a file, not a folder"
    if code == errno.ENOSPC:
        return "no space left on the device"
    return getattr(exc, "strerror", None) or str(exc)


def _output_error(target: Path, exc: OSError, tmp: Path | None = None) -> OutputError:
    """An :class:`OutputError` naming ``target`` (never its temporary ``tmp``) and why it could not be written."""
    why = _why_unwritable(target, exc)
    if tmp is not None:
        why = why.replace(str(tmp), str(target))
    return OutputError(f"cannot write {target}: {why}")


def _check_folder_writable(folder: Path, target: Path) -> None:
    existing = _nearest_existing(folder)
    if not existing.is_dir():
        raise OutputError(f"cannot write {target}: {existing} is a file, not a folder")
    # os.access is a first check only (as root it says yes to nearly everything): an attempt
    # that still fails is reported the same way by atomic_path.
    if not os.access(existing, os.W_OK | os.X_OK):
        raise OutputError(f"cannot write {target}: permission denied (the folder {existing} is read-only or not yours)")


def check_output_file(path) -> None:
    """Refuse, before anything is computed, an output file that could not be written.

    Raises
    ------
    OutputError
        ``path`` is an existing directory, lies under a file, or its nearest existing
        folder is not writable.
    """
    path = Path(path)
    if path.is_dir():
        raise OutputError(f"cannot write {path}: it is a directory; give the path of a file")
    _check_folder_writable(path.parent, path)


def check_output_folder(path) -> None:
    """Refuse, before anything is computed, an output folder that could not be created or written.

    Raises
    ------
    OutputError
        ``path`` is an existing file, lies under a file, or its nearest existing folder is
        not writable.
    """
    path = Path(path)
    if os.path.lexists(path) and not path.is_dir():
        raise OutputError(f"cannot write into {path}: it is a file, not a folder")
    _check_folder_writable(path, path)


def _make_parents(folder: Path, created: list) -> None:
    missing = []
    for parent in (folder, *folder.parents):
        if parent.exists():
            break
        missing.append(parent)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    finally:
        created.extend(p for p in reversed(missing) if p.is_dir())


def _remove_folders(folders) -> None:
    for folder in reversed(folders):
        with contextlib.suppress(OSError):
            folder.rmdir()


def _new_temporary(path: Path) -> Path:
    """An empty new file beside ``path``, mode 0666 less the umask (as ``open(path, 'w')`` gives)."""
    while True:
        tmp = path.with_name(f".{path.name}.{secrets.token_hex(6)}.tmp")
        try:
            os.close(os.open(tmp, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o666))
            return tmp
        except FileExistsError:
            continue


def _keep_aside(target: Path) -> Path | None:
    """A second name for the file at ``target`` (a hard link, else a copy), so a commit can put it back."""
    if not os.path.lexists(target) or target.is_dir():
        return None
    while True:
        backup = target.with_name(f".{target.name}.{secrets.token_hex(6)}.bak")
        try:
            os.link(target, backup, follow_symlinks=False)
            return backup
        except FileExistsError:
            continue
        except OSError:  # no hard links on this file system
            shutil.copy2(target, backup, follow_symlinks=False)
            return backup


def _commit(files, created_folders) -> None:
    """Rename every temporary onto its target; if one rename fails, every target is put back as it was.

    The targets renamed before the failure get their previous file back (kept aside under a
    second name until the end) or are removed if they did not exist; every temporary and
    every folder the transaction created is removed.
    """
    done = []  # (target, its previous file kept aside, or None)
    tmp = target = None
    try:
        for tmp, target in files:
            backup = _keep_aside(target)
            try:
                os.replace(tmp, target)
            except BaseException:
                if backup is not None:
                    os.unlink(backup)
                raise
            done.append((target, backup))
    except BaseException as exc:
        for renamed, backup in reversed(done):
            with contextlib.suppress(OSError):
                if backup is None:
                    os.unlink(renamed)
                else:
                    os.replace(backup, renamed)
        for tmp, _ in files:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
        _remove_folders(created_folders)
        if isinstance(exc, OSError) and not isinstance(exc, OutputError) and target is not None:
            raise _output_error(target, exc, tmp) from None
        raise
    for _, backup in done:
        if backup is not None:
            with contextlib.suppress(OSError):
                os.unlink(backup)


def _concerns(exc: OSError, tmp: Path) -> bool:
    """Whether an error raised while writing ``tmp`` is about that file (not about some input read meanwhile)."""
    return getattr(exc, "filename", None) in (tmp, str(tmp)) or str(tmp) in str(exc)


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; rename it onto ``path`` on success.

    On any exception the temporary file is removed and ``path`` is untouched,
    so a failed or interrupted write leaves nothing partial behind. Inside
    :func:`all_or_nothing` the rename waits for the end of that block.

    Raises
    ------
    OutputError
        Naming ``path`` (not the temporary), when its folder cannot be created, the
        temporary cannot be created or written, or the rename fails.
    """
    path = Path(path)
    pending = _PENDING.get()
    created = [] if pending is None else pending["folders"]
    try:
        _make_parents(path.parent, created)
        tmp = _new_temporary(path)
    except OSError as exc:
        if pending is None:
            _remove_folders(created)
        raise _output_error(path, exc) from None
    try:
        yield tmp
    except BaseException as exc:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        if pending is None:
            _remove_folders(created)
        if isinstance(exc, OSError) and not isinstance(exc, OutputError) and _concerns(exc, tmp):
            raise _output_error(path, exc, tmp) from None
        raise
    if pending is None:
        _commit([(tmp, path)], created)
    else:
        pending["files"].append((tmp, path))


@contextlib.contextmanager
def all_or_nothing():
    """Every file written inside the block appears when it ends without error, or none does.

    Nested blocks join the outermost one. Folders the block created are removed
    again on failure when they are empty. If a final rename fails (a target that has
    become a folder, a disk gone read-only), the targets already renamed are put back as
    they were and the temporaries removed (:func:`_commit`).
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
        _remove_folders(pending["folders"])
        raise
    finally:
        _PENDING.reset(token)
    _commit(pending["files"], pending["folders"])


def _format(path) -> str:
    suffix = Path(path).suffix.lower()
    if suffix not in TABLE_FORMATS:
        raise InputError(f"{path}: unsupported table format {suffix or '(no extension)'!r}; use .csv or .parquet")
    return suffix


def check_output_path(output, *inputs) -> None:
    """Refuse an output table path with an unknown extension, one that cannot be written
    (:func:`check_output_file`), or one that is one of the inputs."""
    _format(output)
    check_output_file(output)
    for source in inputs:
        if os.path.exists(output) and os.path.exists(source) and os.path.samefile(output, source):
            raise InputError(f"output {output} is the input {source}; choose another output path")


# ------------------------------------------------------------------------------------- inputs

_INTEGER = re.compile(r"\s*[+-]?[0-9]+\s*")


def check_input_file(path, what="input file") -> Path:
    """``path`` as a Path when it is an existing regular file; otherwise an :class:`InputError` saying what it is.

    ``what`` names the file in the message: ``"{what} not found: {path}"``, ``"{what} is a
    directory, not a file: {path}"``.
    """
    path = Path(path)
    if path.is_dir():
        raise InputError(f"{what} is a directory, not a file: {path}")
    if not path.exists():
        raise InputError(f"{what} not found: {path}")
    if not path.is_file():
        raise InputError(f"{what} is not a regular file: {path}")
    return path


def _line_at(data: bytes, offset: int) -> int:
    """The line (from 1) of byte ``offset`` of ``data``, whatever its line ends (LF, CRLF or CR)."""
    head = data[:offset]
    return head.count(b"\n") + head.count(b"\r") - head.count(b"\r\n") + 1


def _utf8(data: bytes, path) -> bytes:
    """``data`` checked to be UTF-8 text, without its byte-order mark; any other encoding refused, naming the line."""
    for bom, name in ((codecs.BOM_UTF32_LE, "UTF-32"), (codecs.BOM_UTF32_BE, "UTF-32"),
                      (codecs.BOM_UTF16_LE, "UTF-16"), (codecs.BOM_UTF16_BE, "UTF-16")):
        if data.startswith(bom):
            raise InputError(f"{path}: {name} text (it starts with a {name} byte-order mark); only UTF-8 is read: "
                             f"save the file as UTF-8")
    if data.startswith(codecs.BOM_UTF8):
        data = data[len(codecs.BOM_UTF8):]
    nul = data.find(b"\x00")
    if nul >= 0:
        raise InputError(f"{path}, line {_line_at(data, nul)}: a NUL byte, so not a text file (UTF-16 without a "
                         f"byte-order mark, or binary); only UTF-8 text is read")
    try:
        codecs.decode(data, "utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}, line {_line_at(data, exc.start)}: byte 0x{data[exc.start]:02x} is not UTF-8 text; "
                         f"only UTF-8 is read: save the file as UTF-8") from None
    return data


def _read_utf8(path, what) -> bytes:
    path = check_input_file(path, what)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise InputError(f"cannot read {what} {path}: {exc.strerror or exc}") from None
    return _utf8(data, path)


def read_text(path, what="input file") -> str:
    """The text of an input file: a regular file, UTF-8 (a byte-order mark allowed), any line ends.

    Raises
    ------
    InputError
        Naming the file: not found, a directory, unreadable (permission), or not UTF-8 text
        (UTF-16 or UTF-32, another 8-bit encoding such as Latin-1, a NUL byte), with the line.
    """
    return _read_utf8(path, what).decode("utf-8")


def _blank(record) -> bool:
    return not record or (len(record) == 1 and not record[0].strip())


def _lines(data: bytes, comments: bool):
    """The lines of UTF-8 ``data`` as the csv module reads them (line ends kept); with ``comments``, a line
    whose first non-blank character is ``#`` is read as a blank line (so line numbers stay those of the file)."""
    stream = io.TextIOWrapper(io.BytesIO(data), encoding="utf-8", newline="")
    if not comments:
        return stream
    return ("\n" if line.lstrip().startswith("#") else line for line in stream)


@dataclass(frozen=True)
class CsvTable:
    """A CSV file's checked header and its text, read by :func:`read_csv`; :meth:`records` gives the data rows."""

    path: str
    names: tuple
    header_line: int
    data: bytes = field(repr=False)
    comments: bool = False

    def _reader(self):
        """A csv reader past the header line."""
        reader = csv.reader(_lines(self.data, self.comments))
        for record in reader:
            if not _blank(record):
                break
        return reader

    def _refuse(self, reader, record):
        """Nothing for a blank line; an :class:`InputError` for a row whose field count is not the header's."""
        if not _blank(record):
            raise InputError(f"{self.path}, line {reader.line_num}: {len(record)} fields, but the header has "
                             f"{len(self.names)} ({', '.join(self.names)}); every row needs one value per column")

    def _unreadable(self, reader, exc) -> InputError:
        return InputError(f"{self.path}, line {reader.line_num}: not a readable CSV line ({exc})")

    def records(self):
        """``(line, fields)`` of every data row in file order (blank lines skipped; fields as written).

        Raises
        ------
        InputError
            A row whose field count differs from the header's, or a line the CSV parser
            cannot read, naming the line.
        """
        reader = self._reader()
        width = len(self.names)
        try:
            for record in reader:
                if len(record) != width or (width == 1 and not record[0].strip()):
                    self._refuse(reader, record)
                    continue
                yield reader.line_num, record
        except csv.Error as exc:
            raise self._unreadable(reader, exc) from None

    def count_rows(self) -> int:
        """The number of data rows, every row checked as :meth:`records` checks it."""
        return sum(1 for _ in self.records())

    def line_of_row(self, index: int) -> int:
        """The file line of data row ``index`` (counted from 0)."""
        for k, (line, _) in enumerate(self.records()):
            if k == index:
                return line
        raise IndexError(index)

    def body(self) -> bytes:
        """The bytes after the header line (the data rows, blank lines and all)."""
        ends = 0
        for match in re.finditer(rb"\r\n|\r|\n", self.data):
            ends += 1
            if ends == self.header_line:
                return self.data[match.end():]
        return b""


def read_csv(path, what="input file", comments=False) -> CsvTable:
    """Open a CSV file through :func:`read_text`'s checks and check its header: the one CSV reader of boomrisk.

    Parameters
    ----------
    path : path-like
        A UTF-8 text file (a byte-order mark allowed; LF, CRLF or CR line ends) whose first
        line that is not blank (nor a comment) names the columns.
    what : str
        What the file is, for the messages (``"envelope file"``, ``"flights file"``...).
    comments : bool
        Lines whose first non-blank character is ``#`` are skipped anywhere in the file.

    Raises
    ------
    InputError
        Those of :func:`read_text`; an empty file (no header line); a header with an empty
        or duplicated column name (names are stripped of surrounding spaces).
    """
    data = _read_utf8(path, what)
    reader = csv.reader(_lines(data, comments))
    try:
        header = next((record for record in reader if not _blank(record)), None)
    except csv.Error as exc:
        raise InputError(f"{path}, line {reader.line_num}: not a readable CSV line ({exc})") from None
    if header is None:
        raise InputError(f"{path}: empty file; a table needs a header line of column names")
    names = tuple(name.strip() for name in header)
    if "" in names:
        raise InputError(f"{path}, line {reader.line_num}: column {names.index('') + 1} of the header has no name; "
                         f"every column needs one")
    _check_unique_names(path, list(names))
    return CsvTable(str(path), names, reader.line_num, data, comments)


def _inexact_integer(text: str, value: float) -> bool:
    """Whether ``text`` is an integer literal that ``value`` (its float64) does not hold exactly."""
    if not _INTEGER.fullmatch(text):
        return False
    return not math.isfinite(value) or int(text) != int(value)


def _inexact_integer_message(text, name) -> str:
    return (f"column {name!r}: the integer {text.strip()} has no exact float64 value (integers are exact up to "
            f"+-2**53 = {EXACT_INTEGER_LIMIT}); give a number within that, or write it with a decimal point or exponent")


def _parse_reals(texts, name, where) -> np.ndarray:
    """The float64 values of text fields as Python's ``float`` reads them (an empty field is NaN).

    Arrow's cast, a strict subset of ``float`` (no spaces, underscores or non-ASCII digits) giving
    the same values, does the common case; anything it refuses is read value by value.
    ``where(i)`` names row ``i`` in a message.
    """
    import pyarrow.compute as pc

    strings = pa.array(texts, type=pa.string())
    try:
        values = pc.cast(strings, pa.float64()).to_numpy(zero_copy_only=False)
    except pa.ArrowInvalid:
        values = np.empty(len(texts))
        for i, text in enumerate(texts):
            if not text.strip():
                values[i] = np.nan
                continue
            try:
                values[i] = float(text)
            except ValueError:
                raise InputError(f"{where(i)}, column {name!r}: {text.strip()!r} is not a number") from None
    with np.errstate(invalid="ignore"):
        for i in np.flatnonzero(np.abs(values) >= EXACT_INTEGER_LIMIT):  # 2**53 + 1 parses to 2**53
            if _inexact_integer(texts[i], values[i]):
                raise InputError(f"{where(i)}, {_inexact_integer_message(texts[i], name)}")
    return values


def parse_real(text: str, name: str, where: str) -> float | None:
    """One CSV field as a float (None when empty), refused as :func:`numeric_columns` refuses it; ``where``
    names the file and row."""
    if not text.strip():
        return None
    return float(_parse_reals([text], name, lambda i: where)[0])


#: Columns of a CSV of flights (``boomrisk boom --flights``): True required, None one of a pair, False optional.
FLIGHT_FILE_COLUMNS = {"mach": True, "altitude_m": True, "length_m": True, "weight_kg": None, "weight_n": None,
                  "class": None, "shape_factor": None, "ground_m": False, "reflection_factor": False,
                  "flight_path_deg": False}
#: The pairs of which a flight gives exactly one.
FLIGHT_PAIRS = (("weight_kg", "weight_n"), ("class", "shape_factor"))


def read_flights(path, *, classes) -> list[tuple[str, dict]]:
    """The flights of a CSV file, each checked field by field, with where each is (``"file, row k (line L)"``).

    Parameters
    ----------
    path : path-like
        The CSV file: the columns :data:`FLIGHT_FILE_COLUMNS`, one row per flight. Read by
        :func:`read_csv` (UTF-8, a byte-order mark allowed, any line ends); values are stripped of
        surrounding spaces and numbers parsed as in every numeric table (:func:`parse_real`).
    classes : collection of str
        The names allowed in the ``class`` column (:data:`boomrisk.physics.flight.AIRCRAFT_CLASSES`).

    Returns
    -------
    list of (str, dict)
        Per flight, where it is and its given fields (numbers as float, ``class`` as text).

    Raises
    ------
    InputError
        Naming the file, row and column: an unknown or missing column, a value that is not a
        finite number or an allowed class, both or neither of a pair of :data:`FLIGHT_PAIRS`, no
        rows.
    """
    table = read_csv(path, "flights file")
    unknown = [name for name in table.names if name not in FLIGHT_FILE_COLUMNS]
    if unknown:
        raise InputError(f"{path}: unknown column {unknown[0]!r} (allowed: {', '.join(FLIGHT_FILE_COLUMNS)})")
    missing = [name for name, required in FLIGHT_FILE_COLUMNS.items() if required and name not in table.names]
    if missing:
        raise InputError(f"{path}: column {missing[0]!r} is required (columns: {', '.join(table.names)})")
    flights = []
    for k, (line, fields) in enumerate(table.records(), start=1):
        where = f"{path}, row {k} (line {line})"
        flight = {}
        for column, value in zip(table.names, fields):
            value = value.strip()
            if not value:
                continue
            if column == "class":
                if value not in classes:
                    raise InputError(f"{where}, column 'class': {value!r} is not one of {', '.join(classes)}")
                flight[column] = value
                continue
            number = parse_real(value, column, where)
            if not math.isfinite(number):
                raise InputError(f"{where}, column {column!r}: {value!r}; a finite number is needed")
            flight[column] = number
        for column, required in FLIGHT_FILE_COLUMNS.items():
            if required and column not in flight:
                raise InputError(f"{where}, column {column!r}: empty; a number is needed")
        for a, b in FLIGHT_PAIRS:
            if (a in flight) == (b in flight):
                raise InputError(f"{where}: give {a} or {b} (exactly one)")
        flights.append((where, flight))
    if not flights:
        raise InputError(f"{path}: no flights (a header line and one row per flight are needed)")
    return flights


#: Rows converted at a time by :func:`numeric_columns` (the text of a chunk is dropped once converted).
CHUNK_ROWS = 65_536


def _arrow_numbers(table: CsvTable, rows: int) -> dict | None:
    """The columns of a checked :class:`CsvTable` parsed by Arrow's CSV reader, or None where it would differ.

    Arrow reads the rows (already checked by the csv module) many times faster; it is used only
    where it gives exactly what :func:`_parse_reals` gives: no comment lines, every field empty or
    a number Arrow parses (a strict subset of what ``float`` reads, to the same value), as many
    rows as the csv module found, no integer at or beyond 2**53. Anything else, None.
    """
    from pyarrow import csv as pa_csv

    if table.comments or rows == 0:
        return None
    try:
        parsed = pa_csv.read_csv(
            io.BytesIO(table.body()),
            read_options=pa_csv.ReadOptions(column_names=list(table.names)),
            parse_options=pa_csv.ParseOptions(invalid_row_handler=lambda row: "skip" if not row.text.strip() else "error"),
            convert_options=pa_csv.ConvertOptions(column_types={name: pa.float64() for name in table.names},
                                                  null_values=[""], quoted_strings_can_be_null=True))
    except (pa.ArrowInvalid, pa.ArrowNotImplementedError):
        return None
    if parsed.num_rows != rows:
        return None
    columns = {name: parsed.column(name).to_numpy(zero_copy_only=False) for name in table.names}
    with np.errstate(invalid="ignore"):
        if any(np.any(np.abs(values) >= EXACT_INTEGER_LIMIT) for values in columns.values()):
            return None
    return columns


def _python_numbers(table: CsvTable) -> tuple[dict, np.ndarray]:
    """The columns of a :class:`CsvTable` read by the csv module and :func:`_parse_reals`, with each row's line."""
    parts = {name: [] for name in table.names}
    lines = []
    records = table.records()
    rows = 0
    while True:
        chunk = list(itertools.islice(records, CHUNK_ROWS))
        if not chunk and lines:
            break
        numbers, fields = zip(*chunk) if chunk else ((), ())
        numbers = np.array(numbers, dtype=np.int64)
        where = lambda i, offset=rows, numbers=numbers: f"{table.path}, row {offset + i + 1} (line {numbers[i]})"  # noqa: E731
        for name, texts in zip(table.names, zip(*fields) if chunk else [()] * len(table.names)):
            parts[name].append(_parse_reals(texts, name, where))
        lines.append(numbers)
        rows += len(chunk)
        del chunk, fields
    return {name: np.concatenate(part) for name, part in parts.items()}, np.concatenate(lines)


def numeric_columns(table: CsvTable, allowed, nullable=()) -> NumericTable:
    """The columns of a :class:`CsvTable` as float64 arrays, read strictly (see :func:`read_numeric_table`).

    Every row is checked by the csv module (:meth:`CsvTable.records`); the numbers are those
    Python's ``float`` reads (Arrow parses them when it gives the same, see :func:`_arrow_numbers`).
    """
    unknown = [n for n in table.names if n not in allowed]
    if unknown:
        raise InputError(f"{table.path}: unknown column {unknown[0]!r}; allowed columns: {', '.join(allowed)}")
    columns = _arrow_numbers(table, table.count_rows())
    if columns is not None:
        out = NumericTable(table.path, ".csv", columns, source=table)
    else:
        columns, lines = _python_numbers(table)
        out = NumericTable(table.path, ".csv", columns, lines)
    out.refuse_empty_values(nullable)
    return out


def _check_unique_names(path, names) -> None:
    duplicated = sorted({n for n in names if names.count(n) > 1})
    if duplicated:
        raise InputError(f"{path}: column {duplicated[0]!r} appears {names.count(duplicated[0])} times; "
                         f"each column name once")


def _read_parquet_table(path) -> pa.Table:
    try:
        _check_unique_names(path, pq.read_schema(path).names)
        return pq.read_table(path)
    except InputError:
        raise
    except Exception as exc:  # corrupt or not Parquet at all
        raise InputError(f"{path}: not a readable Parquet file ({exc})") from None


def _exact_float64(column, path, name) -> np.ndarray:
    """An integer Arrow column as float64, refusing (naming the row) an integer that float64 cannot hold exactly."""
    ints = column.fill_null(0).to_numpy(zero_copy_only=False)
    for i in np.flatnonzero((ints > EXACT_INTEGER_LIMIT) | (ints < -EXACT_INTEGER_LIMIT)):
        value = int(ints[i])
        if int(float(value)) != value:
            raise InputError(f"{path}, row {i + 1}, {_inexact_integer_message(str(value), name)}")
    return column.cast(pa.float64(), safe=False).to_numpy(zero_copy_only=False)


@dataclass(frozen=True)
class NumericTable:
    """Columns of real numbers read from a file, and how to name a row of it in a message."""

    path: str
    format: str
    columns: dict
    #: The file line of each data row (CSV), or None (Parquet, or found in ``source`` when needed).
    lines: np.ndarray | None = field(default=None, repr=False, compare=False)
    #: The CSV the table was read from (to find a row's line for a message), or None.
    source: CsvTable | None = field(default=None, repr=False, compare=False)

    def __len__(self) -> int:
        return len(next(iter(self.columns.values()))) if self.columns else 0

    def line(self, index: int) -> int | None:
        """The file line of data row ``index`` (counted from 0) of a CSV, or None (Parquet)."""
        if self.lines is not None:
            return int(self.lines[index])
        if self.source is not None:
            return self.source.line_of_row(index)
        return None

    def row_label(self, index: int) -> str:
        """'row N (line L)' for CSV, 'row N' for Parquet; ``index`` counts data rows from 0."""
        line = self.line(index)
        return f"row {index + 1}" if line is None else f"row {index + 1} (line {line})"

    def refuse_empty_values(self, nullable=()) -> None:
        """An :class:`InputError` naming the first empty or NaN value outside the ``nullable`` columns."""
        for name, values in self.columns.items():
            if name not in nullable and np.isnan(values).any():
                i = int(np.flatnonzero(np.isnan(values))[0])
                raise InputError(f"{self.path}, {self.row_label(i)}, column {name!r}: empty or NaN value; "
                                 f"a number is needed")


def read_numeric_csv(path, allowed, nullable=(), what="input file", comments=False) -> NumericTable:
    """A CSV table of real numbers through :func:`read_csv` and :func:`numeric_columns` (any extension)."""
    return numeric_columns(read_csv(path, what, comments), allowed, nullable)


def read_numeric_table(path, allowed, nullable=()) -> NumericTable:
    """A table of real numbers, read strictly: float64 columns in file order.

    Parameters
    ----------
    path : path-like
        ``.csv`` (read by :func:`read_csv`: UTF-8, a header line, then one value per column on
        every row) or ``.parquet``.
    allowed : sequence of str
        The column names that may appear.
    nullable : sequence of str
        Columns in which an empty value is allowed (it becomes NaN).

    Raises
    ------
    InputError
        Naming the file and the column or row: the file missing or a directory, not UTF-8,
        unknown or duplicated column names, a row whose field count differs from the
        header's, a value that is not a real number (booleans, dates, text, complex), or an
        empty value where one is needed. Integers are accepted and converted to float64,
        exactly: an integer beyond +-2**53 that float64 cannot hold is refused (naming its row
        and value) rather than rounded, since every column is used as float64 and a rounded
        value would be reported and used as if it were the one given.
    """
    check_input_file(path, "input file")
    fmt = _format(path)
    if fmt == ".csv":
        return read_numeric_csv(path, allowed, nullable)
    table = _read_parquet_table(path)
    names = table.column_names
    unknown = [n for n in names if n not in allowed]
    if unknown:
        raise InputError(f"{path}: unknown column {unknown[0]!r}; allowed columns: {', '.join(allowed)}")
    out = {}
    for name in names:
        column = table.column(name)
        kind = column.type
        if pa.types.is_integer(kind):
            values = _exact_float64(column, path, name)
        elif pa.types.is_null(kind) or pa.types.is_floating(kind):
            values = column.cast(pa.float64()).to_numpy(zero_copy_only=False)
        elif pa.types.is_string(kind) or pa.types.is_large_string(kind):
            texts = ["" if text is None else text for text in column.to_pylist()]
            values = _parse_reals(texts, name, lambda i: f"{path}, row {i + 1}")
        else:
            example = next((v for v in column.to_pylist() if v is not None), None)
            raise InputError(f"{path}: column {name!r} holds {kind} values (e.g. {example!r}); it needs real "
                             f"numbers (int or float)")
        out[name] = values
    table = NumericTable(str(path), fmt, out)
    table.refuse_empty_values(nullable)
    return table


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
    """Write a DataFrame as CSV or Parquet (by extension), atomically: the one table writer of the package.

    Parquet keeps the columns and their Arrow types and, as key-value metadata, ``metadata`` only (the
    provenance; pandas' own schema record is dropped, so that a table's bytes depend on its data and
    provenance alone); CSV writes every float with 17 significant digits.
    """
    fmt = _format(path)
    if fmt == ".parquet":
        write_parquet(pa.Table.from_pandas(frame, preserve_index=False).replace_schema_metadata({}), path, metadata)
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


def read_parquet_metadata(path, what="Parquet file") -> dict:
    """The JSON-decoded key/value metadata of a Parquet file written by :func:`write_parquet`.

    Raises
    ------
    InputError
        Naming the file (``what`` says what it is): not found, a directory, or not Parquet.
    """
    check_input_file(path, what)
    try:
        raw = pq.read_schema(path).metadata or {}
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


def read_json(path, what="JSON file"):
    """A JSON document read through :func:`read_text` (UTF-8, a byte-order mark allowed).

    Raises
    ------
    InputError
        Those of :func:`read_text`; an empty file; not valid JSON (naming the line and column).
    """
    text = read_text(path, what)
    if not text.strip():
        raise InputError(f"{path}: empty file; a {what} holds a JSON document")
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"{path}, line {exc.lineno}, column {exc.colno}: not valid JSON ({exc.msg})") from None
