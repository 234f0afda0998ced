"""Range checks that name the parameter, the offending value and the allowed range: one predicate
(:func:`inside_range`) and one message shape for every layer (:func:`range_message`, a value outside its
range; :func:`reach_message`, what a distribution or a design can reach)."""

from __future__ import annotations

import numpy as np

__all__ = ["ParameterError", "check_range", "check_parameter", "describe_range", "outside_range", "interval_text",
           "inside_range", "range_message", "reach_message", "number_text", "PARAMETER_RANGES",
           "PARAMETER_DEFAULTS"]

#: Defaults of the signature and window parameters of :func:`boomrisk.dmf` (delay NaN: no second wave).
PARAMETER_DEFAULTS = {"s": 2.0, "r": 0.0, "u": 0.0, "h": 0.5, "delay": np.nan, "amp": 1.0, "damping": 0.0}

#: Allowed range of each parameter of :func:`boomrisk.dmf`: (low, high, low_open, high_open, allow_nan).
#:
#: The upper bounds lie far beyond any boom or window (s, r, amp of order 1, nu of order 10,
#: damping below 0.1) and are where the solver is verified against independent references
#: (tests/physics/test_response.py): beyond nu = 1e6 the phase omega_d t of a double carries less than
#: 1e-9 rad (at 1e19 none at all), beyond delay = 1e6 the delayed wave's breakpoints lose their
#: spacing to rounding, and above damping 0.99 the underdamped closed forms lose digits
#: (8e-9 at 0.999 against 2e-11 at 0.99). Small nu has no bound: nu -> 0 is the impulsive limit.
PARAMETER_RANGES = {
    "nu": (0.0, 1e6, True, False, False),
    "s": (1.0, 1e3, False, False, False),
    "r": (0.0, 1e3, False, False, False),
    "u": (0.0, 1.0, False, True, False),
    "h": (0.0, 1.0, False, False, False),
    "delay": (0.0, 1e6, False, False, True),
    "amp": (0.0, 1e3, False, False, False),
    "damping": (0.0, 0.99, False, False, False),
}


class ParameterError(ValueError):
    """A parameter outside its allowed range, or of the wrong kind."""


def describe_range(name) -> str:
    """The allowed range of a parameter of :data:`PARAMETER_RANGES` as text, e.g. ``[0, 0.99]``."""
    low, high, low_open, high_open, allow_nan = PARAMETER_RANGES[name]
    return interval_text(low, high, low_open, high_open) + (" or NaN" if allow_nan else "")


def number_text(number) -> str:
    """A number as a message shows it: short (1e+09, 2) where that is exact, else every digit (0.999999999)."""
    short = f"{number:g}"
    return short if float(short) == number else repr(number if isinstance(number, int) else float(number))


def inside_range(values, low=-np.inf, high=np.inf, low_open=False, high_open=False):
    """Whether each value lies in the interval (NaN never does): the one range predicate of the package.

    Parameters
    ----------
    values : float or array_like
        The values.
    low, high : float
        The interval's ends (infinite for none).
    low_open, high_open : bool
        Whether an end is excluded.

    Returns
    -------
    ndarray of bool
        True where the value is inside, with the shape of ``values`` (0-d for a scalar).
    """
    values = np.asarray(values, dtype=float)
    with np.errstate(invalid="ignore"):
        inside = (values > low if low_open else values >= low) & (values < high if high_open else values <= high)
    return inside


def range_message(name, value, low=-np.inf, high=np.inf, low_open=False, high_open=False, note="") -> str:
    """The one message of a value outside its range: ``name = value is outside the allowed range [low, high]``.

    Parameters
    ----------
    name : str
        What the value is (a dotted key, a column, an argument).
    value : float or str
        The value (a number, shown by :func:`number_text`, or its text as the input wrote it).
    low, high, low_open, high_open
        The allowed interval (:func:`interval_text`).
    note : str, optional
        Why, or what to do instead; after a semicolon.

    Returns
    -------
    str
        One line.
    """
    shown = value if isinstance(value, str) else number_text(value)
    return (f"{name} = {shown} is outside the allowed range {interval_text(low, high, low_open, high_open)}"
            + (f"; {note}" if note else ""))


def reach_message(name, reached, low=-np.inf, high=np.inf, low_open=False, high_open=False, note="") -> str:
    """The one message of an input whose values can reach beyond a range: ``name reaches x, outside ...``.

    For what a distribution, its bounds or a design can draw (a value that is not written anywhere, so it is
    named as reached rather than given).

    Parameters
    ----------
    name : str
        The input, or what is computed from it (``nu``, the median overpressure).
    reached : float or str
        The value it reaches beyond the range (computed, so shown to 6 significant digits), or its text.
    low, high, low_open, high_open
        The allowed interval (:func:`interval_text`).
    note : str, optional
        What to do (``add or narrow 'bounds'``); after a semicolon.

    Returns
    -------
    str
        One line.
    """
    shown = reached if isinstance(reached, str) else f"{reached:.6g}"
    return (f"{name} reaches {shown}, outside the allowed range {interval_text(low, high, low_open, high_open)}"
            + (f"; {note}" if note else ""))


def outside_range(name, values) -> np.ndarray:
    """Mask of the values outside the range of parameter ``name`` of :data:`PARAMETER_RANGES` (NaN counts as
    outside unless the parameter allows it): the rows a table reader names, where :func:`check_parameter`
    raises on the first."""
    low, high, low_open, high_open, allow_nan = PARAMETER_RANGES[name]
    values = np.asarray(values, dtype=float)
    return ~(inside_range(values, low, high, low_open, high_open) | (np.isnan(values) if allow_nan else False))


def check_parameter(name, values):
    """:func:`check_range` with the range of :data:`PARAMETER_RANGES` for ``name``."""
    low, high, low_open, high_open, allow_nan = PARAMETER_RANGES[name]
    return check_range(name, values, low, high, low_open=low_open, high_open=high_open, allow_nan=allow_nan)


def interval_text(low, high, low_open, high_open) -> str:
    """An interval as text, ``[low, high]`` with a round bracket at an open or infinite end (``(0, inf)``)."""
    left = "(" if low_open or low == -np.inf else "["
    right = ")" if high_open or high == np.inf else "]"
    fmt = lambda v: "inf" if v == np.inf else ("-inf" if v == -np.inf else number_text(v))  # noqa: E731
    return f"{left}{fmt(low)}, {fmt(high)}{right}"


def check_range(
    name,
    values,
    low=-np.inf,
    high=np.inf,
    *,
    low_open=False,
    high_open=False,
    allow_nan=False,
):
    """Raise :class:`ParameterError` unless every value lies in the interval.

    Non-finite values are refused (NaN only where ``allow_nan``), whatever the
    interval. Returns the values as a float array.
    """
    raw = np.asarray(values)
    if raw.dtype.kind not in "iuf":
        raise ParameterError(f"{name} must be real numbers (int or float), got {raw.dtype} values such as "
                             f"{raw.flat[0]!r}" if raw.size else f"{name} must be real numbers, got {raw.dtype}")
    arr = np.asarray(raw, dtype=float)  # no copy when already float64
    finite = np.isfinite(arr)
    bad = ~finite
    if allow_nan:
        bad &= ~np.isnan(arr)
    bad |= finite & ~inside_range(arr, low, high, low_open, high_open)
    if np.any(bad):
        first = arr[bad].flat[0]
        count = int(np.count_nonzero(bad))
        extra = f" ({count} values outside)" if count > 1 else ""
        nan_note = ", or NaN" if allow_nan else ""
        raise ParameterError(range_message(name, float(first), low, high, low_open, high_open) + nan_note + extra)
    return arr
