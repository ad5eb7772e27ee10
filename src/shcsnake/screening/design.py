"""The screening's parameters and its Morris design (SPEC §12; docs/screening.md).

* :class:`Parameter`, :func:`parameters` -- the screened config keys of
  ``screening.parameters``, each on the unit interval: a level j of p maps to a value
  on a linear or logarithmic scale between its ``low`` and ``high``, or to one of its
  ``values``.
* :func:`design` -- SALib's Morris design (:func:`SALib.sample.morris.sample`, r
  trajectories of k + 1 points on a p-level grid), seeded from the config's seed
  through :mod:`shcsnake.seeds` (namespace ``screening``, key (12, 0)), plus the base
  point (the config itself); :func:`point_names` names its points.
* :func:`config_reads` -- the config fields the design and the report read.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from shcsnake import seeds

__all__ = [
    "BASE_POINT",
    "BOOTSTRAP_ID",
    "DESIGN_ID",
    "SCALE_KEYS",
    "Parameter",
    "ScreeningError",
    "config_reads",
    "design",
    "parameters",
    "point_names",
    "problem",
    "screening_section",
]

#: The name of the base point: the config itself, at the screening's scale.
BASE_POINT = "base"
#: The keys every point sets besides the screened ones: the screening's scale.
SCALE_KEYS = ("uneven.n_channels", "uneven.shards")
#: Spawn-key ids of the screening namespace: the design, the bootstrap of mu*.
DESIGN_ID, BOOTSTRAP_ID = 0, 1


class ScreeningError(ValueError):
    """A screening section, design or table that cannot be used; the message names it."""


# ------------------------------------------------------------------ the parameters


def _get(cfg: Mapping[str, Any], key: str) -> Any:
    node: Any = cfg
    for part in key.split("."):
        if not isinstance(node, Mapping) or part not in node:
            raise ScreeningError(f"screening.parameters: unknown config key '{key}'")
        node = node[part]
    return node


@dataclass(frozen=True)
class Parameter:
    """One screened config key: a range (``low``, ``high``, ``scale``) or ``values``."""

    key: str
    low: float = math.nan
    high: float = math.nan
    scale: str = "lin"
    values: tuple[Any, ...] = ()

    @classmethod
    def from_spec(cls, spec: Mapping[str, Any], cfg: Mapping[str, Any]) -> Parameter:
        """A parameter of ``screening.parameters``, checked against ``cfg``."""
        key = str(spec["key"])
        default = _get(cfg, key)
        if "values" in spec:
            values = tuple(spec["values"])
            if len(set(map(repr, values))) != len(values):
                raise ScreeningError(f"screening.parameters: {key} repeats a value")
            return cls(key, values=values)
        low, high, scale = float(spec["low"]), float(spec["high"]), str(spec["scale"])
        if isinstance(default, bool) or not isinstance(default, int | float):
            raise ScreeningError(
                f"screening.parameters: {key} is not a number ({default!r}): give "
                "it values instead of a range"
            )
        if not high > low:
            raise ScreeningError(
                f"screening.parameters: {key} needs low < high, got {low}, {high}"
            )
        if scale == "log" and not low > 0:
            raise ScreeningError(
                f"screening.parameters: {key} on a log scale needs low > 0, got {low}"
            )
        return cls(key, low, high, scale)

    def value(self, level: int, levels: int) -> Any:
        """The value at grid level ``level`` of ``levels`` (0 ... levels - 1).

        >>> Parameter("a.b", 1.0, 100.0, "log").value(1, 3)
        10.000000000000002
        >>> [Parameter("a.c", values=("x", 0.5)).value(j, 4) for j in range(4)]
        ['x', 'x', 0.5, 0.5]
        """
        if not 0 <= level < levels:
            raise ScreeningError(f"level {level} outside 0 ... {levels - 1}")
        if self.values:  # the levels split evenly among the values
            return self.values[level * len(self.values) // levels]
        if level == 0:
            return self.low
        if level == levels - 1:
            return self.high
        f = level / (levels - 1)
        if self.scale == "log":
            a, b = math.log(self.low), math.log(self.high)
            return math.exp(a + f * (b - a))
        return self.low + f * (self.high - self.low)

    def describe(self) -> str:
        """The range in words (docs, summary)."""
        if self.values:
            return "{" + ", ".join(str(v) for v in self.values) + "}"
        return f"{self.low:.4g} – {self.high:.4g} ({self.scale})"


def parameters(cfg: Mapping[str, Any]) -> list[Parameter]:
    """The screened parameters of ``cfg["screening"]``, in design order."""
    section = screening_section(cfg)
    params = [Parameter.from_spec(s, cfg) for s in section["parameters"]]
    keys = [p.key for p in params]
    if len(set(keys)) != len(keys):
        raise ScreeningError(f"screening.parameters: a key is given twice ({keys})")
    clash = [k for k in keys if k in SCALE_KEYS]
    if clash:
        raise ScreeningError(
            f"screening.parameters: {clash[0]} is the screening's scale, not a "
            "parameter (screening.n_channels sets it)"
        )
    return params


def config_reads(cfg: Mapping[str, Any]) -> tuple[str, ...]:
    """The config fields the design and the report read (their rerun param,
    :func:`shcsnake.stages.fields_key`): the seed, the screening section, the base's
    values of the screened keys and the uneven controllers and duration they name."""
    section = cfg.get("screening") or {}
    keys = [str(p["key"]) for p in section.get("parameters", [])]
    return ("seed", "screening", "uneven.controllers", "uneven.duration", *keys)


def screening_section(cfg: Mapping[str, Any]) -> Mapping[str, Any]:
    """The config's ``screening`` section (:class:`ScreeningError` without one)."""
    section = cfg.get("screening")
    if not section:
        raise ScreeningError("the config has no screening section")
    return section


def problem(params: Sequence[Parameter]) -> dict[str, Any]:
    """SALib's problem: every parameter on the unit interval (its grid levels)."""
    return {
        "num_vars": len(params),
        "names": [p.key for p in params],
        "bounds": [[0.0, 1.0]] * len(params),
    }


# ---------------------------------------------------------------------- the design


def _levels(cfg: Mapping[str, Any], params: Sequence[Parameter]) -> np.ndarray:
    """SALib's Morris design as grid levels: (r (k + 1), k) integers in 0 ... p - 1."""
    from SALib.sample.morris import sample

    section = screening_section(cfg)
    p = int(section["levels"])
    rng = seeds.rng(int(cfg["seed"]), "screening", DESIGN_ID)
    x = sample(problem(params), int(section["trajectories"]), num_levels=p, seed=rng)
    # the design's values are exact multiples of 1/(p - 1); keep them as integers
    level = np.rint(x * (p - 1))
    if np.abs(x * (p - 1) - level).max() > 1e-9:
        raise ScreeningError("SALib's design is off its grid (unexpected)")
    return level.astype(np.int64)


def point_names(cfg: Mapping[str, Any]) -> list[str]:
    """The points of the design: the base, then ``p000`` ... in SALib's order."""
    section = screening_section(cfg)
    n = int(section["trajectories"]) * (len(section["parameters"]) + 1)
    width = max(3, len(str(n - 1)))
    return [BASE_POINT] + [f"p{i:0{width}d}" for i in range(n)]


def design(cfg: Mapping[str, Any]) -> pd.DataFrame:
    """The points: one row each, the base first, then SALib's trajectories.

    Columns ``point``, ``trajectory``, ``step`` (-1 for the base), ``changed`` (the key
    a trajectory's step moved; empty at its first point and the base), then for every
    parameter its value (column named by the key) and its grid level (``level:KEY``,
    -1 for the base, whose values are the config's own).
    """
    params = parameters(cfg)
    levels = _levels(cfg, params)
    p = int(screening_section(cfg)["levels"])
    k = len(params)
    names = point_names(cfg)
    rows = [
        {
            "point": BASE_POINT,
            "trajectory": -1,
            "step": -1,
            "changed": "",
            **{q.key: _get(cfg, q.key) for q in params},
            **{f"level:{q.key}": -1 for q in params},
        }
    ]
    for i, row in enumerate(levels):
        step = i % (k + 1)
        changed = ""
        if step:
            moved = np.flatnonzero(row != levels[i - 1])
            if len(moved) != 1:
                raise ScreeningError("a step of SALib's design moves more than one key")
            changed = params[int(moved[0])].key
        rows.append(
            {
                "point": names[i + 1],
                "trajectory": i // (k + 1),
                "step": step,
                "changed": changed,
                **{q.key: q.value(int(j), p) for q, j in zip(params, row, strict=True)},
                **{f"level:{q.key}": int(j) for q, j in zip(params, row, strict=True)},
            }
        )
    return pd.DataFrame(rows)
