"""Names of a study's outputs, shared by the package and the workflow (one place to change them)."""

#: Aggregate tables, ``results/<scenario>/tables/<name>.parquet``.
TABLES = ("exceedance", "exceedance_nu", "exceedance_curve", "quantiles", "drivers", "rank_correlation",
          "convergence", "dmf_density")

#: Figures, ``results/<scenario>/figures/<name>.png``.
FIGURES = ("dmf_density", "exceedance_vs_nu", "exceedance_curve", "drivers", "convergence")


def shard_file(shard: int) -> str:
    """File name of shard ``shard`` (design and samples folders alike)."""
    return f"shard-{shard:04d}.parquet"
