"""``shcsnake channels`` (SPEC §9)."""

from __future__ import annotations

import json

import pandas as pd
import pytest

from shcsnake.channels import read_channels_metadata, uneven_channel
from shcsnake.cli import main


class TestCliChannels:
    def test_cli_channels_writes_parquet(self, tmp_path, capsys, cfg):
        out = tmp_path / "channels.parquet"
        rc = main(["channels", "--n", "2", "--seed", "7", "--out", str(out)])
        assert rc == 0
        summary = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
        assert summary["n"] == 2 and summary["seed"] == 7
        df = pd.read_parquet(out)
        assert {"channel", "x", "y_lower", "y_upper"} <= set(df.columns)
        assert sorted(df["channel"].unique()) == [0, 1]
        assert summary["rows"] == len(df)
        assert read_channels_metadata(out)["seed"] == 7
        ref = uneven_channel(1, 7, cfg["uneven"])
        got = df[df["channel"] == 1]
        assert got["y_upper"].to_list() == ref.y_upper.tolist()

    def test_cli_channels_set_overrides_a_key(self, tmp_path, capsys, cfg):
        """--set (issue 23), like every command that reads the config."""
        out = tmp_path / "channels.parquet"
        argv = ["channels", "--n", "1", "--seed", "7", "--out", str(out)]
        assert main([*argv, "--set", "uneven.width_max=0.6"]) == 0
        df = pd.read_parquet(out)
        ref = uneven_channel(0, 7, {**cfg["uneven"], "width_max": 0.6})
        assert df["y_upper"].to_list() == ref.y_upper.tolist()
        assert (
            ref.y_upper.tolist() != uneven_channel(0, 7, cfg["uneven"]).y_upper.tolist()
        )

    @pytest.mark.parametrize(
        "argv, match",
        [
            (["--n", "0", "--seed", "1"], "--n"),
            (["--n", "2", "--seed", "-3"], "--seed"),
        ],
    )
    def test_cli_channels_bad_input_exits_2(self, tmp_path, capsys, argv, match):
        out = tmp_path / "x.parquet"
        rc = main(["channels", *argv, "--out", str(out)])
        assert rc == 2
        err = capsys.readouterr().err.strip()
        assert match in err and len(err.splitlines()) == 1
        assert not out.exists()

    def test_cli_channels_non_integer_exits_2(self, tmp_path):
        with pytest.raises(SystemExit) as exc:
            main(["channels", "--n", "two", "--out", str(tmp_path / "x.parquet")])
        assert exc.value.code == 2

    def test_cli_channels_missing_config_exits_2(self, tmp_path, capsys):
        rc = main(
            ["channels", "--n", "1", "--out", str(tmp_path / "x.parquet"),
             "--config", str(tmp_path / "nope.yaml")]
        )  # fmt: skip
        assert rc == 2
