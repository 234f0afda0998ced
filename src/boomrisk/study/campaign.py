"""Campaigns of booms on fixed panes: P(a pane breaks at least once) and expected broken panes.

A pane's strength is not redrawn between booms (breakage.md 3), and neither are its frequency,
damping, frequency factor, weakened state or facade factor, so a campaign is estimated on a
**nested design**: M panes (pane-level inputs from one design), each under B booms (boom-level
inputs from another), both of the scenario's design type with their own seed tags.

Each pane's strength is a flaw state E ~ Exp(1): it breaks at the first boom whose risk B exceeds
E (F_R = 1 - e^-B, the GFPM or a user model: :func:`boomrisk.physics.breakage.log_risk`). The
overpressure is integrated **inside** each boom's load distribution, so that the per-boom CDF of
the risk is smooth and not cut off at the pane's largest sampled load: with p_b(r) the overpressure
at which boom b's risk reaches r, G_k(r) = mean_b F_p,k(p_b(r)) for phase k, and

    P_j = E_E[1 - prod_k G_k(E)^N_k]

by quadrature in ln E (:mod:`boomrisk.study._campaign_kernel`). What stays sampled (DMF,
duration, signature over the B booms) is still raised to the power N, which biases P_j low for
small B (x^N is convex); ``benchmarks/records/campaign_convergence.md`` measures the bias in B at
every shipped campaign's N. With a fixed overpressure nothing smooths G: the same formula over the
booms' empirical risks is then a **lower bound** and says so. The weakened share f enters as the
mixture (1 - f) P_j(sound) + f P_j(weak) of the pane's two states.

Expected broken panes sum panes x P over regions (per class, weighted by the class shares). Its
confidence interval is a percentile bootstrap over the design's panes (each pane with its B
booms resampled whole). The prediction interval of the realised count: given the booms, each
pane breaks or not independently, so the count of a region is binomial (never above its pane
count). The booms are shared: a share ``common_variance_share`` of the variance of ln p (flight-to-
flight variation, weather) is one draw per boom for every pane under it [uncertain: default 0.5],
the rest local (turbulence, site), and so is the positive-phase duration. The expected count is the same for every share (each pane's
marginal); the common part enters the prediction interval only, through draws of the booms'
common factors (:func:`_common_probabilities`, tested against a brute force in which all panes
share each boom's draw). Static fatigue across booms is not
modelled: a pane breaks at the largest risk it sees (cumulative fatigue would add about x1.0-1.6
to the count).

References
----------
.. [1] W. L. Beason and J. R. Morgan, "Glass failure prediction model", J. Struct. Eng. 110(2),
   197-212, 1984 (the risk B and its flaw-state reading).
.. [2] The project's breakage data sheet (docs/user-guide/breakage.md), sections 2.2 and 3.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pandas as pd
from scipy import special

from boomrisk.physics.breakage import log_risk
from boomrisk.study.sampling import COLUMNS, unit_design
from boomrisk.study.scenario import BREAKAGE_FIELDS, OPTIONAL_EFFECTS, Scenario, _parameter, validate_config

__all__ = ["NestedDesign", "nested_design", "pane_campaign_probability", "campaign_probabilities", "campaign_table",
           "grown_design", "campaign_curve", "one_at_a_time", "MAX_PANES"]

#: Seed streams of the nested design's two levels (the study uses 0, its breakage design 1).
PANE_STREAM, BOOM_STREAM = 2, 3
BOOTSTRAP_METHOD = "percentile bootstrap over the nested design's panes"
PREDICTION_METHOD = ("binomial counts of the region's panes given the booms (each pane breaks or not "
                     "independently), their probability drawn from the bootstrap")
#: Share of the variance of ln p common to every pane under a boom (flight-to-flight variation, weather) [uncertain].
COMMON_VARIANCE_SHARE = 0.5
#: Draws of the booms' common parts, the panes of the design and sampled booms per pane they are computed on,
#: the grid of the common factor, and binomial counts per draw, for the prediction interval. The draws set its
#: precision: with 400 draws on 256 panes the UK campaign's upper end moved from 124 to 157 between seeds, and
#: 64 panes moved it less than that; 1,600 draws on 64 panes take half the time
#: (benchmarks/records/campaign_prediction.md).
COMMON_DRAWS, COMMON_PANES, COMMON_BOOMS, COMMON_GRID, PREDICTION_BINOMIALS = 1600, 64, 32, 25, 25
#: Values of the positive-phase duration (equal-probability bins) the panes are re-solved at for its common part.
DURATION_SETS = 5
#: Fine bins of the common normal score the draws are counted in (z in [-5, 5], the tails in the end bins).
FINE_BINS = 4000
#: The trapezoid rule in ln E starts at this step, halved (down to RULE_MIN_STEP) until the campaign's mean over
#: the first RULE_PROBE panes moves by less than RULE_TOLERANCE between two steps; the finer of the two is used and
#: the last move reported. The integrand is smooth and decays at both ends, so the rule converges fast: a step of
#: 1 is within 3e-6 of the limit for the UK campaign's few booms, 0.5 within 7e-5 for a town's 730
#: (benchmarks/records/campaign_rule.md).
RULE_STEP, RULE_MIN_STEP, RULE_PROBE, RULE_TOLERANCE = 1.0, 1.0 / 64, 128, 1e-4
#: The rule's step where a caller gives none (the tables choose theirs: :func:`_rule_step`).
DEFAULT_STEP = 0.25
#: Panes of the design the one-at-a-time table is computed on (the baseline on the same panes: paired ratios).
ONE_AT_A_TIME_PANES = 256
SMOOTH = "overpressure integrated inside each boom's load distribution"
LOWER_BOUND = ("lower bound: a fixed overpressure leaves the booms' empirical risks raised to the power N "
               "(sample analysis.campaign_design.booms >= N to shrink the gap)")
#: The campaign design's panes double until the expected count reaches analysis.target_relative_error, up to this.
MAX_PANES = 16384

_PANE_FIELDS = ("window.damping", "window.frequency_hz", "window.frequency_factor")


class NestedDesign(dict):
    """Arrays of the nested design: per pane (M), per boom (M, B) and the DMF of each pair."""


def _level(scenario, fields, presence, n, stream, extra):
    dims = [f for f in fields if scenario.parameters[f].sampled]
    dims += [f"present:{f}" for f in presence]
    dims += extra
    u = unit_design(scenario.design, scenario.seed, n, len(dims), 0, n, stream)
    return {name: u[:, k] for k, name in enumerate(dims)}


def _facade_parameters(scenario):
    """The facade factor of every campaign region: {(campaign, region): Parameter} (default exactly 1)."""
    out = {}
    for campaign in scenario.config.get("campaigns", []):
        for region in campaign["regions"]:
            out[campaign["name"], region["name"]] = _parameter("region.facade_factor",
                                                               region.get("facade_factor", {"value": 1.0}))
    return out


def nested_design(scenario: Scenario, panes: int | None = None) -> NestedDesign:
    """Sample the campaign design (sizes from ``analysis.campaign_design``, or ``panes``) and solve every pair."""
    from boomrisk.physics.response import dmf

    sizes = scenario.analysis["campaign_design"]
    m, b = panes or sizes["panes"], sizes["booms"]
    params = scenario.parameters
    pane_fields = [f for f in _PANE_FIELDS if f in params]
    facades = [f"facade:{c}:{r}" for (c, r), p in _facade_parameters(scenario).items() if p.sampled]
    pane_u = _level(scenario, pane_fields, [], m, PANE_STREAM,
                    (["pane_class", "weakened"] if len(scenario.panes) > 1 else ["weakened"]) + facades)
    boom_fields = [f for f in params if f not in _PANE_FIELDS and f not in BREAKAGE_FIELDS]
    presence = [f for f in boom_fields if f in OPTIONAL_EFFECTS and params[f].probability < 1]
    pressure, _ = scenario.overpressure
    boom_u = _level(scenario, boom_fields + [pressure.field], presence, m * b, BOOM_STREAM, [])
    out = NestedDesign()
    for field in pane_fields:
        p = params[field]
        out[COLUMNS.get(field, field.split(".")[1])] = p.ppf(pane_u[field]) if p.sampled else p.ppf(np.empty(m))
    shares = np.cumsum([p.share for p in scenario.panes])
    out["pane_class"] = (np.minimum(np.searchsorted(shares / shares[-1], pane_u["pane_class"], side="right"),
                                    len(scenario.panes) - 1) if "pane_class" in pane_u else np.zeros(m, dtype=int))
    out["weakened_uniform"] = pane_u["weakened"]
    for name in facades:
        out[name] = pane_u[name]  # a uniform: the factor is drawn from the scenario's law when used
    if "frequency_hz" not in out:
        out["frequency_hz"] = np.array([p.frequency_hz for p in scenario.panes])[out["pane_class"]] * out[
            "frequency_factor"]
    for field in boom_fields:
        p = params[field]
        values = p.ppf(boom_u[field]) if p.sampled else p.ppf(np.empty(m * b))
        if f"present:{field}" in boom_u:
            values = np.where(boom_u[f"present:{field}"] < p.probability, values, OPTIONAL_EFFECTS[field])
        out[COLUMNS[field]] = values.reshape(m, b)
    out["pressure_uniform"] = boom_u[pressure.field].reshape(m, b) if pressure.sampled else None
    nu = (out["frequency_hz"] * np.sqrt(1.0 - out["damping"] ** 2))[:, None] * out["positive_duration_s"]
    result = dmf(nu, **{k: out[k] for k in ("s", "r", "u", "h", "delay", "amp")},
                 damping=np.broadcast_to(out["damping"][:, None], nu.shape))
    out["dmf"] = result.total
    out["nu"] = nu
    return out


def _phase_parameter(scenario, phase):
    """(Parameter, factor to Pa, ln of the scale) of a phase's overpressure."""
    from boomrisk.physics.glass import PSF

    for key, factor in (("overpressure_pa", 1.0), ("overpressure_psf", PSF)):
        if key in phase:
            return _parameter(f"boom.{key}", phase[key]), factor, 0.0
    base, to_pa = scenario.overpressure
    return base, to_pa, math.log(phase.get("overpressure_scale", 1.0))


def _pressure_table(parameter, to_pa, log_scale, points=32769):
    """ln F_p and ln S_p (the survival function) on a uniform grid of ln p (Pa), for the campaign kernel.

    The grid spans the normal scores |z| <= 37 of the (truncated) distribution, where F and S are
    below 1e-298; ln F and ln S come from ``logcdf``/``logsf`` (the truncation renormalised), so
    that both tails are exact. Read linearly in ln p: with 32,769 points the interpolation error of
    a log-normal's ln F is below 1e-6 relative for sigma_ln >= 0.1 (h^2 / (8 sigma^2)).
    """
    lo, hi = parameter.cdf_range
    dist = parameter.dist
    z = 37.0
    with np.errstate(all="ignore"):
        x_lo = float(dist.ppf(lo + special.ndtr(-z) * (hi - lo)))
        x_hi = float(dist.isf((1.0 - hi) + special.ndtr(-z) * (hi - lo)))
    x_lo = max(x_lo, float(dist.ppf(lo)) if lo > 0 else x_lo, 1e-300)
    grid = np.linspace(math.log(x_lo), math.log(x_hi), points)
    x = np.exp(grid)
    with np.errstate(all="ignore"):
        if lo == 0.0 and hi == 1.0:
            log_cdf, log_sf = dist.logcdf(x), dist.logsf(x)
        else:
            width = hi - lo
            log_cdf = np.log(np.clip(dist.cdf(x) - lo, 0.0, None) / width)
            log_sf = np.log(np.clip(dist.sf(x) - (1.0 - hi), 0.0, None) / width)
    shift = math.log(to_pa) + log_scale
    log_median = math.log(float(parameter.ppf(np.array([0.5]))[0])) + shift
    return (grid[0] + shift, grid[1] - grid[0], np.maximum(log_cdf, -1e300), np.maximum(log_sf, -1e300),
            log_median)


def _risk_law(pane):
    """Class ``pane``'s risk law Lambda as a monotone table: (start, step, values, slope_low, slope_high).

    ln B = Lambda(ln p + l) + v (l, v per pane-boom pair, :func:`_pair_terms`). GFPM: Lambda = ln B_60.
    Weibull: beta (x - ln q0), exactly linear. Log-normal: ln(-ln Phi(-(x - ln median) / sigma)).
    """
    if pane.model == "gfpm":
        law = pane.law
        return law.log_q0, law.step, law.table, law.exponent, law.slope_high
    if pane.model == "weibull":
        return math.log(pane.scale_pa), 1.0, np.array([0.0, pane.shape]), pane.shape, pane.shape
    sigma = pane.shape
    w = np.linspace(-37.0, 8.0, 4501)
    x = math.log(pane.scale_pa) + sigma * w
    # B = -ln(1 - Phi(w)): ln B from log_ndtr(w) in the lower tail, where 1 - Phi(w) rounds to 1
    with np.errstate(divide="ignore"):
        values = np.where(w < -5.0, special.log_ndtr(w) + np.log1p(special.ndtr(w) / 2.0),
                          np.log(-special.log_ndtr(-w)))
    slope = lambda i, j: float((values[j] - values[i]) / (x[j] - x[i]))  # noqa: E731
    return float(x[0]), float(x[1] - x[0]), values, slope(0, 1), slope(-2, -1)


def _pair_terms(scenario, design, pane_index, facade):
    """(l, v, shift_l, shift_v) of class ``pane_index``'s pane-boom pairs: ln B = Lambda(ln p + l) + v.

    GFPM: l = ln(DMF facade), v = (m / n) ln(t / t_ref), a weakened pane v - m ln c. User models:
    l = ln(DMF facade (t / t_ref)^(1/n)), v = 0, a weakened pane l - ln c.
    """
    pane = scenario.panes[pane_index]
    factor = scenario.weakened["strength_factor"]
    rows = design["pane_class"] == pane_index
    duration = _durations(scenario, design, pane)[rows]
    with np.errstate(divide="ignore"):
        offset = np.log(design["dmf"][rows]) + np.log(facade[rows])[:, None]
    if pane.model == "gfpm":
        v = pane.law.duration_coefficient * np.log(duration / pane.law.reference_s)
        return offset, v, 0.0, -pane.law.exponent * math.log(factor)
    offset = offset + np.log(duration / pane.reference_s) / pane.duration_exponent
    return offset, np.zeros_like(offset), -math.log(factor), 0.0


def campaign_probabilities(scenario, design, campaign, region, counts, tables=None, subset=None,
                           booms=None, step=DEFAULT_STEP, term_sets=None, phase_set=None) -> tuple[np.ndarray, bool]:
    """P(break at least once) of the design's panes for each row of ``counts`` (vectors of booms per phase).

    ``tables``: the phases' overpressure tables (:func:`_pressure_table`), by default the region's own;
    ``subset``: a mask of the design's panes to compute (default all); ``booms``: use only each pane's
    first so many sampled booms (default all); ``step``: the trapezoid rule's step in ln E (the tables choose
    theirs, :func:`_rule_step`);
    ``term_sets``: designs whose pane-boom terms the phases take, ``phase_set`` the index of each phase's
    (default: ``design`` for every phase). Returns (P of shape (panes,
    vectors), smooth): ``smooth`` is False where a phase's overpressure is fixed and the result is a
    lower bound (module docstring).
    """
    from boomrisk.study._campaign_kernel import campaign_probabilities as kernel, sparse_counts, term_set_phases

    counts = np.atleast_2d(np.asarray(counts, dtype=float))
    nz_start, nz_phase, nz_count = sparse_counts(counts)
    share = scenario.weakened["share"]
    law = _facade_parameters(scenario)[campaign["name"], region["name"]]
    m = design["pane_class"].size
    subset = np.ones(m, dtype=bool) if subset is None else subset
    facade = law.ppf(design[f"facade:{campaign['name']}:{region['name']}"]) if law.sampled else law.ppf(np.empty(m))
    phases = [_phase_parameter(scenario, phase) for phase in region["phases"]]
    sampled = all(p.sampled for p, _, _ in phases)
    if sampled and tables is None:
        tables = [_pressure_table(p, to_pa, scale) for p, to_pa, scale in phases]
    if sampled:  # the phases' tables stacked for the kernel, once for every class and state
        size = max(t[2].size for t in tables)
        log_cdf = np.full((len(tables), size), -1e300)
        log_sf = np.full((len(tables), size), -1e300)
        for i, t in enumerate(tables):
            log_cdf[i, :t[2].size], log_sf[i, :t[3].size] = t[2], t[3]
    phase_index = np.zeros(len(tables) if tables is not None else 1, dtype=np.int64) if phase_set is None \
        else np.asarray(phase_set, dtype=np.int64)
    set_start, set_phases = term_set_phases(phase_index, len(term_sets or [design]))
    out = np.zeros((int(subset.sum()), counts.shape[0]))
    for k, pane in enumerate(scenario.panes):
        rows = design["pane_class"] == k
        if not (rows & subset).any():
            continue
        keep = subset[rows]
        sets = []
        for variant in (term_sets or [design]):
            offset, v, shift_l, shift_v = _pair_terms(scenario, variant, k, facade)
            sets.append((offset[keep, :booms], np.broadcast_to(v, offset.shape)[keep, :booms]))
        offsets = np.ascontiguousarray(np.stack([o for o, _ in sets]))
        vs = np.ascontiguousarray(np.stack([w for _, w in sets]))
        offset, v = sets[0]
        states = [(0.0, 0.0, 1.0 - share)] + ([(shift_l, shift_v, share)] if share > 0 else [])
        total = np.zeros((offset.shape[0], counts.shape[0]))
        if sampled:  # the class's risk law and its inverse, and the phases' tables, for both states
            start, law_step, values, low, high = _risk_law(pane)
            if not np.all(np.isfinite(values)):
                raise ValueError(f"pane class {pane.name}: its risk table is not finite")
            y = np.linspace(values[0], values[-1], 4 * values.size + 1)
            x_of_y = np.interp(y, values, start + law_step * np.arange(values.size))
        for dl, dv, weight in states:
            if weight == 0:
                continue
            if sampled:
                part = np.empty((offset.shape[0], counts.shape[0]))
                kernel(offsets, vs, set_start, set_phases, np.array([start]), np.array([law_step]),
                       np.array([float(values.size)]), np.ascontiguousarray(values[None, :]), float(y[0]), float(y[1] - y[0]), float(y.size), x_of_y,
                       float(low), float(high), np.array([t[0] for t in tables]), np.array([t[1] for t in tables]),
                       np.array([float(t[2].size) for t in tables]), log_cdf, log_sf,
                       np.array([t[4] for t in tables]), float(dl), float(dv), float(step), nz_start, nz_phase,
                       nz_count, part)
            else:
                with np.errstate(divide="ignore"):  # a phase at overpressure 0: ln p = -inf, risk 0
                    log_p = [np.log(float(p.ppf(np.array([0.5]))[0]) * to_pa) + scale for p, to_pa, scale in phases]
                    risks = np.stack([np.exp(_log_risk_pairs(pane, lp + offset + dl, v + dv)) for lp in log_p],
                                     axis=1)
                    part = np.stack([pane_campaign_probability(risks, c, lambda r: np.log(-np.expm1(-r)))
                                     for c in counts], axis=1)
            total += weight * part
        out[(rows & subset)[subset]] = total
    return out, sampled


def _log_risk_pairs(pane, log_load, v):
    """ln B at ln(load) ``log_load`` (already with l) plus ``v``, by the class's risk law."""
    start, step, values, low, high = _risk_law(pane)
    grid = start + step * np.arange(values.size)
    inside = np.interp(log_load, grid, values)
    return np.where(log_load < grid[0], values[0] + low * (log_load - grid[0]),
                    np.where(log_load > grid[-1], values[-1] + high * (log_load - grid[-1]), inside)) + v


def pane_campaign_probability(loads, booms, log_cdf) -> np.ndarray:
    """E_R[1 - prod_k G_k(R)^N_k] per row (pane), exactly, for loads of shape (panes, phases, B).

    ``booms`` are the N_k; ``log_cdf(v)`` is ln F_R at loads v (any shape); G_k is the empirical
    CDF of the pane's B loads of phase k. The integrand is a step function of R between the sorted
    loads, so the expectation is a finite sum. Raising an empirical CDF to the power N biases it
    low (Jensen): the campaign uses this only for a fixed overpressure, as a lower bound.
    """
    loads = np.asarray(loads, dtype=float)
    panes, phases, b = loads.shape
    flat = loads.reshape(panes, phases * b)
    order = np.argsort(flat, axis=1, kind="stable")
    v = np.take_along_axis(flat, order, axis=1)
    label = order // b
    log_product = np.zeros((panes, phases * b))
    for k, n in enumerate(booms):
        if n == 0:
            continue
        count = np.cumsum(label == k, axis=1)  # loads of phase k at or below v_i
        with np.errstate(divide="ignore"):
            log_product += n * np.log(count / b)
    if not any(n > 0 for n in booms):
        return np.zeros(panes)
    g = -np.expm1(log_product)  # 1 - prod_k G_k(R)^N_k on [v_i, v_i+1)
    cdf = np.exp(log_cdf(v))
    steps = np.diff(cdf, axis=1)
    return cdf[:, 0] + np.sum(steps * g[:, :-1], axis=1)


def _durations(scenario, design, pane):
    """Load durations (s) of the design's pane-boom pairs for a class's duration exponent (cached in ``design``)."""
    from boomrisk.study.shards import load_durations

    setting = scenario.config["glass"]["load_duration"]
    key = ("duration", setting, pane.duration_exponent if setting == "equivalent" else None)
    if key not in design:
        m, b = design["dmf"].shape
        columns = {k: design[k] for k in ("s", "r", "u", "h", "delay", "amp", "positive_duration_s", "dmf", "nu")}
        columns["damping"] = np.broadcast_to(design["damping"][:, None], (m, b))
        design[key] = load_durations(setting, columns, pane.duration_exponent)
    return design[key]


def _by_class(scenario, design, values):
    """Class means of per-pane values, and their mix by the class shares."""
    classes = design["pane_class"]
    means = {p.name: float(values[classes == k].mean()) if (classes == k).any() else 0.0
             for k, p in enumerate(scenario.panes)}
    return means, sum(p.share * means[p.name] for p in scenario.panes)


def _bootstrap_mix(scenario, classes, values):
    """:func:`_by_class`'s mix for each row of a bootstrap (``classes``, ``values``: resamples x panes): the class
    means of the row's values (0 for a class the row lacks), weighted by the class shares."""
    mix = np.zeros(classes.shape[0])
    for k, pane in enumerate(scenario.panes):
        member = classes == k
        n = member.sum(axis=1)
        total = np.where(member, values, 0.0).sum(axis=1)
        mix += pane.share * np.divide(total, n, out=np.zeros_like(total), where=n > 0)
    return mix


def _counts_of(region, scale=None):
    """Booms per phase of a region, scaled to ``scale`` booms in all (at least one boom)."""
    counts = np.array([phase["booms"] for phase in region["phases"]], dtype=float)
    if scale is None:
        return counts
    scaled = np.round(counts * scale / counts.sum())
    if scaled.sum() == 0:
        scaled[int(np.argmax(counts))] = 1
    return scaled


def _rule_step(scenario, design, campaign, region, counts):
    """The rule's step in ln E for this region and its measured relative error (module constants RULE_*)."""
    m = design["pane_class"].size
    probe = np.arange(m) < min(m, RULE_PROBE)
    step = RULE_STEP
    coarse, smooth = campaign_probabilities(scenario, design, campaign, region, counts, subset=probe, step=step)
    if not smooth:
        return step, 0.0
    while True:
        fine, _ = campaign_probabilities(scenario, design, campaign, region, counts, subset=probe, step=step / 2)
        a, b = float(coarse.mean()), float(fine.mean())
        error = abs(a - b) / b if b > 0 else 0.0
        step /= 2
        if error < RULE_TOLERANCE or step <= RULE_MIN_STEP:
            return step, error
        coarse = fine


def _region_table(scenario, design, campaign, region, extra_totals=(), step=None):
    """Per design pane P_j, P_j at each total number of booms in ``extra_totals`` (phases in proportion), whether
    the estimate is smooth, and the rule's step and measured relative error.

    The region's own counts are integrated in a call of their own, since the integral's range in
    ln E is set by the smallest N of a call (one boom needs the widest). ``step``: the rule's step, or
    None to choose it (:func:`_rule_step`). The region's P_j are kept in ``design`` under the scenario's
    hash, so that a second table of the same study on the same design does not integrate them again.
    """
    counts = _counts_of(region)[None, :]
    key = ("campaign", scenario.sha256(), campaign["name"], region["name"], step)
    if key not in design:
        error = 0.0
        if step is None:
            step, error = _rule_step(scenario, design, campaign, region, counts)
        main, smooth = campaign_probabilities(scenario, design, campaign, region, counts, step=step)
        design[key] = (main, smooth, step, error)
    main, smooth, step, error = design[key]
    at = np.empty((main.shape[0], 0))
    if len(extra_totals):
        at, _ = campaign_probabilities(scenario, design, campaign, region,
                                       np.array([_counts_of(region, n) for n in extra_totals]), step=step)
    return main[:, 0], at, smooth, (step, error)


def _common_split(scenario, region, share):
    """Each phase's overpressure split into a common and a local part: [(local table, sigma_common)], or None.

    ln p = ln p_median + sigma Z with Z = sqrt(share) Z_common + sqrt(1 - share) Z_local: the common part
    is one draw per boom shared by every pane under it (flight-to-flight variation, weather), the local
    part one per pane and boom (turbulence, site). Only a plain log-normal (no loc, no bounds) splits so;
    any other phase gives None (no common part).
    """
    out = []
    for phase in region["phases"]:
        parameter, to_pa, scale = _phase_parameter(scenario, phase)
        spec = parameter.spec
        if (not parameter.sampled or spec.get("dist") != "lognorm" or spec.get("loc", 0.0) != 0.0
                or parameter.cdf_range != (0.0, 1.0)):
            return None
        sigma = float(spec["s"])
        local = _parameter(parameter.field, {"dist": "lognorm", "s": sigma * math.sqrt(1.0 - share),
                                             "scale": spec.get("scale", 1.0)})
        out.append((_pressure_table(local, to_pa, scale), sigma * math.sqrt(share)))
    return out


def _duration_sets(scenario, design):
    """The design's panes re-solved at each of DURATION_SETS equal-probability values of the positive-phase
    duration (the conditional median of each bin), the duration being common to every pane under a boom; one
    set, the design itself, when the duration is a constant."""
    from boomrisk.physics.response import dmf

    parameter = scenario.parameters["boom.positive_duration_s"]
    if not parameter.sampled:
        return [design]
    sets = []
    for i in range(DURATION_SETS):
        variant = NestedDesign({k: v for k, v in design.items() if not isinstance(k, tuple)})
        tau = float(parameter.ppf(np.array([(i + 0.5) / DURATION_SETS]))[0])
        variant["positive_duration_s"] = np.full(design["dmf"].shape, tau)
        variant["nu"] = (design["frequency_hz"] * np.sqrt(1.0 - design["damping"] ** 2))[:, None] * tau
        variant["dmf"] = dmf(variant["nu"], **{k: design[k] for k in ("s", "r", "u", "h", "delay", "amp")},
                             damping=np.broadcast_to(design["damping"][:, None], variant["nu"].shape)).total
        sets.append(variant)
    return sets


def _common_probabilities(scenario, design, campaign, region, split, rng, step=DEFAULT_STEP):
    """P-bar over the design's first COMMON_PANES panes (each with its first COMMON_BOOMS sampled booms) for each
    of COMMON_DRAWS draws of the booms' common parts: the common factor of the overpressure and the
    positive-phase duration, both one draw per boom for every pane under it.

    The common parts of a draw enter as pseudo-phases: for each of the duration's DURATION_SETS values (the
    panes re-solved there, :func:`_duration_sets`) each phase's local overpressure table shifted by ln eps on
    a grid of COMMON_GRID points in [-5, 5] common standard deviations, each boom's eps split between its two
    grid neighbours (linear weights), so that sum_i ln G(s; eps_i, tau_i) is one kernel call for all draws.
    """
    sub = _first_panes(design, COMMON_PANES)
    sets = _duration_sets(scenario, sub)
    grid = np.linspace(-5.0, 5.0, COMMON_GRID) if any(sigma > 0 for _, sigma in split) else np.zeros(1)
    width = len(split) * grid.size
    tables, phase_set, counts = [], [], np.zeros((COMMON_DRAWS, len(sets) * width))
    # The booms' common normal scores, binned: a multinomial count over fine bins of z (memory independent of N;
    # the tails beyond +-5 fall in the end bins), each fine bin split between its two grid neighbours.
    fine_edges = np.concatenate([[-np.inf], np.linspace(-5.0, 5.0, FINE_BINS + 1)[1:-1], [np.inf]])
    fine_mass = np.diff(special.ndtr(fine_edges))
    fine_mass /= fine_mass.sum()
    centres = np.linspace(-5.0, 5.0, FINE_BINS + 1)
    centres = 0.5 * (centres[:-1] + centres[1:])
    spread = np.ones((FINE_BINS, 1))
    if grid.size > 1:
        position = (centres + 5.0) / 10.0 * (grid.size - 1)
        index = np.minimum(position.astype(np.int64), grid.size - 2)
        frac = position - index
        spread = np.zeros((FINE_BINS, grid.size))
        spread[np.arange(FINE_BINS), index] = 1.0 - frac
        spread[np.arange(FINE_BINS), index + 1] = frac
    for g in range(len(sets)):
        for k, ((p0, dp, log_cdf, log_sf, log_median), sigma_c) in enumerate(split):
            tables += [(p0 + sigma_c * e, dp, log_cdf, log_sf, log_median + sigma_c * e) for e in grid]
            phase_set += [g] * grid.size
    for k in range(len(split)):
        # each draw's booms of phase k over the duration bins (equal probabilities), then their eps over the grid
        per_set = rng.multinomial(int(region["phases"][k]["booms"]), np.full(len(sets), 1.0 / len(sets)),
                                  size=COMMON_DRAWS)
        for g in range(len(sets)):
            fine = rng.multinomial(per_set[:, g], fine_mass)  # one draw per row, in order (as a loop would)
            column = g * width + k * grid.size
            counts[:, column:column + grid.size] = fine @ spread
    probabilities, _ = campaign_probabilities(scenario, sub, campaign, region, counts, tables, None, COMMON_BOOMS,
                                              step, sets, phase_set)
    classes = sub["pane_class"]
    m = design["pane_class"].size
    return (sum(p.share * probabilities[classes == k].mean(axis=0) for k, p in enumerate(scenario.panes)
                if (classes == k).any()), np.arange(m) < classes.size)


def _prediction_interval(scenario, design, campaign, per_pane_by_region, boot_by_region, confidence, steps):
    """Quantiles of the realised count, and the method: given the booms, binomial counts of each region's
    panes; their probability drawn from the bootstrap, and with a common part of the overpressure spread,
    from the booms' common draws (:func:`_common_probabilities`). Returns (low, high, method, the common
    share applied: 0 where no phase splits)."""
    share = campaign.get("common_variance_share", COMMON_VARIANCE_SHARE)
    rng = np.random.default_rng(np.random.SeedSequence(scenario.seed, spawn_key=(PANE_STREAM, 98)))
    total = np.zeros((COMMON_DRAWS, PREDICTION_BINOMIALS))
    common_used = approximated = False
    for region, per_pane, boot, step in zip(campaign["regions"], per_pane_by_region, boot_by_region, steps):
        _, mix = _by_class(scenario, design, per_pane)
        p_bar = np.full(COMMON_DRAWS, mix)
        duration = scenario.parameters["boom.positive_duration_s"].sampled
        split = _common_split(scenario, region, share) if (share > 0 or duration) else None
        if split is not None and mix > 0:
            common, _ = _common_probabilities(scenario, design, campaign, region, split, rng, step)
            # the draws give the spread; their mean is set to the marginal, which the expected count is (the
            # draws' own mean carries the discretisation of the duration and the subset of panes and booms)
            p_bar = common * (mix / common.mean()) if common.mean() > 0 else p_bar
            common_used = True
        ratio = boot[rng.integers(0, boot.size, COMMON_DRAWS)] / mix if mix > 0 else np.ones(COMMON_DRAWS)
        p = np.clip(p_bar * ratio, 0.0, 1.0)[:, None]
        panes = round(region["panes"])
        approximated |= panes > BINOMIAL_MAX_PANES
        total += _binomial_counts(rng, panes, p, total.shape)
    alpha = (1.0 - confidence) / 2.0
    low, high = np.quantile(total.ravel(), [alpha, 1.0 - alpha], method="inverted_cdf")
    method = PREDICTION_METHOD + (f"; a share {share:g} of the variance of ln p and the positive-phase duration "
                                  f"common to every pane under a boom ({COMMON_DRAWS} draws of the booms' common "
                                  f"parts)" if common_used else "; no common part of the booms")
    if approximated:
        method += f"; {LARGE_REGION_METHOD}"
    return _count(low), _count(high), method, share if common_used else 0.0


#: Regions of more panes than this draw their realised count from the binomial's limit laws (numpy's binomial
#: takes a 64-bit count of trials).
BINOMIAL_MAX_PANES = 2**62
LARGE_REGION_METHOD = ("a region of more than 2^62 panes: its count drawn from the binomial's limits, Poisson(N p) "
                       "where N p < 1e6, else the normal law of mean N p and variance N p (1 - p), rounded")


def _binomial_counts(rng, panes, p, shape):
    """Realised broken-pane counts of a region of ``panes`` panes, each breaking with probability ``p``.

    Binomial(panes, p), exactly, up to :data:`BINOMIAL_MAX_PANES` panes; beyond, the binomial's limits
    (:data:`LARGE_REGION_METHOD`), so that a region of 1e300 panes gives finite counts near panes x p.
    """
    if panes <= BINOMIAL_MAX_PANES:
        return rng.binomial(int(panes), p, size=shape)
    mean = float(panes) * p
    small = mean < 1e6
    poisson = rng.poisson(np.where(small, mean, 0.0), size=shape)
    normal = mean + np.sqrt(mean * (1.0 - p)) * rng.standard_normal(shape)
    return np.where(small, poisson, np.maximum(np.round(normal), 0.0))


def _count(value):
    """A realised count as a JSON number: an int where a float holds it exactly (below 2^53), else the float."""
    value = float(value)
    return int(value) if abs(value) < 2.0**53 else value


def _campaign_summary(scenario, design, campaign, confidence, resample, prediction=True, step=None):
    """Rows of one campaign's table and its summary entry, on a given design."""
    rows, per_pane_by_region, boot_by_region, rule_errors, steps = [], [], [], [], []
    classes = design["pane_class"]
    expected_total, smooth_all = 0.0, True
    n_boot = resample.shape[0]
    boot_total = np.zeros(n_boot)
    for region in campaign["regions"]:
        per_pane, _, smooth, (region_step, rule_error) = _region_table(scenario, design, campaign, region, step=step)
        rule_errors.append(rule_error)
        steps.append(region_step)
        smooth_all &= smooth
        by_class, mix = _by_class(scenario, design, per_pane)
        boot = _bootstrap_mix(scenario, classes[resample], per_pane[resample])
        low, high = np.quantile(boot, [(1 - confidence) / 2, (1 + confidence) / 2])
        booms = sum(phase["booms"] for phase in region["phases"])
        for name, p in [("all", mix)] + [(c.name, by_class[c.name]) for c in scenario.panes]:
            share = 1.0 if name == "all" else next(c.share for c in scenario.panes if c.name == name)
            rows.append({"campaign": campaign["name"], "region": region["name"], "pane_class": name,
                         "booms": booms, "panes": region["panes"] * share, "p_break_campaign": p,
                         "expected_broken": region["panes"] * share * p,
                         "ci_low": region["panes"] * low if name == "all" else math.nan,
                         "ci_high": region["panes"] * high if name == "all" else math.nan,
                         "interval": BOOTSTRAP_METHOD if name == "all" else "",
                         "estimate": SMOOTH if smooth else LOWER_BOUND})
        expected_total += region["panes"] * mix
        boot_total += region["panes"] * boot
        per_pane_by_region.append(per_pane)
        boot_by_region.append(boot)
    low, high = np.quantile(boot_total, [(1 - confidence) / 2, (1 + confidence) / 2])
    rule_error = max(rule_errors)  # the rule's measured error, added to the interval as the quadratures' elsewhere
    panes = sum(region["panes"] for region in campaign["regions"])  # no more can break
    low, high = max(0.0, low - rule_error * expected_total), min(panes, high + rule_error * expected_total)
    pred = (_prediction_interval(scenario, design, campaign, per_pane_by_region, boot_by_region, confidence, steps)
            if prediction else (None, None, "not computed", None))
    summary = {"expected_broken": expected_total, "ci_low": float(low), "ci_high": float(high),
               "interval": BOOTSTRAP_METHOD + ", widened by the rule's measured error (within 0 and the panes)",
               "relative_half_width": float((high - low) / 2 / expected_total) if expected_total > 0 else math.inf,
               "quadrature_error": rule_error, "rule_step": min(steps),
               "prediction_low": pred[0], "prediction_high": pred[1], "prediction": pred[2],
               "common_variance_share": pred[3],
               "estimate": SMOOTH if smooth_all else LOWER_BOUND, "panes_in_design": int(classes.size),
               "observed": campaign.get("observed", {})}
    return rows, summary


def _resample(scenario, m):
    n_boot = scenario.analysis["campaign_design"]["bootstrap"]
    rng = np.random.default_rng(np.random.SeedSequence(scenario.seed, spawn_key=(PANE_STREAM, 99)))
    return rng.integers(0, m, size=(n_boot, m))


def campaign_table(scenario: Scenario, design: NestedDesign | None = None, prediction=True,
                   step=None) -> tuple[pd.DataFrame, dict]:
    """Every campaign's regions: P(break at least once) per class and mix, and expected broken panes.

    ``prediction``: also the prediction interval of the realised count (the costly part with a common
    share of the overpressure spread); the one-at-a-time table and the pane growth leave it out.
    ``step``: the campaign rule's step in ln E for every region (default: chosen per region).

    Returns the table (one row per campaign, region and pane class or "all") and a summary dict
    per campaign: expected broken panes with its bootstrap confidence interval and the prediction
    interval of the realised count.
    """
    design = nested_design(scenario) if design is None else design
    confidence = scenario.analysis["confidence"]
    resample = _resample(scenario, design["pane_class"].size)
    rows, summary = [], {}
    for campaign in scenario.config.get("campaigns", []):
        part, summary[campaign["name"]] = _campaign_summary(scenario, design, campaign, confidence, resample,
                                                            prediction, step)
        rows += part
    return pd.DataFrame(rows), summary


def grown_design(scenario: Scenario) -> NestedDesign:
    """The nested design, its panes doubled until every campaign's expected count reaches
    ``analysis.target_relative_error`` (relative half-width of its confidence interval), up to MAX_PANES."""
    design = nested_design(scenario)
    target = scenario.analysis.get("target_relative_error")
    if target is None:
        return design
    while design["pane_class"].size < MAX_PANES:
        _, summary = campaign_table(scenario, design, prediction=False)
        if all(s["relative_half_width"] <= target or s["expected_broken"] == 0 for s in summary.values()):
            break
        design = nested_design(scenario, panes=min(2 * design["pane_class"].size, MAX_PANES))
    return design


def campaign_curve(scenario: Scenario, design: NestedDesign, points=16) -> pd.DataFrame:
    """Expected broken panes against the number of booms N, each phase scaled in proportion (N = 1 to its total)."""
    rows = []
    for campaign in scenario.config.get("campaigns", []):
        total = sum(phase["booms"] for region in campaign["regions"] for phase in region["phases"])
        totals = np.unique(np.round(np.geomspace(1, max(total, 1), points)).astype(int))
        expected = np.zeros(totals.size)
        for region in campaign["regions"]:
            region_total = sum(phase["booms"] for phase in region["phases"])
            _, at, _, _ = _region_table(scenario, design, campaign, region,
                                        [n * region_total / max(total, 1) for n in totals])
            for i in range(totals.size):
                expected[i] += region["panes"] * _by_class(scenario, design, at[:, i])[1]
        rows += [{"campaign": campaign["name"], "booms": int(n), "expected_broken": float(e)}
                 for n, e in zip(totals, expected)]
    return pd.DataFrame(rows)


def _first_panes(design: NestedDesign, n: int) -> NestedDesign:
    """The nested design's first n panes (every array cut along its pane axis; cached durations too)."""
    m = design["pane_class"].size
    if n >= m:
        return design
    return NestedDesign({k: (v[:n] if isinstance(v, np.ndarray) and v.shape[:1] == (m,) else v)
                         for k, v in design.items() if not (isinstance(k, tuple) and k[0] == "campaign")})


def _variant(config, change):
    config = copy.deepcopy(config)
    change(config)
    return config


def one_at_a_time(scenario: Scenario, design: NestedDesign | None = None) -> pd.DataFrame:
    """Expected broken panes of each campaign as each uncertain assumption moves over a stated range.

    The assumptions and ranges: panes per region x0.5 and x2; the overpressure spread (sigma of a
    log-normal ``s``) -0.1 and +0.1; the weakened share x0.5 and x2 and its strength factor x0.75
    and x1.25 (capped at 1); the strength shape: the GFPM's m 5 and 9 with k refitted so that each
    class's load resistance is kept (a Weibull class's shape 5 and 9); the facade factor fixed at
    0.5 (walls facing away) and 2 (facing the boom); the dynamic-stress factor off (or on); the load
    duration: the static-fatigue-equivalent duration of the response instead of the positive phase
    (or the reverse). One nested design serves every variant, since none changes a pane's or a
    boom's inputs. The table is computed on the design's first ONE_AT_A_TIME_PANES panes, the baseline
    on the same panes, so that each ratio is paired (its ``baseline`` column is that of those panes).
    """
    base_config = {k: v for k, v in scenario.config.items()}
    design = nested_design(scenario) if design is None else design  # one design serves every variant
    design = _first_panes(design, ONE_AT_A_TIME_PANES)
    baseline, summary = campaign_table(scenario, design, prediction=False)
    step = min(s["rule_step"] for s in summary.values())  # the baseline's step serves every variant
    base = baseline[baseline["pane_class"] == "all"].groupby("campaign")["expected_broken"].sum()
    # The panes per region scale every region's count and leave each pane's P alone: the count moves in
    # proportion (x0.5 and x2 are exact in doubles), with no campaign to integrate again.
    rows = [{"campaign": name, "assumption": "panes per region", "value": f"x{factor:g}",
             "expected_broken": float(base[name] * factor), "baseline": float(base[name]),
             "ratio": float(base[name] * factor / base[name]) if base[name] > 0 else math.nan}
            for factor in (0.5, 2.0) for name in base.index]
    variants = []
    pressure, _ = scenario.overpressure
    if pressure.spec.get("dist") == "lognorm":
        key = pressure.field.split(".")[1]
        for delta in (-0.1, 0.1):
            def change(c, delta=delta):
                # the study's overpressure and every phase's own log-normal one
                specs = [c["boom"][key]] + [phase[k] for campaign in c.get("campaigns", [])
                                            for region in campaign["regions"] for phase in region["phases"]
                                            for k in ("overpressure_pa", "overpressure_psf")
                                            if isinstance(phase.get(k), dict) and phase[k].get("dist") == "lognorm"]
                for spec in specs:
                    spec["s"] = max(0.01, spec["s"] + delta)
            variants.append(("overpressure spread (sigma_ln)", f"{delta:+.1f}", change))
    if "weakened" in scenario.config["glass"]:
        for factor in (0.5, 2.0):
            def change(c, factor=factor):
                c["glass"]["weakened"]["share"] = min(1.0, c["glass"]["weakened"]["share"] * factor)
            variants.append(("weakened share", f"x{factor:g}", change))
        for factor in (0.75, 1.25):
            def change(c, factor=factor):
                p = c["glass"]["weakened"]
                p["strength_factor"] = min(1.0, p["strength_factor"] * factor)
            variants.append(("weakened strength factor", f"x{factor:g}", change))
    for shape in (5, 9):
        def change(c, shape=shape):
            for pane in c["glass"]["panes"]:
                strength = pane.setdefault("strength", {"model": "gfpm"})
                if strength["model"] == "gfpm":
                    strength["exponent"] = shape
                elif strength["model"] in ("weibull", "plate"):
                    strength["shape"] = float(shape)  # a log-normal class keeps its sigma
        variants.append(("strength shape (GFPM m, k refitted at LR)", f"{shape:g}", change))
    for value in (0.5, 2.0):
        def change(c, value=value):
            for campaign in c.get("campaigns", []):
                for region in campaign["regions"]:
                    region["facade_factor"] = {"value": value}
        variants.append(("facade factor", f"{value:g}", change))
    if any(p.model == "gfpm" for p in scenario.panes):
        on = scenario.config["glass"]["dynamic_stress"]
        variants.append(("dynamic-stress factor", "off" if on else "on",
                         lambda c: c["glass"].__setitem__("dynamic_stress", not on)))
    alternative = "equivalent" if scenario.config["glass"]["load_duration"] != "equivalent" else "positive_phase"
    if alternative != "equivalent" or scenario.parameters["window.damping"].attainable()[0] >= 1e-3:
        variants.append(("load duration", alternative,
                         lambda c: c["glass"].__setitem__("load_duration", alternative)))
    for assumption, value, change in variants:
        variant = validate_config(_variant(base_config, change), scenario.source)
        table, _ = campaign_table(variant, design, prediction=False, step=step)
        moved = table[table["pane_class"] == "all"].groupby("campaign")["expected_broken"].sum()
        for name in base.index:
            rows.append({"campaign": name, "assumption": assumption, "value": value,
                         "expected_broken": float(moved[name]), "baseline": float(base[name]),
                         "ratio": float(moved[name] / base[name]) if base[name] > 0 else math.nan})
    return pd.DataFrame(rows)


def write_campaigns(scenario: Scenario, tables_dir, summary_path) -> tuple[dict, dict]:
    """Write the campaign tables (campaign, campaign_curve, one_at_a_time) and their summary; return the
    summary entries and the tables (the figure is drawn from them by :func:`boomrisk.report.plots.plot_campaign`)."""
    import pyarrow as pa

    from boomrisk.io import write_json, write_parquet
    from boomrisk.study.shards import provenance

    design = grown_design(scenario)
    table, summary = campaign_table(scenario, design)
    oat = [c for c in scenario.config["campaigns"] if c.get("one_at_a_time", False)]
    tables = {"campaign": table, "campaign_curve": campaign_curve(scenario, design),
              "one_at_a_time": one_at_a_time(scenario, design) if oat else pd.DataFrame(
                  columns=["campaign", "assumption", "value", "expected_broken", "baseline", "ratio"])}
    meta = provenance(scenario)
    for name, frame in tables.items():
        write_parquet(pa.Table.from_pandas(frame, preserve_index=False).replace_schema_metadata({}),
                      f"{tables_dir}/{name}.parquet", meta)
    sizes = scenario.analysis["campaign_design"]
    entries = {"campaigns": summary,
               "campaign_design": {"panes": int(design["pane_class"].size), "panes_requested": sizes["panes"],
                                   "panes_cap": MAX_PANES, "booms_per_pane": sizes["booms"],
                                   "bootstrap": sizes["bootstrap"],
                                   "strength": "flaw state per pane integrated by quadrature in ln E; " + SMOOTH},
               "provenance": meta}
    write_json(entries, summary_path)
    return entries, tables
