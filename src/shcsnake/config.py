"""Configuration: load, validate against the JSON schema, dotted overrides, stable hash.

The default configuration is ``config/config.yaml`` (shipped inside the package as
``shcsnake/data/config.yaml``). A config file given to :func:`load_config` is an
*overlay*: it holds only the keys that differ from the default (``config/quick.yaml``),
merged over it as Snakemake merges ``--configfile`` over the Snakefile's configfile
(mappings key by key, any other value replaced). A complete config is an overlay too.
The schema ``workflow/schemas/config.schema.yaml`` is the same file Snakemake validates
with ``snakemake.utils.validate``.
"""

from __future__ import annotations

import copy
import hashlib
import json
from importlib import resources
from pathlib import Path
from typing import Any

import jsonschema
import yaml

__all__ = [
    "SIMULATION_SECTIONS",
    "ConfigError",
    "apply_overrides",
    "config_hash",
    "default_config_path",
    "load_config",
    "load_schema",
    "merge_config",
    "parse_override",
    "validate_config",
]


#: The config sections that change a simulation: the model and its controllers. A run
#: depends on these, the root ``seed`` and its experiment's section; nothing else.
SIMULATION_SECTIONS = (
    "robot",
    "fluid",
    "motor",
    "sim",
    "serpenoid",
    "shc",
    "contact",
    "controllers",
    "metrics",
)


class ConfigError(ValueError):
    """A configuration file, key or value is unusable; the message names it."""


def default_config_path() -> Path:
    """Path of the packaged default configuration (the paper's full scale)."""
    return Path(str(resources.files("shcsnake") / "data" / "config.yaml"))


def load_schema() -> dict[str, Any]:
    """The JSON schema of the configuration."""
    text = (resources.files("shcsnake") / "data" / "config.schema.yaml").read_text()
    return yaml.safe_load(text)


def validate_config(cfg: dict[str, Any]) -> dict[str, Any]:
    """Validate ``cfg`` against the schema; raise :class:`ConfigError` naming the key."""
    validator = jsonschema.Draft202012Validator(load_schema())
    errors = sorted(validator.iter_errors(cfg), key=lambda e: list(e.absolute_path))
    if errors:
        err = errors[0]
        where = ".".join(str(p) for p in err.absolute_path) or "<top level>"
        raise ConfigError(f"invalid config at '{where}': {err.message}")
    _check_cross_fields(cfg)
    return cfg


def _check_cross_fields(cfg: dict[str, Any]) -> None:
    if len(cfg["robot"]["half_length"]) != len(cfg["robot"]["mass"]):
        raise ConfigError("robot.half_length and robot.mass must have the same length")
    c = cfg["contact"]
    if not c["v1"] > c["v0"]:
        raise ConfigError(f"contact.v1 ({c['v1']}) must exceed contact.v0 ({c['v0']})")
    if not cfg["shc"]["x_min"] < cfg["shc"]["x_max"]:
        raise ConfigError("shc.x_min must be below shc.x_max")
    s = cfg["straight"]
    if s["width_max"] < s["width_min"]:
        raise ConfigError("straight.width_max must be >= straight.width_min")
    u = cfg["uneven"]
    if u["width_max"] <= u["width_min"]:
        raise ConfigError("uneven.width_max must exceed uneven.width_min")


def parse_override(text: str) -> tuple[str, Any]:
    """Parse ``KEY=VALUE`` (VALUE in YAML syntax) into a dotted key and a value."""
    if "=" not in text:
        raise ConfigError(f"malformed --set '{text}': expected KEY=VALUE")
    key, raw = text.split("=", 1)
    key = key.strip()
    if not key:
        raise ConfigError(f"malformed --set '{text}': empty key")
    try:
        value = yaml.safe_load(raw)
    except yaml.YAMLError as exc:
        raise ConfigError(f"malformed value for '{key}': {raw!r} ({exc})") from None
    if isinstance(value, str):  # YAML 1.1 reads "1e-9" as a string
        try:
            value = float(value)
        except ValueError:
            pass
    return key, value


def apply_overrides(cfg: dict[str, Any], overrides: list[str]) -> dict[str, Any]:
    """Return a copy of ``cfg`` with dotted ``KEY=VALUE`` overrides applied.

    Unknown keys are rejected (the key must already exist in the config); the type
    is checked afterwards by :func:`validate_config`.
    """
    out = copy.deepcopy(cfg)
    for item in overrides:
        key, value = parse_override(item)
        node = out
        parts = key.split(".")
        for p in parts[:-1]:
            if not isinstance(node, dict) or p not in node:
                raise ConfigError(f"unknown config key '{key}'")
            node = node[p]
        if not isinstance(node, dict) or parts[-1] not in node:
            raise ConfigError(f"unknown config key '{key}'")
        old = node[parts[-1]]
        if isinstance(old, bool) != isinstance(value, bool) or (
            isinstance(old, int | float) and not isinstance(value, int | float)
        ):
            raise ConfigError(
                f"malformed value for '{key}': {value!r} (expected {type(old).__name__})"
            )
        if (
            isinstance(old, float)
            and isinstance(value, int)
            and not isinstance(value, bool)
        ):
            value = float(value)
        node[parts[-1]] = value
    return out


def merge_config(base: dict[str, Any], overlay: dict[str, Any]) -> dict[str, Any]:
    """``base`` with ``overlay`` merged over it: mappings key by key, other values replaced.

    The semantics of Snakemake's ``--configfile`` over the Snakefile's ``configfile:``.

    >>> merge_config({"a": {"x": 1, "y": 2}, "b": [1]}, {"a": {"y": 3}, "b": [4, 5]})
    {'a': {'x': 1, 'y': 3}, 'b': [4, 5]}
    """
    out = copy.deepcopy(base)
    for key, value in overlay.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge_config(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _read_yaml(p: Path) -> dict[str, Any]:
    try:
        cfg = yaml.safe_load(p.read_text())
    except FileNotFoundError:
        raise ConfigError(f"config file not found: {p}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"config file {p} is not valid YAML: {exc}") from None
    if not isinstance(cfg, dict):
        raise ConfigError(f"config file {p} must hold a mapping")
    return cfg


def load_config(
    path: str | Path | None = None, overrides: list[str] | None = None
) -> dict[str, Any]:
    """The packaged paper config with the overlay ``path`` and ``overrides``, validated."""
    cfg = _read_yaml(default_config_path())
    if path is not None:
        cfg = merge_config(cfg, _read_yaml(Path(path)))
    cfg = apply_overrides(cfg, overrides or [])
    return validate_config(cfg)


def config_hash(cfg: dict[str, Any]) -> str:
    """Stable 12-hex-digit hash of a config (key order does not matter)."""
    blob = json.dumps(cfg, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(blob.encode()).hexdigest()[:12]
