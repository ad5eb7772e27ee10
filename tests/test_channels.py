"""Channel walls (§2.3.2, §2.3.3, SPEC §4): geometry rules, seeding, parquet I/O."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
from matplotlib.figure import Figure

from shcsnake.channels import (
    Walls,
    _uneven_channel,
    _validate_params,
    channel_width_profile,
    generate_uneven_channels,
    read_channel,
    read_channels,
    read_channels_metadata,
    straight_channel,
    uneven_channel,
    validate_walls,
    write_channels,
)

SEED = 20250101
N_CHANNELS = 20


@pytest.fixture(scope="module")
def params():
    from shcsnake.config import load_config

    return dict(load_config()["uneven"])


@pytest.fixture(scope="module")
def channels_df(params):
    return generate_uneven_channels(N_CHANNELS, SEED, params)


def _walls(df, c):
    return read_channel(df, c)


class TestStraightChannel:
    def test_straight_channel_geometry(self):
        w = straight_channel(0.42)
        np.testing.assert_array_equal(w.x, [-5.0, 60.0])
        np.testing.assert_array_equal(w.y_lower, [-0.21, -0.21])
        np.testing.assert_array_equal(w.y_upper, [0.21, 0.21])
        for a in w:
            assert a.dtype == np.float64 and a.flags.c_contiguous

    def test_straight_channel_rejects_bad_width(self):
        with pytest.raises(ValueError, match="width"):
            straight_channel(0.0)
        with pytest.raises(ValueError, match="x_end"):
            straight_channel(0.3, 1.0, 0.0)


class TestUnevenChannel:
    def test_uneven_channel_width_rules_hold_at_every_vertex(self, channels_df, params):
        w_min, w_max = params["width_min"], params["width_max"]
        assert params["width_min_rule"] == "vertical"  # the default reading
        for c in range(N_CHANNELS):
            prof = channel_width_profile(_walls(channels_df, c))
            assert (prof["width"] <= w_max + 1e-12).all(), c
            assert (prof["width"] >= w_min - 1e-12).all(), c

    def test_euclidean_rule_bounds_the_clearance_at_every_vertex(self, params):
        w_min = params["width_min"]
        df = generate_uneven_channels(
            N_CHANNELS, SEED, {**params, "width_min_rule": "euclidean"}
        )
        for c in range(N_CHANNELS):
            prof = channel_width_profile(_walls(df, c))
            assert (prof["width"] <= params["width_max"] + 1e-12).all(), c
            # Euclidean distance of every vertex to the whole opposite polyline;
            # the polylines' mutual distance is attained at such a vertex
            assert (prof["clearance"] >= w_min - 1e-12).all(), c

    def test_uneven_channel_lead_in_geometry(self, channels_df, params):
        half = params["lead_in_width"] / 2
        for c in range(N_CHANNELS):
            w = _walls(channels_df, c)
            lead = w.x <= params["lead_in_length"] + 1e-12
            assert w.x[0] == 0.0
            assert w.x[lead][-1] == pytest.approx(params["lead_in_length"])
            np.testing.assert_array_equal(w.y_lower[lead], -half)
            np.testing.assert_array_equal(w.y_upper[lead], half)
            np.testing.assert_allclose(np.diff(w.x), params["dx"], rtol=1e-9)
            assert w.x[-1] >= params["length"] - 1e-9
            assert not np.allclose(w.y_upper[~lead], half)  # the walk moves

    def test_uneven_channel_random_walk_step_size(self, channels_df, params):
        steps = []
        for c in range(N_CHANNELS):
            w = _walls(channels_df, c)
            walk = w.x >= params["lead_in_length"]
            steps += [np.diff(w.y_upper[walk]), np.diff(w.y_lower[walk])]
        sd = np.concatenate(steps).std()
        # N(0, sigma) steps, slightly truncated by the redraws
        assert 0.8 * params["sigma"] < sd < 1.02 * params["sigma"]

    def test_uneven_channel_same_seed_identical(self, channels_df, params):
        again = generate_uneven_channels(3, SEED, params)
        pd.testing.assert_frame_equal(
            again, channels_df[channels_df["channel"] < 3].reset_index(drop=True)
        )

    def test_uneven_channel_other_seed_differs(self, channels_df, params):
        other = uneven_channel(0, SEED + 1, params)
        assert not np.array_equal(other.y_upper, _walls(channels_df, 0).y_upper)

    def test_uneven_channel_independent_of_count(self, channels_df, params):
        few = generate_uneven_channels(3, SEED, params)
        for c in range(3):
            a, b = _walls(few, c), _walls(channels_df, c)
            for u, v in zip(a, b, strict=True):
                np.testing.assert_array_equal(u, v)
        single = uneven_channel(7, SEED, params)
        for u, v in zip(single, _walls(channels_df, 7), strict=True):
            np.testing.assert_array_equal(u, v)

    def test_uneven_channel_seed_recorded(self, channels_df, params):
        assert (channels_df["seed"] == SEED).all()
        assert channels_df.attrs["seed"] == SEED
        assert channels_df.attrs["params"]["width_min"] == params["width_min"]
        assert list(channels_df.columns) == [
            "channel",
            "x",
            "y_lower",
            "y_upper",
            "seed",
        ]

    @pytest.mark.parametrize("rule", ["vertical", "euclidean"])
    def test_uneven_channel_stuck_falls_back_and_keeps_rules(self, rule):
        # a nearly impossible band: widths within 2 mm, big steps
        p = _validate_params(
            dict(
                lead_in_length=0.2,
                lead_in_width=0.3,
                dx=0.025,
                sigma=0.2,
                width_min=0.3,
                width_max=0.302,
                length=2.0,
                width_min_rule=rule,
            )  # fmt: skip
        )
        w, stats = _uneven_channel(0, 1, p, 50, 8, 20)
        assert stats.backtracks == 20 and stats.flat_steps > 0
        prof = channel_width_profile(w)
        assert (prof["width"] <= 0.302 + 1e-12).all()
        assert (
            prof["width" if rule == "vertical" else "clearance"] >= 0.3 - 1e-12
        ).all()
        w2, stats2 = _uneven_channel(0, 1, p, 50, 8, 20)  # deterministic
        np.testing.assert_array_equal(w.y_upper, w2.y_upper)
        assert stats == stats2

    @pytest.mark.parametrize(
        "key, value, match",
        [
            ("width_max", 0.3, "width_max"),
            ("lead_in_width", 0.6, "lead_in_width"),
            ("dx", 0.0, "dx"),
            ("length", 1.0, "length"),
        ],
    )
    def test_uneven_channel_rejects_bad_params(self, params, key, value, match):
        bad = dict(params, **{key: value})
        with pytest.raises(ValueError, match=match):
            uneven_channel(0, 1, bad)

    def test_uneven_channel_rejects_bad_seed_and_channel(self, params):
        with pytest.raises(ValueError, match="seed"):
            uneven_channel(0, -1, params)
        with pytest.raises(ValueError, match="channel"):
            uneven_channel(-1, 1, params)
        with pytest.raises(ValueError, match="n must"):
            generate_uneven_channels(0, 1, params)


class TestChannelIO:
    def test_write_channels_roundtrip_with_metadata(self, channels_df, tmp_path):
        path = write_channels(channels_df, tmp_path / "sub" / "ch.parquet")
        assert sorted(p.name for p in path.parent.iterdir()) == ["ch.parquet"]
        meta = read_channels_metadata(path)
        assert meta["seed"] == SEED
        assert meta["params"] == channels_df.attrs["params"]
        back = read_channels(path)
        pd.testing.assert_frame_equal(back, channels_df)
        assert back.attrs["seed"] == SEED
        assert pq.read_schema(path).field("channel").type == "int64"

    def test_read_channel_from_path_equals_frame(self, channels_df, tmp_path):
        path = write_channels(channels_df, tmp_path / "ch.parquet")
        for u, v in zip(read_channel(path, 4), _walls(channels_df, 4), strict=True):
            np.testing.assert_array_equal(u, v)

    def test_read_channel_missing_channel(self, channels_df):
        with pytest.raises(ValueError, match="channel 99 not found"):
            read_channel(channels_df, 99)

    def test_write_channels_requires_columns(self, tmp_path):
        with pytest.raises(ValueError, match="y_upper"):
            write_channels(pd.DataFrame({"channel": [0], "x": [0.0]}), tmp_path / "a")


class TestWalls:
    def test_validate_walls_rejects_unsorted(self):
        with pytest.raises(ValueError, match="strictly increasing"):
            validate_walls(Walls(np.array([0.0, 0.0]), np.zeros(2), np.ones(2)))

    def test_channel_width_profile_straight(self):
        prof = channel_width_profile(straight_channel(0.4))
        np.testing.assert_allclose(prof["width"], 0.4)
        np.testing.assert_allclose(prof["clearance"], 0.4)
        np.testing.assert_allclose(prof["centre"], 0.0)


class TestPlotFig04:
    def test_plot_fig04_one_panel_per_channel(self, channels_df):
        from shcsnake.figures.fig04 import plot_fig04

        fig = plot_fig04(channels_df, channels=(0, 1, 2))
        assert isinstance(fig, Figure)
        assert len(fig.axes) == 3

    def test_plot_fig04_stacked_on_one_axes(self, channels_df):
        from shcsnake.figures.fig04 import plot_fig04

        fig = Figure()
        ax = fig.subplots()
        assert plot_fig04(channels_df, channels=(0, 1), ax=ax) is fig
        assert len(fig.axes) == 1
