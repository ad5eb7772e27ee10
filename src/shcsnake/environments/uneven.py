"""Uneven channels (§2.3.3): the seeded channels of a channels table
(:mod:`shcsnake.channels`), steering off, the robot starting straight in the lead-in;
spawn key (3, c, channel). A run is finished by its t_start, exclusion and progress
category (SPEC §5, :class:`~shcsnake.environments.channel.ChannelExperiment`); the
workflow shards the channels of each controller over ``uneven.shards`` jobs. Its runs
are the ones the paper's claims are judged on, over replicated channel draws."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from shcsnake.channels import CHANNEL_PARAM_KEYS
from shcsnake.environments.base import Environment
from shcsnake.environments.channel import SERIES_COLUMNS, ChannelExperiment

if TYPE_CHECKING:
    import pandas as pd

    from shcsnake.robot import Robot

__all__ = ["SERIES_COLUMNS", "UNEVEN", "Uneven", "uneven_environment"]


def uneven_environment(
    cfg: dict[str, Any], channels: Any, channel: int, robot: Robot | None = None
) -> Environment:
    """Channel ``channel`` of a channels table; the robot (``robot``, when the caller
    has built it) starts straight in the lead-in."""
    from shcsnake.channels import read_channel
    from shcsnake.robot import Robot

    walls = read_channel(channels, channel)
    robot = Robot.from_config(cfg) if robot is None else robot
    return Environment(
        "uneven", f"uneven:{channel}", int(channel), walls=walls,
        start=UNEVEN.start(cfg, robot), steering=False, channel=int(channel),
    )  # fmt: skip


class Uneven(ChannelExperiment):
    name = "uneven"
    token = "uneven"
    syntax = "uneven:FILE#CHANNEL"
    seed_namespace = 3
    channels_stage = "channels"
    replicated = True
    judged = True
    never_entered = "never entered the uneven section"
    #: The generator's fields (the ``channels`` stage reads them and the seed).
    channel_reads = (
        "seed",
        "uneven.n_channels",
        *(f"uneven.{k}" for k in CHANNEL_PARAM_KEYS),
    )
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

    def check_config(self, cfg: dict[str, Any]) -> None:
        """Walls wider than the robot, a width range, a channel past its lead-in, a
        channel for every shard, a bounded number of wall vertices."""
        from shcsnake.config import ConfigError, check_robot_width, check_wall_vertices

        u = cfg["uneven"]
        for key in ("uneven.width_min", "uneven.lead_in_width"):
            check_robot_width(cfg, key)
        if u["width_max"] <= u["width_min"]:
            raise ConfigError("uneven.width_max must exceed uneven.width_min")
        if not u["length"] > u["lead_in_length"]:
            raise ConfigError(
                f"uneven.length ({u['length']}) must exceed uneven.lead_in_length "
                f"({u['lead_in_length']})"
            )
        if u["shards"] > u["n_channels"]:
            raise ConfigError(
                f"uneven.shards ({u['shards']}) must not exceed uneven.n_channels "
                f"({u['n_channels']}): every shard needs a channel"
            )
        check_wall_vertices(u["n_channels"], u)

    def generate_channels(self, cfg: dict[str, Any]) -> pd.DataFrame:
        from shcsnake.channels import generate_uneven_channels

        n = cfg["uneven"]["n_channels"]
        params = {k: cfg["uneven"][k] for k in cfg["uneven"]}
        return generate_uneven_channels(n, cfg["seed"], params, progress=n >= 10)

    def write_channels(
        self, table: pd.DataFrame, path: Any, cfg: dict[str, Any]
    ) -> None:
        from shcsnake.channels import write_channels

        write_channels(table, path)

    def channel_ids(self, cfg: dict[str, Any], table: pd.DataFrame) -> list[int]:
        ids = sorted(int(c) for c in table["channel"].unique())
        return [c for c in ids if c < cfg["uneven"]["n_channels"]]

    def environment(
        self, cfg: dict[str, Any], table: pd.DataFrame, channel: int, robot: Robot
    ) -> Environment:
        return uneven_environment(cfg, table, channel, robot)

    def reached_end(
        self, env: Environment, series: pd.DataFrame, arc: Any, robot: Robot
    ) -> bool:
        """The head past the walls' last x."""
        return bool((series["x_head"].to_numpy() > float(env.walls.x[-1])).any())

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


UNEVEN = Uneven()
