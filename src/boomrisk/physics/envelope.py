"""Design envelopes of DMF against nu: Figure 20 of Crocker & Hudson as data, and computed bounds.

An envelope file is a CSV with columns ``nu, dmf`` and optional ``#`` comment
lines (provenance) above the header. It is evaluated by linear interpolation
between its points and held constant beyond its first and last points, so a
table that starts at nu = 0 and ends on the 2.0 plateau covers every nu.

References
----------
.. [1] M. J. Crocker and R. R. Hudson, "Structural response to sonic booms",
   J. Sound Vib. 9(3), 454-468, 1969, section 8 and Figure 20.
.. [2] docs/sources.md, Figure 20 envelope (what the paper states, and the reconstruction).
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from boomrisk import __version__
from boomrisk.io import atomic_path

__all__ = [
    "Envelope",
    "EnvelopeError",
    "fig20_path",
    "load_envelope",
    "write_envelope",
    "FIG20",
    "fig20_single_effect_curves",
    "reconstruct_fig20",
    "computed_envelope",
]


class EnvelopeError(ValueError):
    """A malformed envelope file."""


def fig20_path() -> Path:
    """The Figure 20 reconstruction shipped with the package (found from the package, not the working directory).

    ``config/envelopes/crocker_hudson_1969_fig20.csv``, which scenarios name, is the same file
    (a test holds them byte-identical).

    Returns
    -------
    pathlib.Path
        Path of ``data/crocker_hudson_1969_fig20.csv`` inside the installed ``boomrisk`` package.
    """
    return Path(str(resources.files("boomrisk").joinpath("data/crocker_hudson_1969_fig20.csv")))


#: What the paper states about Figure 20 (section 8), and the cases it was drawn from.
FIG20 = {
    "peak_nu": 0.5,
    "peak_dmf": 2.5,
    "plateau_dmf": 2.0,
    "damping": 0.02,
    "single_effects": {"s = 2.2": {"s": 2.2}, "r = 0.5": {"r": 0.5}, "u = 0.2": {"u": 0.2}},
    "box": {"s": (1.6, 2.2), "r": (0.0, 0.5), "u": (0.0, 0.2)},
    "nu_max": 3.0,
}


@dataclass(frozen=True)
class Envelope:
    """A tabulated envelope DMF(nu), linear between points, constant beyond them."""

    nu: np.ndarray
    dmf: np.ndarray
    source: str = ""

    def __call__(self, nu):
        """Envelope value at ``nu`` (any shape). [-]"""
        return np.interp(np.asarray(nu, dtype=float), self.nu, self.dmf)


def load_envelope(path) -> Envelope:
    """Read and validate an envelope CSV (columns nu, dmf; '#' comment lines allowed).

    The file is read by :func:`boomrisk.io.read_csv`, the reader of every CSV input (UTF-8, a
    byte-order mark allowed, any line ends, blank lines skipped).

    Parameters
    ----------
    path : str or os.PathLike
        The envelope CSV.

    Returns
    -------
    Envelope
        ``nu`` and ``dmf`` as float arrays in file order (nu strictly increasing, >= 0 [-]; dmf
        finite, >= 0 and not all zero [-]) and ``source`` = ``str(path)``.

    Raises
    ------
    EnvelopeError
        Missing file (or a directory), not UTF-8, missing or unknown columns, a value that is
        not a number, fewer than two points, nu not strictly increasing or negative, dmf not
        finite and non-negative, or all zero.
    """
    from boomrisk.io import InputError, numeric_columns, read_csv

    path = Path(path)
    try:
        text = read_csv(path, "envelope file", comments=True)
        missing = sorted({"nu", "dmf"} - set(text.names))
        if missing:
            raise EnvelopeError(f"envelope {path} lacks column(s) {missing}; it needs 'nu' and 'dmf'")
        table = numeric_columns(text, ("nu", "dmf"), nullable=("nu", "dmf"))
    except InputError as exc:
        raise EnvelopeError(f"envelope {exc}" if str(exc).startswith(str(path)) else str(exc)) from None
    nu, values = table.columns["nu"], table.columns["dmf"]
    if nu.size < 2:
        raise EnvelopeError(f"envelope {path} needs at least two points, has {nu.size}")
    if not np.all(np.isfinite(nu)) or np.any(nu < 0):
        raise EnvelopeError(f"envelope {path}: nu must be finite and >= 0")
    if np.any(np.diff(nu) <= 0):
        k = int(np.argmax(np.diff(nu) <= 0))
        raise EnvelopeError(f"envelope {path}: nu must be strictly increasing (line {int(table.lines[k + 1])}: "
                            f"{nu[k + 1]:g} after {nu[k]:g})")
    if not np.all(np.isfinite(values)) or np.any(values < 0) or not np.any(values > 0):
        raise EnvelopeError(f"envelope {path}: dmf must be finite, non-negative and not all zero")
    return Envelope(nu, values, str(path))


def write_envelope(nu, values, path, header_lines) -> None:
    """Write an envelope CSV with ``#`` provenance lines, atomically.

    Parameters
    ----------
    nu, values : sequence of float
        The points' nu and DMF, written with four decimals. [-]
    path : str or os.PathLike
        The file to write (replaced atomically, :func:`boomrisk.io.atomic_path`).
    header_lines : iterable of str
        Provenance lines, each written as ``# <line>`` (``#`` alone for an empty one) above the
        ``nu,dmf`` header.

    Returns
    -------
    None
    """
    with atomic_path(path) as tmp:
        with open(tmp, "w") as f:
            for line in header_lines:
                f.write(f"# {line}\n" if line else "#\n")
            f.write("nu,dmf\n")
            for x, y in zip(nu, values):
                f.write(f"{x:.4f},{y:.4f}\n")


def fig20_single_effect_curves(nu, damping=FIG20["damping"]):
    """DMF of the single-effect cases Figure 20 was drawn from (s = 2.2, r = 0.5, u = 0.2).

    Crocker & Hudson 1969, section 8; each case is :func:`boomrisk.physics.response.dmf` with one
    effect set and the others at their defaults.

    Parameters
    ----------
    nu : array_like
        Non-dimensional frequencies f_d tau', a 1-D array, > 0. [-]
    damping : float, default ``FIG20["damping"]`` (0.02)
        Viscous damping ratio of the window. [-]

    Returns
    -------
    pandas.DataFrame
        Column ``nu`` and one column of total DMF [-] per case, ``s = 2.2``, ``r = 0.5`` and
        ``u = 0.2``; a row per value of ``nu``.
    """
    from boomrisk.physics.response import dmf

    out = {"nu": np.asarray(nu, float)}
    for label, kwargs in FIG20["single_effects"].items():
        out[label] = dmf(nu, damping=damping, **kwargs).total
    import pandas as pd

    return pd.DataFrame(out)


def reconstruct_fig20(knot_step=0.01, fine_step=0.0005):
    """A reproducible reconstruction of Figure 20 from what the paper states.

    The printed curve is not available in machine-readable form, so it is rebuilt
    from its stated properties (section 8 of the paper; docs/sources.md, Figure 20 envelope):

    * E0(nu): the upper envelope of the single-effect DMF curves it was drawn
      from (s = 2.2, r = 0.5, u = 0.2, each at damping 0.02), on a fine grid.
    * Rise, 0 <= nu <= 0.5: the larger of the running maximum of E0 and the
      straight line from (0, 0) to the stated peak (0.5, 2.5); non-decreasing.
    * Fall, 0.5 <= nu <= nu_p: the larger of the running maximum of E0 from the
      right and the straight line from (0.5, 2.5) to (nu_p, 2.0); non-increasing.
    * Plateau, nu >= nu_p: the stated asymptote 2.0 (also the exact high-nu DMF
      of a sharp shock of height p0). nu_p is the first knot beyond which E0 <= 2.0
      up to nu = 3: the single-effect curves allow the plateau from there on.

    It is tabulated on knots ``knot_step`` apart (sparser on the plateau); knots
    are raised where linear interpolation between them would dip below E0.

    Parameters
    ----------
    knot_step : float, default 0.01
        Spacing of the output knots up to nu_p (beyond it only 1.0, 1.5, 2.0, 2.5 and 3.0). [-]
    fine_step : float, default 0.0005
        Spacing of the fine nu grid on [0, 3] on which E0 is computed and enclosed. [-]

    Returns
    -------
    knots : ndarray
        nu of the table's points, increasing from 0 to 3. [-]
    values : ndarray
        The envelope DMF at the knots, rounded up to four decimals. [-]
    info : dict
        The numbers used: ``nu_plateau`` (nu_p), ``min_margin`` (smallest margin of the envelope
        over E0 on the fine grid), ``e0_max`` and ``e0_argmax`` (the peak of E0 and its nu), and
        ``knots`` (the number of knots).

    Raises
    ------
    ValueError
        The single-effect curves exceed the stated peak 2.5.
    """
    peak_nu, peak, plateau = FIG20["peak_nu"], FIG20["peak_dmf"], FIG20["plateau_dmf"]
    fine = np.round(np.arange(0.0, FIG20["nu_max"] + fine_step / 2, fine_step), 10)
    fine[0] = 1e-6  # nu must be positive for the solver; the DMF there is ~0
    curves = fig20_single_effect_curves(fine)
    e0 = curves.drop(columns="nu").to_numpy().max(axis=1)
    fine[0] = 0.0
    e0[0] = 0.0
    if e0.max() > peak:
        raise ValueError(f"single-effect curves reach {e0.max():.4f} > the stated peak {peak}")
    above = fine[e0 > plateau]
    nu_p = float(np.ceil((above.max() if above.size else peak_nu) / knot_step) * knot_step)
    nu_p = max(nu_p, peak_nu + knot_step)

    def shape(x):
        x = np.asarray(x, float)
        rise = np.maximum(np.interp(x, fine, np.maximum.accumulate(e0)), peak * x / peak_nu)
        from_right = np.maximum.accumulate(e0[::-1])[::-1]
        fall = np.maximum(np.interp(x, fine, from_right), peak + (plateau - peak) * (x - peak_nu) / (nu_p - peak_nu))
        return np.where(x <= peak_nu, np.minimum(rise, peak), np.where(x <= nu_p, np.minimum(fall, peak), plateau))

    knots = np.round(np.concatenate([np.arange(0.0, nu_p + knot_step / 2, knot_step),
                                     [1.0, 1.5, 2.0, 2.5, FIG20["nu_max"]]]), 6)
    knots = np.unique(knots[(knots <= nu_p + 1e-9) | (knots >= 1.0)])
    values = shape(knots)
    for _ in range(20):  # lift knots where linear interpolation dips below E0
        deficit = e0 - np.interp(fine, knots, values)
        if deficit.max() <= 0:
            break
        idx = np.searchsorted(knots, fine[deficit > 0], side="right")
        for k, d in zip(idx, deficit[deficit > 0]):
            values[max(k - 1, 0)] = max(values[max(k - 1, 0)], values[max(k - 1, 0)] + d)
            values[min(k, knots.size - 1)] = max(values[min(k, knots.size - 1)], values[min(k, knots.size - 1)] + d)
        rising = knots <= peak_nu
        values[rising] = np.minimum(np.maximum.accumulate(values[rising]), peak)
        falling = knots >= peak_nu
        values[falling] = np.minimum(np.maximum.accumulate(values[falling][::-1])[::-1], peak)
    values = np.ceil(np.round(values * 1e4, 6)) / 1e4  # 4 decimals, rounded up: still encloses
    margin = np.interp(fine, knots, values) - e0
    info = {"nu_plateau": nu_p, "min_margin": float(margin.min()), "e0_max": float(e0.max()),
            "e0_argmax": float(fine[e0.argmax()]), "knots": int(knots.size)}
    return knots, values, info


FIG20_HEADER = [
    "Crocker & Hudson (1969), J. Sound Vib. 9(3) 454-468, Figure 20: envelope of DMF against nu = f_d tau'.",
    "RECONSTRUCTION, not a digitisation: the printed curve is not available in machine-readable form.",
    "Rebuilt by boomrisk.physics.envelope.reconstruct_fig20 (regenerate: boomrisk envelope fig20 -o <this file>)",
    "from what the paper states (section 8): maximum 2.5 at nu = 0.5; 2.0 at high nu; drawn to cover",
    "s = 2.2, r = 0.5, u = 0.2 at window damping 0.02. It encloses those single-effect DMF curves on (0, 3],",
    "rises monotonically to the peak (the larger of their running maximum and the line from (0,0) to (0.5,2.5)),",
    "falls monotonically to 2.0 at nu_p (the first knot beyond which every single-effect curve stays <= 2.0),",
    "and is 2.0 from there on. Evaluated linearly between points and held constant beyond the last point.",
]


def computed_envelope(nu, box=None, damping=FIG20["damping"], levels=(5, 9, 17, 33), polish_starts=4):
    """The true upper bound of DMF over a parameter box, at each nu, with its convergence.

    Effects are combined (eq 16 and 23; docs/sources.md, Structural model; h = 1/2). At each nu the maximum is
    searched on tensor grids of ``levels`` points per axis (u = 0, the plain
    wave, included), then polished by a bounded Powell search from the best
    ``polish_starts`` grid points of the finest level.

    Parameters
    ----------
    nu : array_like
        Non-dimensional frequencies f_d tau', a 1-D array, > 0. [-]
    box : dict, optional
        ``s``, ``r`` and ``u``, each a (low, high) pair: the parameter box. Default (also when
        empty) ``FIG20["box"]``, the paper's (s in [1.6, 2.2], r in [0, 0.5], u in [0, 0.2]). [-]
    damping : float, default ``FIG20["damping"]`` (0.02)
        Viscous damping ratio of the window. [-]
    levels : sequence of int, default (5, 9, 17, 33)
        Points per axis of each tensor grid; the last is the one polished from.
    polish_starts : int, default 4
        How many of the last grid's best points start a Powell search.

    Returns
    -------
    DataFrame
        nu, one column ``grid_<m>`` per level, ``dmf`` (polished maximum) and the
        arg-max ``s, r, u``.
    """
    from scipy.optimize import minimize

    from boomrisk.physics.response import dmf

    box = box or FIG20["box"]
    nu = np.asarray(nu, float)
    names = ("s", "r", "u")
    out = {"nu": nu}
    for m in levels:
        axes = [np.linspace(*box[k], m) for k in names]
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)
        values = dmf(nu[:, None], s=grid[:, 0], r=grid[:, 1], u=grid[:, 2], damping=damping).total
        out[f"grid_{m}"] = values.max(axis=1)
    best = np.empty(nu.size)
    arg = np.empty((nu.size, 3))
    bounds = [box[k] for k in names]
    for i, x in enumerate(nu):
        order = np.argsort(values[i])[::-1][:polish_starts]
        best[i], arg[i] = values[i, order[0]], grid[order[0]]
        for start in grid[order]:
            res = minimize(lambda p: -float(dmf(x, s=p[0], r=p[1], u=p[2], damping=damping).total),
                           start, method="Powell", bounds=bounds, options={"xtol": 1e-6, "ftol": 1e-12})
            if -res.fun > best[i]:
                best[i], arg[i] = -res.fun, np.clip(res.x, [b[0] for b in bounds], [b[1] for b in bounds])
    out["dmf"] = best
    for j, k in enumerate(names):
        out[k] = arg[:, j]
    import pandas as pd

    return pd.DataFrame(out)


def fig20_header(info) -> list[str]:
    """Provenance lines for the reconstructed Figure 20 file."""
    return FIG20_HEADER + [
        f"Here nu_p = {info['nu_plateau']:.2f}; the single-effect curves peak at {info['e0_max']:.4f} "
        f"(nu = {info['e0_argmax']:.3f}); smallest margin over them {info['min_margin']:.4f}.",
        f"Generated by boomrisk {__version__}.",
    ]
