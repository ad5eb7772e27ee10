"""The screening study (issue 31 §3 and §8, SPEC §12): what moves Table 5's levels.

Morris' elementary effects (SALib) of the parameters the paper leaves open or states
loosely (``screening.parameters``: contact, friction, tactile and motor gains, the
channel generator, the start position) on the uneven experiment's Table 5 quantities.
A diagnostic, never a reading: its findings set no default (SPEC §12).

One module per step; this package re-exports their public names:

* :mod:`~shcsnake.screening.design` -- :func:`design`: SALib's Morris design
  (:func:`SALib.sample.morris.sample`, r trajectories of k + 1 points on a p-level
  grid), seeded from the config's seed through :mod:`shcsnake.seeds` (namespace
  ``screening``, key (12, 0)), plus the base point (the config itself). Every
  parameter is screened on the unit interval: a level j of p maps to a value on a
  linear or logarithmic scale between its ``low`` and ``high``, or to one of its
  ``values`` (a reading's levels, e.g. ``contact.force_factor``), so an elementary
  effect is the change of a quantity per whole range of the parameter.
* :mod:`~shcsnake.screening.points` -- :func:`point_configs`: each point is a config,
  the base with the point's values of the screened keys and the screening's scale
  (``uneven.n_channels``: the first N channels of the primary draw; ``uneven.shards``
  = 1, a point's runs being one job) as an overlay, given a results tree
  ``results/screening/points/<point>/`` by the readings' machinery
  (:func:`shcsnake.readings.tree_configs`): a stage whose key a point does not change
  is shared with the tree that makes it. The learned gait is the one exception: every
  point reuses the base tree's learned weights, even where a motor parameter moves
  (docs/screening.md: relearning would cost about 1.5 min a point), so the screening
  measures shc_learned_T with the base's gait.
* :mod:`~shcsnake.screening.analysis` -- :func:`point_quantities` / :func:`collect`:
  per point and controller, the valid runs, mean velocity, mean COT, the three
  progress classes (Table 5) and what the ordering claims need (the SD and maximum of
  v, the mean v of continual runs), with the standard errors of the channel sample;
  :func:`morris_indices`: SALib's :func:`SALib.analyze.morris.analyze` of every
  quantity (mu, mu*, sigma and mu*'s bootstrap interval, seeded by key (12, 1)), with
  the channel sample's noise floor of an elementary effect beside it.
* :mod:`~shcsnake.screening.orderings` -- :func:`robustness`: for each ordering claim
  of the paper (:data:`ORDERINGS`, taken from the scorecard's claims where they
  exist), the share of points where it holds.
* :mod:`~shcsnake.screening.reports` -- :func:`format_robustness`,
  :func:`format_summary`: ``robustness.md`` and ``summary.md``.
"""

from __future__ import annotations

from shcsnake.screening.analysis import (
    LEVEL_QUANTITIES,
    MORRIS_COLUMNS,
    POINT_COLUMNS,
    QUANTITIES,
    collect,
    level_quantities,
    morris_indices,
    point_quantities,
)
from shcsnake.screening.design import (
    BASE_POINT,
    BOOTSTRAP_ID,
    DESIGN_ID,
    SCALE_KEYS,
    Parameter,
    ScreeningError,
    config_reads,
    design,
    parameters,
    point_names,
    problem,
)
from shcsnake.screening.orderings import (
    ORDERINGS,
    ROBUSTNESS_COLUMNS,
    Ordering,
    Values,
    robustness,
)
from shcsnake.screening.points import (
    POINTS_DIR,
    point_configs,
    point_overlays,
    run_file,
    run_plan,
)
from shcsnake.screening.reports import format_robustness, format_summary

__all__ = [
    "BASE_POINT",
    "BOOTSTRAP_ID",
    "DESIGN_ID",
    "LEVEL_QUANTITIES",
    "MORRIS_COLUMNS",
    "ORDERINGS",
    "POINTS_DIR",
    "POINT_COLUMNS",
    "QUANTITIES",
    "ROBUSTNESS_COLUMNS",
    "SCALE_KEYS",
    "Ordering",
    "Parameter",
    "ScreeningError",
    "Values",
    "collect",
    "config_reads",
    "design",
    "format_robustness",
    "format_summary",
    "level_quantities",
    "morris_indices",
    "parameters",
    "point_configs",
    "point_names",
    "point_overlays",
    "point_quantities",
    "problem",
    "robustness",
    "run_file",
    "run_plan",
]
