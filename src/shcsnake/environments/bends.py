"""Bend and junction channels, ``bends`` (issue 22, the paper's §4 future work: "S or
T-shaped channels"): the seeded S and T channels of a bends channels table
(:mod:`shcsnake.bend_channels`), the robot starting straight in the lead-in as in the
uneven channels; spawn key (11, c, env id), env id = c for S channel c and 10000 + c
for T channel c. Steering is ``bends.steering`` along the S channels' centre line (off
by default, as in the uneven channels, SPEC §3; a T channel's branching path has no
single line to steer along, so it is always off).

A run is finished as every channel run
(:class:`~shcsnake.environments.channel.ChannelExperiment`) along the arc length of the
CM on the centre line (:class:`~shcsnake.paths.PolylinePath`,
:class:`~shcsnake.paths.BranchPath`); it reaches the end when the CM is within half a
body of the path's end (of its shorter exit). In a T channel the run also records
which exit the robot takes (``left``: +y, ``right``: −y, ``none``) and when: the first
time its CM is nearest an exit and ``bends.exit_depth`` along it past the junction's
centre. Not in the paper's study: its own target, ``snakemake bends``, with a report
per channel type (``results/bends/``).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from shcsnake.environments.base import Environment
from shcsnake.environments.channel import ChannelExperiment
from shcsnake.paths import BranchPath

if TYPE_CHECKING:
    import pandas as pd

    from shcsnake.robot import Robot
    from shcsnake.sim import Run

__all__ = ["BENDS", "EXITS", "T_OFFSET", "Bends", "bends_environment"]

#: The env id of T channel c is T_OFFSET + c (S channel c: c).
T_OFFSET = 10_000
#: The exits of a T channel, in the order of its path's exits; "none": not taken.
EXITS = ("left", "right")
#: The columns of a bends channels table.
CHANNEL_COLUMNS = ("kind", "channel", "part", "index", "x", "y")


def bends_environment(
    cfg: dict[str, Any], table: Any, kind: str, channel: int, robot: Robot | None = None
) -> Environment:
    """Channel (``kind``, ``channel``) of a bends channels table."""
    from shcsnake.bend_channels import read_channel
    from shcsnake.robot import Robot

    f = cfg["bends"]
    ch = read_channel(table, kind, channel, f["lead_in_length"])
    robot = Robot.from_config(cfg) if robot is None else robot
    env_id = int(channel) + (T_OFFSET if kind == "t" else 0)
    steer = bool(f["steering"]) and kind == "s"
    return Environment(
        "bends", f"{kind}:{channel}", env_id, walls=ch.walls,
        start=BENDS.start(cfg, robot), steering=steer, channel=int(channel),
        path=ch.path, kind=kind,
    )  # fmt: skip


class Bends(ChannelExperiment):
    name = "bends"
    token = "bends"
    syntax = "bends:FILE#KINDCHANNEL (e.g. bends:channels.parquet#s3)"
    seed_namespace = 11
    channels_stage = "bends_channels"
    in_study = False  # its own target (snakemake bends), not in `all`
    reported = True
    report_title = (
        "S and T channels: valid runs, v_avg and COT along the centre line (BCa)"
    )
    report_category = "Beyond the paper: S and T channels"
    group_column = "channel_type"
    report_groups = {"S": "S channels", "T": "T channels"}
    # one job per shard: bends.shards decides which channels are in a shard
    reads = (
        "contact",
        *(f"bends.{k}" for k in ("duration", "n_s", "n_t", "lead_in_length",
                                 "exit_depth", "steering", "tail_start",
                                 "stall_distance", "stall_time", "series_every",
                                 "shards")),
    )  # fmt: skip
    #: The generator's fields (the ``bends_channels`` stage reads them and the seed).
    channel_reads = (
        "seed",
        *(f"bends.{k}" for k in ("n_s", "n_t", "dx", "sigma", "width_min",
                                 "width_max", "lead_in_length", "lead_in_width",
                                 "max_drift", "n_bends", "bend_angle", "bend_radius",
                                 "straight_length", "exit_length", "stem_length",
                                 "junction_margin")),
    )  # fmt: skip

    def check_config(self, cfg: dict[str, Any]) -> None:
        """The S and T channels' wall vertices (their longest centre lines), bounded."""
        from shcsnake.config import MAX_WALL_VERTICES, ConfigError

        f = cfg["bends"]
        bend = f["straight_length"][1] + f["bend_radius"][1] * math.radians(
            f["bend_angle"][1]
        )
        s_length = f["lead_in_length"] + f["n_bends"][1] * bend + f["exit_length"]
        t_length = (
            f["lead_in_length"] + f["stem_length"] + f["lead_in_width"]
            + 2 * (f["junction_margin"] + f["exit_length"])
        )  # fmt: skip
        total = math.ceil((f["n_s"] * s_length + f["n_t"] * t_length) / f["dx"])
        if total > MAX_WALL_VERTICES:
            raise ConfigError(
                f"bends.n_s ({f['n_s']}) S and bends.n_t ({f['n_t']}) T channels at "
                f"bends.dx {f['dx']:g} m would have up to {total:,} centre-line "
                f"vertices; at most {MAX_WALL_VERTICES:,}"
            )

    def generate_channels(self, cfg: dict[str, Any]) -> pd.DataFrame:
        from shcsnake.bend_channels import generate_table

        return generate_table(cfg["seed"], cfg["bends"])

    def write_channels(
        self, table: pd.DataFrame, path: Any, cfg: dict[str, Any]
    ) -> None:
        from shcsnake import __version__
        from shcsnake.io import atomic_path, write_parquet

        meta = {"seed": cfg["seed"], "params": cfg["bends"], "version": __version__}
        atomic_path(path, lambda tmp: write_parquet(table, tmp, meta))

    def read_channels(self, channels: Any) -> pd.DataFrame:
        """The bends channels table ``channels`` (``shcsnake experiment bends
        channels``), a frame or a parquet file."""
        import pandas as pd

        if isinstance(channels, pd.DataFrame):
            return channels
        table = pd.read_parquet(channels)
        missing = set(CHANNEL_COLUMNS) - set(table.columns)
        if missing:
            raise ValueError(
                f"{channels} is not a bends channels table: no {sorted(missing)}"
            )
        return table

    def channel_ids(
        self, cfg: dict[str, Any], table: pd.DataFrame
    ) -> list[tuple[str, int]]:
        f = cfg["bends"]
        return [
            (kind, c)
            for kind, n in (("s", f["n_s"]), ("t", f["n_t"]))
            for c in sorted(
                int(c) for c in table[table["kind"] == kind]["channel"].unique()
            )
            if c < n
        ]

    def environment(
        self, cfg: dict[str, Any], table: pd.DataFrame, channel: Any, robot: Robot
    ) -> Environment:
        kind, c = channel
        return bends_environment(cfg, table, kind, c, robot)

    def reached_end(
        self, env: Environment, series: pd.DataFrame, arc: np.ndarray, robot: Robot
    ) -> bool:
        """The CM within half a body of the path's end (a T channel: its shorter
        exit's)."""
        path = env.path
        if isinstance(path, BranchPath):
            end = path.stem.length + min(e.length for e in path.exits)
        else:
            end = path.length
        return bool((arc > end - 0.5 * robot.length).any())

    def summary_extra(
        self, cfg: dict[str, Any], env: Environment, run: Run, arc: np.ndarray | None
    ) -> dict[str, Any]:
        """The channel type and, in a T channel, the exit taken and when."""
        out = {"channel_type": env.kind.upper(), "exit": "", "t_exit": float("nan")}
        path = env.path
        if arc is None or not isinstance(path, BranchPath):
            return out
        s = run.series
        branch = path.branch(s["x_cm"].to_numpy(), s["y_cm"].to_numpy())
        along = arc - path.stem.length
        taken = (branch >= 0) & (along >= cfg["bends"]["exit_depth"])
        out["exit"] = "none"
        if taken.any():
            k = int(np.argmax(taken))
            out["exit"] = EXITS[int(branch[k])]
            out["t_exit"] = float(s["t"].to_numpy()[k])
        return out

    def parse(self, cfg: dict[str, Any], arg: str) -> Environment:
        path, sep, ch = arg.rpartition("#")
        if not sep or not path or ch[:1] not in ("s", "t") or not ch[1:].isdigit():
            raise ValueError(
                f"malformed environment 'bends:{arg}': expected {self.syntax}"
            )
        return bends_environment(cfg, self.read_channels(path), ch[0], int(ch[1:]))

    # ------------------------------------------------------------------ its report

    def report_figures(self, with_series: bool = True) -> tuple[str, ...]:
        return ("trajectories", "metrics") if with_series else ("metrics",)

    def report_row(self, group: str, runs: pd.DataFrame) -> dict[str, Any]:
        """The exits taken (% of the finished runs, T channels) and the median time
        of taking one."""
        fin = runs[runs["status"] != "diverged"]
        n_fin = max(len(fin), 1)
        row: dict[str, Any] = {}
        for e in (*EXITS, "none"):
            row[f"exit_{e}_pct"] = (
                100.0 * (fin["exit"] == e).sum() / n_fin if group == "T" else np.nan
            )
        took = fin[fin["exit"].isin(list(EXITS))] if group == "T" else fin[:0]
        row["t_exit_median"] = float(took["t_exit"].median()) if len(took) else np.nan
        return row

    def report_shown(self, group: str, row: dict[str, Any]) -> dict[str, str]:
        t_exit = row["t_exit_median"]
        exits = "/".join(f"{row[f'exit_{e}_pct']:.0f}" for e in (*EXITS, "none"))
        return {
            "exit left/right/none %": "—" if group == "S" else exits,
            "t_exit median (s)": "—" if not np.isfinite(t_exit) else f"{t_exit:.1f}",
        }


BENDS = Bends()
