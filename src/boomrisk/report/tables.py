"""The report's tables as HTML, readable in place (Snakemake's report shows HTML and images; a CSV there is only a
download): every number at three significant figures, the full-precision CSV kept beside it."""

from __future__ import annotations

import html
import math
from pathlib import Path

import pandas as pd

__all__ = ["cell_text", "table_html", "write_html_table", "html_beside", "plain_figures", "power_figures", "FIGURES"]

#: Significant figures of every number the report and the start-here table show (a CSV beside them keeps 17).
FIGURES = 3


def plain_figures(x: float) -> str:
    """x at :data:`FIGURES` significant figures in plain notation, trailing zeros kept (0.920, 5.00)."""
    return f"{x:#.{FIGURES}g}".rstrip(".")


def power_figures(x: float) -> str:
    """x at :data:`FIGURES` significant figures in powers of ten (9.03e-7, 1.23e7)."""
    mantissa, exponent = f"{x:.{FIGURES - 1}e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def cell_text(value) -> str:
    """A table cell as the report shows it: a float at :data:`FIGURES` significant figures (1.23e-07 below 1e-3 or
    from 1e6), an integer with thousands separators, a missing value as an en dash, anything else as text."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "\u2013"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return f"{value:,}"
    if isinstance(value, float):
        if value == 0 or not math.isfinite(value):
            return f"{value:g}"
        return plain_figures(value) if 1e-3 <= abs(value) < 1e6 else power_figures(value)
    return str(value)


def table_html(frame: pd.DataFrame, title: str, note: str = "") -> str:
    """``frame`` as a self-contained HTML table with ``title`` above it and ``note`` below.

    Parameters
    ----------
    frame : pandas.DataFrame
        The table (its columns as headers, one row per row; numpy scalars are taken as the numbers they hold).
    title : str
        A heading in words.
    note : str, optional
        What the table is (its source, its intervals' method, where the full-precision CSV is).

    Returns
    -------
    str
        An HTML fragment: a style, the heading, the table and the note.
    """
    style = ("<style>table.boomrisk{border-collapse:collapse;font:13px sans-serif}"
             ".boomrisk th,.boomrisk td{border-bottom:1px solid #ccc;padding:3px 8px;text-align:left;"
             "vertical-align:top}.boomrisk td.n{text-align:right;white-space:nowrap}"
             "p.boomrisk-note{font:12px sans-serif;color:#555}</style>")
    out = [style, f"<h3>{html.escape(title)}</h3>", '<table class="boomrisk">',
           "<tr>" + "".join(f"<th>{html.escape(str(c))}</th>" for c in frame.columns) + "</tr>"]
    for row in frame.itertuples(index=False):
        cells = []
        for value in row:
            value = value.item() if hasattr(value, "item") and not isinstance(value, str) else value
            numeric = isinstance(value, (int, float)) and not isinstance(value, bool)
            cells.append(("<td class='n'>" if numeric else "<td>") + html.escape(cell_text(value)) + "</td>")
        out.append("<tr>" + "".join(cells) + "</tr>")
    out.append("</table>")
    if note:
        out.append(f'<p class="boomrisk-note">{html.escape(note)}</p>')
    return "\n".join(out) + "\n"


def html_beside(path) -> Path:
    """Where the HTML rendering of the table file ``path`` goes: beside it, with the suffix ``.html``."""
    return Path(path).with_suffix(".html")


def write_html_table(frame: pd.DataFrame, path, title: str, note: str = "") -> None:
    """Write :func:`table_html` of ``frame`` to ``path``, atomically.

    Parameters
    ----------
    frame : pandas.DataFrame
        The table.
    path : str or os.PathLike
        The HTML file.
    title, note : str
        As :func:`table_html`'s.

    Returns
    -------
    None
    """
    from boomrisk.io import atomic_path

    with atomic_path(path) as tmp:
        Path(tmp).write_text(table_html(frame, title, note))
