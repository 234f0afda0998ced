"""Command line: ``boomrisk dmf``, ``boomrisk spectrum`` and the workflow steps.

Every command validates its input before writing anything, writes its outputs
atomically, and exits with status 2 and a one-line message on bad input.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np
import pandas as pd

from boomrisk import __version__
from boomrisk.io import read_table, write_table
from boomrisk.response import PARAMETER_RANGES, dmf

__all__ = ["main"]

#: Default value of each signature/window column of ``boomrisk dmf`` (``nu`` has none).
COLUMN_DEFAULTS = {"s": 2.0, "r": 0.0, "u": 0.0, "h": 0.5, "delay": np.nan, "amp": 1.0, "damping": 0.0}


class CommandError(Exception):
    """Bad input to a command: reported on one line, exit status 2."""


def dmf_table(frame: pd.DataFrame, source: str = "input") -> pd.DataFrame:
    """The rows of ``frame`` with ``dmf_forced, dmf_free, dmf`` appended.

    Columns may be any of ``s, r, u, h, delay, amp, damping, nu``; ``nu`` is
    required, the others default to :data:`COLUMN_DEFAULTS`; an empty ``delay``
    means no second wave.
    """
    unknown = [c for c in frame.columns if c not in PARAMETER_RANGES]
    if unknown:
        raise CommandError(
            f"unknown column {unknown[0]!r} in {source}; allowed columns: {', '.join(PARAMETER_RANGES)}"
        )
    if "nu" not in frame.columns:
        raise CommandError(f"column 'nu' is required in {source}")
    kwargs = {}
    for name, default in COLUMN_DEFAULTS.items():
        if name in frame.columns:
            column = pd.to_numeric(frame[name], errors="coerce")
            bad = column.isna() & frame[name].notna()
            if bad.any():
                raise CommandError(f"column {name!r} has a non-numeric value {frame[name][bad].iloc[0]!r}")
            if name != "delay" and column.isna().any():
                raise CommandError(f"column {name!r} has an empty value (row {int(column.isna().idxmax())})")
            kwargs[name] = column.to_numpy(dtype=float)
    nu = pd.to_numeric(frame["nu"], errors="coerce")
    if nu.isna().any():
        raise CommandError(f"column 'nu' has an empty or non-numeric value (row {int(nu.isna().idxmax())})")
    result = dmf(nu.to_numpy(dtype=float), **kwargs)
    out = frame.copy()
    out["dmf_forced"] = result.forced
    out["dmf_free"] = result.free
    out["dmf"] = result.total
    return out


def _cmd_dmf(args):
    frame = read_table(args.input)
    out = dmf_table(frame, source=args.input)
    write_table(out, args.output)
    print(f"wrote {len(out)} rows to {args.output}")


def _signature_args(parser):
    for name, default in COLUMN_DEFAULTS.items():
        low, high, low_open, high_open, allow_nan = PARAMETER_RANGES[name]
        left = "(" if low_open else "["
        right = ")" if high_open or high == np.inf else "]"
        parser.add_argument(
            f"--{name}", type=float, default=default,
            help=f"{name}, in {left}{low:g}, {high:g}{right}{' or nan' if allow_nan else ''} (default {default:g})",
        )


def _cmd_spectrum(args):
    if args.num < 2:
        raise CommandError(f"--num = {args.num} must be at least 2")
    grid = np.geomspace if args.log else np.linspace
    if not (0 < args.nu_min < args.nu_max):
        raise CommandError(f"need 0 < --nu-min < --nu-max (got {args.nu_min:g}, {args.nu_max:g})")
    nu = grid(args.nu_min, args.nu_max, args.num)
    params = {name: getattr(args, name) for name in COLUMN_DEFAULTS}
    result = dmf(nu, extremes=True, **params)
    table = pd.DataFrame(
        {
            "nu": nu,
            "forced_max": result.forced_max,
            "forced_min": result.forced_min,
            "dmf_forced": result.forced,
            "dmf_free": result.free,
            "dmf": result.total,
        }
    )
    if args.plot:
        from boomrisk.plots import plot_spectrum

        plot_spectrum(table, params, args.plot)
    if args.output:
        write_table(table, args.output)
        print(f"wrote {len(table)} rows to {args.output}")
    else:
        sys.stdout.write(table.to_csv(index=False, float_format="%.10g"))
    i = int(np.argmax(table["dmf"]))
    print(f"# max DMF {table['dmf'][i]:.6f} at nu = {nu[i]:.5g}", file=sys.stderr)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="boomrisk",
        description="Exact dynamic magnification factors of windows under sonic booms, and risk studies.",
    )
    parser.add_argument("--version", action="version", version=f"boomrisk {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("dmf", help="append dmf_forced, dmf_free, dmf to a table of cases")
    p.add_argument("input", help="CSV or Parquet table with columns among s, r, u, h, delay, amp, damping, nu")
    p.add_argument("-o", "--output", required=True, help="output table (.csv or .parquet)")
    p.set_defaults(func=_cmd_dmf)

    p = sub.add_parser("spectrum", help="one DMF curve over a range of nu = f_d tau'")
    _signature_args(p)
    p.add_argument("--nu-min", type=float, default=0.05)
    p.add_argument("--nu-max", type=float, default=3.0)
    p.add_argument("--num", type=int, default=600, help="number of nu points")
    p.add_argument("--log", action="store_true", help="logarithmic nu grid")
    p.add_argument("-o", "--output", help="write the curve to this table instead of stdout")
    p.add_argument("--plot", help="save a figure of the curve (.png, .svg or .pdf)")
    p.set_defaults(func=_cmd_spectrum)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        args.func(args)
    except (CommandError, ValueError, FileNotFoundError, OSError) as exc:
        print(f"boomrisk: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
