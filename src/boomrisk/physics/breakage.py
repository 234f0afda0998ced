"""Pane classes and the per-boom breakage probability p_break = F_R(p DMF), strength integrated out.

A pane class (:class:`PaneClass`) is a glass type, size, thickness and strength model. For a
sample (one boom on one pane) the load is L = p DMF and, strength R being independent of the
load, the probability that this boom breaks this pane is F_R(L) (conditional Monte Carlo,
breakage.md 3); with a pre-stressed share f of panes at strength factor c it is the mixture
(1 - f) F_R(L) + f F_R(L / c). Everything is kept in logs as well, so that probabilities far
below the smallest double stay exact.

Every strength is written in terms of the duration-normalised load L* = L (t / t_ref)^(1/n):
a load L of duration t does what L* does at the reference duration t_ref (3 s for the
E1300 load resistance), since strength scales as t^(-1/n) (breakage.md 2.2, 2.3). A pane's
strength is then one number R at t_ref, which a campaign keeps fixed across its booms.

References
----------
.. [1] ``shared/docs/breakage.md``, sections 2 and 3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from boomrisk.physics import glass

__all__ = ["PaneClass", "pane_class", "normalised_load", "log_strength_cdf", "break_probability",
           "sample_break_probability"]


@dataclass(frozen=True)
class PaneClass:
    """One class of panes, with the strength model resolved to numbers.

    Attributes
    ----------
    name, glass_type, model : str
        ``model`` is ``weibull`` or ``lognormal`` (the plate preset is a Weibull whose load
        resistance comes from plate stress: ``from_plate`` says so).
    share : float
        Share of the pane population.
    width_m, height_m, thickness_mm, min_thickness_m : float
    frequency_hz : float
        Plate frequency f11 of the pane at its minimum thickness (literature.md 3.1). [Hz]
    reference_s : float
        Duration the strength parameters refer to (3 s for a load resistance). [s]
    duration_exponent : float
        n of the duration scaling. [-]
    scale_pa : float
        Weibull q0 at the reference duration, or the log-normal median there. [Pa]
    shape : float
        Weibull beta, or the log-normal sigma of ln R. [-]
    load_resistance_pa : float or None
        The 3-s load resistance (Weibull classes). [Pa]
    from_plate : bool
        The plate preset: a lower bound on strength (conservative).
    """

    name: str
    share: float
    glass_type: str
    width_m: float
    height_m: float
    thickness_mm: float
    min_thickness_m: float
    frequency_hz: float
    model: str
    reference_s: float
    duration_exponent: float
    scale_pa: float
    shape: float
    load_resistance_pa: float | None
    from_plate: bool


def pane_class(spec: dict) -> PaneClass:
    """A :class:`PaneClass` from one entry of a scenario's ``glass.panes`` (already schema-checked).

    Raises
    ------
    ValueError
        A thickness not in the E1300 table, or strength parameters that do not fit the model.
    """
    h = glass.minimum_thickness(spec["thickness_mm"])
    kind = spec["type"]
    strength = dict(spec["strength"])
    model = strength.pop("model")
    n = strength.pop("duration_exponent", glass.GLASS_TYPES[kind]["duration_exponent"])
    allowed = {"weibull": {"load_resistance_pa", "shape"}, "plate": {"shape"},
               "lognormal": {"median_pa", "sigma_ln", "duration_s"}}[model]
    extra = sorted(set(strength) - allowed)
    if extra:
        raise ValueError(f"strength.{extra[0]}: not a parameter of the {model} model "
                         f"(its parameters: {', '.join(sorted(allowed | {'duration_exponent'}))})")
    required = {"weibull": ["load_resistance_pa"], "plate": [], "lognormal": ["median_pa", "sigma_ln", "duration_s"]}
    missing = [k for k in required[model] if k not in strength]
    if missing:
        raise ValueError(f"strength: the {model} model needs {', '.join(missing)}")
    common = dict(name=spec["name"], share=float(spec["share"]), glass_type=kind, width_m=float(spec["width_m"]),
                  height_m=float(spec["height_m"]), thickness_mm=float(spec["thickness_mm"]), min_thickness_m=h,
                  frequency_hz=float(glass.plate_frequency(spec["width_m"], spec["height_m"], h)),
                  duration_exponent=float(n))
    if model == "lognormal":
        return PaneClass(**common, model="lognormal", reference_s=float(strength["duration_s"]),
                         scale_pa=float(strength["median_pa"]), shape=float(strength["sigma_ln"]),
                         load_resistance_pa=None, from_plate=False)
    shape = float(strength.get("shape", 7.0))
    if model == "plate":
        resistance = glass.plate_load_resistance(spec["width_m"], spec["height_m"], h, kind)
    else:
        resistance = float(strength["load_resistance_pa"])
    scale = float(glass.weibull_scale(resistance, glass.LOAD_RESISTANCE_DURATION_S, shape, n))
    return PaneClass(**common, model="weibull", reference_s=glass.LOAD_RESISTANCE_DURATION_S, scale_pa=scale,
                     shape=shape, load_resistance_pa=float(resistance), from_plate=model == "plate")


def normalised_load(load_pa, duration_s, pane: PaneClass):
    """L* = L (t / t_ref)^(1/n): the load at the reference duration that does what L does over t. [Pa]"""
    return np.asarray(load_pa, dtype=float) * (np.asarray(duration_s, dtype=float) / pane.reference_s) ** (
        1.0 / pane.duration_exponent)


def log_strength_cdf(normalised_pa, pane: PaneClass):
    """ln F_R(L*) for the class's strength at its reference duration (breakage.md 2.2; log-normal 3)."""
    if pane.model == "weibull":
        return glass.weibull_log_cdf(normalised_pa, pane.scale_pa, pane.shape)
    return glass.lognormal_log_cdf(normalised_pa, pane.scale_pa, pane.shape)


@njit(parallel=True, cache=True)
def _weibull_break(load, duration, index, reference, exponent, scale, shape, share, factor, log_p, normal, weak):
    """The Weibull path of :func:`sample_break_probability`, compiled: one pass over all classes.

    ln z = beta (ln L + ln(t / t_ref) / n - ln q0) with the sample's class parameters;
    F = -expm1(-z), exact for tiny z; its log is ln F, or ln z where F underflows. The
    pre-stressed part has ln z - beta ln c. Rows whose class is not Weibull (scale NaN) are left.
    """
    for i in prange(load.size):
        k = index[i]
        if math.isnan(scale[k]):
            continue
        if load[i] <= 0.0:
            log_p[i], normal[i], weak[i] = -np.inf, 0.0, 0.0
            continue
        log_z = shape[k] * (math.log(load[i]) + math.log(duration[i] / reference[k]) / exponent[k]
                            - math.log(scale[k]))
        f = -math.expm1(-math.exp(min(log_z, 700.0)))
        log_f = math.log(f) if f > 1e-300 else log_z
        normal[i] = f
        if share <= 0.0:
            weak[i] = 0.0
            log_p[i] = log_f
            continue
        log_zw = log_z - shape[k] * math.log(factor)
        fw = -math.expm1(-math.exp(min(log_zw, 700.0)))
        weak[i] = fw
        p = (1.0 - share) * f + share * fw
        if p > 1e-300:
            log_p[i] = math.log(p)
        else:
            log_fw = math.log(fw) if fw > 1e-300 else log_zw
            a = math.log1p(-share) + log_f if share < 1.0 else -np.inf
            b = math.log(share) + log_fw
            top = max(a, b)
            log_p[i] = top + math.log(math.exp(a - top) + math.exp(b - top))


def sample_break_probability(load_pa, duration_s, index, panes, prestressed_share=0.0, strength_factor=1.0):
    """(ln p_break, F_R(L*), F_R(L* / c)) for loads L (Pa) of durations t (s) on panes of classes ``index``.

    The same numbers as :func:`break_probability` of :func:`normalised_load` per class, in one
    pass for the Weibull classes (compiled); the parts are probabilities (they may underflow to
    0; the log does not).
    """
    load = np.ascontiguousarray(load_pa, dtype=float).ravel()
    duration = np.ascontiguousarray(np.broadcast_to(np.asarray(duration_s, dtype=float), np.shape(load_pa))).ravel()
    index = np.ascontiguousarray(index, dtype=np.int64).ravel()
    log_p, normal, weak = np.empty(load.size), np.empty(load.size), np.empty(load.size)
    weibull = [p.model == "weibull" for p in panes]
    field = lambda name: np.array([getattr(p, name) if w else np.nan for p, w in zip(panes, weibull)])  # noqa: E731
    _weibull_break(load, duration, index, field("reference_s"), field("duration_exponent"), field("scale_pa"),
                   field("shape"), float(prestressed_share), float(strength_factor), log_p, normal, weak)
    for k, pane in enumerate(panes):
        if weibull[k]:
            continue
        rows = index == k
        total, part_normal, part_weak = break_probability(normalised_load(load[rows], duration[rows], pane), pane,
                                                          prestressed_share, strength_factor)
        log_p[rows], normal[rows], weak[rows] = total, np.exp(part_normal), np.exp(part_weak)
    shape = np.shape(load_pa)
    return log_p.reshape(shape), normal.reshape(shape), weak.reshape(shape)


def break_probability(normalised_pa, pane: PaneClass, prestressed_share=0.0, strength_factor=1.0):
    """(ln p_break, ln F_R(L*), ln F_R(L* / c)) for loads on panes of one class.

    p_break = (1 - f) F_R(L*) + f F_R(L* / c), added in logs (``logaddexp``), so it is exact
    where either part is far below the smallest double. With f = 0 the second part is -inf.
    """
    normal = log_strength_cdf(normalised_pa, pane)
    if prestressed_share <= 0.0:
        return normal, normal, np.full(np.shape(normal), -np.inf)
    weak = log_strength_cdf(np.asarray(normalised_pa) / strength_factor, pane)
    if prestressed_share >= 1.0:
        return weak, normal, weak
    total = np.logaddexp(math.log1p(-prestressed_share) + normal, math.log(prestressed_share) + weak)
    return total, normal, weak
