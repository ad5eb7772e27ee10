"""Channel experiments: seeded channels read from a table, the robot starting straight in
a lead-in, every run judged along the channel's path (SPEC §5).

:class:`ChannelExperiment` holds what the uneven channels (§2.3.3) and the bend and
junction channels (``bends``) share, and what a later channel experiment inherits:

* its channels: a table made by its own stage (``channels_stage``,
  :meth:`ChannelExperiment.generate_channels`), one channel per environment; the
  workflow shards each controller's channels over ``<section>.shards`` jobs, shard k
  of N taking every N-th channel from the k-th (:meth:`ChannelExperiment.environments`);
* the start: the tail tip at ``<section>.tail_start`` (m), the body straight along +x;
* the finish (:func:`channel_summary`): t_start is the first time the tail tip is past
  the lead-in (x > ``<section>.lead_in_length``); a run is excluded when it never gets
  there, when the CM falls back into the lead-in (arc length along the path <= the
  lead-in's length) or when it reaches the end of the channel
  (:meth:`ChannelExperiment.reached_end`); v_avg and the COTs (Eqs. 19-20) are those
  of the arc length from t_start, and the progress category
  (``<section>.stall_distance``, ``stall_time``) that of the arc length too;
* the kept series: :data:`SERIES_COLUMNS` of every ``<section>.series_every``-th row.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from shcsnake.environments.base import Environment, Experiment

if TYPE_CHECKING:
    import pandas as pd

    from shcsnake.robot import Robot
    from shcsnake.sim import Run

__all__ = ["SERIES_COLUMNS", "ChannelExperiment", "channel_summary"]

#: The columns of a channel experiment's kept series.
SERIES_COLUMNS = ("t", "x_cm", "y_cm", "theta_1", "theta_2", "theta_3", "theta_4",
                  "theta_5", "theta_6", "z_T", "x_tail", "x_head", "energy")  # fmt: skip


class ChannelExperiment(Experiment):
    """A sharded experiment over the channels of a table (module docstring)."""

    sharded = True
    needs_channels = True
    needs_series = True
    runtime = 120
    series_columns: ClassVar[tuple[str, ...]] = SERIES_COLUMNS
    #: The reason of a run whose tail never passed the lead-in.
    never_entered: ClassVar[str] = "never entered the channel past the lead-in"
    #: The config fields its channels stage reads (the generator's, and the seed).
    channel_reads: ClassVar[tuple[str, ...]] = ()

    # ------------------------------------------------ what a channel experiment says

    def generate_channels(self, cfg: dict[str, Any]) -> pd.DataFrame:
        """The channels table of ``cfg`` (its ``channels_stage``)."""
        raise NotImplementedError

    def write_channels(
        self, table: pd.DataFrame, path: Any, cfg: dict[str, Any]
    ) -> None:
        """Write the channels table to ``path`` (parquet, atomically)."""
        raise NotImplementedError

    def channel_ids(self, cfg: dict[str, Any], table: pd.DataFrame) -> list[Any]:
        """The channels of ``table`` the experiment runs, in their order."""
        raise NotImplementedError

    def environment(
        self, cfg: dict[str, Any], table: pd.DataFrame, channel: Any, robot: Robot
    ) -> Environment:
        """The environment of one channel of ``table``."""
        raise NotImplementedError

    def reached_end(
        self, env: Environment, series: pd.DataFrame, arc: np.ndarray, robot: Robot
    ) -> bool:
        """Whether the robot reached the channel's end (``series`` and ``arc`` from
        t_start on)."""
        raise NotImplementedError

    def summary_extra(
        self, cfg: dict[str, Any], env: Environment, run: Run, arc: np.ndarray | None
    ) -> dict[str, Any]:
        """Run-row columns of its own (``arc`` None when the run did not finish ok)."""
        return {}

    def read_channels(self, channels: Any) -> pd.DataFrame:
        """The channels table ``channels`` (a frame, or the path of a parquet file)."""
        import pandas as pd

        if isinstance(channels, pd.DataFrame):
            return channels
        return pd.read_parquet(channels)

    # ------------------------------------------------------------- the shared part

    def start(self, cfg: dict[str, Any], robot: Robot) -> tuple[float, float]:
        """The CM at t = 0: the tail tip at ``tail_start``, the body straight on +x."""
        tail = robot.straight_offsets()[0] - robot.half_length[0]  # tail tip - CM
        return (cfg[self.config_section]["tail_start"] - tail, 0.0)

    def environments(
        self, cfg: dict[str, Any], *, channels: Any = None, shard: int = 0,
        n_shards: int = 1,
    ) -> list[Environment]:  # fmt: skip
        from shcsnake.robot import Robot

        if channels is None:
            raise ValueError(
                f"the {self.name} experiment needs a channels table (--channels)"
            )
        table = self.read_channels(channels)
        robot = Robot.from_config(cfg)  # once for every channel
        ids = self.channel_ids(cfg, table)
        return [self.environment(cfg, table, c, robot) for c in ids[shard::n_shards]]

    def finish(self, cfg: dict[str, Any], env: Environment, run: Run) -> None:
        run.summary.update(channel_summary(self, cfg, env, run))
        run.status = run.summary.get("status", run.status)

    def keep_series(
        self, cfg: dict[str, Any], env: Environment, series: pd.DataFrame
    ) -> pd.DataFrame | None:
        every = cfg[self.config_section]["series_every"]
        return series[list(self.series_columns)].iloc[::every]


def channel_summary(
    exp: ChannelExperiment, cfg: dict[str, Any], env: Environment, run: Run
) -> dict[str, Any]:
    """t_start, exclusion, v_avg, COTs and progress of a channel run, along its path
    (module docstring). The robot and the readings are the run's
    (:attr:`shcsnake.sim.Run.setup`)."""
    from shcsnake.metrics import integral_columns, integrals, performance
    from shcsnake.progress import progress_category

    sec = cfg[exp.config_section]
    lead = sec["lead_in_length"]
    out: dict[str, Any] = {"t_start": float("nan"), "progress": None}
    extra = exp.summary_extra(cfg, env, run, None)
    if extra:
        out["extra"] = extra
    if run.status != "ok":
        return out
    s = run.series
    t = s["t"].to_numpy()
    arc = env.path.arc_length(s["x_cm"].to_numpy(), s["y_cm"].to_numpy())
    if extra:
        out["extra"] = exp.summary_extra(cfg, env, run, arc)
    inside = s["x_tail"].to_numpy() > lead
    if not inside.any():
        out.update(status="excluded", reason=exp.never_entered)
        return out
    i0 = int(np.argmax(inside))
    setup = run.setup
    if setup is None:  # a run made outside the simulator (a test's)
        from shcsnake.sim import run_setup

        setup = run_setup(cfg)
    robot, readings = setup.robot, setup.readings
    # "remain within the uneven portion": the CM must not fall back into the lead-in
    # (the tail tip may swing back a few cm while the body undulates, SPEC §5)
    if (arc[i0:] <= lead).any():
        out.update(status="excluded", reason="fell back into the lead-in")
    elif exp.reached_end(env, s.iloc[i0:], arc[i0:], robot):
        out.update(status="excluded", reason="reached the end of the channel")
    t0 = float(t[i0])
    e = s["energy"].to_numpy()
    out["t_start"] = t0
    # COT and "COT after 1 s" both from t_start (> 1 s: the robot starts in the lead-in)
    first = integrals(t, arc, e, t0)
    late = integrals(t, arc, e, max(t0, cfg["metrics"]["cot_late_start"]))
    out.update(
        performance(first, late, readings, robot.total_mass, cfg["sim"]["gravity"])
    )
    out["integrals"] = integral_columns(first, late)
    out["progress"] = progress_category(
        t[i0:], arc[i0:], stall_distance=sec["stall_distance"],
        stall_time=sec["stall_time"],
    )  # fmt: skip
    return out
