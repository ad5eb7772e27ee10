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
            "controllers:\n  shc_lu_fast: {family: shc, weights: lateral_undulation,"
            " tactile: false}\nopen_water:\n  controllers: [serpenoid, shc_lu_fast]\n"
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
            ("controllers:\n  x: {family: shc, tactile: true, gain: 2}\n", ("gain",)),
            ("controllers:\n  x: {family: shc}\n", ("controllers.x", "tactile")),
            ("controllers:\n  2x: {family: shc, tactile: true}\n", ("controllers",)),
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

        node = {"controllers": {"x": {"family": "shc", "tactile": "true"}}}
        out = coerce_to_schema(node, load_schema())
        assert out["controllers"]["x"]["tactile"] is True
