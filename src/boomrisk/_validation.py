"""Range checks that name the parameter, the offending value and the allowed range."""

from __future__ import annotations

import numpy as np

__all__ = ["ParameterError", "check_range", "PARAMETER_RANGES", "PARAMETER_DEFAULTS"]

#: Defaults of the signature and window parameters of :func:`boomrisk.dmf` (delay NaN: no second wave).
PARAMETER_DEFAULTS = {"s": 2.0, "r": 0.0, "u": 0.0, "h": 0.5, "delay": np.nan, "amp": 1.0, "damping": 0.0}

#: Allowed range of each parameter of :func:`boomrisk.dmf`: (low, high, low_open, high_open, allow_nan).
PARAMETER_RANGES = {
    "nu": (0.0, np.inf, True, False, False),
    "s": (1.0, np.inf, False, False, False),
    "r": (0.0, np.inf, False, False, False),
    "u": (0.0, 1.0, False, True, False),
    "h": (0.0, 1.0, False, False, False),
    "delay": (0.0, np.inf, False, False, True),
    "amp": (0.0, np.inf, False, False, False),
    "damping": (0.0, 1.0, False, True, False),
}


class ParameterError(ValueError):
    """A parameter outside its allowed range, or of the wrong kind."""


def _interval(low, high, low_open, high_open) -> str:
    left = "(" if low_open or low == -np.inf else "["
    right = ")" if high_open or high == np.inf else "]"
    fmt = lambda v: "inf" if v == np.inf else ("-inf" if v == -np.inf else f"{v:g}")  # noqa: E731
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
    try:
        arr = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be numeric, got {values!r}") from None
    finite = np.isfinite(arr)
    bad = ~finite
    if allow_nan:
        bad &= ~np.isnan(arr)
    inside = finite & (arr > low if low_open else arr >= low) & (arr < high if high_open else arr <= high)
    bad |= finite & ~inside
    if np.any(bad):
        first = arr[bad].flat[0]
        count = int(np.count_nonzero(bad))
        extra = f" ({count} values outside)" if count > 1 else ""
        nan_note = ", or NaN" if allow_nan else ""
        raise ParameterError(
            f"{name} = {first:g} is outside the allowed range "
            f"{_interval(low, high, low_open, high_open)}{nan_note}{extra}"
        )
    return arr
