"""Rare breakage probabilities: solver calls to a coefficient of variation of 0.1, boomrisk against the alternatives.

The limit state is the project's own: a pane breaks when its duration-normalised load
p DMF (t / t_ref)^(1/n) exceeds its strength R (docs/sources.md, Breakage probability), with the inputs
of the default breakage study (``config/scenarios/residential-breakage.yaml``: signature, window, three pane
classes, 1% weakened panes; strength a shape-7 Weibull per class, a closed form for the alternatives) and its overpressure scatter about a nominal median chosen so
that P_b is about 1e-4, 1e-6 and 1e-8. One solver call is one exact DMF of one case.

Methods, measured side by side in one run:

* **boomrisk**: the study's estimator (16 scrambled-Sobol replicates; p integrated out by
  quadrature, strength by the conditional estimator); each sample is one solver call. Repeated
  over 20 seeds at each of several sample sizes; the calls to CoV 0.1 are the smallest size whose
  repeated estimates spread by at most 10%.
* **crude Monte Carlo**: the count of broken panes (strength drawn); at 1e-4 run 5 times with
  its CoV-0.1 size, (1 - P) / (0.01 P) calls; beyond 1e-4 that count computed analytically.
* **OpenTURNS SubsetSampling** around the same solver (conditional probability 0.1, 2,000
  samples per step), on the same inputs encoded as uniforms exactly as the sensitivity design
  does (:func:`boomrisk.study.sensitivity.inputs_from_uniforms`): an optional effect with probability
  q is absent for U < 1 - q and takes F^-1((U - 1 + q) / q) otherwise; the pane class is the
  inverse CDF of U over the shares; two more uniforms give the strength (Weibull inverse CDF)
  and whether the pane is weakened (U < share). The discrete parts make the limit state
  discontinuous in those inputs, which subset sampling's Markov chains tolerate but do not
  exploit. Its calls to CoV 0.1 are its calls per run times (observed CoV / 0.1)^2.
* **FORM** (OpenTURNS, Cobyla) on a smooth sub-case: continuous inputs only (no spikes or
  second waves, one pane class, no weakened panes), at the 1e-6 level, against boomrisk on
  the same sub-case: FORM is an approximation whose error is not known from its own output.

OpenTURNS is a benchmark dependency only (``pip install -e .[bench]``).
Usage: python benchmarks/bench_rare.py [--quick] [--record benchmarks/records/rare]
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from boomrisk.study.fragility import fragility_table  # noqa: E402
from boomrisk.study.model import solve_samples  # noqa: E402
from boomrisk.study.sampling import sample_shard  # noqa: E402
from boomrisk.study.scenario import validate_config  # noqa: E402
from boomrisk.study.sensitivity import inputs_from_uniforms, sensitivity_inputs  # noqa: E402

TARGET_COV = 0.1
LEVELS = (1e-4, 1e-6, 1e-8)


def base_config():
    config = yaml.safe_load((REPO / "config/scenarios/residential-breakage.yaml").read_text())
    config["envelope"] = str(REPO / config["envelope"])
    config.pop("campaigns", None)
    config["analysis"] = {}
    # A closed-form limit state for subset sampling and FORM: each class a shape-7 Weibull through a load
    # resistance (the former default strength; the estimators, not the strength model, are compared here).
    for pane, resistance in zip(config["glass"]["panes"], (2300.0, 2000.0, 1300.0)):
        pane["strength"] = {"model": "weibull", "load_resistance_pa": resistance, "shape": 7.0}
    return config


def scenario_at(config, median_psf, samples, seed, design="sobol"):
    config = copy.deepcopy(config)
    config["boom"]["overpressure_psf"] = {**config["boom"]["overpressure_psf"], "scale": float(median_psf)}
    config.update(samples=int(samples), seed=int(seed), design=design, shards=1)
    config["analysis"] = {**config.get("analysis", {}),
                          "fragility": {"start_psf": median_psf, "stop_psf": median_psf * 1.001, "num": 2,
                                        "at_psf": []}}
    if design == "random":
        config["analysis"]["replicates"] = 1
    return validate_config(config)


def boomrisk_estimate(scenario):
    """P_b and its claimed CoV from the study's estimator (the nominal fragility point at the median)."""
    columns = solve_samples(scenario, sample_shard(scenario, 0))
    data = {"dmf": columns["dmf"], "load_duration_s": columns["load_duration_s"], "pane_class": columns["pane_class"]}
    table = fragility_table(data, scenario.panes, scenario.weakened, scenario.overpressure, scenario.analysis,
                            scenario.replicates)
    median = scenario.overpressure[0].ppf(np.array([0.5]))[0]
    row = table[(table["curve"] == "nominal") & (table["pane_class"] == "all")]
    row = row.iloc[int(np.argmin(np.abs(row["overpressure_psf"] - median)))]
    return float(row["p"]), float(row["relative_half_width"]) / 1.96


def find_median(config, level):
    """The nominal median overpressure (psf) at which boomrisk's P_b is ``level`` (a 2^16-sample study)."""
    low, high = 0.2, 60.0
    for _ in range(40):
        mid = math.sqrt(low * high)
        p, _ = boomrisk_estimate(scenario_at(config, mid, 2**16, 1))
        low, high = (mid, high) if p < level else (low, mid)
        if high / low < 1.002:
            break
    return math.sqrt(low * high)


def bench_boomrisk(config, median, repeats, sizes):
    rows = []
    for n in sizes:
        estimates, claimed = [], []
        for seed in range(repeats):
            p, cov = boomrisk_estimate(scenario_at(config, median, n, 1000 + seed))
            estimates.append(p)
            claimed.append(cov)
        spread = statistics.stdev(estimates) / statistics.mean(estimates)
        rows.append({"calls": n, "p": statistics.mean(estimates), "claimed_cov": statistics.median(claimed),
                     "spread_cov": spread, "repeats": repeats})
        if spread <= TARGET_COV and statistics.median(claimed) <= TARGET_COV:
            break
    return rows


def bench_crude(config, median, level, repeats):
    n = int(math.ceil((1 - level) / (TARGET_COV**2 * level)))
    estimates = []
    for seed in range(repeats):
        scenario = scenario_at(config, median, n, 5000 + seed, design="random")
        columns = solve_samples(scenario, sample_shard(scenario, 0))
        estimates.append(float(np.mean(columns["broken"])))
        del columns
    return {"calls": n, "p": statistics.mean(estimates), "claimed_cov": TARGET_COV,
            "spread_cov": statistics.stdev(estimates) / statistics.mean(estimates), "repeats": repeats}


class LimitState:
    """g(U) = ln R - ln L* over uniforms: the scenario's inputs, then the strength and weakened-state uniforms."""

    def __init__(self, scenario):
        self.scenario = scenario
        self.inputs = sensitivity_inputs(scenario)
        self.calls = 0

    @property
    def dimension(self):
        return len(self.inputs) + 2

    def __call__(self, u):
        u = np.clip(np.asarray(u, dtype=float), 2.0**-53, 1 - 2.0**-53)
        self.calls += u.shape[0]
        scenario = self.scenario
        columns = solve_samples(scenario, inputs_from_uniforms(scenario, u[:, :len(self.inputs)]))
        panes = scenario.panes
        k = columns["pane_class"].astype(np.int64)
        reference = np.array([p.reference_s for p in panes])[k]
        exponent = np.array([p.duration_exponent for p in panes])[k]
        scale = np.array([p.scale_pa for p in panes])[k]
        shape = np.array([p.shape for p in panes])[k]
        log_load = np.log(columns["load_pa"]) + np.log(columns["load_duration_s"] / reference) / exponent
        strength_u = u[:, -2]
        log_strength = np.log(scale) + np.log(-np.log1p(-strength_u)) / shape
        pre = scenario.weakened
        log_strength = np.where(u[:, -1] < pre["share"], log_strength + math.log(pre["strength_factor"]),
                                log_strength)
        return (log_strength - log_load)[:, None]


def bench_subset(config, median, repeats, per_step=2000):
    import openturns as ot

    estimates, claimed, calls = [], [], []
    for seed in range(repeats):
        limit = LimitState(scenario_at(config, median, 256, 1))
        ot.RandomGenerator.SetSeed(7000 + seed)
        model = ot.PythonFunction(limit.dimension, 1, func_sample=lambda x: limit(np.asarray(x)))
        inputs = ot.RandomVector(ot.JointDistribution([ot.Uniform(0.0, 1.0)] * limit.dimension))
        event = ot.ThresholdEvent(ot.CompositeRandomVector(model, inputs), ot.Less(), 0.0)
        algo = ot.SubsetSampling(event)
        algo.setMaximumOuterSampling(1)
        algo.setBlockSize(per_step)
        algo.setConditionalProbability(0.1)
        algo.run()
        result = algo.getResult()
        estimates.append(result.getProbabilityEstimate())
        claimed.append(result.getCoefficientOfVariation())
        calls.append(limit.calls)
    mean = statistics.mean(estimates)
    spread = statistics.stdev(estimates) / mean if repeats > 1 and mean > 0 else math.nan
    return {"calls_per_run": statistics.mean(calls), "p": mean, "claimed_cov": statistics.median(claimed),
            "spread_cov": spread, "repeats": repeats}


def bench_form(config, level):
    """FORM on the continuous sub-case, against boomrisk's estimate of the same sub-case."""
    import openturns as ot

    smooth = copy.deepcopy(config)
    smooth["boom"]["u"] = {"value": 0.0}
    smooth["boom"].pop("delay", None)
    smooth["glass"]["panes"] = [{**smooth["glass"]["panes"][1], "share": 1.0}]
    smooth["glass"].pop("weakened", None)
    median = find_median(smooth, level)
    reference, _ = boomrisk_estimate(scenario_at(smooth, median, 2**16, 3))
    limit = LimitState(scenario_at(smooth, median, 256, 1))
    model = ot.PythonFunction(limit.dimension, 1, func_sample=lambda x: limit(np.asarray(x)))
    distribution = ot.JointDistribution([ot.Uniform(0.0, 1.0)] * limit.dimension)
    event = ot.ThresholdEvent(ot.CompositeRandomVector(model, ot.RandomVector(distribution)), ot.Less(), 0.0)
    solver = ot.Cobyla()
    solver.setMaximumCallsNumber(5000)
    solver.setStartingPoint(distribution.getMean())  # the start: the inputs' medians
    algo = ot.FORM(solver, event)
    start = time.perf_counter()
    algo.run()
    p = algo.getResult().getEventProbability()
    return {"median_psf": median, "p_form": p, "calls": limit.calls, "p_boomrisk": reference,
            "seconds": time.perf_counter() - start}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats (a smoke run)")
    parser.add_argument("--record", help="write <record>.json and <record>.md")
    args = parser.parse_args()
    repeats_b, repeats_s = (5, 3) if args.quick else (20, 10)
    config = base_config()
    results = []
    for level in LEVELS:
        start = time.perf_counter()
        median = find_median(config, level)
        ours = bench_boomrisk(config, median, repeats_b, sizes=[2**k for k in range(7, 19)])
        row = {"level": level, "median_psf": median, "boomrisk": ours}
        if level >= 1e-4:
            row["crude"] = bench_crude(config, median, level, 3 if args.quick else 5)
        else:
            row["crude"] = {"calls": int(math.ceil((1 - level) / (TARGET_COV**2 * level))), "analytic": True}
        row["subset"] = bench_subset(config, median, repeats_s if level >= 1e-6 else 3)
        s = row["subset"]
        cov = s["spread_cov"] if math.isfinite(s["spread_cov"]) else s["claimed_cov"]
        s["calls_to_cov"] = s["calls_per_run"] * (cov / TARGET_COV) ** 2
        row["seconds"] = time.perf_counter() - start
        results.append(row)
        print(f"P_b ~ {level:.0e} (median {median:.3g} psf): boomrisk {ours[-1]['calls']} calls "
              f"(spread CoV {ours[-1]['spread_cov']:.3f}), subset {s['calls_to_cov']:.0f} "
              f"(CoV {cov:.2f} at {s['calls_per_run']:.0f}), crude {row['crude']['calls']:.3g}  [{row['seconds']:.0f} s]")
    form = bench_form(config, 1e-6)
    print(f"FORM (continuous sub-case at 1e-6): P {form['p_form']:.3g} in {form['calls']} calls; boomrisk "
          f"{form['p_boomrisk']:.3g}")
    lines = ["| P_b (nominal median) | method | solver calls to CoV 0.1 | estimate | claimed CoV | spread of repeats "
             "(CoV, repeats) |", "|---|---|---:|---:|---:|---:|"]
    for row in results:
        head = f"{row['level']:.0e} ({row['median_psf']:.3g} psf)"
        ours = row["boomrisk"][-1]
        lines.append(f"| {head} | boomrisk | {ours['calls']:,} | {ours['p']:.3g} | {ours['claimed_cov']:.3f} | "
                     f"{ours['spread_cov']:.3f} ({ours['repeats']}) |")
        s = row["subset"]
        lines.append(f"| | OpenTURNS SubsetSampling | {s['calls_to_cov']:,.0f} | {s['p']:.3g} | {s['claimed_cov']:.3f} | "
                     f"{s['spread_cov']:.3f} ({s['repeats']}) at {s['calls_per_run']:,.0f} calls |")
        c = row["crude"]
        if c.get("analytic"):
            lines.append(f"| | crude Monte Carlo | {c['calls']:,} (analytic) | | 0.1 | |")
        else:
            lines.append(f"| | crude Monte Carlo | {c['calls']:,} | {c['p']:.3g} | 0.1 | {c['spread_cov']:.3f} "
                         f"({c['repeats']}) |")
        lines.append(f"| | ratio subset / boomrisk | {s['calls_to_cov'] / ours['calls']:,.0f} | | | |")
    lines.append("")
    lines.append(f"FORM on the continuous sub-case (median {form['median_psf']:.3g} psf): P = {form['p_form']:.3g} "
                 f"in {form['calls']:,} calls; boomrisk on the same sub-case {form['p_boomrisk']:.3g} (2^16 samples).")
    table = "\n".join(lines)
    print(table)
    if args.record:
        machine = {"python": platform.python_version(), "system": platform.platform(),
                   "processor": platform.processor() or platform.machine()}
        Path(f"{args.record}.json").write_text(json.dumps({"machine": machine, "levels": results, "form": form},
                                                          indent=1) + "\n")
        Path(f"{args.record}.md").write_text(f"# Rare breakage probabilities: solver calls to CoV 0.1\n\n"
                                             f"Machine: {machine}\n\n{table}\n")


if __name__ == "__main__":
    main()
