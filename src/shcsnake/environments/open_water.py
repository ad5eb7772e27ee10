"""Open water (§2.3.1): no walls, one environment, steering on; spawn key (1, c, 0)."""

from __future__ import annotations

from typing import Any

from shcsnake.environments.base import Environment, Experiment

__all__ = ["OPEN_WATER", "OpenWater", "open_environment"]


def open_environment() -> Environment:
    """Open water: no walls, the CM starts at the origin, steering on."""
    return Environment("open_water", "open", 0)


class OpenWater(Experiment):
    name = "open_water"
    token = "open"
    syntax = "open"
    seed_namespace = 1
    runtime = 30
    reads = ("open_water.duration",)  # no walls: of contact only the substeps

    def environments(self, cfg: dict[str, Any], **_: Any) -> list[Environment]:
        return [open_environment()]

    def parse(self, cfg: dict[str, Any], arg: str) -> Environment:
        if arg:
            raise ValueError(f"malformed environment 'open:{arg}': expected open")
        return open_environment()


OPEN_WATER = OpenWater()
