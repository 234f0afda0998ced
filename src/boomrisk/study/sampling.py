"""The sample tables of a shard: the designs' uniforms (:mod:`boomrisk.study.designs`) mapped to a study's
inputs, the one mapping used by the study's design, the sensitivity design and the campaigns' nested design.

Each sampled parameter takes one dimension, in the order of
:data:`boomrisk.study.parameter.PARAMETER_DOMAINS`, then each optional effect takes one
more for its presence (U < probability means present); the breakage inputs (overpressure, pane
class, frequency factor, the uniform behind ``broken``) come from their own design stream.

References
----------
.. [1] M. J. Crocker and R. R. Hudson, "Structural response to sonic booms", J. Sound Vib. 9, 1969
   (nu = f_d tau', the signature parameters).
"""

from __future__ import annotations

import numpy as np

from boomrisk.study.designs import unit_design
from boomrisk.study.parameter import BREAKAGE_FIELDS, OPTIONAL_EFFECTS
from boomrisk.study.scenario import Scenario
from boomrisk.study.streams import BREAKAGE

__all__ = ["design_dimensions", "breakage_dimensions", "sample_shard", "sample_breakage",
           "apply_flight", "FLIGHT_COLUMNS", "parameter_values", "with_presence", "pane_classes", "pane_frequency_hz",
           "damped_frequency_hz", "add_effect_flags"]


COLUMNS = {  # sample-table column of each scenario field
    "boom.s": "s",
    "boom.r": "r",
    "boom.u": "u",
    "boom.h": "h",
    "boom.delay": "delay",
    "boom.amp": "amp",
    "boom.positive_duration_s": "positive_duration_s",
    "window.damping": "damping",
    "window.frequency_hz": "frequency_hz",
    "flight.mach": "mach",
    "flight.altitude_m": "altitude_m",
    "flight.ground_elevation_m": "ground_elevation_m",
    "flight.flight_path_angle_deg": "flight_path_angle_deg",
    "flight.length_m": "length_m",
    "flight.weight_n": "weight_n",
    "flight.weight_kg": "weight_n",  # converted to N
    "flight.shape_factor": "shape_factor",
    "flight.reflection_factor": "reflection_factor",
    "flight.lateral_offset_m": "lateral_offset_m",
    "flight.carpet_position": "lateral_offset_m",  # a position in [-1, 1] across the carpet, then metres
    "flight.duration_scatter": "duration_scatter",
}

#: Columns a flight adds to a sample table (besides its inputs).
FLIGHT_COLUMNS = ("overpressure_nominal_pa", "boom_duration_s", "boom_heard", "boom_flags")


# The one mapping from design uniforms to inputs, used by the study's design, the sensitivity design
# (boomrisk.study.sensitivity) and the campaigns' nested design (boomrisk.study.campaign_design).

def parameter_values(parameter, uniform, rows: int) -> np.ndarray:
    """A parameter's values: F^-1(U) at its uniforms when sampled, else its constant ``rows`` times.

    Parameters
    ----------
    parameter : boomrisk.study.parameter.Parameter
        The parameter (F^-1 is :meth:`~boomrisk.study.parameter.Parameter.ppf`, on its truncated range).
    uniform : ndarray or None
        Its design column, in (0, 1) (read only when it is sampled; None for a constant).
    rows : int
        Rows wanted for a constant.

    Returns
    -------
    ndarray of float
        The values, the shape of ``uniform`` when sampled, else ``(rows,)``, in the field's unit as the
        scenario writes it (its name says it: ``boom.overpressure_psf`` in psf, ``flight.weight_kg`` in kg).
    """
    return parameter.ppf(uniform) if parameter.sampled else parameter.ppf(np.empty(rows))


def with_presence(field: str, parameter, values, present_uniform) -> np.ndarray:
    """An optional effect's values where it is present (its uniform below ``probability``), its absent value
    (:data:`boomrisk.study.parameter.OPTIONAL_EFFECTS`) elsewhere.

    Parameters
    ----------
    field : {'boom.u', 'boom.delay'}
        The effect (a key of :data:`~boomrisk.study.parameter.OPTIONAL_EFFECTS`).
    parameter : boomrisk.study.parameter.Parameter
        Its parameter; ``probability`` q is the chance that the effect is present.
    values : ndarray
        Its values where present (:func:`parameter_values`).
    present_uniform : ndarray
        The design's presence column (``present:<field>``), the shape of ``values``.

    Returns
    -------
    ndarray
        ``values`` where U < q, else the absent value (u = 0; delay NaN, no second wave).
    """
    return np.where(present_uniform < parameter.probability, values, OPTIONAL_EFFECTS[field])


def pane_classes(panes, uniform, rows: int) -> np.ndarray:
    """The pane class (index into ``panes``) of each sample from one uniform: the inverse CDF over the classes'
    shares; class 0 everywhere when ``uniform`` is None (one class).

    Parameters
    ----------
    panes : sequence of boomrisk.physics.breakage.PaneClass
        The classes; their ``share`` values (normalised by their sum) are the probabilities.
    uniform : ndarray or None
        The design's ``pane_class`` column, in (0, 1); None with one class.
    rows : int
        Rows wanted when ``uniform`` is None.

    Returns
    -------
    ndarray of int
        The class index of each sample, in [0, len(panes)), the shape of ``uniform`` (or ``(rows,)``).
    """
    if uniform is None:
        return np.zeros(rows, dtype=np.int64)
    shares = np.cumsum([p.share for p in panes])
    return np.minimum(np.searchsorted(shares / shares[-1], uniform, side="right"), len(panes) - 1)


def pane_frequency_hz(panes, index, factor) -> np.ndarray:
    """The window frequency from the pane: the class's plate frequency f11 (Hz) times the frequency factor.

    Parameters
    ----------
    panes : sequence of boomrisk.physics.breakage.PaneClass
        The classes, each with its plate frequency ``frequency_hz`` (f11). [Hz]
    index : ndarray of int
        Each sample's class (:func:`pane_classes`).
    factor : ndarray or float
        ``window.frequency_factor`` per sample (broadcast with ``index``). [-]

    Returns
    -------
    ndarray
        f11 of each sample's class times its factor. [Hz]
    """
    return np.array([p.frequency_hz for p in panes])[index] * factor


def damped_frequency_hz(frequency_hz, damping) -> np.ndarray:
    """f_d = f_n sqrt(1 - delta^2), Hz (docs/sources.md, Structural model: nu = f_d tau').

    The damped natural frequency of the window's viscously damped oscillator (Crocker and Hudson 1969,
    J. Sound Vib. 9(3), 454-468; ``docs/user-guide/physics.md`` and ``docs/user-guide/scenarios.md``).

    Parameters
    ----------
    frequency_hz : ndarray or float
        The undamped natural frequency f_n. [Hz]
    damping : ndarray or float
        The viscous damping ratio delta, in [0, 1). [-]

    Returns
    -------
    ndarray or float
        f_d, broadcast over the two. [Hz]
    """
    return frequency_hz * np.sqrt(1.0 - damping ** 2)


def add_effect_flags(table: dict) -> dict:
    """``peaked`` (spikes present: u > 0 and h > 0) and ``repeated`` (a second wave: finite delay, amp > 0).

    Parameters
    ----------
    table : dict of ndarray
        A sample table with the columns ``u``, ``h``, ``delay`` (NaN: no second wave) and ``amp``;
        modified in place.

    Returns
    -------
    dict of ndarray
        ``table`` itself, with the boolean columns ``peaked`` and ``repeated`` added.
    """
    table["peaked"] = (table["u"] > 0) & (table["h"] > 0)
    table["repeated"] = np.isfinite(table["delay"]) & (table["amp"] > 0)
    return table


def design_dimensions(scenario: Scenario) -> list[str]:
    """The design's dimensions: sampled fields, then ``present:<field>`` per optional effect.

    Parameters
    ----------
    scenario : Scenario
        The study.

    Returns
    -------
    list of str
        The sampled fields outside the breakage design (:data:`~boomrisk.study.parameter.BREAKAGE_FIELDS`),
        in sampling order, then ``present:<field>`` for each optional effect (``boom.u``, ``boom.delay``)
        whose ``probability`` is below 1: the columns of the study's :func:`boomrisk.study.designs.unit_design`, in order.
    """
    dims = [f for f, p in scenario.parameters.items() if p.sampled and f not in BREAKAGE_FIELDS]
    dims += [f"present:{f}" for f, p in scenario.parameters.items() if f in OPTIONAL_EFFECTS and p.probability < 1]
    return dims


def breakage_dimensions(scenario: Scenario) -> list[str]:
    """The breakage design's dimensions: its sampled fields, the pane class (if several), the uniform of ``broken``.

    Parameters
    ----------
    scenario : Scenario
        The study.

    Returns
    -------
    list of str
        Empty without breakage; else the sampled fields of
        :data:`~boomrisk.study.parameter.BREAKAGE_FIELDS` in sampling order, ``pane_class`` when there is
        more than one pane class, and ``broken``: the columns of the breakage design, in order.
    """
    if not scenario.breakage:
        return []
    dims = [f for f, p in scenario.parameters.items() if p.sampled and f in BREAKAGE_FIELDS]
    if len(scenario.panes) > 1:
        dims.append("pane_class")
    return dims + ["broken"]


def apply_flight(scenario: Scenario, table: dict) -> dict:
    """A flight's boom per sample (boomrisk.physics.flight): nominal overpressure, durations, heard, flags.

    ``table`` holds the flight's inputs (and s, r) as columns; the carpet position (in [-1, 1])
    becomes a lateral offset over the sample's chart-valid half-width. Fills
    ``positive_duration_s`` = (1 + r) dt eta / (s + 2r), with dt the flight's total duration
    and eta the duration scatter (docs/sources.md, Boom prediction), and the :data:`FLIGHT_COLUMNS`. With
    ``beyond_chart: drop`` an uncharted boom counts as not heard.
    (``docs/user-guide/flights.md``; the boom is :func:`boomrisk.physics.flight.carlson_boom`'s.)

    Parameters
    ----------
    scenario : Scenario
        The study, with a ``flight:`` section.
    table : dict of ndarray
        A sample table with ``s``, ``r`` and the flight's inputs: ``mach``, ``altitude_m`` and
        ``ground_elevation_m`` [m], ``flight_path_angle_deg`` [deg], ``length_m`` [m], ``weight_n``
        ([N], or [kg] when the scenario gives ``flight.weight_kg``), ``shape_factor`` (without an
        aircraft class), ``reflection_factor``, ``lateral_offset_m`` ([m], or the carpet position in
        [-1, 1] when the scenario gives ``flight.carpet_position``) and ``duration_scatter``; modified
        in place.

    Returns
    -------
    dict of ndarray
        ``table`` itself: ``weight_n`` in N, ``lateral_offset_m`` in m, and the added columns
        ``overpressure_nominal_pa`` (0 where no boom is heard) [Pa], ``boom_duration_s`` (dt) [s],
        ``boom_heard`` (bool), ``boom_flags`` (int16, :data:`boomrisk.physics.flight.FLAGS`) and
        ``positive_duration_s`` (tau') [s].
    """
    from boomrisk.physics.flight import WEIGHT_KG_TO_N, carlson_boom, carpet_half_widths, positive_phase_duration

    if "flight.weight_kg" in scenario.parameters:
        table["weight_n"] = table["weight_n"] * WEIGHT_KG_TO_N
    if "flight.carpet_position" in scenario.parameters:
        valid, _ = carpet_half_widths(table["mach"], table["altitude_m"], table["ground_elevation_m"])
        table["lateral_offset_m"] = table["lateral_offset_m"] * valid
    klass = scenario.aircraft_class
    boom = carlson_boom(table["mach"], table["altitude_m"], table["length_m"], table["weight_n"],
                        aircraft_class=klass, shape=None if klass else table["shape_factor"],
                        ground_m=table["ground_elevation_m"], lateral_offset_m=table["lateral_offset_m"],
                        flight_path_deg=table["flight_path_angle_deg"], reflection_factor=table["reflection_factor"],
                        distance=False)
    heard = boom.heard.copy()
    if scenario.flight_settings.beyond_chart == "drop":
        heard &= (boom.flags & 1) == 0
    table["overpressure_nominal_pa"] = np.where(heard, boom.overpressure_pa, 0.0)
    table["boom_duration_s"] = boom.duration_s
    table["boom_heard"] = heard
    table["boom_flags"] = boom.flags.astype(np.int16)
    table["positive_duration_s"] = positive_phase_duration(boom.duration_s * table["duration_scatter"], table["s"],
                                                           table["r"])
    return table


def sample_breakage(scenario: Scenario, lo: int, hi: int, nominal_pa=None) -> dict:
    """Overpressure (Pa), pane class (index), frequency factor, the pane frequency, the uniform of ``broken``.

    With a flight the overpressure is ``nominal_pa`` (the flight's, per sample) times the sampled scatter.
    The rows [lo, hi) of the breakage design (stream :data:`boomrisk.study.streams.BREAKAGE`,
    :func:`breakage_dimensions`), over the same sample ids as the study's design.

    Parameters
    ----------
    scenario : Scenario
        The study, with breakage (``glass:``).
    lo, hi : int
        The sample ids wanted, [lo, hi).
    nominal_pa : ndarray, shape (hi - lo,), optional
        With a flight: each sample's nominal overpressure (``overpressure_nominal_pa``). [Pa]

    Returns
    -------
    dict of ndarray, shape (hi - lo,) each
        ``overpressure_scatter`` (a flight only) [-], ``overpressure_pa`` [Pa], ``pane_class`` (int16,
        index into ``scenario.panes``), ``frequency_factor`` [-] and ``frequency_hz`` [Hz] (when the
        window frequency comes from the pane), and ``broken_uniform`` (the uniform U of ``broken``).
    """
    dims = breakage_dimensions(scenario)
    u = unit_design(scenario.design, scenario.seed, scenario.samples, len(dims), lo, hi, BREAKAGE,
                    scenario.replicates)
    column = {name: u[:, k] for k, name in enumerate(dims)}
    pressure, to_pa = scenario.overpressure.parameter, scenario.overpressure.to_pa
    rows = hi - lo
    drawn = parameter_values(pressure, column.get(pressure.field), rows)
    if scenario.flight:
        out = {"overpressure_scatter": drawn, "overpressure_pa": drawn * nominal_pa}
    else:
        out = {"overpressure_pa": drawn * to_pa}
    index = pane_classes(scenario.panes, column.get("pane_class"), rows)
    out["pane_class"] = index.astype(np.int16)
    if scenario.frequency_from_pane:
        factor = scenario.parameters["window.frequency_factor"]
        out["frequency_factor"] = parameter_values(factor, column.get(factor.field), rows)
        out["frequency_hz"] = pane_frequency_hz(scenario.panes, index, out["frequency_factor"])
    out["broken_uniform"] = column["broken"]
    return out


def sample_shard(scenario: Scenario, shard: int) -> dict:
    """The sampled inputs of one shard as columns {name: array}: a row per sample (population mode: with nu).

    Columns: ``sample`` (global id), one per signature/window parameter,
    ``peaked`` and ``repeated`` (effect present), and in population mode
    ``nu = f_n sqrt(1 - delta^2) tau'`` (docs/sources.md, Structural model). With breakage, from the breakage
    design: ``overpressure_pa``, ``pane_class`` (index into the scenario's panes), the uniform
    behind ``broken``, and, when the frequency comes from the pane, ``frequency_factor`` and
    ``frequency_hz`` = f11 of the class times the factor.

    Parameters
    ----------
    scenario : Scenario
        The study.
    shard : int
        The shard, in [0, ``scenario.shards``): the sample ids
        :meth:`boomrisk.study.scenario.Scenario.shard_range` gives.

    Returns
    -------
    dict of ndarray, shape (hi - lo,) each
        ``sample`` (int64); ``s``, ``r``, ``u``, ``h``, ``delay`` (NaN where there is no second wave),
        ``amp`` [-], ``damping`` [-] and, in population mode, ``positive_duration_s`` [s] and
        ``frequency_hz`` [Hz]; ``peaked`` and ``repeated`` (bool); with a flight its inputs and
        :data:`FLIGHT_COLUMNS` (:func:`apply_flight`); with breakage the columns of
        :func:`sample_breakage`; in population mode ``nu`` [-].

    Raises
    ------
    ScenarioError
        ``shard`` outside [0, ``scenario.shards``).
    """
    lo, hi = scenario.shard_range(shard)
    dims = design_dimensions(scenario)
    u = unit_design(scenario.design, scenario.seed, scenario.samples, len(dims), lo, hi,
                    replicates=scenario.replicates)
    column_of = {name: k for k, name in enumerate(dims)}
    table = {"sample": np.arange(lo, hi, dtype=np.int64)}
    for field, parameter in scenario.parameters.items():
        if field in BREAKAGE_FIELDS:
            continue
        values = parameter_values(parameter, u[:, column_of[field]] if parameter.sampled else None, hi - lo)
        presence = column_of.get(f"present:{field}")
        if presence is not None:
            values = with_presence(field, parameter, values, u[:, presence])
        table[COLUMNS[field]] = values.astype(float)
    add_effect_flags(table)
    if scenario.flight:
        apply_flight(scenario, table)
    if scenario.breakage:
        table.update(sample_breakage(scenario, lo, hi, table.get("overpressure_nominal_pa")))
    if scenario.mode == "population":
        table["nu"] = damped_frequency_hz(table["frequency_hz"], table["damping"]) * table["positive_duration_s"]
    return table
