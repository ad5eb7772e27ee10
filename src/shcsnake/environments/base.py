"""The records of :mod:`shcsnake.environments`: an experiment (:class:`Experiment`), the
environment of one run (:class:`Environment`) and its reference path (:class:`Line`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    import pandas as pd

    from shcsnake.sim import Run

__all__ = ["Environment", "Experiment", "Line"]


@dataclass(frozen=True)
class Line:
    """A straight reference path along +x through y = ``y0`` (every experiment's today).

    Progress along it is X_CM (:meth:`arc_length`, SPEC §5) and the heading control of
    Eq. (3) steers the CM's offset from it (:meth:`offset`) to zero. The compiled
    steering kernel reads Y_CM itself, so a steered environment needs ``y0 = 0``.
    """

    y0: float = 0.0

    def arc_length(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """Distance travelled along the path at the CM positions (x, y): X_CM itself."""
        return np.asarray(x)

    def offset(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """Signed lateral offset of the CM from the path (m), the error steering removes."""
        return np.asarray(y) - self.y0


@dataclass(frozen=True)
class Environment:
    """Where one run takes place: walls (or None), start, steering, path and identity."""

    experiment: str  # the registered experiment ("single" for `shcsnake simulate`)
    label: str  # "open", "straight:0.30", "uneven:17"
    env_id: int  # 0, width in mm, channel number
    walls: Any = None
    start: tuple[float, float] = (0.0, 0.0)
    steering: bool = True
    width: float = float("nan")
    channel: int = -1
    path: Line = field(default_factory=Line)
    stage: str = ""  # seed namespace (shcsnake.seeds); empty: the experiment's name

    @property
    def seed_stage(self) -> str:
        """The seed namespace of the run's spawn key."""
        return self.stage or self.experiment


class Experiment:
    """One experiment of the study; subclass it, make one object, :func:`register` it.

    Class attributes: ``name`` (config section, results directory, run rows),
    ``token`` (the prefix of :meth:`parse`'s syntax), ``syntax`` (that syntax, for
    error messages), ``section`` (the config section with ``duration`` and
    ``controllers``; default ``name``), ``stage`` (seed namespace; default ``name``),
    ``sharded`` (one workflow job per shard of environments), ``needs_channels`` (the
    environments come from a channels table), ``needs_series`` (:meth:`finish` reads the
    time series) and ``runtime`` (minutes, a workflow job's limit).
    """

    name: ClassVar[str]
    token: ClassVar[str]
    syntax: ClassVar[str]
    section: ClassVar[str] = ""
    stage: ClassVar[str] = ""
    sharded: ClassVar[bool] = False
    needs_channels: ClassVar[bool] = False
    needs_series: ClassVar[bool] = False
    runtime: ClassVar[int] = 30

    @property
    def config_section(self) -> str:
        return self.section or self.name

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
