"""S and T channels (shcsnake.bend_channels) and the centre-line paths
(shcsnake.paths: PolylinePath, BranchPath)."""

from __future__ import annotations

import numpy as np
import pytest

from shcsnake import bend_channels as cf
from shcsnake.channels import straight_channel, uneven_channel
from shcsnake.config import load_config
from shcsnake.paths import BranchPath, Line, PolylinePath

CFG = load_config()
P = CFG["bends"]
SEED = CFG["seed"]


def _segments_cross(a, b):
    """Whether any segment of polyline a properly crosses any of polyline b."""
    p, r = a[:-1, None], (a[1:] - a[:-1])[:, None]
    q, s = b[None, :-1], (b[1:] - b[:-1])[None]
    den = r[..., 0] * s[..., 1] - r[..., 1] * s[..., 0]
    qp = q - p
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (qp[..., 0] * s[..., 1] - qp[..., 1] * s[..., 0]) / den
        u = (qp[..., 0] * r[..., 1] - qp[..., 1] * r[..., 0]) / den
    return bool(((t > 1e-9) & (t < 1 - 1e-9) & (u > 1e-9) & (u < 1 - 1e-9)).any())


class TestGenerate:
    @pytest.mark.parametrize("kind", cf.KINDS)
    def test_generate_is_seeded_and_per_channel(self, kind):
        a = cf.generate(kind, 2, SEED, P)
        b = cf.generate(kind, 2, SEED, P)
        c = cf.generate(kind, 3, SEED, P)
        for x, y in zip(a.chains, b.chains, strict=True):
            np.testing.assert_array_equal(x, y)
        assert not np.array_equal(a.chains[0], c.chains[0])
        assert not np.array_equal(
            a.chains[0], cf.generate(kind, 2, SEED + 1, P).chains[0]
        )

    @pytest.mark.parametrize("channel", range(5))
    def test_s_channel_width_rules_and_opposite_bends(self, channel):
        ch = cf.generate("s", channel, SEED, P)
        right = ch.chains[0][1:]
        left = ch.chains[1][:-1][::-1]
        width = np.hypot(*(left - right).T)
        assert width.min() >= P["width_min"] - 1e-9
        assert width.max() <= P["width_max"] + 1e-9
        mid = 0.5 * (left + right)
        off = np.hypot(*(mid - ch.path.xy).T)
        assert off.max() <= P["max_drift"] + 1e-9
        # the heading's turns: at least two bends, alternating in sign
        h = np.unwrap(np.arctan2(*np.diff(ch.path.xy, axis=0).T[::-1]))
        turn = np.sign(np.round(np.diff(h), 9))
        runs = [
            t for i, t in enumerate(turn) if t != 0 and (i == 0 or t != turn[i - 1])
        ]
        assert len(runs) >= P["n_bends"][0]
        assert all(x != y for x, y in zip(runs, runs[1:], strict=False))
        assert not _segments_cross(ch.chains[0], ch.chains[1])

    @pytest.mark.parametrize("channel", range(4))
    def test_t_channel_has_a_stem_and_two_exits(self, channel):
        ch = cf.generate("t", channel, SEED, P)
        assert len(ch.chains) == 3 and isinstance(ch.path, BranchPath)
        up, down = ch.path.exits
        assert up.xy[-1, 1] > 2.0 and down.xy[-1, 1] < -2.0
        np.testing.assert_array_equal(up.xy[0], ch.path.stem.xy[-1])
        for i in range(3):
            for j in range(i + 1, 3):
                assert not _segments_cross(ch.chains[i], ch.chains[j])
        # the water is on the chains' left: the path's start is in the water
        from shcsnake.contact import polyline

        j, d_n = polyline.nearest_segment(ch.walls, 0.5, 0.0)
        assert j == -1 or d_n < 0

    def test_table_round_trip(self):
        p = dict(P, n_s=2, n_t=2)
        table = cf.generate_table(SEED, p)
        for kind in cf.KINDS:
            a = cf.generate(kind, 1, SEED, p)
            b = cf.read_channel(table, kind, 1, p["lead_in_length"])
            for x, y in zip(a.chains, b.chains, strict=True):
                np.testing.assert_array_equal(x, y)

    @pytest.mark.parametrize(
        "key, value, match",
        [
            ("n_bends", [1, 2], "at least two"),
            ("bend_radius", [0.2, 0.5], "bend_radius"),
            ("lead_in_width", 0.9, "lead_in_width"),
            ("bend_angle", [90.0, 45.0], "lo <= hi"),
        ],
    )
    def test_generate_bad_params(self, key, value, match):
        with pytest.raises(ValueError, match=match):
            cf.generate("s", 0, SEED, dict(P, **{key: value}))


class TestPaths:
    def test_arc_length_equals_x_cm_on_a_straight_channel(self):
        rng = np.random.default_rng(0)
        x, y = rng.uniform(0, 10, 500), rng.uniform(-0.1, 0.1, 500)
        w = straight_channel(0.3)
        path = PolylinePath(np.array([[w.x[0], 0.0], [w.x[-1], 0.0]]))
        s = path.arc_length(x, y)
        np.testing.assert_allclose(s - s[0], x - x[0], rtol=0, atol=1e-12)
        np.testing.assert_array_equal(Line().arc_length(x, y), x)
        np.testing.assert_allclose(path.offset(x, y), y, atol=1e-15)

    def test_arc_length_equals_x_cm_on_an_uneven_channel(self):
        # the uneven channels' centre line is y = 0 over their walls' extent
        w = uneven_channel(0, SEED, CFG["uneven"])
        rng = np.random.default_rng(1)
        x = np.sort(rng.uniform(0, w.x[-1], 300))
        y = rng.uniform(-1, 1, 300) * 0.5 * (np.interp(x, w.x, w.y_upper)
                                             - np.interp(x, w.x, w.y_lower))  # fmt: skip
        path = PolylinePath(np.column_stack([w.x, np.zeros_like(w.x)]))
        s = path.arc_length(x, y)
        np.testing.assert_allclose(s - s[0], x - x[0], rtol=0, atol=1e-12)

    def test_polyline_path_around_a_corner(self):
        path = PolylinePath(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]))
        np.testing.assert_allclose(path.arc_length([0.5, 0.9, 1.2], [0.1, 0.5, 0.7]),
                                   [0.5, 1.5, 1.7])  # fmt: skip
        np.testing.assert_allclose(path.offset([0.5, 1.2], [0.1, 0.7]), [0.1, -0.2])
        np.testing.assert_allclose(path.heading([0.5, 1.2], [0.1, 0.7]),
                                   [0.0, np.pi / 2])  # fmt: skip
        # past the ends the end segments continue
        assert path.arc_length([-1.0], [0.0])[0] == pytest.approx(-1.0)
        assert path.arc_length([1.0], [3.0])[0] == pytest.approx(4.0)

    def test_branch_path_exits(self):
        stem = PolylinePath(np.array([[0.0, 0.0], [2.0, 0.0]]))
        up = PolylinePath(np.array([[2.0, 0.0], [2.0, 3.0]]))
        down = PolylinePath(np.array([[2.0, 0.0], [2.0, -3.0]]))
        path = BranchPath(stem, (up, down))
        x, y = np.array([1.0, 2.05, 2.1]), np.array([0.05, 1.0, -2.0])
        np.testing.assert_array_equal(path.branch(x, y), [-1, 0, 1])
        np.testing.assert_allclose(path.arc_length(x, y), [1.0, 3.0, 4.0])

    def test_path_bad_vertices(self):
        with pytest.raises(ValueError, match="m >= 2"):
            PolylinePath(np.zeros((1, 2)))
        with pytest.raises(ValueError, match="positive length"):
            PolylinePath(np.zeros((2, 2)))
