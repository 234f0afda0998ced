"""Counting samples and events per bin in one compiled pass (the aggregation's hot loop)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

__all__ = ["bin_counts", "fragility_moments"]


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

    Parameters
    ----------
    values : array_like of float, shape (n,)
        The binned quantity of each sample (converted to float64). A value below ``edges[0]``, at or
        above ``edges[-1]``, or NaN falls in no bin.
    events : array_like of bool, shape (n,)
        Whether each sample is an event (e.g. its DMF exceeds the envelope).
    edges : array_like of float, shape (m + 1,)
        The bin edges, strictly increasing (each value is placed by a binary search in them).

    Returns
    -------
    k : ndarray of int64, shape (m,)
        Events in each bin.
    n : ndarray of int64, shape (m,)
        Samples (trials) in each bin.
    """
    edges = np.ascontiguousarray(edges, dtype=np.float64)
    n = np.zeros(edges.size - 1, dtype=np.int64)
    k = np.zeros(edges.size - 1, dtype=np.int64)
    _counts(np.ascontiguousarray(values, dtype=np.float64), np.ascontiguousarray(events, dtype=np.bool_),
            edges, n, k)
    return k, n


@njit(cache=True)
def _merge(n_a, mean_a, m2_a, n_b, mean_b, m2_b):
    """Chan's merge of (count, mean, sum of squared deviations) of two parts."""
    n = n_a + n_b
    if n == 0:
        return 0.0, 0.0, 0.0
    delta = mean_b - mean_a
    mean = mean_a + delta * n_b / n
    return n, mean, m2_a + m2_b + delta * delta * n_a * n_b / n


@njit(cache=True, parallel=True)
def _fragility_chunks(terms, group, groups, replicate_size, weibull, shape, x_power, log_x, share, shift, tables,
                      table_start, table_step, integrated, out):
    # One pass a chunk (Welford's update per sample), partial moments per chunk, replicate and class.
    chunks = (terms.size + _CHUNK - 1) // _CHUNK
    for c in prange(chunks):
        lo, hi = c * _CHUNK, min(terms.size, (c + 1) * _CHUNK)
        cells = out.shape[1]
        n = np.zeros(cells)
        mean = np.zeros(cells)
        m2 = np.zeros(cells)
        for i in range(lo, hi):
            g = group[i]
            cell = (i // replicate_size) * groups + g
            if integrated:
                value = _integrated_mixture(terms[i], weibull[g], shape[g], log_x, share, shift[g], tables[g],
                                            table_start[g], table_step)
            else:
                value = _mixture(terms[i], weibull[g], shape[g], x_power[g], log_x, share, shift[g])
            n[cell] += 1.0
            delta = value - mean[cell]
            mean[cell] += delta / n[cell]
            m2[cell] += delta * (value - mean[cell])
        for g in range(cells):
            out[c, g, 0], out[c, g, 1], out[c, g, 2] = n[g], mean[g], m2[g]


@njit(cache=True, inline="always")
def _mixture(term, weibull, shape, x_power, log_x, share, shift):
    """(1 - f) F + f F_weak at x: Weibull F = -expm1(-w x^beta); log-normal F = Phi(t + ln x / sigma)."""
    if weibull:
        z = term * x_power
        normal = -math.expm1(-z)
        weak = -math.expm1(-z * shift) if share > 0.0 else 0.0
    else:
        arg = term + log_x / shape
        normal = 0.5 * math.erfc(-arg / math.sqrt(2.0))
        weak = 0.5 * math.erfc(-(arg - shift) / math.sqrt(2.0)) if share > 0.0 else 0.0
    return (1.0 - share) * normal + share * weak


@njit(cache=True, inline="always")
def _read_table(s, log_g, start, step, weibull):
    """G at s from a table of ln G (boomrisk.physics.quadrature): linear in ln G, the asymptotes outside."""
    pos = (s - start) / step
    last = log_g.size - 1
    if not pos >= 0.0:  # also -inf
        return math.exp(log_g[0] + (s - start)) if weibull else 0.0
    if pos >= last:
        return math.exp(log_g[last])
    i = int(pos)
    f = pos - i
    return math.exp(log_g[i] * (1.0 - f) + log_g[i + 1] * f)


@njit(cache=True, inline="always")
def _integrated_mixture(term, weibull, shape, log_x, share, shift, log_g, start, step):
    """(1 - f) G + f G_weak at median x: the overpressure integrated out (boomrisk.physics.quadrature)."""
    if weibull:
        s = (math.log(term) if term > 0.0 else -np.inf) + shape * log_x
        normal = _read_table(s, log_g, start, step, True)
        weak = _read_table(s + math.log(shift), log_g, start, step, True) if share > 0.0 else 0.0
    else:
        arg = term + log_x / shape
        normal = _read_table(arg, log_g, start, step, False)
        weak = _read_table(arg - shift, log_g, start, step, False) if share > 0.0 else 0.0
    return (1.0 - share) * normal + share * weak


def fragility_moments(terms, group, classes, x_pa, share, factor, tables=None, replicates=1):
    """(n, mean, sum of squared deviations) of the mixture CDF at overpressure x, per replicate and class.

    The value per sample is (1 - f) F + f F_weak at x, the sound and the weakened panes' strength CDFs
    (Weibull F = 1 - exp(-w x^beta), log-normal F = Phi(t + ln x / sigma); the weakened pane's with
    its strength times ``factor``; docs/user-guide/breakage.md, "Weakened panes" and "Fragility
    curves"), or with ``tables`` its integral over the overpressure's scatter about the median x.
    Rows are in sample order, n / ``replicates`` per replicate. Computed per fixed chunk of samples
    in parallel (Welford's update per sample) and merged in chunk order (Chan, Golub and LeVeque's
    pairwise formula), so the result does not depend on the number of threads.

    Parameters
    ----------
    terms : ndarray of float, shape (n,)
        Per-sample factors (:func:`fragility_terms`): w = (L1 / q0)^beta [Pa^-beta] for Weibull
        classes, t = (ln L1 - ln median) / sigma [-] for log-normal ones.
    group : ndarray of int, shape (n,)
        Each sample's class, an index into ``classes``.
    classes : sequence of (bool, float)
        Per class, (is_weibull, shape): the Weibull shape beta or the log-normal sigma_ln [-].
    x_pa : float
        The overpressure x [Pa], > 0: fixed, or the median of the overpressure with ``tables``.
    share : float
        The weakened share f of the panes [-] (0: no weakened part).
    factor : float
        The weakened panes' strength factor c [-] (their strength is c times a sound pane's).
    tables : sequence of boomrisk.physics.quadrature.StrengthIntegral, optional
        One per class, for the overpressure integrated out with median x; None (default) for F_R at
        a fixed x.
    replicates : int, default 1
        Replicates of the design, consecutive blocks of n / ``replicates`` rows (n a multiple of it).

    Returns
    -------
    ndarray of float, shape (replicates, len(classes), 3)
        Per replicate and class: the count of samples, the mean of the value [-] and the sum of
        squared deviations from that mean.

    References
    ----------
    .. [1] B. P. Welford, "Note on a method for calculating corrected sums of squares and products",
       Technometrics 4(3), 419-420, 1962.
    .. [2] T. F. Chan, G. H. Golub and R. J. LeVeque, "Algorithms for computing the sample variance:
       analysis and recommendations", Am. Stat. 37(3), 242-247, 1983.
    """
    groups = len(classes)
    weibull = np.array([c[0] for c in classes], dtype=np.bool_)
    shape = np.array([c[1] for c in classes], dtype=np.float64)
    x_power = np.where(weibull, x_pa**shape, 0.0)
    shift = np.where(weibull, factor ** (-shape), np.log(factor) / shape)
    chunks = (terms.size + _CHUNK - 1) // _CHUNK
    out = np.zeros((chunks, replicates * groups, 3))
    if tables is None:
        log_g, start, step = np.zeros((groups, 1)), np.zeros(groups), 1.0
    else:
        size = max(t.log_g.size for t in tables)
        log_g = np.full((groups, size), tables[0].log_g[-1])
        for g, t in enumerate(tables):
            log_g[g, :t.log_g.size] = t.log_g
            log_g[g, t.log_g.size:] = t.log_g[-1]
        start, step = np.array([t.start for t in tables]), tables[0].step
    _fragility_chunks(np.ascontiguousarray(terms, dtype=np.float64), np.ascontiguousarray(group), groups,
                      max(1, terms.size // replicates), weibull, shape, x_power, math.log(x_pa), float(share), shift,
                      log_g, start, float(step), tables is not None, out)
    result = np.zeros((replicates * groups, 3))
    for g in range(replicates * groups):
        n, mean, m2 = 0.0, 0.0, 0.0
        for c in range(chunks):
            n, mean, m2 = _merge(n, mean, m2, *out[c, g])
        result[g] = n, mean, m2
    return result.reshape(replicates, groups, 3)


@njit(cache=True, parallel=True)
def _terms(dmf, duration, pressure, group, weibull, shape, reference, exponent, scale, out):
    many = pressure.size > 1
    for i in prange(dmf.size):
        g = group[i]
        scale_i = pressure[i] if many else pressure[0]
        load = dmf[i] * (duration[i] / reference[g]) ** (1.0 / exponent[g]) * scale_i
        log_ratio = math.log(load) - math.log(scale[g]) if load > 0.0 else -np.inf
        out[i] = math.exp(shape[g] * log_ratio) if weibull[g] else log_ratio / shape[g]


def fragility_terms(dmf, duration, pressure, group, panes):
    """Per-sample factors of the fragility integrand in one pass (no temporaries).

    With L1 = dmf (t / t_ref)^(1/n) * pressure (the duration-normalised load per Pa of the
    overpressure scale x; ``pressure`` is 1, or p / median for the nominal curve): w = (L1 / q0)^beta
    for a Weibull class, (ln L1 - ln median) / sigma for a log-normal one.
    """
    def field(name):
        return np.array([getattr(p, name) for p in panes], dtype=np.float64)

    weibull = np.array([p.model == "weibull" for p in panes], dtype=np.bool_)
    out = np.empty(np.size(dmf))
    pressure = np.ascontiguousarray(np.atleast_1d(np.asarray(pressure, dtype=np.float64)))
    _terms(np.ascontiguousarray(dmf, dtype=np.float64), np.ascontiguousarray(duration, dtype=np.float64),
           pressure, np.ascontiguousarray(group), weibull, field("shape"),
           field("reference_s"), field("duration_exponent"), field("scale_pa"), out)
    return out
