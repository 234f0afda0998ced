"""Scenario files: loading, validation (JSON schema, then physics), provenance hash.

A scenario is one YAML file (see ``config/scenarios/``). Every parameter is a
constant or a scipy.stats continuous distribution; ``bounds`` truncates it and
``probability`` makes an effect (``u``, ``delay``) optional. Validation happens
in full before any job runs, and every message names the field.
"""

from __future__ import annotations

import copy
import hashlib
import json
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import jsonschema
import numpy as np
import yaml
from scipy import stats

from boomrisk._validation import PARAMETER_DEFAULTS, PARAMETER_RANGES
from boomrisk.envelope import EnvelopeError, load_envelope

__all__ = [
    "ScenarioError",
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
}

#: Defaults of the signature parameters a scenario may leave out (delay: no second wave).
DEFAULTS = {f"boom.{k}": v for k, v in PARAMETER_DEFAULTS.items() if k != "damping"}

#: Effects that a ``probability`` may switch off, and their value when absent.
OPTIONAL_EFFECTS = {"boom.u": 0.0, "boom.delay": np.nan}

POPULATION_ONLY = ("boom.positive_duration_s", "window.frequency_hz")


def scenario_schema() -> dict:
    """The JSON schema of scenario files (package data, also used by the workflow)."""
    text = resources.files("boomrisk").joinpath("schemas/scenario.schema.json").read_text()
    return json.loads(text)


def schema_path() -> str:
    """Filesystem path of the scenario schema (for snakemake.utils.validate)."""
    return str(resources.files("boomrisk").joinpath("schemas/scenario.schema.json"))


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
    """

    field: str
    value: float | None
    dist: object | None
    cdf_range: tuple
    probability: float
    spec: dict

    @property
    def sampled(self) -> bool:
        return self.dist is not None

    def ppf(self, uniform):
        """Inverse CDF on the truncated range: x = F^-1(F(lo) + U (F(hi) - F(lo)))."""
        if self.dist is None:
            return np.full(np.shape(uniform), self.value, dtype=float)
        lo, hi = self.cdf_range
        return self.dist.ppf(lo + np.asarray(uniform) * (hi - lo))

    def support(self):
        if self.dist is None:
            return self.value, self.value
        lo, hi = self.cdf_range
        return float(self.dist.ppf(lo)), float(self.dist.ppf(hi))


def _parameter(field, spec) -> Parameter:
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
    interval = f"{'(' if low_open else '['}{low:g}, {high:g}{')' if high_open or high == np.inf else ']'}"

    def inside(x):
        return (x > low if low_open else x >= low) and (x < high if high_open else x <= high)

    if "value" in spec:
        if len(spec) > 1 or bounds is not None:
            extra = sorted(set(spec) - {"value"}) or ["bounds"]
            raise ScenarioError(f"{field}: a constant takes no {extra[0]!r}")
        value = float(spec["value"])
        if not (np.isfinite(value) and inside(value)):
            raise ScenarioError(f"{field}.value = {value:g} is outside the allowed range {interval}")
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
    if spec.get("scale", 1.0) <= 0:
        raise ScenarioError(f"{field}.scale = {spec['scale']:g} must be > 0")
    dist = family(**spec)
    if not np.isfinite(dist.mean()) and not np.isfinite(dist.median()):
        raise ScenarioError(f"{field}: invalid parameters for {name}: {spec}")
    support = dist.support()
    if bounds is None:
        lo_cdf, hi_cdf = 0.0, 1.0
        b_lo, b_hi = support
    else:
        b_lo, b_hi = (float(b) for b in bounds)
        if not b_lo < b_hi:
            raise ScenarioError(f"{field}.bounds: need low < high, got [{b_lo:g}, {b_hi:g}]")
        lo_cdf, hi_cdf = float(dist.cdf(b_lo)), float(dist.cdf(b_hi))
        if not hi_cdf > lo_cdf:
            raise ScenarioError(
                f"{field}.bounds: [{b_lo:g}, {b_hi:g}] holds no probability of {name} "
                f"(support [{support[0]:g}, {support[1]:g}])"
            )
        b_lo, b_hi = max(b_lo, support[0]), min(b_hi, support[1])
    if not (inside(b_lo) or (b_lo == low and low_open and lo_cdf == 0.0 and dist.pdf(low) == 0)) or not inside(b_hi):
        raise ScenarioError(
            f"{field}: {name} takes values in [{b_lo:g}, {b_hi:g}], outside the allowed range {interval}; "
            f"add or narrow 'bounds'"
        )
    return Parameter(field, None, dist, (lo_cdf, hi_cdf), probability, {"dist": name, **spec})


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
    """

    config: dict
    parameters: dict
    mode: str
    nu_grid: np.ndarray | None
    source: str

    @property
    def name(self) -> str:
        return self.config["name"]

    @property
    def samples(self) -> int:
        return self.config["samples"]

    @property
    def shards(self) -> int:
        return self.config["shards"]

    @property
    def seed(self) -> int:
        return self.config["seed"]

    @property
    def design(self) -> str:
        return self.config["design"]

    @property
    def analysis(self) -> dict:
        return self.config["analysis"]

    def science(self) -> dict:
        """The scenario without its run settings (shards): what the results depend on."""
        return {k: v for k, v in self.config.items() if k != "shards"}

    def sha256(self) -> str:
        """Hash of :meth:`science` as canonical JSON; results carry it as provenance."""
        text = json.dumps(self.science(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

    def shard_range(self, shard: int) -> tuple[int, int]:
        """Sample ids [lo, hi) of a shard: contiguous, sizes differing by at most one."""
        if not 0 <= shard < self.shards:
            raise ScenarioError(f"shard = {shard} is outside the allowed range [0, {self.shards - 1}]")
        base, extra = divmod(self.samples, self.shards)
        lo = shard * base + min(shard, extra)
        return lo, lo + base + (1 if shard < extra else 0)

    def envelope(self):
        return load_envelope(self.config["envelope"])


DEFAULT_ANALYSIS = {
    "interval": "wilson",
    "confidence": 0.95,
    "nu_bands": [0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 5.0, 1e9],
    "damping_bands": [0.0, 0.01, 0.02, 0.05, 1.0],
    "min_exceedances": 10,
}


def _schema_message(error) -> str:
    path = ".".join(str(p) for p in error.absolute_path) or "(top level)"
    return f"{path}: {error.message}"


def validate_config(config: dict, source: str = "scenario") -> Scenario:
    """Validate a scenario dict (schema, then physics and design) and build a :class:`Scenario`."""
    if not isinstance(config, dict):
        raise ScenarioError(f"{source}: a scenario is a mapping of fields, got {type(config).__name__}")
    validator = jsonschema.Draft202012Validator(scenario_schema())
    errors = sorted(validator.iter_errors(config), key=lambda e: list(e.absolute_path))
    if errors:
        raise ScenarioError(f"{source}: {_schema_message(errors[0])}")
    config = copy.deepcopy(config)
    config.setdefault("shards", 8)
    config.setdefault("design", "random")
    config["analysis"] = {**DEFAULT_ANALYSIS, **config.get("analysis", {})}
    for key in ("nu_bands", "damping_bands"):
        edges = config["analysis"][key]
        if any(b <= a for a, b in zip(edges, edges[1:])):
            raise ScenarioError(f"{source}: analysis.{key} must be strictly increasing")

    spectrum = "nu_grid" in config
    present = {f"{group}.{key}" for group in ("boom", "window") for key in config.get(group, {})}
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
        if key in config.get(group, {}):
            try:
                parameters[field] = _parameter(field, config[group][key])
            except ScenarioError as exc:
                raise ScenarioError(f"{source}: {exc}") from None
        elif field in DEFAULTS:
            default = DEFAULTS[field]
            parameters[field] = Parameter(field, default, None, (0.0, 1.0), 1.0, {"value": default})

    if config["design"] == "sobol" and config["samples"] & (config["samples"] - 1):
        raise ScenarioError(
            f"{source}: samples = {config['samples']} must be a power of two for design: sobol "
            f"(nearest: {2 ** int(np.round(np.log2(config['samples'])))})"
        )
    if config["shards"] > config["samples"]:
        raise ScenarioError(f"{source}: shards = {config['shards']} exceeds samples = {config['samples']}")
    try:
        load_envelope(config["envelope"])
    except EnvelopeError as exc:
        raise ScenarioError(f"{source}: envelope: {exc}") from None
    return Scenario(config, parameters, "spectrum" if spectrum else "population", nu_grid, source)


def load_scenario(path) -> Scenario:
    """Read a scenario YAML file and validate it (see :func:`validate_config`)."""
    path = Path(path)
    if not path.is_file():
        raise ScenarioError(f"scenario file not found: {path}")
    try:
        config = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ScenarioError(f"{path}: not valid YAML: {exc}") from None
    return validate_config(config, source=str(path))
