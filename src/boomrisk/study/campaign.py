"""Campaigns of booms on fixed panes: P(a pane breaks at least once) and expected broken panes.

A pane's strength is not redrawn between booms (breakage.md 3), and neither are its frequency,
damping, frequency factor or pre-stressed state, so a campaign is estimated on a **nested
design**: M panes (pane-level inputs from one design), each under B booms (boom-level inputs
from another), both of the scenario's design type with their own seed tags. For pane j and
phase k (N_k booms, loads L_jk1..L_jkB of the pane's duration-normalised loads), with G_jk the
empirical CDF of those loads,

    P_j = E_R[1 - prod_k G_jk(R)^N_k]

is integrated over R **exactly**: between consecutive sorted loads v_i < v_i+1 of the pane the
integrand g_i is constant, so P_j = F_R(v_1) + sum_i [F_R(v_i+1) - F_R(v_i)] g_i, with F_R the
class's strength CDF (and the mixture with the pre-stressed share: the same sum at v / c). The
campaign's P is the mean of P_j over panes (per class, and over the mix). Beside it: the
*pooled* value (all panes' loads as one distribution; an upper bound by Jensen's inequality)
and the *independent-boom* value 1 - prod_k (1 - P_b,k)^N_k (also an upper bound).

Expected broken panes sum M_region x P over regions. Its confidence interval is a percentile
bootstrap over the design's panes (each pane with its B booms resampled whole); the prediction
interval for the realised count is that of a Poisson count whose mean is drawn from the
bootstrap (broken panes are rare, independent events given the booms). Static fatigue across
booms is ignored unless ``fatigue: true``, which lowers strength by N^(-1/n) (breakage.md 3)
[uncertain].

References
----------
.. [1] ``shared/docs/breakage.md``, sections 2.2 and 3.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pandas as pd
from scipy import special

from boomrisk.physics.breakage import log_strength_cdf
from boomrisk.study.sampling import COLUMNS, unit_design
from boomrisk.study.scenario import BREAKAGE_FIELDS, OPTIONAL_EFFECTS, Scenario, _parameter, validate_config

__all__ = ["NestedDesign", "nested_design", "pane_campaign_probability", "campaign_table", "campaign_curve",
           "one_at_a_time", "POOLED", "INDEPENDENT"]

#: Seed streams of the nested design's two levels (the study uses 0, its breakage design 1).
PANE_STREAM, BOOM_STREAM = 2, 3
POOLED = "pooled loads (upper bound, Jensen)"
INDEPENDENT = "independent booms (upper bound)"
BOOTSTRAP_METHOD = "percentile bootstrap over the nested design's panes"
PREDICTION_METHOD = "Poisson count with its mean drawn from the bootstrap"

_PANE_FIELDS = ("window.damping", "window.frequency_hz", "window.frequency_factor")


class NestedDesign(dict):
    """Arrays of the nested design: per pane (M), per boom (M, B) and the DMF of each pair."""


def _level(scenario, fields, presence, n, stream, extra):
    dims = [f for f in fields if scenario.parameters[f].sampled]
    dims += [f"present:{f}" for f in presence]
    dims += extra
    u = unit_design(scenario.design, scenario.seed, n, len(dims), 0, n, stream)
    return {name: u[:, k] for k, name in enumerate(dims)}


def nested_design(scenario: Scenario) -> NestedDesign:
    """Sample the campaign design (sizes from ``analysis.campaign_design``) and solve every pane-boom pair."""
    from boomrisk.physics.response import dmf

    sizes = scenario.analysis["campaign_design"]
    m, b = sizes["panes"], sizes["booms"]
    params = scenario.parameters
    pane_fields = [f for f in _PANE_FIELDS if f in params]
    pane_u = _level(scenario, pane_fields, [], m, PANE_STREAM,
                    ["pane_class", "prestressed"] if len(scenario.panes) > 1 else ["prestressed"])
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
    out["prestressed_uniform"] = pane_u["prestressed"]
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


def _phase_pressure(scenario, design, phase) -> np.ndarray:
    """Overpressures (Pa) of one phase's booms: the scenario's, scaled, or the phase's own distribution."""
    base, to_pa = scenario.overpressure
    for key, factor in (("overpressure_pa", 1.0), ("overpressure_psf", None)):
        if key in phase:
            from boomrisk.physics.glass import PSF

            parameter = _parameter(f"boom.{key}", phase[key])
            u = design["pressure_uniform"]
            values = parameter.ppf(u) if (parameter.sampled and u is not None) else parameter.ppf(
                np.full(design["dmf"].shape, 0.5))
            return values * (factor or PSF)
    u = design["pressure_uniform"]
    values = base.ppf(u) if u is not None else base.ppf(np.empty(design["dmf"].shape))
    return values * to_pa * phase.get("overpressure_scale", 1.0)


def _log_cdf_mixture(values, pane, share, factor):
    """ln of (1 - f) F(v) + f F(v / c)."""
    normal = log_strength_cdf(values, pane)
    if share <= 0:
        return normal
    weak = log_strength_cdf(values / factor, pane)
    return np.logaddexp(math.log1p(-share) + normal if share < 1 else -np.inf, math.log(share) + weak)


def pane_campaign_probability(loads, booms, log_cdf) -> np.ndarray:
    """E_R[1 - prod_k G_k(R)^N_k] per row (pane), exactly, for loads of shape (panes, phases, B).

    ``booms`` are the N_k; ``log_cdf(v)`` is ln F_R at loads v (any shape). The integrand is a
    step function of R between the sorted loads, so the expectation is a finite sum.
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
    g = -np.expm1(log_product)  # 1 - prod_k G_k(R)^N_k on [v_i, v_i+1)
    cdf = np.exp(log_cdf(v))
    steps = np.diff(cdf, axis=1)
    return cdf[:, 0] + np.sum(steps * g[:, :-1], axis=1)


def _campaign_loads(scenario, design, campaign, region, pane_index, pressures):
    """Duration-normalised loads (panes of one class, phases, B), and the phases' boom counts.

    ``pressures``: each phase's overpressures (Pa) over the whole design (:func:`_phase_pressure`).
    """
    pane = scenario.panes[pane_index]
    rows = design["pane_class"] == pane_index
    dmf = design["dmf"][rows]
    duration = _durations(scenario, design, pane)[rows]
    gain = (duration / pane.reference_s) ** (1.0 / pane.duration_exponent)
    booms = [phase["booms"] for phase in region["phases"]]
    fatigue = float(sum(booms)) ** (1.0 / pane.duration_exponent) if campaign.get("fatigue", False) else 1.0
    loads = np.stack([pressure[rows] * dmf * gain * fatigue for pressure in pressures], axis=1)
    return loads, booms, rows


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


def _region_probabilities(scenario, design, campaign, region, booms_override=None, bounds=True):
    """Per pane of the design: P_j (nested), and per class (if ``bounds``) the pooled and independent values."""
    share, factor = scenario.prestressed["share"], scenario.prestressed["strength_factor"]
    pressures = [_phase_pressure(scenario, design, phase) for phase in region["phases"]]
    per_pane = np.zeros(design["pane_class"].size)
    pooled, independent = {}, {}
    for k, pane in enumerate(scenario.panes):
        loads, booms, rows = _campaign_loads(scenario, design, campaign, region, k, pressures)
        if not rows.any():
            continue
        booms = booms_override if booms_override is not None else booms
        cdf = lambda v, pane=pane: _log_cdf_mixture(v, pane, share, factor)  # noqa: E731
        per_pane[rows] = pane_campaign_probability(loads, booms, cdf)
        if not bounds:
            continue
        every = loads.transpose(1, 0, 2).reshape(1, loads.shape[1], -1)
        pooled[pane.name] = float(pane_campaign_probability(every, booms, cdf)[0])
        per_boom = np.exp(cdf(loads)).mean(axis=(0, 2))
        independent[pane.name] = float(-np.expm1(np.sum(np.asarray(booms) * np.log1p(-per_boom))))
    return per_pane, pooled, independent


def _mix(scenario, values_by_class):
    return sum(p.share * values_by_class.get(p.name, 0.0) for p in scenario.panes)


def _poisson_interval(means, confidence):
    """Quantiles of a Poisson count whose mean is one of ``means`` at random (mixture CDF)."""
    alpha = (1.0 - confidence) / 2.0
    means = np.asarray(means, dtype=float)
    top = int(max(10.0, means.max() + 10.0 * math.sqrt(means.max() + 1.0)))

    def quantile(q):
        lo, hi = 0, top
        while lo < hi:
            mid = (lo + hi) // 2
            if np.mean(special.pdtr(mid, means)) >= q:
                hi = mid
            else:
                lo = mid + 1
        return lo

    return quantile(alpha), quantile(1.0 - alpha)


def campaign_table(scenario: Scenario, design: NestedDesign | None = None, bounds=True) -> tuple[pd.DataFrame, dict]:
    """Every campaign's regions: P(break at least once) per class and mix, its bounds, expected broken panes.

    Returns the table (one row per campaign, region and pane class or "all") and a summary
    dict per campaign: expected broken panes with its bootstrap interval and prediction interval.
    """
    design = nested_design(scenario) if design is None else design
    confidence = scenario.analysis["confidence"]
    n_boot = scenario.analysis["campaign_design"]["bootstrap"]
    rng = np.random.default_rng(np.random.SeedSequence(scenario.seed, spawn_key=(PANE_STREAM, 99)))
    m = design["pane_class"].size
    resample = rng.integers(0, m, size=(n_boot, m))
    classes = design["pane_class"]
    rows, summary = [], {}
    for campaign in scenario.config.get("campaigns", []):
        expected_total = 0.0
        boot_total = np.zeros(n_boot)
        for region in campaign["regions"]:
            per_pane, pooled, independent = _region_probabilities(scenario, design, campaign, region, bounds=bounds)
            by_class = {p.name: float(per_pane[classes == k].mean()) if (classes == k).any() else 0.0
                        for k, p in enumerate(scenario.panes)}
            mix = _mix(scenario, by_class)
            boot = np.empty(n_boot)
            for i in range(n_boot):
                pick = resample[i]
                sub = {p.name: float(per_pane[pick][classes[pick] == k].mean()) if (classes[pick] == k).any() else 0.0
                       for k, p in enumerate(scenario.panes)}
                boot[i] = _mix(scenario, sub)
            low, high = np.quantile(boot, [(1 - confidence) / 2, (1 + confidence) / 2])
            booms = sum(phase["booms"] for phase in region["phases"])
            for name, p, pool, ind in ([("all", mix, _mix(scenario, pooled), _mix(scenario, independent))] +
                                       [(c.name, by_class[c.name], pooled.get(c.name, 0.0),
                                         independent.get(c.name, 0.0)) for c in scenario.panes]):
                share = 1.0 if name == "all" else next(c.share for c in scenario.panes if c.name == name)
                rows.append({"campaign": campaign["name"], "region": region["name"], "pane_class": name,
                             "booms": booms, "panes": region["panes"] * share, "p_break_campaign": p,
                             "p_pooled": pool, "p_independent": ind,
                             "expected_broken": region["panes"] * share * p,
                             "ci_low": region["panes"] * low if name == "all" else math.nan,
                             "ci_high": region["panes"] * high if name == "all" else math.nan,
                             "interval": BOOTSTRAP_METHOD if name == "all" else ""})
            expected_total += region["panes"] * mix
            boot_total += region["panes"] * boot
        low, high = np.quantile(boot_total, [(1 - confidence) / 2, (1 + confidence) / 2])
        pred = _poisson_interval(boot_total, confidence)
        summary[campaign["name"]] = {"expected_broken": expected_total, "ci_low": float(low), "ci_high": float(high),
                                     "interval": BOOTSTRAP_METHOD, "prediction_low": pred[0],
                                     "prediction_high": pred[1], "prediction": PREDICTION_METHOD,
                                     "fatigue": bool(campaign.get("fatigue", False)),
                                     "observed": campaign.get("observed", {})}
    return pd.DataFrame(rows), summary


def campaign_curve(scenario: Scenario, design: NestedDesign, points=16) -> pd.DataFrame:
    """Expected broken panes against the number of booms N, each phase scaled in proportion (N = 1 to its total)."""
    rows = []
    for campaign in scenario.config.get("campaigns", []):
        total = sum(phase["booms"] for region in campaign["regions"] for phase in region["phases"])
        for n in np.unique(np.round(np.geomspace(1, max(total, 1), points)).astype(int)):
            expected = 0.0
            for region in campaign["regions"]:
                counts = [phase["booms"] for phase in region["phases"]]
                scale = n / max(total, 1)
                booms = [int(round(c * scale)) for c in counts]
                if sum(booms) == 0:
                    booms[int(np.argmax(counts))] = 1
                per_pane, _, _ = _region_probabilities(scenario, design, campaign, region, booms_override=booms,
                                                       bounds=False)
                classes = design["pane_class"]
                by_class = {p.name: float(per_pane[classes == k].mean()) if (classes == k).any() else 0.0
                            for k, p in enumerate(scenario.panes)}
                expected += region["panes"] * _mix(scenario, by_class)
            rows.append({"campaign": campaign["name"], "booms": int(n), "expected_broken": expected})
    return pd.DataFrame(rows)


def _variant(config, change):
    config = copy.deepcopy(config)
    change(config)
    return config


def one_at_a_time(scenario: Scenario, design: NestedDesign | None = None) -> pd.DataFrame:
    """Expected broken panes of each campaign as each uncertain assumption moves over a stated range.

    The assumptions and ranges: panes per region x0.5 and x2; the overpressure spread (sigma of a
    log-normal ``s``) -0.1 and +0.1; the pre-stressed share x0.5 and x2 and its strength factor
    x0.75 and x1.25 (capped at 1); the Weibull shape 5 and 9 (7 is the GFPM's m; NCSEA's COV
    0.22 is about 5.2); the load duration: the static-fatigue-equivalent duration of the response
    instead of the positive phase (or the reverse). One nested design serves every variant, since
    none changes a pane's or a boom's inputs (the spread re-draws p from the same uniforms).
    """
    base_config = {k: v for k, v in scenario.config.items()}
    design = nested_design(scenario) if design is None else design  # one design serves every variant
    baseline, _ = campaign_table(scenario, design, bounds=False)
    base = baseline[baseline["pane_class"] == "all"].groupby("campaign")["expected_broken"].sum()
    variants = []

    def scale_panes(factor):
        def change(c):
            for campaign in c.get("campaigns", []):
                for region in campaign["regions"]:
                    region["panes"] *= factor
        return change

    variants += [("panes per region", "x0.5", scale_panes(0.5)), ("panes per region", "x2", scale_panes(2.0))]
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
    if "prestressed" in scenario.config["glass"]:
        for factor in (0.5, 2.0):
            def change(c, factor=factor):
                c["glass"]["prestressed"]["share"] = min(1.0, c["glass"]["prestressed"]["share"] * factor)
            variants.append(("pre-stressed share", f"x{factor:g}", change))
        for factor in (0.75, 1.25):
            def change(c, factor=factor):
                p = c["glass"]["prestressed"]
                p["strength_factor"] = min(1.0, p["strength_factor"] * factor)
            variants.append(("pre-stressed strength factor", f"x{factor:g}", change))
    for shape in (5.0, 9.0):
        def change(c, shape=shape):
            for pane in c["glass"]["panes"]:
                if pane["strength"]["model"] in ("weibull", "plate"):
                    pane["strength"]["shape"] = shape
        variants.append(("Weibull shape", f"{shape:g}", change))
    alternative = "equivalent" if scenario.config["glass"]["load_duration"] != "equivalent" else "positive_phase"
    if alternative != "equivalent" or scenario.parameters["window.damping"].attainable()[0] >= 1e-3:
        variants.append(("load duration", alternative,
                         lambda c: c["glass"].__setitem__("load_duration", alternative)))
    rows = []
    for assumption, value, change in variants:
        variant = validate_config(_variant(base_config, change), scenario.source)
        table, _ = campaign_table(variant, design, bounds=False)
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

    design = nested_design(scenario)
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
               "campaign_design": {"panes": sizes["panes"], "booms_per_pane": sizes["booms"],
                                   "bootstrap": sizes["bootstrap"], "strength": "integrated exactly over R per pane"},
               "provenance": meta}
    write_json(entries, summary_path)
    return entries, tables
