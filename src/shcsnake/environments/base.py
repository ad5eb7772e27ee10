"""The records of :mod:`shcsnake.environments`: an experiment (:class:`Experiment`) and
the environment of one run (:class:`Environment`). Its reference path is one of
:mod:`shcsnake.paths` (re-exported here)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

from shcsnake.paths import BranchPath, Line, Path, PolylinePath

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.figure import Figure

    from shcsnake.sim import Run

__all__ = ["BranchPath", "Environment", "Experiment", "Line", "Path", "PolylinePath"]


@dataclass(frozen=True)
class Environment:
    """Where one run takes place: walls (or None), start, steering, path and identity."""

    experiment: str  # the registered experiment ("single" for `shcsnake simulate`)
    label: str  # "open", "straight:0.30", "uneven:17", "s:3"
    env_id: int  # 0, width in mm, channel number
    walls: Any = None
    start: tuple[float, float] = (0.0, 0.0)
    steering: bool = True
    width: float = float("nan")
    channel: int = -1
    path: Path = field(default_factory=Line)
    stage: str = ""  # seed namespace (shcsnake.seeds); empty: the experiment's name
    kind: str = ""  # the kind of channel of a channel experiment ("s", "t"), if any

    @property
    def seed_stage(self) -> str:
        """The seed namespace of the run's spawn key."""
        return self.stage or self.experiment


class Experiment:
    """One experiment of the study; subclass it, make one object, :func:`register` it.

    What it is:

    * ``name`` (its results directory ``results/<name>/``, the ``experiment`` column
      of its run rows), ``token`` and ``syntax`` (the prefix and the syntax of
      :meth:`parse`, ``shcsnake simulate --environment``);
    * ``section``: the config section with its ``duration`` and ``controllers``
      (default ``name``), and ``schema``: that section's JSON schema, merged into the
      validated schema when the experiment is registered (None: another experiment's
      section, or the paper's own, which the packaged schema holds);
    * ``stage`` (default ``name``) and ``seed_namespace``: the seed namespace of its
      runs' spawn keys and its id (:func:`shcsnake.seeds.register_namespace`; None:
      ``stage`` names a namespace already registered);
    * ``reads``: the config fields its runs read beyond every simulation's (its stage
      key, :mod:`shcsnake.stages`; default: its whole section and ``contact``).

    How the study uses it:

    * ``in_study``: in the default target, ``results/runs.parquet`` and the readings'
      trees (False: its own target, ``snakemake <name>``);
    * ``replicated``: its runs are repeated over the channel draws (SPEC §11);
      ``judged``: the paper's claims are judged on them (the scorecard's verdict over
      draws reads its controllers);
    * ``reported``: it has a report of its own (statistics, table and figures under
      ``results/<name>/``, :mod:`shcsnake.experiment_report`), grouped by
      ``group_column`` (one group, ``all``, without) into ``report_groups`` (group ->
      panel title), under ``report_title`` (the table's) and ``report_category`` (the
      HTML report's);
    * ``sharded`` (one workflow job per shard of environments), ``needs_channels``
      (the environments come from a channels table, made by the stage
      ``channels_stage``), ``needs_series`` (:meth:`finish` reads the time series),
      ``runtime`` (minutes, a workflow job's limit).
    """

    name: ClassVar[str]
    token: ClassVar[str]
    syntax: ClassVar[str]
    section: ClassVar[str] = ""
    schema: ClassVar[dict[str, Any] | None] = None
    stage: ClassVar[str] = ""
    seed_namespace: ClassVar[int | None] = None
    sharded: ClassVar[bool] = False
    needs_channels: ClassVar[bool] = False
    needs_series: ClassVar[bool] = False
    runtime: ClassVar[int] = 30
    reads: ClassVar[tuple[str, ...] | None] = None
    channels_stage: ClassVar[str] = ""  # the stage making its channels table
    in_study: ClassVar[bool] = True
    replicated: ClassVar[bool] = False
    judged: ClassVar[bool] = False
    reported: ClassVar[bool] = False
    report_title: ClassVar[str] = ""
    report_category: ClassVar[str] = ""  # its category in the workflow's report
    group_column: ClassVar[str | None] = None
    report_groups: ClassVar[dict[str, str]] = {"all": ""}

    @property
    def config_section(self) -> str:
        return self.section or self.name

    @property
    def seed_stage(self) -> str:
        """The seed namespace of its runs (``stage``, default its name)."""
        return self.stage or self.name

    def check_config(self, cfg: dict[str, Any]) -> None:
        """The rules between the keys of its section (and the model's) that the
        schema cannot say; a ``ValueError`` (a ConfigError) naming the key."""

    def duration(self, cfg: dict[str, Any]) -> float:
        """Simulated time of each run (s)."""
        return cfg[self.config_section]["duration"]

    def controllers(self, cfg: dict[str, Any]) -> list[str]:
        """The controllers the study runs here."""
        return list(cfg[self.config_section]["controllers"])

    def environments(
        self, cfg: dict[str, Any], *, channels: Any = None, shard: int = 0,
        n_shards: int = 1,
    ) -> list[Environment]:  # fmt: skip
        """Every environment of the experiment (of shard ``shard`` of ``n_shards``)."""
        raise NotImplementedError

    def parse(self, cfg: dict[str, Any], arg: str) -> Environment:
        """The environment ``token:arg`` of ``shcsnake simulate --environment``."""
        raise NotImplementedError

    def finish(self, cfg: dict[str, Any], env: Environment, run: Run) -> None:
        """Complete a finished run's summary and status (default: nothing to add)."""

    def keep_series(
        self, cfg: dict[str, Any], env: Environment, series: pd.DataFrame
    ) -> pd.DataFrame | None:
        """The part of a run's series the experiment keeps (default: all of it)."""
        return series

    # ------------------------------------------------ its report (``reported``)

    def report_figures(self, with_series: bool = True) -> tuple[str, ...]:
        """The figures of its report (``figures/<name>.png``, with a PDF); those
        drawn from the kept series only ``with_series``."""
        return ("metrics",)

    def report_row(self, group: str, runs: pd.DataFrame) -> dict[str, Any]:
        """Columns of its own in the report's table, for one group and controller
        (``runs``: that controller's runs of the group); default none."""
        return {}

    def report_shown(self, group: str, row: dict[str, Any]) -> dict[str, str]:
        """Those columns as the table's Markdown and LaTeX show them."""
        return {}

    def plot_report(
        self, figure: str, runs: pd.DataFrame, series: pd.DataFrame, channels: Any,
        stats_dir: Any, order: list[str],
    ) -> Figure:  # fmt: skip
        """Figure ``figure`` of its report, one of :meth:`report_figures` that is not
        among the report's own (``shcsnake.experiment_report.FIGURES``: the velocity
        and COT panels, the trajectories over a channels table)."""
        raise ValueError(f"{self.name} has no report figure {figure!r}")
