"""Coverage of the replicate Student-t interval, at the estimator level (issue 10's slow statistical check).

Over 1000 seeds each, the share of 95% intervals that contain the exact value:

1. the all-log-normal closed form (docs/sources.md, Breakage probability) at P_b = 1e-4, 1e-7 and 1e-10,
   estimated as a study does (p integrated out by quadrature, strength by the conditional estimator, ln DMF normal over
   four inputs): 16 scrambled-Sobol replicates of 4,096 points, 32 of 2,048, 64 of 1,024, and 16 random
   batches;
2. a discontinuous 10-dimensional integrand with a known mean near 1e-3: the indicator that the sum
   of ten uniforms exceeds 7.8 (Irwin-Hall tail, exact), 16 Sobol replicates of 16,384 points.

A coverage is good if within [0.93, 0.97] (1000 seeds: binomial sd 0.7%). The suite runs a
200-seed version of case 1 at 1e-4 (tests/study/test_precision.py); this script runs the rest.
Usage: python benchmarks/coverage.py [--seeds 1000] [--json benchmarks/records/coverage.json]
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))
sys.path.insert(0, str(REPO / "tests"))  # helpers.py, which the tests import
sys.path.insert(0, str(REPO / "tests" / "study"))

from test_precision import _all_lognormal  # noqa: E402  (the tests' own estimator-level case)

from boomrisk.study.designs import unit_design  # noqa: E402
from boomrisk.study.precision import replicate_interval, replicate_means  # noqa: E402


def irwin_hall_tail(c, d=10):
    """P(U_1 + ... + U_d > c) for independent uniforms (the Irwin-Hall distribution), exact."""
    cdf = sum((-1) ** k * math.comb(d, k) * (c - k) ** d for k in range(int(math.floor(c)) + 1)) / math.factorial(d)
    return 1.0 - cdf


def lognormal_coverage(level, seeds, design, replicates=16):
    table, covered, relative = None, 0, []
    for seed in range(seeds):
        p, low, high, table = _all_lognormal(level, seed=100_000 + seed, n=16 * 4096, replicates=replicates,
                                             table=table, design=design)
        covered += low <= level <= high
        relative.append((high - low) / 2 / p)
    return covered / seeds, float(np.median(relative))


def discontinuous_coverage(seeds, threshold=7.8, per_replicate=2**14, replicates=16):
    exact = irwin_hall_tail(threshold)
    n = per_replicate * replicates
    covered, relative = 0, []
    for seed in range(seeds):
        u = unit_design("sobol", 200_000 + seed, n, 10, 0, n, replicates=replicates)
        events = u.sum(axis=1) > threshold
        est = replicate_interval(*replicate_means(events, replicates))
        covered += est.ci_low <= exact <= est.ci_high
        relative.append(est.relative_half_width)
    return exact, covered / seeds, float(np.median(relative))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=1000)
    parser.add_argument("--json", help="write the results here as well")
    args = parser.parse_args()
    rows = []
    print(f"coverage of the 95% replicate t-interval over {args.seeds} seeds (good: 0.93-0.97)")
    for design, replicates in (("sobol", 16), ("sobol", 32), ("sobol", 64), ("random", 16)):
        for level in (1e-4, 1e-7, 1e-10):
            start = time.perf_counter()
            coverage, half = lognormal_coverage(level, args.seeds, design, replicates)
            rows.append({"case": "all-log-normal closed form", "design": design, "p": level, "coverage": coverage,
                         "median_relative_half_width": half, "samples": 16 * 4096, "replicates": replicates})
            print(f"  log-normal P_b = {level:.0e}, {design:6s} {replicates} x {16 * 4096 // replicates}: coverage "
                  f"{coverage:.3f} (median relative half-width {half:.2%}; {time.perf_counter() - start:.0f} s)")
    start = time.perf_counter()
    exact, coverage, half = discontinuous_coverage(args.seeds)
    rows.append({"case": "10-d indicator, sum of uniforms > 7.8", "design": "sobol", "p": exact,
                 "coverage": coverage, "median_relative_half_width": half, "samples": 16 * 2**14,
                 "replicates": 16})
    print(f"  10-d indicator (exact {exact:.4g}), sobol 16 x 16384: coverage {coverage:.3f} "
          f"(median relative half-width {half:.2%}; {time.perf_counter() - start:.0f} s)")
    if args.json:
        record = {"seeds": args.seeds, "machine": {"python": platform.python_version(), "system": platform.platform(),
                                                   "processor": platform.processor() or platform.machine()},
                  "rows": rows}
        Path(args.json).write_text(json.dumps(record, indent=1) + "\n")


if __name__ == "__main__":
    main()
