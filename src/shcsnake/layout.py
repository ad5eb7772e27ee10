"""Where each stage writes its outputs, relative to a results tree (docs/interfaces.md).

One module owns the layout: the workflow's rules (``workflow/rules/common.smk``), the
files a figure reads (``shcsnake.figures.registry.FIGURES``), the scorecard's default
inputs (``shcsnake.claim_metrics.Inputs``) and the sensitivity study's tree sharing
(``shcsnake.readings.tree_path``, through :func:`owner`) take their paths from here.

>>> runs("open_water", "serpenoid"), series("straight", "shc_lu")
('open_water/serpenoid.parquet', 'straight/shc_lu_series.parquet')
>>> shard("shc_lu", 3), draw(2, CHANNELS), draw(0, CHANNELS)
('uneven/shc_lu/shard3.parquet', 'replicates/2/channels/uneven.parquet', 'channels/uneven.parquet')
>>> owner("uneven/shc_lu/shard3_series.parquet"), owner("replicates/2/uneven/a.parquet")
(('uneven', 'shc_lu'), ('uneven', 'a'))
>>> owner(series("open_water", "shc_lu")), owner(WEIGHTS), owner(RUNS)
(('open_water', 'shc_lu'), ('learning', None), None)
"""

from __future__ import annotations

import re
from functools import lru_cache
from os import PathLike

from shcsnake import environments

__all__ = [
    "CHANNELS",
    "FIDELITY_CSV",
    "FIDELITY_MD",
    "ITERATIONS",
    "POWER",
    "REPLICATE_CLAIMS",
    "REPLICATE_SPREAD",
    "REPLICATE_TABLE5",
    "RUNS",
    "SCREENING",
    "SCREENING_POINTS",
    "SCREENING_RUNS",
    "STATS",
    "TABLES",
    "WEIGHTS",
    "draw",
    "owner",
    "screening_point",
    "runs",
    "series",
    "shard",
    "stats_file",
    "table",
]

#: Stage 1: the uneven channels' wall vertices.
CHANNELS = "channels/uneven.parquet"
#: Stage 3: the descent's iterations and the learned weights.
ITERATIONS = "learning/iterations.parquet"
WEIGHTS = "learning/weights.json"
#: Stage 6: every run row of the study.
RUNS = "runs.parquet"
#: Stage 7: the statistics (``stats/<metric>/<name>.csv``) and the power analysis.
STATS = "stats"
POWER = "stats/power.csv"
#: Stage 8: Tables 4-5 (``tables/<name>.<ext>``) and the scorecard.
TABLES = "tables"
FIDELITY_MD = "fidelity.md"
FIDELITY_CSV = "fidelity.csv"
#: Stage 5b: the channel draws stacked.
REPLICATE_CLAIMS = "replicates/claims.csv"
REPLICATE_TABLE5 = "replicates/table5.csv"
REPLICATE_SPREAD = "replicates/table5_spread.csv"
#: The screening study (issue 31 §3): the design, the points' quantities, the report
#: (``screening/<file>``); each point a results tree of its own (:func:`screening_point`).
SCREENING = "screening"
SCREENING_POINTS = "screening/points"
#: In a screening point's tree: the uneven runs that point makes (its own controllers).
SCREENING_RUNS = "uneven.parquet"


def runs(stage: str, controller: str) -> str:
    """The run table of ``controller`` in the simulated ``stage``."""
    return f"{stage}/{controller}.parquet"


def series(stage: str, controller: str) -> str:
    """The kept time series of ``controller`` in ``stage`` (open water, straight)."""
    return f"{stage}/{controller}_series.parquet"


def shard(
    controller: str, shard: int | str, series: bool = False, stage: str = "uneven"
) -> str:
    """The run table (or kept series) of one shard of a sharded experiment's
    environments (the uneven channels')."""
    return f"{stage}/{controller}/shard{shard}{'_series' if series else ''}.parquet"


def stats_file(metric: str, name: str, stats: str | PathLike[str] = STATS) -> str:
    """One statistics table (``kruskal``, ``dunn``, ``bca``) of ``metric``, in the
    statistics directory ``stats`` (default: the tree's)."""
    return f"{stats}/{metric}/{name}.csv"


def table(name: str, ext: str) -> str:
    """Table ``name`` (table4, table5) as ``ext`` (csv, md, tex)."""
    return f"{TABLES}/{name}.{ext}"


def draw(number: int | str, rel: str) -> str:
    """``rel`` of channel draw ``number``: draw 0 is the study's own (``rel`` itself)."""
    return rel if str(number) == "0" else f"replicates/{number}/{rel}"


def screening_point(point: str, rel: str = "") -> str:
    """The results tree of screening point ``point``, or ``rel`` in it.

    >>> screening_point("p007", CHANNELS)
    'screening/points/p007/channels/uneven.parquet'
    """
    tree = f"{SCREENING_POINTS}/{point}"
    return f"{tree}/{rel}" if rel else tree


def _owned(name: str, sharded: bool) -> tuple[str, ...]:
    """The files experiment ``name``'s jobs make, as templates (``{c}``, ``{s}``);
    the series first: the run table's template also matches ``<c>_series.parquet``."""
    if sharded:
        return (
            runs(name, "{c}"),
            *(shard("{c}", "{s}", k, name) for k in (False, True)),
        )
    return series(name, "{c}"), runs(name, "{c}")


_FIELDS = {"{c}": r"(?P<c>[^/]+?)", "{s}": r"\d+"}


def _pattern(template: str) -> re.Pattern[str]:
    regex = re.escape(template)
    for field, group in _FIELDS.items():
        regex = regex.replace(re.escape(field), group)
    return re.compile(rf"(?:replicates/\d+/)?{regex}")


@lru_cache(maxsize=8)
def _patterns(
    experiments: tuple[tuple[str, bool], ...],
) -> list[tuple[str, re.Pattern[str]]]:
    """The templates :func:`owner` matches: the files a stage makes (per controller
    where there is a ``{c}`` field), what the sensitivity study can share."""
    owned = {"channels": (CHANNELS,), "learning": (ITERATIONS, WEIGHTS)}
    owned |= {name: _owned(name, sharded) for name, sharded in experiments}
    return [(s, _pattern(t)) for s, ts in owned.items() for t in ts]


def owner(rel: str) -> tuple[str, str | None] | None:
    """(stage, controller) whose job makes ``rel``; None for the tree's own files.

    The stages are the channels, the learning and every registered experiment
    (:data:`shcsnake.environments.EXPERIMENTS`). A channel draw's channels and uneven
    runs (``replicates/<draw>/...``) belong to the stage that makes the study's own
    (the tree sharing sends both to one tree).
    """
    registered = tuple((e.name, e.sharded) for e in environments.EXPERIMENTS.values())
    for stage, pattern in _patterns(registered):
        m = pattern.fullmatch(rel)
        if m:
            return stage, m.groupdict().get("c")
    return None
