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
import math
import re
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

__all__ = [
    "SIMULATION_SECTIONS",
    "ConfigError",
    "apply_overrides",
    "coerce_to_schema",
    "config_hash",
    "default_config_path",
    "load_config",
    "load_plugins",
    "load_schema",
    "merge_config",
    "parse_override",
    "read_yaml",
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


#: The experiment sections, each with its own list of controllers.
EXPERIMENTS = ("open_water", "straight", "uneven", "future")


class ConfigError(ValueError):
    """A configuration file, key or value is unusable; the message names it."""


# YAML 1.1 (PyYAML, Snakemake) reads a float without a dot, ``1e-9``, as a string;
# YAML 1.2 and JSON read it as a number, and so does shcsnake.
_EXPONENT_FLOAT = re.compile(r"^[-+]?[0-9][0-9_]*[eE][-+]?[0-9]+$")


# libyaml's parser where PyYAML has it (~10x faster to read the config and its schema)
_SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _Loader(_SAFE_LOADER):  # type: ignore[misc, valid-type]
    """PyYAML's safe loader that also reads ``1e-9`` (no dot) as a float."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float", _EXPONENT_FLOAT, list("-+0123456789")
)


def _schema_types(schema: dict[str, Any]) -> set[str]:
    """The JSON types ``schema`` allows, its ``oneOf``/``anyOf`` branches included."""
    kind = schema.get("type", [])
    types = {kind} if isinstance(kind, str) else set(kind)
    for branch in schema.get("oneOf", []) + schema.get("anyOf", []):
        types |= _schema_types(branch)
    return types


def _coerce_scalar(text: str, schema: dict[str, Any]) -> Any:
    """``text`` read as YAML when that gives a value of a type ``schema`` allows."""
    types = _schema_types(schema)
    if "string" in types or not types & {"integer", "number", "boolean"}:
        return text
    try:
        value = _yaml_load(text)
    except yaml.YAMLError:
        return text
    if isinstance(value, bool):
        return value if "boolean" in types else text
    if isinstance(value, int) and types & {"integer", "number"}:
        return value
    if isinstance(value, float) and "number" in types:
        return value
    return text


def coerce_to_schema(
    node: Any, schema: dict[str, Any], root: dict[str, Any] | None = None
) -> Any:
    """``node`` with each string made the integer, number or boolean ``schema`` wants.

    Snakemake's ``--config KEY=VALUE`` reads the values inside a nested VALUE as
    strings (``--config "uneven={shards: 5}"`` gives ``'5'``), and YAML 1.1 reads
    ``1e-9`` as one. A string is read as YAML where the schema says integer, number
    or boolean and the result has that type; anything else is left for the schema's
    validation to report.

    >>> schema = {"properties": {"uneven": {"properties": {"shards": {"type": "integer"}}}}}
    >>> coerce_to_schema({"uneven": {"shards": "5"}}, schema)
    {'uneven': {'shards': 5}}
    """
    root = schema if root is None else root
    ref = schema.get("$ref", "")
    if ref.startswith("#/$defs/"):  # the shared definitions (one controller entry)
        schema = root.get("$defs", {}).get(ref.removeprefix("#/$defs/"), {})
    if isinstance(node, dict):
        props = schema.get("properties", {})
        extra = schema.get("additionalProperties")
        default = extra if isinstance(extra, dict) else {}
        return {
            k: coerce_to_schema(v, props.get(k, default), root) for k, v in node.items()
        }
    if isinstance(node, list):
        items = schema.get("items")
        items = items if isinstance(items, dict) else {}
        return [coerce_to_schema(v, items, root) for v in node]
    if isinstance(node, str):
        return _coerce_scalar(node, schema)
    return node


def _yaml_load(text: str) -> Any:
    return yaml.load(text, Loader=_Loader)  # noqa: S506 (a SafeLoader subclass)


def default_config_path() -> Path:
    """Path of the packaged default configuration (the paper's full scale)."""
    return Path(str(resources.files("shcsnake") / "data" / "config.yaml"))


def load_schema() -> dict[str, Any]:
    """The JSON schema of the configuration."""
    text = (resources.files("shcsnake") / "data" / "config.schema.yaml").read_text()
    return yaml.load(text, Loader=_SAFE_LOADER)  # noqa: S506 (a safe loader)


def _check_finite(node: Any, where: str = "") -> None:
    """Reject NaN and infinity anywhere in ``node``, naming the key."""
    if isinstance(node, float) and not math.isfinite(node):
        raise ConfigError(f"invalid config at '{where}': {node} is not a finite number")
    if isinstance(node, dict):
        for key, value in node.items():
            _check_finite(value, f"{where}.{key}" if where else str(key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            _check_finite(value, f"{where}[{i}]")


def validate_config(cfg: dict[str, Any]) -> dict[str, Any]:
    """Validate ``cfg``: finite numbers, the schema, then the cross-field rules.

    Raises :class:`ConfigError` naming the key and the problem.
    """
    _check_finite(cfg)
    import jsonschema  # here, not at import: it costs ~0.1 s of every start-up

    validator = jsonschema.Draft202012Validator(load_schema())
    errors = sorted(validator.iter_errors(cfg), key=lambda e: list(e.absolute_path))
    if errors:
        err = errors[0]
        where = ".".join(str(p) for p in err.absolute_path) or "<top level>"
        raise ConfigError(f"invalid config at '{where}': {err.message}")
    _check_cross_fields(cfg)
    return cfg


def _check_cross_fields(cfg: dict[str, Any]) -> None:
    """The rules between keys, so that a config that validates also runs."""
    if len(cfg["robot"]["half_length"]) != len(cfg["robot"]["mass"]):
        raise ConfigError("robot.half_length and robot.mass must have the same length")
    c = cfg["contact"]
    if not c["v1"] > c["v0"]:
        raise ConfigError(f"contact.v1 ({c['v1']}) must exceed contact.v0 ({c['v0']})")
    h = cfg["shc"]
    if not h["x_min"] < h["x_max"]:
        raise ConfigError(
            f"shc.x_min ({h['x_min']}) must be below shc.x_max ({h['x_max']})"
        )
    width = 2 * cfg["robot"]["e1"]
    s, u = cfg["straight"], cfg["uneven"]
    for key, value in (
        ("straight.width_min", s["width_min"]),
        ("uneven.width_min", u["width_min"]),
        ("uneven.lead_in_width", u["lead_in_width"]),
    ):
        if not value > width:
            raise ConfigError(
                f"{key} ({value}) must exceed the robot width 2 robot.e1 ({width:g})"
            )
    if s["width_max"] < s["width_min"]:
        raise ConfigError("straight.width_max must be >= straight.width_min")
    _check_series_width(s)
    if u["width_max"] <= u["width_min"]:
        raise ConfigError("uneven.width_max must exceed uneven.width_min")
    if not u["length"] > u["lead_in_length"]:
        raise ConfigError(
            f"uneven.length ({u['length']}) must exceed uneven.lead_in_length "
            f"({u['lead_in_length']})"
        )
    if u["shards"] > u["n_channels"]:
        raise ConfigError(
            f"uneven.shards ({u['shards']}) must not exceed uneven.n_channels "
            f"({u['n_channels']}): every shard needs a channel"
        )
    _check_controllers(cfg)
    learned = cfg["learning"]["controller"]
    if cfg["controllers"][learned]["family"] != "shc":
        raise ConfigError(
            f"learning.controller must be an SHC controller (its weights are learned), "
            f"got '{learned}' of family {cfg['controllers'][learned]['family']}"
        )


def load_plugins(cfg: dict[str, Any]) -> None:
    """Import the modules of ``cfg["plugins"]``; each registers what it adds."""
    import importlib

    for name in cfg.get("plugins", []):
        try:
            importlib.import_module(name)
        except ImportError as exc:
            raise ConfigError(f"plugins: cannot import '{name}' ({exc})") from None


def _check_controllers(cfg: dict[str, Any]) -> None:
    """Every controller's family is registered; every controller named is defined."""
    from shcsnake import control

    load_plugins(cfg)
    defined = cfg["controllers"]
    for name, spec in defined.items():
        if spec["family"] not in control.FAMILIES:
            raise ConfigError(
                f"controllers.{name}.family: unknown family '{spec['family']}' "
                f"(registered: {', '.join(control.FAMILIES)})"
            )
    named = [
        (f"{s}.controllers", c) for s in EXPERIMENTS for c in cfg[s]["controllers"]
    ]
    for key, name in named + [("learning.controller", cfg["learning"]["controller"])]:
        if name not in defined:
            raise ConfigError(
                f"{key}: unknown controller '{name}' (the controllers section defines "
                f"{', '.join(defined)})"
            )


def _check_series_width(s: dict[str, Any]) -> None:
    """straight.series_width must be one of the widths of the sweep (Fig. 8 needs it)."""
    k = (s["series_width"] - s["width_min"]) / s["width_step"]
    n = math.floor((s["width_max"] - s["width_min"]) / s["width_step"] + 1e-9)
    if not (-1e-6 < k < n + 1e-6 and abs(k - round(k)) < 1e-6):
        raise ConfigError(
            f"straight.series_width ({s['series_width']}) must be one of the widths "
            f"straight.width_min + k straight.width_step up to straight.width_max "
            f"({s['width_min']} ... {s['width_max']} in steps of {s['width_step']})"
        )


def parse_override(text: str) -> tuple[str, Any]:
    """Parse ``KEY=VALUE`` (VALUE in YAML syntax) into a dotted key and a value."""
    if "=" not in text:
        raise ConfigError(f"malformed --set '{text}': expected KEY=VALUE")
    key, raw = text.split("=", 1)
    key = key.strip()
    if not key:
        raise ConfigError(f"malformed --set '{text}': empty key")
    try:
        value = _yaml_load(raw)
    except yaml.YAMLError as exc:
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ConfigError(f"malformed value for '{key}': {raw!r} ({problem})") from None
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


def read_yaml(p: Path) -> dict[str, Any]:
    """The mapping in the YAML file ``p``; a clear ConfigError when it has none."""
    from shcsnake.io import input_problem

    problem = input_problem(p)
    if problem:
        raise ConfigError(f"config file {p} {problem}")
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"config file not found: {p}") from None
    except IsADirectoryError:
        raise ConfigError(f"config file {p} is a directory") from None
    except UnicodeDecodeError:
        raise ConfigError(f"config file {p} is not text (UTF-8)") from None
    except OSError as exc:
        raise ConfigError(f"cannot read config file {p}: {exc.strerror}") from None
    try:
        cfg = _yaml_load(text)
    except yaml.YAMLError as exc:
        problem = _yaml_problem(exc)
        raise ConfigError(f"config file {p} is not valid YAML: {problem}") from None
    if not isinstance(cfg, dict):
        raise ConfigError(f"config file {p} must hold a mapping")
    return cfg


def _yaml_problem(exc: yaml.YAMLError) -> str:
    """One line: where in the file and what is wrong."""
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    if mark is None:
        return problem
    return f"line {mark.line + 1}, column {mark.column + 1}: {problem}"


def load_config(
    path: str | Path | None = None, overrides: list[str] | None = None
) -> dict[str, Any]:
    """The packaged paper config with the overlay ``path`` and ``overrides``, validated."""
    cfg = read_yaml(default_config_path())
    if path is not None:
        cfg = merge_config(cfg, read_yaml(Path(path)))
    cfg = apply_overrides(cfg, overrides or [])
    return validate_config(cfg)


def config_hash(cfg: dict[str, Any]) -> str:
    """Stable 12-hex-digit hash of a config (key order does not matter)."""
    blob = json.dumps(cfg, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(blob.encode()).hexdigest()[:12]
