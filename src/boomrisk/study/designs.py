"""Sampling designs (random, Latin hypercube, scrambled Sobol) as uniforms in (0, 1), in replicates.

Reproducibility: every random number is drawn from a stream keyed by the root
seed and a fixed tag (numpy SeedSequence spawn keys, :mod:`boomrisk.study.streams`), in blocks of
sample ids, never by shard. A shard [lo, hi) takes exactly the rows [lo, hi) of the one
design of all ``samples`` rows (:func:`split_range` cuts them into contiguous parts), so the tables do not
depend on how many shards or cores produce them.

* random: uniforms from block streams ``(seed, spawn_key=(0, block))``.
* lhs: x_ij = (pi_j(i) + U_ij) / n, a permutation per dimension from stream
  ``(seed, (1, j))`` and jitter from block streams ``(seed, (2, block))``.
* sobol: scipy.stats.qmc.Sobol, scrambled from stream ``(seed, (3,))``,
  fast-forwarded to ``lo`` (n must be a power of two for its balance properties).

Replicates (``analysis.replicates`` = R, design version 2): the n samples are R independent
designs of n / R points, sample i in replicate i // (n / R), each with its own scramble or
permutations, so that mean-type estimates get a Student-t interval over R independent
replicate means. R = 1 is the single design above (design version 1). The mapping from these
uniforms to a study's inputs is :mod:`boomrisk.study.sampling`'s.

References
----------
.. [1] numpy, "Parallel random number generation" (SeedSequence spawning).
.. [2] A. B. Owen, "Scrambling Sobol' and Niederreiter-Xing points", J. Complexity 14, 1998.
"""

from __future__ import annotations

import numpy as np

from boomrisk._validation import range_message
from boomrisk.study.parameter import ScenarioError
from boomrisk.study.streams import (
    LHS_JITTER,
    LHS_PERMUTATION,
    RANDOM_BLOCK,
    REPLICATE_LHS_PERMUTATION,
    REPLICATE_SOBOL_SCRAMBLE,
    SOBOL_SCRAMBLE,
    STUDY,
    design_key,
)

__all__ = ["BLOCK", "unit_design", "split_range"]


#: Samples per random block: the unit of the random streams.
BLOCK = 8192


# Uniforms are kept inside (0, 1) so that inverse CDFs stay finite.
_EPS = 2.0**-53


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

    Returns
    -------
    ndarray, shape (hi - lo, d)
        The rows' uniforms, clipped to [2^-53, 1 - 2^-53] so that inverse CDFs stay finite
        (``docs/user-guide/designs.md``).

    Raises
    ------
    ValueError
        An unknown ``design`` (when d > 0).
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


def split_range(total: int, parts: int, part: int) -> tuple[int, int]:
    """Rows [lo, hi) of part ``part`` of ``total`` rows cut into ``parts`` contiguous parts differing by at most one.

    The first ``total mod parts`` parts take one row more than the others.

    Parameters
    ----------
    total : int
        Rows to cut (a study's samples, the Saltelli design's rows).
    parts : int
        How many parts (shards), >= 1.
    part : int
        The part wanted, in [0, parts).

    Returns
    -------
    lo, hi : int
        The part's first row and one past its last.

    Raises
    ------
    ScenarioError
        ``part`` outside [0, parts) (the message names it as a shard).
    """
    if not 0 <= part < parts:
        raise ScenarioError(range_message("shard", part, 0, parts - 1))
    base, extra = divmod(total, parts)
    lo = part * base + min(part, extra)
    return lo, lo + base + (1 if part < extra else 0)
