"""The paper's readings (SPEC §10) as config overlays, and the work a reading can share.

A *reading* is one literal way to read words of the paper that allow more than one
model. Each is an overlay ``config/readings/<name>.yaml`` (keys that differ from the
default config, opening with the quoted words as comments); ``snakemake sensitivity``
runs the pipeline under each into ``results/readings/<name>/``.

A reading shares every result it cannot change: :func:`stage_key` condenses what a
stage's outputs depend on, and :func:`tree_config` gives the reading's config a
``tree`` section that names, for each stage (and, for the simulations, each
controller), the results tree its outputs come from: the default tree when the keys
agree, the reading's own tree otherwise. So a metrics reading reruns no simulation
(the run rows keep the integrals Eqs. 19-20 are evaluated from), a contact reading
regenerates no channel, and learning reruns only for readings that change open-water
physics or the learning itself.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import yaml

from shcsnake.channels import CHANNEL_PARAM_KEYS
from shcsnake.config import SIMULATION_SECTIONS, config_hash, merge_config

__all__ = [
    "METRIC_READING_KEYS",
    "SIMULATED",
    "STAGES",
    "load_readings",
    "stage_key",
    "tree_config",
    "tree_path",
    "tree_source",
]

#: Stages whose outputs a reading can share with the default tree.
STAGES = ("channels", "learning", "open_water", "straight", "uneven")
#: The stages that simulate each controller (their outputs are per controller).
SIMULATED = ("open_water", "straight", "uneven")
#: metrics keys that are applied to finished runs (``metrics.apply_readings``).
METRIC_READING_KEYS = ("v_avg_divisor", "cot_distance")
#: ``learning`` keys that do not change the weights it learns.
_LEARNING_OUTPUT_KEYS = ("weights_file",)


def load_readings(directory: str | Path) -> dict[str, dict[str, Any]]:
    """The overlays ``<directory>/*.yaml`` by name (the file stem), sorted by name."""
    out: dict[str, dict[str, Any]] = {}
    for path in sorted(Path(directory).glob("*.yaml")):
        overlay = yaml.safe_load(path.read_text()) or {}
        if not isinstance(overlay, dict):
            raise ValueError(f"reading {path} must hold a mapping of config keys")
        if not path.stem.isidentifier():
            raise ValueError(f"reading name {path.stem!r} must be a Python identifier")
        out[path.stem] = overlay
    return out


def _physics(cfg: dict[str, Any], walls: bool) -> dict[str, Any]:
    """The model sections a simulation reads (contact only where there are walls)."""
    out = {s: cfg[s] for s in SIMULATION_SECTIONS if walls or s != "contact"}
    out["metrics"] = {
        k: v for k, v in cfg["metrics"].items() if k not in METRIC_READING_KEYS
    }
    return out


def stage_key(cfg: dict[str, Any], stage: str, controller: str | None = None) -> str:
    """Hash of everything the outputs of ``stage`` (for ``controller``) depend on.

    Two configs with the same key give byte-identical outputs for that stage.
    """
    if stage == "channels":
        u = cfg["uneven"]
        deps: dict[str, Any] = {
            "seed": cfg["seed"],
            "n": u["n_channels"],
            "geometry": {k: u[k] for k in CHANNEL_PARAM_KEYS if k in u},
        }
    elif stage == "learning":
        learning = {
            k: v for k, v in cfg["learning"].items() if k not in _LEARNING_OUTPUT_KEYS
        }
        deps = {"physics": _physics(cfg, walls=False), "seed": cfg["seed"]}
        deps["learning"] = learning
    elif stage in SIMULATED:
        if controller is None:
            raise ValueError(f"stage {stage!r} needs a controller")
        deps = {
            "physics": _physics(cfg, walls=stage != "open_water"),
            "seed": cfg["seed"],
            "experiment": cfg[stage],
        }
        if cfg["controllers"][controller].get("weights") == "learned":
            deps["learning"] = stage_key(cfg, "learning")
        if stage == "uneven":
            deps["channels"] = stage_key(cfg, "channels")
    else:
        raise ValueError(f"unknown stage {stage!r} (one of {', '.join(STAGES)})")
    return config_hash(deps)


def tree_config(
    base: dict[str, Any],
    overlay: dict[str, Any],
    results: str,
    base_results: str = "results",
) -> dict[str, Any]:
    """The config of a reading: ``overlay`` over ``base``, with its ``tree`` section.

    ``tree.results`` is the reading's results tree; ``tree.from`` maps each shared stage
    (``channels``, ``learning``) and simulated ``stage/controller`` to ``base_results``
    when the reading cannot change it. The learned controllers read the weights of the
    tree their learning comes from (``learning.weights_file``).
    """
    cfg = merge_config(copy.deepcopy(base), overlay)
    cfg.pop("tree", None)
    shared: dict[str, str] = {}
    for stage in ("channels", "learning"):
        if stage_key(cfg, stage) == stage_key(base, stage):
            shared[stage] = base_results
    for stage in SIMULATED:
        for c in cfg[stage]["controllers"]:
            if c in base["controllers"] and stage_key(cfg, stage, c) == stage_key(
                base, stage, c
            ):
                shared[f"{stage}/{c}"] = base_results
    learning_tree = shared.get("learning", results)
    cfg["learning"]["weights_file"] = f"{learning_tree}/learning/weights.json"
    cfg["tree"] = {"results": results, "from": shared}
    return cfg


def tree_source(cfg: dict[str, Any], stage: str, controller: str | None = None) -> str:
    """The results tree that makes ``stage``'s outputs (of ``controller``) for ``cfg``.

    Without a ``tree`` section (the default config): ``results``.
    """
    tree = cfg.get("tree") or {}
    key = f"{stage}/{controller}" if controller else stage
    return tree.get("from", {}).get(key, tree.get("results", "results"))


def tree_path(cfg: dict[str, Any], rel: str, root: str | None = None) -> str:
    """Path of the results file ``rel`` (relative to a tree) in the tree that makes it.

    ``root`` replaces the config's own tree (``--results`` of a command) for the files
    the reading makes itself.

    >>> cfg = {"tree": {"results": "r/x", "from": {"channels": "r", "uneven/a": "r"}}}
    >>> [tree_path(cfg, p) for p in ("channels/u.parquet", "uneven/a/shard0.parquet",
    ...                              "uneven/b.parquet", "runs.parquet")]
    ['r/channels/u.parquet', 'r/uneven/a/shard0.parquet', 'r/x/uneven/b.parquet', 'r/x/runs.parquet']
    """
    tree = cfg.get("tree") or {}
    own = root if root is not None else tree.get("results", "results")
    stage, _, rest = rel.partition("/")
    if stage in SIMULATED and rest:
        name = rest.split("/")[0].split(".")[0].removesuffix("_series")
        src = tree_source(cfg, stage, name)
    elif stage in ("channels", "learning"):
        src = tree_source(cfg, stage)
    else:
        return f"{own}/{rel}"
    return f"{own}/{rel}" if src == tree.get("results", "results") else f"{src}/{rel}"
