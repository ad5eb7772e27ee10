"""S and T channels (issue 22, the paper's §4 future work): the seeded channels of a
future channels table (:mod:`shcsnake.channels_future`), the robot starting straight in
the lead-in as in the uneven channels; spawn key (11, c, env id), env id = c for S
channel c and 10000 + c for T channel c. Steering is ``future.steering`` along the
S channels' centre line (off by default, as in the uneven channels, SPEC §3; a T
channel's branching path has no single line to steer along, so it is always off).

A run is finished like an uneven-channel run (SPEC §5) with X_CM replaced by the arc
length of the CM along the centre line (:class:`~shcsnake.environments.base.PolylinePath`,
:class:`~shcsnake.environments.base.BranchPath`): t_start (the tail tip past the
lead-in, which runs along +x), exclusion (fell back into the lead-in; reached the end
of the path), v_avg and COT (Eqs. 19-20) and the progress category along the arc
length. In a T channel the run also records which exit the robot takes (``left``:
+y, ``right``: −y, ``none``) and when: the first time its CM is nearest an exit and
``future.exit_depth`` along it past the junction's centre.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from shcsnake.environments.base import BranchPath, Environment, Experiment

if TYPE_CHECKING:
    import pandas as pd

    from shcsnake.sim import Run

__all__ = [
    "EXITS",
    "FUTURE",
    "T_OFFSET",
    "Future",
    "future_environment",
    "future_summary",
]

#: The env id of T channel c is T_OFFSET + c (S channel c: c).
T_OFFSET = 10_000
#: The exits of a T channel, in the order of its path's exits; "none": not taken.
EXITS = ("left", "right")
#: Kept series columns (every ``future.series_every``-th row).
SERIES_COLUMNS = ["t", "x_cm", "y_cm", "theta_1", "theta_2", "theta_3", "theta_4",
                  "theta_5", "theta_6", "z_T", "x_tail", "x_head", "energy"]  # fmt: skip


def future_environment(cfg: dict[str, Any], table: Any, kind: str, channel: int
                       ) -> Environment:  # fmt: skip
    """Channel (``kind``, ``channel``) of a future channels table."""
    from shcsnake.channels_future import read_channel
    from shcsnake.robot import Robot

    f = cfg["future"]
    ch = read_channel(table, kind, channel, f["lead_in_length"])
    robot = Robot.from_config(cfg)
    tail = robot.straight_offsets()[0] - robot.half_length[0]  # tail tip relative to CM
    start = (f["tail_start"] - tail, 0.0)
    env_id = int(channel) + (T_OFFSET if kind == "t" else 0)
    steer = bool(f["steering"]) and kind == "s"
    return Environment(
        "future", f"{kind}:{channel}", env_id, walls=ch.walls, start=start,
        steering=steer, channel=int(channel), path=ch.path,
    )  # fmt: skip


def future_summary(cfg: dict[str, Any], env: Environment, run: Run) -> dict[str, Any]:
    """t_start, exclusion, progress and (T) the exit taken, along the path's arc length."""
    from shcsnake.metrics import Readings, integral_columns, integrals, performance
    from shcsnake.progress import progress_category
    from shcsnake.robot import Robot

    f = cfg["future"]
    lead, depth = f["lead_in_length"], f["exit_depth"]
    stall_distance, stall_time = f["stall_distance"], f["stall_time"]
    late_start = cfg["metrics"]["cot_late_start"]
    kind = env.label.split(":")[0]
    out: dict[str, Any] = {
        "t_start": float("nan"), "progress": None,
        "extra": {"channel_type": kind.upper(), "exit": "", "t_exit": float("nan")},
    }  # fmt: skip
    if run.status != "ok":
        return out
    s = run.series
    t = s["t"].to_numpy()
    x_cm, y_cm = s["x_cm"].to_numpy(), s["y_cm"].to_numpy()
    arc = env.path.arc_length(x_cm, y_cm)
    robot = Robot.from_config(cfg)
    half = 0.5 * robot.length
    path = env.path
    if isinstance(path, BranchPath):
        branch = path.branch(x_cm, y_cm)
        along = arc - path.stem.length
        taken = (branch >= 0) & (along >= depth)
        out["extra"]["exit"] = "none"
        if taken.any():
            k = int(np.argmax(taken))
            out["extra"]["exit"] = EXITS[int(branch[k])]
            out["extra"]["t_exit"] = float(t[k])
        end = path.stem.length + min(e.length for e in path.exits)
    else:
        end = path.length
    inside = s["x_tail"].to_numpy() > lead
    if not inside.any():
        out.update(
            status="excluded", reason="never entered the channel past the lead-in"
        )
        return out
    i0 = int(np.argmax(inside))
    if (arc[i0:] <= lead).any():
        out.update(status="excluded", reason="fell back into the lead-in")
    elif (arc[i0:] > end - half).any():
        out.update(status="excluded", reason="reached the end of the channel")
    t0 = float(t[i0])
    e = s["energy"].to_numpy()
    first = integrals(t, arc, e, t0)
    late = integrals(t, arc, e, max(t0, late_start))
    out["t_start"] = t0
    out.update(
        performance(first, late, Readings.from_config(cfg), robot.total_mass,
                    cfg["sim"]["gravity"])
    )  # fmt: skip
    out["integrals"] = integral_columns(first, late)
    out["progress"] = progress_category(
        t[i0:], arc[i0:], stall_distance=stall_distance, stall_time=stall_time
    )
    return out


class Future(Experiment):
    name = "future"
    token = "future"
    syntax = "future:FILE#KINDCHANNEL (e.g. future:channels.parquet#s3)"
    sharded = True
    needs_channels = True
    needs_series = True
    runtime = 120
    channels_stage = "future_channels"
    in_study = False  # its own target (snakemake future), not in `all`
    # one job per shard: future.shards decides which channels are in a shard
    reads = (
        "contact",
        *(f"future.{k}" for k in ("duration", "n_s", "n_t", "lead_in_length",
                                  "exit_depth", "steering", "tail_start",
                                  "stall_distance", "stall_time", "series_every",
                                  "shards")),
    )  # fmt: skip

    def read_channels(self, path: Any) -> pd.DataFrame:
        """The future channels table at ``path`` (``shcsnake future channels``)."""
        import pandas as pd

        table = pd.read_parquet(path)
        missing = {"kind", "channel", "part", "index", "x", "y"} - set(table.columns)
        if missing:
            raise ValueError(
                f"{path} is not a future channels table: no {sorted(missing)}"
            )
        return table

    def environments(
        self, cfg: dict[str, Any], *, channels: Any = None, shard: int = 0,
        n_shards: int = 1,
    ) -> list[Environment]:  # fmt: skip
        import pandas as pd

        if channels is None:
            raise ValueError(
                "the future experiment needs a channels table (--channels)"
            )
        table = (
            channels
            if isinstance(channels, pd.DataFrame)
            else self.read_channels(channels)
        )
        f = cfg["future"]
        ids = [
            (kind, c)
            for kind, n in (("s", f["n_s"]), ("t", f["n_t"]))
            for c in sorted(
                int(c) for c in table[table["kind"] == kind]["channel"].unique()
            )
            if c < n
        ]
        return [future_environment(cfg, table, k, c) for k, c in ids[shard::n_shards]]

    def parse(self, cfg: dict[str, Any], arg: str) -> Environment:
        path, sep, ch = arg.rpartition("#")
        if not sep or not path or ch[:1] not in ("s", "t") or not ch[1:].isdigit():
            raise ValueError(
                f"malformed environment 'future:{arg}': expected {self.syntax}"
            )
        return future_environment(cfg, self.read_channels(path), ch[0], int(ch[1:]))

    def finish(self, cfg: dict[str, Any], env: Environment, run: Run) -> None:
        run.summary.update(future_summary(cfg, env, run))
        run.status = run.summary.get("status", run.status)

    def keep_series(
        self, cfg: dict[str, Any], env: Environment, series: pd.DataFrame
    ) -> pd.DataFrame | None:
        return series[SERIES_COLUMNS].iloc[:: cfg["future"]["series_every"]]


FUTURE = Future()
