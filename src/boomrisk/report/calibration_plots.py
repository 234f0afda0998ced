"""Figures of the calibration: prior against posterior of the pane condition and the observation model (a
corner plot drawn with matplotlib), and each record's posterior predictive interval against its observed
count."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from boomrisk.calibration.model import PRIMARY_FORM, PRODUCTION, parameter_priors
from boomrisk.calibration.output import comparison_table
from boomrisk.report.plots import pascals, save_figure, styled
from boomrisk.report.tables import cell_text, table_html

__all__ = ["plot_posterior_corner", "plot_predictive", "plot_calibration", "calibration_page", "calibration_markdown",
           "CORNER_PARAMETERS",
           "CALIBRATION_FIGURES"]

#: The parameters of the corner plot: the pane condition and the observation model's two rates.
CORNER_PARAMETERS = ("weak_share", "weak_median", "weak_spread", "reporting", "spurious_rate")
_LABELS = {"weak_share": "weakened share w", "weak_median": "strength factor median $c_{50}$",
           "weak_spread": r"strength factor spread $\sigma_c$", "reporting": r"claimed share $\rho$",
           "spurious_rate": r"spurious claims per person $\lambda$"}
_LOG = {"weak_share", "weak_median", "spurious_rate"}


@styled
def plot_posterior_corner(draws, priors, path, title, rng=None, names=CORNER_PARAMETERS):
    """Corner plot of posterior draws (C0) over prior draws (grey): histograms on the diagonal, the 2-D
    scatter of a thinned set below it; log axes for w, c_50 and lambda.

    Parameters
    ----------
    draws : pandas.DataFrame
        Posterior draws, a column per parameter.
    priors : dict
        {name: boomrisk.calibration.priors.Prior}.
    path : str or Path
        The PNG.
    title : str
        The figure's title.
    rng : numpy.random.Generator, optional
        Draws the prior sample and the thinned scatter (default seeded 0).
    names : sequence of str
        The parameters shown (those in ``draws``).
    """
    rng = rng or np.random.default_rng(0)
    names = [n for n in names if n in draws.columns]
    k = len(names)
    fig, axes = plt.subplots(k, k, figsize=(1.9 * k + 1, 1.9 * k + 0.6), squeeze=False, layout="constrained")
    prior = {n: priors[n].rvs(rng, 20000) for n in names}
    thin = draws.sample(n=min(1500, len(draws)), random_state=int(rng.integers(2 ** 31)))

    def scaled(name, x):
        return np.log10(np.maximum(x, 1e-300)) if name in _LOG else np.asarray(x)

    for i, a in enumerate(names):
        for j, b in enumerate(names):
            ax = axes[i, j]
            if j > i:
                ax.set_visible(False)
                continue
            if i == j:
                lo, hi = np.quantile(np.concatenate([scaled(a, prior[a]), scaled(a, draws[a])]), [0.002, 0.998])
                bins = np.linspace(lo, hi, 40)
                ax.hist(scaled(a, prior[a]), bins=bins, density=True, color="0.75", label="prior")
                ax.hist(scaled(a, draws[a]), bins=bins, density=True, histtype="step", color="C0", lw=1.6,
                        label="posterior")
                ax.set_yticks([])
                if i == 0:
                    ax.legend(fontsize=7, loc="upper left")
            else:
                ax.scatter(scaled(b, prior[b][:1500]), scaled(a, prior[a][:1500]), s=2, color="0.8", lw=0)
                ax.scatter(scaled(b, thin[b]), scaled(a, thin[a]), s=2, color="C0", lw=0, alpha=0.5)
            if i == k - 1:
                ax.set_xlabel(("log10 " if b in _LOG else "") + _LABELS.get(b, b), fontsize=8)
            if j == 0 and i > 0:
                ax.set_ylabel(("log10 " if a in _LOG else "") + _LABELS.get(a, a), fontsize=8)
            ax.tick_params(labelsize=7)
    fig.suptitle(title, fontsize=10)
    save_figure(fig, path)
    plt.close(fig)


@styled
def plot_predictive(summary, path, title):
    """Each record's observed counts against their posterior predictive 5%-95% interval and median (validation
    posterior: calibration records fitted, validation records held out), on a log axis.

    Parameters
    ----------
    summary : dict
        The calibration's summary (``records``).
    path : str or Path
        The PNG.
    title : str
        The figure's title.
    """
    rows = []
    for name, record in summary["records"].items():
        for label, p in record["predictive"].items():
            rows.append((f"{name}: {label}", record["role"], p))
    fig, ax = plt.subplots(figsize=(8, 0.32 * len(rows) + 1.4), layout="constrained")
    for y, (label, role, p) in enumerate(rows):
        colour = "C0" if role == "calibration" else "C3"
        low, high = max(p["q05"], 0.5), max(p["q95"], 0.5)
        ax.plot([low, high], [y, y], color=colour, lw=4, alpha=0.6, solid_capstyle="butt")
        ax.plot(max(p["median"], 0.5), y, "|", color=colour, ms=12, mew=2)
        ax.plot(max(p["observed"], 0.5), y, "D", color="k", ms=5)
    ax.set_yticks(range(len(rows)), [r[0] for r in rows], fontsize=8)
    ax.invert_yaxis()
    ax.set_xscale("log")
    ax.set_xlabel("count (0 drawn at 0.5)")
    handles = [plt.Line2D([], [], color="C0", lw=4, alpha=0.6, label="fitted: 5%-95% predictive, median"),
               plt.Line2D([], [], color="C3", lw=4, alpha=0.6, label="held out: 5%-95% predictive, median"),
               plt.Line2D([], [], color="k", marker="D", ls="", label="observed")]
    ax.legend(handles=handles, fontsize=8, loc="lower right")
    ax.set_title(title, fontsize=10)
    ax.grid(axis="x", alpha=0.3, which="both")
    save_figure(fig, path)
    plt.close(fig)


#: The calibration's figures under its ``figures/`` folder.
CALIBRATION_FIGURES = {"corner": "posterior_corner.png", "predictive": "predictive.png"}


def plot_calibration(calibration, figures):
    """The calibration's figures (:data:`CALIBRATION_FIGURES`) under ``figures``, from
    :func:`boomrisk.calibration.run.calibrate`'s result: the production posterior's corner plot over the priors,
    and the records' posterior predictive intervals."""
    posterior = calibration.posteriors[PRIMARY_FORM, PRODUCTION, 1.0]
    draws = pd.DataFrame(posterior.draws, columns=posterior.names)
    priors = parameter_priors(calibration.records, PRIMARY_FORM)
    plot_posterior_corner(draws, priors, figures / CALIBRATION_FIGURES["corner"],
                          "Pane condition and observation model: prior (grey) and posterior (all records)")
    plot_predictive(calibration.summary, figures / CALIBRATION_FIGURES["predictive"],
                    "Field records: observed counts against the posterior predictive (calibration records only)")


def calibration_page(summary) -> str:
    """The calibration's HTML page for the report: the pane condition's posterior, each record's observed counts
    against the posterior predictive (held-out records marked), the model comparison with its prior-sensitivity
    row, and the SBC, each table with its method."""
    parameters = pd.DataFrame([
        {"parameter": name, "median": p["median"], "5%": p["q05"], "95%": p["q95"], "R-hat": p["rhat"],
         "ESS": p["ess"], "prior [uncertain]": p["prior"]}
        for name, p in summary["parameters"].items()])
    rows = []
    for name, record in summary["records"].items():
        for label, p in record["predictive"].items():
            rows.append({"record": name, "role": record["role"] + (" (held out)" if record["role"] == "validation"
                                                                   else ""),
                         "count": label, "observed": p["observed"], "predicted median": p["median"],
                         "5%": p["q05"], "95%": p["q95"], "P(count <= observed)": p["p_at_most"]})
    comparison = comparison_table(summary).rename(columns={
        "form": "model form", "ln_evidence": "ln evidence", "ln_evidence_error": "+-",
        "heldout_lpd": "held-out ln p (OKC, White Sands)"})
    parts = [table_html(parameters, "Posterior (all records but the checks): 5%, 50%, 95% points",
                        "emcee ensembles; R-hat rank-normalised split across ensembles; ESS summed over ensembles. "
                        "Every prior is an assumption [uncertain], stated with its reason in config/field/records.yaml."),
             table_html(pd.DataFrame(rows), "Field records against the posterior predictive",
                        "Posterior predictive from the calibration records only: the validation records are held "
                        "out (never seen by the fit). Claims are not broken panes: see the observation model."),
             table_html(comparison, "Model comparison",
                        "ln evidence by dynesty nested sampling (two runs); held-out ln p = ln mean over posterior "
                        "draws of p(held-out counts). Both depend on the priors' widths: the last row doubles them.")]
    if "sbc" in summary:
        s = summary["sbc"]
        sbc = pd.DataFrame([{"parameter": k, "90% coverage": v, "rank uniformity p": s["uniformity_p"][k]}
                            for k, v in s["coverage_90_by_parameter"].items()])
        parts.append(table_html(sbc, f"Simulation-based calibration: {s['datasets']} data sets, pooled 90% coverage "
                                     f"{s['coverage_90']:.3f} ({'passed' if s['passed'] else 'failed'})",
                                f"{s['uniformity_test']}; pass: pooled coverage in [0.85, 0.95] and every p >= 0.01"))
    return "\n".join(parts)


def calibration_markdown(summary) -> str:
    """The calibration's results as Markdown (the docs' results section): the pane condition's posterior, the
    held-out predictions against the observed counts, the model comparison with its prior-sensitivity row, the
    posterior correlations of the pane condition and the observation model, the checks and the SBC."""
    def row(cells):
        return "| " + " | ".join(cell_text(c) if not isinstance(c, str) else c for c in cells) + " |"

    out = ["**Posterior of the pane condition** (every record but the checks; 5%, 50%, 95% points; emcee, "
           f"R-hat across {summary['posteriors']['production']['ensembles']} ensembles):", "",
           "| parameter | median | 5% | 95% | R-hat | ESS | prior [uncertain] |", "|---|---:|---:|---:|---:|---:|---|"]
    for name, p in summary["parameters"].items():
        out.append(row([name, p["median"], p["q05"], p["q95"], p["rhat"], p["ess"], p["prior"]]))
    out += ["", "**Held-out records** (the validation posterior: fitted on UK 1967 and Concorde 1970 only), "
                "observed against the 90% posterior predictive interval:", "",
            "| record | count | observed | median | 5% | 95% | P(count <= observed) |", "|---|---|---:|---:|---:|---:|---:|"]
    for name, record in summary["records"].items():
        if record["role"] != "validation":
            continue
        for label, p in record["predictive"].items():
            out.append(row([name, label, p["observed"], p["median"], p["q05"], p["q95"], p["p_at_most"]]))
    wide = summary["prior_sensitivity"]
    out += ["", "**Model comparison** (ln evidence by dynesty, two runs; held-out ln p of the two held-out "
                f"records; the last row with every prior {wide['widen']:g} times as wide):", "",
            "| model form | ln evidence | +- | held-out ln p |", "|---|---:|---:|---:|"]
    for e in comparison_table(summary).itertuples():
        out.append(row([e.form if e.priors == "as stated" else f"{e.form}, priors {e.priors}", e.ln_evidence,
                        e.ln_evidence_error, e.heldout_lpd]))
    out += ["", "**Prior sensitivity of the held-out predictions** (every prior twice as wide):", "",
            "| record | count | observed | median | 5% | 95% |", "|---|---|---:|---:|---:|---:|"]
    for name, labels in wide.get("records", {}).items():
        for label, p in labels.items():
            out.append(row([name, label, p["observed"], p["median"], p["q05"], p["q95"]]))
    corr = summary["correlations"]["production"]
    keep = [i for i, n in enumerate(corr["names"]) if n in CORNER_PARAMETERS + ("panes_per_person",)]
    out += ["", f"**Posterior correlations** (production posterior; {corr['scale']}):", "",
            "| | " + " | ".join(corr["names"][i] for i in keep) + " |", "|---|" + "---:|" * len(keep)]
    for i in keep:
        out.append(row([corr["names"][i]] + [corr["matrix"][i][j] for j in keep]))
    for name, check in summary["checks"].items():
        p = check["production"]
        out += ["", f"**Check: {name}** ({p['windows']} windows, {p['below_prediction']} below the 8/1000 "
                    f"prediction): P(none below) {cell_text(p['p_none_below']['median'])} "
                    f"[{cell_text(p['p_none_below']['q05'])}, {cell_text(p['p_none_below']['q95'])}]; mean failure "
                    f"load over the prediction {cell_text(p['mean_ratio']['median'])} (stated "
                    f"{cell_text(p['mean_ratio_stated'])}); {p['method']}."]
    if "sbc" in summary:
        s = summary["sbc"]
        out += ["", f"**Simulation-based calibration**: {s['datasets']} data sets, pooled 90% coverage "
                    f"{s['coverage_90']:.3f}, smallest rank-uniformity p {min(s['uniformity_p'].values()):.3g} "
                    f"({'passed' if s['passed'] else 'failed'}); {s['wall_time_s']:.0f} s."]
    out += ["", f"Wall time of the calibration: {summary['wall_time_s']:.0f} s."]
    return "\n".join(out) + "\n"


@styled
def plot_calibrated_fragility(table, path, title):
    """The calibrated fragility band beside the physics-only curves (the table of
    :func:`boomrisk.calibration.predict.fragility_band`): P(a pane breaks under one boom) against the overpressure, log axes, a Pa axis.

    Parameters
    ----------
    table : pandas.DataFrame
        The band's table.
    path : str or Path
        The PNG.
    title : str
        The figure's title.
    """
    fig, ax = plt.subplots(figsize=(7.5, 4.6), layout="constrained")
    x = table["overpressure_psf"]
    ax.fill_between(x, table["calibrated_q05"], table["calibrated_q95"], color="C0", alpha=0.3,
                    label="calibrated: 5%-95% credible band (posterior of the pane condition)")
    ax.plot(x, table["calibrated_median"], color="C0", lw=2, label="calibrated: posterior median")
    ax.plot(x, table["physics_only"], color="C1", lw=1.6, ls="--", label="physics only: the study's weakened share")
    ax.plot(x, table["sound"], color="C2", lw=1.4, ls=":", label="sound glass only (GFPM)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("overpressure of one boom [psf]")
    ax.set_ylabel("P(a pane breaks) [-]")
    pascals(ax, "x")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="lower right")
    ax.set_title(title, fontsize=10)
    save_figure(fig, path)
    plt.close(fig)
