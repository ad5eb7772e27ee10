"""A test-only experiment: the straight channel of ``straight.series_width`` with its
lower wall only (the upper one is moved 10 m away), steering on.

One module and one registration are all it needs: the module ends with
``environments.register(ONE_WALL)``, and a config that names it in its ``plugins``
(``plugins: [one_wall_environment]``, the module on ``PYTHONPATH``) has it in every
process that loads that config, the workflow's and its jobs' (tests/test_environments.py).
It reads the
``straight`` config section (duration, controllers) and draws its noise from the
``single`` seed namespace, (5, controller id, width in mm).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from shcsnake import environments
from shcsnake.channels import Walls
from shcsnake.environments import Environment, Experiment
from shcsnake.environments.straight import parse_width


def one_wall_environment(width: float) -> Environment:
    half = 0.5 * width
    x = np.array([-5.0, 60.0])
    walls = Walls(x, np.full(2, -half), np.full(2, 10.0))
    return Environment(
        "one_wall", f"one_wall:{width:.2f}", int(round(width * 1000)), walls=walls,
        width=float(width), stage="single",
    )  # fmt: skip


class OneWall(Experiment):
    name = "one_wall"
    token = "one_wall"
    syntax = "one_wall:WIDTH"
    section = "straight"
    stage = "single"
    runtime = 5

    def environments(self, cfg: dict[str, Any], **_: Any) -> list[Environment]:
        return [one_wall_environment(cfg["straight"]["series_width"])]

    def parse(self, cfg: dict[str, Any], arg: str) -> Environment:
        return one_wall_environment(parse_width(cfg, f"one_wall:{arg}", arg))


ONE_WALL = OneWall()
environments.register(ONE_WALL)  # the one registration
