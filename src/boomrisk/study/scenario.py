"""Scenario files: loading, validation (JSON schema, then physics), provenance hash.

A scenario is one YAML file (see ``config/scenarios/``). Every parameter is a
constant or a scipy.stats continuous distribution; ``bounds`` truncates it and
``probability`` makes an effect (``u``, ``delay``) optional. Validation happens
in full before any job runs, and every message names the field.
"""

from __future__ import annotations

import copy
import difflib
import hashlib
import json
import math
import re
import sys
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import jsonschema
import numpy as np
import yaml

from boomrisk._validation import PARAMETER_DEFAULTS, PARAMETER_RANGES
from boomrisk.physics.atmosphere import ALTITUDE_RANGE_M
from boomrisk.physics.envelope import EnvelopeError, load_envelope

__all__ = [
    "ScenarioError",
    "BREAKAGE_FIELDS",
    "Parameter",
    "Scenario",
    "load_scenario",
    "scenario_schema",
    "PARAMETER_DOMAINS",
    "OPTIONAL_EFFECTS",
]


class ScenarioError(ValueError):
    """An invalid scenario; the message names the field."""


#: Allowed values of each sampled parameter: (low, high, low_open, high_open).
#: The solver's own parameters take the solver's ranges; the order is the sampling order.
PARAMETER_DOMAINS = {
    **{f"boom.{k}": PARAMETER_RANGES[k][:4] for k in ("s", "r", "u", "h", "delay", "amp")},
    "boom.positive_duration_s": (0.0, np.inf, True, False),
    "window.damping": PARAMETER_RANGES["damping"][:4],
    "window.frequency_hz": (0.0, np.inf, True, False),
    "boom.overpressure_pa": (0.0, np.inf, False, False),
    "boom.overpressure_psf": (0.0, np.inf, False, False),
    "window.frequency_factor": (0.0, np.inf, True, False),
    # A flight (boomrisk.physics.flight): its inputs, in this order, after every field above.
    "flight.mach": (1.0, 50.0, True, False),
    # (the US 1976 atmosphere's range of boomrisk.physics.atmosphere, -5 to 84.852 km geopotential)
    "flight.altitude_m": (*ALTITUDE_RANGE_M, False, False),
    "flight.ground_elevation_m": (*ALTITUDE_RANGE_M, False, False),
    "flight.flight_path_angle_deg": (-45.0, 45.0, False, False),
    "flight.length_m": (0.0, np.inf, True, False),
    "flight.weight_n": (0.0, np.inf, True, False),
    "flight.weight_kg": (0.0, np.inf, True, False),
    "flight.shape_factor": (0.0, np.inf, True, False),
    "flight.reflection_factor": (0.0, 3.0, True, False),
    "flight.lateral_offset_m": (-np.inf, np.inf, False, False),
    "flight.carpet_position": (-1.0, 1.0, False, False),
    "flight.duration_scatter": (0.0, np.inf, True, False),
    "flight.overpressure_scatter": (0.0, np.inf, True, False),
    # A campaign region's facade factor (boomrisk.study.campaign): per pane, not a column of the study.
    "region.facade_factor": (0.0, 3.0, True, False),
}

#: Parameters of the breakage design (a second design with its own seed tag and the same sample
#: ids), so that adding breakage leaves every column of the first design bit-identical.
BREAKAGE_FIELDS = ("boom.overpressure_pa", "boom.overpressure_psf", "window.frequency_factor",
                   "flight.overpressure_scatter")

#: Defaults of a flight's optional inputs (flight.md; the scatters are [uncertain] assumptions).
FLIGHT_DEFAULTS = {
    "flight.ground_elevation_m": {"value": 0.0},
    "flight.flight_path_angle_deg": {"value": 0.0},
    "flight.reflection_factor": {"value": 1.9},
    "flight.overpressure_scatter": {"dist": "lognorm", "s": 0.25, "scale": 1.0},
    "flight.duration_scatter": {"dist": "lognorm", "s": 0.05, "scale": 1.0},
}

#: Defaults of the signature parameters a scenario may leave out (delay: no second wave).
DEFAULTS = {f"boom.{k}": v for k, v in PARAMETER_DEFAULTS.items() if k != "damping"}

#: Effects that a ``probability`` may switch off, and their value when absent.
OPTIONAL_EFFECTS = {"boom.u": 0.0, "boom.delay": np.nan}

POPULATION_ONLY = ("boom.positive_duration_s", "window.frequency_hz")

#: A scenario name: a folder under results/ (letters, digits, '_', '-', '.'; no leading '.'), matched whole.
NAME_PATTERN = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,63}")

#: Snakemake's test for a runaway wildcard (snakemake.io.PeriodicityDetector, as in Snakemake 9.27, applied
#: to every wildcard value by DAG.check_periodic_wildcards): a value ending in a substring repeated 20 to 100
#: times is refused with PeriodicWildcardError. A scenario name is the workflow's {scenario} wildcard, so
#: validation refuses such a name by the same rule.
PERIODIC_WILDCARD = re.compile(r"((?P<value>.+)(?P=value){19,99})$")

#: Names under results/ that the workflow writes itself; a scenario may not take them.
RESERVED_NAMES = ("paper", "comparison", "report.html", "logs", "benchmarks")

#: ``shards: auto`` gives each shard at most this many result rows; a shard job then stays
#: under 1 GB (about 340 bytes a row at its peak, measured by benchmarks/bench_pipeline.py).
#: The count depends on the scenario only, never on the machine, so the DAG, the shard files
#: and resuming do not either.
ROWS_PER_SHARD = 2_500_000
#: The same cap for a scenario with breakage, whose rows carry eleven more columns.
ROWS_PER_SHARD_BREAKAGE = 2_000_000
#: And for a scenario that starts from a flight (fourteen more again).
ROWS_PER_SHARD_FLIGHT = 1_500_000

# Uniforms of the designs lie in [2^-53, 1 - 2^-53] (boomrisk.study.sampling); the values a
# parameter can take are its inverse CDF there.
_UNIFORM_EDGE = 2.0**-53


def scenario_schema() -> dict:
    """The JSON schema of scenario files (package data, also used by the workflow)."""
    text = resources.files("boomrisk").joinpath("schemas/scenario.schema.json").read_text()
    return json.loads(text)


def schema_path() -> str:
    """Filesystem path of the scenario schema (for snakemake.utils.validate)."""
    return str(resources.files("boomrisk").joinpath("schemas/scenario.schema.json"))


def _interval_mass(cdf_range, sf_range) -> float:
    """The probability of an interval from its ends' CDF and survival values: from the survival function where
    the lower end is above the median, else from the CDF (the side that keeps its precision)."""
    (lo_cdf, hi_cdf), (lo_sf, hi_sf) = cdf_range, sf_range
    return lo_sf - hi_sf if lo_sf <= 0.5 else hi_cdf - lo_cdf


@dataclass(frozen=True)
class Parameter:
    """One scenario parameter: a constant or a (truncated) frozen distribution.

    Attributes
    ----------
    field : str
        Dotted name, e.g. ``boom.s``.
    value : float or None
        The constant, if constant.
    dist : scipy frozen distribution or None
    cdf_range : (float, float)
        CDF of the truncation bounds (0, 1 when untruncated).
    probability : float
        Probability that an optional effect is present (1 otherwise).
    spec : dict
        The parameter as written (numbers as floats).
    sf_range : (float, float)
        Survival function of the truncation bounds (1, 0 when untruncated): where the CDF is near 1
        it has no digits left, the survival function has them all.
    bounds : (float, float) or None
        The truncation bounds inside the distribution's support (None when untruncated).
    """

    field: str
    value: float | None
    dist: object | None
    cdf_range: tuple
    probability: float
    spec: dict
    sf_range: tuple = (1.0, 0.0)
    bounds: tuple | None = None

    @property
    def sampled(self) -> bool:
        """Whether the parameter is drawn from a distribution (not a constant)."""
        return self.dist is not None

    @property
    def mass(self) -> float:
        """The probability of the truncation interval, from the CDF below the median and from the survival
        function above it (1 when untruncated)."""
        return _interval_mass(self.cdf_range, self.sf_range)

    def ppf(self, uniform):
        """Inverse CDF on the truncated range, x = F^-1(F(lo) + U (F(hi) - F(lo))).

        Untruncated, x = F^-1(U). Truncated, each value is inverted on the side with precision:
        through F^-1 where F(x) <= 1/2, through the survival function's inverse
        S^-1(S(hi) + (1 - U) mass) above, and kept inside the bounds; so an interval in a far upper
        tail is drawn as accurately as its mirror image in the lower tail.
        """
        if self.dist is None:
            return np.full(np.shape(uniform), self.value, dtype=float)
        u = np.asarray(uniform, dtype=float)
        if self.bounds is None:
            return self.dist.ppf(u)
        return self._inverse(u, 1.0 - u)

    def isf(self, upper):
        """Inverse survival function on the truncated range: x with P(X > x) = ``upper`` (the mirror
        image of :meth:`ppf`, exact where ``upper`` is tiny)."""
        if self.dist is None:
            return np.full(np.shape(upper), self.value, dtype=float)
        v = np.asarray(upper, dtype=float)
        if self.bounds is None:
            return self.dist.isf(v)
        return self._inverse(1.0 - v, v)

    def _inverse(self, u, v):
        """x with truncated CDF u and survival function v (= 1 - u, each given with its own precision)."""
        lo_cdf, hi_sf, mass = self.cdf_range[0], self.sf_range[1], self.mass
        below = lo_cdf + u * mass
        lower = below <= 0.5
        x = np.empty(np.shape(below))
        with np.errstate(all="ignore"):
            x[lower] = self.dist.ppf(below[lower])
            x[~lower] = self.dist.isf((hi_sf + v * mass)[~lower])
        return np.clip(x, *self.bounds)

    def attainable(self):
        """The least and greatest values the designs can draw (inverse CDF at the extreme uniforms)."""
        if self.dist is None:
            return self.value, self.value
        lo, hi = self.ppf(np.array([_UNIFORM_EDGE, 1.0 - _UNIFORM_EDGE]))
        return float(lo), float(hi)

    def support(self):
        """The parameter's range: its truncation bounds, or the distribution's support."""
        if self.dist is None:
            return self.value, self.value
        if self.bounds is not None:
            return self.bounds
        lo, hi = self.cdf_range
        return float(self.dist.ppf(lo)), float(self.dist.ppf(hi))


#: The least probability a truncation interval may hold: below it the designs' uniforms (down to
#: 2^-53) would ask for probabilities under the smallest normal double, with digits lost.
SMALLEST_TRUNCATED_MASS = sys.float_info.min / _UNIFORM_EDGE


def _parameter(field, spec) -> Parameter:
    from scipy import stats

    if isinstance(spec, (int, float)) and not isinstance(spec, bool):
        spec = {"value": float(spec)}
    spec = dict(spec)
    probability = float(spec.pop("probability", 1.0))
    if probability != 1.0 and field not in OPTIONAL_EFFECTS:
        raise ScenarioError(
            f"{field}.probability: only the optional effects {', '.join(OPTIONAL_EFFECTS)} take a probability"
        )
    bounds = spec.pop("bounds", None)
    if ("value" in spec) == ("dist" in spec):
        raise ScenarioError(f"{field}: give either 'value' (a constant) or 'dist' (a scipy.stats distribution)")
    low, high, low_open, high_open = PARAMETER_DOMAINS[field]
    interval = (f"{'(' if low_open else '['}{_short_number(low)}, {_short_number(high)}"
                f"{')' if high_open or high == np.inf else ']'}")

    def inside(x):
        return (x > low if low_open else x >= low) and (x < high if high_open else x <= high)

    if "value" in spec:
        if len(spec) > 1 or bounds is not None:
            extra = sorted(set(spec) - {"value"}) or ["bounds"]
            raise ScenarioError(f"{field}: a constant takes no {extra[0]!r}")
        value = float(spec["value"])
        if not (np.isfinite(value) and inside(value)):
            raise ScenarioError(f"{field}.value = {_short_number(value)} is outside the allowed range {interval}")
        return Parameter(field, value, None, (0.0, 1.0), probability, spec)

    name = spec.pop("dist")
    family = getattr(stats, name, None)
    if not isinstance(family, stats.rv_continuous):
        raise ScenarioError(f"{field}.dist: {name!r} is not a scipy.stats continuous distribution")
    shapes = [s.strip() for s in (family.shapes or "").split(",") if s.strip()]
    allowed = set(shapes) | {"loc", "scale"}
    unknown = sorted(set(spec) - allowed)
    if unknown:
        raise ScenarioError(
            f"{field}.{unknown[0]}: not a parameter of {name} (its parameters: {', '.join(shapes + ['loc', 'scale'])})"
        )
    missing = [s for s in shapes if s not in spec]
    if missing:
        raise ScenarioError(f"{field}: {name} needs its shape parameter(s) {', '.join(missing)}")
    spec = {key: float(value) for key, value in spec.items()}  # an int as scipy's float, however large
    if spec.get("scale", 1.0) <= 0:
        raise ScenarioError(f"{field}.scale = {spec['scale']:g} must be > 0")
    dist = family(**spec)
    if not np.isfinite(dist.mean()) and not np.isfinite(dist.median()):
        raise ScenarioError(f"{field}: invalid parameters for {name}: {spec}")
    support = dist.support()
    if bounds is None:
        lo_cdf, hi_cdf, lo_sf, hi_sf = 0.0, 1.0, 1.0, 0.0
        b_lo, b_hi = support
    else:
        b_lo, b_hi = (float(b) for b in bounds)
        if not b_lo < b_hi:
            raise ScenarioError(f"{field}.bounds: need low < high, got [{b_lo:g}, {b_hi:g}]")
        lo_cdf, hi_cdf = float(dist.cdf(b_lo)), float(dist.cdf(b_hi))
        lo_sf, hi_sf = float(dist.sf(b_lo)), float(dist.sf(b_hi))
        mass = _interval_mass((lo_cdf, hi_cdf), (lo_sf, hi_sf))
        if not mass > 0:
            raise ScenarioError(
                f"{field}.bounds: [{b_lo:g}, {b_hi:g}] holds no probability of {name} in floating point "
                f"(support [{support[0]:g}, {support[1]:g}]); move the bounds towards its bulk"
            )
        if not mass >= SMALLEST_TRUNCATED_MASS:
            raise ScenarioError(
                f"{field}.bounds: [{b_lo:g}, {b_hi:g}] holds a probability of only {mass:.3g} of {name}, too "
                f"little to draw from in floating point (at least {SMALLEST_TRUNCATED_MASS:.3g}); move the "
                f"bounds towards its bulk"
            )
        b_lo, b_hi = max(b_lo, support[0]), min(b_hi, support[1])
    if not (inside(b_lo) or (b_lo == low and low_open and lo_cdf == 0.0 and dist.pdf(low) == 0)) or not inside(b_hi):
        raise ScenarioError(
            f"{field}: {name} takes values in [{b_lo:g}, {b_hi:g}], outside the allowed range {interval}; "
            f"add or narrow 'bounds'"
        )
    return Parameter(field, None, dist, (lo_cdf, hi_cdf), probability, {"dist": name, **spec}, (lo_sf, hi_sf),
                     None if bounds is None else (b_lo, b_hi))


@dataclass(frozen=True)
class Scenario:
    """A validated scenario.

    Attributes
    ----------
    config : dict
        The scenario as written, with schema defaults filled in.
    parameters : dict
        :class:`Parameter` by dotted field name, in sampling order.
    mode : str
        ``population`` or ``spectrum``.
    nu_grid : ndarray or None
    source : str
        The file it was read from.
    envelope_sha256 : str
        SHA-256 of the envelope file's bytes (part of the scenario hash).
    panes : tuple of :class:`boomrisk.physics.breakage.PaneClass`
        The pane classes of ``glass:`` (empty without breakage).
    """

    @property
    def breakage(self) -> bool:
        """Whether the scenario has a ``glass:`` section (and so an overpressure)."""
        return bool(self.panes)

    @property
    def overpressure(self):
        """The overpressure :class:`Parameter` and its factor to Pa (1, or 47.880 for psf); with a flight,
        the overpressure scatter (a factor on each sample's nominal overpressure) and None."""
        from boomrisk.physics.glass import PSF

        if self.flight:
            return self.parameters["flight.overpressure_scatter"], None
        if "boom.overpressure_pa" in self.parameters:
            return self.parameters["boom.overpressure_pa"], 1.0
        return self.parameters["boom.overpressure_psf"], PSF

    @property
    def weakened(self) -> dict:
        """``glass.weakened`` ({share, strength_factor}: panes damaged beyond weathering), or none."""
        return self.config["glass"].get("weakened", {"share": 0.0, "strength_factor": 1.0})

    @property
    def flight(self) -> bool:
        """Whether the scenario starts from a flight (``flight:``; boomrisk.physics.flight fills p and tau')."""
        return "flight" in self.config

    @property
    def aircraft_class(self):
        """The K_S chart class of the flight's aircraft (None with a user shape factor)."""
        return self.config["flight"]["aircraft"].get("class")

    @property
    def frequency_from_pane(self) -> bool:
        """True when the window frequency is the pane's plate frequency times frequency_factor."""
        return self.breakage and "window.frequency_hz" not in self.parameters

    config: dict
    parameters: dict
    mode: str
    nu_grid: np.ndarray | None
    source: str
    envelope_sha256: str
    panes: tuple = ()

    @property
    def name(self) -> str:
        """The scenario's name (its folder under results/)."""
        return self.config["name"]

    @property
    def samples(self) -> int:
        """Samples of the study (booms, or boom-pane pairs with breakage)."""
        return self.config["samples"]

    @property
    def rows(self) -> int:
        """Result rows: one per sample, or one per sample and grid nu in spectrum mode."""
        return self.samples * (self.nu_grid.size if self.mode == "spectrum" else 1)

    @property
    def shards(self) -> int:
        """The shard count: as given, or for ``auto`` the fewest shards of at most ROWS_PER_SHARD rows."""
        if self.config["shards"] == "auto":
            cap = ROWS_PER_SHARD_FLIGHT if self.flight else ROWS_PER_SHARD_BREAKAGE if self.breakage else ROWS_PER_SHARD
            return max(1, -(-self.rows // cap))
        return self.config["shards"]

    @property
    def seed(self) -> int:
        """The root seed of every random stream."""
        return self.config["seed"]

    @property
    def design(self) -> str:
        """``random``, ``lhs`` or ``sobol``."""
        return self.config["design"]

    @property
    def analysis(self) -> dict:
        """The analysis settings, defaults filled in."""
        return self.config["analysis"]

    @property
    def replicates(self) -> int:
        """Independent replicates of the design (analysis.replicates)."""
        return self.config["analysis"]["replicates"]

    @property
    def design_version(self) -> int:
        """2: R > 1 independent replicates (:func:`boomrisk.study.sampling.unit_design`); 1: one design, as before."""
        return DESIGN_VERSION if self.replicates > 1 and self.design != "random" else 1

    def science(self) -> dict:
        """What the results depend on: the scenario without its run settings (shards), and the
        envelope's content hash (so an edited envelope file is a new study, a moved one is not)."""
        return {**{k: v for k, v in self.config.items() if k != "shards"}, "envelope_sha256": self.envelope_sha256}

    def canonical_json(self) -> str:
        """The validated scenario (defaults filled in) with its envelope hash, as canonical JSON.

        The workflow writes this to ``results/<name>/scenario.json`` only when it changes (the
        source file's name aside), so a comment-only edit of the YAML file re-runs nothing;
        :func:`load_scenario` reads it back, with the YAML file as its source.
        """
        return json.dumps({"boomrisk_scenario": self.config, "envelope_sha256": self.envelope_sha256,
                           "source": self.source}, sort_keys=True, indent=1) + "\n"

    def write_json(self, path) -> None:
        """Write :meth:`canonical_json` to ``path`` atomically, unless the file already holds this study.

        The source file's name is recorded but does not count as a change: a renamed or moved
        scenario file is the same study, and leaving the file untouched re-runs nothing.
        """
        from boomrisk.io import atomic_path

        path = Path(path)
        text = self.canonical_json()
        science = lambda t: {k: v for k, v in json.loads(t).items() if k != "source"}  # noqa: E731
        try:
            if science(path.read_text()) == science(text):
                return
        except (OSError, ValueError):
            pass
        with atomic_path(path) as tmp:
            tmp.write_text(text)

    def sha256(self) -> str:
        """Hash of :meth:`science` as canonical JSON; results carry it as provenance."""
        text = json.dumps(self.science(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

    def shard_range(self, shard: int) -> tuple[int, int]:
        """Sample ids [lo, hi) of a shard: contiguous, sizes differing by at most one."""
        return split_range(self.samples, self.shards, shard)

    def envelope(self):
        """The scenario's envelope (an :class:`boomrisk.physics.envelope.Envelope`)."""
        return load_envelope(self.config["envelope"])


def split_range(total: int, parts: int, part: int) -> tuple[int, int]:
    """Rows [lo, hi) of part ``part`` of ``total`` rows cut into ``parts`` contiguous parts differing by at most one."""
    if not 0 <= part < parts:
        raise ScenarioError(f"shard = {part} is outside the allowed range [0, {parts - 1}]")
    base, extra = divmod(total, parts)
    lo = part * base + min(part, extra)
    return lo, lo + base + (1 if part < extra else 0)


DEFAULT_ANALYSIS = {
    "interval": "wilson",
    "confidence": 0.95,
    "nu_bands": [0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 5.0, 1e9],
    "damping_bands": [0.0, 0.01, 0.02, 0.05, 1.0],
    "min_exceedances": 10,
}


def _is_integer(checker, instance) -> bool:
    # JSON Schema's integer admits 4096.0; a count, a seed or a shard number must be written as one.
    return isinstance(instance, int) and not isinstance(instance, bool)


def _is_number(checker, instance) -> bool:
    # YAML has .nan and .inf; no field of a scenario means them. An integer is compared exactly
    # however large (math.isfinite would overflow on one beyond the floats); a number field refuses
    # one too large for a float in _type_keyword.
    if isinstance(instance, bool):
        return False
    return isinstance(instance, int) or (isinstance(instance, float) and math.isfinite(instance))


def _beyond_floats(value) -> bool:
    """An integer too large for a float (or too long for Python to convert at all)."""
    if isinstance(value, _OversizedInteger):
        return True
    return isinstance(value, int) and not isinstance(value, bool) and abs(value) > sys.float_info.max


_DRAFT_TYPE = jsonschema.Draft202012Validator.VALIDATORS["type"]


def _type_keyword(validator, types, instance, schema):
    """JSON Schema's ``type``, and a number field refusing an integer beyond the floats (1.8e308)."""
    wanted = types if isinstance(types, list) else [types]
    if "number" in wanted and "integer" not in wanted and _beyond_floats(instance):
        yield jsonschema.ValidationError(f"{_describe_value(instance)} is too large for a number")
        return
    yield from _DRAFT_TYPE(validator, types, instance, schema)


_STRICT_TYPES = jsonschema.Draft202012Validator.TYPE_CHECKER.redefine_many(
    {"integer": _is_integer, "number": _is_number})
_StrictValidator = jsonschema.validators.extend(jsonschema.Draft202012Validator, type_checker=_STRICT_TYPES,
                                                validators={"type": _type_keyword})

#: The keys a parameter mapping knows besides its distribution's own parameters.
PARAMETER_KEYS = ("value", "dist", "bounds", "probability")


def _known_keys(schema, path) -> list[str]:
    """The property names the schema allows at ``path`` (a list of keys), for spelling hints."""
    node = schema
    for key in path:
        node = node.get("properties", {}).get(key, {})
        if "$ref" in node:
            node = schema["$defs"][node["$ref"].split("/")[-1]]
    return sorted(node.get("properties", {}))


#: Integers longer than this are described by their length, not written out.
_LONGEST_INTEGER_SHOWN = 20


def _describe_value(value) -> str:
    if isinstance(value, bool):
        return repr(value).lower()
    if isinstance(value, float) and not math.isfinite(value):
        return {"nan": ".nan", "inf": ".inf", "-inf": "-.inf"}[repr(value)]
    if isinstance(value, _OversizedInteger):
        return f"an integer of {'about ' if value.about else ''}{value.digits} digits"
    if isinstance(value, int) and len(str(abs(value))) > _LONGEST_INTEGER_SHOWN:
        return f"an integer of {len(str(abs(value)))} digits"
    return repr(value) if not isinstance(value, (dict, list)) else type(value).__name__


def _short_number(number) -> str:
    """A number as text: short (1e+09) where that is exact, else every digit (0.999999999, 85999.95)."""
    short = f"{number:g}"
    return short if float(short) == number else repr(number if isinstance(number, int) else float(number))


def _numeric_text_hint(value) -> str:
    """' (text: ...)' for a string that reads as a finite number, e.g. a quoted '0.02'."""
    try:
        number = float(value) if isinstance(value, str) else math.nan
    except ValueError:
        return ""
    return f" ({value!r} is text here: write the number without quotes)" if math.isfinite(number) else ""


def _distribution_parameters(name) -> tuple:
    """The parameters a scipy.stats continuous distribution takes by name (shapes, loc, scale), or ()."""
    from scipy import stats

    family = getattr(stats, name, None) if isinstance(name, str) else None
    if not isinstance(family, stats.rv_continuous):
        return ()
    return (*(s.strip() for s in (family.shapes or "").split(",") if s.strip()), "loc", "scale")


#: Keys that scenarios no longer take, and what to write instead.
RETIRED_KEYS = {
    "prestressed": "renamed to 'weakened' (to a glazier 'pre-stressed' means toughened, i.e. stronger): write "
                   "weakened: {share: ..., strength_factor: ...}",
    "fatigue": "removed: static fatigue across a campaign's booms is not modelled (a campaign breaks a pane at the "
               "largest load it sees; cumulative fatigue would add about x1.0-1.6 to the count); delete the key",
}


def _schema_message(error, schema, config=None) -> str:
    if error.validator == "oneOf" and error.context:  # e.g. shards: an integer or auto; explain the first
        return _schema_message(sorted(error.context, key=lambda e: e.schema_path)[0], schema, config)
    path = list(error.absolute_path)
    where = ".".join(str(p) for p in path) or "(top level)"
    value = error.instance
    if error.validator == "type":
        wanted = error.validator_value
        wanted = wanted if isinstance(wanted, list) else [wanted]
        if _beyond_floats(value):
            limit = error.schema.get("maximum")
            allowed = (f"at most {_short_number(limit)}" if limit is not None and "integer" in wanted else
                       f"a number of magnitude at most {sys.float_info.max:.4g}")
            return f"{where} = {_describe_value(value)}: too large; must be {allowed}"
        parent = path[:-1]
        known = _known_keys(schema, parent) if path and isinstance(path[-1], str) else []
        if "number" in wanted and isinstance(path[-1] if path else None, str) and known == sorted(PARAMETER_KEYS) \
                and path[-1] not in PARAMETER_KEYS and not isinstance(value, (int, float)):
            mapping = config
            for key in parent:
                mapping = mapping[key] if isinstance(mapping, (dict, list)) else None
            own = _distribution_parameters(mapping.get("dist")) if isinstance(mapping, dict) else ()
            if path[-1] not in own:
                hint = difflib.get_close_matches(path[-1], PARAMETER_KEYS + own, n=1)
                return (f"{where}: unknown key {path[-1]!r}" + (f"; did you mean {hint[0]!r}?" if hint else "") +
                        f" (a parameter takes {', '.join(PARAMETER_KEYS)} and its distribution's parameters" +
                        (f": {', '.join(own)})" if own else ")"))
            return f"{where} = {_describe_value(value)}: must be a number{_numeric_text_hint(value)}"
        if isinstance(value, float) and not math.isfinite(value):
            return f"{where} = {_describe_value(value)}: a finite number is needed"
        if wanted == ["integer"] and isinstance(value, float):
            return (f"{where} = {value!r}: must be a whole number written without a decimal point or exponent "
                    f"(e.g. {int(value)})" if value.is_integer() else f"{where} = {value!r}: must be a whole number")
        return f"{where} = {_describe_value(value)}: must be of type {' or '.join(wanted)}{_numeric_text_hint(value)}"
    if error.validator == "additionalProperties":
        known = _known_keys(schema, path)
        extra = sorted(set(value) - set(known)) if isinstance(value, dict) else []
        retired = [k for k in extra if k in RETIRED_KEYS]
        if retired:
            return f"{where + '.' if path else ''}{retired[0]}: {RETIRED_KEYS[retired[0]]}"
        if extra:
            hint = difflib.get_close_matches(str(extra[0]), known, n=1)
            prefix = f"{where}." if path else ""
            return (f"{prefix}{extra[0]}: unknown key" + (f"; did you mean {hint[0]!r}?" if hint else "") +
                    f" (allowed here: {', '.join(known)})")
    if error.validator == "enum":
        return f"{where} = {_describe_value(value)}: must be one of {', '.join(map(str, error.validator_value))}"
    bound = {"minimum": "at least", "maximum": "at most", "exclusiveMinimum": "greater than",
             "exclusiveMaximum": "less than"}.get(error.validator)
    if bound:
        return f"{where} = {_describe_value(value)}: must be {bound} {_short_number(error.validator_value)}"
    if error.validator == "required":
        return f"{where}: {error.message}"
    return f"{where} = {_describe_value(value)}: {error.message}"


def _check_name(name, source):
    if not NAME_PATTERN.fullmatch(name):
        raise ScenarioError(
            f"{source}: name = {name!r}: use 1 to 64 letters, digits, '_', '-' or '.', starting with a letter or "
            f"digit (it names the folder results/<name>)")
    if name.lower() in RESERVED_NAMES:
        raise ScenarioError(f"{source}: name = {name!r} is reserved for the workflow's own outputs "
                            f"({', '.join(RESERVED_NAMES)}); choose another")
    periodic = PERIODIC_WILDCARD.search(name)
    if periodic:
        unit = periodic.group("value")
        repeats = len(periodic.group(0)) // len(unit)
        raise ScenarioError(f"{source}: name = {name!r} ends in {unit!r} repeated {repeats} times; the workflow "
                            f"(Snakemake) refuses a name ending in a substring repeated 20 or more times, as a "
                            f"runaway wildcard; choose another name")


def _plain(value):
    """``value`` in Python's own types: numpy scalars and arrays (np.int64(4096), np.float32(0.02))
    as int, float, bool, str and lists, tuples as lists, so that a dict built in Python validates
    as its YAML file would."""
    if isinstance(value, dict):
        return {_plain(key): _plain(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(item) for item in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, np.generic):
        return _plain(value.item())
    if isinstance(value, int) and value.bit_length() > _LONGEST_INTEGER_BITS:
        try:
            return _OversizedInteger(len(str(abs(value))))
        except ValueError:  # beyond Python's integer-string limit
            return _OversizedInteger(int(value.bit_length() * math.log10(2)) + 1, about=True)
    return value


def validate_config(config: dict, source: str = "scenario") -> Scenario:
    """Validate a scenario dict (schema, then physics and design) and build a :class:`Scenario`.

    Numpy scalars and arrays are taken as the Python numbers and lists they hold.
    """
    if not isinstance(config, dict):
        raise ScenarioError(f"{source}: a scenario is a mapping of fields, got {type(config).__name__}")
    try:
        config = _plain(config)
    except RecursionError:
        raise ScenarioError(f"{source}: not a scenario: its lists or mappings are nested too deeply") from None
    schema = scenario_schema()
    errors = sorted(_StrictValidator(schema).iter_errors(config), key=lambda e: [str(p) for p in e.absolute_path])
    if errors:
        best = jsonschema.exceptions.best_match(errors)
        message = _schema_message(best, schema, config)
        if list(best.absolute_path) == ["shards"]:
            message += " (or auto)"
        raise ScenarioError(f"{source}: {message}")
    _check_name(config["name"], source)
    config = copy.deepcopy(config)
    config.setdefault("shards", "auto")
    config.setdefault("design", "random")
    config["analysis"] = {**DEFAULT_ANALYSIS, **config.get("analysis", {})}
    for key in ("nu_bands", "damping_bands"):
        edges = config["analysis"][key]
        if any(b <= a for a, b in zip(edges, edges[1:])):
            raise ScenarioError(f"{source}: analysis.{key} must be strictly increasing")

    spectrum = "nu_grid" in config
    present = {f"{group}.{key}" for group in ("boom", "window") for key in config.get(group, {})}
    sections = {group: config.get(group, {}) for group in ("boom", "window")}
    if "flight" in config:
        sections["flight"] = _check_flight(config, present, spectrum, source)
        present |= {"boom.positive_duration_s"}
    panes = _check_breakage(config, present, spectrum, source)
    if panes:
        present.add("window.frequency_hz")  # from the panes when not given
    if spectrum:
        extra = [f for f in POPULATION_ONLY if f in present]
        if extra:
            raise ScenarioError(f"{source}: {extra[0]}: not used with nu_grid (spectrum mode samples nu on the grid)")
        grid = config["nu_grid"]
        if not grid["stop"] > grid["start"]:
            raise ScenarioError(f"{source}: nu_grid.stop must be greater than nu_grid.start")
        make = np.geomspace if grid.get("spacing", "linear") == "log" else np.linspace
        nu_grid = make(grid["start"], grid["stop"], grid["num"])
    else:
        missing = [f for f in POPULATION_ONLY if f not in present]
        if missing:
            raise ScenarioError(
                f"{source}: {missing[0]} is required (population mode), or give nu_grid for spectrum mode"
            )
        nu_grid = None

    parameters = {}
    for field in PARAMETER_DOMAINS:
        group, key = field.split(".")
        if key in sections.get(group, {}):
            try:
                parameters[field] = _parameter(field, sections[group][key])
            except ScenarioError as exc:
                raise ScenarioError(f"{source}: {_flight_name(exc)}") from None
        elif field in DEFAULTS:
            default = DEFAULTS[field]
            parameters[field] = Parameter(field, default, None, (0.0, 1.0), 1.0, {"value": default})
    for field in ("boom.overpressure_pa", "boom.overpressure_psf"):
        if field in parameters:
            try:
                _check_overpressure_median(parameters[field])
            except ScenarioError as exc:
                raise ScenarioError(f"{source}: {exc}") from None
    if panes and "window.frequency_hz" not in config["window"]:
        parameters.setdefault("window.frequency_factor",
                              Parameter("window.frequency_factor", 1.0, None, (0.0, 1.0), 1.0, {"value": 1.0}))

    if config["design"] == "sobol" and config["samples"] & (config["samples"] - 1):
        raise ScenarioError(
            f"{source}: samples = {config['samples']} must be a power of two for design: sobol "
            f"(nearest: {2 ** int(np.round(np.log2(config['samples'])))})"
        )
    _check_replicates(config, source)
    if config["shards"] != "auto" and config["shards"] > config["samples"]:
        raise ScenarioError(f"{source}: shards = {config['shards']} exceeds samples = {config['samples']}")
    if "flight" in config:
        _check_flight_ranges(parameters, config["flight"]["aircraft"].get("class"), panes, source)
    elif not spectrum:
        _check_nu_range(parameters, panes, source)
    if "sensitivity" in config["analysis"]:
        sensitivity = config["analysis"]["sensitivity"]
        sensitivity.setdefault("bootstrap", 200)
        if sensitivity["n"] & (sensitivity["n"] - 1):
            raise ScenarioError(f"{source}: analysis.sensitivity.n = {sensitivity['n']} is not a power of two "
                                f"(nearest: {2 ** int(np.round(np.log2(sensitivity['n'])))})")
        if spectrum:
            raise ScenarioError(f"{source}: analysis.sensitivity: population mode only (spectrum mode has no "
                                f"sampled nu to attribute)")
        if not any(p.sampled or p.probability < 1 for p in parameters.values()) and len(panes) < 2:
            raise ScenarioError(f"{source}: analysis.sensitivity: every input is a constant; there is nothing "
                                f"to attribute the variance to")
    if panes and config["glass"]["load_duration"] == "equivalent" and not parameters["window.damping"].attainable()[0] >= 1e-3:
        raise ScenarioError(f"{source}: glass.load_duration = 'equivalent' needs window.damping >= 0.001 everywhere "
                            f"(the static-fatigue-equivalent duration of undamped ringing is infinite, and below "
                            f"0.001 the free decay outlasts any boom's period by far); bound the damping")
    try:
        load_envelope(config["envelope"])
        envelope_sha256 = hashlib.sha256(Path(config["envelope"]).read_bytes()).hexdigest()
    except (EnvelopeError, OSError) as exc:
        raise ScenarioError(f"{source}: envelope: {exc}") from None
    return Scenario(config, parameters, "spectrum" if spectrum else "population", nu_grid, source, envelope_sha256,
                    panes)


#: Default replicates of the randomised QMC designs (lhs, sobol); random takes 1.
DEFAULT_REPLICATES = 16
#: Fewest samples a replicate may have.
MIN_PER_REPLICATE = 8
#: Design version: 2 is the replicate design (analysis.replicates); replicates 1 is version 1's design.
DESIGN_VERSION = 2


def _check_replicates(config, source):
    """Fill in analysis.replicates and check that the samples split into whole replicates."""
    analysis = config["analysis"]
    given = "replicates" in analysis
    analysis.setdefault("replicates", 1 if config["design"] == "random" else DEFAULT_REPLICATES)
    r, n = analysis["replicates"], config["samples"]
    where = f"analysis.replicates = {r}" + ("" if given else " (the default for design: " + config["design"] + ")")
    if n % r:
        raise ScenarioError(f"{source}: {where} does not divide samples = {n}; give a divisor of samples "
                            f"(1 keeps a single design)")
    if r > 1 and n // r < MIN_PER_REPLICATE:
        # (a single design, r = 1, has no replicate interval to need them: one sample is a study)
        raise ScenarioError(f"{source}: {where} leaves {n // r} samples per replicate; at least {MIN_PER_REPLICATE} "
                            f"are needed for the interval over replicates (fewer replicates, or more samples; "
                            f"replicates: 1 takes any number)")
    # (design: sobol has samples a power of two, so a divisor leaves a power of two per replicate)


#: Defaults of the breakage analysis keys (added only to scenarios with glass, so that the hash
#: and the tables of every other scenario stay as they were).
BREAKAGE_ANALYSIS = {
    "fragility": {"start_psf": 0.25, "stop_psf": 100.0, "num": 60, "at_psf": [1.0, 2.0, 5.0, 10.0, 20.0]},
    "overpressure_bands_psf": [0.0, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 1e9],
    "campaign_design": {"panes": 1024, "booms": 256, "bootstrap": 400},
    "min_effective_samples": 100,
}


def _flight_name(exc) -> str:
    """A parameter message with the aircraft's fields named as written (flight.aircraft.length_m)."""
    text = str(exc)
    for key in ("length_m", "weight_n", "weight_kg", "shape_factor"):
        text = text.replace(f"flight.{key}", f"flight.aircraft.{key}")
    return text


def _check_flight(config, present, spectrum, source) -> dict:
    """Check ``flight:`` against the rest of the scenario; its inputs as one flat section, defaults filled in."""
    flight = config["flight"]
    given = [f for f in ("boom.positive_duration_s", "boom.overpressure_pa", "boom.overpressure_psf") if f in present]
    if given:
        raise ScenarioError(f"{source}: {given[0]}: the flight gives the overpressure and the positive-phase "
                            f"duration; give flight: or {given[0]}, not both")
    if spectrum:
        raise ScenarioError(f"{source}: flight: is for population mode (nu_grid samples nu itself)")
    if "campaigns" in config:
        raise ScenarioError(f"{source}: campaigns: not available with flight: yet (a campaign's booms would each need "
                            f"their own flight geometry); run the campaign with boom.overpressure_*")
    aircraft = flight["aircraft"]
    weights = [k for k in ("weight_n", "weight_kg") if k in aircraft]
    if len(weights) != 1:
        raise ScenarioError(f"{source}: flight.aircraft: give weight_n or weight_kg (exactly one)")
    shapes = [k for k in ("class", "shape_factor") if k in aircraft]
    if len(shapes) != 1:
        raise ScenarioError(f"{source}: flight.aircraft: give class or shape_factor (exactly one)")
    flat = {key: value for key, value in flight.items() if key not in ("aircraft", "beyond_chart")}
    flat.update({key: value for key, value in aircraft.items() if key != "class"})
    for field, default in FLIGHT_DEFAULTS.items():
        flat.setdefault(field.split(".")[1], default)
    if flat.get("lateral_offset_m", "carpet") == "carpet":
        flat.pop("lateral_offset_m", None)
        flat["carpet_position"] = {"dist": "uniform", "loc": -1.0, "scale": 2.0}
    config["flight"] = {"beyond_chart": "flag", "lateral_offset_m": "carpet", **flight}
    return flat


def _check_flight_ranges(parameters, aircraft_class, panes, source):
    """Across the values the designs can draw: the aircraft above the ground, level flight off the track,
    a climbing or descending flight inside K_d's chart with a positive effective altitude."""
    from boomrisk.physics.flight import MIN_EFFECTIVE_MACH, chart, effective_mach

    low_altitude, high_altitude = parameters["flight.altitude_m"].attainable()
    high_ground = parameters["flight.ground_elevation_m"].attainable()[1]
    if not low_altitude > high_ground:
        raise ScenarioError(f"{source}: flight.altitude_m reaches {low_altitude:g} m, not above "
                            f"flight.ground_elevation_m (up to {high_ground:g} m)")
    angle = parameters["flight.flight_path_angle_deg"]
    off_track = "flight.carpet_position" in parameters or parameters["flight.lateral_offset_m"].attainable() != (0.0, 0.0)
    if angle.attainable() != (0.0, 0.0) and off_track:
        raise ScenarioError(f"{source}: flight.flight_path_angle_deg: a climbing or descending flight is predicted on "
                            f"the track only (Carlson's on-track geometry); set lateral_offset_m: 0, or level flight")
    mach_lo, mach_hi = parameters["flight.mach"].attainable()
    if mach_lo < MIN_EFFECTIVE_MACH:
        raise ScenarioError(f"{source}: flight.mach reaches {mach_lo:g}; Carlson's "
                            f"charts start at M = 1.2 (below it no part of the carpet is charted)")
    gamma_lo, gamma_hi = angle.attainable()
    if (gamma_lo, gamma_hi) != (0.0, 0.0):
        # The on-track geometry of a climb or descent reads K_d, charted to 28.75 km and from M_e = 1.2.
        distance = chart("kd")
        top_m = 1000.0 * min(distance.top(j) for j in range(distance.curves.size))
        if high_altitude > top_m:
            raise ScenarioError(f"{source}: flight.altitude_m reaches {high_altitude:g} m; a climbing or descending "
                                f"flight (flight_path_angle_deg not 0) needs K_d, charted up to {top_m:g} m")
        # M_e falls as the climb steepens and rises with M: its least value is at the slowest, steepest climb.
        if gamma_hi > 0 and not effective_mach(mach_lo, 0.0, math.radians(gamma_hi)) >= MIN_EFFECTIVE_MACH:
            raise ScenarioError(
                f"{source}: flight.flight_path_angle_deg reaches {gamma_hi:g} deg at flight.mach {mach_lo:g}: the "
                f"boom's effective Mach number is {float(effective_mach(mach_lo, 0.0, math.radians(gamma_hi))):.3g}, "
                f"below the charts' {MIN_EFFECTIVE_MACH:g}; a shallower climb or a faster flight")
        if gamma_lo < 0 and not _least_descent_altitude_ratio(mach_lo, mach_hi, gamma_lo, min(gamma_hi, 0.0)) > 0:
            raise ScenarioError(
                f"{source}: flight.flight_path_angle_deg reaches {gamma_lo:g} deg with flight.mach up to "
                f"{mach_hi:g}: the on-track geometry of so steep and fast a descent gives no positive effective "
                f"altitude h_e = h (cos(gamma) + K_d sin(gamma) / sqrt(M_e^2 - 1)) (with K_d up to its chart's "
                f"{float(np.nanmax(chart('kd').values)):g}); a shallower descent or a slower flight")
    _check_flight_durations(parameters, aircraft_class, panes, source)


def _least_descent_altitude_ratio(mach_lo, mach_hi, gamma_lo, gamma_hi):
    """The least h_e / h = cos(gamma) + K_d sin(gamma) / sqrt(M_e^2 - 1) of descents over the given ranges,
    with K_d at its chart's greatest value (the bound that makes h_e least).

    For a given angle sqrt(M_e^2 - 1) is greatest where tan(-gamma) = 1 / beta and falls away on both
    sides, so its least value over a Mach range is at one of the two ends; the angle is scanned finely.
    """
    from boomrisk.physics.flight import chart, effective_mach

    k_d = float(np.nanmax(chart("kd").values))
    gamma = np.radians(np.unique(np.r_[np.linspace(gamma_lo, gamma_hi, 4097), gamma_lo, gamma_hi]))
    gamma = gamma[gamma < 0]
    least = np.inf
    for mach in (mach_lo, mach_hi):
        with np.errstate(all="ignore"):
            m_e = effective_mach(mach, 0.0, gamma)
            ratio = np.cos(gamma) + k_d * np.sin(gamma) / np.sqrt(m_e * m_e - 1.0)
        least = min(least, float(np.nanmin(np.where(np.isfinite(m_e), ratio, np.cos(gamma)))))
    return least


def _check_flight_durations(parameters, aircraft_class, panes, source):
    """nu = f_d tau' inside the solver's range for every flight the design can draw, through bounds on tau';
    with breakage, the median overpressure inside :data:`OVERPRESSURE_MEDIAN_PSF`, through bounds on dp.

    Carlson's total duration dt = K_t (3.42 / a_v) M (M^2 - 1)^(-3/8) h_e^(1/4) l^(3/4) K_S, times the
    duration scatter, and tau' = (1 + r) dt / (s + 2r): each factor is bounded over the values the design
    can draw (K_t and K_S by their charts, a_v over the altitudes, h_e by the carpet's or the lateral
    offset's reach, or the on-track climb's factor), so the bound holds for every sample.
    """
    from boomrisk.physics import atmosphere
    from boomrisk.physics.flight import (DURATION_CONSTANT, LIFT_RANGE, MIN_EFFECTIVE_MACH, chart,
                                         positive_phase_duration, shape_factor)

    def span(field):
        return np.array(parameters[field].attainable(), dtype=float)

    kt = chart("kt").values
    kt_lo, kt_hi = np.nanmin(kt), np.nanmax(kt)
    z_lo, z_hi = span("flight.altitude_m")
    # a follows T, linear in geopotential altitude within each layer: its extremes are at the ends or layer bases.
    bases = atmosphere.geometric_altitude(atmosphere._BASE_H)
    z = np.r_[z_lo, z_hi, bases[(bases > z_lo) & (bases < z_hi)]]
    sound = atmosphere.speed_of_sound(z)
    mach = span("flight.mach")
    mach_factor = lambda m: m * (m * m - 1.0) ** -0.375  # noqa: E731  (least at M = 2)
    mach_factors = mach_factor(np.r_[mach, 2.0] if mach[0] < 2.0 < mach[1] else mach)
    ground_lo, ground_hi = span("flight.ground_elevation_m")
    h_lo, h_hi = z_lo - ground_hi, z_hi - ground_lo
    gamma = np.radians(span("flight.flight_path_angle_deg"))
    with np.errstate(over="ignore"):
        if gamma.any():  # on the track: h_e = h (cos(gamma) + K_d sin(gamma) / sqrt(M_e^2 - 1)), M_e >= 1.2
            k_d = float(np.nanmax(chart("kd").values))
            ratio_hi = 1.0 + k_d / math.sqrt(MIN_EFFECTIVE_MACH**2 - 1.0)
            ratio_lo = min(math.cos(max(abs(gamma[0]), abs(gamma[1]))),
                           _least_descent_altitude_ratio(*mach, math.degrees(min(gamma[0], 0.0)), 0.0)
                           if gamma[0] < 0 else 1.0)
            reach_lo, reach_hi = h_lo * ratio_lo, h_hi * ratio_hi
        else:
            if "flight.carpet_position" in parameters:  # the chart-valid half-width: tan(theta) below this
                cos2 = (MIN_EFFECTIVE_MACH**2 - 1.0) / MIN_EFFECTIVE_MACH**2
                offset = h_hi * math.sqrt(1.0 / cos2 - 1.0)
            else:
                offset = float(np.max(np.abs(span("flight.lateral_offset_m"))))
            reach_lo, reach_hi = h_lo, float(np.hypot(h_hi, offset))
        if aircraft_class is None:
            k_s = span("flight.shape_factor")
        else:
            lifts = np.r_[LIFT_RANGE[0], chart("ks").x, LIFT_RANGE[1]]
            k_s = shape_factor(lifts[(lifts >= LIFT_RANGE[0]) & (lifts <= LIFT_RANGE[1])], aircraft_class)[0]
        length = span("flight.length_m")
        scatter = span("flight.duration_scatter")
        s, r = span("boom.s"), span("boom.r")
        phase = positive_phase_duration(1.0, *np.meshgrid(s, r))  # tau' / dt at the corners
        tau_lo = (phase.min() * kt_lo * DURATION_CONSTANT / sound.max() * mach_factors.min() * reach_lo**0.25
                  * length[0]**0.75 * np.min(k_s) * scatter[0])
        tau_hi = (phase.max() * kt_hi * DURATION_CONSTANT / sound.min() * mach_factors.max() * reach_hi**0.25
                  * length[1]**0.75 * np.max(k_s) * scatter[1])
    _check_nu_range(parameters, panes, source, (float(tau_lo), float(tau_hi)),
                    "the flight's positive-phase duration (bounded over the flight inputs the design can draw)",
                    "on the flight's length, shape factor, duration scatter or lateral offset, or the frequency")
    if not panes:
        return
    # With breakage the overpressure is integrated in ln p about its median, the median heard boom's
    # times the scatter's (see _check_overpressure_median): dp = K_p K_R sqrt(p_v p_g) (M^2 - 1)^(1/8)
    # h_e^(-3/4) l^(3/4) K_S, bounded factor by factor as tau' (the pressures fall with altitude).
    from boomrisk.physics.glass import PSF

    kp = chart("kp").values
    p_v = atmosphere.pressure(np.array([z_lo, z_hi]))
    p_g = atmosphere.pressure(np.array([ground_lo, ground_hi]))
    reflection = span("flight.reflection_factor")
    beta_factor = (mach * mach - 1.0) ** 0.125
    with np.errstate(over="ignore", under="ignore", divide="ignore"):
        dp_lo = (np.nanmin(kp) * reflection[0] * math.sqrt(p_v[1] * p_g[1]) * beta_factor[0] * reach_hi**-0.75
                 * length[0]**0.75 * np.min(k_s))
        dp_hi = (np.nanmax(kp) * reflection[1] * math.sqrt(p_v[0] * p_g[0]) * beta_factor[1] * reach_lo**-0.75
                 * length[1]**0.75 * np.max(k_s))
    median = float(parameters["flight.overpressure_scatter"].ppf(np.array([0.5]))[0])
    low, high = OVERPRESSURE_MEDIAN_PSF
    reach = [v for v in (median * dp_lo / PSF, median * dp_hi / PSF) if not low <= v <= high]
    if reach:
        raise ScenarioError(
            f"{source}: the flight's median overpressure can reach {reach[0]:.3g} psf (its nominal boom, bounded over "
            f"the flight inputs the design can draw, times the median of flight.overpressure_scatter), outside "
            f"[{low:g}, {high:g}] psf (breakage is integrated in ln p about it); bound the flight's inputs or the "
            f"scatter")


#: The long side of a pane may be at most this many times the short one.
MAX_PANE_ASPECT = 20.0


def _check_unique_names(names, where, what, source):
    """Refuse a name given to two entries of one list, naming both (e.g. campaigns.0.regions.1.name)."""
    for index, name in enumerate(names):
        if name in names[:index]:
            raise ScenarioError(f"{source}: {where}.{index}.name = {name!r} is also the name of "
                                f"{where}.{names.index(name)}; the {what} need names of their own")


def _check_breakage(config, present, spectrum, source) -> tuple:
    """Check glass, overpressure, frequency_factor and campaigns together; the pane classes, or ()."""
    from boomrisk.physics.breakage import pane_class

    pressures = [f for f in ("boom.overpressure_pa", "boom.overpressure_psf") if f in present]
    glass_section = config.get("glass")
    if len(pressures) == 2:
        raise ScenarioError(f"{source}: give boom.overpressure_pa or boom.overpressure_psf, not both")
    if glass_section is None:
        if pressures:
            raise ScenarioError(f"{source}: {pressures[0]} needs a glass: section (the panes it breaks)")
        for key in ("window.frequency_factor",):
            if key in present:
                raise ScenarioError(f"{source}: {key} scales the panes' plate frequency: it needs glass:")
        if "campaigns" in config:
            raise ScenarioError(f"{source}: campaigns: need a glass: section and an overpressure")
        return ()
    if spectrum:
        raise ScenarioError(f"{source}: glass: is for population mode (each sample one boom on one pane); "
                            f"spectrum mode (nu_grid) has no windows to break")
    if not pressures and "flight" not in config:
        raise ScenarioError(f"{source}: glass: needs boom.overpressure_pa or boom.overpressure_psf, or a flight:")
    if "window.frequency_hz" in present and "window.frequency_factor" in present:
        raise ScenarioError(f"{source}: window.frequency_factor scales the panes' plate frequency; with "
                            f"window.frequency_hz given it has no effect: give one of the two")
    _check_unique_names([p["name"] for p in glass_section["panes"]], "glass.panes", "pane classes", source)
    for k, spec in enumerate(glass_section["panes"]):
        long_side, short_side = max(spec["width_m"], spec["height_m"]), min(spec["width_m"], spec["height_m"])
        if long_side > MAX_PANE_ASPECT * short_side:
            raise ScenarioError(f"{source}: glass.panes.{k} ({spec['name']}): {spec['width_m']:g} m x "
                                f"{spec['height_m']:g} m: the long side may be at most {MAX_PANE_ASPECT:g} times the "
                                f"short one (the plate solve's grid grows with the ratio: a minute at 10 on 2 cores)")
    total = math.fsum(p["share"] for p in glass_section["panes"])
    if abs(total - 1.0) > 1e-9:
        raise ScenarioError(f"{source}: glass.panes: the shares sum to {total!r}; they must sum to 1 (within 1e-9)")
    panes = []
    for k, spec in enumerate(glass_section["panes"]):
        try:
            panes.append(pane_class(spec, dynamic_stress=glass_section.get("dynamic_stress", True)))
        except (ValueError, ArithmeticError) as exc:
            raise ScenarioError(f"{source}: glass.panes.{k} ({spec['name']}): {exc}") from None
    config["glass"] = {"load_duration": "positive_phase", "dynamic_stress": True, **glass_section}
    config["analysis"] = {**{k: copy.deepcopy(v) for k, v in BREAKAGE_ANALYSIS.items()}, **config["analysis"]}
    analysis = config["analysis"]
    analysis["fragility"] = {**BREAKAGE_ANALYSIS["fragility"], **analysis["fragility"]}
    analysis["campaign_design"] = {**BREAKAGE_ANALYSIS["campaign_design"], **analysis["campaign_design"]}
    fragility = analysis["fragility"]
    if not fragility["stop_psf"] > fragility["start_psf"]:
        raise ScenarioError(f"{source}: analysis.fragility.stop_psf must be greater than start_psf")
    edges = analysis["overpressure_bands_psf"]
    if any(b <= a for a, b in zip(edges, edges[1:])):
        raise ScenarioError(f"{source}: analysis.overpressure_bands_psf must be strictly increasing")
    design = analysis["campaign_design"]
    if config.get("design") == "sobol":
        for key in ("panes", "booms"):
            if design[key] & (design[key] - 1):
                raise ScenarioError(f"{source}: analysis.campaign_design.{key} = {design[key]} must be a power of two "
                                    f"for design: sobol")
    _check_unique_names([c["name"] for c in config.get("campaigns", [])], "campaigns", "campaigns", source)
    for c, campaign in enumerate(config.get("campaigns", [])):
        _check_unique_names([region["name"] for region in campaign["regions"]], f"campaigns.{c}.regions",
                            "regions of a campaign", source)
        for r, region in enumerate(campaign["regions"]):
            if "facade_factor" in region:
                try:
                    _parameter("region.facade_factor", region["facade_factor"])
                except ScenarioError as exc:
                    raise ScenarioError(f"{source}: campaigns.{c}.regions.{r}.{str(exc).removeprefix('region.')}") \
                        from None
            base = config.get("boom", {}).get(pressures[0].split(".")[1]) if pressures else None
            spread = [isinstance(spec, dict) and "dist" in spec for spec in
                      (next((phase[key] for key in ("overpressure_pa", "overpressure_psf") if key in phase), base)
                       for phase in region["phases"])]
            if any(spread) != all(spread):
                raise ScenarioError(f"{source}: campaigns.{c}.regions.{r}.phases: give every phase a distributed "
                                    f"overpressure or none (a mix of fixed and distributed phases is not integrated)")
            for k, phase in enumerate(region["phases"]):
                where = f"campaigns.{c}.regions.{r}.phases.{k}"
                given = [key for key in ("overpressure_scale", "overpressure_pa", "overpressure_psf") if key in phase]
                if len(given) > 1:
                    raise ScenarioError(f"{source}: {where}: give one of overpressure_scale, overpressure_pa, "
                                        f"overpressure_psf (got {', '.join(given)})")
                try:
                    for key in ("overpressure_pa", "overpressure_psf"):
                        if key in phase:
                            _check_overpressure_median(_parameter(f"boom.{key}", phase[key]))
                    if "overpressure_scale" in phase and pressures:
                        _check_overpressure_median(_parameter(pressures[0], config["boom"][pressures[0].split(".")[1]]),
                                                   phase["overpressure_scale"])
                except ScenarioError as exc:
                    raise ScenarioError(f"{source}: {where}: {exc}") from None
    return tuple(panes)


#: The medians an overpressure may have, psf (as the fragility grid's overpressures): the risk tables
#: of breakage are tabulated in ln p from the grid to the median at steps of 0.05, so a median of
#: 1e-300 Pa would ask for some 14,000 rows a class (and hours); a boom beyond 1e5 psf (48 bar) is none.
OVERPRESSURE_MEDIAN_PSF = (1e-4, 1e5)


def _check_overpressure_median(parameter, scale=1.0):
    """Refuse an overpressure (times ``scale``, a campaign phase's) whose median is not in
    :data:`OVERPRESSURE_MEDIAN_PSF`.

    Every breakage estimate integrates the overpressure out in ln p about its median (the nominal
    fragility curves scale its law by the median, the campaigns read it in ln p), so a zero median
    has no scale to work in; and a boom of 0 Pa breaks no pane (P_b = 0, nothing to estimate).
    """
    from boomrisk.physics.glass import PSF

    median = float(parameter.ppf(np.array([0.5]))[0])
    in_pa = parameter.field.endswith("_pa")
    psf = median * scale / PSF if in_pa else median * scale
    low, high = OVERPRESSURE_MEDIAN_PSF
    if not low <= psf <= high:
        edges = f"[{low * PSF:.4g}, {high * PSF:.4g}] Pa" if in_pa else f"[{low:g}, {high:g}] psf"
        what = (f"{parameter.field}.value = {_short_number(median)}" if not parameter.sampled else
                f"{parameter.field}: {parameter.spec['dist']} has median {median:g}")
        if scale != 1.0:
            what = f"overpressure_scale = {_short_number(scale)} times {what}"
        raise ScenarioError(f"{what}; the overpressure's median must lie in {edges} (breakage is integrated in "
                            f"ln p about it; a boom of 0 breaks no pane)")


def _check_nu_range(parameters, panes, source, durations=None, duration_name="boom.positive_duration_s",
                    advice="on either"):
    """nu = f_n sqrt(1 - delta^2) tau' over the values the design can draw stays inside the solver's range.

    ``durations``: the least and greatest tau' (s), when they are not boom.positive_duration_s's (a flight).
    """
    low, high = PARAMETER_RANGES["nu"][:2]
    if "window.frequency_hz" in parameters:
        f_lo, f_hi = parameters["window.frequency_hz"].attainable()
    else:
        k_lo, k_hi = parameters["window.frequency_factor"].attainable()
        f_lo, f_hi = min(p.frequency_hz for p in panes) * k_lo, max(p.frequency_hz for p in panes) * k_hi
    t_lo, t_hi = durations or parameters["boom.positive_duration_s"].attainable()
    d_hi = parameters["window.damping"].attainable()[1]
    nu_hi, nu_lo = f_hi * t_hi, f_lo * np.sqrt(1.0 - d_hi**2) * t_lo
    if not nu_hi <= high or not nu_lo > low:
        raise ScenarioError(
            f"{source}: the window frequency x {duration_name} reaches nu = "
            f"{nu_hi if not nu_hi <= high else nu_lo:g}, outside the solver's range (0, {high:g}]; "
            f"add or narrow 'bounds' {advice}")


_MERGE_TAG = "tag:yaml.org,2002:merge"

#: YAML 1.2's floats that YAML 1.1 (PyYAML) reads as text: an exponent without a decimal point
#: (``2e-2``) or without a sign (``1.5e3``). Only numbers with an exponent: the 1.1 rules already
#: read ``0.02``, ``.5`` and ``5.``, and an integer (``4096``) stays an integer.
_EXPONENT_FLOAT = re.compile(r"^[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)[eE][-+]?[0-9]+$")


class _OversizedInteger:
    """An integer far beyond any field (a YAML literal too long for Python to convert, or an int of
    over :data:`_LONGEST_INTEGER_BITS` bits from Python); validation refuses it by field, and no
    message writes it out (Python refuses to, beyond 4300 digits)."""

    def __init__(self, digits: int, about: bool = False):
        self.digits = digits
        self.about = about


#: Integers longer than this are taken as :class:`_OversizedInteger` (about 1233 digits).
_LONGEST_INTEGER_BITS = 4096


class _ScenarioLoader(yaml.SafeLoader):
    """YAML's safe loader for scenario files.

    * a key given twice in one mapping is refused (YAML would keep the last silently); merge keys
      (``<<: *defaults``) work, and a key written beside a merge overrides the merged one, as YAML says;
    * YAML 1.2 floats with an exponent (``2e-2``, ``1e-1``, ``1.5e3``) are numbers, not text; this
      also reads back the canonical ``scenario.json``, where JSON writes 0.00001 as ``1e-05``;
    * an integer too long to convert becomes :class:`_OversizedInteger`, refused by field.
    """

    def construct_document(self, node):
        self._refuse_repeated_keys(node)
        return super().construct_document(node)

    def _refuse_repeated_keys(self, root):
        """Walk every mapping once (aliases and recursive anchors included), before anything is built."""
        stack, visited = [root], set()
        while stack:
            node = stack.pop()
            if id(node) in visited:
                continue
            visited.add(id(node))
            if isinstance(node, yaml.SequenceNode):
                stack.extend(node.value)
            elif isinstance(node, yaml.MappingNode):
                seen = set()
                for key_node, value_node in node.value:
                    stack.append(value_node)
                    if key_node.tag == _MERGE_TAG:
                        continue  # the merged mapping's keys are checked in it; here they may be overridden
                    if not isinstance(key_node, yaml.ScalarNode):
                        continue  # the constructor refuses an unhashable key itself
                    key = self.construct_object(key_node)
                    if key in seen:
                        raise yaml.constructor.ConstructorError(
                            None, None, f"key {key!r} appears twice in one mapping", key_node.start_mark)
                    seen.add(key)

    def flatten_mapping(self, node):
        """Resolve merge keys with YAML's precedence: a key written in the mapping, then the merged
        mappings in order (each as it resolves itself, its own merges included).

        PyYAML's own flattening keeps the first pair of each key in the merged list, which gives
        a merged mapping's overridden value instead of its override (``{<<: *base}`` where base is
        ``{<<: *defaults, damping: 0.03}`` gets the defaults' damping).
        """
        merged, written = [], []
        flattening = self.__dict__.setdefault("_flattening", set())
        if id(node) in flattening:
            raise yaml.constructor.ConstructorError(None, None, "a mapping merges itself (<<: through its own "
                                                    "anchor)", node.start_mark)
        flattening.add(id(node))
        for key_node, value_node in node.value:
            if key_node.tag != _MERGE_TAG:
                if key_node.tag == "tag:yaml.org,2002:value":
                    key_node.tag = "tag:yaml.org,2002:str"
                written.append((key_node, value_node))
                continue
            sources = value_node.value if isinstance(value_node, yaml.SequenceNode) else [value_node]
            for source in sources:
                if not isinstance(source, yaml.MappingNode):
                    raise yaml.constructor.ConstructorError(
                        "while constructing a mapping", node.start_mark,
                        f"expected a mapping or list of mappings for merging, but found {source.id}",
                        source.start_mark)
                self.flatten_mapping(source)
                merged.append(source.value)
        # Built in order, a later pair overriding an earlier one: the last merged mapping first.
        pairs = [pair for source in reversed(merged) for pair in source] + written
        last = {}
        for index, (key_node, _) in enumerate(pairs):
            if isinstance(key_node, yaml.ScalarNode):
                last[self.construct_object(key_node)] = index
        node.value = [pair for index, pair in enumerate(pairs)
                      if not isinstance(pair[0], yaml.ScalarNode) or last[self.construct_object(pair[0])] == index]
        flattening.discard(id(node))

    def construct_yaml_int(self, node):
        text = self.construct_scalar(node).replace("_", "").lstrip("+-")
        if ":" in text or (len(text) > 1 and text[0] == "0" and text[1] not in "xXbB"):
            meaning, advice = (("base 60", "write the number in decimal digits, or quote it if it is text")
                               if ":" in text else ("octal", "write the number without a leading 0"))
            raise yaml.constructor.ConstructorError(
                None, None, f"{self.construct_scalar(node)} is an integer in {meaning} to YAML 1.1 "
                f"({super().construct_yaml_int(node)}) but not to YAML 1.2; {advice}", node.start_mark)
        try:
            return super().construct_yaml_int(node)
        except ValueError:  # longer than Python's integer-string limit
            return _OversizedInteger(len(text))


_ScenarioLoader.add_constructor("tag:yaml.org,2002:int", _ScenarioLoader.construct_yaml_int)
_ScenarioLoader.add_implicit_resolver("tag:yaml.org,2002:float", _EXPONENT_FLOAT, list("-+0123456789."))


def load_scenario(path) -> Scenario:
    """Read a scenario YAML (or JSON) file and validate it (see :func:`validate_config`)."""
    path = Path(path)
    if not path.is_file():
        raise ScenarioError(f"scenario file not found: {path}")
    try:
        config = yaml.load(path.read_text(), Loader=_ScenarioLoader)  # noqa: S506 (a safe loader)
    except yaml.YAMLError as exc:
        raise ScenarioError(f"{path}: not valid YAML: {' '.join(str(exc).split())}") from None
    except UnicodeDecodeError:
        raise ScenarioError(f"{path}: not a text file (YAML expected)") from None
    except RecursionError:
        raise ScenarioError(f"{path}: not a scenario: its lists or mappings are nested too deeply to read") from None
    if isinstance(config, dict) and "boomrisk_scenario" in config:  # a canonical results/<name>/scenario.json
        scenario = validate_config(config["boomrisk_scenario"], source=str(config.get("source", path)))
        if scenario.envelope_sha256 != config.get("envelope_sha256"):
            raise ScenarioError(f"{path}: the envelope {scenario.config['envelope']} changed after this file was "
                                f"written; run the workflow again to refresh it")
        return scenario
    return validate_config(config, source=str(path))
