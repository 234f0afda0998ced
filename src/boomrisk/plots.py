"""Figures: DMF spectra, paper reproductions and risk-study plots (matplotlib, Agg)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from boomrisk.io import atomic_path  # noqa: E402

__all__ = ["save_figure", "plot_spectrum", "NU_LABEL"]

NU_LABEL = r"$\nu = f_d\,\tau'$  (damped natural frequency $\times$ positive-phase duration)"
CURVE_STYLE = {
    "forced_max": dict(label="greatest maximum, forced", color="C0", lw=1.4),
    "forced_min": dict(label="greatest minimum (magnitude), forced", color="C1", lw=1.2, ls="--"),
    "dmf_free": dict(label="free motion", color="C2", lw=1.2, ls="-."),
}


def save_figure(fig, path, formats=()):
    """Save ``fig`` to ``path`` (format from its extension) and to each extra format, atomically."""
    path = Path(path)
    targets = [path] + [path.with_suffix(f".{fmt}") for fmt in formats]
    for target in targets:
        with atomic_path(target) as tmp:
            fig.savefig(tmp, format=target.suffix[1:], dpi=150, bbox_inches="tight")
    plt.close(fig)


def plot_spectrum(table, params, path, title=None, ax=None):
    """The paper's three DMF curves against nu (Figures 3-19 style)."""
    own = ax is None
    if own:
        fig, ax = plt.subplots(figsize=(7, 4.2))
    for column, style in CURVE_STYLE.items():
        if column in table:
            ax.plot(table["nu"], table[column], **style)
    ax.set_xlabel(NU_LABEL)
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
