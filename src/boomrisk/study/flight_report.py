"""What a flight study reports: the nominal flight, its boom across the carpet, and how the samples fell on it."""

from __future__ import annotations

import numpy as np

from boomrisk.constants import PSF_PA
from boomrisk.study.scenario import Scenario
from boomrisk.study.shards import read_columns

__all__ = ["NO_BOOM_HEARD", "nominal_flight", "flight_carpet", "flight_study_entries"]


#: What a flight study none of whose samples hears a boom says instead of "run more samples".
NO_BOOM_HEARD = ("no sample hears a boom: the flight's boom reaches no house (every sample is beyond the carpet's "
                 "cutoff{dropped}), so every exceedance and breakage probability is exactly 0 by construction; "
                 "there is nothing to estimate, and more samples change nothing")


def nominal_flight(scenario: Scenario) -> dict:
    """The flight's inputs at their medians (the flight the carpet figure and the summary describe).

    Parameters
    ----------
    scenario : Scenario
        A scenario with ``flight:``.

    Returns
    -------
    dict
        The median of each flight input by its key (flight.<key>) but the two scatters, the carpet
        position and the lateral offset: mach [-], altitude_m [m], ground_elevation_m [m],
        flight_path_angle_deg [deg], length_m [m], weight_n [N] (a weight_kg converted),
        reflection_factor [-] and, with a user shape factor, shape_factor [-].
    """
    from boomrisk.physics.flight import WEIGHT_KG_TO_N

    median = {}
    for field, parameter in scenario.parameters.items():
        if field.startswith("flight.") and field not in ("flight.overpressure_scatter", "flight.duration_scatter",
                                                         "flight.carpet_position", "flight.lateral_offset_m"):
            median[field.split(".")[1]] = float(parameter.ppf(np.array([0.5]))[0])
    if "weight_kg" in median:
        median["weight_n"] = median.pop("weight_kg") * WEIGHT_KG_TO_N
    return median


def flight_carpet(scenario: Scenario, points=101):
    """The nominal flight's boom across the carpet (:func:`boomrisk.physics.flight.carpet`); a climbing or
    descending flight is predicted on the track only, so its carpet half-widths are reported as 0.

    Parameters
    ----------
    scenario : Scenario
        A scenario with ``flight:``; the flight is :func:`nominal_flight`'s.
    points : int, default 101
        Lateral offsets of the table, evenly from the track to the cutoff.

    Returns
    -------
    table : pandas.DataFrame
        A row per lateral offset (one row, the track, for a climbing or descending flight or one with
        no carpet): columns lateral_offset_m [m], azimuth_deg [deg], effective_mach, effective_altitude_m
        [m], K_L, K_S, K_p, K_t, K_d, overpressure_pa [Pa], overpressure_psf [psf], duration_s and
        positive_duration_s [s], valid and flag.
    valid : float
        The carpet's chart-valid half-width (M_e >= 1.2) [m].
    cutoff : float
        The carpet's half-width to its lateral cutoff [m].

    References
    ----------
    .. [1] H. W. Carlson, "Simplified Sonic-Boom Prediction", NASA TP-1122, 1978.
    """
    from boomrisk.physics.flight import carpet

    f = nominal_flight(scenario)
    table, valid, cutoff = carpet(f["mach"], f["altitude_m"], f["length_m"], f["weight_n"],
                                  aircraft_class=scenario.aircraft_class, shape=f.get("shape_factor"),
                                  ground_m=f["ground_elevation_m"], flight_path_deg=f["flight_path_angle_deg"],
                                  reflection_factor=f["reflection_factor"], points=points)
    if f["flight_path_angle_deg"] != 0.0:
        valid = cutoff = 0.0
    return table, valid, cutoff


def flight_study_entries(scenario: Scenario, paths) -> tuple[dict, list[str]]:
    """The flight's summary: its nominal boom on the track, the carpet, and how the samples fell on it.

    Parameters
    ----------
    scenario : Scenario
        A scenario with ``flight:``.
    paths : list of str or path-like
        The study's solved shard files, in sample order.

    Returns
    -------
    entries : dict
        ``{"flight": ...}``: nominal (:func:`nominal_flight`), aircraft_class, on_track
        (overpressure_pa [Pa], overpressure_psf [psf] and duration_s [s], the total duration, of the
        nominal boom on the track), carpet_half_width_chart_valid_m and carpet_half_width_cutoff_m [m],
        carpet_note, samples, heard (samples that hear a boom), flag_counts (samples per flag text of
        :data:`boomrisk.physics.flight.FLAGS`), beyond_chart, dropped (samples below the chart's
        M_e = 1.2 inside the cutoff, with ``beyond_chart: drop``; else 0),
        overpressure_nominal_psf_quantiles (q5, q50, q95 of the heard samples' nominal overpressure
        [psf]; empty when none hears) and positive_duration_s_quantiles (q5, q50, q95 [s]).
    warnings : list of str
        A warning for samples whose lift parameter lies outside the K_S chart, and one for samples
        whose vehicle altitude lies outside a chart.
    """
    from boomrisk.physics.flight import FLAGS

    table, valid, cutoff = flight_carpet(scenario, points=2)
    data = read_columns(paths, ["boom_heard", "boom_flags", "overpressure_nominal_pa", "positive_duration_s"])
    heard, flags = data["boom_heard"], data["boom_flags"]
    n = heard.size
    counts = {text: int(np.count_nonzero(flags & bit)) for bit, text in FLAGS.items()}
    nominal = data["overpressure_nominal_pa"][heard]
    entries = {"flight": {
        "nominal": nominal_flight(scenario), "aircraft_class": scenario.aircraft_class,
        "on_track": {"overpressure_pa": float(table["overpressure_pa"].iloc[0]),
                     "overpressure_psf": float(table["overpressure_psf"].iloc[0]),
                     "duration_s": float(table["duration_s"].iloc[0])},
        "carpet_half_width_chart_valid_m": valid, "carpet_half_width_cutoff_m": cutoff,
        "carpet_note": "chart-valid: M_e >= 1.2; cutoff: M_e a_v = a_g (derived criterion, straight rays, wind ignored)",
        "samples": n, "heard": int(heard.sum()), "flag_counts": counts,
        "beyond_chart": scenario.flight_settings.beyond_chart,
        "dropped": int(np.count_nonzero((flags & 1) & ~(flags & 2))) if scenario.config["flight"][
            "beyond_chart"] == "drop" else 0,
        "overpressure_nominal_psf_quantiles": {f"q{100 * q:g}": float(v) / PSF_PA for q, v in
                                               zip((0.05, 0.5, 0.95), np.quantile(nominal, (0.05, 0.5, 0.95)))}
        if nominal.size else {},
        "positive_duration_s_quantiles": {f"q{100 * q:g}": float(v) for q, v in
                                          zip((0.05, 0.5, 0.95), np.quantile(data["positive_duration_s"],
                                                                              (0.05, 0.5, 0.95)))},
    }}
    warnings = []
    if counts[FLAGS[4]]:
        warnings.append(f"{counts[FLAGS[4]]} samples have a lift parameter outside the K_S chart (read at its edge)")
    if counts[FLAGS[8]]:
        warnings.append(f"{counts[FLAGS[8]]} samples have a vehicle altitude outside a chart (read at its top)")
    return entries, warnings
