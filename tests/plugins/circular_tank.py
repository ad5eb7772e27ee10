"""A test-only experiment: a circular tank (docs/interfaces.md, "Add an experiment").

The robot starts straight at the centre of a round tank, one run in each tank of the
radii ``tank.radii`` (m), and swims for ``tank.duration`` s, steering off, into its
wall. This module and a ``tank``
section in the config are all it needs: the experiment declares its section's schema
(merged into the validated schema when the module is loaded), its seed namespace, what
its runs read and that it is reported, and registers itself. The workflow then runs it
(rule ``simulate``, one job per controller), puts its runs in results/runs.parquet
(``shcsnake aggregate``) and makes its report (``report_tank``: statistics, table,
figure)::

    plugins: [circular_tank]
    tank: {duration: 3.0, radii: [1.0, 1.5], controllers: [serpenoid, wave]}
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from shcsnake import environments
from shcsnake.contact import polyline
from shcsnake.environments import Environment, Experiment


def tank_environment(radius: float) -> Environment:
    """The tank of ``radius`` (m): one wall chain round the origin, counter-clockwise
    (the water on its left), overlapping itself by a few degrees."""
    a = np.linspace(0.0, 2.0 * math.pi + 0.2, 400)
    chain = np.column_stack([radius * np.cos(a), radius * np.sin(a)])
    return Environment(
        "tank", f"tank:{radius:.2f}", int(round(radius * 1000)),
        walls=polyline.build([chain]), steering=False,
    )  # fmt: skip


class CircularTank(Experiment):
    name = "tank"
    token = "tank"
    syntax = "tank:RADIUS"
    seed_namespace = 1000  # its runs' spawn keys: (1000, controller id, radius in mm)
    runtime = 5
    reported = True
    report_title = "Circular tank: valid runs, v_avg and COT (BCa)"
    reads = ("contact", "tank.duration", "tank.radii")
    schema = {
        "type": "object",
        "description": "A circular tank (tests/plugins/circular_tank.py)",
        "additionalProperties": False,
        "properties": {
            "duration": {"type": "number", "exclusiveMinimum": 0, "maximum": 600},
            "radii": {
                "type": "array",
                "items": {"type": "number", "minimum": 0.7, "maximum": 20},
                "minItems": 1,
                "maxItems": 50,
                "uniqueItems": True,
            },
            "controllers": {
                "type": "array",
                "items": {"type": "string"},
                "minItems": 1,
                "uniqueItems": True,
            },
        },
        "required": ["duration", "radii", "controllers"],
    }

    def environments(self, cfg: dict[str, Any], **_: Any) -> list[Environment]:
        return [tank_environment(r) for r in cfg["tank"]["radii"]]

    def parse(self, cfg: dict[str, Any], arg: str) -> Environment:
        try:
            return tank_environment(float(arg))
        except ValueError:
            raise ValueError(
                f"malformed environment 'tank:{arg}': {self.syntax}"
            ) from None


TANK = environments.register(CircularTank())
