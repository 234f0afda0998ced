"""What the report's figures weigh and cost to write: the package's PNG saver against a full-colour one.

In one run, on the figures of a small breakage study (``.test/config/scenarios/tiny-breakage.yaml``, run
here without figures first), medians of 3 alternated repeats of drawing every study and breakage figure:

* the baseline: a full-colour (RGBA) PNG at 150 dpi, as the package wrote them before;
* the package's :func:`boomrisk.report.plots.save_figure`: :data:`~boomrisk.report.plots.PNG_DPI` and an
  indexed PNG of :data:`~boomrisk.report.plots.PNG_COLOURS` colours.

It prints each variant's total bytes and seconds and their ratios. The report (issue 21.6) embeds every
figure base64-encoded (4/3 of its bytes), so the figures' bytes set most of its size.
Usage: python benchmarks/bench_figures.py
"""

from __future__ import annotations

import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

import matplotlib.pyplot as plt  # noqa: E402

import boomrisk.report.plots as plots  # noqa: E402
from boomrisk import Study  # noqa: E402
from boomrisk.cli import main as cli  # noqa: E402
from boomrisk.io import atomic_path  # noqa: E402


def full_colour(fig, path, formats=()):
    """The baseline saver: every target as matplotlib writes it, 150 dpi."""
    for target in [Path(path)] + [Path(path).with_suffix(f".{f}") for f in formats]:
        with atomic_path(target) as tmp:
            fig.savefig(tmp, format=target.suffix[1:], dpi=150, bbox_inches="tight")
    plt.close(fig)


def draw(study, folder, saver):
    """Every figure of ``study`` into ``folder`` with ``saver``; (seconds, bytes)."""
    package_saver = plots.save_figure
    plots.save_figure = saver
    try:
        folder.mkdir(parents=True, exist_ok=True)
        start = time.perf_counter()
        scenario = str(study / "scenario.json")
        for extra in (["--precision", str(folder / "precision.csv")], ["--breakage"]):
            if cli(["plot", scenario, "--tables", str(study / "tables"), "--figures", str(folder), *extra]) != 0:
                raise SystemExit(f"boomrisk plot failed on {study}")
        seconds = time.perf_counter() - start
    finally:
        plots.save_figure = package_saver
    return seconds, sum(p.stat().st_size for p in folder.glob("*.png"))


def main():
    with tempfile.TemporaryDirectory() as scratch:
        scratch = Path(scratch)
        os.chdir(REPO / ".test")  # (the scenario names its envelope from there)
        Study.from_yaml("config/scenarios/tiny-breakage.yaml").run(folder=scratch, progress=False, figures=False)
        study = scratch / "tiny-breakage"
        variants = {"full colour, 150 dpi (before)": full_colour, "package saver": plots.save_figure}
        results = {name: [] for name in variants}
        for repeat in range(3):
            for name, saver in variants.items():
                results[name].append(draw(study, scratch / f"{repeat}-{len(results[name])}-{name[:4]}", saver))
        base_time = statistics.median(t for t, _ in results["full colour, 150 dpi (before)"])
        base_bytes = statistics.median(b for _, b in results["full colour, 150 dpi (before)"])
        print(f"the study and breakage figures of {study.name}, medians of 3 alternated repeats")
        print(f"{'variant':32s} {'seconds':>8s} {'KB':>8s} {'time ratio':>11s} {'size ratio':>11s}")
        for name, runs in results.items():
            seconds = statistics.median(t for t, _ in runs)
            size = statistics.median(b for _, b in runs)
            print(f"{name:32s} {seconds:8.2f} {size / 1024:8.0f} {seconds / base_time:11.2f} {size / base_bytes:11.2f}")


if __name__ == "__main__":
    main()
