"""What a posterior says about records: the posterior predictive interval of each observed count, the log
predictive density of held-out records, and the glass-level checks (the in-service windows)."""

from __future__ import annotations

import math

import numpy as np
from scipy import special

from boomrisk.calibration.forward import GRID_Y, weak_weights
from boomrisk.calibration.model import Model, record_quantities
from boomrisk.calibration.records import Record

__all__ = ["band", "with_record_priors", "predictive", "log_predictive_density", "in_service_check", "fragility_band", "PREDICTIVE_METHOD",
           "LPD_METHOD"]

PREDICTIVE_METHOD = ("posterior predictive: one simulated count per posterior draw (a common sequence, broken "
                     "panes, genuine and spurious claims drawn), its 5%, 50% and 95% points")
LPD_METHOD = ("held-out log predictive density ln mean_draws p(counts | draw), each draw with the held-out "
              "record's own parameters drawn from their priors")


def band(x) -> dict:
    """{median, q05, q95} of draws.

    Parameters
    ----------
    x : array_like of float
        Draws.

    Returns
    -------
    dict
    """
    q05, q50, q95 = np.quantile(np.asarray(x, dtype=float), [0.05, 0.5, 0.95])
    return {"median": float(q50), "q05": float(q05), "q95": float(q95)}


def with_record_priors(model: Model, draws, record: Record, rng) -> dict:
    """The posterior draws as {name: (n,) array}, with the parameters of ``record`` that the posterior does not
    hold (a held-out record's exposure, say) drawn from their priors.

    Parameters
    ----------
    model : Model
        The model whose posterior the draws are.
    draws : ndarray of float, shape (n, D)
        Posterior draws in the parameters' own units.
    record : Record
        The record.
    rng : numpy.random.Generator
        Draws the missing parameters.

    Returns
    -------
    dict
        {name: (n,) array}.
    """
    values = model.values(draws)
    n = np.atleast_2d(draws).shape[0]
    for key, quantity in record_quantities(record):
        if key not in values:
            values[key] = quantity.prior.rvs(rng, n)
    values.pop("_weights", None)
    return values


def predictive(model: Model, draws, record: Record, rng) -> dict:
    """{count label: {median, q05, q95, observed, p_at_most}} of a record from posterior draws (n, D).

    ``p_at_most`` is the predictive probability of a count at most the observed one: near 0 or 1, the record
    lies in a tail of what the posterior predicts.

    Parameters
    ----------
    model, draws, record, rng
        As :func:`with_record_priors`.

    Returns
    -------
    dict
    """
    values = with_record_priors(model, draws, record, rng)
    simulated = model.simulate(record, values, rng)
    observed = record.observed
    return {label: {**band(counts), "observed": int(observed[label]),
                    "p_at_most": float(np.mean(counts <= observed[label]))} for label, counts in simulated.items()}


def log_predictive_density(model: Model, draws, record: Record, rng) -> float:
    """ln mean over draws of p(the record's counts | draw): the held-out score of a record (:data:`LPD_METHOD`).

    Parameters
    ----------
    model, draws, record, rng
        As :func:`with_record_priors`.

    Returns
    -------
    float
    """
    values = with_record_priors(model, draws, record, rng)
    log_l = model.record_log_likelihood(record, values)
    return float(special.logsumexp(log_l) - math.log(log_l.size))


def in_service_check(model: Model, draws, record: Record) -> dict:
    """The in-service windows (a ``check`` record) under posterior draws.

    A sound pane fails below the load predicted for P_f = 8/1000 with probability 8/1000 (the GFPM at its
    load resistance, docs/sources.md, Glass-level anchors); a weakened one of factor c with probability
    1 - exp(-c^-m b0), b0 = -ln(1 - 8/1000). So P(none of n below) = (1 - q)^n, q the mixture; and in the
    small-deflection limit (B proportional to q^m) a sound pane's failure load over the predicted one has
    mean Gamma(1 + 1/m) b0^(-1/m), a weakened one's c times that.

    Parameters
    ----------
    model : Model
        The model whose posterior the draws are.
    draws : ndarray of float, shape (n, D)
        Posterior draws.
    record : Record
        A ``check`` record (windows, below_prediction, mean_ratio).

    Returns
    -------
    dict
        ``p_none_below`` and ``mean_ratio`` (median and 5%-95% over draws) beside the stated values.
    """
    values = model.values(draws)
    m = model.exponent
    b0 = -math.log1p(-0.008)
    weights = weak_weights(values["weak_median"], values["weak_spread"], m)
    weak_below = weights @ (-np.expm1(-np.exp(GRID_Y) * b0))
    c_mean = weights @ np.exp(-GRID_Y / m)
    w = values["weak_share"]
    q = (1 - w) * 0.008 + w * weak_below
    n = int(record.check["windows"])
    p_none = (1 - q) ** n if record.check["below_prediction"] == 0 else None
    ratio = math.gamma(1 + 1 / m) * b0 ** (-1 / m) * ((1 - w) + w * c_mean)
    out = {"windows": n, "below_prediction": int(record.check["below_prediction"]), "mean_ratio_stated":
           record.check.get("mean_ratio"), "mean_ratio": band(ratio),
           "method": "the GFPM's 8/1000 at the load resistance, small-deflection load ratios (m fixed)"}
    if p_none is not None:
        out["p_none_below"] = band(p_none)
    return out


#: The overpressures of the calibrated fragility curve [psf].
FRAGILITY_PSF = np.geomspace(0.5, 20.0, 41)


def fragility_band(scenario, draws, names, weakened, panes=256, grid_psf=FRAGILITY_PSF, seed=0):
    """P(a pane breaks under one boom) against a fixed overpressure, for a study's panes: sound glass, the
    study's own weakened share and factor (physics only), and under posterior draws of the pane condition (their
    median and 5%-95% band: the model's uncertainty, a credible interval).

    The panes are the study's nested design (:func:`boomrisk.study.campaign_design.nested_design`): each with
    its sampled booms (DMF, duration) and GFPM class; one boom at exactly p (no spread) per pane, each pane under
    as many random picks of its sampled booms as it has (:func:`boomrisk.calibration.forward.region_table` on a
    grid of ln p); the study's own fixed-overpressure curve averages every pair instead, and the two agree within
    the picks' sampling error (tests/calibration/test_fragility_band.py).

    Parameters
    ----------
    scenario : boomrisk.study.scenario.Scenario
        The study (``glass:`` with GFPM classes).
    draws : ndarray of float, shape (n, D)
        Posterior draws.
    names : list of str
        Their parameters (``weak_share``, ``weak_median``, ``weak_spread``).
    weakened : boomrisk.study.sections.Weakened
        The study's own weakened share and factor.
    panes : int
        Panes of the nested design.
    grid_psf : array_like of float
        The overpressures [psf].
    seed : int
        The draws of the panes' sampled booms.

    Returns
    -------
    pandas.DataFrame
        ``overpressure_psf``, ``sound``, ``physics_only``, ``calibrated_median``, ``calibrated_q05``,
        ``calibrated_q95``.
    """
    import pandas as pd

    from boomrisk.calibration.forward import break_share, region_table
    from boomrisk.calibration.records import Phase, Region
    from boomrisk.study.campaign_design import nested_design

    grid = np.log(np.asarray(grid_psf, dtype=float))
    design = nested_design(scenario, panes=panes)
    region = Region("one boom", (Phase(1, None),), None, None, None)
    # with no spread the "sequences" are independent picks of each pane's sampled boom: as many as it has
    table = region_table(scenario, design, region, [1.0], 0.0, grid, design["dmf"].shape[1],
                         np.random.default_rng(seed), 0.5)
    index = {n: i for i, n in enumerate(names)}
    w, c, s = (draws[:, index[k]] for k in ("weak_share", "weak_median", "weak_spread"))
    rows = []
    for x in grid:
        one = np.full(1, x)
        sound = break_share(table, one, np.zeros(1), np.ones(1), np.zeros(1)).mean()
        physics = break_share(table, one, np.array([weakened.share]), np.array([weakened.strength_factor]),
                              np.zeros(1)).mean()
        calibrated = break_share(table, np.full(w.size, x), w, c, s).mean(axis=1)
        q05, q50, q95 = np.quantile(calibrated, [0.05, 0.5, 0.95])
        rows.append({"overpressure_psf": float(np.exp(x)), "sound": sound, "physics_only": physics,
                     "calibrated_median": q50, "calibrated_q05": q05, "calibrated_q95": q95})
    return pd.DataFrame(rows)
