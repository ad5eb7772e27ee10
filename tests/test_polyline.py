"""Polyline walls (shcsnake.contact.polyline): the grid kernel against a brute-force
reference on random polylines, against today's x-monotone kernel, under rotation, by
hand."""

from __future__ import annotations

import math

import numba
import numpy as np
import pytest

from shcsnake import contact
from shcsnake.channels import Walls, straight_channel, uneven_channel
from shcsnake.config import load_config
from shcsnake.contact import polyline

CFG = load_config()
HL = np.asarray(CFG["robot"]["half_length"], dtype=np.float64)
E1 = float(CFG["robot"]["e1"])
P = contact.pack(CFG["contact"])


def _random_chain(rng, m, step=(0.01, 0.08), turn=1.2):
    """A random walk of m vertices whose heading turns up to ``turn`` rad per step:
    segments of every orientation, backwards ones included."""
    h = rng.uniform(-math.pi, math.pi)
    xy = np.zeros((m, 2))
    for k in range(1, m):
        h += rng.uniform(-turn, turn)
        r = rng.uniform(*step)
        xy[k] = xy[k - 1] + r * np.array([math.cos(h), math.sin(h)])
    return xy


def _random_scene(rng):
    chains = [_random_chain(rng, int(rng.integers(5, 40))) for _ in range(2)]
    chains[1] += rng.uniform(-0.1, 0.1, 2)
    walls = polyline.build(
        chains,
        cell=float(rng.uniform(0.02, 0.1)),
        reach=float(rng.uniform(0.005, 0.03)),
    )
    n = 6
    verts = np.vstack(chains)
    xy = verts[rng.integers(0, len(verts), n)] + rng.normal(0, 0.05, (n, 2))
    th = rng.uniform(-math.pi, math.pi, n)
    v = rng.normal(0.0, 0.01, (3, n))
    return walls, xy[:, 0], xy[:, 1], th, v


def _robot_on_wall(walls, x_tail, depth):
    """Links along the lower wall's chords, the deepest point ``depth`` inside (as in
    benchmarks/bench_contact.py)."""
    n = HL.size
    xc, yc, th = np.empty(n), np.empty(n), np.empty(n)
    x = x_tail
    for i, l in enumerate(HL):
        y0, y1 = np.interp([x, x + 2 * l], walls.x, walls.y_lower)
        th[i] = np.arctan2(y1 - y0, 2 * l)
        c, s = np.cos(th[i]), np.sin(th[i])
        xc[i] = x + l * c
        a, b, _ = contact.link_outline(l, E1, 0.01)
        rx, ry = a * c - b * s, a * s + b * c
        yc[i] = np.max(np.interp(xc[i] + rx, walls.x, walls.y_lower) - ry) - depth
        x += 2 * l * c
    return xc, yc, th


@numba.njit
def _dispatch(xc, yc, th, vx, vy, om, hl, e1, walls, p, fx, fy, tau, nc):
    return contact.wall_forces(
        xc, yc, th, vx, vy, om, hl, e1, walls, p, fx, fy, tau, nc
    )


def _kernel(walls, xc, yc, th, v):
    out = [np.empty(xc.size) for _ in range(4)]
    count = polyline.polyline_wall_forces(xc, yc, th, *v, HL, E1, walls, P, *out)
    return out, count


class TestNearestSegment:
    @pytest.mark.parametrize("seed", range(8))
    def test_nearest_segment_random_polylines_match_brute_force(self, seed):
        rng = np.random.default_rng(seed)
        walls, *_ = _random_scene(rng)
        verts = np.vstack(polyline.chains_of(walls))
        pts = verts[rng.integers(0, len(verts), 400)] + rng.normal(0, 0.02, (400, 2))
        j_ref, dn_ref = polyline.nearest_segment_numpy(walls, pts[:, 0], pts[:, 1])
        got = [polyline.nearest_segment(walls, x, y) for x, y in pts]
        j = np.array([g[0] for g in got])
        dn = np.array([g[1] for g in got])
        np.testing.assert_array_equal(j, j_ref)
        np.testing.assert_array_equal(dn, dn_ref)
        assert (j >= 0).mean() > 0.15  # the test reaches walls

    def test_nearest_segment_outside_grid_is_open_water(self):
        walls = polyline.build([[[0.0, 0.0], [1.0, 0.0]]])
        assert polyline.nearest_segment(walls, 5.0, 5.0)[0] == -1
        assert polyline.nearest_segment(walls, np.nan, 0.0)[0] == -1

    def test_nearest_segment_crest_tie_keeps_the_water_side(self):
        # a sharp crest pointing up into the water (the chain turns right): a point
        # up-left of it lies on the wall side of the descending segment's line, yet
        # in the water
        walls = polyline.build([[[-1.0, -1.0], [0.0, 0.0], [0.1, -1.0]]], reach=0.05)
        j, d_n = polyline.nearest_segment(walls, -0.005, 0.005)
        assert j in (0, 1) and d_n < 0.0
        # the mirrored valley (turning left): a point under it is in the wall
        walls = polyline.build([[[-1.0, 1.0], [0.0, 0.0], [0.1, 1.0]]], reach=0.05)
        assert polyline.nearest_segment(walls, -0.005, -0.005)[1] > 0.0


class TestContactForces:
    @pytest.mark.parametrize("seed", range(12))
    def test_contact_forces_random_polylines_match_brute_force(self, seed):
        rng = np.random.default_rng(100 + seed)
        walls, xc, yc, th, v = _random_scene(rng)
        (fx, fy, tau, nc), count = _kernel(walls, xc, yc, th, v)
        ref = polyline.polyline_wall_forces_numpy(xc, yc, th, *v, HL, E1, walls, P)
        np.testing.assert_allclose(fx, ref[0], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(fy, ref[1], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(tau, ref[2], rtol=1e-12, atol=1e-12)
        assert count == ref[3] == nc.sum()

    def test_random_scenes_have_contacts(self):
        counts = [
            _kernel(*_random_scene(np.random.default_rng(100 + s)))[1]
            for s in range(12)
        ]
        assert sum(c > 0 for c in counts) >= 6

    @pytest.mark.parametrize("channel", range(6))
    @pytest.mark.parametrize("depth", [5e-4, 5e-3])
    def test_contact_forces_x_monotone_walls_equal_todays_kernel(self, channel, depth):
        w = uneven_channel(channel, CFG["seed"], CFG["uneven"])
        pw = polyline.from_walls(w, extend=1.0)
        xc, yc, th = _robot_on_wall(w, 2.0, depth)
        v = np.random.default_rng(channel).normal(0.0, 0.01, (3, 6))
        out = [np.empty(6) for _ in range(4)]
        c_ref = contact.monotone_wall_forces(
            xc, yc, th, *v, HL, E1, w.x, w.y_lower, w.y_upper, P, *out
        )
        got, count = _kernel(pw, xc, yc, th, v)
        assert count == c_ref > 0
        for a, b in zip(got, out, strict=True):
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12)

    @pytest.mark.parametrize("angle", [0.3, math.pi / 2, 2.5, -2.0])
    def test_contact_forces_rotate_with_the_scene(self, angle):
        # a link pressed into the lower wall of a straight channel, and the same scene
        # rotated: the forces rotate and the moments stay
        xc, yc, th = np.array([0.0]), np.array([-0.15 + E1 - 0.001]), np.array([0.1])
        v = np.array([[0.004], [-0.002], [0.05]])
        hl = HL[:1]
        c, s = math.cos(angle), math.sin(angle)

        def rot(x, y):
            return c * x - s * y, s * x + c * y

        lower = np.array([[-1.0, -0.15], [1.0, -0.15]])
        upper = np.array([[1.0, 0.15], [-1.0, 0.15]])
        out0 = [np.empty(1) for _ in range(4)]
        out1 = [np.empty(1) for _ in range(4)]
        w0 = polyline.build([lower, upper])
        w1 = polyline.build([np.column_stack(rot(*ch.T)) for ch in (lower, upper)])
        n0 = polyline.polyline_wall_forces(xc, yc, th, *v, hl, E1, w0, P, *out0)
        x1, y1 = rot(xc, yc)
        vx1, vy1 = rot(v[0], v[1])
        n1 = polyline.polyline_wall_forces(
            x1, y1, th + angle, vx1, vy1, v[2], hl, E1, w1, P, *out1
        )
        assert n0 == n1 > 0
        fx1, fy1 = rot(out0[0], out0[1])
        np.testing.assert_allclose([out1[0], out1[1]], [fx1, fy1], atol=1e-9)
        np.testing.assert_allclose(out1[2], out0[2], atol=1e-10)

    def test_contact_forces_vertical_wall_by_hand(self):
        # a resting link's long side 1 mm into a wall x > 0.3 (water on the left of
        # a chain going up): 19 points, F = 19 k d dx pointing −x, no friction
        walls = polyline.build([[[0.3, -1.0], [0.3, 1.0]]])
        hl = np.array([0.09])
        z = np.zeros(1)
        out = [np.empty(1) for _ in range(4)]
        xc = np.array([0.3 - E1 + 0.001])
        n = polyline.polyline_wall_forces(
            xc, z, np.array([math.pi / 2]), z, z, z, hl, E1, walls, P, *out
        )
        assert n == 19
        assert out[0][0] == pytest.approx(-19 * P.k_wall * 0.001 * P.dx_segment)
        assert abs(out[1][0]) < 1e-12

    def test_wall_forces_dispatches_on_the_walls_kind(self):
        w = straight_channel(0.25)
        xc, yc, th = np.array([0.0]), np.array([-0.125 + E1 - 5e-4]), np.zeros(1)
        v = np.array([[0.003], [0.0], [0.02]])
        hl = HL[:1]
        a = [np.empty(1) for _ in range(4)]
        b = [np.empty(1) for _ in range(4)]
        n_a = contact.monotone_wall_forces(
            xc, yc, th, *v, hl, E1, w.x, w.y_lower, w.y_upper, P, *a
        )
        n_b = _dispatch(xc, yc, th, *v, hl, E1, Walls(*w), P, *b)
        assert n_a == n_b > 0 and [x.tobytes() for x in a] == [x.tobytes() for x in b]
        pw = polyline.from_walls(w, extend=1.0)
        c = [np.empty(1) for _ in range(4)]
        n_c = _dispatch(xc, yc, th, *v, hl, E1, pw, P, *c)
        assert n_c == n_a
        np.testing.assert_allclose(c[1], a[1], rtol=1e-12)
        ref = contact.wall_forces_numpy(xc, yc, th, *v, hl, E1, pw, P)
        np.testing.assert_allclose(ref[1], a[1], rtol=1e-12)


class TestBuild:
    @pytest.mark.parametrize(
        "chains, match",
        [
            ([], "at least one"),
            ([[[0.0, 0.0]]], "m >= 2"),
            ([[[0.0, 0.0], [0.0, 0.0]]], "zero-length"),
            ([[[0.0, 0.0], [np.nan, 1.0]]], "non-finite"),
        ],
    )
    def test_build_bad_chains(self, chains, match):
        with pytest.raises(ValueError, match=match):
            polyline.build(chains)

    def test_build_bad_grid(self):
        with pytest.raises(ValueError, match="positive"):
            polyline.build([[[0.0, 0.0], [1.0, 0.0]]], cell=0.0)

    def test_chains_of_inverts_build(self):
        rng = np.random.default_rng(3)
        chains = [_random_chain(rng, 7), _random_chain(rng, 4)]
        back = polyline.chains_of(polyline.build(chains))
        for a, b in zip(chains, back, strict=True):
            np.testing.assert_array_equal(a, b)

    def test_every_segment_within_reach_of_a_cell_is_listed(self):
        rng = np.random.default_rng(4)
        w = polyline.build([_random_chain(rng, 30)], cell=0.03, reach=0.02)
        pts = rng.uniform([w.x0, w.y0], [w.x0 + w.nx / w.inv_h, w.y0 + w.ny / w.inv_h],
                          (2000, 2))  # fmt: skip
        j_ref, _ = polyline.nearest_segment_numpy(w, pts[:, 0], pts[:, 1])
        for (x, y), jr in zip(pts, j_ref, strict=True):
            c = polyline._cell(w, x, y)
            if jr >= 0:
                assert jr in w.cell_seg[w.cell_start[c] : w.cell_start[c + 1]]


@pytest.mark.slow
def test_simulation_in_polyline_walls_equals_x_monotone_walls():
    # the straight channel as two chains: the same run, bit for bit (the points stay
    # within reach of their wall)
    from shcsnake.sim import simulate

    w = straight_channel(0.25)
    a = simulate(CFG, "shc_lu_T", 2.0, walls=w, seed_key=(2, 3, 250))
    b = simulate(CFG, "shc_lu_T", 2.0, walls=polyline.from_walls(w, extend=1.0),
                 seed_key=(2, 3, 250))  # fmt: skip
    assert a.summary["contact_fraction"] > 0.5
    num = [s.series.select_dtypes("number").to_numpy() for s in (a, b)]
    assert num[0].tobytes() == num[1].tobytes()


class TestStictionDamping:
    """The ``implicit`` stiction step in polyline walls (contact.stiction): the grid
    kernel's damping matrices against the brute-force reference and against today's
    x-monotone kernel, and a whole run equal to the x-monotone one."""

    @staticmethod
    def _slow(v):
        # tangential speeds within the stiction ramp (|v_T| <= v0 = 1 mm/s)
        return v * 0.02

    @pytest.mark.parametrize("seed", range(6))
    def test_damping_random_polylines_match_brute_force(self, seed):
        rng = np.random.default_rng(200 + seed)
        walls, xc, yc, th, v = _random_scene(rng)
        v = self._slow(v)
        out = [np.empty(6) for _ in range(4)]
        damp = np.full((6, 6), np.nan)  # every row must be written
        polyline.polyline_wall_forces(xc, yc, th, *v, HL, E1, walls, P, *out, damp)
        ref = np.empty((6, 6))
        polyline.polyline_wall_forces_numpy(xc, yc, th, *v, HL, E1, walls, P, damp=ref)
        np.testing.assert_allclose(damp, ref, rtol=1e-12, atol=1e-9)

    def test_damping_x_monotone_walls_equal_todays_kernel(self):
        w = uneven_channel(2, CFG["seed"], CFG["uneven"])
        pw = polyline.from_walls(w, extend=1.0)
        xc, yc, th = _robot_on_wall(w, 2.0, 5e-3)
        v = self._slow(np.random.default_rng(2).normal(0.0, 0.01, (3, 6)))
        out = [np.empty(6) for _ in range(4)]
        d_ref = np.empty((6, 6))
        contact.monotone_wall_forces(
            xc, yc, th, *v, HL, E1, w.x, w.y_lower, w.y_upper, P, *out, d_ref
        )
        assert np.abs(d_ref).max() > 0  # points on the ramp
        got = [np.empty(6) for _ in range(4)]
        d = np.empty((6, 6))
        polyline.polyline_wall_forces(xc, yc, th, *v, HL, E1, pw, P, *got, d)
        np.testing.assert_allclose(d, d_ref, rtol=1e-12, atol=1e-12)

    def test_implicit_run_in_polyline_walls_equals_x_monotone_walls(self):
        from shcsnake.config import merge_config
        from shcsnake.sim import simulate

        cfg = merge_config(CFG, {"contact": {"stiction": "implicit"}})
        w = straight_channel(0.25)
        a = simulate(cfg, "shc_lu_T", 1.0, walls=w, seed_key=(2, 3, 250))
        b = simulate(cfg, "shc_lu_T", 1.0, walls=polyline.from_walls(w, extend=1.0),
                     seed_key=(2, 3, 250))  # fmt: skip
        assert a.summary["contact_fraction"] > 0.3
        num = [s.series.select_dtypes("number").to_numpy() for s in (a, b)]
        assert num[0].tobytes() == num[1].tobytes()
