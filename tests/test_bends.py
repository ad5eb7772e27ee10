"""The bend and junction channels (environments.bends): environments, seed identity and the
finish of a run along the path (arc-length progress, the exit taken in a T channel)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from shcsnake import bend_channels as cf
from shcsnake.config import load_config
from shcsnake.environments import EXPERIMENTS
from shcsnake.environments.bends import BENDS, T_OFFSET
from shcsnake.environments.channel import channel_summary
from shcsnake.sim import Run

CFG = load_config()


@pytest.fixture(scope="module")
def table():
    return cf.generate_table(CFG["seed"], dict(CFG["bends"], n_s=2, n_t=2))


def _run(t, x, y, x_tail):
    series = pd.DataFrame({"t": t, "x_cm": x, "y_cm": y, "x_tail": x_tail,
                           "energy": 2.0 * t})  # fmt: skip
    return Run("shc_lu_T", "t:0", float(t[-1]), "ok", {}, series)


def test_bends_is_registered_and_sharded(table):
    assert EXPERIMENTS["bends"] is BENDS and BENDS.sharded
    envs = BENDS.environments(CFG, channels=table)
    assert [e.label for e in envs] == ["s:0", "s:1", "t:0", "t:1"]
    assert [e.env_id for e in envs] == [0, 1, T_OFFSET, T_OFFSET + 1]
    halves = [BENDS.environments(CFG, channels=table, shard=k, n_shards=2)
              for k in (0, 1)]  # fmt: skip
    assert sorted(e.label for h in halves for e in h) == sorted(e.label for e in envs)
    assert not any(e.steering for e in envs)  # bends.steering: false
    steered = BENDS.environments(dict(CFG, bends=dict(CFG["bends"], steering=True)),
                                  channels=table)  # fmt: skip
    assert [e.steering for e in steered] == [True, True, False, False]


def test_parse_names_a_channel(table, tmp_path):
    path = tmp_path / "ch.parquet"
    table.to_parquet(path)
    env = BENDS.parse(CFG, f"{path}#t1")
    assert env.label == "t:1" and env.env_id == T_OFFSET + 1
    with pytest.raises(ValueError, match="malformed"):
        BENDS.parse(CFG, f"{path}#x1")


def test_t_run_records_the_exit_and_when(table):
    env = BENDS.environments(CFG, channels=table)[2]
    stem = env.path.stem.length
    xe = env.path.stem.xy[-1, 0]
    # along the stem at 0.1 m/s, then 1 m up the left (+y) exit
    t = np.arange(0, 60.01, 0.1)
    s = 0.5 + 0.1 * t
    x = np.minimum(s, xe) + 0.0
    y = np.maximum(s - xe, 0.0)
    run = _run(t, x, y, x - 0.55)
    out = channel_summary(BENDS, CFG, env, run)
    assert out["extra"]["exit"] == "left"
    depth = CFG["bends"]["exit_depth"]
    assert out["extra"]["t_exit"] == pytest.approx((xe + depth - 0.5) / 0.1, abs=0.11)
    # progress along the arc length: 0.1 m/s all the way, round the corner
    assert out["v_avg"] == pytest.approx(0.1, rel=1e-6)
    assert out["progress"] == "continual"
    assert abs(stem - xe) < 1e-12
    # mirrored: the right exit
    out = channel_summary(BENDS, CFG, env, _run(t, x, -y, x - 0.55))
    assert out["extra"]["exit"] == "right"


def test_t_run_that_stalls_at_the_junction_takes_no_exit(table):
    env = BENDS.environments(CFG, channels=table)[2]
    xe = env.path.stem.xy[-1, 0]
    t = np.arange(0, 60.01, 0.1)
    x = np.minimum(0.5 + 0.1 * t, xe - 0.2)
    out = channel_summary(BENDS, CFG, env, _run(t, x, 0 * t, x - 0.55))
    assert out["extra"]["exit"] == "none" and np.isnan(out["extra"]["t_exit"])
    assert out["progress"] == "ceased"


def test_s_run_progress_is_the_arc_length(table):
    env = BENDS.environments(CFG, channels=table)[0]
    xy = env.path.xy
    cum = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))])
    t = np.arange(0, 60.01, 0.1)
    s = 0.5 + 0.05 * t
    x, y = np.interp(s, cum, xy[:, 0]), np.interp(s, cum, xy[:, 1])
    out = channel_summary(BENDS, CFG, env, _run(t, x, y, x - 0.55))
    assert out["v_avg"] == pytest.approx(0.05, rel=1e-3)  # not the X_CM rate
    assert (x[-1] - x[0]) / 60 < 0.049
    assert out["extra"] == {
        "channel_type": "S",
        "exit": "",
        "t_exit": out["extra"]["t_exit"],
    }


def test_never_entering_is_excluded(table):
    env = BENDS.environments(CFG, channels=table)[0]
    t = np.arange(0, 10.01, 0.1)
    out = channel_summary(BENDS, CFG, env, _run(t, 0 * t + 0.6, 0 * t, 0 * t))
    assert out["status"] == "excluded"


def test_report_statistics_and_table(tmp_path):
    from shcsnake.experiment_report import report_stats, report_table

    rng = np.random.default_rng(5)
    rows = []
    for kind in ("S", "T"):
        for k, c in enumerate(("serpenoid_T", "shc_lu_T")):
            for ch in range(8):
                rows.append({
                    "controller": c, "channel_type": kind, "status": "ok",
                    "v_avg": 0.02 + 0.03 * k + rng.normal(0, 0.002),
                    "cot": 5.0 - k + rng.normal(0, 0.1),
                    "progress": "continual" if ch % 2 else "ceased",
                    "exit": ("left" if ch < 4 else "none") if kind == "T" else "",
                    "t_exit": 30.0 + ch if (kind == "T" and ch < 4) else np.nan,
                })  # fmt: skip
    runs = pd.DataFrame(rows)
    cfg = dict(CFG, stats=dict(CFG["stats"], n_resamples=200))
    order = ["serpenoid_T", "shc_lu_T"]
    res = report_stats(BENDS, runs, cfg, tmp_path, order)
    assert res["S", "v_avg"].kruskal.p < 0.01  # the speeds differ by 15 sd
    table, display = report_table(BENDS, runs, tmp_path, order)
    assert len(table) == 4 and list(display["type"]) == ["S", "S", "T", "T"]
    t = table.set_index(["channel_type", "controller"])
    assert t.loc[("T", "shc_lu_T"), "exit_left_pct"] == 50.0
    assert t.loc[("T", "shc_lu_T"), "t_exit_median"] == 31.5
    assert t.loc[("S", "serpenoid_T"), "continual_pct"] == 50.0
    lo, hi = t.loc[("S", "shc_lu_T"), ["v_avg_lower", "v_avg_upper"]]
    assert lo < t.loc[("S", "shc_lu_T"), "v_avg"] < hi


def test_bends_controllers_must_be_defined():
    from shcsnake.config import ConfigError, validate_config

    cfg = load_config()
    cfg["bends"]["controllers"] = ["shc_lu_T", "no_such_controller"]
    with pytest.raises(ConfigError, match="bends.controllers: unknown controller"):
        validate_config(cfg)


def test_cli_bends_channels_writes_the_table(tmp_path):
    from shcsnake.cli import main

    out = tmp_path / "ch.parquet"
    rc = main(["experiment", "bends", "channels", "--out", str(out),
               "--set", "bends.n_s=1", "--set", "bends.n_t=2"])  # fmt: skip
    assert rc == 0
    table = pd.read_parquet(out)
    pairs = set(zip(table["kind"], table["channel"], strict=True))
    assert pairs == {("s", 0), ("t", 0), ("t", 1)}
    expected = cf.generate("t", 1, CFG["seed"], CFG["bends"])
    got = cf.read_channel(table, "t", 1, CFG["bends"]["lead_in_length"])
    np.testing.assert_array_equal(got.chains[2], expected.chains[2])
