"""Breakage costs, measured side by side in one run (issue 9's speed and size goals).

1. The solve step per sample with and without breakage: the same 262,144 samples of the default
   study (``sst-residential``) and of ``residential-breakage`` (the same inputs plus an overpressure
   and panes; strength the GFPM), solved in-process, medians of 5 alternated runs; beside it the same
   study with the former default strength (a shape-7 Weibull through a load resistance) and the
   equivalent-duration option. Then the GFPM plate table's build time per pane class (cold cache).
2. Memory of the breakage and campaign jobs at 10 million samples (the breakage study's inputs with
   ``samples: 10000000``): peak RSS of ``boomrisk breakage`` and ``boomrisk campaign``.
3. End to end through Snakemake: the default breakage scenario against the same scenario without
   its breakage section (``sst-residential``), each from a fresh folder, one after the other.

Usage: python benchmarks/bench_breakage.py [--skip-10m]
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
sys.path.insert(0, str(REPO / "src"))


def _scenario(file_name, **changes):
    config = yaml.safe_load((REPO / "config/scenarios" / f"{file_name}.yaml").read_text())
    config.update(changes)
    config["envelope"] = str(REPO / config["envelope"])
    return config


def solve_step():
    from boomrisk.study.model import solve_samples
    from boomrisk.study.sampling import sample_shard
    from boomrisk.study.scenario import validate_config

    plain = validate_config(_scenario("sst-residential"))
    breakage = validate_config(_scenario("residential-breakage"))
    equivalent_config = _scenario("residential-breakage")
    equivalent_config["glass"]["load_duration"] = "equivalent"
    equivalent = validate_config(equivalent_config)
    weibull_config = _scenario("residential-breakage")
    for pane, lr in zip(weibull_config["glass"]["panes"], (2300.0, 2000.0, 1300.0)):
        pane["strength"] = {"model": "weibull", "load_resistance_pa": lr, "shape": 7.0}
    weibull = validate_config(weibull_config)
    scenarios = {"without breakage": plain, "with breakage (gfpm)": breakage,
                 "with breakage (weibull, the former default)": weibull,
                 "with breakage (gfpm), equivalent duration": equivalent}
    designs = {name: sample_shard(sc, 0) for name, sc in scenarios.items()}
    for name in designs:  # warm the compiled kernels
        solve_samples(scenarios[name], {k: v[:1000] for k, v in designs[name].items()})
    times = {name: [] for name in designs}
    for _ in range(5):
        for name, design in designs.items():
            start = time.perf_counter()
            solve_samples(scenarios[name], dict(design))
            times[name].append(time.perf_counter() - start)
    n = plain.samples
    base = statistics.median(times["without breakage"])
    print(f"\n### Solve step, {n:,} samples (medians of 5)\n")
    print("| solve step | s | us per sample | against without breakage |")
    print("|---|---:|---:|---:|")
    for name, values in times.items():
        med = statistics.median(values)
        print(f"| {name} | {med:.3f} | {1e6 * med / n:.2f} | {med / base:.2f}x (+{100 * (med / base - 1):.0f}%) |")
    gfpm, former = (statistics.median(times[k]) for k in ("with breakage (gfpm)",
                                                          "with breakage (weibull, the former default)"))
    print(f"\ngfpm against weibull, solve step: {gfpm / former:.2f}x")


def table_build():
    """The GFPM plate table per pane class, from a cold cache (medians of 3; the disk cache off)."""
    from boomrisk.physics import glass

    os.environ[glass.CACHE_VARIABLE] = "off"

    print("\n### GFPM plate table per pane class (cold cache, medians of 3)\n")
    print("| pane | build | grid | load resistance |")
    print("|---|---:|---:|---:|")
    for a, b, t in ((0.9, 0.6, 3), (1.2, 0.9, 4), (2.4, 1.5, 6)):
        times = []
        for _ in range(3):
            glass._plate_table.cache_clear()
            glass._modal_factor.cache_clear()
            start = time.perf_counter()
            law = glass.gfpm_law(width_m=a, height_m=b, thickness_mm=t, dynamic_stress=True)
            times.append(time.perf_counter() - start)
        print(f"| {a} x {b} m, {t} mm | {statistics.median(times):.2f} s | {law.grid} | "
              f"{law.load_resistance():.0f} Pa |")
    del os.environ[glass.CACHE_VARIABLE]


def _peak_rss(cmd, cwd):
    start = time.perf_counter()
    result = subprocess.run(["/usr/bin/time", "-f", "%M", *cmd], cwd=cwd, capture_output=True, text=True)
    if result.returncode:
        sys.exit(result.stderr[-2000:])
    return float(result.stderr.strip().splitlines()[-1]) / 1024, time.perf_counter() - start


def ten_million():
    work = Path(tempfile.mkdtemp(prefix="bench-breakage-"))
    config = _scenario("residential-breakage", samples=10_000_000, design="random", name="b10m")
    path = work / "b10m.yaml"
    path.write_text(yaml.safe_dump(config))
    from boomrisk.study.scenario import load_scenario

    shards = [work / f"samples/shard-{k:04d}.parquet" for k in range(load_scenario(path).shards)]
    sim = []
    for k, shard in enumerate(shards):
        sim.append(_peak_rss([str(BIN / "boomrisk"), "simulate", str(path), "--shard", str(k), "-o", str(shard)], work))
    brk = _peak_rss([str(BIN / "boomrisk"), "breakage", str(path), *map(str, shards), "--tables", str(work / "t"),
                     "--summary", str(work / "b.json")], work)
    both = _peak_rss([str(BIN / "boomrisk"), "aggregate", str(path), *map(str, shards), "--tables",
                      str(work / "t2"), "--summary", str(work / "s.json"), "--breakage"], work)
    camp = _peak_rss([str(BIN / "boomrisk"), "campaign", str(path), "--tables", str(work / "t"), "--summary",
                      str(work / "c.json")], work)
    shutil.rmtree(work)
    print("\n### 10 million samples with breakage (random design, shards: auto)\n")
    print("| job | peak RSS | wall |")
    print("|---|---:|---:|")
    print(f"| simulate (each of {len(sim)} shards, largest) | {max(r for r, _ in sim):.0f} MB | "
          f"{max(t for _, t in sim):.1f} s |")
    print(f"| breakage (P_b, fragility curves, breakdown over all samples) | {brk[0]:.0f} MB | {brk[1]:.1f} s |")
    print(f"| aggregate --breakage (the workflow's job: every aggregate and the above) | {both[0]:.0f} MB | "
          f"{both[1]:.1f} s |")
    print(f"| campaign (nested design, independent of the sample count) | {camp[0]:.0f} MB | {camp[1]:.1f} s |")


def end_to_end():
    rows = []
    for name in ("sst-residential", "residential-breakage"):
        work = Path(tempfile.mkdtemp(prefix="bench-e2e-"))
        (work / "config/envelopes").mkdir(parents=True)
        shutil.copy(REPO / "config/envelopes/crocker_hudson_1969_fig20.csv", work / "config/envelopes")
        config = yaml.safe_load((REPO / "config/scenarios" / f"{name}.yaml").read_text())
        (work / "config/s.yaml").write_text(yaml.safe_dump(config))
        (work / "config/config.yaml").write_text(yaml.safe_dump({"scenarios": ["config/s.yaml"], "paper": False}))
        env = dict(os.environ, PATH=f"{BIN}{os.pathsep}{os.environ['PATH']}")
        cmd = [str(BIN / "python"), "-W", "ignore:coroutine:RuntimeWarning", "-m", "snakemake", "-s",
               str(REPO / "Snakefile"), "--directory", str(work), "--cores", "2", "--report",
               str(work / "report.html"), "--report-after-run"]
        start = time.perf_counter()
        result = subprocess.run(cmd, env=env, capture_output=True, text=True)
        wall = time.perf_counter() - start
        if result.returncode:
            sys.exit(result.stderr[-3000:])
        shutil.rmtree(work)
        rows.append((name, wall))
    print("\n### End to end, report included (2 cores)\n")
    print("| scenario | wall |")
    print("|---|---:|")
    for name, wall in rows:
        print(f"| {name} | {wall:.2f} s |")
    print(f"\nbreakage adds {100 * (rows[1][1] / rows[0][1] - 1):.0f}% end to end")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-10m", action="store_true", help="leave out the 10-million-sample memory check")
    args = parser.parse_args(argv)
    solve_step()
    table_build()
    end_to_end()
    if not args.skip_10m:
        ten_million()


if __name__ == "__main__":
    main()
