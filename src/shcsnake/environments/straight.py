"""Straight channels (§2.3.2): walls at ±W/2 for every width W of the sweep, steering on;
spawn key (2, c, W in mm). The kept series is the one of ``straight.series_width``."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from shcsnake.environments.base import Environment, Experiment

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["STRAIGHT", "Straight", "straight_environment", "straight_widths"]


def straight_widths(cfg: dict[str, Any]) -> list[float]:
    """Channel widths W_min…W_max (inclusive) in steps of width_step, rounded to 0.1 mm."""
    s = cfg["straight"]
    n = int(np.floor((s["width_max"] - s["width_min"]) / s["width_step"] + 1e-9)) + 1
    return [round(s["width_min"] + k * s["width_step"], 4) for k in range(n)]


def straight_environment(width: float) -> Environment:
    """The straight channel of ``width`` (m), centred on y = 0."""
    from shcsnake.channels import straight_channel

    if not width > 0:
        raise ValueError(f"channel width must be positive, got {width}")
    return Environment(
        "straight",
        f"straight:{width:.2f}",
        int(round(width * 1000)),
        walls=straight_channel(width),
        width=float(width),
    )


def parse_width(cfg: dict[str, Any], text: str, arg: str) -> float:
    """The width of ``token:WIDTH``: a number above the robot's width 2 e1 (m)."""
    try:
        width = float(arg)
    except ValueError:
        raise ValueError(
            f"malformed environment '{text}': width must be a number"
        ) from None
    if not 2 * cfg["robot"]["e1"] < width < 100:
        raise ValueError(
            f"malformed environment '{text}': width must exceed the robot width "
            f"{2 * cfg['robot']['e1']:.2f} m"
        )
    return width


class Straight(Experiment):
    name = "straight"
    token = "straight"
    syntax = "straight:WIDTH"
    seed_namespace = 2
    runtime = 60
    reads = (
        "contact",
        "straight.duration",
        "straight.width_min",
        "straight.width_max",
        "straight.width_step",
        "straight.series_width",
    )

    def check_config(self, cfg: dict[str, Any]) -> None:
        """Walls wider than the robot; ``series_width`` one of the widths (Fig. 8)."""
        from shcsnake.config import ConfigError, check_robot_width

        s = cfg["straight"]
        check_robot_width(cfg, "straight.width_min")
        if s["width_max"] < s["width_min"]:
            raise ConfigError("straight.width_max must be >= straight.width_min")
        k = (s["series_width"] - s["width_min"]) / s["width_step"]
        n = math.floor((s["width_max"] - s["width_min"]) / s["width_step"] + 1e-9)
        if not (-1e-6 < k < n + 1e-6 and abs(k - round(k)) < 1e-6):
            raise ConfigError(
                f"straight.series_width ({s['series_width']}) must be one of the "
                f"widths straight.width_min + k straight.width_step up to "
                f"straight.width_max ({s['width_min']} ... {s['width_max']} in steps "
                f"of {s['width_step']})"
            )

    def environments(self, cfg: dict[str, Any], **_: Any) -> list[Environment]:
        return [straight_environment(w) for w in straight_widths(cfg)]

    def parse(self, cfg: dict[str, Any], arg: str) -> Environment:
        return straight_environment(parse_width(cfg, f"straight:{arg}", arg))

    def keep_series(
        self, cfg: dict[str, Any], env: Environment, series: pd.DataFrame
    ) -> pd.DataFrame | None:
        if not np.isclose(env.width, cfg["straight"]["series_width"]):
            return None
        return series


STRAIGHT = Straight()
