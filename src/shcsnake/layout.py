"""The output contract: where each stage writes its files, relative to a results tree.

One module owns the layout (docs/interfaces.md). :func:`stage_table` is the table the
workflow's rules are written from: for every rule its outputs by role, its log, whether
it keeps a benchmark and is sharded, and so its wildcards (the ``{fields}`` of its
templates); tests/test_layout.py checks every rule of the workflow against it. The
files a figure reads (``shcsnake.figures.registry.FIGURES``), the scorecard's default inputs
(``shcsnake.claim_metrics.Inputs``), an experiment's report
(:mod:`shcsnake.experiment_report`) and the sensitivity study's tree sharing
(``shcsnake.readings.tree_path``, through :func:`owner`) take their paths from here.
The experiments' rows come from the registry (:data:`shcsnake.environments.EXPERIMENTS`)
when the table is asked for, so a plugin experiment has its rows too.

>>> runs("open_water", "serpenoid"), series("straight", "shc_lu")
('open_water/serpenoid.parquet', 'straight/shc_lu_series.parquet')
>>> shard("shc_lu", 3), draw(2, CHANNELS), draw(0, CHANNELS), channels("bends")
('uneven/shc_lu/shard3.parquet', 'replicates/2/channels/uneven.parquet', 'channels/uneven.parquet', 'channels/bends.parquet')
>>> owner("uneven/shc_lu/shard3_series.parquet"), owner("replicates/2/uneven/a.parquet")
(('uneven', 'shc_lu'), ('uneven', 'a'))
>>> owner(series("open_water", "shc_lu")), owner(WEIGHTS), owner(RUNS)
(('open_water', 'shc_lu'), ('learning', None), None)
>>> owner(channels("bends")), owner(shard("a", 0, stage="bends"))
(('bends_channels', None), ('bends', 'a'))
"""

from __future__ import annotations

import re
import string
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from os import PathLike
from typing import TYPE_CHECKING

from shcsnake import config

if TYPE_CHECKING:
    from shcsnake.environments import Experiment

__all__ = [
    "CHANNELS",
    "FIDELITY_CSV",
    "FIDELITY_MD",
    "ITERATIONS",
    "POWER",
    "REPLICATE_CLAIMS",
    "REPLICATE_SPREAD",
    "REPLICATE_TABLE5",
    "REPORT_STATS",
    "ROOT",
    "RUNS",
    "SCREENING",
    "SCREENING_POINTS",
    "SCREENING_RUNS",
    "STATS",
    "STATS_FILES",
    "TABLES",
    "TREE_SCHEMA",
    "WEIGHTS",
    "Stage",
    "channels",
    "draw",
    "effective_config",
    "figure",
    "owner",
    "report_figure",
    "report_files",
    "report_stats_files",
    "runs",
    "screening_point",
    "series",
    "shard",
    "stage_table",
    "stats_file",
    "table",
]

#: The default results tree (a reading's is ``results/readings/<name>``).
ROOT = "results"
#: Stage 1: the uneven channels' wall vertices (:func:`channels` of ``uneven``).
CHANNELS = "channels/uneven.parquet"
#: Stage 3: the descent's iterations and the learned weights.
ITERATIONS = "learning/iterations.parquet"
WEIGHTS = "learning/weights.json"
#: Stage 6: every run row of the study.
RUNS = "runs.parquet"
#: Stage 7: the statistics (``stats/<metric>/<name>.csv``) and the power analysis.
STATS = "stats"
STATS_FILES = ("kruskal", "dunn", "bca")
POWER = "stats/power.csv"
#: Stage 8: Tables 4-5 (``tables/<name>.<ext>``) and the scorecard.
TABLES = "tables"
TABLE_NAMES = ("table4", "table5")
FIDELITY_MD = "fidelity.md"
FIDELITY_CSV = "fidelity.csv"
#: Stage 5b: the channel draws stacked.
REPLICATE_CLAIMS = "replicates/claims.csv"
REPLICATE_TABLE5 = "replicates/table5.csv"
REPLICATE_SPREAD = "replicates/table5_spread.csv"
#: The sensitivity study's files (``sensitivity/<file>``).
SENSITIVITY = {"claims": "claims.csv", "summary": "summary.csv", "md": "summary.md",
               "heatmap": "heatmap.png", "pdf": "heatmap.pdf"}  # fmt: skip
#: The screening study (issue 31 §3): the design, the points' quantities, the report
#: (``screening/<file>``); each point a results tree of its own (:func:`screening_point`).
SCREENING = "screening"
SCREENING_POINTS = "screening/points"
SCREENING_FILES = {"design": "design.csv", "points": "points.csv",
                   "morris": "morris.csv", "robustness": "robustness.csv",
                   "robustness_md": "robustness.md", "summary": "summary.md",
                   "figure": "mu_star.png", "pdf": "mu_star.pdf"}  # fmt: skip
#: In a screening point's tree: the uneven runs that point makes (its own controllers).
SCREENING_RUNS = "uneven.parquet"
#: An experiment's report (``<name>/<file>``, :mod:`shcsnake.experiment_report`): its
#: runs, table, Kruskal-Wallis lines; its statistics under ``<name>/stats``.
REPORT = {"runs": "runs.parquet", "table": "table.csv", "md": "table.md",
          "tex": "table.tex", "kruskal": "kruskal.txt"}  # fmt: skip
REPORT_STATS = "stats"

#: The schema of a config's ``tree`` section: where its outputs go, not a model
#: parameter (no stage key and no :class:`~shcsnake.study.Study` reads it). Set by the
#: sensitivity study (``shcsnake.readings.tree_configs``) and the screening for each
#: of their configs: its results tree and, for each stage it cannot change, the tree
#: its outputs come from. Merged into the validated schema
#: (:func:`shcsnake.config.full_schema`).
TREE_SCHEMA = {
    "type": "object",
    "description": "Set by the sensitivity study for each reading (do not set by "
    "hand): the reading's results tree and, for each stage it cannot change, the "
    "tree its outputs come from. Where the outputs go, not part of the model",
    "additionalProperties": False,
    "properties": {
        "results": {"type": "string", "description": "This configuration's tree"},
        "from": {
            "type": "object",
            "description": "Stage (or stage/controller) -> results tree that makes it",
            "additionalProperties": {"type": "string"},
        },
    },
}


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


def channels(experiment: str) -> str:
    """The channels table of the channel experiment ``experiment``."""
    return f"channels/{experiment}.parquet"


def stats_file(metric: str, name: str, stats: str | PathLike[str] = STATS) -> str:
    """One statistics table (``kruskal``, ``dunn``, ``bca``) of ``metric``, in the
    statistics directory ``stats`` (default: the tree's)."""
    return f"{stats}/{metric}/{name}.csv"


def table(name: str, ext: str) -> str:
    """Table ``name`` (table4, table5) as ``ext`` (csv, md, tex)."""
    return f"{TABLES}/{name}.{ext}"


def figure(name: str, ext: str = "png") -> str:
    """Figure ``name`` (fig04 ... figR1) as ``ext`` (png, pdf)."""
    return f"figures/{name}.{ext}"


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


def effective_config(config_hash: str) -> str:
    """The effective config file of the config of hash ``config_hash`` (in the
    default tree, whichever tree the config writes to)."""
    return f"{ROOT}/config/{config_hash}.yaml"


def report_figure(name: str, ext: str = "png") -> str:
    """Figure ``name`` of an experiment's report, relative to its report directory."""
    return f"figures/{name}.{ext}"


def report_files(exp: Experiment, with_series: bool = True) -> dict[str, str]:
    """The files of ``exp``'s report by role (:data:`REPORT` and one per figure),
    relative to its report directory ``<name>/``."""
    figures = {f: report_figure(f) for f in exp.report_figures(with_series)}
    return {**REPORT, **figures}


def report_stats_files(exp: Experiment, metrics: Iterable[str]) -> list[str]:
    """The statistics of ``exp``'s report (per group and metric), relative to its
    report directory."""
    return [
        stats_file(m, name, f"{REPORT_STATS}/{group}")
        for group in exp.report_groups
        for m in metrics
        for name in STATS_FILES
    ]


config.extend(config.Extension("the layout", __name__, "tree", TREE_SCHEMA))


# ---------------------------------------------------------------- the stage table


@dataclass(frozen=True)
class Stage:
    """One rule's output contract.

    ``outputs``: role -> path template relative to the results tree (the root tree
    :data:`ROOT` for ``in_tree`` False), ``{field}`` a wildcard; ``log``: relative to
    the logs tree; ``benchmark``: a benchmark record beside the log's
    (``benchmarks/<log>.tsv``); ``sharded``: one job per shard of a sharded
    experiment's environments.
    """

    outputs: Mapping[str, str]
    log: str
    benchmark: bool = False
    sharded: bool = False
    in_tree: bool = True
    benchmark_log: str = field(default="", compare=False)

    @property
    def wildcards(self) -> tuple[str, ...]:
        """The wildcards of the templates, in order of appearance."""
        names = [
            f
            for t in (*self.outputs.values(), self.log)
            for _, f, _, _ in string.Formatter().parse(t)
            if f
        ]
        return tuple(dict.fromkeys(names))

    @property
    def benchmark_path(self) -> str | None:
        """The benchmark record, relative to the logs tree (None without one)."""
        if not self.benchmark:
            return None
        return f"benchmarks/{(self.benchmark_log or self.log).removesuffix('.log')}.tsv"


def _experiment_rows(exp: Experiment) -> dict[str, Stage]:
    """The rows of one registered experiment: its channels, its simulations (a
    sharded experiment's shards and, in the study, their merge), its report, and
    for a replicated one its channel draws."""
    name, out = exp.name, {}
    if exp.needs_channels and exp.channels_stage:
        out[f"generate_{exp.channels_stage}"] = Stage(
            {"channels": channels(name)}, f"channels/{name}.log", benchmark=True
        )
    if exp.sharded:
        files = {"runs": shard("{controller}", "{shard}", False, name),
                 "series": shard("{controller}", "{shard}", True, name)}  # fmt: skip
        log = f"{name}/{{controller}}/shard{{shard}}.log"
        out[f"simulate_{name}_shard"] = Stage(files, log, benchmark=True, sharded=True)
        if exp.in_study:
            out[f"merge_{name}_shards"] = Stage(
                {"runs": runs(name, "{controller}")}, f"{name}/{{controller}}.log"
            )
    if exp.reported:
        files = {k: f"{name}/{v}" for k, v in report_files(exp).items()}
        out[f"report_{name}"] = Stage(files, f"{name}/report.log")
    if exp.replicated:
        out["generate_replicate_channels"] = Stage(
            {"channels": draw("{draw}", channels(name))},
            "replicates/{draw}/channels.log", benchmark=True,
        )  # fmt: skip
        out["simulate_replicate"] = Stage(
            {"runs": draw("{draw}", runs(name, "{controller}"))},
            "replicates/{draw}/{controller}.log", benchmark=True,
        )  # fmt: skip
    return out


def _study_rows() -> dict[str, Stage]:
    """The rows of the stages that are not an experiment's."""
    tables = {
        (n if ext == "csv" else f"{n}_{ext}"): table(n, ext)
        for n in TABLE_NAMES
        for ext in ("csv", "md", "tex")
    }
    return {
        "learn_weights": Stage(
            {"iterations": ITERATIONS, "weights": WEIGHTS},
            "learning/learn.log",
            benchmark=True,
        ),  # fmt: skip
        "aggregate_runs": Stage({"runs": RUNS}, "aggregate/runs.log"),
        "compute_stats": Stage(
            {n: stats_file("{metric}", n) for n in STATS_FILES},
            "stats/{metric}.log",
            benchmark=True,
        ),  # fmt: skip
        "power_analysis": Stage({"power": POWER}, "stats/power.log", benchmark=True),
        "make_tables": Stage(tables, "tables/tables.log"),
        "make_energy_table": Stage(
            {
                "csv": table("energy", "csv"),
                "md": table("energy", "md"),
                "tex": table("energy", "tex"),
            },
            "tables/energy.log",
        ),  # fmt: skip
        "make_scorecard": Stage(
            {"md": FIDELITY_MD, "csv": FIDELITY_CSV}, "tables/scorecard.log"
        ),
        "summarise_replicate": Stage(
            {
                "claims": draw("{draw}", REPLICATE_CLAIMS.removeprefix("replicates/")),
                "table5": draw("{draw}", REPLICATE_TABLE5.removeprefix("replicates/")),
            },
            "replicates/{draw}/summary.log",
            benchmark=True,
        ),  # fmt: skip
        "collect_replicates": Stage(
            {
                "claims": REPLICATE_CLAIMS,
                "table5": REPLICATE_TABLE5,
                "spread": REPLICATE_SPREAD,
            },
            "replicates/collect.log",
        ),  # fmt: skip
        "animate_video": Stage(
            {"video": "videos/{video}.{format}"}, "videos/{video}.log"
        ),
        "sensitivity": Stage(
            {k: f"sensitivity/{v}" for k, v in SENSITIVITY.items()}, "sensitivity.log"
        ),
    }


def _screening_rows() -> dict[str, Stage]:
    """The rows of the screening study (``snakemake screening``)."""
    files = {k: f"{SCREENING}/{v}" for k, v in SCREENING_FILES.items()}
    point = screening_point("{point}")
    return {
        "screening_design": Stage({"design": files["design"]}, "screening/design.log"),
        "screening_channels": Stage(
            {"channels": f"{point}/{CHANNELS}"}, "screening/{point}/channels.log"
        ),
        "screening_point": Stage(
            {"runs": f"{point}/{SCREENING_RUNS}"},
            "screening/{point}/runs.log",
            benchmark=True,
            benchmark_log="screening/{point}.log",
        ),  # fmt: skip
        "screening_collect": Stage(
            {"points": files["points"]}, "screening/collect.log"
        ),
        "screening_report": Stage(
            {k: v for k, v in files.items() if k not in ("design", "points")},
            "screening/report.log",
        ),
    }


def stage_table(
    experiments: Iterable[Experiment] | None = None, figures: Iterable[str] = ()
) -> dict[str, Stage]:
    """Every rule's output contract (:class:`Stage`) by rule name: the effective
    config, every experiment's rows (``experiments``, default: those registered now)
    in their order, the study's other stages, a figure's (``plot_<fig>`` of each of
    ``figures``) and the screening study's."""
    if experiments is None:
        from shcsnake import environments

        experiments = list(environments.EXPERIMENTS.values())
    out = {
        "effective_config": Stage(
            {"config": effective_config("{hash}")}, "config/{hash}.log", in_tree=False
        )
    }
    out["simulate"] = Stage(
        {"runs": runs("{experiment}", "{controller}"),
         "series": series("{experiment}", "{controller}")},
        "{experiment}/{controller}.log", benchmark=True,
    )  # fmt: skip
    for exp in experiments:
        out |= _experiment_rows(exp)
    out |= _study_rows()
    for fig in figures:
        out[f"plot_{fig}"] = Stage(
            {"png": figure(fig), "pdf": figure(fig, "pdf")}, f"figures/{fig}.log"
        )
    return out | _screening_rows()


# ------------------------------------------------------------ who makes a file


def _owned(exp: Experiment) -> dict[str, tuple[str, ...]]:
    """The files experiment ``exp``'s jobs make, as templates (``{c}``, ``{s}``), by
    the stage making them; the series first: the run table's template also matches
    ``<c>_series.parquet``."""
    name = exp.name
    out: dict[str, tuple[str, ...]] = {}
    if exp.needs_channels and exp.channels_stage:
        out[exp.channels_stage] = (channels(name),)
    if exp.sharded:
        out[name] = (
            runs(name, "{c}"),
            *(shard("{c}", "{s}", k, name) for k in (False, True)),
        )
    else:
        out[name] = (series(name, "{c}"), runs(name, "{c}"))
    return out


_FIELDS = {"{c}": r"(?P<c>[^/]+?)", "{s}": r"\d+"}


def _pattern(template: str) -> re.Pattern[str]:
    regex = re.escape(template)
    for f, group in _FIELDS.items():
        regex = regex.replace(re.escape(f), group)
    return re.compile(rf"(?:replicates/\d+/)?{regex}")


@lru_cache(maxsize=8)
def _patterns(
    owned: tuple[tuple[str, tuple[str, ...]], ...],
) -> list[tuple[str, re.Pattern[str]]]:
    return [(s, _pattern(t)) for s, ts in owned for t in ts]


def owner(rel: str) -> tuple[str, str | None] | None:
    """(stage, controller) whose job makes ``rel``; None for the tree's own files.

    The stages are the learning and every registered experiment's (its channels and
    its runs, :data:`shcsnake.environments.EXPERIMENTS`): what the sensitivity study
    can share. A channel draw's channels and runs (``replicates/<draw>/...``) belong to
    the stage that makes the study's own (the tree sharing sends both to one tree).
    """
    from shcsnake import environments

    owned = {"learning": (ITERATIONS, WEIGHTS)}
    for exp in environments.EXPERIMENTS.values():
        owned |= _owned(exp)
    for stage, pattern in _patterns(tuple(owned.items())):
        m = pattern.fullmatch(rel)
        if m:
            return stage, m.groupdict().get("c")
    return None
