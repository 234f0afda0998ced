"""The field records file (``config/field/records.yaml``): campaigns with their booms, exposure, counts and the
source and label of every number, and the priors of the calibration's parameters. Read strictly: a number with
no source, a negative or fractional count, a paid count above its claims, an unknown role or key, and a prior
with no support are refused in one line naming the record and the key (docs/user-guide/calibration.md)."""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass
from pathlib import Path

import yaml

from boomrisk.calibration.priors import Prior, parse_prior

__all__ = ["FieldRecords", "Record", "Region", "Phase", "Quantity", "load_records", "ROLES", "COUNT_LABELS",
           "GLOBAL_PARAMETERS", "LABELS"]

ROLES = ("calibration", "validation", "check")
LABELS = ("stated", "derived", "uncertain")
#: What a record may count. Claims are of every kind of damage; glass claims and broken panes of glass only.
COUNT_LABELS = ("claims", "paid claims", "glass claims", "paid glass claims", "broken panes")
#: Each count label's ceiling among the record's other counts: a paid count is at most its claims.
COUNT_CEILINGS = {"paid claims": "claims", "glass claims": "claims", "paid glass claims": "glass claims"}
#: The parameters every calibration has, with their domains (the record-level ones are named
#: ``<record>.<key>`` or ``<record>.<region>.<key>``).
GLOBAL_PARAMETERS = {
    "weak_share": (0.0, 1.0),
    "weak_median": (0.0, 1.0),
    "weak_spread": (0.0, math.inf),
    "reporting": (0.0, 1.0),
    "spurious_rate": (0.0, math.inf),
    "genuine_paid": (0.0, 1.0),
    "spurious_paid": (0.0, 1.0),
    "glass_share": (0.0, 1.0),
    "glass_paid_share": (0.0, 1.0),
    "panes_per_person": (0.0, math.inf),
}
_DOMAINS = {"median_psf": (0.0, math.inf), "exposure_share": (0.0, 1.0), "people": (0.0, math.inf),
            "panes_per_building": (0.0, math.inf), "buildings": (0.0, math.inf), "booms": (0.0, math.inf),
            "spread_ln": (0.0, math.inf)}
_RECORD_KEYS = {"name", "role", "description", "physics", "overpressure", "exposure_share", "regions", "counts",
                "region_counts", "note", "windows", "below_prediction", "mean_ratio"}
_REGION_KEYS = {"name", "booms", "people", "buildings", "panes_per_building", "phases"}


@dataclass(frozen=True)
class Quantity:
    """A number of a record: a stated ``value``, or a ``prior`` where none is stated; its label and source."""

    value: float | None
    prior: Prior | None
    label: str
    source: str


@dataclass(frozen=True)
class Phase:
    """Booms at one level: how many, and their median overpressure (None: the record's)."""

    booms: int
    median_psf: Quantity | None


@dataclass(frozen=True)
class Region:
    """Where a record's booms fell: its phases and its exposure (people, or buildings and panes per building)."""

    name: str
    phases: tuple
    people: Quantity | None
    buildings: Quantity | None
    panes_per_building: Quantity | None

    @property
    def booms(self) -> int:
        """All the region's booms."""
        return sum(p.booms for p in self.phases)


@dataclass(frozen=True)
class Record:
    """One field record (its keys as in the file; ``counts`` and ``region_counts`` map labels to counts)."""

    name: str
    role: str
    description: str
    physics: Path | None
    median_psf: Quantity | None
    spread_ln: Quantity | None
    exposure_share: Quantity | None
    regions: tuple
    counts: dict
    region_counts: dict
    check: dict

    @property
    def observed(self) -> dict:
        """Every count of the record by label, those by region labelled ``<region>: <count>``."""
        out = dict(self.counts)
        for region, counts in self.region_counts.items():
            out.update({f"{region}: {k}": v for k, v in counts.items()})
        return out


@dataclass(frozen=True)
class FieldRecords:
    """A read records file: its records, the priors of the global parameters, and the file's hash."""

    path: Path
    name: str
    priors: dict
    records: tuple
    sha256: str
    seed: int
    sampler: dict

    def by_role(self, *roles) -> tuple:
        """The records of the given roles, in file order."""
        return tuple(r for r in self.records if r.role in roles)

    def record(self, name) -> Record:
        """The record called ``name``."""
        return next(r for r in self.records if r.name == name)


class _Reader:
    def __init__(self, path):
        self.path = path

    def fail(self, where, message):
        raise ValueError(f"{self.path}: {where}: {message}")

    def quantity(self, spec, where, key, count=False) -> Quantity:
        if not isinstance(spec, dict):
            self.fail(where, f"{key} = {spec!r}: write it as {{value: ..., label: ..., source: ...}} or with a prior")
        unknown = sorted(set(spec) - {"value", "prior", "label", "source"})
        if unknown:
            self.fail(where, f"{key}: unknown key {unknown[0]!r} (allowed: value or prior, label, source)")
        if not spec.get("source"):
            self.fail(where, f"{key}: no source (every number names its original source)")
        label = spec.get("label")
        if label not in LABELS:
            self.fail(where, f"{key}.label = {label!r}; allowed: {', '.join(LABELS)}")
        if ("value" in spec) == ("prior" in spec):
            self.fail(where, f"{key}: give a value or a prior (one of them)")
        domain = _DOMAINS.get(key.split(".")[-1], (0.0, math.inf))
        if "prior" in spec:
            if count:
                self.fail(where, f"{key}: a count is a stated number, not a prior")
            if label != "uncertain":
                self.fail(where, f"{key}: a prior is an assumption; its label is uncertain, not {label}")
            return Quantity(None, parse_prior(key, spec["prior"], domain, f"{self.path}: {where}, {key}.prior"), label,
                            spec["source"])
        value = spec["value"]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            self.fail(where, f"{key}.value = {value!r}: a finite number is needed")
        if count and (value < 0 or value != int(value)):
            self.fail(where, f"{key}.value = {value!r}: a count is a whole number >= 0")
        low, high = domain
        if not (low <= value <= high) or (value == 0 and key.split(".")[-1] in ("people", "panes_per_building",
                                                                                  "median_psf", "buildings")):
            self.fail(where, f"{key}.value = {value!r} is outside the allowed range [{low:g}, {high:g}]")
        return Quantity(float(value), None, label, spec["source"])

    def counts(self, spec, where) -> dict:
        if not isinstance(spec, dict) or not spec:
            self.fail(where, f"counts = {spec!r}: a mapping of {', '.join(COUNT_LABELS)}")
        out = {}
        for label, number in spec.items():
            if label not in COUNT_LABELS:
                self.fail(where, f"counts: unknown count {label!r}; allowed: {', '.join(COUNT_LABELS)}")
            out[label] = int(self.quantity(number, where, f"counts.{label}", count=True).value)
        for label, ceiling in COUNT_CEILINGS.items():
            if label in out and ceiling in out and out[label] > out[ceiling]:
                self.fail(where, f"counts.{label} = {out[label]} is above counts.{ceiling} = {out[ceiling]}")
        return out

    def region(self, spec, where, record_median) -> Region:
        if not isinstance(spec, dict) or "name" not in spec:
            self.fail(where, "each region is a mapping with a name")
        where = f"{where}, region {spec['name']!r}"
        unknown = sorted(set(spec) - _REGION_KEYS)
        if unknown:
            self.fail(where, f"unknown key {unknown[0]!r}")
        if ("booms" in spec) == ("phases" in spec):
            self.fail(where, "give booms or phases (one of them)")
        phases = []
        if "booms" in spec:
            phases.append(Phase(int(self.quantity(spec["booms"], where, "booms", count=True).value), None))
        else:
            for i, phase in enumerate(spec["phases"]):
                booms = int(self.quantity(phase.get("booms"), where, f"phases[{i}].booms", count=True).value)
                median = (self.quantity(phase["median_psf"], where, f"phases[{i}].median_psf")
                          if "median_psf" in phase else None)
                phases.append(Phase(booms, median))
        if any(p.median_psf is None for p in phases) and record_median is None:
            self.fail(where, "a phase has no median_psf and the record gives no overpressure.median_psf")
        if sum(p.booms for p in phases) == 0:
            self.fail(where, "booms = 0: a region of a record has at least one boom")
        people = self.quantity(spec["people"], where, "people") if "people" in spec else None
        buildings = self.quantity(spec["buildings"], where, "buildings") if "buildings" in spec else None
        per_building = (self.quantity(spec["panes_per_building"], where, "panes_per_building")
                        if "panes_per_building" in spec else None)
        if (people is None) == (buildings is None) or (buildings is None) != (per_building is None):
            self.fail(where, "give people, or buildings with panes_per_building")
        return Region(spec["name"], tuple(phases), people, buildings, per_building)

    def record(self, spec, index) -> Record:
        if not isinstance(spec, dict) or not isinstance(spec.get("name"), str):
            self.fail(f"records[{index}]", "each record is a mapping with a name")
        name = spec["name"]
        where = f"record {name!r}"
        unknown = sorted(set(spec) - _RECORD_KEYS)
        if unknown:
            self.fail(where, f"unknown key {unknown[0]!r}")
        role = spec.get("role")
        if role not in ROLES:
            self.fail(where, f"role = {role!r} is not a role; allowed: {', '.join(ROLES)}")
        if role == "check":
            check = {k: self.quantity(spec[k], where, k, count=k != "mean_ratio").value
                     for k in ("windows", "below_prediction", "mean_ratio") if k in spec}
            if "windows" not in check or "below_prediction" not in check:
                self.fail(where, "a check record gives windows and below_prediction")
            if check["below_prediction"] > check["windows"]:
                self.fail(where, f"below_prediction = {check['below_prediction']:g} is above windows = "
                          f"{check['windows']:g}")
            return Record(name, role, spec.get("description", ""), None, None, None, None, (), {}, {}, check)
        physics = spec.get("physics")
        if not isinstance(physics, str) or not Path(physics).is_file():
            self.fail(where, f"physics = {physics!r}: the scenario file whose booms, windows and panes the "
                      "record's loads come from (a path from the current folder)")
        over = spec.get("overpressure") or {}
        unknown = sorted(set(over) - {"median_psf", "spread_ln"})
        if unknown:
            self.fail(where, f"overpressure: unknown key {unknown[0]!r} (allowed: median_psf, spread_ln)")
        median = self.quantity(over["median_psf"], where, "overpressure.median_psf") if "median_psf" in over else None
        if "spread_ln" not in over:
            self.fail(where, "overpressure.spread_ln: the spread of ln p about the median is needed")
        spread = self.quantity(over["spread_ln"], where, "overpressure.spread_ln")
        if spread.prior is not None:
            self.fail(where, "overpressure.spread_ln: a stated (or assumed) value, not a prior")
        exposure = (self.quantity(spec["exposure_share"], where, "exposure_share")
                    if "exposure_share" in spec else None)
        regions = spec.get("regions")
        if not isinstance(regions, list) or not regions:
            self.fail(where, "regions: a list of at least one region")
        regions = tuple(self.region(r, where, median) for r in regions)
        names = [r.name for r in regions]
        if len(set(names)) != len(names):
            self.fail(where, "two regions have the same name")
        counts = self.counts(spec["counts"], where) if "counts" in spec else {}
        region_counts = {}
        for region_name, value in (spec.get("region_counts") or {}).items():
            if region_name not in names:
                self.fail(where, f"region_counts.{region_name}: no such region (regions: {', '.join(names)})")
            region_counts[region_name] = self.counts(value, f"{where}, region_counts.{region_name}")
        if not counts and not region_counts:
            self.fail(where, "no counts: a record gives counts or region_counts")
        if counts and region_counts:
            self.fail(where, "give counts or region_counts, not both")
        if "broken panes" in counts and any(r.buildings is None for r in regions):
            self.fail(where, "counts.broken panes needs buildings with panes_per_building in every region")
        return Record(name, role, spec.get("description", ""), Path(physics), median, spread, exposure, regions,
                      counts, region_counts, {})


def load_records(path) -> FieldRecords:
    """Read and check a field records file.

    Parameters
    ----------
    path : str or Path
        The YAML file (``config/field/records.yaml``).

    Returns
    -------
    FieldRecords
        Its records in file order, the global parameters' priors, the file's SHA-256 and its seed.

    Raises
    ------
    ValueError
        One line naming the file, the record and the key: a number with no source or label, a negative or
        fractional count, a paid count above its claims, an unknown role or key, a prior with no support or
        with mass outside its parameter's domain, a missing global prior, two records of one name.
    """
    from boomrisk.io import read_text
    from boomrisk.study.yaml_loader import ScenarioLoader

    path = Path(path)
    text = read_text(path, "field records file")
    try:
        data = yaml.load(text, Loader=ScenarioLoader)
    except yaml.YAMLError as exc:
        raise ValueError(f"{path}: not valid YAML: {' '.join(str(exc).split())}") from None
    reader = _Reader(path)
    if not isinstance(data, dict):
        reader.fail("top level", "a mapping with name, priors and records")
    unknown = sorted(set(data) - {"name", "priors", "records", "seed", "sampler"})
    if unknown:
        reader.fail("top level", f"unknown key {unknown[0]!r} (allowed: name, priors, records, seed, sampler)")
    sampler = data.get("sampler") or {}
    if not isinstance(sampler, dict):
        reader.fail("sampler", f"{sampler!r}: a mapping of the sampler's sizes")
    priors_spec = data.get("priors") or {}
    priors = {}
    for key, (low, high) in GLOBAL_PARAMETERS.items():
        if key not in priors_spec:
            reader.fail("priors", f"{key}: no prior (every global parameter has one)")
        spec = priors_spec[key]
        if not isinstance(spec, dict) or not spec.get("reason") or spec.get("label") not in LABELS:
            reader.fail("priors", f"{key}: a prior states its reason and its label ({', '.join(LABELS)})")
        priors[key] = parse_prior(key, spec, (low, high), f"{path}: priors.{key}")
    extra = sorted(set(priors_spec) - set(GLOBAL_PARAMETERS))
    if extra:
        reader.fail("priors", f"unknown parameter {extra[0]!r}; allowed: {', '.join(GLOBAL_PARAMETERS)}")
    specs = data.get("records")
    if not isinstance(specs, list) or not specs:
        reader.fail("records", "a list of at least one record")
    records = tuple(reader.record(spec, i) for i, spec in enumerate(specs))
    names = [r.name for r in records]
    for name in names:
        if names.count(name) > 1:
            reader.fail(f"record {name!r}", "two records have this name")
    if not any(r.role == "calibration" for r in records):
        reader.fail("records", "no record has role calibration")
    seed = data.get("seed", 20261217)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        reader.fail("top level", f"seed = {seed!r}: a whole number >= 0")
    return FieldRecords(path, str(data.get("name", path.stem)), priors, records,
                        hashlib.sha256(text.encode()).hexdigest(), seed, sampler)
