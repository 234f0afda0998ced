"""Figures: DMF spectra, paper reproductions and risk-study plots (matplotlib, Agg)."""

from __future__ import annotations

import functools
import io
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from boomrisk.constants import PSF_PA  # noqa: E402
from boomrisk.io import atomic_path  # noqa: E402

__all__ = ["save_figure", "plot_spectrum", "NU_LABEL"]

NU_LABEL = r"$\nu = f_d\,\tau'$  (damped natural frequency $\times$ positive-phase duration)"
NU_SHORT = r"$\nu = f_d\,\tau'$"
CURVE_STYLE = {
    "forced_max": dict(label="greatest maximum, forced", color="C0", lw=1.4),
    "forced_min": dict(label="greatest minimum (magnitude), forced", color="C1", lw=1.2, ls="--"),
    "dmf_free": dict(label="free motion", color="C2", lw=1.2, ls="-."),
}


#: The colour cycle C0, C1, ... of every figure: Okabe & Ito's palette, told apart under the common colour-vision
#: deficiencies (blue, orange, bluish green, vermilion, reddish purple, sky blue, yellow, grey).
#: M. Okabe and K. Ito, "Color Universal Design: how to make figures and presentations that are friendly to
#: colorblind people", 2008.
COLOUR_CYCLE = ("#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9", "#F0E442", "#999999")
#: What every figure of the package is drawn with (set for the drawing only, not for the caller's session).
FIGURE_STYLE = {"axes.prop_cycle": matplotlib.cycler(color=COLOUR_CYCLE)}


def styled(draw):
    """``draw`` (a function that makes figures) run with :data:`FIGURE_STYLE`."""
    @functools.wraps(draw)
    def drawn_with_style(*args, **kwargs):
        with matplotlib.rc_context(FIGURE_STYLE):
            return draw(*args, **kwargs)
    return drawn_with_style


#: Resolution of the PNG figures [dots per inch]: the 7-11 in wide figures come out 700-1100 px across, the width
#: of the report and of a docs page.
PNG_DPI = 100
#: Colours of a PNG figure: 256 (an indexed PNG) keep the figures' lines, bands and grey scales as drawn at
#: report width, in about a third of the bytes of the full-colour file (benchmarks/bench_figures.py).
PNG_COLOURS = 256


def save_figure(fig, path, formats=()):
    """Save ``fig`` to ``path`` (format from its extension) and to each extra format, atomically.

    A PNG is drawn at :data:`PNG_DPI` and stored with :data:`PNG_COLOURS` colours (Pillow's fast octree
    quantisation, no dithering; Pillow is matplotlib's own image library); a vector format (svg, pdf) as drawn.
    """
    from PIL import Image

    path = Path(path)
    targets = [path] + [path.with_suffix(f".{fmt}") for fmt in formats]
    for target in targets:
        with atomic_path(target) as tmp:
            if target.suffix == ".png":
                drawn = io.BytesIO()
                fig.savefig(drawn, format="png", dpi=PNG_DPI, bbox_inches="tight")
                image = Image.open(drawn).convert("RGB")
                image.quantize(PNG_COLOURS, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE).save(
                    tmp, format="png")
            else:
                fig.savefig(tmp, format=target.suffix[1:], bbox_inches="tight")
    plt.close(fig)


def pascals(ax, axis):
    """A secondary axis in Pa beside an axis in psf (1 psf = 47.880 Pa), on the side opposite the psf one."""
    to_pa, to_psf = (lambda psf: psf * PSF_PA), (lambda pa: pa / PSF_PA)
    if axis == "x":
        secondary = ax.secondary_xaxis("top", functions=(to_pa, to_psf))
        secondary.set_xlabel("[Pa]", fontsize=8)
    else:
        secondary = ax.secondary_yaxis("right", functions=(to_pa, to_psf))
        secondary.set_ylabel("[Pa]", fontsize=8)
    secondary.tick_params(labelsize=7)
    return secondary


@styled
def plot_spectrum(table, params, path, title=None, ax=None, xlabel=NU_LABEL):
    """The paper's three DMF curves against nu (Figures 3-19 style)."""
    own = ax is None
    if own:
        fig, ax = plt.subplots(figsize=(7, 4.2))
    for column, style in CURVE_STYLE.items():
        if column in table:
            ax.plot(table["nu"], table[column], **style)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("dynamic magnification factor")
    ax.set_xlim(0, table["nu"].max())
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    described = ", ".join(f"{k}={v:g}" for k, v in params.items())
    ax.set_title(title or f"DMF spectrum ({described})", fontsize=9)
    if own:
        save_figure(fig, path)
    return ax


#: Said on a figure whose table has null (NaN) interval bounds: the band is not drawn there.
NO_BAND = "interval band not drawn where its bounds are null (not defined: e.g. a confidence too near 1)"


def _band(ax, x, table, color, label):
    ax.fill_between(x, table["ci_low"], table["ci_high"], color=color, alpha=0.25, lw=0, label=f"{label} interval")
    _say_missing_bands(ax, table["ci_low"], table["ci_high"])


def _bound(value) -> float:
    """An interval bound read from a summary (None: null, not defined) or a table, as a float (NaN: not defined)."""
    return math.nan if value is None else float(value)


def _interval_text(entry, fmt=".3g") -> str:
    """A summary entry's interval as "[low, high]", or what it is when its bounds are null."""
    low, high = _bound(entry.get("ci_low")), _bound(entry.get("ci_high"))
    if math.isnan(low) or math.isnan(high):
        return "(interval not defined)"
    return f"[{low:{fmt}}, {high:{fmt}}]"


def _say_missing_bands(ax, *bounds) -> bool:
    """Write :data:`NO_BAND` on ``ax`` when any of the interval ``bounds`` (arrays) is null; True if it did."""
    import textwrap

    import numpy as np

    missing = any(np.isnan(np.asarray(b, dtype=float)).any() for b in bounds)
    if missing:
        ax.text(0.02, 0.02, textwrap.fill(NO_BAND, 48), transform=ax.transAxes, fontsize=6.5, color="C3",
                va="bottom", ha="left", bbox=dict(facecolor="white", edgecolor="none", alpha=0.8), zorder=5)
    return missing


@styled
def plot_dmf_density(nu_edges, dmf_edges, counts, quantiles, envelope, title, path):
    """DMF against nu as a 2-D histogram (counts per cell), with the envelope and the quantile curves."""
    import numpy as np
    from matplotlib.colors import LogNorm

    fig, ax = plt.subplots(figsize=(7.5, 4.6))
    shown = np.ma.masked_equal(counts.T, 0)
    mesh = ax.pcolormesh(nu_edges, dmf_edges, shown, cmap="Greys", norm=LogNorm(vmin=1, vmax=max(counts.max(), 2)),
                         rasterized=True)
    fig.colorbar(mesh, ax=ax, label="samples per cell")
    x = np.linspace(0, nu_edges[-1], 500)
    ax.plot(x, envelope(x), color="C3", lw=2, label="envelope")
    for column, style in (("q50", ":"), ("q90", "-."), ("q99", "--"), ("q99.9", "-")):
        if column in quantiles:
            ax.plot(quantiles["nu"], quantiles[column], ls=style, color="C0", lw=1.2, label=f"{column[1:]}% quantile")
    ax.set_xlim(0, nu_edges[-1])
    ax.set_xlabel(NU_LABEL)
    ax.set_ylabel("DMF")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    save_figure(fig, path)


def density_grid(table, grid):
    """Edges and counts matrix of the ``dmf_density`` table (which holds only non-empty cells).

    ``grid`` is the summary's ``density_grid``: {nu_max, dmf_top, bins}.
    """
    import numpy as np

    bins = grid["bins"]
    nu_edges = np.linspace(0.0, grid["nu_max"], bins[0] + 1)
    dmf_edges = np.linspace(0.0, grid["dmf_top"], bins[1] + 1)
    counts = np.zeros(bins)
    counts[table["nu_bin"].to_numpy(), table["dmf_bin"].to_numpy()] = table["count"].to_numpy()
    return nu_edges, dmf_edges, counts


@styled
def plot_exceedance_vs_nu(table, title, path):
    """P(DMF > envelope) against nu, with its interval band."""
    fig, ax = plt.subplots(figsize=(7, 4))
    _band(ax, table["nu"], table, "C0", "95%")
    ax.plot(table["nu"], table["p"], "o-", ms=3, color="C0", label="estimate")
    ax.set_xlabel(NU_LABEL)
    ax.set_ylabel("P(DMF > envelope)")
    ax.set_yscale("symlog", linthresh=1e-5)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8)
    save_figure(fig, path)


@styled
def plot_exceedance_curve(table, title, path):
    """P(DMF > x) and P(DMF / envelope > x) with intervals, log scale."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, quantity, marks in ((axes[0], "dmf", (2.0, 2.5)), (axes[1], "dmf / envelope", (1.0,))):
        part = table[(table["quantity"] == quantity) & (table["n"] > 0)]
        ax.fill_between(part["x"], part["ci_low"], part["ci_high"], color="C0", alpha=0.25, lw=0, label="95% interval")
        _say_missing_bands(ax, part["ci_low"], part["ci_high"])
        ax.step(part["x"], part["p"], where="post", color="C0", label="estimate")
        for m in marks:
            ax.axvline(m, color="C3", lw=0.8, ls="--")
        ax.set_yscale("log")
        ax.set_ylim(max(1e-7, 0.3 / part["n"].max()), 1.5)
        ax.set_xlabel(quantity if quantity != "dmf" else "DMF level x")
        ax.set_ylabel(f"P({quantity.upper() if quantity == 'dmf' else 'DMF / envelope'} > x)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    fig.suptitle(title, fontsize=9)
    save_figure(fig, path)


def _message_figure(title, message, path, figsize=(7, 3)):
    """A figure that says, in words, why there is nothing to draw (an empty table), instead of empty axes."""
    import textwrap

    fig, ax = plt.subplots(figsize=figsize)
    ax.axis("off")
    ax.text(0.5, 0.5, textwrap.fill(message, 80), transform=ax.transAxes, ha="center", va="center", fontsize=9)
    ax.set_title(title, fontsize=9)
    save_figure(fig, path)


@styled
def plot_drivers(conditional, ranks, title, path, note=None):
    """Exceedance probability by decile of each parameter, and rank correlations.

    With no varying input the tables are empty: the figure says so (``note``, the summary's).
    """
    import numpy as np

    if conditional.empty:
        _message_figure(title, note or "no varying input: nothing to bin the exceedance by", path)
        return
    names = list(dict.fromkeys(conditional["parameter"]))
    cols = 3
    rows = int(np.ceil((len(names) + 1) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(11, 2.8 * rows), squeeze=False)
    for ax, name in zip(axes.flat, names):
        part = conditional[conditional["parameter"] == name]
        centre = 0.5 * (part["bin_low"] + part["bin_high"])
        ax.errorbar(centre, part["p"], yerr=[part["p"] - part["ci_low"], part["ci_high"] - part["p"]],
                    fmt="o-", ms=3, capsize=2)
        _say_missing_bands(ax, part["ci_low"], part["ci_high"])
        ax.set_title(name, fontsize=9)
        ax.set_ylabel("P(exceed | bin)", fontsize=8)
        ax.grid(alpha=0.3)
    ax = axes.flat[len(names)]
    ax.barh(ranks["parameter"], ranks["spearman_ratio"], color="C1")
    ax.axvline(0, color="k", lw=0.5)
    ax.set_title("Spearman rank corr. with DMF / envelope", fontsize=9)
    for extra in list(axes.flat)[len(names) + 1:]:
        extra.axis("off")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    save_figure(fig, path)


@styled
def plot_convergence(table, title, path, warnings=()):
    """Running estimate of P(exceed) with its interval against the number of samples."""
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.fill_between(table["samples"], table["ci_low"], table["ci_high"], color="C0", alpha=0.25, lw=0,
                    label="95% interval")
    _say_missing_bands(ax, table["ci_low"], table["ci_high"])
    ax.plot(table["samples"], table["p"], "o-", ms=3, color="C0", label="running estimate")
    ax.set_xscale("log", base=2)
    ax.set_xlabel("samples (in design order)")
    ax.set_ylabel("P(exceed)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if warnings:
        ax.text(0.02, 0.97, "WARNING: " + warnings[0], transform=ax.transAxes, fontsize=7, va="top", color="C3",
                wrap=True)
    ax.set_title(title, fontsize=9)
    save_figure(fig, path)


@styled
def plot_fragility(table, summary, title, path):
    """Both fragility curves, per pane class and for the mix, log-log, with interval bands.

    A curve that is 0 everywhere (no boom heard, or loads far below the strength) has nothing to
    draw on a log scale: its panel says so (the summary's note on ``p_break``), and with no
    positive probability at all the probability axis is linear.
    """
    import textwrap

    import numpy as np

    anything = bool((table["p"] > 0).any())
    nothing = summary.get("notes", {}).get("p_break", "P(break) is 0 at every overpressure")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8), sharey=True, layout="constrained")
    for ax, curve, label in ((axes[0], "fixed", "at fixed overpressure p = x"),
                             (axes[1], "nominal", "at median overpressure x (the scenario's scatter integrated)")):
        rows = table[table["curve"] == curve]
        if not (rows["p"] > 0).any():
            if len(rows):
                ax.set_xlim(rows["overpressure_psf"].min(), rows["overpressure_psf"].max())
            ax.text(0.5, 0.5, textwrap.fill(f"nothing to draw: {nothing}", 50), transform=ax.transAxes,
                    ha="center", va="center", fontsize=8, bbox=dict(facecolor="white", edgecolor="0.5"), zorder=5)
        for k, (name, part) in enumerate(rows.groupby("pane_class", sort=False)):
            part = part.sort_values("overpressure_psf")
            positive = part["p"] > 0
            style = dict(color="k", lw=2) if name == "all" else dict(color=f"C{k}", lw=1.2)
            ax.plot(part["overpressure_psf"][positive], part["p"][positive], label=name if name != "all" else "mix",
                    **style)
            low = np.maximum(part["ci_low"], part["p"] * 1e-3)
            ax.fill_between(part["overpressure_psf"][positive], low[positive], part["ci_high"][positive],
                            color=style["color"], alpha=0.15, lw=0)
        _say_missing_bands(ax, rows["ci_low"], rows["ci_high"])
        if summary.get("overpressure_median_pa") is not None:  # (null: no boom heard, no median)
            median = summary["overpressure_median_pa"] / PSF_PA
            ax.axvline(median, color="0.4", ls=":", lw=1, label=f"scenario median {median:.2g} psf")
        ax.set_xscale("log")
        if anything:
            ax.set_yscale("log")
        else:
            ax.set_ylim(-0.05, 1.05)
        ax.set_xlabel("overpressure x [psf]")
        pascals(ax, "x")
        ax.set_title(label, fontsize=9)
        ax.grid(alpha=0.3, which="both")
    axes[0].set_ylabel("P(pane breaks | one boom)")
    axes[0].legend(fontsize=7)
    method = table["method"].iloc[0] if "method" in table and len(table) else "normal interval on the mean"
    error = float(table["quadrature_error"].max()) if "quadrature_error" in table else 0.0
    fig.suptitle(f"{title}\n{_strength_line(summary)}\nbands: {method}; nominal curve: p integrated out by "
                 f"quadrature (error {error:.1g}, in the band)", fontsize=8)
    save_figure(fig, path)


def _strength_line(summary):
    """What the strength model was, for the figure (so that the report says it)."""
    glass = summary["glass"]
    def model(p):
        if p["strength_model"] == "gfpm":
            return f"GFPM m {p['gfpm_exponent']:g}, LR {p['load_resistance_pa']:.0f} Pa"
        shape = f"shape {p['weibull_shape']:g}" if "weibull_shape" in p else f"sigma_ln {p['sigma_ln']:g}"
        return f"{p['strength_model']} {shape}, n {p['duration_exponent']:g}"

    classes = "; ".join(f"{p['name']}: {model(p)}" for p in glass["panes"])
    duration = glass["load_duration"]
    duration = "tau' [uncertain; conservative]" if duration == "positive_phase" else (
        "static-fatigue-equivalent" if duration == "equivalent" else f"{duration:g} s")
    pre = glass["weakened"]
    return (f"{classes}; load duration {duration}; weakened {100 * pre['share']:g}% at x{pre['strength_factor']:g}"
            if pre["share"] else f"{classes}; load duration {duration}")


@styled
def plot_breakage_shares(table, title, path):
    """Where the risk comes from: each pane class's and effect group's share of P_b, beside its share of samples."""
    import numpy as np

    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
    for ax, grouping in zip(axes, ("pane class", "effect group", "overpressure band")):
        rows = table[table["grouping"] == grouping]
        if not (rows["share_of_p_break"] >= 0).any():  # P_b = 0: a share of nothing is not defined (NaN)
            ax.text(0.5, 0.5, "P_b = 0: no share of P_b\n(shares of samples only)", transform=ax.transAxes,
                    ha="center", va="center", fontsize=8, bbox=dict(facecolor="white", edgecolor="0.5"), zorder=5)
        y = np.arange(len(rows))
        ax.barh(y - 0.2, rows["share_of_p_break"], height=0.4, color="C3", label="share of P_b")
        ax.barh(y + 0.2, rows["sampled_share"], height=0.4, color="0.6", label="share of samples")
        ax.set_yticks(y, rows["label"], fontsize=7)
        ax.set_xlim(0, 1)
        ax.set_title(grouping, fontsize=9)
        ax.grid(alpha=0.3, axis="x")
    axes[0].legend(fontsize=7)
    fig.suptitle(title, fontsize=9)
    save_figure(fig, path)


@styled
def plot_failure_shift(table, title, path, note=None):
    """How the inputs of broken panes differ: the shift of each input's mean given a break, in its standard deviations.

    An empty table (no sample can break, or no input varies) gives a figure that says why (``note``).
    """
    import numpy as np

    if table.empty:
        _message_figure(f"{title}\ninputs of broken panes", note or "no input shifts given a break", path)
        return
    fig, ax = plt.subplots(figsize=(7, 0.35 * len(table) + 1.6))
    y = np.arange(len(table))
    ax.barh(y, table["shift_sd"], color=np.where(table["shift_sd"] >= 0, "C3", "C0"))
    labels = [f"{r.parameter}  (ESS {r.effective_n:.0f})" for r in table.itertuples()]
    ax.set_yticks(y, labels, fontsize=7)
    ax.axvline(0, color="k", lw=0.8)
    ax.invert_yaxis()
    ax.set_xlabel("(mean given a break - mean) / standard deviation")
    ax.grid(alpha=0.3, axis="x")
    ax.set_title(f"{title}\ninputs of broken panes: the sample reweighted by p_break (no extra solver run)",
                 fontsize=8)
    save_figure(fig, path)


@styled
def plot_sensitivity(table, notes, title, path):
    """First-order and total Sobol indices with their intervals, one panel per output.

    With every output left out (constant outputs, too few events) the table is empty and the
    figure says why (``notes``).
    """
    import numpy as np

    if table.empty:
        left = "; ".join(f"{k}: {v}" for k, v in notes.items()) or "no index to show"
        _message_figure(f"{title}\nSobol indices: none defined", left, path)
        return
    outputs = list(dict.fromkeys(table["output"]))
    fig, axes = plt.subplots(1, max(1, len(outputs)), figsize=(3.4 * max(1, len(outputs)) + 1.5,
                                                                 0.32 * table["input"].nunique() + 2.2),
                             sharey=True, squeeze=False)
    for ax, name in zip(axes[0], outputs):
        rows = table[table["output"] == name]
        y = np.arange(len(rows))
        for offset, key, color, label in ((-0.18, "first", "C0", "first order"), (0.18, "total", "C3", "total")):
            value = rows[f"{key}_order"].to_numpy()
            low, high = rows[f"{key}_low"].to_numpy(), rows[f"{key}_high"].to_numpy()
            ax.barh(y + offset, value, height=0.36, color=color, label=label)
            ax.errorbar(value, y + offset, xerr=[np.maximum(value - low, 0), np.maximum(high - value, 0)], fmt="none",
                        ecolor="k", lw=0.8, capsize=2)
        _say_missing_bands(ax, rows["first_low"], rows["first_high"], rows["total_low"], rows["total_high"])
        ax.set_yticks(y, rows["input"], fontsize=7)
        flag = rows["flag"].iloc[0]
        ax.set_title(name + (" (noisy)" if flag else ""), fontsize=9)
        ax.set_xlim(-0.05, 1.05)
        ax.grid(alpha=0.3, axis="x")
    axes[0][0].invert_yaxis()
    axes[0][0].legend(fontsize=7)
    import textwrap

    method = table["method"].iloc[0] if len(table) else ""
    left = "\n".join(textwrap.fill(f"{k}: {v}", 150) for k, v in notes.items())
    fig.suptitle(f"{title}\n" + textwrap.fill(f"Sobol indices, {method}", 150) + (f"\n{left}" if left else ""),
                 fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)


@styled
def plot_carpet(tables, edges, path, title=None):
    """Overpressure and positive-phase duration against lateral offset, per flight, with the carpet's edges."""
    fig, (ax_p, ax_t) = plt.subplots(1, 2, figsize=(11, 4.4), layout="constrained")
    for k, (table, (valid, cutoff)) in enumerate(zip(tables, edges)):
        color = f"C{k}"
        heard = table["overpressure_pa"] > 0
        for ax, column, scale in ((ax_p, "overpressure_psf", 1.0), (ax_t, "positive_duration_s", 1000.0)):
            charted = table["valid"]
            ax.plot(table["lateral_offset_m"][charted] / 1000, table[column][charted] * scale, color=color,
                    label=f"flight {k + 1}" if len(tables) > 1 else "charted (M_e >= 1.2)")
            band = ~charted & heard
            ax.plot(table["lateral_offset_m"][band] / 1000, table[column][band] * scale, color=color, ls="--",
                    label="uncharted (K_p at M_e = 1.2)" if k == 0 else None)
            ax.axvline(valid / 1000, color=color, ls=":", lw=1)
            ax.axvline(cutoff / 1000, color=color, ls="-.", lw=1)
    ax_p.set_ylabel("nominal peak overpressure [psf]")
    pascals(ax_p, "y")
    ax_t.set_ylabel("positive phase dt / 2 [ms]")
    for ax in (ax_p, ax_t):
        ax.set_xlabel("lateral offset from the track [km]")
        ax.grid(alpha=0.3)
    ax_p.legend(fontsize=7)
    fig.suptitle((title + "\n" if title else "") + "Carlson (NASA TP-1122), straight rays; dotted: chart-valid edge "
                 "(M_e = 1.2); dash-dot: cutoff (M_e a_v = a_g, derived, wind ignored)", fontsize=8)
    save_figure(fig, path)


@styled
def plot_campaign(curve, summary, title, path):
    """Expected broken panes against the number of booms, per campaign, with the campaign's own point and interval.

    Log-log where any count is above 0 (a count of 0 has no point there); with none, a linear axis and
    a figure that says every expected count is 0.
    """
    observed = [count for c in summary.values() for count in c.get("observed", {}).get("counts", {}).values()]
    anything = bool((curve["expected_broken"] > 0).any()) or any(count > 0 for count in observed)
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for k, (name, part) in enumerate(curve.groupby("campaign", sort=False)):
        shown = part[part["expected_broken"] > 0] if anything else part
        ax.plot(shown["booms"], shown["expected_broken"], color=f"C{k}", label=name)
        c = summary[name]
        n = part["booms"].max()
        low, high = _bound(c["ci_low"]), _bound(c["ci_high"])  # (null: drawn without its bar, and said)
        ax.errorbar([n], [c["expected_broken"]], yerr=[[c["expected_broken"] - low], [high - c["expected_broken"]]],
                    fmt="o", color=f"C{k}", capsize=3)
        _say_missing_bands(ax, [low, high])
        for j, (label, count) in enumerate(c.get("observed", {}).get("counts", {}).items()):
            ax.plot([n], [count], marker="s^vD"[j % 4], color="k", ls="none", label=f"{name}: {label} (stated)")
    ax.set_xscale("log")
    if anything:
        ax.set_yscale("log")
    else:
        ax.text(0.5, 0.5, "expected broken panes 0 at every N: no pane can break (P(break) is 0)",
                transform=ax.transAxes, ha="center", va="center", fontsize=8,
                bbox=dict(facecolor="white", edgecolor="0.5"))
    ax.set_xlabel("booms N (each phase in proportion)")
    ax.set_ylabel("expected broken panes")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    ax.set_title(f"{title}: interval = percentile bootstrap over panes\ncumulative static fatigue across booms not "
                 f"modelled", fontsize=8)
    save_figure(fig, path)


def _tornado(ax, part, ratio, label, band, baseline):
    """One panel of :func:`plot_assumptions`: per assumption (the widest at the top) a bar from 1 to each setting's
    ``ratio`` column, labelled with its setting, on a log axis; ``band`` (low, high, label) the baseline's interval
    relative to it (or None); ``baseline`` the legend text of the line at 1."""
    import numpy as np

    spans = part.groupby("assumption", sort=False).agg(low=(ratio, "min"), high=(ratio, "max"))
    # the width of the span from the baseline (1): an assumption with one setting has its bar's length
    spans = spans.assign(width=np.log(np.maximum(spans["high"], 1.0) / np.minimum(spans["low"], 1.0)))
    spans = spans.sort_values("width", kind="stable")
    for y, assumption in enumerate(spans.index):
        for row in part[part["assumption"] == assumption].itertuples():  # a bar from the baseline to each setting
            value = getattr(row, ratio)
            up = value >= 1.0
            ax.barh(y, value - 1.0, left=1.0, height=0.6, color="C0" if up else "C1", alpha=0.85)
            ax.text(value, y, f" {row.value} ", ha="left" if up else "right", va="center", fontsize=7)
    if band is not None and np.isfinite(band[0]) and np.isfinite(band[1]):
        ax.axvspan(band[0], band[1], color="0.85", zorder=0, label=band[2])
    ax.axvline(1.0, color="k", lw=1, label=baseline)
    ax.set_yticks(range(len(spans)), spans.index, fontsize=8)
    ax.set_xscale("log")
    ax.set_xlim(min(spans["low"].min(), 1.0) / 3, max(spans["high"].max(), 1.0) * 3)
    ax.set_xlabel(label)
    ax.grid(alpha=0.3, axis="x", which="both")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.5 / max(len(spans), 1) - 0.12),
              frameon=False)  # below the axis label, over no bar
    return len(spans)


@styled
def plot_assumptions(table, summary, title, path, p_break=None):
    """What P_b per boom and each campaign's expected count rest on: a tornado chart of the one-at-a-time table.

    One panel for P_b per boom (the assumptions that move it), then one per campaign: one row per assumption (the
    widest at the top) with a bar from the baseline to each of its settings, as the ratio to the scenario's own
    value (1), on a log axis: blue where the number rises, orange where it falls, each bar labelled with its
    setting. The Monte Carlo interval of each baseline is shown beside it for scale. The assumptions that leave
    P_b unchanged (those of a campaign's region: the panes per region, the facade factor) are named in its panel's
    title. A table without P_b's columns (written before they were) has the campaigns' panels only; a campaign
    without the table (``one_at_a_time`` not set) says so.

    Parameters
    ----------
    table : pandas.DataFrame
        ``tables/one_at_a_time.parquet``: campaign, assumption, value, expected_broken, baseline, ratio, p_break,
        p_break_baseline, p_break_ratio (:func:`boomrisk.study.campaign.one_at_a_time`).
    summary : dict
        ``campaign.json``'s ``campaigns`` (each campaign's ``expected_broken``, ``ci_low``, ``ci_high``).
    title : str
        The study's name.
    path : str or os.PathLike
        The PNG file.
    p_break : dict, optional
        ``campaign.json``'s ``one_at_a_time.p_break``: the baseline P_b per boom of the table (``p``, ``ci_low``,
        ``ci_high``, ``panes``, ``booms_per_pane``); without it P_b's panel has no interval band.

    Returns
    -------
    None
    """
    import numpy as np

    rated = table[np.isfinite(table["ratio"]) & (table["ratio"] > 0)] if len(table) else table
    if not len(rated):
        why = ("no campaign of this scenario sets one_at_a_time: true" if not len(table) else
               "every expected count is 0: no ratio to the baseline")
        _message_figure(f"{title}: what the expected broken panes rest on",
                        f"No one-at-a-time table to draw ({why}). It moves each uncertain assumption over a stated "
                        f"range and shows how the expected count follows.", path)
        return
    panels = []  # (rows of the panel, ratio column, axis label, band, baseline text, panel title)
    if "p_break_ratio" in table.columns:
        first = table[table["campaign"] == table["campaign"].iloc[0]]  # P_b is the same in every campaign's rows
        moved = first.groupby("assumption", sort=False)["p_break_ratio"].agg(lambda r: bool((r != 1.0).any()))
        rows = first[first["assumption"].map(moved) & np.isfinite(first["p_break_ratio"]) &
                     (first["p_break_ratio"] > 0)]
        if len(rows):
            base = float(rows["p_break_baseline"].iloc[0])
            band, where = None, ""
            if p_break and p_break.get("p"):
                band = (_bound(p_break.get("ci_low")) / p_break["p"], _bound(p_break.get("ci_high")) / p_break["p"],
                        "bootstrap 95% interval of the baseline (over the table's panes)")
                where = f" on {p_break['panes']:,} panes x {p_break['booms_per_pane']:,} booms"
            unmoved = [a for a, m in moved.items() if not m]
            panels.append((rows, "p_break_ratio", "P_b per boom, relative to the baseline (log scale)", band,
                           f"baseline: P_b = {base:.3g} per boom{where}",
                           "P_b per boom (the probability that one boom breaks a pane)" +
                           (f"\nnot moved (not in P_b): {', '.join(unmoved)}" if unmoved else "")))
    for name in dict.fromkeys(rated["campaign"]):
        c = summary.get(name, {})
        base = c.get("expected_broken")
        band = None
        if base:
            band = (_bound(c.get("ci_low")) / base, _bound(c.get("ci_high")) / base,
                    "Monte Carlo 95% interval of the baseline")
        panels.append((rated[rated["campaign"] == name], "ratio",
                       "expected broken panes, relative to the baseline (log scale)", band,
                       f"baseline: {base:.3g} expected broken panes" if base else "baseline", f"campaign {name}"))
    sizes = [part["assumption"].nunique() for part, *_ in panels]
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 1.2 + 0.42 * sum(sizes) + 1.2 * len(panels)),
                             squeeze=False, height_ratios=sizes, layout="constrained")
    for ax, (part, ratio, label, band, baseline, heading) in zip(axes[:, 0], panels):
        _tornado(ax, part, ratio, label, band, baseline)
        ax.set_title(heading, fontsize=9)
    fig.suptitle(f"{title}: what P_b and the expected broken panes rest on (one assumption moved at a time)",
                 fontsize=9)
    save_figure(fig, path)


@styled
def plot_comparison(summaries, path):
    """Headline exceedance probabilities of several scenarios, with intervals."""
    import numpy as np

    fig, axes = plt.subplots(1, 2, figsize=(11, 0.6 * len(summaries) + 2.2))
    names = [s["scenario"] for s in summaries]
    y = np.arange(len(names))
    for ax, key, label in ((axes[0], "p_exceed", "P(DMF > envelope)"), (axes[1], "p_dmf_gt_2.5", "P(DMF > 2.5)")):
        p = np.array([s[key]["p"] for s in summaries])
        lo = np.array([_bound(s[key]["ci_low"]) for s in summaries])  # null bounds: NaN, no bar (and said)
        hi = np.array([_bound(s[key]["ci_high"]) for s in summaries])
        _say_missing_bands(ax, lo, hi)
        ax.errorbar(np.maximum(p, 1e-9), y, xerr=[np.maximum(p, 1e-9) - np.maximum(lo, 1e-9), hi - p], fmt="o",
                    capsize=3)
        for yi, pi, ki in zip(y, p, [s[key]["k"] for s in summaries]):
            ax.annotate(f"{pi:.2e} (k={ki})", (max(pi, 1e-9), yi), textcoords="offset points", xytext=(5, 6), fontsize=7)
        ax.set_xscale("log")
        ax.set_yticks(y, names if ax is axes[0] else [""] * len(names))
        ax.set_xlabel(label)
        ax.grid(alpha=0.3, which="both")
    fig.suptitle("Scenario comparison (95% intervals; points at 1e-9 mean no exceedance seen)", fontsize=9)
    fig.tight_layout()
    save_figure(fig, path)



@styled
def plot_flight(scenario, figures_dir):
    """The carpet figure of a study that starts from a flight: its nominal flight from the track to the cutoff."""
    import json

    from boomrisk.study.flight_report import flight_carpet

    table, valid, cutoff = flight_carpet(scenario)
    cls = scenario.aircraft_class or "user shape factor"
    f = table.iloc[0]
    title = (f"{scenario.name}: nominal flight ({cls}); on the track {f['overpressure_psf']:.3g} psf, "
             f"{1000 * f['duration_s']:.0f} ms; carpet half-width {valid / 1000:.2f} km charted, "
             f"{cutoff / 1000:.2f} km to the cutoff")
    summary_path = Path(figures_dir).parent / "summary.json"  # the study's, when aggregated: how many heard a boom
    try:
        summary = json.loads(summary_path.read_text())
    except (OSError, ValueError):
        summary = {}
    if (summary.get("provenance", {}).get("scenario_sha256") == scenario.sha256()
            and summary.get("flight", {}).get("heard") == 0):
        offset = scenario.flight_settings.lateral_offset_m
        where = "" if offset == "carpet" else f" (lateral offset {_describe(offset)} m)"
        edge = ("beyond the cutoff or dropped beyond the chart-valid edge (beyond_chart: drop)"
                if summary["flight"].get("dropped") else "beyond the cutoff")
        title += f"\nno sample hears a boom: the study's houses{where} lie {edge}, so the boom reaches no house"
    plot_carpet([table], [(valid, cutoff)], Path(figures_dir) / "carpet.png", title)


def _describe(parameter) -> str:
    """A scenario parameter as written: a number, or its distribution's name and parameters."""
    if isinstance(parameter, dict):
        if "value" in parameter:
            return f"{parameter['value']:g}"
        return ", ".join(f"{k} {v}" for k, v in parameter.items())
    return f"{parameter:g}"


@styled
def plot_study(scenario, tables_dir, figures_dir, breakage=False, precision=None):
    """The figures of a study from its tables and summary (no shard is read): the common five, or
    with ``breakage`` the fragility, risk-share and failure-shift figures. ``precision``: also write
    the summary's probabilities with their intervals and precision as CSV
    (:func:`boomrisk.study.precision.precision_rows`), and as HTML beside it (the report's table)."""
    import json

    import pandas as pd

    from boomrisk.io import InputError

    tables_dir, figures_dir = Path(tables_dir), Path(figures_dir)
    table = lambda name: pd.read_parquet(tables_dir / f"{name}.parquet")  # noqa: E731
    summary_path = tables_dir.parent / "summary.json"
    try:
        summary = json.loads(summary_path.read_text())
    except (OSError, ValueError) as exc:
        raise InputError(f"{summary_path}: cannot read the study summary ({exc})") from None
    if summary.get("provenance", {}).get("scenario_sha256") != scenario.sha256():
        raise InputError(f"{summary_path}: the summary of another study (scenario hash differs); aggregate first")
    p = summary["p_exceed"]
    head = (f"{scenario.name}: {scenario.samples:,} samples ({scenario.design}), "
            f"P(DMF > envelope) = {p['p']:.3g} {_interval_text(p)}")
    if precision:
        from boomrisk.io import write_table
        from boomrisk.report.tables import html_beside, write_html_table
        from boomrisk.study.precision import precision_rows

        rows = precision_rows(summary)
        write_table(rows, precision)
        write_html_table(rows, html_beside(precision), f"{scenario.name}: every probability with its precision",
                         note=f"From summary.json; each interval's method is in its row. Full precision: "
                              f"{Path(precision).name}.")
    if breakage:
        plot_fragility(table("fragility"), summary, head, figures_dir / "fragility.png")
        plot_breakage_shares(table("breakage"), head, figures_dir / "breakage_shares.png")
        plot_failure_shift(table("failure_shift"), head, figures_dir / "failure_shift.png",
                           summary.get("notes", {}).get("failure_shift"))
        return
    plot_dmf_density(*density_grid(table("dmf_density"), summary["density_grid"]), table("quantiles"), scenario.envelope(), head, figures_dir / "dmf_density.png")
    plot_exceedance_vs_nu(table("exceedance_nu"), head, figures_dir / "exceedance_vs_nu.png")
    plot_exceedance_curve(table("exceedance_curve"), head, figures_dir / "exceedance_curve.png")
    plot_drivers(table("drivers"), table("rank_correlation"), head, figures_dir / "drivers.png",
                 summary.get("notes", {}).get("drivers"))
    plot_convergence(table("convergence"), head, figures_dir / "convergence.png", summary["warnings"])
