"""Names of a study's outputs, shared by the package and the workflow (one place to change them)."""

#: Aggregate tables, ``results/<scenario>/tables/<name>.parquet``.
TABLES = ("exceedance", "exceedance_nu", "exceedance_curve", "quantiles", "drivers", "rank_correlation",
          "convergence", "dmf_density")

#: Figures, ``results/<scenario>/figures/<name>.png``.
FIGURES = ("dmf_density", "exceedance_vs_nu", "exceedance_curve", "drivers", "convergence")


def shard_file(shard: int) -> str:
    """File name of shard ``shard`` (design and samples folders alike)."""
    return f"shard-{shard:04d}.parquet"

#: Tables of a study with breakage (``glass:``), beside :data:`TABLES`.
BREAKAGE_TABLES = ("breakage", "fragility", "failure_shift")

#: Tables of a study with campaigns, written by the campaign step.
CAMPAIGN_TABLES = ("campaign", "campaign_curve", "one_at_a_time")

#: Figures of a study with breakage, and with campaigns.
BREAKAGE_FIGURES = ("fragility", "breakage_shares", "failure_shift")
CAMPAIGN_FIGURES = ("campaign",)


#: Figures of a study that starts from a flight.
FLIGHT_FIGURES = ("carpet",)

#: The sensitivity step's table and figure (a scenario with analysis.sensitivity).
SENSITIVITY_TABLE = "sensitivity"
SENSITIVITY_FIGURE = "sensitivity"


def study_figures(scenario) -> tuple:
    """The figures of a scenario."""
    return (FIGURES + (BREAKAGE_FIGURES if scenario.breakage else ())
            + (CAMPAIGN_FIGURES if scenario.config.get("campaigns") else ())
            + ((SENSITIVITY_FIGURE,) if "sensitivity" in scenario.analysis else ())
            + (FLIGHT_FIGURES if scenario.flight else ()))
