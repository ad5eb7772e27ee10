"""Experiments: environments, seeds from stable ids, run rows, the experiment CLI."""

from __future__ import annotations

import pandas as pd
import pytest

from shcsnake.channels import generate_uneven_channels
from shcsnake.cli import main
from shcsnake.config import load_config
from shcsnake.experiments import (
    environments,
    parse_environment,
    run_experiment,
    seed_key,
    straight_widths,
)


def test_straight_widths_are_the_papers_51():
    w = straight_widths(load_config())
    assert len(w) == 51 and w[0] == 0.2 and w[-1] == 0.7 and w[10] == 0.3


def test_seed_keys_come_from_stable_ids_not_positions(cfg):
    ch = generate_uneven_channels(6, cfg["seed"], cfg["uneven"])
    shard1 = environments(cfg, "uneven", channels=ch, shard=1, n_shards=2)
    assert [e.channel for e in shard1] == [1, 3, 5]
    lu, serpenoid = (cfg["controllers"][c]["id"] for c in ("shc_lu_T", "serpenoid"))
    assert seed_key(shard1[0], lu) == (3, 3, 1)
    assert seed_key(parse_environment(cfg, "straight:0.30"), serpenoid) == (2, 0, 300)


def test_shards_reproduce_the_whole(cfg):
    small = load_config(overrides=["uneven.duration=3"])
    ch = generate_uneven_channels(4, cfg["seed"], cfg["uneven"])
    whole, _ = run_experiment(
        small, "uneven", "serpenoid_T", channels=ch, progress=False
    )
    parts = [
        run_experiment(small, "uneven", "serpenoid_T", channels=ch, shard=k, n_shards=2,
                       progress=False)[0]
        for k in range(2)
    ]  # fmt: skip
    merged = pd.concat(parts).sort_values("channel").reset_index(drop=True)
    pd.testing.assert_frame_equal(
        merged, whole.sort_values("channel").reset_index(drop=True)
    )


def test_experiment_cli_writes_rows_and_series(tmp_path):
    out, series = tmp_path / "runs.parquet", tmp_path / "series.parquet"
    rc = main(["experiment", "straight", "--controller", "shc_lu_T", "--quiet",
               "--set", "straight.width_step=0.25", "--set", "straight.duration=2",
               "--set", "straight.series_width=0.45",
               "--out", str(out), "--series", str(series)])  # fmt: skip
    assert rc == 0
    runs = pd.read_parquet(out)
    assert list(runs["width"]) == [0.2, 0.45, 0.7]
    assert {"v_avg", "cot", "cot_after_1s", "amp_5", "phase_4", "config_hash"} <= set(
        runs
    )
    assert set(pd.read_parquet(series)["environment"]) == {"straight:0.45"}


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["uneven", "--controller", "shc_lu"], "--channels"),
        (["straight", "--controller", "nope"], "nope"),
        (
            [
                "uneven",
                "--controller",
                "shc_lu",
                "--channels",
                "x",
                "--shard",
                "3",
                "--n-shards",
                "2",
            ],
            "--shard",
        ),  # fmt: skip
    ],
)
def test_experiment_cli_bad_input_exits_2(capsys, tmp_path, args, needle):
    assert main(["experiment", *args, "--out", str(tmp_path / "o.parquet")]) == 2
    assert needle in capsys.readouterr().err


def _reordered(cfg: dict, ids: dict[str, int] | None = None) -> dict:
    """``cfg`` with its controllers' entries written in the reverse order (and,
    given ``ids``, those controllers' ids replaced)."""
    import copy

    from shcsnake.config import normalize_config

    out = copy.deepcopy(cfg)
    out["controllers"] = {
        c: {**spec, **({"id": ids[c]} if ids and c in ids else {})}
        for c, spec in reversed(list(cfg["controllers"].items()))
    }
    return normalize_config(out)


def _straight_rows(cfg: dict, controller: str) -> pd.DataFrame:
    small = {
        **cfg,
        "straight": {**cfg["straight"], "width_step": 0.25, "duration": 2.0},
    }
    return run_experiment(small, "straight", controller, progress=False)[0]


def test_reordering_the_controllers_changes_no_output(cfg):
    """The order of the controllers' entries in the config is not read: their ids
    give the order, the seeds and the config hash, so the runs are the same bytes."""
    from shcsnake.config import config_hash
    from shcsnake.study import study

    back = _reordered(cfg)
    assert list(back["controllers"]) == list(reversed(list(cfg["controllers"])))
    assert study(back).order == study(cfg).order
    assert config_hash(back) == config_hash(cfg)
    for c in ("serpenoid_T", "shc_lu_T"):
        pd.testing.assert_frame_equal(_straight_rows(back, c), _straight_rows(cfg, c))


def test_swapping_two_ids_moves_order_and_seeds(cfg):
    """The control for the test above: the ids, not the entries' order, are read
    (a straight run draws nothing, so its numbers stay; its spawn key does not)."""
    from shcsnake.study import study

    ids = {"serpenoid": cfg["controllers"]["serpenoid_T"]["id"],
           "serpenoid_T": cfg["controllers"]["serpenoid"]["id"]}  # fmt: skip
    swapped = _reordered(cfg, ids)
    order = study(swapped).order
    assert order.index("serpenoid_T") < order.index("serpenoid")
    new, old = (_straight_rows(c, "serpenoid_T") for c in (swapped, cfg))
    assert (new["spawn_key"] != old["spawn_key"]).all()
