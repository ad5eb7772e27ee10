"""shcsnake.config: overlays, YAML details, and bad configs rejected by name (issue 12)."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from shcsnake.config import (
    ConfigError,
    apply_overrides,
    config_hash,
    load_config,
    merge_config,
    normalize_config,
    validate_config,
)

REPO = Path(__file__).resolve().parents[1]


def _overlay(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "overlay.yaml"
    path.write_text(text)
    return path


class TestOverlay:
    def test_file_is_merged_over_the_packaged_config(self, tmp_path):
        cfg = load_config(_overlay(tmp_path, "uneven:\n  n_channels: 7\n"))
        assert cfg["uneven"]["n_channels"] == 7
        assert cfg["uneven"]["shards"] == load_config()["uneven"]["shards"]

    def test_a_complete_config_is_an_overlay_too(self):
        full = REPO / "config" / "config.yaml"
        assert config_hash(load_config(full)) == config_hash(load_config())

    def test_lists_are_replaced_not_merged(self):
        merged = merge_config({"a": [1, 2, 3], "b": {"c": 1}}, {"a": [4]})
        assert merged == {"a": [4], "b": {"c": 1}}


def _rejects(tmp_path, text: str, *needles: str) -> str:
    with pytest.raises(ConfigError) as exc:
        load_config(_overlay(tmp_path, text))
    msg = str(exc.value)
    assert "\n" not in msg
    for needle in needles:
        assert needle in msg, msg
    return msg


class TestRejected:
    @pytest.mark.parametrize(
        ("text", "key"),
        [
            ("motor:\n  k_p: .nan\n", "motor.k_p"),
            ("fluid:\n  density: .nan\n", "fluid.density"),
            ("open_water:\n  duration: .nan\n", "open_water.duration"),
            ("sim:\n  dt: .inf\n", "sim.dt"),
            ("shc:\n  x_min: .nan\n", "shc.x_min"),
            ("robot:\n  mass: [0.5, 0.5, 0.5, 0.5, .nan, 0.94]\n", "robot.mass[4]"),
        ],
    )
    def test_nan_and_inf_are_rejected_by_name(self, tmp_path, text, key):
        _rejects(tmp_path, text, key, "finite")

    def test_nan_override_is_rejected_by_name_not_by_a_comparison(self, cfg):
        with pytest.raises(ConfigError, match=r"'shc\.x_min'.*finite"):
            normalize_config(apply_overrides(cfg, ["shc.x_min=nan"]))

    def test_yaml_syntax_error_names_file_and_line(self, tmp_path):
        msg = _rejects(tmp_path, "seed: 1\nuneven:\n  n_channels: [1, 2\n", "line ")
        assert "overlay.yaml" in msg

    def test_config_that_is_a_directory(self, tmp_path):
        with pytest.raises(ConfigError, match="is a directory"):
            load_config(tmp_path)

    def test_seed_beyond_int64(self, tmp_path):
        _rejects(tmp_path, f"seed: {2**63}\n", "seed")

    @pytest.mark.parametrize(
        ("text", "needles"),
        [
            ("uneven:\n  n_channels: 6\n  shards: 10\n", ("uneven.shards",)),
            ("robot:\n  e1: 0.12\n", ("straight.width_min", "robot.e1")),
            ("uneven:\n  width_min: 0.10\n", ("uneven.width_min", "robot")),
            ("straight:\n  series_width: 0.9\n", ("straight.series_width",)),
            ("straight:\n  series_width: 0.305\n", ("straight.series_width",)),
            ("uneven:\n  length: 1.0\n", ("uneven.length",)),
            ("learning:\n  controller: serpenoid\n", ("learning.controller", "SHC")),
        ],
    )
    def test_cross_field_rules(self, tmp_path, text, needles):
        _rejects(tmp_path, text, *needles)


class TestYaml11Floats:
    def test_exponent_without_a_dot_is_a_number_in_files(self, tmp_path):
        text = "shc:\n  eta: 1e-9\n  x0: [1e-3, 0.9756, 0, 0, 0, 0, 0, 0, 0.0093, " + (
            "0, 0, 0, 0, 0, 0.45, 0.5, 0, 0]\n"
        )
        cfg = load_config(_overlay(tmp_path, text))
        assert cfg["shc"]["eta"] == 1e-9
        assert cfg["shc"]["x0"][0] == 1e-3

    def test_exponent_in_a_list_override(self, cfg):
        x0 = ["1e-9"] + [str(v) for v in cfg["shc"]["x0"][1:]]
        out = apply_overrides(cfg, [f"shc.x0=[{', '.join(x0)}]"])
        validate_config(out)
        assert out["shc"]["x0"][0] == 1e-9

    def test_plain_integers_stay_integers(self, tmp_path):
        cfg = load_config(_overlay(tmp_path, "uneven:\n  n_channels: 10\n"))
        assert cfg["uneven"]["n_channels"] == 10
        assert isinstance(cfg["uneven"]["n_channels"], int)

    def test_strings_are_coerced_to_the_schemas_types(self):
        from shcsnake.config import coerce_to_schema, load_schema

        raw = {
            "seed": "7",
            "uneven": {"shards": "3", "width_max": "0.6", "n_channels": "many"},
            "fluid": {"added_mass": "false"},
            "shc": {"eta": "1e-9"},
            "contact": {"force_factor": "spacing"},
            "tree": {"results": "123"},
        }
        out = coerce_to_schema(raw, load_schema())
        assert out == {
            "seed": 7,
            "uneven": {"shards": 3, "width_max": 0.6, "n_channels": "many"},
            "fluid": {"added_mass": False},
            "shc": {"eta": 1e-9},
            "contact": {"force_factor": "spacing"},
            "tree": {"results": "123"},  # a string where the schema says string
        }
        assert type(out["uneven"]["shards"]) is int

    def test_yaml_11_exponent_strings_become_numbers_where_numbers_are_due(self):
        from shcsnake.config import coerce_to_schema, load_schema

        raw = yaml.safe_load("shc: {eta: 1e-9, x0: [2e3, x]}\ntree: {results: 1e-9}\n")
        assert coerce_to_schema(raw, load_schema()) == {
            "shc": {"eta": 1e-9, "x0": [2000.0, "x"]},
            "tree": {"results": "1e-9"},  # a path: the schema says string
        }


class TestControllers:
    """One controller list (``controllers``), one shared schema entry, families checked
    against the registry of shcsnake.control (issue 21)."""

    def test_a_new_controller_of_a_registered_family_needs_no_schema_change(
        self, tmp_path
    ):
        text = (
            "controllers:\n  shc_lu_fast: {id: 9, family: shc, weights:"
            " lateral_undulation, tactile: false}\nopen_water:\n  controllers:"
            " [serpenoid, shc_lu_fast]\n"
        )
        cfg = load_config(_overlay(tmp_path, text))
        assert list(cfg["controllers"])[-1] == "shc_lu_fast"

    @pytest.mark.parametrize(
        ("text", "needles"),
        [
            (
                "controllers:\n  shc_lu: {family: cpg, tactile: false}\n",
                ("controllers.shc_lu.family", "unknown family 'cpg'", "serpenoid, shc"),
            ),
            (
                "uneven:\n  controllers: [serpenoid, nope]\n",
                ("uneven.controllers", "nope"),
            ),
            ("learning:\n  controller: nope\n", ("learning.controller", "nope")),
            (
                "controllers:\n  x: {id: 9, family: shc, tactile: true, gain: 2}\n",
                ("gain",),
            ),
            ("controllers:\n  x: {id: 9, family: shc}\n", ("controllers.x", "tactile")),
            (
                "controllers:\n  x: {family: shc, tactile: true}\n",
                ("controllers.x", "id"),
            ),
            (
                "controllers:\n  x: {id: 0, family: shc, tactile: true}\n",
                ("controllers.x.id", "0 is already controller 'serpenoid''s"),
            ),
            (
                "controllers:\n  2x: {id: 9, family: shc, tactile: true}\n",
                ("controllers",),
            ),
        ],
    )
    def test_bad_controllers_are_rejected_by_name(self, tmp_path, text, needles):
        _rejects(tmp_path, text, *needles)

    def test_the_schema_has_one_controller_definition(self):
        from shcsnake.config import load_schema

        schema = load_schema()
        ctrl = schema["properties"]["controllers"]
        assert ctrl["additionalProperties"] == {"$ref": "#/$defs/controller"}
        assert "properties" not in ctrl and "required" not in ctrl
        assert "enum" not in schema["$defs"]["controller"]["properties"]["family"]
        for section in ("open_water", "straight", "uneven"):
            items = schema["properties"][section]["properties"]["controllers"]["items"]
            assert "enum" not in items  # checked against `controllers` instead

    def test_string_booleans_of_a_controller_are_coerced(self):
        from shcsnake.config import coerce_to_schema, load_schema

        node = {"controllers": {"x": {"id": "9", "family": "shc", "tactile": "true"}}}
        out = coerce_to_schema(node, load_schema())
        assert out["controllers"]["x"]["tactile"] is True
        assert out["controllers"]["x"]["id"] == 9


# ------------------------------------------------------------ one config contract

#: Issue 29 §3: one row per value, what both the CLI (``shcsnake --config FILE``,
#: :func:`load_config`) and the pipeline (Snakemake's configfile, then the Snakefile's
#: :func:`snakefile_config`) make of it: the coerced value at ``key``, or the words of
#: the one-line error. Strings and whole floats are read as the schema's type (seed
#: "123" is the seed 123 for both); anything else the schema does not allow is refused
#: by both.
CONTRACT = [
    ('seed: "123"\n', "seed", 123),
    ("replicates: '5'\n", "replicates", 5),
    ("uneven:\n  shards: 2.0\n", "uneven.shards", 2),
    ("uneven:\n  shards: '3'\n", "uneven.shards", 3),
    ("shc:\n  eta: 1e-9\n", "shc.eta", 1e-9),
    ("shc:\n  eta: '2e-9'\n", "shc.eta", 2e-9),
    ("fluid:\n  added_mass: 'false'\n", "fluid.added_mass", False),
    ("open_water:\n  duration: 12\n", "open_water.duration", 12),
    ("uneven:\n  shards: 2.5\n", None, ("uneven.shards", "integer")),
    ("fluid:\n  added_mass: 0\n", None, ("fluid.added_mass", "boolean")),
    ("seed: -1\n", None, ("seed", "minimum")),
    ("seed: abc\n", None, ("seed", "integer")),
    ("open_water:\n  duration: .nan\n", None, ("open_water.duration", "finite")),
    ("open_water:\n  duration: 'nan'\n", None, ("open_water.duration", "finite")),
    ("tree:\n  results: 123\n", None, ("tree.results", "string")),
    ("uneven:\n  shards: 2\n  shards: 3\n", None, ("duplicate key 'shards'", "line 3")),
    (
        "uneven:\n  controllers: [serpenoid_T, serpenoid_T]\n",
        None,
        ("uneven.controllers", "non-unique"),
    ),
    ("uneven:\n  n_chanels: 3\n", None, ("uneven", "n_chanels")),
]


def _pipeline_config(path: Path) -> dict:
    """What the workflow makes of ``--configfile path``: Snakemake's own reading of
    the Snakefile's configfile and the overlay, then the Snakefile's function."""
    from snakemake.common.configfile import load_configfile
    from snakemake.utils import update_config

    from shcsnake.config import snakefile_config

    full = REPO / "config" / "config.yaml"
    config = load_configfile(str(full))
    update_config(config, load_configfile(str(path)))
    return snakefile_config(config, [str(full), str(path)])


def _at(cfg: dict, key: str):
    for part in key.split("."):
        cfg = cfg[part]
    return cfg


@pytest.mark.parametrize(("text", "key", "expected"), CONTRACT)
def test_cli_and_pipeline_accept_and_coerce_the_same(tmp_path, text, key, expected):
    path = _overlay(tmp_path, text)
    outcomes = []
    for read in (load_config, _pipeline_config):
        try:
            outcomes.append(read(path))
        except ConfigError as exc:
            outcomes.append(exc)
    cli, pipeline = outcomes
    if key is None:
        for exc in outcomes:
            assert isinstance(exc, ConfigError), exc
            assert "\n" not in str(exc)
            for needle in expected:
                assert needle in str(exc), exc
        assert str(cli) == str(pipeline)
    else:
        assert not isinstance(cli, Exception), cli
        assert not isinstance(pipeline, Exception), pipeline
        assert _at(cli, key) == expected and type(_at(cli, key)) is type(expected)
        assert config_hash(cli) == config_hash(pipeline)  # the same config, too


def test_set_gives_what_the_same_value_in_a_file_gives(tmp_path):
    """--set KEY=VALUE is the YAML VALUE at KEY of a file (a float field keeps a
    whole number a float, as before)."""
    for setting, text in (
        ('seed="123"', 'seed: "123"\n'),
        ("uneven.shards=3.0", "uneven:\n  shards: 3.0\n"),
        ("shc.eta=1e-9", "shc:\n  eta: 1e-9\n"),
    ):
        assert load_config(overrides=[setting]) == load_config(_overlay(tmp_path, text))
    assert load_config(overrides=["open_water.duration=12"])["open_water"][
        "duration"
    ] == pytest.approx(12.0)


class TestYamlLimits:
    def test_an_alias_bomb_is_refused_before_it_is_walked(self, tmp_path):
        rows = ['a0: &a0 ["x", "x", "x", "x", "x", "x", "x", "x", "x"]']
        for k in range(1, 10):
            rows.append(f"a{k}: &a{k} [{', '.join([f'*a{k - 1}'] * 9)}]")
        bomb = _overlay(tmp_path, "\n".join(rows) + "\n")  # 9**10 values, ~1 kB
        assert bomb.stat().st_size < 2000
        _rejects(tmp_path, bomb.read_text(), "100,000 values")

    def test_a_list_that_contains_itself_is_refused(self, tmp_path):
        _rejects(tmp_path, "a: &a [*a]\n", "levels deep")

    def test_deep_nesting_is_refused(self, tmp_path):
        _rejects(tmp_path, "a: " + "[" * 40 + "]" * 40 + "\n", "levels deep")

    def test_a_huge_file_is_refused_unread(self, tmp_path):
        big = tmp_path / "big.yaml"
        with big.open("wb") as f:
            f.truncate(3 * 10**9)  # sparse: nothing is written
        with pytest.raises(ConfigError, match="3 GB; a config is at most 1 MB"):
            load_config(big)

    def test_merge_keys_are_not_duplicates(self, tmp_path):
        text = "x: &base {shards: 2}\nuneven:\n  <<: *base\n  shards: 3\n"
        with pytest.raises(ConfigError, match="'x'"):  # unknown key, not a duplicate
            load_config(_overlay(tmp_path, text))

    def test_an_override_is_read_as_strictly(self):
        with pytest.raises(ConfigError, match="duplicate key 'a'"):
            load_config(overrides=["seed={a: 1, a: 2}"])


class TestEffectiveConfig:
    def test_a_job_writes_the_file_of_its_hash_from_the_overlay(self, tmp_path):
        from shcsnake.config import config_overlay, ensure_effective_config

        quick = load_config(REPO / "config" / "quick.yaml")
        path = tmp_path / f"{config_hash(quick)}.yaml"
        cfg = load_config(path, overlay=config_overlay(quick))
        assert cfg == quick and yaml.safe_load(path.read_text()) == quick
        other = tmp_path / "0123456789ab.yaml"
        with pytest.raises(ConfigError, match="not 0123456789ab"):
            ensure_effective_config(other, config_overlay(quick))
        assert not other.exists()

    def test_the_rule_and_a_job_write_the_same_bytes(self, tmp_path):
        from shcsnake.config import (
            config_overlay,
            effective_config_text,
            ensure_effective_config,
        )

        cfg = load_config(overrides=["uneven.shards=3"])
        cfg["tree"] = {"results": "results/readings/x", "from": {"b": "r", "a": "s"}}
        path = tmp_path / f"{config_hash(cfg)}.yaml"
        ensure_effective_config(path, config_overlay(cfg))
        assert path.read_text() == effective_config_text(cfg)


# ------------------------------------------- one source of the defaults (issue 30)


def _schema_defaults(schema: dict, prefix: str = "") -> dict[str, object]:
    """Every ``default`` of the schema by dotted key."""
    out = {}
    for key, sub in schema.get("properties", {}).items():
        path = f"{prefix}{key}"
        if "default" in sub:
            out[path] = sub["default"]
        out |= _schema_defaults(sub, f"{path}.")
    return out


def _leaves(node: object, prefix: str = "") -> dict[str, object]:
    if isinstance(node, dict):
        return {
            k: v
            for key, sub in node.items()
            for k, v in _leaves(sub, f"{prefix}{key}.").items()
        }
    return {prefix[:-1]: node}


class TestOneDefaultsSource:
    """The packaged config is the one file of the defaults: a real file (no symlink),
    the workflow's config/config.yaml equal to it, and every default the schema states
    equal to its value there."""

    def test_the_packaged_config_is_a_file_and_the_workflows_is_the_same(self):
        from shcsnake.config import default_config_path

        packaged = default_config_path()
        assert not packaged.is_symlink() and packaged.is_file()
        assert (REPO / "config" / "config.yaml").read_bytes() == packaged.read_bytes()
        for path in (REPO / "src" / "shcsnake" / "data").iterdir():
            assert not path.is_symlink(), path

    def test_every_schema_default_is_the_packaged_configs_value(self):
        from shcsnake.config import default_config_path, load_schema, read_yaml

        defaults = _schema_defaults(load_schema())
        values = _leaves(read_yaml(default_config_path()))
        wrong = {k: (d, values.get(k, "absent")) for k, d in defaults.items()
                 if k in values and values[k] != d}  # fmt: skip
        assert wrong == {}
        # the optional sections (videos) are the only defaults the config leaves out
        missing = sorted(k for k in defaults if k not in values)
        assert missing == ["videos.format"]

    def test_a_drifted_default_is_caught(self):
        from shcsnake.config import default_config_path, load_schema, read_yaml

        schema = load_schema()
        schema["properties"]["learning"]["properties"]["max_iterations"]["default"] = (
            300
        )
        values = _leaves(read_yaml(default_config_path()))
        defaults = _schema_defaults(schema)
        assert defaults["learning.max_iterations"] != values["learning.max_iterations"]
