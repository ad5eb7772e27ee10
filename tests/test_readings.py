"""The paper's ambiguous readings (SPEC §10): each value of each key does what its words
say. Contact's force factor is tested with the contact kernel (test_contact.py)."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from shcsnake.channels import _point_segment_d2, generate_uneven_channels, read_channel
from shcsnake.config import ConfigError, load_config, validate_config
from shcsnake.environments import EXPERIMENTS
from shcsnake.learn import SimulatorCost
from shcsnake.metrics import (
    INTEGRAL_COLUMNS,
    Integrals,
    Readings,
    apply_readings,
    eq19,
    eq20,
    integrals,
    joint_cot,
)
from shcsnake.sim import simulate


def experiment_names() -> list[str]:
    """The experiments of the paper's study (the readings' trees share their runs; the
    future experiment has its own target)."""
    return [name for name, exp in EXPERIMENTS.items() if exp.in_study]


# X_CM = 0.6 at t = 0; from t_start = 2 s (x = 1.0) to t_max = 10 s (x = 2.6)
T = np.arange(0.0, 10.5, 0.5)
X = np.interp(T, [0.0, 2.0, 10.0], [0.6, 1.0, 2.6])
E = 3.0 * T  # 3 W


class TestEq19Eq20:
    def test_eq19_divides_by_elapsed_or_t_max(self):
        ig = integrals(T, X, E, t_start=2.0)
        assert eq19(ig, "elapsed") == pytest.approx(1.6 / 8.0)  # SPEC
        assert eq19(ig, "t_max") == pytest.approx(1.6 / 10.0)  # as printed

    def test_eq20_divides_by_displacement_or_position_from_the_start(self):
        ig = integrals(T, X, E, t_start=2.0)
        m, g = 3.44, 9.81
        assert eq20(ig, m, g, "displacement") == pytest.approx(24.0 / (g * m * 1.6))
        assert eq20(ig, m, g, "position") == pytest.approx(24.0 / (g * m * 2.0))

    def test_readings_agree_when_t_start_is_zero(self):
        ig = integrals(T, X - X[0], E, t_start=0.0)
        assert eq19(ig, "t_max") == eq19(ig, "elapsed")
        assert eq20(ig, 3.44, 9.81, "position") == eq20(ig, 3.44, 9.81)

    def test_position_reading_stays_defined_for_a_stalled_robot(self):
        # no progress since t_start: SPEC's COT is undefined, the printed one is not
        x = np.where(T < 2.0, X, 1.0)
        ig = integrals(T, x, E, t_start=2.0)
        assert math.isnan(eq20(ig, 3.44, 9.81, "displacement"))
        assert eq20(ig, 3.44, 9.81, "position") == pytest.approx(
            24 / (9.81 * 3.44 * 0.4)
        )

    def test_unknown_reading_rejected(self, cfg):
        c = copy.deepcopy(cfg)
        c["metrics"]["v_avg_divisor"] = "t_start"
        with pytest.raises(ValueError, match="unknown metric reading"):
            Readings.from_config(c)


class TestApplyReadings:
    @pytest.fixture(scope="class")
    @classmethod
    def rows(cls, cfg):
        import pandas as pd

        from shcsnake.experiments import run_environment, run_row, uneven_environment

        ch = generate_uneven_channels(1, cfg["seed"], cfg["uneven"])
        env = uneven_environment(cfg, ch, 0)
        run = run_environment(cfg, "shc_lu_T", env, 15.0)
        return pd.DataFrame([run_row(cfg, env, run)]), run

    def test_default_readings_reproduce_the_rows_bit_for_bit(self, cfg, rows):
        df, _ = rows
        out = apply_readings(df, cfg)
        for c in ("v_avg", "cot", "cot_after_1s"):
            assert out[c].iloc[0] == df[c].iloc[0]

    def test_other_readings_from_the_rows_equal_a_fresh_simulation(self, cfg, rows):
        df, run = rows
        c = copy.deepcopy(cfg)
        assert cfg["metrics"]["cot_distance"] == "position"  # the default
        c["metrics"].update(v_avg_divisor="t_max", cot_distance="displacement")
        out = apply_readings(df, c)
        row = df.iloc[0]
        t_max, t0 = row["t_end"], row["t_start"]
        assert t0 > 1.0  # the robot starts in the lead-in
        assert out["v_avg"].iloc[0] == pytest.approx(
            row["v_avg"] * (t_max - t0) / t_max
        )
        from shcsnake.experiments import run_environment, uneven_environment

        ch = generate_uneven_channels(1, cfg["seed"], cfg["uneven"])
        fresh = run_environment(c, "shc_lu_T", uneven_environment(c, ch, 0), 15.0)
        assert out["v_avg"].iloc[0] == fresh.summary["v_avg"]
        assert out["cot"].iloc[0] == fresh.summary["cot"]
        assert run.summary["cot"] != fresh.summary["cot"]

    def test_rows_keep_every_integral_column(self, rows):
        df, _ = rows
        assert set(INTEGRAL_COLUMNS) <= set(df.columns)


class TestWidthMinRule:
    """§2.3.3: W_min to "any point on the opposite boundary" (euclidean) or, as the
    W_max sentence is written, "between y_upper,i and y_lower,i" (vertical)."""

    @staticmethod
    def _channels(cfg, rule, n=4):
        p = {**cfg["uneven"], "width_min_rule": rule}
        return generate_uneven_channels(n, cfg["seed"], p)

    @staticmethod
    def _min_euclidean(w):
        xs, lo, hi = w.x, w.y_lower, w.y_upper
        d2 = _point_segment_d2(
            xs[:, None],
            hi[:, None],
            xs[None, :-1],
            lo[None, :-1],
            xs[None, 1:],
            lo[None, 1:],
        )
        return float(np.sqrt(d2.min()))

    def test_vertical_rule_bounds_the_vertical_gap_not_the_euclidean_one(self, cfg):
        wmin = cfg["uneven"]["width_min"]
        df = self._channels(cfg, "vertical")
        euclid = []
        for c in range(4):
            w = read_channel(df, c)
            gap = w.y_upper - w.y_lower
            assert gap.min() >= wmin - 1e-12
            euclid.append(self._min_euclidean(w))
        assert min(euclid) < wmin - 0.01  # bends narrower than W_min across the channel

    def test_euclidean_rule_bounds_the_distance_between_the_walls(self, cfg):
        wmin = cfg["uneven"]["width_min"]
        df = self._channels(cfg, "euclidean", n=2)
        for c in range(2):
            assert self._min_euclidean(read_channel(df, c)) >= wmin - 1e-9

    def test_absent_rule_is_the_default_and_the_metadata_names_it(self, cfg):
        p = {k: v for k, v in cfg["uneven"].items() if k != "width_min_rule"}
        a = generate_uneven_channels(2, cfg["seed"], p)
        b = self._channels(cfg, "vertical", n=2)
        assert a.equals(b) and a.attrs["params"] == b.attrs["params"]
        assert b.attrs["params"]["width_min_rule"] == "vertical"
        e = self._channels(cfg, "euclidean", n=2)
        assert e.attrs["params"]["width_min_rule"] == "euclidean"
        assert not e.equals(b)

    def test_unknown_rule_rejected(self, cfg):
        with pytest.raises(ValueError, match="width_min_rule"):
            self._channels(cfg, "diagonal", 1)


class TestCotNorm:
    def test_joint_cots_add_up_to_the_scalar_cot(self, cfg):
        run = simulate(cfg, "shc_lu_T", 5.0)
        s = run.summary
        ig = Integrals(*(s["integrals"][c] for c in INTEGRAL_COLUMNS[:7]))
        per_joint = joint_cot(ig, s["joint_energy"], 3.44, cfg["sim"]["gravity"])
        assert per_joint.sum() == pytest.approx(s["cot"], rel=1e-12)

    def test_joint_l2_cost_uses_the_norm_of_the_per_joint_cots(self, cfg):
        lam = np.tile([3.0, 3.0, 7.0, 7.0], (5, 1))
        c = copy.deepcopy(cfg)
        c["learning"]["duration"] = 3.0
        c["learning"]["cot_norm"] = "scalar"
        scalar_cost, v, cot = SimulatorCost(c)(lam)
        c["learning"]["cot_norm"] = "joint_l2"
        l2 = SimulatorCost(c)
        l2_cost, v2, cot2 = l2(lam)
        assert (v2, cot2) == (v, cot)  # the same run; only the cost differs
        run = simulate(c, "shc_lu_T", 3.0, weights=lam, seed_key=(4,))
        s = run.summary
        ig = Integrals(*(s["integrals"][k] for k in INTEGRAL_COLUMNS[:7]))
        norm = np.linalg.norm(joint_cot(ig, s["joint_energy"], 3.44, 9.81))
        assert l2_cost == pytest.approx(5000 * norm - 5000 * v)
        assert cot / np.sqrt(5) <= norm < cot  # between the spread and the sum


class TestReadingKeys:
    @pytest.mark.parametrize(
        "key, value",
        [
            ("contact.force_factor", "spacing"),
            ("contact.force_factor", 0.01),
            ("uneven.width_min_rule", "vertical"),
            ("uneven.width_min_rule", "euclidean"),
            ("metrics.v_avg_divisor", "t_max"),
            ("metrics.cot_distance", "position"),
            ("metrics.cot_distance", "displacement"),
            ("learning.cot_norm", "joint_l2"),
            ("learning.cot_norm", "scalar"),
        ],
    )
    def test_every_reading_value_validates(self, key, value):
        cfg = load_config(overrides=[f"{key}={value}"])
        section, name = key.split(".")
        assert cfg[section][name] == value

    @pytest.mark.parametrize(
        "key, value",
        [
            ("contact.force_factor", "per_point"),
            ("contact.force_factor", -0.01),
            ("uneven.width_min_rule", "diagonal"),
            ("metrics.v_avg_divisor", "t_start"),
            ("learning.cot_norm", "l1"),
        ],
    )
    def test_bad_reading_values_are_rejected(self, cfg, key, value):
        c = copy.deepcopy(cfg)
        section, name = key.split(".")
        c[section][name] = value
        with pytest.raises(ConfigError):
            validate_config(c)


class TestSharing:
    """What each reading shares with the default tree (shcsnake.readings)."""

    @staticmethod
    def _tree(cfg, overlay):
        from shcsnake.readings import tree_config

        return tree_config(cfg, overlay, "x")["tree"]["from"]

    def test_metrics_reading_shares_every_simulation_and_the_learning(self, cfg):
        shared = self._tree(cfg, {"metrics": {"v_avg_divisor": "t_max"}})
        sims = [f"{s}/{c}" for s in experiment_names() for c in cfg[s]["controllers"]]
        assert set(shared) == {"channels", "learning", *sims}

    def test_contact_reading_keeps_channels_learning_and_open_water(self, cfg):
        shared = self._tree(cfg, {"contact": {"force_factor": 0.01}})
        assert "channels" in shared and "learning" in shared
        assert all(
            f"open_water/{c}" in shared for c in cfg["open_water"]["controllers"]
        )
        assert not any(k.startswith(("straight/", "uneven/")) for k in shared)

    def test_substeps_reading_reruns_open_water_and_the_learning(self, cfg):
        # contact.substeps drives every run's loop, walls or not (issue 21)
        shared = self._tree(cfg, {"contact": {"substeps": 2}})
        assert set(shared) == {"channels"}

    def test_outline_reading_keeps_open_water_and_the_learning(self, cfg):
        shared = self._tree(cfg, {"contact": {"dx_segment": 0.005}})
        assert "learning" in shared and "channels" in shared
        assert all(
            f"open_water/{c}" in shared for c in cfg["open_water"]["controllers"]
        )

    def test_shc_reading_shares_the_serpenoid_runs(self, cfg):
        # a serpenoid run reads no shc field (shcsnake.stages)
        shared = self._tree(cfg, {"shc": {"x_min": 0.0005}})
        family = {c: s["family"] for c, s in cfg["controllers"].items()}
        for s in experiment_names():
            for c in cfg[s]["controllers"]:
                assert (f"{s}/{c}" in shared) == (family[c] == "serpenoid"), (s, c)
        assert "learning" not in shared

    def test_channel_reading_reruns_only_the_uneven_channels(self, cfg):
        shared = self._tree(cfg, {"uneven": {"width_min_rule": "euclidean"}})
        assert "channels" not in shared and "learning" in shared
        assert not any(k.startswith("uneven/") for k in shared)
        assert all(f"straight/{c}" in shared for c in cfg["straight"]["controllers"])

    def test_learning_reading_reruns_only_the_learned_controllers(self, cfg):
        shared = self._tree(cfg, {"learning": {"cot_norm": "scalar"}})
        assert "learning" not in shared
        for s in experiment_names():
            for c in cfg[s]["controllers"]:
                assert (f"{s}/{c}" in shared) == ("learned" not in c), (s, c)

    def test_learned_controllers_read_the_weights_of_their_learning_tree(self, cfg):
        from shcsnake import layout
        from shcsnake.readings import tree_config, tree_path

        a = tree_config(cfg, {"metrics": {"cot_distance": "displacement"}}, "x")
        b = tree_config(cfg, {"learning": {"duration": 60.0}}, "y")
        assert tree_path(a, layout.WEIGHTS) == "results/learning/weights.json"
        assert (
            tree_path(b, layout.WEIGHTS) == "results/readings/y/learning/weights.json"
        )
        # where the outputs go is not in the model config
        assert (
            "weights_file" not in a["learning"] and "weights_file" not in b["learning"]
        )

    def test_a_reading_shares_with_an_earlier_reading_too(self, cfg):
        from shcsnake.readings import tree_configs

        trees = tree_configs(cfg, {
            "a_scalar": {"learning": {"cot_norm": "scalar"}},
            "b_euclid": {"uneven": {"width_min_rule": "euclidean"}},
            "c_both": {"learning": {"cot_norm": "scalar"},
                       "uneven": {"width_min_rule": "euclidean"}},
        })  # fmt: skip
        both = trees["c_both"]["tree"]["from"]
        assert both["learning"] == "results/readings/a_scalar"
        assert both["channels"] == "results/readings/b_euclid"
        assert both["uneven/shc_lu"] == "results/readings/b_euclid"
        assert both["open_water/shc_learned"] == "results/readings/a_scalar"
        assert "uneven/shc_learned_T" not in both  # new learning, new channels

    def test_every_overlay_in_config_readings_is_a_valid_reading(self, cfg):
        from pathlib import Path

        from shcsnake.readings import load_readings, tree_config

        root = Path(__file__).resolve().parents[1] / "config" / "readings"
        readings = load_readings(root)
        assert len(readings) >= 10
        for name, overlay in readings.items():
            assert (root / f"{name}.yaml").read_text().startswith("#")  # the words
            c = tree_config(cfg, overlay, name)
            validate_config(c)
            assert c != cfg


class TestLoadReadings:
    def test_bad_names_are_rejected(self, tmp_path):
        from shcsnake.readings import DEFAULT_TREE, load_readings

        for name, match in (("not-an-id", "identifier"), (DEFAULT_TREE, "default")):
            d = tmp_path / name
            d.mkdir()
            (d / f"{name}.yaml").write_text("# words\nshc:\n  x_min: 0.0005\n")
            with pytest.raises(ValueError, match=match):
                load_readings(d)

    def test_an_overlay_must_be_a_mapping(self, tmp_path):
        from shcsnake.readings import load_readings

        (tmp_path / "a.yaml").write_text("- 1\n- 2\n")
        with pytest.raises(ValueError, match="mapping"):
            load_readings(tmp_path)


@pytest.mark.parametrize(
    "section, key, values",
    [
        ("metrics", "v_avg_divisor", "shcsnake.metrics:V_AVG_DIVISORS"),
        ("metrics", "cot_distance", "shcsnake.metrics:COT_DISTANCES"),
        ("uneven", "width_min_rule", "shcsnake.channels:WIDTH_MIN_RULES"),
        ("learning", "cot_norm", "shcsnake.learn:COT_NORMS"),
    ],
)
def test_code_defaults_are_the_schemas_and_the_configs(cfg, section, key, values):
    # a caller that omits the key gets the same reading as the default config
    import importlib

    from shcsnake.config import load_schema

    module, name = values.split(":")
    options = getattr(importlib.import_module(module), name)
    entry = load_schema()["properties"][section]["properties"][key]
    assert set(options) == set(entry["enum"])
    assert options[0] == entry["default"] == cfg[section][key]
