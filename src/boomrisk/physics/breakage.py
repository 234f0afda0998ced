"""Pane classes and the per-boom breakage probability p_break = F_R(p DMF), strength integrated out.

A pane class (:class:`PaneClass`) is a glass type, size, thickness and strength model. For a
sample (one boom on one pane) the load is L = p DMF and, strength R being independent of the
load, the probability that this boom breaks this pane is F_R(L) (conditional Monte Carlo,
docs/sources.md, Breakage probability); with a weakened share f of panes whose surface strength
is c times a sound pane's it is the mixture (1 - f) F_R(L) + f F_R,weak(L). Everything is kept in
logs as well, so that probabilities far below the smallest double stay exact.

Every model is a risk B: F_R = 1 - exp(-B). The default, ``gfpm``, is the glass failure
prediction model evaluated as itself (:class:`boomrisk.physics.glass.GfpmLaw`): B(q, t) =
B_60(q) (t / 60 s)^(m/16) from a large-deflection plate, and a weakened pane has
B_weak = c^(-m) B (surface strength scaled by c). ``weibull``, ``lognormal`` and ``plate`` are
user models in the load, where a weakened pane's strength is c R: F_R(L / c).

A ``weakened`` pane is damaged beyond the weathering that E1300's k already describes (the
GFPM is fitted to in-service glass): cracked, edge-damaged, bound in its frame.

The user models are written in terms of the duration-normalised load L* = L (t / t_ref)^(1/n):
a load L of duration t does what L* does at the reference duration t_ref (3 s for the
E1300 load resistance), since strength scales as t^(-1/n) (ASTM E1300; NCSEA; docs/sources.md, Static
fatigue and load duration). A pane's
strength is then one number R at t_ref, which a campaign keeps fixed across its booms.

References
----------
.. [1] W. L. Beason and J. R. Morgan, "Glass failure prediction model", J. Struct. Eng. 110(2),
   197-212, 1984; ASTM E1300 (load resistance, glass type factors, minimum thicknesses).
.. [2] docs/sources.md, Glass strength, Glass types, Weathering and weakened panes and Breakage probability (the
   values and their sources); docs/user-guide/breakage.md (the models as used).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from boomrisk.physics import glass

__all__ = ["PaneClass", "pane_class", "normalised_load", "log_strength_cdf", "log_risk", "break_probability",
           "sample_break_probability", "RiskTables", "risk_tables", "STRENGTH_MODELS"]

#: Strength models of a pane class; ``gfpm`` is the default.
STRENGTH_MODELS = ("gfpm", "weibull", "lognormal", "plate")


@dataclass(frozen=True)
class PaneClass:
    """One class of panes, with the strength model resolved to numbers.

    Attributes
    ----------
    name, glass_type, model : str
        ``model`` is ``gfpm``, ``weibull`` or ``lognormal`` (the plate preset is a Weibull whose
        load resistance comes from small-deflection plate stress: ``from_plate`` says so).
    share : float
        Share of the pane population.
    width_m, height_m, thickness_mm, min_thickness_m : float
    frequency_hz : float
        Plate frequency f11 of the pane at its minimum thickness (docs/sources.md, Plate stress and frequency). [Hz]
    reference_s : float
        Duration the strength parameters refer to (3 s for a load resistance, 60 s for the GFPM). [s]
    duration_exponent : float
        n of the duration scaling (16 for the GFPM). [-]
    scale_pa : float
        Weibull q0 at the reference duration, or the log-normal median there (the GFPM: its 3-s
        load resistance). [Pa]
    shape : float
        Weibull beta, the log-normal sigma of ln R, or the GFPM's m. [-]
    load_resistance_pa : float or None
        The 3-s load resistance (Weibull and GFPM classes). [Pa]
    from_plate : bool
        The plate preset (small-deflection stress at the load resistance).
    law : GfpmLaw or None
        The GFPM's risk table (``gfpm`` classes).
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
    law: glass.GfpmLaw | None = None


def pane_class(spec: dict, dynamic_stress=True) -> PaneClass:
    """A :class:`PaneClass` from one entry of a scenario's ``glass.panes`` (already schema-checked).

    ``strength`` omitted is ``{model: gfpm}``; ``dynamic_stress`` applies the GFPM's first-mode
    stress factor (:func:`boomrisk.physics.glass.gfpm_law`).

    Parameters
    ----------
    spec : dict
        ``name`` (str), ``share`` (of the pane population) [-], ``type`` (a key of
        :data:`boomrisk.physics.glass.GLASS_TYPES`), ``width_m`` and ``height_m`` [m], ``thickness_mm``
        (nominal, one of the E1300 table) [mm], and optionally ``strength``: a dict with ``model``
        (one of :data:`STRENGTH_MODELS`) and that model's parameters: ``gfpm``: ``exponent`` (m, 7
        by default) [-]; ``weibull``: ``load_resistance_pa`` [Pa] and ``shape`` (beta, 7 by default)
        [-]; ``plate``: ``shape`` (7 by default) [-]; ``lognormal``: ``median_pa`` [Pa],
        ``sigma_ln`` [-] and ``duration_s`` (the duration they refer to) [s]; the user models also
        ``duration_exponent`` (n, the glass type's by default) [-].
    dynamic_stress : bool, default True
        For a ``gfpm`` class, multiply B by the first mode's stress factor; ignored by the user models.

    Returns
    -------
    PaneClass
        The class with its minimum thickness [m], plate frequency f11 [Hz] and the strength model
        resolved to numbers (``plate`` becomes a ``weibull`` class with ``from_plate`` true; a
        ``weibull`` or ``plate`` class has ``reference_s`` = 3 s and ``scale_pa`` from
        :func:`boomrisk.physics.glass.weibull_scale`; a ``gfpm`` class carries its ``law``).

    Raises
    ------
    ValueError
        A thickness not in the E1300 table, strength parameters that do not fit the model, or a
        plate solve that does not converge.
    """
    h = glass.minimum_thickness(spec["thickness_mm"])
    kind = spec["type"]
    strength = dict(spec.get("strength", {"model": "gfpm"}))
    model = strength.pop("model")
    n = strength.pop("duration_exponent", glass.GLASS_TYPES[kind]["duration_exponent"])
    allowed = {"weibull": {"load_resistance_pa", "shape"}, "plate": {"shape"},
               "lognormal": {"median_pa", "sigma_ln", "duration_s"}, "gfpm": {"exponent"}}[model]
    extra = sorted(set(strength) - allowed)
    if extra:
        own = allowed if model == "gfpm" else allowed | {"duration_exponent"}
        raise ValueError(f"strength.{extra[0]}: not a parameter of the {model} model "
                         f"(its parameters: {', '.join(sorted(own)) or 'none'})")
    if model == "gfpm" and "duration_exponent" in spec.get("strength", {}):
        raise ValueError("strength.duration_exponent: the gfpm model's duration factor is fixed by the glass type "
                         "((t / 60 s)^(m/16) annealed)")
    required = {"weibull": ["load_resistance_pa"], "plate": [], "lognormal": ["median_pa", "sigma_ln", "duration_s"],
                "gfpm": []}
    missing = [k for k in required[model] if k not in strength]
    if missing:
        raise ValueError(f"strength: the {model} model needs {', '.join(missing)}")
    common = dict(name=spec["name"], share=float(spec["share"]), glass_type=kind, width_m=float(spec["width_m"]),
                  height_m=float(spec["height_m"]), thickness_mm=float(spec["thickness_mm"]), min_thickness_m=h,
                  frequency_hz=float(glass.plate_frequency(spec["width_m"], spec["height_m"], h)))
    if model == "gfpm":
        law = glass.gfpm_law(width_m=spec["width_m"], height_m=spec["height_m"], thickness_mm=spec["thickness_mm"],
                             glass_type=kind, exponent=float(strength.get("exponent", glass.GFPM_EXPONENT)),
                             dynamic_stress=dynamic_stress)
        resistance = law.load_resistance()
        return PaneClass(**common, duration_exponent=law.duration_exponent, model="gfpm",
                         reference_s=law.reference_s, scale_pa=resistance, shape=law.exponent,
                         load_resistance_pa=resistance, from_plate=False, law=law)
    common["duration_exponent"] = float(n)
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
    """L* = L (t / t_ref)^(1/n): the load at the reference duration that does what L does over t (user models). [Pa]

    Static fatigue: strength scales as t^(-1/n) (docs/user-guide/breakage.md, the user models' duration
    exponent n).

    Parameters
    ----------
    load_pa : array_like
        Load L = p DMF. [Pa]
    duration_s : array_like
        Load duration t, broadcast with ``load_pa``. [s]
    pane : PaneClass
        Supplies t_ref (``reference_s``) [s] and n (``duration_exponent``) [-].

    Returns
    -------
    normalised_pa : ndarray
        L*, the broadcast shape of ``load_pa`` and ``duration_s``. [Pa]
    """
    return np.asarray(load_pa, dtype=float) * (np.asarray(duration_s, dtype=float) / pane.reference_s) ** (
        1.0 / pane.duration_exponent)


def log_strength_cdf(normalised_pa, pane: PaneClass):
    """ln F_R(L*) for a user model's strength at its reference duration (docs/sources.md, Glass strength).

    The GFPM is not a law in the duration-normalised load: use :func:`log_risk`.

    Parameters
    ----------
    normalised_pa : array_like
        Duration-normalised load L* (:func:`normalised_load`). [Pa]
    pane : PaneClass
        A ``weibull`` (scale q0 ``scale_pa``, shape beta ``shape``) or ``lognormal`` (median
        ``scale_pa``, sigma of ln R ``shape``) class.

    Returns
    -------
    log_cdf : ndarray
        ln F_R(L*), the shape of ``normalised_pa`` (-inf at L* = 0). [-]

    Raises
    ------
    ValueError
        A ``gfpm`` class.
    """
    if pane.model == "weibull":
        return glass.weibull_log_cdf(normalised_pa, pane.scale_pa, pane.shape)
    if pane.model == "lognormal":
        return glass.lognormal_log_cdf(normalised_pa, pane.scale_pa, pane.shape)
    raise ValueError(f"pane class {pane.name}: the gfpm model has no duration-normalised strength; use log_risk")


def log_risk(load_pa, duration_s, pane: PaneClass, weakened_factor=1.0):
    """ln B of a load L (Pa) lasting t (s) on a pane of the class, F_R = 1 - exp(-B); -inf at L = 0.

    GFPM: ln B(L, t) + (-m ln c) for a weakened pane (surface strength c times a sound pane's,
    B_weak = c^(-m) B). User models: B = -ln(1 - F_R(L* / c)) (c = 1 for a sound pane), formed from
    ln F_R without cancellation: ln(-log1p(-F)) for F > 1e-8, ln F + ln1p(F / 2) below
    (Beason & Morgan 1984; ASTM E1300; docs/user-guide/breakage.md, weakened panes).

    Parameters
    ----------
    load_pa : array_like
        Load L. [Pa]
    duration_s : array_like
        Load duration t, broadcast with ``load_pa``. [s]
    pane : PaneClass
        The pane class (any model of :data:`STRENGTH_MODELS` as resolved by :func:`pane_class`).
    weakened_factor : float, default 1.0
        c, a weakened pane's surface strength over a sound pane's (1: a sound pane). [-]

    Returns
    -------
    log_risk : ndarray
        ln B, the broadcast shape of ``load_pa`` and ``duration_s``; -inf at L = 0. [-]
    """
    c = float(weakened_factor)
    if pane.model == "gfpm":
        return pane.law.log_risk(load_pa, duration_s) - pane.law.exponent * math.log(c)
    log_f = log_strength_cdf(normalised_load(load_pa, duration_s, pane) / c, pane)
    f = np.exp(log_f)
    with np.errstate(divide="ignore", invalid="ignore"):
        big = np.log(-np.log1p(-np.minimum(f, 1.0)))
        small = log_f + np.log1p(f / 2.0)
    return np.where(f > 1e-8, big, small)


class RiskTables(tuple):
    """Every GFPM class's risk table packed for the compiled kernels (a tuple of arrays, NaN where not GFPM).

    Fields: ``start`` (ln q of the first point), ``step``, ``size``, ``slope_low``, ``slope_high``,
    ``kappa`` (m / n), ``weak_shift`` (-m ln c for the weakened share), ``reference`` (t_ref, s),
    ``values`` (classes, points).
    """


def risk_tables(panes, weakened_factor=1.0) -> RiskTables:
    """:class:`RiskTables` of the classes (a NaN row for a class that is not GFPM).

    Parameters
    ----------
    panes : sequence of PaneClass
        The classes, in the order of the class index the kernels use.
    weakened_factor : float, default 1.0
        c of the weakened share, giving ``weak_shift`` = -m ln c. [-]

    Returns
    -------
    RiskTables
        The tuple (``start``, ``step``, ``size``, ``slope_low``, ``slope_high``, ``kappa``,
        ``weak_shift``, ``reference``, ``values``): the first eight arrays of shape (len(panes),)
        (``start`` = ln q [ln Pa] of the first table point, ``step`` in ln q, ``size`` the table's
        point count, ``slope_low`` = m, ``slope_high`` the last local slope, ``kappa`` = m / n [-],
        ``weak_shift`` [-], ``reference`` = t_ref [s]); ``values``, shape (len(panes), largest
        table size), ln B at t_ref, each row padded with its table's last value. NaN in every field
        of a class that is not GFPM.
    """
    size = max([p.law.table.size for p in panes if p.model == "gfpm"] + [1])
    values = np.full((len(panes), size), np.nan)
    fields = np.full((8, len(panes)), np.nan)
    for k, p in enumerate(panes):
        if p.model != "gfpm":
            continue
        law = p.law
        values[k, :law.table.size] = law.table
        values[k, law.table.size:] = law.table[-1]
        fields[:, k] = (law.log_q0, law.step, law.table.size, law.exponent, law.slope_high, law.duration_coefficient,
                        -law.exponent * math.log(weakened_factor), law.reference_s)
    return RiskTables((*fields, values))


@njit(cache=True, inline="always")
def table_log_risk(x, k, start, step, size, slope_low, slope_high, values):
    """ln B_60 at ln q = x of class k from :class:`RiskTables` (linear, linear theory below, last slope above)."""
    pos = (x - start[k]) / step[k]
    last = int(size[k]) - 1
    if pos <= 0.0:
        return values[k, 0] + slope_low[k] * (x - start[k])
    if pos >= last:
        return values[k, last] + slope_high[k] * (x - start[k] - last * step[k])
    i = int(pos)
    f = pos - i
    return values[k, i] * (1.0 - f) + values[k, i + 1] * f


@njit(cache=True, inline="always")
def _log_mixture(log_a, log_b, share):
    """ln((1 - f) e^a + f e^b) without underflow."""
    a = math.log1p(-share) + log_a if share < 1.0 else -np.inf
    b = math.log(share) + log_b
    top = max(a, b)
    if top == -np.inf:
        return -np.inf
    return top + math.log(math.exp(a - top) + math.exp(b - top))


@njit(cache=True, inline="always")
def _store(i, log_b, weak_shift, share, log_p, normal, weak):
    """Row i from its ln B: F = -expm1(-B) (exact for tiny B), ln F (ln B where F underflows), and the mixture
    with the weakened part, whose ln B is shifted by ``weak_shift``, added in logs where it underflows."""
    f = -math.expm1(-math.exp(min(log_b, 700.0)))
    log_f = math.log(f) if f > 1e-300 else log_b
    normal[i] = f
    if share <= 0.0:
        weak[i] = 0.0
        log_p[i] = log_f
        return
    log_bw = log_b + weak_shift
    fw = -math.expm1(-math.exp(min(log_bw, 700.0)))
    weak[i] = fw
    p = (1.0 - share) * f + share * fw
    if p > 1e-300:
        log_p[i] = math.log(p)
    else:
        log_p[i] = _log_mixture(log_f, math.log(fw) if fw > 1e-300 else log_bw, share)


@njit(parallel=True, cache=True)
def _gfpm_break(load, duration, index, start, step, size, slope_low, slope_high, kappa, weak_shift, reference, values,
                share, log_p, normal, weak):
    """The GFPM path of :func:`sample_break_probability`, compiled: ln B = ln B_ref(L) + kappa ln(t / t_ref), the
    weakened part ln B - m ln c (:func:`_store`). Rows whose class is not GFPM (start NaN) are left."""
    for i in prange(load.size):
        k = index[i]
        if math.isnan(start[k]):
            continue
        if load[i] <= 0.0:
            log_p[i], normal[i], weak[i] = -np.inf, 0.0, 0.0
            continue
        log_b = table_log_risk(math.log(load[i]), k, start, step, size, slope_low, slope_high, values) + kappa[
            k] * math.log(duration[i] / reference[k])
        _store(i, log_b, weak_shift[k], share, log_p, normal, weak)


@njit(parallel=True, cache=True)
def _weibull_break(load, duration, index, reference, exponent, scale, shape, share, factor, log_p, normal, weak):
    """The Weibull path of :func:`sample_break_probability`, compiled: one pass over all classes.

    ln z = beta (ln L + ln(t / t_ref) / n - ln q0) with the sample's class parameters, the weakened
    part ln z - beta ln c (:func:`_store`). Rows whose class is not Weibull (scale NaN) are left.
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
        _store(i, log_z, -shape[k] * math.log(factor), share, log_p, normal, weak)


def sample_break_probability(load_pa, duration_s, index, panes, weakened_share=0.0, weakened_factor=1.0):
    """(ln p_break, F_R(L), F_R,weak(L)) for loads L (Pa) of durations t (s) on panes of classes ``index``.

    The same numbers as :func:`break_probability` per class, in one compiled pass for the GFPM
    and Weibull classes; the parts are probabilities (they may underflow to 0; the log does not).

    Parameters
    ----------
    load_pa : array_like
        Loads L, any shape. [Pa]
    duration_s : array_like
        Load durations t, broadcast to the shape of ``load_pa``. [s]
    index : array_like of int
        The class of each load: an index into ``panes``, as many as loads.
    panes : sequence of PaneClass
        The pane classes.
    weakened_share : float, default 0.0
        f, the share of weakened panes, 0 <= f <= 1. [-]
    weakened_factor : float, default 1.0
        c, a weakened pane's surface strength over a sound pane's. [-]

    Returns
    -------
    log_p : ndarray
        ln p_break, p_break = (1 - f) F_R(L) + f F_R,weak(L); the shape of ``load_pa``; -inf at L = 0. [-]
    normal : ndarray
        F_R(L) of a sound pane, the shape of ``load_pa``. [-]
    weak : ndarray
        F_R,weak(L) of a weakened pane, the shape of ``load_pa`` (0 where f <= 0). [-]
    """
    load = np.ascontiguousarray(load_pa, dtype=float).ravel()
    duration = np.ascontiguousarray(np.broadcast_to(np.asarray(duration_s, dtype=float), np.shape(load_pa))).ravel()
    index = np.ascontiguousarray(index, dtype=np.int64).ravel()
    log_p, normal, weak = np.empty(load.size), np.empty(load.size), np.empty(load.size)
    weibull = [p.model == "weibull" for p in panes]
    field = lambda name: np.array([getattr(p, name) if w else np.nan for p, w in zip(panes, weibull)])  # noqa: E731
    _weibull_break(load, duration, index, field("reference_s"), field("duration_exponent"), field("scale_pa"),
                   field("shape"), float(weakened_share), float(weakened_factor), log_p, normal, weak)
    if any(p.model == "gfpm" for p in panes):
        _gfpm_break(load, duration, index, *risk_tables(panes, weakened_factor), float(weakened_share), log_p, normal,
                    weak)
    for k, pane in enumerate(panes):
        if pane.model in ("weibull", "gfpm"):
            continue
        rows = index == k
        total, part_normal, part_weak = break_probability(normalised_load(load[rows], duration[rows], pane), pane,
                                                          weakened_share, weakened_factor)
        log_p[rows], normal[rows], weak[rows] = total, np.exp(part_normal), np.exp(part_weak)
    shape = np.shape(load_pa)
    return log_p.reshape(shape), normal.reshape(shape), weak.reshape(shape)


def break_probability(normalised_pa, pane: PaneClass, weakened_share=0.0, weakened_factor=1.0):
    """(ln p_break, ln F_R(L*), ln F_R(L* / c)) for loads on panes of one class (user models).

    p_break = (1 - f) F_R(L*) + f F_R(L* / c), added in logs (``logaddexp``), so it is exact
    where either part is far below the smallest double. With f = 0 the second part is -inf.

    Parameters
    ----------
    normalised_pa : array_like
        Duration-normalised loads L* (:func:`normalised_load`). [Pa]
    pane : PaneClass
        A ``weibull`` or ``lognormal`` class.
    weakened_share : float, default 0.0
        f, the share of weakened panes. [-]
    weakened_factor : float, default 1.0
        c, a weakened pane's strength over a sound pane's. [-]

    Returns
    -------
    log_p : ndarray
        ln p_break, the shape of ``normalised_pa`` (ln F_R(L* / c) where f >= 1). [-]
    log_normal : ndarray
        ln F_R(L*), a sound pane's part. [-]
    log_weak : ndarray
        ln F_R(L* / c), a weakened pane's part (-inf everywhere where f <= 0). [-]

    Raises
    ------
    ValueError
        A ``gfpm`` class (:func:`log_strength_cdf`).
    """
    normal = log_strength_cdf(normalised_pa, pane)
    if weakened_share <= 0.0:
        return normal, normal, np.full(np.shape(normal), -np.inf)
    weak = log_strength_cdf(np.asarray(normalised_pa) / weakened_factor, pane)
    if weakened_share >= 1.0:
        return weak, normal, weak
    total = np.logaddexp(math.log1p(-weakened_share) + normal, math.log(weakened_share) + weak)
    return total, normal, weak
