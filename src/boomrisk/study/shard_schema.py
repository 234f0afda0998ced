"""The explicit Arrow schemas of a study's shard tables: the design (inputs) and the results, each column with
its type, nullability and description (units in brackets).

One schema per table kind and scenario (mode, breakage, flight), so that every shard of a study has the
same columns in the same order whatever wrote it; :data:`SCHEMA_VERSION` is recorded in the provenance.
"""

from __future__ import annotations

import pyarrow as pa

from boomrisk.study.scenario import Scenario

__all__ = ["SCHEMA_VERSION", "PANE_CLASS_TYPE", "design_schema", "result_schema"]


#: Version of the shard tables' layout; 2 added the table kind to the metadata.
SCHEMA_VERSION = 2


_PARAMETERS = [
    ("s", "total to positive duration ratio [-]"),
    ("r", "rise time over tau [-]"),
    ("u", "reflection spike duration over tau (0: none) [-]"),
    ("h", "share of the peak in the spikes [-]"),
    ("delay", "delay of the repeated wave, null if none [tau]"),
    ("amp", "amplitude of the repeated wave [-]"),
]


def _field(name, dtype, doc):
    # delay is null (NaN in pandas) where there is no second wave; nothing else may be missing.
    return pa.field(name, dtype, nullable=name == "delay", metadata={"description": doc})


PANE_CLASS_TYPE = pa.dictionary(pa.int16(), pa.string())


def _breakage_design_fields(scenario) -> list:
    if scenario is None or not scenario.breakage:
        return []
    fields = [_field("overpressure_pa", pa.float64(), "peak overpressure at the pane p [Pa]"),
              _field("pane_class", PANE_CLASS_TYPE, "pane class (glass.panes name)")]
    if scenario.flight:
        fields.insert(0, _field("overpressure_scatter", pa.float64(), "multiplicative overpressure scatter about "
                                                                       "the flight's nominal [-]"))
    if scenario.frequency_from_pane:
        fields.append(_field("frequency_factor", pa.float64(), "multiplier on the pane's plate frequency [-]"))
    return fields


def _flight_fields(scenario) -> list:
    if scenario is None or not scenario.flight:
        return []
    fields = [_field("mach", pa.float64(), "flight Mach number [-]"),
              _field("altitude_m", pa.float64(), "aircraft altitude above mean sea level [m]"),
              _field("ground_elevation_m", pa.float64(), "ground elevation above mean sea level [m]"),
              _field("flight_path_angle_deg", pa.float64(), "climb (+) or descent (-) angle [deg]"),
              _field("length_m", pa.float64(), "aircraft length [m]"),
              _field("weight_n", pa.float64(), "aircraft weight [N]")]
    if scenario.aircraft_class is None:
        fields.append(_field("shape_factor", pa.float64(), "aircraft shape factor K_S [-]"))
    fields += [_field("reflection_factor", pa.float64(), "ground reflection factor K_R [-]"),
               _field("lateral_offset_m", pa.float64(), "ground distance from the track [m]"),
               _field("duration_scatter", pa.float64(), "multiplicative duration scatter [-]"),
               _field("overpressure_nominal_pa", pa.float64(), "the flight's nominal ground overpressure, 0 if no "
                                                                "boom [Pa]"),
               _field("boom_duration_s", pa.float64(), "the flight's nominal total N-wave duration dt [s]"),
               _field("boom_heard", pa.bool_(), "the boom reaches this point (inside the cutoff, not dropped)"),
               _field("boom_flags", pa.int16(), "validity flags of boomrisk.physics.flight.FLAGS (0: charted)")]
    return fields


def design_schema(mode: str, scenario: Scenario | None = None) -> pa.Schema:
    """Arrow schema of a design shard (``population`` or ``spectrum`` mode; with breakage columns if any).

    Parameters
    ----------
    mode : {'population', 'spectrum'}
        The scenario's mode: population mode adds ``positive_duration_s``, ``frequency_hz`` and ``nu``.
    scenario : Scenario, optional
        The study, for its flight and breakage columns (None: neither).

    Returns
    -------
    pyarrow.Schema
        In order: ``sample`` (int64), ``s``, ``r``, ``u``, ``h``, ``delay`` (the only nullable field:
        null where there is no second wave), ``amp``, ``positive_duration_s`` [s] (population),
        ``damping``, ``frequency_hz`` [Hz] (population), ``peaked``, ``repeated`` (bool), a flight's
        inputs and :data:`boomrisk.study.sampling.FLIGHT_COLUMNS`, the breakage design's
        ``overpressure_scatter`` (a flight), ``overpressure_pa`` [Pa], ``pane_class`` (dictionary of
        int16 to the class names) and ``frequency_factor`` (frequency from the pane), and ``nu``
        (population). Each field's metadata holds its ``description``, its unit in brackets.
    """
    fields = [_field("sample", pa.int64(), "global sample id")]
    fields += [_field(n, pa.float64(), d) for n, d in _PARAMETERS]
    if mode == "population":
        fields.append(_field("positive_duration_s", pa.float64(), "positive-phase duration tau' [s]"))
    fields.append(_field("damping", pa.float64(), "viscous damping ratio [-]"))
    if mode == "population":
        fields.append(_field("frequency_hz", pa.float64(), "undamped natural frequency [Hz]"))
    fields += [
        _field("peaked", pa.bool_(), "reflection spikes present"),
        _field("repeated", pa.bool_(), "second wave present"),
    ]
    fields += _flight_fields(scenario)
    fields += _breakage_design_fields(scenario)
    if mode == "population":
        fields.append(_field("nu", pa.float64(), "f_d * tau' [-]"))
    return pa.schema(fields)


def result_schema(mode: str, scenario: Scenario | None = None) -> pa.Schema:
    """Arrow schema of a result shard: the design columns, nu, DMFs, envelope, exceedance (and breakage).

    Parameters
    ----------
    mode : {'population', 'spectrum'}
        The scenario's mode (:func:`design_schema`).
    scenario : Scenario, optional
        The study, for its flight and breakage columns (None: neither).

    Returns
    -------
    pyarrow.Schema
        The fields of :func:`design_schema` but ``nu``, then ``nu``, ``dmf_forced``, ``dmf_free``,
        ``dmf``, ``envelope`` (float64, [-]) and ``exceeds`` (bool); with breakage also ``load_pa``
        [Pa], ``load_duration_s`` [s], ``p_break_normal``, ``p_break_weakened``, ``p_break``,
        ``log_p_break`` [-] and ``broken`` (bool) (:func:`boomrisk.study.model.breakage_columns`).
    """
    fields = [f for f in design_schema(mode, scenario) if f.name != "nu"]
    fields += [
        _field("nu", pa.float64(), "f_d * tau' [-]"),
        _field("dmf_forced", pa.float64(), "max |X| during forcing [-]"),
        _field("dmf_free", pa.float64(), "sup |X| after the load [-]"),
        _field("dmf", pa.float64(), "dynamic magnification factor, sup |X| [-]"),
        _field("envelope", pa.float64(), "envelope DMF at nu [-]"),
        _field("exceeds", pa.bool_(), "dmf > envelope" + (" and a boom heard" if scenario is not None and scenario.flight
                                                          else "")),
    ]
    if scenario is not None and scenario.breakage:
        fields += [
            _field("load_pa", pa.float64(), "load on the pane L = p * dmf [Pa]"),
            _field("load_duration_s", pa.float64(), "load duration t of the strength's duration scaling [s]"),
            _field("p_break_normal", pa.float64(), "F_R(L): break probability of a normal pane [-]"),
            _field("p_break_weakened", pa.float64(), "F_R,weak(L): break probability of a weakened pane [-]"),
            _field("p_break", pa.float64(), "(1 - f) F_R(L) + f F_R(L / c): this boom breaks this pane [-]"),
            _field("log_p_break", pa.float64(), "ln p_break (exact below the smallest double) [-]"),
            _field("broken", pa.bool_(), "U < p_break, U from the breakage design"),
        ]
    return pa.schema(fields)
