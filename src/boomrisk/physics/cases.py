"""The DMF of a table of cases: ``boomrisk dmf``'s computation, one row per signature and window.

Each row gives the dimensionless inputs of :func:`boomrisk.physics.response.dmf` (docs/sources.md,
Structural model): ``nu`` (required), and any of ``s, r, u, h, delay, amp, damping``, the others at
:data:`boomrisk._validation.PARAMETER_DEFAULTS` (an empty ``delay``: no second wave). The solver
runs in chunks of :data:`boomrisk.physics.response.CHUNK` rows, so that memory stays bounded.

References
----------
.. [1] M. J. Crocker and R. R. Hudson, "Structural response to sonic booms", J. Sound Vib. 9 (3),
   454-468, 1969 (the DMF of an N wave and its variants; docs/sources.md, Structural model).
"""

from __future__ import annotations

import numpy as np

from boomrisk._validation import PARAMETER_DEFAULTS, PARAMETER_RANGES, describe_range, outside_range
from boomrisk.io import InputError, NumericTable

__all__ = ["dmf_table", "CASE_COLUMNS"]

#: The columns a table of cases may have (``nu`` required).
CASE_COLUMNS = tuple(PARAMETER_RANGES)


def dmf_table(table: NumericTable, progress=None) -> dict:
    """The columns of a table of cases with ``dmf_forced``, ``dmf_free`` and ``dmf`` appended.

    Parameters
    ----------
    table : boomrisk.io.NumericTable
        The cases, read by :func:`boomrisk.io.read_numeric_table` with the columns
        :data:`CASE_COLUMNS` allowed (``delay`` nullable).
    progress : callable, optional
        Called with the number of rows done after each chunk.

    Returns
    -------
    dict of str to ndarray
        The table's columns, then the forced, free and total DMF of each row (dimensionless).

    Raises
    ------
    boomrisk.io.InputError
        No ``nu`` column, no rows, or a value outside its range (naming the file, row and column).
    """
    from boomrisk.physics.response import CHUNK, dmf

    columns = table.columns
    if "nu" not in columns:
        raise InputError(f"{table.path}: column 'nu' is required (columns: {', '.join(columns) or 'none'})")
    if len(table) == 0:
        raise InputError(f"{table.path}: no data rows")
    for name, values in columns.items():
        bad = outside_range(name, values)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise InputError(f"{table.path}, {table.row_label(i)}, column {name!r}: {float(values[i])!r} is outside "
                             f"the allowed range {describe_range(name)}")
    n = len(table)
    out = {name: np.empty(n) for name in ("dmf_forced", "dmf_free", "dmf")}
    for lo in range(0, n, CHUNK):
        hi = min(n, lo + CHUNK)
        kwargs = {name: columns[name][lo:hi] for name in PARAMETER_DEFAULTS if name in columns}
        result = dmf(columns["nu"][lo:hi], **kwargs)
        out["dmf_forced"][lo:hi], out["dmf_free"][lo:hi], out["dmf"][lo:hi] = result.forced, result.free, result.total
        if progress is not None:
            progress(hi - lo)
    return {**columns, **out}
