"""Benchmark: the exact DMF solver against the usual alternatives, on the same cases, in one run.

Methods timed
-------------
* boomrisk.dmf: exact, compiled, both cores.
* lfilter (Smallwood-style ramp-invariant filter): the load sampled at 10 or 50
  points per damped period, filtered with the first-order-hold (ramp-invariant)
  discretisation of the SDOF system (scipy.signal.cont2discrete 'foh'), one
  lfilter call per group of loads sharing one frequency and damping
  (vectorised along the group), DMF = max |y| over the samples. Timed with the
  (vectorised) sampling of the loads, and again with the filtering alone.
* scipy.signal.lsim per case, the load sampled at 50 points per period.
* scipy.integrate.solve_ivp (DOP853, rtol 1e-10) per case, dense output sampled
  at 200 points per period.

Cases: combined signatures with every effect present: s ~ U(1.6, 2.2),
r ~ U(0, 0.5), u ~ U(0.05, 0.2), h = 0.5, a repeated wave with delay ~ U(0.2, 4)
and amp ~ U(0.2, 1), damping ~ U(0.005, 0.1), nu ~ U(0.05, 3).

Prints, for each method: median time of its batch, evaluations per second,
worst absolute error against boomrisk, and boomrisk's throughput over its own.
Usage: python benchmarks/bench_solver.py [--quick] [--big]
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np
from numba import get_num_threads
from scipy import signal
from scipy.integrate import solve_ivp

import boomrisk as br
from boomrisk.physics.signatures import MAX_SEGMENTS, n_wave, nwave_segments


def draw_cases(rng, n, nu=None, omega_tau=None):
    cases = dict(
        s=rng.uniform(1.6, 2.2, n),
        r=rng.uniform(0.0, 0.5, n),
        u=rng.uniform(0.05, 0.2, n),
        h=np.full(n, 0.5),
        delay=rng.uniform(0.2, 4.0, n),
        amp=rng.uniform(0.2, 1.0, n),
        damping=rng.uniform(0.005, 0.1, n),
    )
    if omega_tau is not None:  # one shared frequency (and damping) for the whole group
        cases["damping"][:] = cases["damping"][0]
        cases["nu"] = omega_tau * (1 + cases["r"]) / (2 * np.pi)
    else:
        cases["nu"] = rng.uniform(0.05, 3.0, n) if nu is None else nu
    return cases


def solve_ours(cases):
    kw = {k: v for k, v in cases.items() if k != "nu"}
    return br.dmf(cases["nu"], **kw).total


def median_time(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), out


def sampled_loads(cases, dt, t_stop):
    """Loads of a group sampled on a common grid 0, dt, ..., t_stop (units of tau), vectorised.

    Each load is a sum of jumps and ramps starting at its breakpoints; the sum
    is accumulated over breakpoints with numpy arrays (cases x samples).
    """
    t = np.arange(0.0, t_stop + dt, dt)
    n = cases["s"].size
    seg = np.empty((n, 3, MAX_SEGMENTS))
    counts = np.empty(n, dtype=int)
    for k in range(n):
        counts[k] = nwave_segments(cases["s"][k], cases["r"][k], cases["u"][k], cases["h"][k], *seg[k])
    loads = np.zeros((n, t.size))
    for copy, shift, scale in ((0, np.zeros(n), np.ones(n)), (1, cases["delay"], cases["amp"])):
        prev_end = np.zeros(n)
        prev_slope = np.zeros(n)
        for j in range(counts.max()):
            active = j < counts
            start = seg[:, 0, j] + shift
            jump = np.where(active, seg[:, 1, j] - (prev_end if j else 0.0), 0.0)
            dslope = np.where(active, seg[:, 2, j] - prev_slope, 0.0)
            lag = t[None, :] - start[:, None]
            loads += scale[:, None] * np.where(lag >= 0, jump[:, None] + dslope[:, None] * lag, 0.0)
            if j + 1 < counts.max():
                length = seg[:, 0, j + 1] - seg[:, 0, j]
                prev_end = np.where(active, seg[:, 1, j] + seg[:, 2, j] * length, prev_end)
                prev_slope = np.where(active, seg[:, 2, j], prev_slope)
    return t, loads


def ramp_invariant_dmf(loads, dt, omega_tau, damping):
    """Max |X| of the SDOF response to sampled loads: ramp-invariant (foh) filter."""
    om = omega_tau / np.sqrt(1 - damping**2)
    A = np.array([[0.0, 1.0], [-(om**2), -2 * damping * om]])
    B = np.array([[0.0], [om**2]])
    C = np.array([[1.0, 0.0]])
    ad, bd, cd, dd, _ = signal.cont2discrete((A, B, C, np.zeros((1, 1))), dt, method="foh")
    num, den = signal.ss2tf(ad, bd, cd, dd)
    y = signal.lfilter(num[0], den, loads, axis=1)
    return np.max(np.abs(y), axis=1)


def sample_groups(groups, samples_per_period):
    """Sampled loads of each group: (loads, dt, omega_tau, damping)."""
    out = []
    for cases, omega_tau in groups:
        period = 2 * np.pi / omega_tau
        dt = period / samples_per_period
        t_stop = np.max(cases["delay"] + cases["s"] + 2 * cases["r"] + cases["u"]) + 1.5 * period
        _, loads = sampled_loads(cases, dt, t_stop)
        out.append((loads, dt, omega_tau, cases["damping"][0]))
    return out


def filter_groups(sampled):
    return np.concatenate([ramp_invariant_dmf(*group) for group in sampled])


def lfilter_method(groups, samples_per_period):
    return filter_groups(sample_groups(groups, samples_per_period))


def lsim_case(sig, omega_tau, damping):
    om = omega_tau / np.sqrt(1 - damping**2)
    period = 2 * np.pi / omega_tau
    t_stop = sig.end_time + 1.5 * period
    t = np.arange(0.0, t_stop, period / 50)  # lsim needs equal steps
    system = signal.lti([[0.0, 1.0], [-(om**2), -2 * damping * om]], [[0.0], [om**2]], [[1.0, 0.0]], [[0.0]])
    _, y, _ = signal.lsim(system, sig.pressure(t), t)
    return np.max(np.abs(y))


def ode_case(sig, omega_tau, damping):
    om = omega_tau / np.sqrt(1 - damping**2)
    period = 2 * np.pi / omega_tau
    t_stop = sig.end_time + 1.5 * period

    def rhs(t, y):
        return [y[1], om**2 * (sig.pressure(np.array(t)) - y[0]) - 2 * damping * om * y[1]]

    sol = solve_ivp(rhs, (0.0, t_stop), [0.0, 0.0], method="DOP853", rtol=1e-10, atol=1e-12,
                    dense_output=True, max_step=period / 20)
    t = np.linspace(0.0, t_stop, int(200 * t_stop / period) + 2)
    return np.max(np.abs(sol.sol(t)[0]))


def per_case(method, cases, count):
    out = np.empty(count)
    for k in range(count):
        sig = n_wave(cases["s"][k], cases["r"][k], cases["u"][k], cases["h"][k], cases["delay"][k], cases["amp"][k])
        omega_tau = 2 * np.pi * cases["nu"][k] / (1 + cases["r"][k])
        out[k] = method(sig, omega_tau, cases["damping"][k])
    return out


def row(name, seconds, count, error, ours_rate):
    rate = count / seconds
    err = "-" if error is None else f"{error:.2e}"
    ratio = "1" if error is None else f"{ours_rate / rate:,.0f}x"
    print(f"{name:<34} {seconds:>10.4f} {count:>9d} {rate:>14,.0f} {err:>12} {ratio:>12}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller batches (for a smoke test)")
    parser.add_argument("--big", action="store_true", help="also solve 10 million cases in chunks, reporting peak memory")
    args = parser.parse_args()
    rng = np.random.default_rng(20261214)
    n_mix = 200_000 if args.quick else 1_000_000
    repeats = 3 if args.quick else 7

    print(f"boomrisk {br.__version__}, numba threads: {get_num_threads()}")
    mix = draw_cases(rng, n_mix)
    solve_ours({k: v[:1000] for k, v in mix.items()})  # compile / load the cache
    t_mix, _ = median_time(lambda: solve_ours(mix), repeats)
    ours_rate = n_mix / t_mix

    # Groups sharing one frequency and damping, for the filter method (its best case).
    n_groups, group_size = (8, 500) if args.quick else (20, 2000)
    omegas = rng.uniform(2 * np.pi * 0.05, 2 * np.pi * 3.0 / 1.25, n_groups)
    groups = [(draw_cases(rng, group_size, omega_tau=w), w) for w in omegas]
    grouped = {k: np.concatenate([g[0][k] for g in groups]) for k in groups[0][0]}
    t_grouped, exact = median_time(lambda: solve_ours(grouped), repeats)

    print(f"\n{'method':<34} {'median s':>10} {'cases':>9} {'evals/s':>14} {'max |err|':>12} {'ours/theirs':>12}")
    row("boomrisk.dmf (1M mix)", t_mix, n_mix, None, ours_rate)
    row("boomrisk.dmf (grouped cases)", t_grouped, exact.size, 0.0, ours_rate)
    for spp in (10, 50):
        t_f, approx = median_time(lambda: lfilter_method(groups, spp), max(1, repeats // 3))
        row(f"lfilter ramp-invariant, {spp}/period", t_f, exact.size, np.max(np.abs(approx - exact)), ours_rate)
        rel = np.abs(approx - exact) / exact
        print(f"{'':<34} relative error: median {np.median(rel):.2%}, worst {rel.max():.2%}")
        sampled = sample_groups(groups, spp)
        t_only, _ = median_time(lambda: filter_groups(sampled), max(1, repeats // 3))
        row("  the same, filtering only", t_only, exact.size, np.max(np.abs(approx - exact)), ours_rate)

    n_slow = 20 if args.quick else 60
    for name, method in (("scipy.signal.lsim per case", lsim_case), ("solve_ivp DOP853 per case", ode_case)):
        t_s, approx = median_time(lambda: per_case(method, grouped, n_slow), 1)
        row(name, t_s, n_slow, np.max(np.abs(approx - exact[:n_slow])), ours_rate)

    if args.big:
        n_big, chunk = 10_000_000, 1_000_000
        t0 = time.perf_counter()
        worst = 0.0
        for start in range(0, n_big, chunk):
            cases = draw_cases(np.random.default_rng([start, 1]), chunk)
            worst = max(worst, float(solve_ours(cases).max()))
        seconds = time.perf_counter() - t0
        peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        print(f"\n10M cases in chunks of 1M: {seconds:.1f} s ({n_big / seconds:,.0f} evals/s incl. sampling), "
              f"peak RSS {peak_mb:.0f} MB, largest DMF {worst:.3f}")


if __name__ == "__main__":
    main()
