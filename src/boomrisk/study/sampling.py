"""Sampling designs (random, Latin hypercube, scrambled Sobol) and the sample tables of a shard.

Reproducibility: every random number is drawn from a stream keyed by the root
seed and a fixed tag (numpy SeedSequence spawn keys), in blocks of sample ids,
never by shard. A shard [lo, hi) takes exactly the rows [lo, hi) of the one
design of all ``samples`` rows, so the tables do not depend on how many shards
or cores produce them.

* random: uniforms from block streams ``(seed, spawn_key=(0, block))``.
* lhs: x_ij = (pi_j(i) + U_ij) / n, a permutation per dimension from stream
  ``(seed, (1, j))`` and jitter from block streams ``(seed, (2, block))``.
* sobol: scipy.stats.qmc.Sobol, scrambled from stream ``(seed, (3,))``,
  fast-forwarded to ``lo`` (n must be a power of two for its balance properties).

Replicates (``analysis.replicates`` = R, design version 2): the n samples are R independent
designs of n / R points, sample i in replicate i // (n / R), each with its own scramble or
permutations, so that mean-type estimates get a Student-t interval over R independent
replicate means. R = 1 is the single design above (design version 1).

Each sampled parameter takes one dimension, in the order of
:data:`boomrisk.study.parameter.PARAMETER_DOMAINS`, then each optional effect takes one
more for its presence (U < probability means present).

References
----------
.. [1] numpy, "Parallel random number generation" (SeedSequence spawning).
.. [2] A. B. Owen, "Scrambling Sobol' and Niederreiter-Xing points", J. Complexity 14, 1998.
"""

from __future__ import annotations

import numpy as np

from boomrisk.study.parameter import BREAKAGE_FIELDS, OPTIONAL_EFFECTS
from boomrisk.study.scenario import Scenario
from boomrisk.study.streams import (
    BREAKAGE,
    LHS_JITTER,
    LHS_PERMUTATION,
    RANDOM_BLOCK,
    REPLICATE_LHS_PERMUTATION,
    REPLICATE_SOBOL_SCRAMBLE,
    SOBOL_SCRAMBLE,
    STUDY,
    design_key,
)

__all__ = ["BLOCK", "design_dimensions", "breakage_dimensions", "unit_design", "sample_shard", "sample_breakage",
           "apply_flight", "FLIGHT_COLUMNS", "parameter_values", "with_presence", "pane_classes", "pane_frequency_hz",
           "damped_frequency_hz", "add_effect_flags"]

#: Samples per random block: the unit of the random streams.
BLOCK = 8192

# Uniforms are kept inside (0, 1) so that inverse CDFs stay finite.
_EPS = 2.0**-53

COLUMNS = {  # sample-table column of each scenario field
    "boom.s": "s",
    "boom.r": "r",
    "boom.u": "u",
    "boom.h": "h",
    "boom.delay": "delay",
    "boom.amp": "amp",
    "boom.positive_duration_s": "positive_duration_s",
    "window.damping": "damping",
    "window.frequency_hz": "frequency_hz",
    "flight.mach": "mach",
    "flight.altitude_m": "altitude_m",
    "flight.ground_elevation_m": "ground_elevation_m",
    "flight.flight_path_angle_deg": "flight_path_angle_deg",
    "flight.length_m": "length_m",
    "flight.weight_n": "weight_n",
    "flight.weight_kg": "weight_n",  # converted to N
    "flight.shape_factor": "shape_factor",
    "flight.reflection_factor": "reflection_factor",
    "flight.lateral_offset_m": "lateral_offset_m",
    "flight.carpet_position": "lateral_offset_m",  # a position in [-1, 1] across the carpet, then metres
    "flight.duration_scatter": "duration_scatter",
}

#: Columns a flight adds to a sample table (besides its inputs).
FLIGHT_COLUMNS = ("overpressure_nominal_pa", "boom_duration_s", "boom_heard", "boom_flags")


# The one mapping from design uniforms to inputs, used by the study's design, the sensitivity design
# (boomrisk.study.sensitivity) and the campaigns' nested design (boomrisk.study.campaign_design).

def parameter_values(parameter, uniform, rows: int) -> np.ndarray:
    """A parameter's values: F^-1(U) at its uniforms when sampled, else its constant ``rows`` times."""
    return parameter.ppf(uniform) if parameter.sampled else parameter.ppf(np.empty(rows))


def with_presence(field: str, parameter, values, present_uniform) -> np.ndarray:
    """An optional effect's values where it is present (its uniform below ``probability``), its absent value
    (:data:`boomrisk.study.parameter.OPTIONAL_EFFECTS`) elsewhere."""
    return np.where(present_uniform < parameter.probability, values, OPTIONAL_EFFECTS[field])


def pane_classes(panes, uniform, rows: int) -> np.ndarray:
    """The pane class (index into ``panes``) of each sample from one uniform: the inverse CDF over the classes'
    shares; class 0 everywhere when ``uniform`` is None (one class)."""
    if uniform is None:
        return np.zeros(rows, dtype=np.int64)
    shares = np.cumsum([p.share for p in panes])
    return np.minimum(np.searchsorted(shares / shares[-1], uniform, side="right"), len(panes) - 1)


def pane_frequency_hz(panes, index, factor) -> np.ndarray:
    """The window frequency from the pane: the class's plate frequency f11 (Hz) times the frequency factor."""
    return np.array([p.frequency_hz for p in panes])[index] * factor


def damped_frequency_hz(frequency_hz, damping) -> np.ndarray:
    """f_d = f_n sqrt(1 - delta^2), Hz (spec section 3: nu = f_d tau')."""
    return frequency_hz * np.sqrt(1.0 - damping ** 2)


def add_effect_flags(table: dict) -> dict:
    """``peaked`` (spikes present: u > 0 and h > 0) and ``repeated`` (a second wave: finite delay, amp > 0)."""
    table["peaked"] = (table["u"] > 0) & (table["h"] > 0)
    table["repeated"] = np.isfinite(table["delay"]) & (table["amp"] > 0)
    return table


def design_dimensions(scenario: Scenario) -> list[str]:
    """The design's dimensions: sampled fields, then ``present:<field>`` per optional effect."""
    dims = [f for f, p in scenario.parameters.items() if p.sampled and f not in BREAKAGE_FIELDS]
    dims += [f"present:{f}" for f, p in scenario.parameters.items() if f in OPTIONAL_EFFECTS and p.probability < 1]
    return dims


def breakage_dimensions(scenario: Scenario) -> list[str]:
    """The breakage design's dimensions: its sampled fields, the pane class (if several), the uniform of ``broken``."""
    if not scenario.breakage:
        return []
    dims = [f for f, p in scenario.parameters.items() if p.sampled and f in BREAKAGE_FIELDS]
    if len(scenario.panes) > 1:
        dims.append("pane_class")
    return dims + ["broken"]


def _block_uniforms(seed, tag, lo, hi, d, stream=STUDY):
    out = np.empty((hi - lo, d))
    for block in range(lo // BLOCK, (hi - 1) // BLOCK + 1):
        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=design_key(stream, tag, block)))
        values = rng.random((BLOCK, d))
        start, stop = max(lo, block * BLOCK), min(hi, (block + 1) * BLOCK)
        out[start - lo : stop - lo] = values[start - block * BLOCK : stop - block * BLOCK]
    return out


def unit_design(design: str, seed: int, n: int, d: int, lo: int, hi: int, stream: int = STUDY,
                replicates: int = 1) -> np.ndarray:
    """Rows [lo, hi) of an n-point design in [0, 1)^d, made of ``replicates`` independent designs.

    With R replicates, row i belongs to replicate k = i // (n / R) at index j = i mod (n / R);
    replicate k is an (n / R)-point design with its own scramble (Sobol, seed tag (4, k)) or
    permutations (LHS, tags (5, k, j)), so that replicate means are independent and
    identically distributed whatever the shards (randomised QMC, Owen [2]). R = 1 is the
    single design of design version 1, bit for bit.

    Parameters
    ----------
    design : {'random', 'lhs', 'sobol'}
    seed : int
        Root seed.
    n : int
        Points in the whole design.
    d : int
        Dimensions.
    lo, hi : int
        The rows wanted.
    stream : int
        0 for the study's design; another number for an independent design of the same kind
        over the same sample ids (the breakage design is :data:`boomrisk.study.streams.BREAKAGE`; every key: :mod:`boomrisk.study.streams`).
    replicates : int
        R, a divisor of n.
    """
    if d == 0:
        return np.empty((hi - lo, 0))
    if replicates > 1:
        m = n // replicates
        parts = []
        for k in range(lo // m, (hi - 1) // m + 1):
            a, b = max(lo, k * m), min(hi, (k + 1) * m)
            parts.append(_replicate_design(design, seed, m, d, k, a - k * m, b - k * m, k * m, stream))
        return np.concatenate(parts)
    if design == "random":
        u = _block_uniforms(seed, RANDOM_BLOCK, lo, hi, d, stream)
    elif design == "lhs":
        jitter = _block_uniforms(seed, LHS_JITTER, lo, hi, d, stream)
        u = np.empty((hi - lo, d))
        for j in range(d):
            perm = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=design_key(stream, LHS_PERMUTATION, j))).permutation(n)
            u[:, j] = (perm[lo:hi] + jitter[:, j]) / n
    elif design == "sobol":
        u = _sobol_rows(d, design_key(stream, SOBOL_SCRAMBLE), seed, lo, hi)
    else:
        raise ValueError(f"design = {design!r} is not one of random, lhs, sobol")
    return np.clip(u, _EPS, 1.0 - _EPS)


def _replicate_design(design, seed, m, d, k, lo, hi, offset, stream):
    """Rows [lo, hi) of replicate k (an m-point design) whose row 0 is sample id ``offset``."""
    if design == "random":
        u = _block_uniforms(seed, RANDOM_BLOCK, offset + lo, offset + hi, d, stream)
    elif design == "lhs":
        jitter = _block_uniforms(seed, LHS_JITTER, offset + lo, offset + hi, d, stream)
        u = np.empty((hi - lo, d))
        for j in range(d):
            perm = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=design_key(stream, REPLICATE_LHS_PERMUTATION, k, j))).permutation(m)
            u[:, j] = (perm[lo:hi] + jitter[:, j]) / m
    elif design == "sobol":
        u = _sobol_rows(d, design_key(stream, REPLICATE_SOBOL_SCRAMBLE, k), seed, lo, hi)
    else:
        raise ValueError(f"design = {design!r} is not one of random, lhs, sobol")
    return np.clip(u, _EPS, 1.0 - _EPS)


def _sobol_rows(d, key, seed, lo, hi):
    import warnings

    from scipy.stats import qmc

    engine = qmc.Sobol(d, scramble=True, rng=np.random.default_rng(np.random.SeedSequence(seed, spawn_key=key)))
    if lo:
        engine.fast_forward(lo)
    with warnings.catch_warnings():
        # A shard takes rows [lo, hi) of a whole design whose size is a power of two; scipy
        # warns about the part's size, which does not matter for the whole.
        warnings.filterwarnings("ignore", message="The balance properties of Sobol")
        return engine.random(hi - lo)


def apply_flight(scenario: Scenario, table: dict) -> dict:
    """A flight's boom per sample (boomrisk.physics.flight): nominal overpressure, durations, heard, flags.

    ``table`` holds the flight's inputs (and s, r) as columns; the carpet position (in [-1, 1])
    becomes a lateral offset over the sample's chart-valid half-width. Fills
    ``positive_duration_s`` = (1 + r) dt eta / (s + 2r), with dt the flight's total duration
    and eta the duration scatter (flight.md 1), and the :data:`FLIGHT_COLUMNS`. With
    ``beyond_chart: drop`` an uncharted boom counts as not heard.
    """
    from boomrisk.physics.flight import WEIGHT_KG_TO_N, carlson_boom, carpet_half_widths, positive_phase_duration

    if "flight.weight_kg" in scenario.parameters:
        table["weight_n"] = table["weight_n"] * WEIGHT_KG_TO_N
    if "flight.carpet_position" in scenario.parameters:
        valid, _ = carpet_half_widths(table["mach"], table["altitude_m"], table["ground_elevation_m"])
        table["lateral_offset_m"] = table["lateral_offset_m"] * valid
    klass = scenario.aircraft_class
    boom = carlson_boom(table["mach"], table["altitude_m"], table["length_m"], table["weight_n"],
                        aircraft_class=klass, shape=None if klass else table["shape_factor"],
                        ground_m=table["ground_elevation_m"], lateral_offset_m=table["lateral_offset_m"],
                        flight_path_deg=table["flight_path_angle_deg"], reflection_factor=table["reflection_factor"],
                        distance=False)
    heard = boom.heard.copy()
    if scenario.config["flight"]["beyond_chart"] == "drop":
        heard &= (boom.flags & 1) == 0
    table["overpressure_nominal_pa"] = np.where(heard, boom.overpressure_pa, 0.0)
    table["boom_duration_s"] = boom.duration_s
    table["boom_heard"] = heard
    table["boom_flags"] = boom.flags.astype(np.int16)
    table["positive_duration_s"] = positive_phase_duration(boom.duration_s * table["duration_scatter"], table["s"],
                                                           table["r"])
    return table


def sample_breakage(scenario: Scenario, lo: int, hi: int, nominal_pa=None) -> dict:
    """Overpressure (Pa), pane class (index), frequency factor, the pane frequency, the uniform of ``broken``.

    With a flight the overpressure is ``nominal_pa`` (the flight's, per sample) times the sampled scatter.
    """
    dims = breakage_dimensions(scenario)
    u = unit_design(scenario.design, scenario.seed, scenario.samples, len(dims), lo, hi, BREAKAGE,
                    scenario.replicates)
    column = {name: u[:, k] for k, name in enumerate(dims)}
    pressure, to_pa = scenario.overpressure
    rows = hi - lo
    if scenario.flight:
        scatter = parameter_values(pressure, column.get(pressure.field), rows)
        out = {"overpressure_scatter": scatter, "overpressure_pa": scatter * nominal_pa}
    else:
        out = {"overpressure_pa": parameter_values(pressure, column.get(pressure.field), rows) * to_pa}
    index = pane_classes(scenario.panes, column.get("pane_class"), rows)
    out["pane_class"] = index.astype(np.int16)
    if scenario.frequency_from_pane:
        factor = scenario.parameters["window.frequency_factor"]
        out["frequency_factor"] = parameter_values(factor, column.get(factor.field), rows)
        out["frequency_hz"] = pane_frequency_hz(scenario.panes, index, out["frequency_factor"])
    out["broken_uniform"] = column["broken"]
    return out


def sample_shard(scenario: Scenario, shard: int) -> dict:
    """The sampled inputs of one shard as columns {name: array}: a row per sample (population mode: with nu).

    Columns: ``sample`` (global id), one per signature/window parameter,
    ``peaked`` and ``repeated`` (effect present), and in population mode
    ``nu = f_n sqrt(1 - delta^2) tau'`` (spec section 3). With breakage, from the breakage
    design: ``overpressure_pa``, ``pane_class`` (index into the scenario's panes), the uniform
    behind ``broken``, and, when the frequency comes from the pane, ``frequency_factor`` and
    ``frequency_hz`` = f11 of the class times the factor.
    """
    lo, hi = scenario.shard_range(shard)
    dims = design_dimensions(scenario)
    u = unit_design(scenario.design, scenario.seed, scenario.samples, len(dims), lo, hi,
                    replicates=scenario.replicates)
    column_of = {name: k for k, name in enumerate(dims)}
    table = {"sample": np.arange(lo, hi, dtype=np.int64)}
    for field, parameter in scenario.parameters.items():
        if field in BREAKAGE_FIELDS:
            continue
        values = parameter_values(parameter, u[:, column_of[field]] if parameter.sampled else None, hi - lo)
        presence = column_of.get(f"present:{field}")
        if presence is not None:
            values = with_presence(field, parameter, values, u[:, presence])
        table[COLUMNS[field]] = values.astype(float)
    add_effect_flags(table)
    if scenario.flight:
        apply_flight(scenario, table)
    if scenario.breakage:
        table.update(sample_breakage(scenario, lo, hi, table.get("overpressure_nominal_pa")))
    if scenario.mode == "population":
        table["nu"] = damped_frequency_hz(table["frequency_hz"], table["damping"]) * table["positive_duration_s"]
    return table
