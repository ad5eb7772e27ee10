"""Statistics of the uneven-channel experiment (paper §2.3.3, §3.3, Table 5; SPEC §7).

One module per concept; this package re-exports their public API:

* :mod:`~shcsnake.stats.groups` -- :func:`group_order`, :func:`group_rng`: the
  groups of a frame, their finite values (dropped values counted) and the bootstrap
  stream of each.
* :mod:`~shcsnake.stats.kruskal` -- :func:`kruskal_wallis`: Kruskal--Wallis H test per
  metric (``scipy.stats.kruskal``).
* :mod:`~shcsnake.stats.dunn` -- :func:`dunn_sidak`: Dunn's post-hoc test with the
  Šidák adjustment (``scikit_posthocs.posthoc_dunn(p_adjust="sidak")``,
  :func:`sidak_adjust`) as a tidy, MATLAB ``multcompare(..., "CriticalValueType",
  "dunn-sidak")``-style pair table.
* :mod:`~shcsnake.stats.bca` -- :func:`bca_interval`, :func:`bca_by_group`:
  bias-corrected and accelerated (BCa) bootstrap interval of the mean
  (``scipy.stats.bootstrap(method="BCa")``); :func:`bca_mc_error`: the Monte-Carlo
  error of each BCa bound over independent bootstrap seeds;
  :func:`bootstrap_convergence`: percentile and BCa intervals on prefixes of one
  bootstrap distribution (Supplementary Figures S2--S3), using
  :func:`bca_from_distribution` and :func:`percentile_from_distribution`.
* :mod:`~shcsnake.stats.precision` -- :func:`supported_decimals`,
  :func:`round_to_error` and :func:`format_with_error` print a bound with no more
  digits than its Monte-Carlo error supports; :func:`stable_from`: where a bound
  stabilises (S2--S3).
* :mod:`~shcsnake.stats.power` -- :func:`anova_sample_size`, :func:`anova_power`: the
  G*Power one-way ANOVA calculation of §2.3.3 (``statsmodels`` ``FTestAnovaPower``);
  :func:`power_analysis` runs it on the config's ``stats.power_*`` keys.
* :mod:`~shcsnake.stats.writers` -- :func:`run_stats`: all of the above for one
  metric, written to CSV files (:func:`compute_stats`, :func:`stats_frames` without
  writing); :func:`write_power` writes ``power.csv``.

Degenerate input (an empty group, a single value, constant data, NaN values such as an
undefined COT) never raises from inside scipy: the affected numbers are NaN and a
``reason`` string says why. Non-finite values are dropped and counted (``n_dropped``).
A ``reason`` of ``""`` means the result is regular.
"""

from __future__ import annotations

# scipy.stats, scikit-posthocs and statsmodels (~1.1 s to import) are imported by the
# functions that use them: the tables and the scorecard need only the formatting helpers
from shcsnake.stats.bca import (
    BCA_COLUMNS,
    MC_REPLICATES,
    BCaResult,
    Interval,
    bca_by_group,
    bca_from_distribution,
    bca_interval,
    bca_mc_error,
    bootstrap_convergence,
    percentile_from_distribution,
)
from shcsnake.stats.dunn import DUNN_COLUMNS, DunnResult, dunn_sidak, sidak_adjust
from shcsnake.stats.groups import group_order, group_rng
from shcsnake.stats.kruskal import KruskalResult, kruskal_wallis
from shcsnake.stats.power import (
    POWER_COLUMNS,
    PowerResult,
    anova_power,
    anova_sample_size,
    power_analysis,
)
from shcsnake.stats.precision import (
    format_with_error,
    round_to_error,
    stable_from,
    supported_decimals,
)
from shcsnake.stats.writers import (
    STATS_TABLES,
    StatsResult,
    compute_stats,
    run_stats,
    stats_frames,
    write_power,
)

__all__ = [
    "BCA_COLUMNS",
    "BCaResult",
    "DUNN_COLUMNS",
    "DunnResult",
    "Interval",
    "KruskalResult",
    "MC_REPLICATES",
    "POWER_COLUMNS",
    "PowerResult",
    "STATS_TABLES",
    "StatsResult",
    "anova_power",
    "anova_sample_size",
    "bca_by_group",
    "bca_from_distribution",
    "bca_interval",
    "bootstrap_convergence",
    "bca_mc_error",
    "compute_stats",
    "dunn_sidak",
    "format_with_error",
    "group_order",
    "group_rng",
    "kruskal_wallis",
    "percentile_from_distribution",
    "power_analysis",
    "round_to_error",
    "run_stats",
    "sidak_adjust",
    "stable_from",
    "stats_frames",
    "supported_decimals",
    "write_power",
]
