"""Uneven channels (§2.3.3): the seeded channels of a channels table, steering off, the
robot starting straight in the lead-in; spawn key (3, c, channel). A run is finished by
its t_start, exclusion and progress category (SPEC §5); the workflow shards the
channels of each controller over ``uneven.shards`` jobs."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from shcsnake.environments.base import Environment, Experiment

if TYPE_CHECKING:
    import pandas as pd

    from shcsnake.robot import Robot
    from shcsnake.sim import Run

__all__ = ["SERIES_COLUMNS", "UNEVEN", "Uneven", "uneven_environment", "uneven_summary"]

#: The columns of the kept series (every ``uneven.series_every``-th row).
SERIES_COLUMNS = ["t", "x_cm", "y_cm", "theta_1", "theta_2", "theta_3", "theta_4",
                  "theta_5", "theta_6", "z_T", "x_tail", "x_head", "energy"]  # fmt: skip


def uneven_environment(
    cfg: dict[str, Any], channels: Any, channel: int, robot: Robot | None = None
) -> Environment:
    """Channel ``channel`` of a channels table; the robot (``robot``, when the caller
    has built it) starts straight in the lead-in."""
    from shcsnake.channels import read_channel
    from shcsnake.robot import Robot

    walls = read_channel(channels, channel)
    robot = Robot.from_config(cfg) if robot is None else robot
    tail = robot.straight_offsets()[0] - robot.half_length[0]  # tail tip relative to CM
    start = (cfg["uneven"]["tail_start"] - tail, 0.0)
    return Environment(
        "uneven", f"uneven:{channel}", int(channel), walls=walls, start=start,
        steering=False, channel=int(channel),
    )  # fmt: skip


def uneven_summary(cfg: dict[str, Any], env: Environment, run: Run) -> dict[str, Any]:
    """t_start, exclusion and progress for an uneven-channel run (SPEC §5).

    Progress is measured along the environment's reference path (X_CM for the
    channels' straight path); the channel ends at its walls' last x. The robot and
    the readings are the run's (:attr:`shcsnake.sim.Run.setup`).
    """
    from shcsnake.metrics import integral_columns, integrals, performance
    from shcsnake.progress import progress_category

    s = run.series
    u = cfg["uneven"]
    out: dict[str, Any] = {"t_start": float("nan"), "progress": None}
    if run.status != "ok":
        return out
    t = s["t"].to_numpy()
    inside = s["x_tail"].to_numpy() > u["lead_in_length"]
    if not inside.any():
        out.update(status="excluded", reason="never entered the uneven section")
        return out
    i0 = int(np.argmax(inside))
    channel_end = float(env.walls.x[-1])
    x = env.path.arc_length(s["x_cm"].to_numpy(), s["y_cm"].to_numpy())
    # "remain within the uneven portion": the CM must not fall back into the lead-in
    # (the tail tip may swing back a few cm while the body undulates, SPEC §5)
    if (x[i0:] <= u["lead_in_length"]).any():
        out.update(status="excluded", reason="fell back into the lead-in")
    elif (s["x_head"].to_numpy()[i0:] > channel_end).any():
        out.update(status="excluded", reason="reached the end of the channel")
    t0 = float(t[i0])
    e = s["energy"].to_numpy()
    robot, readings = run.setup.robot, run.setup.readings
    out["t_start"] = t0
    # COT and "COT after 1 s" both from t_start (> 1 s: the robot starts in the lead-in)
    first = integrals(t, x, e, t0)
    late = integrals(t, x, e, max(t0, cfg["metrics"]["cot_late_start"]))
    out.update(
        performance(first, late, readings, robot.total_mass,
                    cfg["sim"]["gravity"])
    )  # fmt: skip
    out["integrals"] = integral_columns(first, late)
    out["progress"] = progress_category(
        t[i0:], x[i0:], stall_distance=u["stall_distance"], stall_time=u["stall_time"]
    )
    return out


class Uneven(Experiment):
    name = "uneven"
    token = "uneven"
    syntax = "uneven:FILE#CHANNEL"
    sharded = True
    needs_channels = True
    needs_series = True
    runtime = 120
    # one job per shard of the channels: uneven.shards decides which are in a shard
    reads = (
        "contact",
        "uneven.duration",
        "uneven.n_channels",
        "uneven.tail_start",
        "uneven.lead_in_length",
        "uneven.stall_distance",
        "uneven.stall_time",
        "uneven.series_every",
        "uneven.shards",
    )

    def environments(
        self, cfg: dict[str, Any], *, channels: Any = None, shard: int = 0,
        n_shards: int = 1,
    ) -> list[Environment]:  # fmt: skip
        import pandas as pd

        if channels is None:
            raise ValueError(
                "the uneven experiment needs a channels table (--channels)"
            )
        table = (
            pd.read_parquet(channels)
            if not isinstance(channels, pd.DataFrame)
            else channels
        )
        ids = sorted(int(c) for c in table["channel"].unique())
        ids = [c for c in ids if c < cfg["uneven"]["n_channels"]]
        from shcsnake.robot import Robot

        robot = Robot.from_config(cfg)  # once for every channel
        return [uneven_environment(cfg, table, c, robot) for c in ids[shard::n_shards]]

    def parse(self, cfg: dict[str, Any], arg: str) -> Environment:
        text = f"uneven:{arg}"
        path, sep, ch = arg.rpartition("#")
        if not sep or not path:
            raise ValueError(
                f"malformed environment '{text}': expected uneven:FILE#CHANNEL"
            )
        try:
            channel = int(ch)
        except ValueError:
            raise ValueError(
                f"malformed environment '{text}': channel must be an integer"
            ) from None
        return uneven_environment(cfg, path, channel)

    def finish(self, cfg: dict[str, Any], env: Environment, run: Run) -> None:
        run.summary.update(uneven_summary(cfg, env, run))
        run.status = run.summary["status"]

    def keep_series(
        self, cfg: dict[str, Any], env: Environment, series: pd.DataFrame
    ) -> pd.DataFrame | None:
        return series[SERIES_COLUMNS].iloc[:: cfg["uneven"]["series_every"]]


UNEVEN = Uneven()
