"""End-to-end pipeline benchmark: a study of a given size through Snakemake, stage by stage, before and after.

For each size it runs, one after the other on this machine, the workflow of a baseline
revision (default: the commit before the pipeline work, checked out as a git worktree and
imported through PYTHONPATH, run as its `make run` ran it: the workflow, then a second
Snakemake call for the report) and the workflow of the working tree (one Snakemake call with
--report-after-run, as `make run` does now), each in a fresh folder, and prints per stage:
its wall time (the union of the intervals its jobs ran) and share of the whole, the summed
job seconds and the largest job's memory (Snakemake's benchmark files), Snakemake's own time
(wall time with no job and no report running), the report, the kernel's seconds (the solver
alone, logged by each simulate job) and their share of the wall time, the job start-up share
(the seconds of each simulate job before its first stage), and the end-to-end samples per second.

Job intervals come from a shim placed first on PATH that records when each `boomrisk` call
starts and ends. The kernel's seconds of the baseline are taken from the working tree's run
of the same samples (the solver did not change between them).

Usage: python benchmarks/bench_pipeline.py [--samples 262144 10000000] [--baseline REV] [--cores 2]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
#: The last commit before the pipeline work (issue 8): two jobs per shard, a second report call.
DEFAULT_BASELINE = "ea76570"

SHIM = """#!/bin/sh
start=$(date +%s.%N)
"{real}" "$@"
status=$?
echo "$1 $start $(date +%s.%N)" >> "{log}"
exit $status
"""


def _scenario(tree: Path, samples: int) -> dict:
    """The default study (sst-residential) of ``tree`` at ``samples`` samples; the 10M file's shards if larger."""
    config = yaml.safe_load((tree / "config/scenarios/sst-residential.yaml").read_text())
    config["samples"] = samples
    config["name"] = "bench"
    if samples > 262144:
        big = yaml.safe_load((tree / "config/scenarios/large-10M.yaml").read_text())
        config["design"] = big["design"]
        config["seed"] = big["seed"]
        if "shards" in big:
            config["shards"] = big["shards"] * samples // big["samples"]
        else:
            config.pop("shards", None)
    return config


def _union(intervals) -> float:
    total, end = 0.0, -float("inf")
    for a, b in sorted(intervals):
        if b > end:
            total += b - max(a, end)
            end = b
    return total


def _run(tree: Path, samples: int, cores: int, baseline: bool) -> dict:
    work = Path(tempfile.mkdtemp(prefix="bench-pipeline-"))
    (work / "config/envelopes").mkdir(parents=True)
    shutil.copy(tree / "config/envelopes/crocker_hudson_1969_fig20.csv", work / "config/envelopes")
    scenario = _scenario(tree, samples)
    (work / "config/bench.yaml").write_text(yaml.safe_dump(scenario, sort_keys=False))
    (work / "config/config.yaml").write_text(yaml.safe_dump({"scenarios": ["config/bench.yaml"], "paper": False}))
    shim_dir = work / "shim"
    shim_dir.mkdir()
    timing = work / "timing.txt"
    (shim_dir / "boomrisk").write_text(SHIM.format(real=BIN / "boomrisk", log=timing))
    (shim_dir / "boomrisk").chmod(0o755)
    env = dict(os.environ, PATH=f"{shim_dir}{os.pathsep}{BIN}{os.pathsep}{os.environ['PATH']}")
    if baseline:
        env["PYTHONPATH"] = str(tree / "src")
    snakefile = tree / "Snakefile"
    base = [str(BIN / "snakemake"), "-s", str(snakefile), "--directory", str(work), "--cores", str(cores),
            "--workflow-profile", str(tree / "profiles/default")]
    report = work / "results/report.html"
    calls = [base] + ([base + ["--report", str(report)]] if baseline else [])
    if not baseline:
        calls = [base + ["--report", str(report), "--report-after-run"]]
    start = time.perf_counter()
    epoch0 = time.time()
    report_start = None
    for k, cmd in enumerate(calls):
        if k == 1:
            report_start = time.time()
        result = subprocess.run(cmd, env=env, capture_output=True, text=True)
        if result.returncode:
            sys.exit(f"benchmark run failed ({'baseline' if baseline else 'current'}):\n{result.stderr[-3000:]}")
    wall = time.perf_counter() - start
    epoch1 = time.time()
    jobs = []
    for line in timing.read_text().splitlines():
        command, a, b = line.split()
        jobs.append((command, float(a), float(b)))
    last_job_end = max(b for _, _, b in jobs)
    report_seconds = (epoch1 - report_start) if baseline else (epoch1 - last_job_end)
    stages = {}
    for command, a, b in jobs:
        stages.setdefault(command, []).append((a, b))
    bench = work / "results/bench/benchmarks"
    job_seconds, rss = {}, {}
    for tsv in bench.glob("*.tsv"):
        rule = tsv.stem.split("-")[0]
        row = tsv.read_text().splitlines()[-1].split("\t")
        job_seconds[rule] = job_seconds.get(rule, 0.0) + float(row[0])
        rss[rule] = max(rss.get(rule, 0.0), float(row[2]))
    kernel, startup, simulate_seconds = 0.0, 0.0, 0.0
    for log in (work / "logs/bench/simulate").glob("*.log") if (work / "logs/bench/simulate").is_dir() else []:
        for line in log.read_text().splitlines():
            if line.startswith("stage seconds:"):
                parts = dict(p.split("=") for p in line.split(":", 1)[1].split())
                kernel += float(parts["kernel"])
                spent = sum(float(v) for v in parts.values())
                startup += spent
    for command, a, b in jobs:
        if command == "simulate":
            simulate_seconds += b - a
    startup = simulate_seconds - startup if simulate_seconds else None
    summary = json.loads((work / "results/bench/summary.json").read_text())
    shutil.rmtree(work)
    job_union = _union([(a, b) for _, a, b in jobs])
    return {
        "wall": wall,
        "stages": {name: _union(iv) for name, iv in stages.items()},
        "jobs": {name: len(iv) for name, iv in stages.items()},
        "job_seconds": job_seconds,
        "rss": rss,
        "report": report_seconds,
        "snakemake": max(0.0, wall - job_union - (report_seconds if not baseline else report_seconds)),
        "kernel": kernel,
        "startup": startup,
        "simulate_seconds": simulate_seconds,
        "p": summary["p_exceed"],
        "samples": samples,
        "epoch": (epoch0, epoch1),
    }


def _worktree(rev: str) -> Path:
    path = Path(tempfile.mkdtemp(prefix="bench-baseline-"))
    subprocess.run(["git", "-C", str(REPO), "worktree", "add", "--detach", str(path), rev], check=True,
                   capture_output=True)
    # Compile the baseline's solver into its own cache once, outside the timing (as its make install would not,
    # but as any second run finds it).
    subprocess.run([sys.executable, "-c", "import boomrisk; boomrisk.dmf(0.5, delay=1.0, u=0.1, r=0.1)"],
                   env=dict(os.environ, PYTHONPATH=str(path / "src")), check=True)
    return path


def _table(before: dict, after: dict) -> str:
    rows = []

    def share(run, seconds):
        return f"{seconds:6.2f} s {100 * seconds / run['wall']:5.1f}%"

    names = [("sample", "sample"), ("solve", "solve"), ("simulate", "simulate (sample + solve, one job)"),
             ("aggregate", "aggregate"), ("plot", "plot")]
    rows.append("| stage | before | after |")
    rows.append("|---|---:|---:|")
    for key, label in names:
        b = before["stages"].get(key)
        a = after["stages"].get(key)
        if b is None and a is None:
            continue
        cell = lambda run, v, k: (f"{share(run, v)} ({run['jobs'][k]} jobs, {run['job_seconds'].get(k, 0):.1f} "  # noqa: E731
                                  f"job-s, max {run['rss'].get(k, 0):.0f} MB)") if v is not None else "-"
        rows.append(f"| {label} | {cell(before, b, key)} | {cell(after, a, key)} |")
    rows.append(f"| report | {share(before, before['report'])} | {share(after, after['report'])} |")
    rows.append(f"| Snakemake's own (no job, no report running) | {share(before, before['snakemake'])} | "
                f"{share(after, after['snakemake'])} |")
    rows.append(f"| **end to end** | **{before['wall']:.2f} s** | **{after['wall']:.2f} s** "
                f"({before['wall'] / after['wall']:.1f}x faster) |")
    kernel = after["kernel"]
    rows.append(f"| kernel (solver alone; job-s / wall) | {kernel:.2f} s, {100 * kernel / before['wall']:.1f}% | "
                f"{kernel:.2f} s, {100 * kernel / after['wall']:.1f}% |")
    if after["startup"] is not None:
        rows.append(f"| simulate jobs' start-up (imports, scenario load) | | {after['startup']:.2f} s of "
                    f"{after['simulate_seconds']:.2f} job-s ({100 * after['startup'] / after['simulate_seconds']:.0f}%) |")
    rows.append(f"| samples per second, end to end | {before['samples'] / before['wall']:,.0f} | "
                f"{after['samples'] / after['wall']:,.0f} |")
    return "\n".join(rows)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, nargs="+", default=[262144, 10_000_000])
    parser.add_argument("--baseline", default=DEFAULT_BASELINE, help="git revision to compare with")
    parser.add_argument("--cores", type=int, default=2)
    parser.add_argument("--json", help="also write the measurements to this JSON file")
    args = parser.parse_args(argv)
    baseline = _worktree(args.baseline)
    record = {"machine": {"cores": os.cpu_count(), "python": sys.version.split()[0]}, "runs": []}
    try:
        for samples in args.samples:
            before = _run(baseline, samples, args.cores, baseline=True)
            after = _run(REPO, samples, args.cores, baseline=False)
            print(f"\n### {samples:,} samples, {args.cores} cores (before: {args.baseline}; after: working tree)\n")
            print(_table(before, after))
            print(f"\nP(DMF > envelope): before {before['p']['p']:.5f} (n = {before['p']['n']}), "
                  f"after {after['p']['p']:.5f} (n = {after['p']['n']})")
            record["runs"].append({"samples": samples, "before": before, "after": after})
    finally:
        subprocess.run(["git", "-C", str(REPO), "worktree", "remove", "--force", str(baseline)], capture_output=True)
    if args.json:
        Path(args.json).write_text(json.dumps(record, indent=1, default=str))


if __name__ == "__main__":
    main()
