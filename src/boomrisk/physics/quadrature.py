"""The overpressure integrated out: P(break | sample) = ∫ F_R(x L1) f_p(x) dx by quadrature.

DMF, the load duration and the pane class do not depend on the overpressure p, and p is
drawn independently of them (its own design, outside flight mode), so

    P_b = E[ F_R(p L1) ] = E[ G(L1) ],   G(L1) = ∫ F_R(x L1) f_p(x) dx,

with L1 = DMF (t / t_ref)^(1/n) the duration-normalised load per pascal (docs/sources.md,
Breakage probability; fragility.py). G needs no extra solver call and no weights: the far
tail of p, which carries P_b at low overpressure, is integrated rather than sampled, so P_b of
1e-10 and below is as precise as the DMF sample allows.

G depends on a sample through one number: for a Weibull strength F_R(x L1) = 1 - exp(-w y^beta)
with w = (L1 x_m / q0)^beta and y = p / x_m (x_m the median of p), and for a log-normal
strength F_R = Phi(t + ln y / sigma_R) with t = (ln(L1 x_m) - ln median_R) / sigma_R. Each class's
G is tabulated once over ln w (or t) and read by linear interpolation of ln G; the nominal
fragility curve at a median x moves w by (x / x_m)^beta (t by ln(x / x_m) / sigma_R).

The integral over y is the trapezoid rule in the normal score z of p, y_k = F_p^-1(Phi(z_k)) / x_m
(the upper tail through the survival function, so that it is exact far out): for an integrand
analytic and decaying like the normal density the rule converges geometrically in 1 / h
(Trefethen and Weideman [2]), and it holds for any distribution of p (bounded, truncated or
heavy-tailed). Its error is measured, not assumed: the step is halved until two rules agree,
and that difference plus the grid's interpolation error, where G > 1e-30, is reported as
``quadrature_error``.

Below the table's start the Weibull G is linear in w (G = w E[y^beta], relative error below
1e-12 there), the log-normal G is below 1e-300 and taken as 0; above its end G is 1 to rounding.

References
----------
.. [1] docs/sources.md, Breakage probability (conditional Monte Carlo, the all-log-normal
   closed form used to check this; the project's derivations).
.. [2] L. N. Trefethen and J. A. C. Weideman, "The exponentially convergent trapezoidal rule",
   SIAM Review 56, 385-458, 2014 (section 5: integrals over the real line).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy import special

__all__ = ["StrengthIntegral", "RiskIntegral", "score_rule", "strength_integral", "risk_integral",
           "integrated_break_probability"]

#: The rule covers normal scores abs(z) <= this.
SCORE_LIMIT = 38.0
#: Grid step of the tables in ln w (Weibull) or t (log-normal).
STEP = 0.005
#: Table ranges: Weibull ln w, log-normal t.
WEIBULL_RANGE = (-60.0, 20.0)
LOGNORMAL_RANGE = (-120.0, 12.0)
#: The error is measured where G is above this (a smaller value moves no mean a study reports;
#: far below it the rule's outermost nodes no longer reach the integrand's mass).
ERROR_FLOOR = 1e-30
#: ln G where G is zero in doubles.
LOG_ZERO = -1500.0


@dataclass(frozen=True)
class StrengthIntegral:
    """G tabulated for one strength class: ln G on a uniform grid.

    Attributes
    ----------
    weibull : bool
    shape : float
        Weibull beta, or the log-normal sigma_R.
    start, step : float
        The grid: ``start + i step`` in ln w (Weibull) or t (log-normal).
    log_g : ndarray
        ln G at the grid points.
    error : float
        The measured relative error of G (quadrature and interpolation; module docstring).
    """

    weibull: bool
    shape: float
    start: float
    step: float
    log_g: np.ndarray
    error: float


def score_rule(parameter, to_pa=1.0, step=0.1):
    """Nodes y_k = x_k / median and weights of the trapezoid rule in the normal score z of p.

    z_k = k h over [-Z, Z] (Z = 38: beyond it the normal weight is below 1e-313) and weights
    phi(z_k) h, normalised to sum 1; x_k = F_p^-1(Phi(z_k)) on the truncated range, through the
    survival function above the median. ``parameter``: the overpressure
    :class:`boomrisk.study.parameter.Parameter` (a constant gives one node, y = 1). Returns
    (y, weights, median in Pa). The rule: Trefethen & Weideman 2014, section 5.

    Parameters
    ----------
    parameter : boomrisk.study.parameter.Parameter
        The overpressure: its ``ppf``, ``isf`` and ``sampled`` are used.
    to_pa : float, default 1.0
        Pascals per unit of the parameter's values (47.880 for psf, 1 for Pa). [Pa per unit]
    step : float, default 0.1
        Step h of the rule in the normal score z. [-]

    Returns
    -------
    y : ndarray
        Nodes x_k / median, 1-D, ascending; nodes whose weight underflows to 0 or whose x_k is not
        finite or not > 0 are dropped. [-]
    weights : ndarray
        The nodes' weights phi(z_k) h, normalised over the whole rule (so they sum to 1 less the weight
        of any dropped node). [-]
    median : float
        The parameter's median (of its truncated range), in Pa. [Pa]
    """
    median = float(parameter.ppf(np.array([0.5]))[0]) * to_pa
    if not parameter.sampled:
        return np.ones(1), np.ones(1), median
    half = int(round(SCORE_LIMIT / step))
    z = step * np.arange(-half, half + 1)
    w = np.exp(-0.5 * z * z)
    with np.errstate(all="ignore"):
        lower = parameter.ppf(special.ndtr(z))
        upper = parameter.isf(special.ndtr(-z))
    x = np.where(z <= 0, lower, upper) * to_pa
    keep = (w > 0) & np.isfinite(x) & (x > 0)
    return x[keep] / median, w[keep] / w.sum(), median


def _weibull_g(log_w, y, weight, beta):
    # G(w) = sum_k weight_k (1 - exp(-w y_k^beta)), in rows to bound memory.
    out = np.empty(log_w.size)
    log_y_beta = beta * np.log(y)
    for a in range(0, log_w.size, 1024):
        arg = np.exp(np.minimum(log_w[a:a + 1024, None] + log_y_beta[None, :], 700.0))
        out[a:a + 1024] = -np.expm1(-arg) @ weight
    return out


def _lognormal_g(t, y, weight, sigma):
    out = np.empty(t.size)
    shift = np.log(y) / sigma
    for a in range(0, t.size, 1024):
        out[a:a + 1024] = special.ndtr(t[a:a + 1024, None] + shift[None, :]) @ weight
    return out


def _table(weibull, shape, y, weight):
    start, stop = WEIBULL_RANGE if weibull else LOGNORMAL_RANGE
    grid = start + STEP * np.arange(int(round((stop - start) / STEP)) + 1)
    g = (_weibull_g if weibull else _lognormal_g)(grid, y, weight, shape)
    # G below 1e-650 (zero in doubles) is kept as ln G = -1500, so that interpolation stays finite.
    with np.errstate(divide="ignore"):
        return grid, np.maximum(np.log(g), LOG_ZERO)


def strength_integral(weibull: bool, shape: float, parameter, to_pa=1.0) -> StrengthIntegral:
    """G of one strength class (Weibull shape beta, or log-normal sigma_R) over the overpressure ``parameter``.

    The score step starts at 0.1 and is halved until two rules agree to 1e-9 relative (or the step
    reaches 0.1 / 32); ``error`` is the last difference plus the interpolation error of the grid,
    max abs(second difference of ln G) / 8, both where G > 1e-30.

    Parameters
    ----------
    weibull : bool
        A Weibull strength (else log-normal).
    shape : float
        Weibull beta, or the log-normal sigma_R (of ln R). [-]
    parameter : boomrisk.study.parameter.Parameter
        The overpressure (:func:`score_rule`).
    to_pa : float, default 1.0
        Pascals per unit of the parameter's values. [Pa per unit]

    Returns
    -------
    StrengthIntegral
        ``weibull``, ``shape``, the grid (``start`` = :data:`WEIBULL_RANGE` or :data:`LOGNORMAL_RANGE`'s
        lower end, ``step`` = :data:`STEP`; in ln w or t), ``log_g`` (ln G at the grid points, at least
        ``LOG_ZERO`` = -1500) and the measured relative ``error``.
    """
    step, previous = 0.1, None
    while True:
        y, weight, _ = score_rule(parameter, to_pa, step)
        grid, log_g = _table(weibull, shape, y, weight)
        if previous is not None:
            ok = log_g > math.log(ERROR_FLOOR)
            quadrature = float(np.max(np.abs(np.expm1(previous[ok] - log_g[ok])))) if ok.any() else 0.0
            if quadrature < 1e-9 or step <= 0.1 / 32 or not parameter.sampled:
                break
        previous, step = log_g, step / 2
    ok = log_g > math.log(ERROR_FLOOR)
    curvature = np.abs(np.diff(log_g, 2)) / 8.0
    interpolation = float(np.max(curvature[ok[1:-1]])) if ok[1:-1].any() else 0.0
    return StrengthIntegral(weibull, float(shape), float(grid[0]), STEP, log_g, quadrature + interpolation)


def _read(table: StrengthIntegral, s):
    """ln G at s by linear interpolation (and the asymptotes beyond the table)."""
    s = np.asarray(s, dtype=float)
    pos = (s - table.start) / table.step
    last = table.log_g.size - 1
    i = np.clip(np.floor(np.nan_to_num(pos, neginf=-1.0, posinf=last)).astype(np.int64), 0, last - 1)
    f = np.clip(pos - i, 0.0, 1.0)
    inside = table.log_g[i] * (1.0 - f) + table.log_g[i + 1] * f
    below = table.log_g[0] + (s - table.start) if table.weibull else np.full(s.shape, -np.inf)
    return np.where(pos < 0, below, np.where(pos > last, table.log_g[-1], inside))


def integrated_break_probability(term, table: StrengthIntegral, log_scale=0.0):
    """G per sample: ``term`` is w (Weibull) or t (log-normal) at the median; ``log_scale`` = ln(x / x_m).

    The scalar version of what the compiled fragility pass does (:mod:`boomrisk.study._binning`),
    for checks and small studies.

    Parameters
    ----------
    term : array_like
        Per sample, w = (L1 x_m / q0)^beta (Weibull) or t = (ln(L1 x_m) - ln median_R) / sigma_R
        (log-normal), with x_m the median overpressure the table was made for. [-]
    table : StrengthIntegral
        The class's G (:func:`strength_integral`).
    log_scale : float, default 0.0
        ln(x / x_m): G for the overpressure distribution moved to median x (s = ln w + beta ln(x / x_m),
        or t + ln(x / x_m) / sigma_R). [-]

    Returns
    -------
    ndarray
        G = P(break | sample) with the overpressure integrated out, the shape of ``term``: the table
        read by linear interpolation of ln G (linear in w below it for a Weibull class, 0 below it for
        a log-normal one; its last value above it). [-]
    """
    term = np.asarray(term, dtype=float)
    if table.weibull:
        with np.errstate(divide="ignore"):
            s = np.log(term) + table.shape * log_scale
    else:
        s = term + log_scale / table.shape
    return np.exp(_read(table, s))


@dataclass(frozen=True)
class RiskIntegral:
    """G of one GFPM class with the overpressure integrated out, tabulated over two variables.

    For a sample whose load is x L1 (x the overpressure, L1 = DMF per Pa) lasting t, the GFPM risk
    is ln B = Lambda(ln x + ln L1) + v with Lambda = ln B_60 (:class:`boomrisk.physics.glass.GfpmLaw`)
    and v = (m / n) ln(t / t_ref) (plus -m ln c for a weakened pane). With x = x_m y,

        G(s, v) = E_y[1 - exp(-exp(Lambda(s + ln y) + v))],   s = ln(x_m L1),

    by the same trapezoid rule in the normal score of p as :func:`strength_integral`. Unlike a
    Weibull law in the load, the plate's membrane action makes G depend on s and v separately, so the
    table is two-dimensional: ln G on a uniform (s, v) grid, read bilinearly. ln G is exactly linear
    in v wherever B is small, so the v step can be coarse there.

    Attributes
    ----------
    s0, s_step, v0, v_step : float
        The grid: ``s0 + i s_step`` (ln Pa) and ``v0 + j v_step``.
    log_g : ndarray
        ln G, shape (s points, v points).
    error : float
        The measured relative error of G (rule and interpolation, where G > 1e-30).
    """

    s0: float
    s_step: float
    v0: float
    v_step: float
    log_g: np.ndarray
    error: float

    def read(self, s, v):
        """G at (s, v): bilinear in ln G; ``s`` = -inf (no load) gives 0. Points outside the grid take its edge
        (the builder's ranges cover the samples it was made for)."""
        s, v = np.broadcast_arrays(np.asarray(s, dtype=float), np.asarray(v, dtype=float))
        ns, nv = self.log_g.shape
        pi = np.clip((np.nan_to_num(s, neginf=self.s0) - self.s0) / self.s_step, 0.0, ns - 1.0)
        pj = np.clip((v - self.v0) / self.v_step, 0.0, nv - 1.0)
        i = np.minimum(pi.astype(np.int64), ns - 2)
        j = np.minimum(pj.astype(np.int64), nv - 2)
        fi, fj = pi - i, pj - j
        g = self.log_g
        value = ((1 - fi) * (1 - fj) * g[i, j] + fi * (1 - fj) * g[i + 1, j] + (1 - fi) * fj * g[i, j + 1]
                 + fi * fj * g[i + 1, j + 1])
        return np.where(np.isneginf(s), 0.0, np.exp(value))


#: Grid steps of the GFPM table: in s = ln(x_m L1) and in v.
RISK_S_STEP = 0.05
RISK_V_STEP = 0.1
#: The score step of the GFPM table is halved until two rules agree to this (the plate table is linear in ln q
#: between its points, so the rule converges as h^2, not geometrically), or to 0.1 / 8.
RISK_RULE_TOLERANCE = 1e-6


#: Below this ln B, 1 - exp(-B) is taken as B (its relative error B / 2 < 7e-15); above the second it is 1 in
#: doubles (e^-40 < 2^-53): :func:`_risk_g`.
LOG_RISK_LINEAR, LOG_RISK_ONE = -32.0, math.log(40.0)


@njit(cache=True, inline="always")
def _first_at_least(row, target):
    """The first index of an ascending ``row`` whose value is >= ``target`` (its length if none)."""
    lo, hi = 0, row.size
    while lo < hi:
        mid = (lo + hi) // 2
        if row[mid] < target:
            lo = mid + 1
        else:
            hi = mid
    return lo


@njit(cache=True)
def _risk_g(lam, v, weight):
    """G[i, j] = sum_y weight_y (1 - exp(-exp(lam[i, y] + v_j))), lam ascending along y (the nodes y ascend and
    Lambda is increasing).

    Where lam + v < LOG_RISK_LINEAR (most nodes at boom loads) the terms are e^v weight_y e^lam, summed once per
    row as a prefix sum; where lam + v > LOG_RISK_ONE they are weight_y; between, term by term."""
    rows, nodes = lam.shape
    out = np.empty((rows, v.size))
    linear = np.empty(nodes + 1)
    weights = np.empty(nodes + 1)  # sum of the weights from node y on
    weights[nodes] = 0.0
    for y in range(nodes - 1, -1, -1):
        weights[y] = weights[y + 1] + weight[y]
    for i in range(rows):
        linear[0] = 0.0
        for y in range(nodes):
            linear[y + 1] = linear[y] + weight[y] * math.exp(min(lam[i, y], 700.0))
        for j in range(v.size):
            lo = _first_at_least(lam[i], LOG_RISK_LINEAR - v[j])
            hi = max(lo, _first_at_least(lam[i], LOG_RISK_ONE - v[j]))
            total = linear[lo] * math.exp(v[j]) if lo > 0 else 0.0
            for y in range(lo, hi):
                total += weight[y] * -math.expm1(-math.exp(lam[i, y] + v[j]))
            out[i, j] = total + weights[hi]
    return out


def risk_integral(law, parameter, to_pa, s_range, v_range) -> RiskIntegral:
    """The :class:`RiskIntegral` of a GFPM law over the overpressure ``parameter``, s in ``s_range``, v in ``v_range``.

    The score step starts at 0.1 and is halved until two rules agree to ``RISK_RULE_TOLERANCE``
    relative (or reaches 0.1 / 8); ``error`` is that difference plus the bilinear interpolation error,
    max over both axes of abs(second difference of ln G) / 8, where G > 1e-30.

    Parameters
    ----------
    law : boomrisk.physics.glass.GfpmLaw
        The class's GFPM law (its ``log_risk_60`` is Lambda).
    parameter : boomrisk.study.parameter.Parameter
        The overpressure (:func:`score_rule`).
    to_pa : float
        Pascals per unit of the parameter's values. [Pa per unit]
    s_range : (float, float)
        Lowest and highest s = ln(x_m L1) to cover (q in Pa); the grid adds two steps each side. [ln Pa]
    v_range : (float, float)
        Lowest and highest v = (m / n) ln(t / t_ref) (plus -m ln c) to cover; two steps added each side. [-]

    Returns
    -------
    RiskIntegral
        ``s0``, ``s_step`` (:data:`RISK_S_STEP`), ``v0``, ``v_step`` (:data:`RISK_V_STEP`), ``log_g``
        (ln G, shape (s points, v points), at least 3 each, at least ``LOG_ZERO`` = -1500) and the
        measured relative ``error``.
    """
    s_lo, s_hi = float(s_range[0]) - 2 * RISK_S_STEP, float(s_range[1]) + 2 * RISK_S_STEP
    v_lo, v_hi = float(v_range[0]) - 2 * RISK_V_STEP, float(v_range[1]) + 2 * RISK_V_STEP
    s = s_lo + RISK_S_STEP * np.arange(max(3, int(math.ceil((s_hi - s_lo) / RISK_S_STEP)) + 1))
    v = v_lo + RISK_V_STEP * np.arange(max(3, int(math.ceil((v_hi - v_lo) / RISK_V_STEP)) + 1))
    step, previous = 0.1, None
    while True:
        y, weight, _ = score_rule(parameter, to_pa, step)
        lam = np.ascontiguousarray(law.log_risk_60(s[:, None] + np.log(y)[None, :]))
        with np.errstate(divide="ignore"):
            log_g = np.maximum(np.log(_risk_g(lam, v, np.ascontiguousarray(weight))), LOG_ZERO)
        if previous is not None:
            ok = log_g > math.log(ERROR_FLOOR)
            quadrature = float(np.max(np.abs(np.expm1(previous[ok] - log_g[ok])))) if ok.any() else 0.0
            if quadrature < RISK_RULE_TOLERANCE or step <= 0.1 / 8:
                break
        elif not parameter.sampled:
            quadrature = 0.0
            break
        previous, step = log_g, step / 2
    ok = log_g > math.log(ERROR_FLOOR)
    interpolation = 0.0
    for axis in (0, 1):
        curvature = np.abs(np.diff(log_g, 2, axis=axis)) / 8.0
        mask = ok[1:-1, :] if axis == 0 else ok[:, 1:-1]
        if mask.any():
            interpolation = max(interpolation, float(np.max(curvature[mask])))
    return RiskIntegral(float(s[0]), RISK_S_STEP, float(v[0]), RISK_V_STEP, log_g, quadrature + interpolation)
