"""The screening's points as configs, and what each point runs (SPEC §12).

* :func:`point_configs` -- each point is a config, the base with the point's values
  of the screened keys and the screening's scale (:func:`point_overlays`), given a
  results tree ``results/screening/points/<point>/`` by the readings' machinery
  (:func:`shcsnake.readings.tree_configs`): a stage whose key a point does not change
  is shared with the tree that makes it. The learned gait is the one exception: every
  point reuses the base tree's learned weights.
* :func:`run_plan`, :func:`run_file` -- the controllers each point runs itself, and
  the file that holds a point's runs of a controller.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from shcsnake import layout
from shcsnake.screening.design import (
    ScreeningError,
    design,
    parameters,
    screening_section,
)

__all__ = ["POINTS_DIR", "point_configs", "point_overlays", "run_file", "run_plan"]

#: Where the points' results trees lie, under the results root.
POINTS_DIR = layout.SCREENING_POINTS


def _set(tree: dict[str, Any], key: str, value: Any) -> None:
    parts = key.split(".")
    for part in parts[:-1]:
        tree = tree.setdefault(part, {})
    tree[parts[-1]] = value


def point_overlays(
    cfg: Mapping[str, Any], table: pd.DataFrame | None = None
) -> dict[str, dict[str, Any]]:
    """Each point's overlay of the config: its screened keys and the screening's scale."""
    params = parameters(cfg)
    table = design(cfg) if table is None else table
    n = int(screening_section(cfg)["n_channels"])
    out = {}
    for row in table.to_dict("records"):
        overlay: dict[str, Any] = {}
        for q in params:
            _set(overlay, q.key, _plain(row[q.key]))
        _set(overlay, "uneven.n_channels", n)
        _set(overlay, "uneven.shards", 1)
        out[str(row["point"])] = overlay
    return out


def _plain(v: Any) -> Any:
    """A design cell as a plain Python value (a config holds no numpy scalars)."""
    if isinstance(v, np.generic):
        return v.item()
    return v


def point_configs(
    cfg: Mapping[str, Any], root: str = "results"
) -> dict[str, dict[str, Any]]:
    """The config of every point, validated (its contact and channel generator too),
    with its results tree.

    The readings' machinery (:func:`shcsnake.readings.tree_configs`) gives each point
    the tree ``<root>/screening/points/<point>`` and sends every stage whose key it
    does not change to the tree that makes it. The learning always comes from the
    base's tree ``root``: the points reuse the base's learned gait (module docstring).
    """
    from shcsnake.channels import channel_params
    from shcsnake.config import ConfigError, validate_config
    from shcsnake.contact import pack
    from shcsnake.readings import tree_configs

    base = copy.deepcopy(dict(cfg))
    base.pop("tree", None)
    out = tree_configs(base, point_overlays(cfg), root, subdir=POINTS_DIR)
    for name, point in out.items():
        point["tree"]["from"]["learning"] = root
        try:  # a config that validates, with walls and channels that can be built
            validate_config(point)
            pack(point["contact"])
            channel_params(point["uneven"])
        except (ConfigError, ValueError) as exc:
            raise ScreeningError(f"screening point {name}: {exc}") from None
    return out


def run_plan(
    points: Mapping[str, Mapping[str, Any]], controllers: Sequence[str]
) -> dict[str, list[str]]:
    """The controllers each point runs itself: those whose uneven stage key no earlier
    tree has (:func:`shcsnake.readings.tree_source`). A step that moves only the
    serpenoid's tactile gain reruns serpenoid (+T) alone; the others' runs are the
    previous point's. Points that run nothing are left out."""
    from shcsnake.readings import tree_source

    out = {}
    for name, cfg in points.items():
        own = cfg["tree"]["results"]
        mine = [c for c in controllers if tree_source(dict(cfg), "uneven", c) == own]
        if mine:
            out[name] = mine
    return out


def run_file(
    points: Mapping[str, Mapping[str, Any]], name: str, controller: str
) -> str:
    """The file holding point ``name``'s uneven runs of ``controller``: the screening
    runs file (:data:`shcsnake.layout.SCREENING_RUNS`) of the point tree that makes
    them, or the run table of another tree (the default's) that does."""
    from shcsnake.readings import tree_path, tree_source

    cfg = dict(points[name])
    tree = tree_source(cfg, "uneven", controller)
    if tree in {p["tree"]["results"] for p in points.values()}:
        return f"{tree}/{layout.SCREENING_RUNS}"
    return tree_path(cfg, layout.runs("uneven", controller))
