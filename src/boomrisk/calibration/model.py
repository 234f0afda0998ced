"""The calibration's generative model: the pane condition (sound GFPM panes and a weakened share with a
distribution of strength factors), each record's exposure, and the observation model from broken panes to
claims; its log-prior, log-likelihood (vectorised over parameter sets) and simulated counts.

Observation model (docs/user-guide/calibration.md, "From broken panes to claims"), for one scope (a record, or a
region where the record counts by region), given the booms' common sequence s:

* broken panes ~ Poisson(beta_s), beta_s = sum over regions of panes x pi_s (the Poisson limit of the
  Poisson-binomial over panes, each breaking with probability pi_s or less);
* genuine glass claims ~ Poisson(rho beta_s) (each broken pane claimed with probability rho);
* spurious glass claims ~ Poisson(lambda P), P the people exposed: lambda per exposed person per campaign,
  not per boom (people blame the campaign for damage they find, once);
* paid glass claims: the genuine accepted with probability a_g, the spurious with a_s; paid and unpaid
  are then independent Poisson counts (thinning), which is the likelihood of a glass count and its paid part;
* where a record gives all claims and no glass split, all claims ~ Poisson(glass mean / g) and paid claims
  ~ Poisson(paid glass mean / g_paid), with g and g_paid the UK 1967 glass shares (priors), paid and
  unpaid again independent.

The likelihood of a record is the mean over its S common sequences of the product over its counts: the
mixture over the booms' common overpressure factors that makes few-boom records wide.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import special

from boomrisk.calibration.forward import break_share, weak_weights
from boomrisk.calibration.priors import Prior
from boomrisk.calibration.records import FieldRecords, Record

__all__ = ["Model", "FORMS", "build_model", "parameter_priors", "record_quantities", "PRIMARY_FORM", "WIDEN", "VALIDATION", "PRODUCTION"]

#: The model forms compared: no weakened pane; one strength factor; a log-normal distribution of factors.
FORMS = {
    "sound": "sound glass only (the GFPM, no weakened pane)",
    "single": "a weakened share at one strength factor (sigma_c = 0)",
    "distribution": "a weakened share with log-normal strength factors (median c_50, spread sigma_c)",
}
#: The form whose posteriors the studies use (the most general; the others are compared with it).
PRIMARY_FORM = "distribution"
#: The prior-sensitivity row: every prior this many times as wide.
WIDEN = 2.0
#: The roles in the likelihood of the validation posterior (calibration records only) and the production one.
VALIDATION, PRODUCTION = ("calibration",), ("calibration", "validation")
_WEAK = {"sound": (), "single": ("weak_share", "weak_median"),
         "distribution": ("weak_share", "weak_median", "weak_spread")}
#: Global parameters each count needs (beyond the pane condition and the record's own exposure).
_OBSERVATION = ("reporting", "spurious_rate", "genuine_paid", "spurious_paid", "glass_share", "glass_paid_share",
                "panes_per_person")


def record_quantities(record: Record):
    """(key, Quantity) of every prior of a record, keys ``<record>.<key>`` or ``<record>.<region>.<key>``.

    Parameters
    ----------
    record : Record
        The record.

    Returns
    -------
    list of tuple
        Its overpressure's, exposure share's, and each region's people or panes per building, where a prior.
    """
    out = []
    if record.median_psf is not None and record.median_psf.prior is not None:
        out.append((f"{record.name}.median_psf", record.median_psf))
    if record.exposure_share is not None and record.exposure_share.prior is not None:
        out.append((f"{record.name}.exposure_share", record.exposure_share))
    for region in record.regions:
        for key in ("people", "panes_per_building"):
            quantity = getattr(region, key)
            if quantity is not None and quantity.prior is not None:
                out.append((f"{record.name}.{region.name}.{key}", quantity))
    return out


def parameter_priors(records: FieldRecords, form: str, names_of=(), widen=1.0) -> dict:
    """{name: Prior} of a model form over the records ``names_of`` (global ones first, then each record's).

    Parameters
    ----------
    records : FieldRecords
        The records file.
    form : str
        One of :data:`FORMS`.
    names_of : collection of str
        The records whose own parameters (exposure, overpressure) are included.
    widen : float
        Every prior this many times as wide (:meth:`Prior.widened`).

    Returns
    -------
    dict
    """
    priors = {k: records.priors[k] for k in _WEAK[form] + _OBSERVATION}
    for record in records.records:
        if record.name in names_of:
            for key, quantity in record_quantities(record):
                priors[key] = Prior(key, quantity.prior.law, quantity.prior.values)
    if widen != 1.0:
        priors = {k: p.widened(widen) for k, p in priors.items()}
    return priors


@dataclass
class Model:
    """A model form over a set of records, with their tables (:func:`build_model`).

    ``names`` and ``priors`` fix the parameter vector's order; ``records`` are those of the likelihood and
    ``tables`` map (record, region) to :class:`~boomrisk.calibration.forward.RegionTable` for every record
    of the file (those held out included, for their predictions).
    """

    form: str
    records: tuple
    names: list
    priors: list
    tables: dict
    references: dict
    ridge: object = None
    ridge_region: tuple = ()

    @property
    def exponent(self) -> float:
        """The GFPM's m (one for every table)."""
        return next(iter(self.tables.values())).exponent

    @property
    def ndim(self) -> int:
        """The number of parameters."""
        return len(self.names)

    def values(self, x) -> dict:
        """The parameter sets ``x`` (W, D) as {name: (W,) array}, with the form's fixed values filled in."""
        x = np.atleast_2d(np.asarray(x, dtype=float))
        out = {name: x[:, i] for i, name in enumerate(self.names)}
        w = x.shape[0]
        out.setdefault("weak_share", np.zeros(w))
        out.setdefault("weak_median", np.ones(w))
        out.setdefault("weak_spread", np.zeros(w))
        return out

    def log_prior(self, x) -> np.ndarray:
        """ln of the prior density at each parameter set of ``x`` (W, D)."""
        x = np.atleast_2d(np.asarray(x, dtype=float))
        return sum(p.logpdf(x[:, i]) for i, p in enumerate(self.priors))

    def _ridge(self, values) -> np.ndarray:
        """phi = ln of the expected genuine claims per person of the ridge region (the likelihood region with the
        most people) from its weakened panes, per unit w: the share of a weakened pane broken at the record's
        overpressure, averaged over the common sequences, times the share of people exposed, panes per person and
        the share claimed. Few-boom records constrain about ln w + phi; sampling w as a shift of phi makes that
        ridge run along an axis."""
        record, region = self.ridge_region
        w = values["weak_median"].size
        weights = values.get("_weights")
        if weights is None:
            weights = values["_weights"] = weak_weights(values["weak_median"], values["weak_spread"], self.exponent)
        log_theta = (np.log(values[f"{record}.median_psf"] / self.references[record])
                     if f"{record}.median_psf" in values else np.zeros(w))
        share = break_share(self.ridge, log_theta, np.ones(w), values["weak_median"], values["weak_spread"],
                            weights)
        out = np.log(share.mean(axis=1)) + np.log(values["reporting"]) + np.log(values["panes_per_person"])
        if f"{record}.exposure_share" in values:
            out = out + np.log(values[f"{record}.exposure_share"])
        return out

    def to_real(self, x):
        """The parameter sets on the real line, where the sampler walks: each prior's map
        (:meth:`Prior.to_real`), the weakened share's shifted by phi(c_50, sigma_c) (:meth:`_ridge`), so that the
        ridge the records leave (w e^phi fixed, c_50 free) runs along an axis where w is small (the logit of w is
        then ln w)."""
        x = np.atleast_2d(np.asarray(x, dtype=float))
        z = np.stack([p.to_real(x[:, i]) for i, p in enumerate(self.priors)], axis=1)
        if "weak_share" in self.names:
            i = self.names.index("weak_share")
            z[:, i] = z[:, i] + self._ridge(self.values(x))
        return z

    def from_real(self, z):
        """(x, ln abs(dx/dz)) of real-line sets ``z`` (W, D): the inverse of :meth:`to_real` and its Jacobian (the
        map of w given c_50 and sigma_c is a shift of the prior's own, so its factor is the prior map's at the
        shifted point)."""
        x, log_jacobian, _ = self._from_real(z)
        return x, log_jacobian

    def _from_real(self, z):
        z = np.atleast_2d(np.asarray(z, dtype=float))
        if "weak_share" not in self.names:
            parts = [p.from_real(z[:, i]) for i, p in enumerate(self.priors)]
            x = np.stack([a for a, _ in parts], axis=1)
            return x, sum(b for _, b in parts), self.values(x)
        i = self.names.index("weak_share")
        parts = [p.from_real(z[:, k]) if k != i else (np.full(z.shape[0], np.nan), 0.0)
                 for k, p in enumerate(self.priors)]
        x = np.stack([a for a, _ in parts], axis=1)
        values = self.values(x)
        parts[i] = self.priors[i].from_real(z[:, i] - self._ridge(values))
        x[:, i] = parts[i][0]
        values["weak_share"] = x[:, i]
        return x, sum(b for _, b in parts), values

    def starting_points(self, rng, walkers, candidates=4096) -> np.ndarray:
        """Over-dispersed starting points of an ensemble on the real line: prior draws resampled with tempered
        likelihood weights (:func:`boomrisk.calibration.inference.tempered_start`)."""
        from boomrisk.calibration.inference import tempered_start

        def draw(r, n):
            return self.to_real(np.stack([p.rvs(r, n) for p in self.priors], axis=1))

        def log_likelihood(z):
            return self.log_likelihood(self.from_real(z)[0])

        return tempered_start(draw, log_likelihood, rng, walkers, candidates)

    def log_posterior_real(self, z) -> np.ndarray:
        """ln of the posterior density on the real line (up to a constant), for emcee's walkers (W, D)."""
        with np.errstate(all="ignore"):  # a proposal far out (sigma_c = e^800, say) is refused, not warned of
            x, log_jacobian, values = self._from_real(z)
            lp = self.log_prior(x) + log_jacobian
            ok = np.isfinite(lp)
            out = np.full(x.shape[0], -np.inf)
            if ok.all():
                out = lp + self.log_likelihood(x, values=values)
            elif ok.any():
                out[ok] = lp[ok] + self.log_likelihood(x[ok])
        out[~np.isfinite(out)] = -np.inf
        return out

    def log_likelihood(self, x, records=None, values=None) -> np.ndarray:
        """ln p(counts | parameters) summed over the model's records (or ``records``), per set (W,); ``values``:
        :meth:`values` of ``x`` where the caller has them."""
        values = self.values(x) if values is None else values
        total = np.zeros(np.atleast_2d(x).shape[0])
        for record in (self.records if records is None else records):
            total += self.record_log_likelihood(record, values)
        return total

    def _scopes(self, record, values):
        """Per scope of counts (the record, or each region), (label prefix, counts, broken mean (W, S),
        people (W, 1)): the prefix ``<region>: `` for counts by region, empty for the record's."""
        share, median, spread = values["weak_share"], values["weak_median"], values["weak_spread"]
        log_theta = (np.log(values[f"{record.name}.median_psf"] / self.references[record.name])
                     if f"{record.name}.median_psf" in values else np.zeros(share.size))
        exposure = self._value(record, None, "exposure_share", values, record.exposure_share, 1.0)
        per_region = []
        nodes = values.get("_weights")
        if nodes is None:
            nodes = values["_weights"] = weak_weights(median, spread, self.exponent)
        for region in record.regions:
            pi = break_share(self.tables[record.name, region.name], log_theta, share, median, spread, nodes)
            if region.people is not None:
                people = self._value(record, region, "people", values, region.people) * exposure
                panes = people * values["panes_per_person"]
            else:
                people = np.zeros(share.size)
                panes = (self._value(record, region, "buildings", values, region.buildings)
                         * self._value(record, region, "panes_per_building", values, region.panes_per_building))
            per_region.append((region.name, pi * panes[:, None], people[:, None]))
        if record.region_counts:
            return [(f"{name}: ", record.region_counts[name], broken, people) for name, broken, people in per_region
                    if name in record.region_counts]
        return [("", record.counts, sum(b for _, b, _ in per_region), sum(p for _, _, p in per_region))]

    @staticmethod
    def _value(record, region, key, values, quantity, default=None):
        if quantity is None:
            return default
        if quantity.value is not None:
            return quantity.value
        name = f"{record.name}.{region.name}.{key}" if region is not None else f"{record.name}.{key}"
        return values[name]

    def means(self, counts, broken, people, values):
        """Poisson means of each count label the likelihood uses, each (W, S): {label: mean}, and the labels'
        roles (``paid``/``unpaid`` pairs are independent)."""
        rho, lam = values["reporting"][:, None], values["spurious_rate"][:, None]
        genuine, spurious = rho * broken, lam * people
        paid = values["genuine_paid"][:, None] * genuine + values["spurious_paid"][:, None] * spurious
        glass = genuine + spurious
        out = {}
        if "broken panes" in counts:
            out["broken panes"] = broken
        if "glass claims" in counts:
            if "paid glass claims" in counts:
                out["paid glass claims"] = paid
                out["unpaid glass claims"] = glass - paid
            else:
                out["glass claims"] = glass
        elif "claims" in counts:
            claims = glass / values["glass_share"][:, None]
            if "paid claims" in counts:
                paid_all = paid / values["glass_paid_share"][:, None]
                out["paid claims"] = paid_all
                out["unpaid claims"] = np.maximum(claims - paid_all, 1e-9 * claims)
            else:
                out["claims"] = claims
        elif "paid glass claims" in counts:
            out["paid glass claims"] = paid
        return out

    @staticmethod
    def observed(counts, label):
        """The observed count behind a likelihood label (an unpaid count is claims minus paid)."""
        if label == "unpaid glass claims":
            return counts["glass claims"] - counts["paid glass claims"]
        if label == "unpaid claims":
            return counts["claims"] - counts["paid claims"]
        return counts[label]

    def record_log_likelihood(self, record, values) -> np.ndarray:
        """ln p(the record's counts | parameters) per set (W,): the mean over common sequences."""
        total = 0.0
        for _, counts, broken, people in self._scopes(record, values):
            for label, mean in self.means(counts, broken, people, values).items():
                k = self.observed(counts, label)
                with np.errstate(divide="ignore"):
                    total = total + (k * np.log(mean) if k > 0 else 0.0) - mean - special.gammaln(k + 1.0)
        top = np.max(total, axis=-1, keepdims=True)
        top = np.where(np.isfinite(top), top, 0.0)
        with np.errstate(divide="ignore"):
            return np.log(np.mean(np.exp(total - top), axis=-1)) + top[..., 0]

    def simulate(self, record, values, rng) -> dict:
        """One draw of each of the record's counts per parameter set: {scope label: (W,) int array}, the scope
        label ``<region>: <count>`` for counts by region."""
        out = {}
        for prefix, counts, broken, people in self._scopes(record, values):
            w, s = broken.shape
            pick = rng.integers(0, s, size=w)
            b = broken[np.arange(w), pick]
            p = people[:, 0]
            genuine = rng.poisson(values["reporting"] * b)
            spurious = rng.poisson(values["spurious_rate"] * p)
            paid_glass = rng.binomial(genuine, values["genuine_paid"]) + rng.binomial(spurious, values["spurious_paid"])
            glass = genuine + spurious
            g, g_paid = values["glass_share"], values["glass_paid_share"]
            glass_mean = values["reporting"] * b + values["spurious_rate"] * p
            paid_mean = (values["genuine_paid"] * values["reporting"] * b
                         + values["spurious_paid"] * values["spurious_rate"] * p)
            other = rng.poisson(glass_mean * (1.0 - g) / g)
            with np.errstate(divide="ignore", invalid="ignore"):
                other_paid_share = np.clip(paid_mean * (1.0 - g_paid) / g_paid / (glass_mean * (1.0 - g) / g), 0, 1)
            other_paid = rng.binomial(other, np.nan_to_num(other_paid_share))
            simulated = {"broken panes": rng.poisson(b), "glass claims": glass, "paid glass claims": paid_glass,
                         "claims": glass + other, "paid claims": paid_glass + other_paid}
            for label in counts:
                out[prefix + label] = simulated[label]
        return out


def build_model(records: FieldRecords, form: str, likelihood_roles, tables, widen=1.0) -> Model:
    """The model form over the records of ``likelihood_roles``, on prebuilt ``tables``
    (:func:`boomrisk.calibration.forward.record_tables`).

    Parameters
    ----------
    records : FieldRecords
        The records file.
    form : str
        One of :data:`FORMS`.
    likelihood_roles : tuple of str
        The roles whose records enter the likelihood (``("calibration",)`` for the validation posterior,
        ``("calibration", "validation")`` for the production one).
    tables : dict
        {(record, region): RegionTable} and, under the key ``"references"``, each record's reference median
        overpressure [psf].
    widen : float, default 1
        Every prior this many times as wide (the prior-sensitivity row).

    Returns
    -------
    Model
    """
    if form not in FORMS:
        raise ValueError(f"model form {form!r}; allowed: {', '.join(FORMS)}")
    chosen = records.by_role(*likelihood_roles)
    priors = parameter_priors(records, form, {r.name for r in chosen}, widen)
    region_tables = {k: v for k, v in tables.items() if k != "references"}
    people = [(r.people.value if r.people.value is not None else float(r.people.prior.ppf(0.5)), (c.name, r.name))
              for c in chosen for r in c.regions if r.people is not None]
    where = max(people)[1] if people else (chosen[0].name, chosen[0].regions[0].name)
    return Model(form, chosen, list(priors), list(priors.values()), region_tables, tables["references"],
                 region_tables[where], where)
