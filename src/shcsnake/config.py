"""Configuration: load, validate against the JSON schema, dotted overrides, stable hash.

The default configuration is the packaged ``shcsnake/data/config.yaml``, the one file
of the defaults (``config/config.yaml``, the workflow's, is a copy a test keeps equal
to it; the schema's ``default`` of every key is checked against it too). A config file
given to :func:`load_config` is an *overlay*: it holds only the keys that differ from
the default (``config/quick.yaml``), merged over it as Snakemake merges
``--configfile`` over the Snakefile's configfile (mappings key by key, any other value
replaced). A complete config is an overlay too.

The schema a config is validated against (:func:`full_schema`) is the packaged
``shcsnake/data/config.schema.yaml`` with the fragments of what registers its own
config: each registered experiment's section (``Experiment.schema``), each controller
family's section and controller keys (its module's ``SCHEMA``,
``CONTROLLER_SCHEMA``) and the layout's placement of the outputs (``tree``,
:data:`shcsnake.layout.TREE_SCHEMA`). The config's ``plugins`` are imported first, so a
plugin's section validates like the paper's, and is required.
"""

from __future__ import annotations

import copy
import functools
import hashlib
import json
import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

__all__ = [
    "BUILTIN_PLUGINS",
    "EXTENSIONS",
    "MAX_CONFIG_BYTES",
    "MAX_CONFIG_DEPTH",
    "MAX_CONFIG_NODES",
    "MAX_WALL_VERTICES",
    "ConfigError",
    "Extension",
    "apply_overrides",
    "check_robot_width",
    "check_size",
    "check_wall_vertices",
    "coerce_to_schema",
    "config_hash",
    "config_overlay",
    "default_config_path",
    "effective_config_text",
    "ensure_effective_config",
    "extend",
    "families",
    "full_schema",
    "load_config",
    "load_plugins",
    "load_schema",
    "merge_config",
    "normalize_config",
    "parse_override",
    "read_yaml",
    "snakefile_config",
    "validate_config",
    "workflow_config",
]


class ConfigError(ValueError):
    """A configuration file, key or value is unusable; the message names it."""


# YAML 1.1 (PyYAML, Snakemake) reads a float without a dot, ``1e-9``, as a string;
# YAML 1.2 and JSON read it as a number, and so does shcsnake.
_EXPONENT_FLOAT = re.compile(r"^[-+]?[0-9][0-9_]*[eE][-+]?[0-9]+$")


# libyaml's parser where PyYAML has it (~10x faster to read the config and its schema)
_SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


#: A config file is at most this many bytes (config/config.yaml is under 10 kB), so a
#: huge file is refused before it is read rather than by a MemoryError.
MAX_CONFIG_BYTES = 1_000_000
#: At most this many values (mappings, lists and scalars, each alias counted as often
#: as it is used) and this many levels of nesting: the paper's config has 239 values
#: 5 levels deep. A YAML alias bomb (a kilobyte of nested aliases expanding to
#: billions of values) is refused after counting this many, before any other walk.
MAX_CONFIG_NODES = 100_000
MAX_CONFIG_DEPTH = 32


class _Loader(_SAFE_LOADER):  # type: ignore[misc, valid-type]
    """PyYAML's safe loader that also reads ``1e-9`` (no dot) as a float and refuses
    a key given twice in one mapping (naming it and its line)."""

    def construct_mapping(self, node, deep=False):  # type: ignore[no-untyped-def]
        seen: dict[Any, int] = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":  # `<<: *base` merges
                continue
            key = self.construct_object(key_node, deep=True)
            try:
                first = seen.get(key)
            except TypeError:  # an unhashable key: PyYAML's own error says so
                break
            if first is not None:
                raise yaml.constructor.ConstructorError(
                    None,
                    None,
                    f"duplicate key '{key}' (first given on line {first + 1})",
                    key_node.start_mark,
                )
            seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep=deep)


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float", _EXPONENT_FLOAT, list("-+0123456789")
)


def check_size(node: Any, what: str = "config") -> None:
    """Refuse a config of more than MAX_CONFIG_NODES values or MAX_CONFIG_DEPTH levels.

    Walks without recursion and stops at the limit, so an alias bomb (or a list that
    contains itself, ``&a [*a]``) costs at most MAX_CONFIG_NODES steps.
    """
    count = 0
    stack = [(node, 1)]
    while stack:
        item, depth = stack.pop()
        count += 1
        if count > MAX_CONFIG_NODES:
            raise ConfigError(
                f"{what} holds more than {MAX_CONFIG_NODES:,} values (YAML aliases "
                "expanding?); the paper's config has 239"
            )
        if depth > MAX_CONFIG_DEPTH:
            raise ConfigError(
                f"{what} is nested more than {MAX_CONFIG_DEPTH} levels deep"
            )
        if isinstance(item, dict):
            stack.extend((v, depth + 1) for v in item.values())
        elif isinstance(item, list | tuple):
            stack.extend((v, depth + 1) for v in item)


def _schema_types(schema: dict[str, Any]) -> set[str]:
    """The JSON types ``schema`` allows, its ``oneOf``/``anyOf`` branches included."""
    kind = schema.get("type", [])
    types = {kind} if isinstance(kind, str) else set(kind)
    for branch in schema.get("oneOf", []) + schema.get("anyOf", []):
        types |= _schema_types(branch)
    return types


def _coerce_scalar(text: Any, schema: dict[str, Any]) -> Any:
    """``text`` read as YAML when that gives a value of a type ``schema`` allows; a
    whole float (``5.0``) where only an integer is allowed, that integer."""
    types = _schema_types(schema)
    if isinstance(text, float):
        whole = math.isfinite(text) and text.is_integer()
        return int(text) if whole and types == {"integer"} else text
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
    if isinstance(value, str) and "number" in types:
        try:  # "nan", "inf": then refused by name as not finite
            return float(value)
        except ValueError:
            pass
    return text


def coerce_to_schema(
    node: Any, schema: dict[str, Any], root: dict[str, Any] | None = None
) -> Any:
    """``node`` with each string made the integer, number or boolean ``schema`` wants.

    Snakemake's ``--config KEY=VALUE`` reads the values inside a nested VALUE as
    strings (``--config "uneven={shards: 5}"`` gives ``'5'``), and YAML 1.1 reads
    ``1e-9`` as one. A string is read as YAML where the schema says integer, number
    or boolean and the result has that type, and a whole float where the schema says
    integer (``shards: 5.0``) becomes that integer; anything else is left for the
    schema's validation to report. Part of :func:`normalize_config`, the one contract
    of the CLI and the workflow.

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
    if isinstance(node, str | float):
        return _coerce_scalar(node, schema)
    return node


def _yaml_load(text: str) -> Any:
    return yaml.load(text, Loader=_Loader)  # noqa: S506 (a SafeLoader subclass)


def default_config_path() -> Path:
    """Path of the packaged default configuration (the paper's full scale)."""
    return Path(str(resources.files("shcsnake") / "data" / "config.yaml"))


def load_schema() -> dict[str, Any]:
    """The packaged JSON schema of the configuration (a copy: the caller may change
    it); :func:`full_schema` adds the registered fragments."""
    return copy.deepcopy(_schema())


# ------------------------------------------------ what the plugins add (extensions)


@dataclass(frozen=True)
class Extension:
    """What a registered plugin adds to the config's contract: an experiment
    (``shcsnake.environments.register``), a controller family
    (``shcsnake.control.register``) or the layout's ``tree``.

    ``section``: the config section it reads (None: none of its own); ``schema``: that
    section's JSON schema, merged into the validated schema (None: the packaged schema
    holds it, or another's); ``module``: the module that registers it (its section is
    required of a config naming that module in ``plugins``); ``controllers``: the
    section lists controllers (each must be defined); ``check``: the rules between the
    section's keys the schema cannot state (``check(cfg)``, a ValueError naming the
    key); ``family``: a controller family's name, ``controller_keys`` the JSON schemas
    of the keys its controllers' entries add.
    """

    owner: str
    module: str
    section: str | None = None
    schema: dict[str, Any] | None = None
    controllers: bool = False
    check: Callable[[dict[str, Any]], None] | None = None
    family: str | None = None
    controller_keys: dict[str, Any] = field(default_factory=dict)


#: The registered extensions by owner, in registration order; their registries fill it.
EXTENSIONS: dict[str, Extension] = {}

#: The modules that register the paper's controller families, experiments and the
#: layout's ``tree``: loaded by name before any config is checked, as its plugins are.
BUILTIN_PLUGINS = ("shcsnake.layout", "shcsnake.control", "shcsnake.environments")


_REGISTERED = [0]  # how many extensions were added: the built schema's version


def extend(ext: Extension) -> None:
    """Add (or replace) ``ext`` (the one call a registry makes for a plugin)."""
    EXTENSIONS[ext.owner] = ext
    _REGISTERED[0] += 1


def families() -> list[str]:
    """The registered controller families."""
    return [e.family for e in EXTENSIONS.values() if e.family]


def full_schema(plugins: tuple[str, ...] = ()) -> dict[str, Any]:
    """The schema a config is validated against: the packaged one with every
    extension's fragment (module docstring); the sections of the modules of
    ``plugins`` (the config's) required. Read only (built once per set of
    extensions)."""
    return _full_schema(_REGISTERED[0], tuple(EXTENSIONS), tuple(plugins))


def _named(module: str, plugins: tuple[str, ...]) -> bool:
    """Whether ``module`` is one of ``plugins`` (or inside one of them)."""
    return any(module == p or module.startswith(f"{p}.") for p in plugins)


@functools.lru_cache(maxsize=16)
def _full_schema(
    version: int, owners: tuple[str, ...], plugins: tuple[str, ...]
) -> dict[str, Any]:
    """The schema of the extensions registered at ``version`` (their ``owners``)."""
    schema = copy.deepcopy(_schema())
    props, required = schema["properties"], schema["required"]
    entry = schema["$defs"]["controller"]["properties"]
    for ext in (EXTENSIONS[o] for o in owners):
        if ext.schema is not None:
            if ext.section in props:
                raise ConfigError(
                    f"{ext.owner}: the config section '{ext.section}' is already in "
                    "the schema"
                )
            props[ext.section] = copy.deepcopy(ext.schema)
            if _named(ext.module, plugins):  # a section of the config's own plugins
                required.append(ext.section)
        for key, sub in ext.controller_keys.items():
            if entry.get(key, sub) != sub:
                raise ConfigError(
                    f"{ext.owner}: the controller key '{key}' is already another's"
                )
            entry[key] = copy.deepcopy(sub)
    return schema


@functools.cache
def _schema() -> dict[str, Any]:
    """The packaged schema, parsed once per process (read only)."""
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


def normalize_config(cfg: Any) -> dict[str, Any]:
    """The one config contract of the ``shcsnake`` commands and the workflow.

    ``cfg`` (a complete config: the packaged one with any overlays merged over it) is
    size-checked (:func:`check_size`, before any other walk), its strings and whole
    floats are read as the types the schema wants (:func:`coerce_to_schema`: ``seed:
    "123"`` is the seed 123 for both), and it is validated (:func:`validate_config`).
    :func:`load_config` (every command's ``--config`` and ``--set``) and
    :func:`workflow_config` (the Snakefile) both end here, so they accept and coerce
    exactly the same values (``tests/test_config.py``, ``CONTRACT``).
    """
    check_size(cfg)
    if not isinstance(cfg, dict):
        raise ConfigError(f"a config must be a mapping, got {type(cfg).__name__}")
    load_plugins(cfg)
    plugins = tuple(cfg.get("plugins", []))
    return validate_config(coerce_to_schema(cfg, full_schema(plugins)))


def workflow_config(config: Any) -> dict[str, Any]:
    """The Snakefile's config: Snakemake's ``config`` merged over the packaged default.

    In a plain run Snakemake has merged any ``--configfile`` over the Snakefile's
    ``config/config.yaml`` already and the merge changes nothing; a workflow used as a
    module gets only its project's configfiles, so an overlay alone
    (``configfile: "config/quick.yaml"``) is completed from the packaged default, as
    the commands' ``--config FILE`` is. Then :func:`normalize_config`.
    """
    check_size(config)
    if not isinstance(config, dict):
        raise ConfigError(f"a config must be a mapping, got {type(config).__name__}")
    return normalize_config(merge_config(read_yaml(default_config_path()), config))


def snakefile_config(config: Any, configfiles: list[str]) -> dict[str, Any]:
    """What the Snakefile runs on Snakemake's ``config`` and ``workflow.configfiles``.

    Snakemake has read the config files already, silently taking the last of a key
    given twice: each is read again strictly (:func:`read_yaml`: a duplicate key named
    with its line, the size bounded) before :func:`workflow_config`.
    """
    for path in configfiles:
        read_yaml(Path(path))
    return workflow_config(config)


def validate_config(cfg: dict[str, Any]) -> dict[str, Any]:
    """Validate ``cfg``: finite numbers, the schema, then the cross-field rules.

    Raises :class:`ConfigError` naming the key and the problem.
    """
    check_size(cfg)
    _check_finite(cfg)
    load_plugins(cfg)
    import jsonschema  # here, not at import: it costs ~0.1 s of every start-up

    validator = jsonschema.Draft202012Validator(
        full_schema(tuple(cfg.get("plugins", [])))
    )
    errors = sorted(validator.iter_errors(cfg), key=lambda e: list(e.absolute_path))
    if errors:
        err = errors[0]
        where = ".".join(str(p) for p in err.absolute_path) or "<top level>"
        raise ConfigError(f"invalid config at '{where}': {err.message}")
    _check_cross_fields(cfg)
    return cfg


def _check_cross_fields(cfg: dict[str, Any]) -> None:
    """The rules between keys, so that a config that validates also runs: the model's
    here, each extension's own (an experiment's ``check_config``), the controllers'
    and the learning's."""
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
    for ext in list(EXTENSIONS.values()):
        if ext.check is not None and ext.section in cfg:
            try:
                ext.check(cfg)
            except ValueError as exc:
                raise ConfigError(str(exc)) from None
    _check_controllers(cfg)
    learned = cfg["learning"]["controller"]
    if cfg["controllers"][learned]["family"] != "shc":
        raise ConfigError(
            f"learning.controller must be an SHC controller (its weights are learned), "
            f"got '{learned}' of family {cfg['controllers'][learned]['family']}"
        )


def check_robot_width(cfg: dict[str, Any], key: str) -> None:
    """The channel width at the dotted ``key`` must exceed the robot's, 2 robot.e1."""
    section, name = key.split(".")
    value, width = cfg[section][name], 2 * cfg["robot"]["e1"]
    if not value > width:
        raise ConfigError(
            f"{key} ({value}) must exceed the robot width 2 robot.e1 ({width:g})"
        )


#: The walls of all the channels a config generates, at most this many vertices (about
#: 40 bytes each as a table): 137 times the paper's 65 uneven channels of 561.
MAX_WALL_VERTICES = 5_000_000


def check_wall_vertices(n: int, uneven: dict[str, Any], what: str = "") -> int:
    """The wall vertices of ``n`` uneven channels, or ConfigError beyond the bound."""
    total = int(n) * (math.ceil(uneven["length"] / uneven["dx"]) + 1)
    if total > MAX_WALL_VERTICES:
        count = what or f"uneven.n_channels ({n})"
        raise ConfigError(
            f"{count} channels of uneven.length / uneven.dx = {uneven['length']:g} / "
            f"{uneven['dx']:g} m would have {total:,} wall vertices; at most "
            f"{MAX_WALL_VERTICES:,}"
        )
    return total


def load_plugins(cfg: dict[str, Any]) -> None:
    """Import the paper's own plugins (:data:`BUILTIN_PLUGINS`) and the modules of
    ``cfg["plugins"]`` (checked against the schema's ``plugins`` first), by name; each
    registers what it adds (its :class:`Extension`)."""
    import importlib

    plugins = cfg.get("plugins", [])
    schema = _schema()["properties"]["plugins"]
    if plugins:
        import jsonschema

        errors = list(jsonschema.Draft202012Validator(schema).iter_errors(plugins))
        if errors:
            where = ".".join(["plugins", *(str(p) for p in errors[0].absolute_path)])
            raise ConfigError(f"invalid config at '{where}': {errors[0].message}")
    for name in BUILTIN_PLUGINS:
        importlib.import_module(name)
    for name in plugins:
        try:
            importlib.import_module(name)
        except ImportError as exc:
            raise ConfigError(f"plugins: cannot import '{name}' ({exc})") from None


def _check_controllers(cfg: dict[str, Any]) -> None:
    """Every controller's family is registered and its id its own; every controller
    an experiment names is defined."""
    defined = cfg["controllers"]
    known = families()
    ids: dict[int, str] = {}
    for name, spec in defined.items():
        if spec["family"] not in known:
            raise ConfigError(
                f"controllers.{name}.family: unknown family '{spec['family']}' "
                f"(registered: {', '.join(known)})"
            )
        other = ids.setdefault(spec["id"], name)
        if other != name:
            raise ConfigError(
                f"controllers.{name}.id: {spec['id']} is already controller "
                f"'{other}''s (ids are the controllers' seed identities: unique)"
            )
    sections = dict.fromkeys(
        e.section for e in EXTENSIONS.values() if e.controllers and e.section in cfg
    )
    named = [(f"{s}.controllers", c) for s in sections for c in cfg[s]["controllers"]]
    for key, name in named + [("learning.controller", cfg["learning"]["controller"])]:
        if name not in defined:
            raise ConfigError(
                f"{key}: unknown controller '{name}' (the controllers section defines "
                f"{', '.join(defined)})"
            )


def parse_override(text: str) -> tuple[str, Any]:
    """Parse ``KEY=VALUE`` (VALUE in YAML syntax) into a dotted key and a value.

    The value is what the same YAML in a config file gives; :func:`normalize_config`
    then reads it as the schema's type, as it does a file's.
    """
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
    check_size(value, f"--set {key}")
    return key, value


def apply_overrides(cfg: dict[str, Any], overrides: list[str]) -> dict[str, Any]:
    """Return a copy of ``cfg`` with dotted ``KEY=VALUE`` overrides applied.

    Unknown keys are rejected (the key must already exist in the config); a whole
    number replacing a float stays a float (``--set sim.dt=1`` is 1.0); the value is
    then read and checked by :func:`normalize_config`, as a file's would be.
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
        if isinstance(old, float) and type(value) is int:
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
    from shcsnake.io import read_input_text

    text = read_input_text(
        p,
        what="config file",
        limit=MAX_CONFIG_BYTES,
        error=ConfigError,
        too_big=lambda size: (
            (f"{size / 1e9:.3g} GB" if size >= 1e9 else f"{size / 1e6:.3g} MB")
            + f"; a config is at most {MAX_CONFIG_BYTES / 1e6:g} MB "
            "(config/config.yaml is under 10 kB)"
        ),
        missing=lambda p: ConfigError(f"config file not found: {p}"),
    )
    try:
        cfg = _yaml_load(text)
    except yaml.YAMLError as exc:
        problem = _yaml_problem(exc)
        raise ConfigError(f"config file {p} is not valid YAML: {problem}") from None
    if not isinstance(cfg, dict):
        raise ConfigError(f"config file {p} must hold a mapping")
    check_size(cfg, f"config file {p}")
    return cfg


def _yaml_problem(exc: yaml.YAMLError) -> str:
    """One line: where in the file and what is wrong."""
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    if mark is None:
        return problem
    return f"line {mark.line + 1}, column {mark.column + 1}: {problem}"


def load_config(
    path: str | Path | None = None,
    overrides: list[str] | None = None,
    overlay: str | None = None,
) -> dict[str, Any]:
    """The packaged paper config with the overlay ``path`` and ``overrides`` merged over
    it, through :func:`normalize_config` (the workflow's contract too).

    With ``overlay`` (the workflow's ``--config-overlay``), ``path`` is an effective
    config file written from it first when missing (:func:`ensure_effective_config`).
    """
    cfg = read_yaml(default_config_path())
    if path is not None and overlay is not None:
        cfg = merge_config(cfg, _read_effective(Path(path), overlay))
    elif path is not None:
        cfg = merge_config(cfg, read_yaml(Path(path)))
    cfg = apply_overrides(cfg, overrides or [])
    return normalize_config(cfg)


def config_hash(cfg: dict[str, Any]) -> str:
    """Stable 12-hex-digit hash of a config (key order does not matter)."""
    blob = json.dumps(cfg, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(blob.encode()).hexdigest()[:12]


# ------------------------------------------------------------ the effective config


def effective_config_text(cfg: dict[str, Any]) -> str:
    """The text of the effective config file of ``cfg`` (``results/config/HASH.yaml``).

    Keys in the order of the packaged config/config.yaml; the same bytes whoever
    writes it (rule effective_config or a job, :func:`ensure_effective_config`).
    """
    default = read_yaml(default_config_path())
    # keys the default lacks (tree, videos) sorted, so the text does not depend on
    # the order the config was built in
    plain = merge_config(default, json.loads(json.dumps(cfg, sort_keys=True)))
    return (
        "# Effective configuration of this run (config/config.yaml merged with any\n"
        "# --configfile/--config), named by its hash. Do not edit.\n"
        + yaml.safe_dump(plain, sort_keys=False)
    )


def _differences(base: Any, cfg: Any) -> Any:
    """What :func:`merge_config` must lay over ``base`` to give ``cfg``."""
    return {
        k: _differences(base[k], v)
        if isinstance(v, dict) and isinstance(base.get(k), dict)
        else v
        for k, v in cfg.items()
        if k not in base or type(v) is not type(base[k]) or v != base[k]
    }


def config_overlay(cfg: dict[str, Any]) -> str:
    """``cfg`` as the JSON of its differences from the packaged config (compact: the
    quick config's is about 300 characters), from which :func:`ensure_effective_config`
    rebuilds it."""
    diff = _differences(read_yaml(default_config_path()), cfg)
    return json.dumps(diff, sort_keys=True, separators=(",", ":"))


def _read_effective(p: Path, overlay: str) -> dict[str, Any]:
    """The effective config file ``p``, written from ``overlay`` when missing. Read
    again once when it vanishes in between (Snakemake removes an output before the
    job making it runs, rule effective_config's too, and writes it afresh)."""
    for attempt in range(3):
        ensure_effective_config(p, overlay)
        try:
            return read_yaml(p)
        except ConfigError:
            if p.exists() or attempt == 2:
                raise
    raise AssertionError("unreachable")  # pragma: no cover


def ensure_effective_config(path: str | Path, overlay: str) -> Path:
    """Write the effective config file ``path`` (``HASH.yaml``) from ``overlay`` when
    it does not exist, atomically; refuse an overlay whose config is not ``HASH``.

    The workflow's jobs pass both (``--config results/config/HASH.yaml
    --config-overlay JSON``), so a job finds its config file whatever ran before it:
    a single target after a config change, a workflow used as a module, a deleted
    file. A file of that name always holds that config: a job never writes another.
    """
    from shcsnake.io import json_depth, write_text_atomic

    p = Path(path)
    if p.exists():
        return p
    if len(overlay) > MAX_CONFIG_BYTES or json_depth(overlay) > MAX_CONFIG_DEPTH:
        raise ConfigError("--config-overlay is too large or too deeply nested")
    try:
        diff = json.loads(overlay)
    except json.JSONDecodeError as exc:
        raise ConfigError(f"--config-overlay is not valid JSON: {exc}") from None
    if not isinstance(diff, dict):
        raise ConfigError("--config-overlay must be a JSON object")
    cfg = normalize_config(merge_config(read_yaml(default_config_path()), diff))
    if config_hash(cfg) != p.stem:
        raise ConfigError(
            f"--config-overlay gives the config {config_hash(cfg)}, not {p.stem} of "
            f"{p}: this shcsnake's packaged config differs from the workflow's "
            "(another version?)"
        )
    write_text_atomic(p, effective_config_text(cfg))
    return p
