"""Tests of shcsnake.aggregate and ``shcsnake aggregate``."""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from shcsnake.aggregate import (
    aggregate_files,
    aggregate_runs,
    git_commit,
    make_provenance,
    package_versions,
    read_provenance,
    read_runs,
    write_runs,
)
from shcsnake.cli import main
from shcsnake.config import config_hash, load_config
from shcsnake.study import Study

REPO = Path(__file__).resolve().parents[1]


#: The paper config's controllers in the order of their ids.
ORDER = Study.from_config(load_config()).order


def _open_water(controllers=("shc_learned", "serpenoid")) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "experiment": "open_water",
            "controller": list(controllers),
            "environment": "open",
            "seed": 7,
            "status": "ok",
            "v_avg": np.linspace(0.2, 0.3, len(controllers)),
            "cot": 0.1,
        }
    )


def _uneven(controller: str, channels) -> pd.DataFrame:
    channels = list(channels)
    return pd.DataFrame(
        {
            "experiment": "uneven",
            "controller": controller,
            "environment": [f"uneven:{c}" for c in channels],
            "channel": channels,
            "seed": 7,
            "status": ["ok"] * (len(channels) - 1) + ["excluded"],
            "progress": ["continual"] * (len(channels) - 1) + ["ceased"],
            "v_avg": np.arange(len(channels), dtype=float) / 10,
            "cot": 1.5,
        }
    )


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


class TestAggregateRuns:
    def test_aggregate_runs_orders_controllers_in_spec_order(self):
        df = aggregate_runs([_open_water(tuple(reversed(ORDER)))], ORDER)
        assert df["controller"].tolist() == list(ORDER)
        dtype = df["controller"].dtype
        assert isinstance(dtype, pd.CategoricalDtype) and dtype.ordered
        assert list(dtype.categories) == list(ORDER)

    def test_aggregate_runs_sorts_by_experiment_controller_channel(self):
        frames = [
            _uneven("shc_lu_T", [4, 3]),
            _uneven("serpenoid", [2, 1, 0]),
            _open_water(),
        ]
        df = aggregate_runs(frames, ORDER)
        assert df["experiment"].tolist()[:2] == ["open_water"] * 2
        unev = df[df["experiment"] == "uneven"]
        assert unev["controller"].tolist() == ["serpenoid"] * 3 + ["shc_lu_T"] * 2
        assert unev["channel"].tolist() == [0, 1, 2, 3, 4]
        assert df.index.tolist() == list(range(len(df)))

    def test_aggregate_runs_is_independent_of_input_order(self):
        frames = [_uneven("shc_lu_T", [1, 0]), _open_water(), _uneven("shc_lu", [0])]
        a = aggregate_runs(frames, ORDER)
        b = aggregate_runs(frames[::-1], ORDER)
        pd.testing.assert_frame_equal(a, b)

    def test_aggregate_runs_makes_label_columns_ordered_categoricals(self):
        df = aggregate_runs([_uneven("serpenoid", [0, 1]), _open_water()], ORDER)
        for col, first in [("experiment", "open_water"), ("status", "ok")]:
            assert df[col].dtype.ordered
            assert df[col].cat.categories[0] == first
        assert list(df["progress"].cat.categories) == [
            "continual",
            "intermittent",
            "ceased",
        ]
        # open-water rows have no progress category
        assert df.loc[df["experiment"] == "open_water", "progress"].isna().all()

    def test_aggregate_runs_keeps_channel_integer_when_missing_elsewhere(self):
        df = aggregate_runs([_open_water(), _uneven("serpenoid", [5, 6])], ORDER)
        assert str(df["channel"].dtype) == "Int64"
        assert df["channel"].dropna().tolist() == [5, 6]

    def test_aggregate_runs_puts_known_columns_first(self):
        frame = _open_water()[["cot", "v_avg", "controller", "experiment"]]
        frame["extra"] = 1
        df = aggregate_runs([frame], ORDER)
        assert df.columns.tolist() == [
            "experiment",
            "controller",
            "v_avg",
            "cot",
            "extra",
        ]

    def test_aggregate_runs_with_unknown_controller_raises(self):
        bad = _open_water(("serpenoid", "snake_9000"))
        with pytest.raises(ValueError, match="snake_9000"):
            aggregate_runs([bad], ORDER)

    def test_aggregate_runs_without_controller_column_raises(self):
        with pytest.raises(ValueError, match="controller"):
            aggregate_runs([pd.DataFrame({"v_avg": [1.0]})], ORDER)

    def test_aggregate_runs_without_tables_raises(self):
        with pytest.raises(ValueError, match="no run tables"):
            aggregate_runs([], ORDER)

    def test_aggregate_runs_accepts_empty_shard(self):
        empty = _uneven("serpenoid", [0]).iloc[:0]
        df = aggregate_runs([empty, _uneven("serpenoid", [1, 2])], ORDER)
        assert len(df) == 2


class TestProvenance:
    def test_make_provenance_records_hash_commit_and_versions(self, cfg):
        df = aggregate_runs([_open_water()], ORDER)
        prov = make_provenance(df, cfg)
        assert prov["config_hash"] == config_hash(cfg)
        assert prov["git_commit"]
        assert set(prov["versions"]) >= {
            "numpy",
            "scipy",
            "pandas",
            "numba",
            "shcsnake",
        }
        assert prov["n_rows"] == 2

    def test_make_provenance_without_config_uses_the_rows_hash(self):
        df = _open_water()
        df["config_hash"] = "abc123abc123"
        assert make_provenance(df)["config_hash"] == "abc123abc123"
        df.loc[0, "config_hash"] = "other"
        assert make_provenance(df)["config_hash"] == "unknown"

    def test_git_commit_honours_environment_override(self, monkeypatch):
        monkeypatch.setenv("SHCSNAKE_GIT_COMMIT", "deadbeef")
        assert git_commit() == "deadbeef"

    def test_git_commit_reads_head_without_git(self, tmp_path, monkeypatch):
        monkeypatch.delenv("SHCSNAKE_GIT_COMMIT", raising=False)
        git = tmp_path / "repo" / ".git"
        (git / "refs" / "heads").mkdir(parents=True)
        (git / "HEAD").write_text("ref: refs/heads/main\n")
        (git / "refs" / "heads" / "main").write_text("0123abcd\n")
        from shcsnake import aggregate

        assert aggregate._read_head(git) == "0123abcd"
        (git / "refs" / "heads" / "main").unlink()
        (git / "packed-refs").write_text("# pack-refs\n4567ef01 refs/heads/main\n")
        assert aggregate._read_head(git) == "4567ef01"

    def test_package_versions_names_shcsnake(self):
        import shcsnake

        assert package_versions()["shcsnake"] == shcsnake.__version__


class TestWrite:
    def test_write_runs_round_trips_with_categoricals(self, tmp_path):
        df = aggregate_runs([_uneven("shc_lu", [0, 1]), _open_water()], ORDER)
        out = tmp_path / "runs.parquet"
        write_runs(df, out, {"config_hash": "x"})
        back = read_runs(out)
        pd.testing.assert_frame_equal(back, df)
        assert list(back["controller"].cat.categories) == list(ORDER)
        assert read_provenance(out) == {"config_hash": "x"}
        assert list(tmp_path.iterdir()) == [out]  # no temporary file left

    def test_aggregate_files_is_byte_identical_for_identical_inputs(
        self, tmp_path, cfg
    ):
        paths = []
        for i, frame in enumerate([_open_water(), _uneven("serpenoid", [0, 1])]):
            p = tmp_path / f"in{i}.parquet"
            frame.to_parquet(p)
            paths.append(p)
        a, b = tmp_path / "a.parquet", tmp_path / "b.parquet"
        aggregate_files(paths, a, cfg)
        aggregate_files(paths, b, cfg)
        assert _sha(a) == _sha(b)


class TestCli:
    def _inputs(self, tmp_path):
        paths = []
        for name, frame in [
            ("s0", _uneven("shc_lu_T", [0, 1])),
            ("s1", _uneven("shc_lu_T", [2])),
        ]:
            p = tmp_path / f"{name}.parquet"
            frame.to_parquet(p)
            paths.append(str(p))
        return paths

    def test_cli_aggregate_writes_table_with_config_hash(self, tmp_path, cfg):
        cfg_path = tmp_path / "cfg.yaml"
        cfg_path.write_text(yaml.safe_dump(cfg))
        out = tmp_path / "out" / "runs.parquet"
        code = main(
            ["aggregate", *self._inputs(tmp_path), "--config", str(cfg_path)]
            + ["--out", str(out)]
        )
        assert code == 0
        df = read_runs(out)
        assert df["channel"].tolist() == [0, 1, 2]
        assert read_provenance(out)["config_hash"] == config_hash(cfg)

    def test_cli_aggregate_missing_input_exits_2(self, tmp_path, capsys):
        code = main(["aggregate", str(tmp_path / "nope.parquet"), "--out", "x.pq"])
        assert code == 2
        assert "nope.parquet" in capsys.readouterr().err

    def test_cli_aggregate_unreadable_input_exits_2(self, tmp_path, capsys):
        bad = tmp_path / "bad.parquet"
        bad.write_text("not parquet")
        out = tmp_path / "o.parquet"
        code = main(["aggregate", str(bad), "--out", str(out)])
        assert code == 2
        assert not out.exists()

    def test_cli_aggregate_unknown_controller_exits_2(self, tmp_path, capsys):
        p = tmp_path / "in.parquet"
        _open_water(("serpenoid", "eel")).to_parquet(p)
        code = main(["aggregate", str(p), "--out", str(tmp_path / "o.parquet")])
        assert code == 2
        assert "eel" in capsys.readouterr().err

    def test_cli_aggregate_bad_config_exits_2(self, tmp_path, capsys):
        cfg_path = tmp_path / "cfg.yaml"
        cfg_path.write_text("seed: -1\n")
        code = main(
            ["aggregate", *self._inputs(tmp_path), "--config", str(cfg_path)]
            + ["--out", str(tmp_path / "o.parquet")]
        )
        assert code == 2


class TestConfigControllers:
    def test_controller_categories_are_the_configs_in_the_order_of_their_ids(self, cfg):
        from shcsnake import controllers

        # listed first, but its id is the last: the ids decide the order
        sinusoid = {"id": 9, "family": "serpenoid", "tactile": False}
        cfg = {**cfg, "controllers": {"sinusoid": sinusoid, **cfg["controllers"]}}
        order = controllers(cfg)
        assert order[-1] == "sinusoid" and order[:-1] == ORDER
        df = aggregate_runs([_open_water(("sinusoid", "serpenoid"))], order)
        assert list(df["controller"].cat.categories) == list(order)
        assert df["controller"].tolist() == ["serpenoid", "sinusoid"]
        with pytest.raises(ValueError, match="sinusoid"):  # not a default controller
            aggregate_runs([_open_water(("serpenoid", "sinusoid"))], ORDER)

    def test_amplitude_and_phase_columns_follow_the_joints_present(self):
        df = _open_water(("serpenoid",))
        for j in (3, 1, 2):
            df[f"amp_{j}"] = float(j)
        df["phase_2"], df["phase_1"] = 2.0, 1.0
        df["config_hash"] = "abc"
        cols = list(aggregate_runs([df], ORDER).columns)
        # in RUN_COLUMNS' place: after the metrics, before the provenance
        i = cols.index("cot") + 1
        assert cols[i:] == [
            "amp_1",
            "amp_2",
            "amp_3",
            "phase_1",
            "phase_2",
            "config_hash",
        ]
