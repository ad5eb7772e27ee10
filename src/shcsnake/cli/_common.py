"""Helpers shared by the sub-commands: config options, JSON output, check functions."""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from shcsnake.cli import UsageError
from shcsnake.config import load_config

__all__ = ["add_config_options", "config_from_args", "positive_float", "to_json"]


def add_config_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--config", metavar="FILE", help="config YAML (default: the paper's)"
    )
    p.add_argument(
        "--set",
        metavar="KEY=VALUE",
        action="append",
        default=[],
        help="override a dotted config key, e.g. --set shc.x_min=0.0005 (repeatable)",
    )
    p.add_argument("--seed", type=int, help="override the config's root seed")


def config_from_args(args: argparse.Namespace) -> dict[str, Any]:
    overrides = list(args.set)
    if getattr(args, "seed", None) is not None:
        if args.seed < 0:
            raise UsageError(f"--seed must be a non-negative integer, got {args.seed}")
        overrides.append(f"seed={args.seed}")
    return load_config(args.config, overrides)


def positive_float(name: str, value: float) -> float:
    if not (math.isfinite(value) and value > 0):
        raise UsageError(f"{name} must be a positive number, got {value}")
    return value


def _clean(v: Any) -> Any:
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, list | tuple):
        return [_clean(x) for x in v]
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if hasattr(v, "item"):
        return _clean(v.item())
    return v


def to_json(obj: dict[str, Any]) -> str:
    """One line of strict JSON (NaN and inf become null)."""
    return json.dumps(_clean(obj), separators=(", ", ": "))
