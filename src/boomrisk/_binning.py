"""Counting samples and events per bin in one compiled pass (the aggregation's hot loop)."""

from __future__ import annotations

import numpy as np
from numba import njit, prange

__all__ = ["bin_counts"]


@njit(cache=True)
def _top_power(n):
    p = 1
    while p * 2 <= n:
        p *= 2
    return p


_CHUNK = 1 << 16


@njit(cache=True, parallel=True)
def _counts(values, events, edges, n, k):
    chunks = (values.size + _CHUNK - 1) // _CHUNK
    n_part = np.zeros((chunks, n.size), dtype=np.int64)
    k_part = np.zeros((chunks, n.size), dtype=np.int64)
    for c in prange(chunks):
        _count_chunk(values, events, edges, c * _CHUNK, min(values.size, (c + 1) * _CHUNK), n_part[c], k_part[c])
    for c in range(chunks):
        n += n_part[c]
        k += k_part[c]


@njit(cache=True)
def _count_chunk(values, events, edges, start, stop, n, k):
    m = edges.size
    for i in range(start, stop):
        x = values[i]
        if not (x >= edges[0] and x < edges[m - 1]):  # also drops NaN
            continue
        # Branch-free binary search (the branch on x would be mispredicted half the time):
        # the largest lo with edges[lo] <= x.
        lo = 0
        step = _top_power(m - 1)
        while step > 0:
            probe = lo + step
            lo = probe if (probe < m and edges[probe] <= x) else lo
            step >>= 1
        n[lo] += 1
        if events[i]:
            k[lo] += 1


def bin_counts(values, events, edges):
    """Events k and trials n in each bin [edges[i], edges[i+1]); values outside (or NaN) are not counted.

    The same counts as ``np.digitize`` and ``np.bincount``, in one pass without temporaries.
    """
    edges = np.ascontiguousarray(edges, dtype=np.float64)
    n = np.zeros(edges.size - 1, dtype=np.int64)
    k = np.zeros(edges.size - 1, dtype=np.int64)
    _counts(np.ascontiguousarray(values, dtype=np.float64), np.ascontiguousarray(events, dtype=np.bool_),
            edges, n, k)
    return k, n
