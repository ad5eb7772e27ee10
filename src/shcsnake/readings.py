"""The paper's readings (SPEC §10) as config overlays, and the work a reading can share.

A *reading* is one literal way to read words of the paper that allow more than one
model. Each is an overlay ``config/readings/<name>.yaml`` (keys that differ from the
default config, opening with the quoted words as comments); ``snakemake sensitivity``
runs the pipeline under each into ``results/readings/<name>/``.

A reading shares every result it cannot change: :func:`shcsnake.stages.stage_key`
condenses the config fields a stage's outputs depend on, and :func:`tree_configs` gives each reading's config a
``tree`` section that names, for each stage (and, for the simulations, each
controller), the results tree its outputs come from: the first tree with the same key
(the default tree, then the readings in name order), the reading's own tree otherwise.
So a metrics reading reruns no simulation (the run rows keep the integrals Eqs. 19-20
are evaluated from), a contact reading regenerates no channel and, unless it changes
``contact.substeps``, reruns neither open water nor the learning.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import yaml

from shcsnake import environments, layout
from shcsnake.config import merge_config
from shcsnake.stages import METRIC_READING_KEYS, stage_key

__all__ = [
    "METRIC_READING_KEYS",
    "load_readings",
    "stage_key",
    "tree_config",
    "tree_configs",
    "tree_path",
    "tree_source",
]

#: The name of the default config's tree in the sensitivity study.
DEFAULT_TREE = "default"


def load_readings(directory: str | Path) -> dict[str, dict[str, Any]]:
    """The overlays ``<directory>/*.yaml`` by name (the file stem), sorted by name."""
    out: dict[str, dict[str, Any]] = {}
    for path in sorted(Path(directory).glob("*.yaml")):
        overlay = yaml.safe_load(path.read_text()) or {}
        if not isinstance(overlay, dict):
            raise ValueError(f"reading {path} must hold a mapping of config keys")
        if not path.stem.isidentifier():
            raise ValueError(f"reading name {path.stem!r} must be a Python identifier")
        if path.stem == DEFAULT_TREE:
            raise ValueError(f"reading name {DEFAULT_TREE!r} is the default config's")
        out[path.stem] = overlay
    return out


def _units(cfg: dict[str, Any]) -> list[tuple[str, str | None]]:
    """The shareable units of a config: the channels of every channel experiment of
    the study, the learning and every (experiment of the study, controller it runs)."""
    exps = [
        e
        for e in environments.EXPERIMENTS.values()
        if e.in_study and e.config_section in cfg
    ]
    units: list[tuple[str, str | None]] = [
        (e.channels_stage, None) for e in exps if e.needs_channels
    ]
    units.append(("learning", None))
    return units + [(e.name, c) for e in exps for c in e.controllers(cfg)]


def tree_configs(
    base: dict[str, Any],
    overlays: dict[str, dict[str, Any]],
    root: str = "results",
    subdir: str = "readings",
) -> dict[str, dict[str, Any]]:
    """The config of every reading: its overlay over ``base``, with a ``tree`` section.

    ``tree.results`` is ``<root>/<subdir>/<name>`` (``subdir``: ``readings``, or
    ``screening/points`` for the points of the screening study, which are configs
    too); ``tree.from`` sends each unit (the
    channels, the learning, each simulated ``stage/controller``) whose :func:`stage_key`
    an earlier tree already has to the tree that makes it: the default tree ``root``
    first, then the readings in the order given. The learned controllers read the
    weights of the tree their learning comes from (the workflow's rule input). The
    ``tree`` section is where the outputs go, not a model parameter: no stage key reads
    it (:data:`shcsnake.layout.TREE_SCHEMA`).
    """
    makers = {(s, c, stage_key(base, s, c)): root for s, c in _units(base)}
    out = {}
    for name, overlay in overlays.items():
        results = f"{root}/{subdir}/{name}"
        cfg = merge_config(copy.deepcopy(base), overlay)
        cfg.pop("tree", None)
        shared: dict[str, str] = {}
        for stage, c in _units(cfg):
            key = (stage, c, stage_key(cfg, stage, c))
            tree = makers.setdefault(key, results)
            if tree != results:
                shared[f"{stage}/{c}" if c else stage] = tree
        cfg["tree"] = {"results": results, "from": shared}
        out[name] = cfg
    return out


def tree_config(
    base: dict[str, Any], overlay: dict[str, Any], name: str, root: str = "results"
) -> dict[str, Any]:
    """:func:`tree_configs` of one reading ``name`` (sharing with the default only)."""
    return tree_configs(base, {name: overlay}, root)[name]


def tree_source(cfg: dict[str, Any], stage: str, controller: str | None = None) -> str:
    """The results tree that makes ``stage``'s outputs (of ``controller``) for ``cfg``.

    Without a ``tree`` section (the default config): ``results``.
    """
    tree = cfg.get("tree") or {}
    key = f"{stage}/{controller}" if controller else stage
    return tree.get("from", {}).get(key, tree.get("results", layout.ROOT))


def tree_path(cfg: dict[str, Any], rel: str, root: str | None = None) -> str:
    """Path of the results file ``rel`` (relative to a tree) in the tree that makes it.

    ``root`` replaces the config's own tree (``--results`` of a command) for the files
    the reading makes itself.

    >>> cfg = {"tree": {"results": "r/x", "from": {"channels": "r", "uneven/a": "r"}}}
    >>> [tree_path(cfg, p) for p in ("channels/uneven.parquet", "uneven/a/shard0.parquet",
    ...                              "uneven/b.parquet", "runs.parquet")]
    ['r/channels/uneven.parquet', 'r/uneven/a/shard0.parquet', 'r/x/uneven/b.parquet', 'r/x/runs.parquet']
    >>> [tree_path(cfg, p) for p in ("replicates/2/uneven/a.parquet",
    ...                              "replicates/2/uneven/b.parquet", "replicates/2/claims.csv")]
    ['r/replicates/2/uneven/a.parquet', 'r/x/replicates/2/uneven/b.parquet', 'r/x/replicates/2/claims.csv']
    """
    tree = cfg.get("tree") or {}
    mine = tree.get("results", layout.ROOT)
    own = root if root is not None else mine
    made_by = layout.owner(rel)
    src = tree_source(cfg, *made_by) if made_by else None
    return f"{own}/{rel}" if src in (None, mine) else f"{src}/{rel}"
