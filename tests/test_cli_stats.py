"""Tests of the ``shcsnake stats`` sub-command (SPEC §9)."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

import shcsnake.cli as cli
from shcsnake import STUDY_CONTROLLERS
from shcsnake.config import load_config
from shcsnake.stats import run_stats

QUERY = "experiment == 'uneven' and status == 'ok'"


@pytest.fixture(autouse=True)
def only_stats_command(monkeypatch):
    """Build the real dispatcher with only this sub-command (others may be in flux)."""
    monkeypatch.setattr(cli, "COMMANDS", ("stats",))


@pytest.fixture
def runs() -> pd.DataFrame:
    rng = np.random.default_rng(42)
    n = 12
    ctrl = pd.Categorical(
        np.repeat(STUDY_CONTROLLERS[::-1], n),  # rows not in SPEC order
        categories=STUDY_CONTROLLERS,
        ordered=True,
    )
    v = rng.gamma(3.0, 0.02, ctrl.size) + np.repeat(np.arange(5), n) * 0.01
    cot = 1.0 / v
    cot[[0, 14]] = np.nan  # undefined COT (both rows kept by QUERY)
    status = np.where(np.arange(ctrl.size) % 10 == 3, "excluded", "ok")
    df = pd.DataFrame(
        {
            "experiment": "uneven",
            "controller": ctrl,
            "channel": np.tile(np.arange(n), 5),
            "status": status,
            "v_avg": v,
            "cot": cot,
            "progress": "continual",
        }
    )
    other = df.iloc[:4].assign(experiment="straight", v_avg=100.0)
    return pd.concat([df, other], ignore_index=True)


@pytest.fixture
def runs_path(tmp_path, runs):
    path = tmp_path / "runs.parquet"
    runs.to_parquet(path)
    return path


def run_cli(*argv: str) -> int:
    return cli.main(["stats", *map(str, argv)])


class TestStatsCommand:
    def test_stats_end_to_end(self, runs_path, runs, tmp_path, capsys):
        out = tmp_path / "out"
        rc = run_cli(
            runs_path, "--value", "v_avg", "--group", "controller", "--out", out,
            "--query", QUERY, "--seed", 5, "--n-resamples", 400,
        )  # fmt: skip
        assert rc == 0
        summary = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
        kept = runs.query(QUERY)
        assert summary["n_total"] == len(kept) and summary["seed"] == 5
        kw = pd.read_csv(out / "kruskal.csv")
        dunn = pd.read_csv(out / "dunn.csv")
        bca = pd.read_csv(out / "bca.csv")
        assert {"H", "p", "df", "n_total"} <= set(kw.columns)
        assert {
            "group_a",
            "group_b",
            "mean_rank_diff",
            "lower",
            "upper",
            "z",
            "p_adj",
        } <= set(dunn.columns)
        assert {"group", "n", "mean", "lower", "upper", "reason"} <= set(bca.columns)
        assert kw.df[0] == 4 and kw.H[0] == pytest.approx(summary["H"])
        assert list(bca.group) == list(STUDY_CONTROLLERS)  # categorical order
        assert len(dunn) == 10 and tuple(dunn.iloc[0, :2]) == STUDY_CONTROLLERS[:2]
        assert (
            bca.n.tolist() == kept.groupby("controller", observed=True).size().tolist()
        )

    def test_stats_matches_run_stats(self, runs_path, runs, tmp_path):
        rc = run_cli(
            runs_path, "--value", "cot", "--group", "controller", "--out", tmp_path / "cli",
            "--query", QUERY, "--seed", 3, "--n-resamples", 300,
        )  # fmt: skip
        assert rc == 0
        run_stats(runs.query(QUERY), "cot", "controller", tmp_path / "py", 3, 300)
        for name in ("kruskal.csv", "dunn.csv", "bca.csv"):
            assert (tmp_path / "cli" / name).read_bytes() == (
                tmp_path / "py" / name
            ).read_bytes()
        bca = pd.read_csv(tmp_path / "cli" / "bca.csv")
        assert bca.n_dropped.sum() == 2  # the two NaN COTs

    def test_stats_defaults_from_config(self, runs_path, tmp_path, capsys):
        rc = run_cli(
            runs_path, "--value", "v_avg", "--group", "controller", "--out", tmp_path,
            "--set", "stats.n_resamples=250",
        )  # fmt: skip
        assert rc == 0
        summary = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
        assert summary["seed"] == load_config()["seed"]
        assert summary["n_resamples"] == 250

    def test_stats_default_n_resamples_is_config(self, runs_path, tmp_path, capsys):
        rc = run_cli(
            runs_path, "--value", "v_avg", "--group", "controller", "--out", tmp_path,
            "--query", "controller == 'serpenoid'",
        )  # fmt: skip
        assert rc == 0
        summary = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
        assert summary["n_resamples"] == load_config()["stats"]["n_resamples"]
        assert summary["H"] is None and "at least 2 groups" in summary["reason"]

    def test_stats_same_seed_same_files(self, runs_path, tmp_path):
        for d in ("a", "b"):
            run_cli(
                runs_path, "--value", "v_avg", "--group", "controller",
                "--out", tmp_path / d, "--seed", 9, "--n-resamples", 200,
            )  # fmt: skip
        assert (tmp_path / "a" / "bca.csv").read_bytes() == (
            tmp_path / "b" / "bca.csv"
        ).read_bytes()

    def test_stats_order_option(self, runs_path, tmp_path):
        rc = run_cli(
            runs_path, "--value", "v_avg", "--group", "controller", "--out", tmp_path,
            "--order", "shc_lu,serpenoid", "--n-resamples", 100,
        )  # fmt: skip
        assert rc == 0
        assert pd.read_csv(tmp_path / "bca.csv").group.tolist() == [
            "shc_lu",
            "serpenoid",
        ]


class TestStatsUsageErrors:
    @pytest.mark.parametrize(
        ("extra", "needle"),
        [
            (["--value", "speed", "--group", "controller"], "'speed'"),
            (["--value", "v_avg", "--group", "ctrl"], "'ctrl'"),
            (["--value", "progress", "--group", "controller"], "not numeric"),
            (
                ["--value", "v_avg", "--group", "controller", "--query", "nope =="],
                "--query",
            ),
            (
                ["--value", "v_avg", "--group", "controller", "--query", "zzz > 1"],
                "--query",
            ),
            (
                ["--value", "v_avg", "--group", "controller", "--n-resamples", "0"],
                "--n-resamples",
            ),
            (
                ["--value", "v_avg", "--group", "controller", "--confidence", "95"],
                "--confidence",
            ),
            (["--value", "v_avg", "--group", "controller", "--alpha", "0"], "--alpha"),
            (
                [
                    "--value",
                    "v_avg",
                    "--group",
                    "controller",
                    "--order",
                    "foo,serpenoid",
                ],
                "foo",
            ),
            (["--value", "v_avg", "--group", "controller", "--seed", "-1"], "--seed"),
            (
                ["--value", "v_avg", "--group", "controller", "--set", "stats.nope=1"],
                "stats.nope",
            ),
        ],
    )
    def test_stats_bad_input_exits_2(self, runs_path, tmp_path, capsys, extra, needle):
        rc = run_cli(runs_path, "--out", tmp_path / "out", *extra)
        err = capsys.readouterr().err
        assert rc == 2
        assert err.startswith("shcsnake stats: error:") and needle in err
        assert len(err.strip().splitlines()) == 1
        assert not (tmp_path / "out").exists()

    def test_stats_missing_file_exits_2(self, tmp_path, capsys):
        missing = tmp_path / "nope.parquet"
        rc = run_cli(
            missing, "--value", "v_avg", "--group", "controller", "--out", tmp_path
        )
        err = capsys.readouterr().err
        assert rc == 2 and "not found" in err and "nope.parquet" in err

    def test_stats_not_parquet_exits_2(self, tmp_path, capsys):
        bad = tmp_path / "runs.parquet"
        bad.write_text("not parquet\n")
        rc = run_cli(
            bad, "--value", "v_avg", "--group", "controller", "--out", tmp_path
        )
        err = capsys.readouterr().err
        assert rc == 2 and "parquet" in err and len(err.strip().splitlines()) == 1

    def test_stats_out_is_a_file_exits_2(self, runs_path, tmp_path, capsys):
        blocker = tmp_path / "file"
        blocker.write_text("x")
        rc = run_cli(
            runs_path, "--value", "v_avg", "--group", "controller", "--out", blocker
        )
        assert rc == 2 and "--out" in capsys.readouterr().err

    def test_stats_missing_required_option_exits_2(self, runs_path, tmp_path):
        with pytest.raises(SystemExit) as exc:
            run_cli(runs_path, "--group", "controller", "--out", tmp_path)
        assert exc.value.code == 2


def test_power_command_writes_csv_and_json(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(cli, "COMMANDS", ("stats",))
    out = tmp_path / "power.csv"
    code = cli.main(
        ["power", "--out", str(out), "--set", "stats.power_effect_size=0.4"]
    )
    assert code == 0
    printed = json.loads(capsys.readouterr().out)
    df = pd.read_csv(out)
    assert printed["effect_size"] == 0.4 == df.loc[0, "effect_size"]
    assert printed["n_per_group"] == df.loc[0, "n_per_group"] == 25
    assert printed["out"] == str(out)


def test_power_command_bad_key_is_usage_error(tmp_path, capsys):
    code = cli.main(
        ["power", "--out", str(tmp_path / "p.csv"), "--set", "stats.nope=1"]
    )
    assert code == 2
    assert "nope" in capsys.readouterr().err
