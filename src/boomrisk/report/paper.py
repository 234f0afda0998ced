"""Reproduction of Crocker & Hudson (1969): their figures as computed curves, and a checks table.

:func:`reproduce` writes ``figures/*.png`` (and ``.svg``), ``checks.csv`` (every
number the paper states that can be recomputed: the paper's value, ours, the
difference and the tolerance it is held to; ``checks.html``, the same at three significant
figures, is the report's table) and ``computed_envelope.csv``
(the true upper bound of DMF over the paper's own parameter box).

References
----------
.. [1] M. J. Crocker and R. R. Hudson, "Structural response to sonic booms",
   J. Sound Vib. 9(3), 454-468, 1969.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from scipy.optimize import brentq, minimize_scalar

from boomrisk.io import write_table
from boomrisk.physics.envelope import FIG20, computed_envelope, fig20_path, fig20_single_effect_curves, load_envelope
from boomrisk.physics.response import dmf, dmf_signature, response_history
from boomrisk.physics.signatures import n_wave, sine_pulse

__all__ = ["FIGURES", "spectrum", "checks_table", "reproduce", "compute_bound", "shipped_bound", "check_bound",
           "StaleBoundError"]


#: The paper's parameter studies: figure label -> list of (panel label, dmf keyword arguments).
FIGURES = {
    "fig03-06_asymmetry": ("Figures 3-6: asymmetry s (undamped)",
                           [(f"s = {s}", {"s": s}) for s in (1.6, 2.0, 2.2, 2.5)]),
    "fig07-10_rise_time": ("Figures 7-10: rise time r (undamped, s = 2)",
                           [(f"r = {r}", {"r": r}) for r in (0.25, 0.5, 1.0)]),
    "fig12-15_damping": ("Figures 12-15: damping (s = 2)",
                         [(f"damping = {d}", {"damping": d}) for d in (0.01, 0.02, 0.05, 0.1)]),
    "fig16-19_spikes": ("Figures 16-19: reflection spikes u (undamped, s = 2, h = 0.5)",
                        [(f"u = {u}", {"u": u}) for u in (0.1, 0.2, 0.3)]),
    "section7_two_waves": ("Section 7: two equal N waves (undamped, s = 2), delay in tau",
                           [(f"delay = {d}", {"delay": d, "amp": 1.0}) for d in (0.5, 1.0, 2.0, 4.0)]),
}


def spectrum(nu, **kwargs) -> pd.DataFrame:
    """The paper's three curves (and the overall DMF) against nu for one signature."""
    res = dmf(nu, extremes=True, **kwargs)
    return pd.DataFrame({"nu": nu, "forced_max": res.forced_max, "forced_min": res.forced_min,
                         "dmf_free": res.free, "dmf": res.total})


def _null_positions(count=3):
    """Roots of tan(Omega) = Omega (free-motion nulls of the symmetric wave), as nu = Omega / 2 pi."""
    return np.array([brentq(lambda x: np.tan(x) - x, (k + 0.5) * np.pi - 1.2, (k + 0.5) * np.pi - 1e-9)
                     for k in range(1, count + 1)]) / (2 * np.pi)


def _argmax(fn, lo, hi):
    res = minimize_scalar(lambda x: -fn(x), bounds=(lo, hi), method="bounded", options={"xatol": 1e-7})
    return float(res.x), float(-res.fun)


def _grid_argmax(fn, lo, hi, n=2001):
    """Global maximum on [lo, hi]: the best of a fine grid, then polished in its neighbourhood."""
    x = np.linspace(lo, hi, n)
    k = int(np.argmax(fn(x)))
    h = (hi - lo) / (n - 1)
    return _argmax(lambda v: float(fn(np.array([v]))[0]), max(lo, x[k] - h), min(hi, x[k] + h))


def checks_table(envelope_path=None, computed=None) -> pd.DataFrame:
    """Every number the paper states that can be recomputed, against ours.

    ``kind`` is ``check`` (ours must agree within ``tolerance``) or ``finding``
    (a number of ours the paper did not compute, shown beside the one it states).
    ``envelope_path`` defaults to the packaged reconstruction (:func:`boomrisk.physics.envelope.fig20_path`).
    """
    envelope_path = fig20_path() if envelope_path is None else envelope_path
    rows = []

    def add(check, paper, ours, tolerance, source, kind="check", at_least=False):
        """``at_least``: ours must not fall below the paper's value (tolerance then unused)."""
        diff = ours - paper
        agrees = (diff >= 0 if at_least else abs(diff) <= tolerance) if kind == "check" else None
        rows.append({"check": check, "paper": paper, "ours": ours, "difference": diff, "tolerance": tolerance,
                     "agrees": None if agrees is None else bool(agrees), "kind": kind, "source": source})

    for nu in (0.25, 0.5, 1.0):
        om = 2 * np.pi * nu
        add(f"eq 12 greatest forced maximum, s = 2, Omega = {om:.4f}", 2 * (1 - np.arctan(om) / om),
            float(dmf(nu, extremes=True).forced_max), 1e-10, "eq 10, 12 (closed form)")
    for nu in (0.6, 1.2, 2.3):
        om = 2 * np.pi * nu
        n = np.floor(2.0 * om / (2 * np.pi))
        add(f"eq 13 greatest forced minimum, s = 2, Omega = {om:.4f} (n = {n:g})", 2 * np.pi * n / om,
            float(dmf(nu, extremes=True).forced_min), 1e-10, "eq 11, 13 (closed form)")
    exact = _null_positions()
    for k, root in enumerate(exact, start=1):
        found, _ = _argmax(lambda x: -float(dmf(x).free) ** 2, root - 0.02, root + 0.02)
        add(f"free-motion null {k}, s = 2: nu where tan(Omega) = Omega", root, found, 1e-5,
            "section 3.5 (exact condition)")
        add(f"free-motion null {k}: the paper's approximation (2n + 1)/4", (2 * k + 1) / 4, found, 0.04,
            "section 3.5, p.458 ('progressively better as n increases')")
        add(f"free motion at null {k} (at the exact root)", 0.0, float(dmf(root).free), 1e-9, "section 3.5")
    r1 = lambda x: dmf(x, r=1.0).total  # noqa: E731
    nu_r1, peak_r1 = _grid_argmax(r1, 0.3, 1.0)
    add("r = 1.0: greatest DMF (Figure 9)", 2.68, peak_r1, 0.015, "section 4, p.460 (read off a figure, 3 digits)")
    add("r = 1.0: nu of the greatest DMF", 0.55, nu_r1, 0.05, "section 4: 'at f tau' ~ 0.5' (Figure 9: 0.5-0.6)")
    pulse = sine_pulse()
    sine = lambda x: dmf_signature(pulse, x).total  # noqa: E731
    nu_sine, peak_sine = _grid_argmax(sine, 0.3, 0.9, 1201)
    add("full-cycle sine pulse: greatest DMF", 3.25, peak_sine, 0.01, "section 4 (Jacobsen & Ayre)")
    add("full-cycle sine pulse: f T at the greatest DMF", 0.5, nu_sine, 0.1, "section 4: 'at f T ~ 0.5'")
    add("ratio of greatest DMFs, sine pulse : N wave r = 1", 1.22, peak_sine / peak_r1, 0.005, "section 4")
    impulse = (pulse.impulse() / pulse.positive_duration) / (n_wave(r=1.0).impulse() / n_wave(r=1.0).positive_duration)
    add("ratio of positive impulses, sine pulse : N wave r = 1", 1.27, impulse, 0.005, "section 4")
    for label, phase, expected in (("B = 2 at omega delay = 2 pi", 2 * np.pi, 2.0), ("B = 0 at omega delay = pi", np.pi, 0.0),
                                   ("B = 2 at omega delay = 0", 0.0, 2.0)):
        nu = 0.8
        delay = phase / (2 * np.pi * nu)
        ratio = float(dmf(nu, s=2.2, delay=delay).free / dmf(nu, s=2.2).free)
        add(f"two waves, A = 1, s = 2.2: free-motion factor {label}", expected, ratio, 1e-9, "section 7, eq 30")
    env = load_envelope(envelope_path)
    add("Figure 20 reconstruction: maximum", FIG20["peak_dmf"], float(env.dmf.max()), 0.0, "section 8, p.467")
    add("Figure 20 reconstruction: nu of the maximum", FIG20["peak_nu"], float(env.nu[env.dmf.argmax()]), 0.0,
        "section 8, p.467")
    add("Figure 20 reconstruction: value at high nu (nu = 3 and beyond)", FIG20["plateau_dmf"], float(env(10.0)), 0.0,
        "section 8, p.467")
    nu = np.linspace(0.001, FIG20["nu_max"], 3001)
    curves = fig20_single_effect_curves(nu).drop(columns="nu").to_numpy().max(axis=1)
    add("Figure 20 reconstruction encloses s = 2.2, r = 0.5, u = 0.2 at damping 0.02 (least margin)", 0.0,
        float((env(nu) - curves).min()), np.nan,
        "section 8; docs/sources.md, Figure 20 envelope (margin must be >= 0)", at_least=True)
    if computed is not None:
        at = computed.iloc[int(np.argmin(np.abs(computed["nu"] - FIG20["peak_nu"])))]
        add(f"computed envelope at nu = {at['nu']:.3f} (s, r, u combined, damping 0.02)", FIG20["peak_dmf"],
            float(at["dmf"]), np.nan, "beyond the paper: the true bound over its own box", kind="finding")
        worst = computed.iloc[int(np.argmax(computed["dmf"] - env(computed["nu"])))]
        add(f"largest excess of the computed envelope over Figure 20 (at nu = {worst['nu']:.3f})",
            float(env(worst["nu"])), float(worst["dmf"]), np.nan, "beyond the paper", kind="finding")
    return pd.DataFrame(rows)


#: The parameter studies' figures at report width (about 1,100 px at the PNGs' 100 dpi): panels in rows of at most
#: three (two for four panels), so that their text is read at its size, not shrunk to a few pixels as one row of
#: five 4-inch panels was.
PANEL_WIDTH_IN, PANEL_HEIGHT_IN = 3.7, 3.1


def panel_grid(count: int) -> tuple[int, int]:
    """(rows, columns) of a parameter-study figure of ``count`` panels: rows of three, or of two up to four panels.

    Parameters
    ----------
    count : int
        The panels (each signature of a study, and the comparison).

    Returns
    -------
    tuple of int
        Rows and columns; ``rows * columns`` is at least ``count`` (a spare cell holds the curves' legend).
    """
    columns = min(count, 2 if count <= 4 else 3)
    return -(-count // columns), columns


def _plot_study(key, nu, figures_dir):
    import matplotlib.pyplot as plt

    from boomrisk.report.plots import NU_SHORT, plot_spectrum, save_figure

    title, panels = FIGURES[key]
    rows, columns = panel_grid(len(panels) + 1)
    fig, axes = plt.subplots(rows, columns, figsize=(PANEL_WIDTH_IN * columns, PANEL_HEIGHT_IN * rows + 0.6),
                             squeeze=False, layout="constrained")
    cells = list(axes.flat)
    for ax, (label, kwargs) in zip(cells, panels):
        plot_spectrum(spectrum(nu, **kwargs), kwargs, None, title=label, ax=ax, xlabel=NU_SHORT)
        ax.get_legend().remove()  # one legend of the three curves for the figure (below)
        ax.title.set_fontsize(10)
    ax = cells[len(panels)]
    for label, kwargs in panels:
        ax.plot(nu, dmf(nu, **kwargs).total, label=label, lw=1.2)
    ax.set_title("comparison: overall DMF", fontsize=10)
    ax.set_xlim(0, nu.max())
    ax.set_xlabel(NU_SHORT)
    ax.set_ylabel("dynamic magnification factor")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    handles, labels = cells[0].get_legend_handles_labels()
    spare = cells[len(panels) + 1:]
    if spare:  # the curves' legend in the first spare cell, the others left blank
        for blank in spare:
            blank.axis("off")
        spare[0].legend(handles, labels, loc="center", fontsize=9, title="each signature's panel")
    else:
        fig.legend(handles, labels, loc="outside lower center", ncols=len(labels), fontsize=9)
    fig.suptitle(title, fontsize=12)
    save_figure(fig, figures_dir / f"{key}.png", formats=("svg",))


def _plot_time_history(figures_dir):
    import matplotlib.pyplot as plt

    from boomrisk.report.plots import save_figure

    sig = n_wave(2.0)
    t = np.linspace(-0.2, 6.0, 3000)
    x = response_history(sig, 2.0, 0.1, t)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 5), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    top.plot(t, x, color="C0")
    top.axhline(0, color="0.6", lw=0.5)
    top.axvline(sig.end_time, color="0.5", ls=":", lw=1)
    top.text(sig.end_time + 0.05, x.max() * 0.9, "end of load: free motion", fontsize=8)
    top.set_ylabel("X = x / x_s")
    top.set_title("Figure 11: response of the damped system (damping 0.1, Q = 5) to the symmetric N wave, "
                  "f_d tau = 2.0", fontsize=9)
    sig.plot(ax=bottom, color="k")
    bottom.set_xlabel("time t / tau")
    fig.tight_layout()
    save_figure(fig, figures_dir / "fig11_time_history.png", formats=("svg",))


def _plot_two_wave_factor(figures_dir):
    import matplotlib.pyplot as plt

    from boomrisk.report.plots import save_figure

    nu = 0.8
    phase = np.linspace(0, 4 * np.pi, 400)
    fig, ax = plt.subplots(figsize=(7, 3.8))
    for amp in (0.5, 1.0):
        delay = phase / (2 * np.pi * nu)
        ratio = dmf(nu, s=2.2, delay=delay, amp=amp).free / dmf(nu, s=2.2).free
        ax.plot(phase / np.pi, ratio, lw=2, label=f"computed, A = {amp}")
        ax.plot(phase / np.pi, np.sqrt(1 + amp**2 + 2 * amp * np.cos(phase)), "k--", lw=0.8,
                label="B = sqrt(1 + A^2 + 2A cos(omega delay))" if amp == 1.0 else None)
    ax.set_xlabel("omega * delay / pi")
    ax.set_ylabel("free motion: two waves / one wave")
    ax.set_title("Section 7: free-motion factor of a repeated wave (s = 2.2, undamped, nu = 0.8)", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save_figure(fig, figures_dir / "section7_free_factor.png", formats=("svg",))


def _plot_sine_pulse(nu, figures_dir):
    import matplotlib.pyplot as plt

    from boomrisk.report.plots import save_figure

    fig, ax = plt.subplots(figsize=(7, 3.8))
    ax.plot(nu, dmf_signature(sine_pulse(), nu).total, label="full-cycle sine pulse (f T, T its positive half)")
    ax.plot(nu, dmf(nu, r=1.0).total, label="N wave, r = 1.0 (f tau')")
    ax.axhline(3.25, color="C0", ls=":", lw=0.8)
    ax.axhline(2.68, color="C1", ls=":", lw=0.8)
    ax.set_xlabel("non-dimensional frequency (f x positive-phase duration)")
    ax.set_ylabel("DMF")
    ax.set_title("Section 4: sine pulse (paper: max 3.25) against the r = 1 N wave (paper: 2.68)", fontsize=9)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save_figure(fig, figures_dir / "section4_sine_pulse.png", formats=("svg",))


def _plot_fig20(nu, computed, envelope, figures_dir):
    import matplotlib.pyplot as plt

    from boomrisk.report.plots import save_figure

    fig, (ax, conv) = plt.subplots(1, 2, figsize=(12, 4.4), gridspec_kw={"width_ratios": [2, 1]})
    curves = fig20_single_effect_curves(nu)
    for column in curves.columns[1:]:
        ax.plot(nu, curves[column], lw=0.9, label=f"{column}, damping 0.02")
    ax.plot(envelope.nu, envelope.dmf, "k", lw=2, label="Figure 20 (reconstruction)")
    ax.plot(computed["nu"], computed["dmf"], color="C3", lw=1.6, label="computed bound over the box (combined)")
    over = computed["dmf"] > envelope(computed["nu"])
    ax.fill_between(computed["nu"], envelope(computed["nu"]), computed["dmf"], where=over, color="C3", alpha=0.25,
                    label="where Figure 20 falls short")
    ax.set_xlim(0, FIG20["nu_max"])
    ax.set_ylim(0, 3)
    ax.set_xlabel("nu = f_d tau'")
    ax.set_ylabel("DMF")
    ax.set_title("Figure 20: envelope for s <= 2.2, r <= 0.5, u <= 0.2, damping 0.02", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    levels = [c for c in computed.columns if c.startswith("grid_")]
    m = [int(c.split("_")[1]) for c in levels]
    gap = [float((computed["dmf"] - computed[c]).max()) for c in levels]
    conv.semilogy(m, np.maximum(gap, 1e-16), "o-")
    conv.set_xlabel("grid points per axis (s, r, u)")
    conv.set_ylabel("max over nu of (polished - grid)")
    conv.set_title("convergence of the computed bound", fontsize=9)
    conv.grid(alpha=0.3, which="both")
    fig.tight_layout()
    save_figure(fig, figures_dir / "fig20_envelope.png", formats=("svg",))


#: Steps of :func:`reproduce`, for progress reporting.
STEPS = len(FIGURES) + 6

#: The search that computes the true bound over the paper's box (:func:`boomrisk.physics.envelope.computed_envelope`):
#: the nu grid (start, stop, points), the grid levels per axis and the Powell starts; the coarse one for ``quick``.
BOUND_SEARCH = {"nu": (0.02, FIG20["nu_max"], 150), "levels": (5, 9, 17, 33), "polish_starts": 4}
QUICK_BOUND_SEARCH = {"nu": (0.02, FIG20["nu_max"], 10), "levels": (3, 5), "polish_starts": 1}
#: The code that computes the bound: :func:`boomrisk.physics.envelope.computed_envelope` and the solver's modules;
#: their text and the search enter the shipped result's hash.
BOUND_CODE = ("physics/envelope.py:computed_envelope", "physics/response.py", "physics/signatures.py")
#: The shipped bound (package data) and its record: the hash of the code and search that made it.
SHIPPED_BOUND = "data/computed_envelope.csv"
SHIPPED_BOUND_RECORD = "data/computed_envelope.json"
#: The largest difference a recomputation may show against the shipped bound, in DMF (the maxima are found by a
#: bounded Powell search to ftol 1e-12; a different CPU's rounding moves them in the last digits only).
BOUND_TOLERANCE = 1e-9


class StaleBoundError(RuntimeError):
    """The shipped computed envelope is not the one the current code and search would compute."""


def bound_inputs_sha256(search=None) -> str:
    """SHA-256 of what the computed bound depends on: the text of :data:`BOUND_CODE` (a whole module, or one
    function of it), the search, the box and the damping (docs/sources.md, Figure 20 envelope; Figure 20's box,
    :data:`boomrisk.physics.envelope.FIG20`)."""
    import hashlib
    import inspect
    import json

    root = Path(__file__).resolve().parents[1]
    digest = hashlib.sha256()
    for name in BOUND_CODE:
        path, _, function = name.partition(":")
        text = (root / path).read_text()
        if function:
            module = __import__("boomrisk." + path[:-3].replace("/", "."), fromlist=[function])
            text = inspect.getsource(getattr(module, function))
        digest.update(name.encode() + b"\0" + text.encode() + b"\0")
    settings = {"search": search or BOUND_SEARCH, "box": FIG20["box"], "damping": FIG20["damping"]}
    digest.update(json.dumps(settings, sort_keys=True).encode())
    return digest.hexdigest()


def compute_bound(search=None) -> pd.DataFrame:
    """The true upper bound of DMF over Figure 20's box, searched afresh (about a minute on one core)."""
    search = search or BOUND_SEARCH
    grid = np.linspace(*search["nu"][:2], search["nu"][2])
    return computed_envelope(grid, levels=search["levels"], polish_starts=search["polish_starts"])


def shipped_bound() -> tuple[pd.DataFrame | None, str]:
    """The bound shipped with the package, or None with the reason it cannot serve (missing, or made by other code
    or another search than the current ones: its recorded hash differs from :func:`bound_inputs_sha256`)."""
    import json

    root = Path(__file__).resolve().parents[1]
    table, record = root / SHIPPED_BOUND, root / SHIPPED_BOUND_RECORD
    if not (table.is_file() and record.is_file()):
        return None, f"{SHIPPED_BOUND} is not in the package"
    recorded = json.loads(record.read_text())["inputs_sha256"]
    current = bound_inputs_sha256()
    if recorded != current:
        return None, (f"{SHIPPED_BOUND} was made by other code or another search (inputs hash {recorded[:12]}, "
                      f"current {current[:12]}); run 'make paper-data'")
    return pd.read_csv(table), f"shipped with the package (inputs hash {current[:12]})"


def check_bound(computed: pd.DataFrame, shipped: pd.DataFrame) -> float:
    """The largest difference of every DMF column of a recomputed bound from the shipped one; raises
    :class:`StaleBoundError` above :data:`BOUND_TOLERANCE` or where the grids differ."""
    columns = [c for c in shipped.columns if c == "dmf" or c.startswith("grid_")]
    if list(computed.columns) != list(shipped.columns) or len(computed) != len(shipped) \
            or not np.array_equal(computed["nu"].to_numpy(), shipped["nu"].to_numpy()):
        raise StaleBoundError(f"the recomputed bound's grid differs from {SHIPPED_BOUND}'s; run 'make paper-data'")
    worst = float(np.max(np.abs(computed[columns].to_numpy() - shipped[columns].to_numpy())))
    if worst > BOUND_TOLERANCE:
        raise StaleBoundError(f"the recomputed bound differs from {SHIPPED_BOUND} by up to {worst:.3g} in DMF "
                              f"(allowed {BOUND_TOLERANCE:g}); run 'make paper-data' if the change is intended")
    return worst


def write_shipped_bound(computed: pd.DataFrame) -> Path:
    """Write ``computed`` as the package's shipped bound with its record (hash of code and search, versions)."""

    import numpy
    import scipy

    from boomrisk import __version__
    from boomrisk.io import write_json

    root = Path(__file__).resolve().parents[1]
    write_table(computed, root / SHIPPED_BOUND)
    write_json({"inputs_sha256": bound_inputs_sha256(), "code": list(BOUND_CODE), "search": BOUND_SEARCH,
                "boomrisk_version": __version__, "numpy_version": numpy.__version__,
                "scipy_version": scipy.__version__}, root / SHIPPED_BOUND_RECORD)
    return root / SHIPPED_BOUND


def reproduce(out_dir, quick=False, envelope_path=None, progress=None, recompute=False) -> pd.DataFrame:
    """Write the paper reproduction to ``out_dir``; returns the checks table.

    The computed bound over the paper's box (the costly search, :func:`compute_bound`) is read from the
    package's shipped copy when its recorded hash matches the current code and search
    (:func:`shipped_bound`), and searched afresh otherwise; ``recompute`` searches it afresh always and
    checks it against the shipped copy (:func:`check_bound`, raising :class:`StaleBoundError`). Which
    of the two was used is written to ``computed_envelope.json``.

    All outputs appear together at the end, or none (the envelope is read first).
    ``progress``, if given, is called with a label after each of the :data:`STEPS` steps.
    """
    from boomrisk.io import all_or_nothing

    envelope = load_envelope(fig20_path() if envelope_path is None else envelope_path)
    with all_or_nothing():
        from boomrisk.report.plots import styled

        return styled(_reproduce)(Path(out_dir), quick, envelope, progress or (lambda label: None), recompute)


def _bound(quick, recompute):
    """The computed bound and how it was obtained (a sentence for the record)."""
    if quick:
        return compute_bound(QUICK_BOUND_SEARCH), "searched afresh on the quick (coarse) grids"
    shipped, reason = shipped_bound()
    if shipped is not None and not recompute:
        return shipped, reason + "; 'make paper' searches it afresh and checks it equal"
    computed = compute_bound()
    if shipped is None:
        return computed, f"searched afresh ({reason})"
    worst = check_bound(computed, shipped)
    return computed, f"searched afresh and checked against the shipped copy (largest difference {worst:.3g} in DMF)"


def _reproduce(out_dir, quick, envelope, progress, recompute=False):
    from boomrisk.report.tables import html_beside, write_html_table

    figures_dir = out_dir / "figures"
    nu = np.linspace(0.005, 2.5, 80 if quick else 600)
    for key in FIGURES:
        _plot_study(key, nu, figures_dir)
        progress(key)
    _plot_time_history(figures_dir)
    progress("time history")
    _plot_two_wave_factor(figures_dir)
    progress("two waves")
    _plot_sine_pulse(np.linspace(0.02, 2.0, 60 if quick else 500), figures_dir)
    progress("sine pulse")
    computed, origin = _bound(quick, recompute)
    write_table(computed, out_dir / "computed_envelope.csv")
    from boomrisk.io import write_json

    write_json({"origin": origin, "inputs_sha256": bound_inputs_sha256(QUICK_BOUND_SEARCH if quick else None)},
               out_dir / "computed_envelope.json")
    progress("computed envelope")
    _plot_fig20(np.linspace(0.005, FIG20["nu_max"], 80 if quick else 600), computed, envelope, figures_dir)
    progress("Figure 20")
    checks = checks_table(envelope.source, computed)
    write_table(checks, out_dir / "checks.csv")
    write_html_table(checks, html_beside(out_dir / "checks.csv"), "The paper's checks: every number it states, against ours",
                     note="Crocker & Hudson (1969), the value it states, ours and the tolerance; full precision: "
                          "checks.csv.")
    progress("checks")
    return checks[checks["kind"] == "check"].assign(agrees=lambda t: t["agrees"].astype(bool))
