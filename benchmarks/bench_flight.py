"""What the flight step costs: Carlson's boom per sample against the rest of a study's shard job.

In one run, medians of 7 alternated repeats, on the example flight study
(``config/scenarios/fighter-overflight-breakage.yaml``, 262,144 samples, one shard):

* the flight step alone (:func:`boomrisk.study.sampling.apply_flight` on the shard's sampled inputs);
* the whole shard job in-process (sample, flight, solve, breakage, write), and the same job of the
  default breakage study (``residential-breakage.yaml``: the same inputs with the overpressure and
  duration sampled instead), the baseline re-measured beside it.

The issue's goal: the flight step adds under 5% to a study's time.
Usage: python benchmarks/bench_flight.py
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from boomrisk.study.sampling import apply_flight, sample_shard  # noqa: E402
from boomrisk.study.scenario import validate_config  # noqa: E402
from boomrisk.study.shards import simulate_shard  # noqa: E402


def scenario(name):
    config = yaml.safe_load((REPO / "config/scenarios" / f"{name}.yaml").read_text())
    config["envelope"] = str(REPO / config["envelope"])
    config.pop("campaigns", None)
    return validate_config(config)


def main():
    flight, plain = scenario("fighter-overflight-breakage"), scenario("residential-breakage")
    table = sample_shard(flight, 0)
    inputs = {k: v.copy() for k, v in table.items()}
    times = {"flight step": [], "flight study shard": [], "breakage study shard": []}
    with tempfile.TemporaryDirectory() as folder:
        simulate_shard(flight, 0, f"{folder}/warm.parquet")  # compile once
        for _ in range(7):
            start = time.perf_counter()
            apply_flight(flight, {k: v.copy() for k, v in inputs.items()})
            times["flight step"].append(time.perf_counter() - start)
            for key, sc in (("flight study shard", flight), ("breakage study shard", plain)):
                start = time.perf_counter()
                simulate_shard(sc, 0, f"{folder}/{key.split()[0]}.parquet")
                times[key].append(time.perf_counter() - start)
    median = {k: statistics.median(v) for k, v in times.items()}
    for key, value in median.items():
        print(f"{key:22s} {value:7.3f} s (median of 7)")
    print(f"flight step / flight study shard: {median['flight step'] / median['flight study shard']:.1%}")
    print(f"flight study shard / breakage study shard: {median['flight study shard'] / median['breakage study shard']:.3f}")


if __name__ == "__main__":
    main()
