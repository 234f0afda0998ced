"""The simulation-based calibration of the calibration at record size (at least 400 data sets; `make run` runs
100): parameters from the prior, the calibration records simulated from the same forward model, each data set
calibrated by the same sampler, the ranks of the true values. Appends benchmarks/records/calibration_sbc.md and
.json.

    .venv/bin/python benchmarks/calibration_sbc.py [--datasets 400] [--workers 2]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import platform
import subprocess
import time
from pathlib import Path

from boomrisk.calibration.records import load_records
from boomrisk.calibration.run import Settings, simulation_based_calibration

RECORDS = Path(__file__).resolve().parents[1] / "config" / "field" / "records.yaml"
OUT = Path(__file__).resolve().parent / "records"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--datasets", type=int, default=400)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args(argv)
    records = load_records(RECORDS)
    settings = dataclasses.replace(Settings.from_mapping(records.sampler, "sampler"), workers=args.workers)
    start = time.perf_counter()
    result = simulation_based_calibration(records, settings, args.datasets)
    total = time.perf_counter() - start
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    entry = {"commit": commit, "date": time.strftime("%Y-%m-%d"), "machine": platform.machine(),
             "workers": args.workers, "total_s": total, **result}
    OUT.mkdir(exist_ok=True)
    with open(OUT / "calibration_sbc.json", "a") as f:
        f.write(json.dumps(entry) + "\n")
    lines = [f"\n## {entry['date']}, commit {commit}: {result['datasets']} data sets, {args.workers} workers, "
             f"{total:.0f} s\n",
             f"Pooled 90% coverage {result['coverage_90']:.3f} (pass: 0.85-0.95); "
             f"{'passed' if result['passed'] else 'FAILED'}; {result['draws_per_dataset']} posterior draws per data "
             f"set; the largest split R-hat of a data set's short chain {result['largest_rhat']:.3f}.\n",
             "| parameter | 90% coverage | rank uniformity p (chi-square, 10 bins) |", "|---|---:|---:|"]
    for name, value in result["coverage_90_by_parameter"].items():
        lines.append(f"| {name} | {value:.3f} | {result['uniformity_p'][name]:.3g} |")
    with open(OUT / "calibration_sbc.md", "a") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
