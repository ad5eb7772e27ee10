"""Wall contact kernel (§2.3.2, Eq. (23), SPEC §4): analytic cases and NumPy parity."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shcsnake.channels import Walls, straight_channel, uneven_channel
from shcsnake.contact import (
    ContactParams,
    friction_eq23,
    friction_eq23_numpy,
    link_contact_forces,
    link_outline,
    monotone_wall_forces,
    monotone_wall_forces_numpy,
    pack,
)

K, C, MU_S, MU_K, V0, V1, DX = 3e4, 500.0, 0.8, 0.6, 1e-3, 2e-3, 0.01
P = ContactParams(K, C, MU_S, MU_K, V0, V1, DX, 0.0)
L = 0.09  # link half-length (m)
E1 = 0.09  # half-width (m)
D = 1e-3  # penetration (m)
N_SIDE = 19  # points on one long side, corners included (0.18 m / 0.01 m + 1)
HALF = 0.15  # straight channel of width 0.30 m


def _call(walls, xc, yc, theta=0.0, vx=0.0, vy=0.0, om=0.0, hl=L, e1=E1, params=P):
    """Run the kernel on links given as scalars or arrays; return (fx, fy, tau, count)."""
    xc = np.atleast_1d(np.asarray(xc, dtype=float))
    n = xc.size

    def arr(v):
        return np.ascontiguousarray(np.broadcast_to(np.asarray(v, float), (n,)))

    out = [np.full(n, np.nan) for _ in range(4)]
    w = walls if walls is not None else Walls(np.empty(0), np.empty(0), np.empty(0))
    count = monotone_wall_forces(
        xc, arr(yc), arr(theta), arr(vx), arr(vy), arr(om), arr(hl), float(e1),
        w.x, w.y_lower, w.y_upper, params, *out,
    )  # fmt: skip
    return out[0], out[1], out[2], count


def _pressed_flat(upper=False):
    """A horizontal link whose long side is D inside the lower (upper) wall."""
    return (HALF - E1 + D) if upper else -(HALF - E1 + D)


class TestFrictionEq23:
    @pytest.mark.parametrize(
        "vt, expected",
        [
            (0.0, 0.0),
            (0.5e-3, 0.5 * 0.8),  # ramp: |v|/v0 F_S
            (1e-3, 0.8),  # F_S at v0
            (1.5e-3, 0.8 - 0.5 * (0.8 - 0.6)),  # blend
            (2e-3, 0.6),  # F_C at v1
            (1.0, 0.6),  # Coulomb
        ],
    )
    def test_friction_eq23_regimes(self, vt, expected):
        got = friction_eq23(vt, 0.8, 0.6, V0, V1, 1.0 / V0, 1.0 / (V1 - V0))
        assert got == pytest.approx(expected, abs=1e-15)

    def test_friction_eq23_numpy_matches_kernel(self, rng):
        v = rng.uniform(0, 4e-3, 200)
        ref = friction_eq23_numpy(v, 0.8, 0.6, V0, V1)
        got = [friction_eq23(x, 0.8, 0.6, V0, V1, 1 / V0, 1 / (V1 - V0)) for x in v]
        np.testing.assert_allclose(got, ref, rtol=1e-14, atol=1e-16)


class TestLinkOutline:
    def test_link_outline_corners_once_and_spacing(self):
        a, b, ds = link_outline(0.09, 0.09, 0.01)
        assert a.size == 4 * 18  # 72 points, no duplicates
        pts = set(zip(np.round(a, 12), np.round(b, 12), strict=True))
        assert len(pts) == 72
        for corner in [(-0.09, -0.09), (0.09, -0.09), (0.09, 0.09), (-0.09, 0.09)]:
            assert corner in pts
        np.testing.assert_allclose(ds, 0.01)
        assert ds.sum() == pytest.approx(4 * 0.18)  # the perimeter

    def test_link_outline_uneven_sides_weights_sum_to_perimeter(self):
        a, b, ds = link_outline(0.11, 0.035, 0.013)
        assert ds.max() <= 0.013 + 1e-15
        assert ds.sum() == pytest.approx(4 * (0.11 + 0.035))


class TestContactForces:
    def test_contact_forces_flat_press_is_k_d_dx_per_point(self):
        fx, fy, tau, count = _call(straight_channel(2 * HALF), 0.0, _pressed_flat())
        assert count == N_SIDE
        assert fy[0] == pytest.approx(N_SIDE * K * D * DX, rel=1e-9)  # 5.7 N
        assert fx[0] == pytest.approx(0.0, abs=1e-12)
        assert tau[0] == pytest.approx(0.0, abs=1e-12)

    def test_contact_forces_upper_wall_pushes_down(self):
        fx, fy, tau, count = _call(straight_channel(2 * HALF), 0.0, _pressed_flat(True))
        assert count == N_SIDE
        assert fy[0] == pytest.approx(-N_SIDE * K * D * DX, rel=1e-9)

    def test_contact_forces_single_corner_point_and_moment(self):
        # tilted link with a narrower outline: only the corner (-l, -e1) is inside
        th, e1 = math.pi / 6, 0.05
        c, s = math.cos(th), math.sin(th)
        corner_dy = -L * s - e1 * c
        yc = -HALF - corner_dy - D
        fx, fy, tau, count = _call(straight_channel(2 * HALF), 0.0, yc, th, e1=e1)
        assert count == 1
        f = K * D * DX  # corner weight (h_l + h_s)/2 = dx
        assert fy[0] == pytest.approx(f, rel=1e-9)
        assert fx[0] == pytest.approx(0.0, abs=1e-15)
        r_x = -L * c + e1 * s  # corner offset from the CM
        assert tau[0] == pytest.approx(r_x * f, rel=1e-9)

    @pytest.mark.parametrize(
        "vy, per_point",
        [
            (-0.01, K * D + C * 0.01),  # moving into the wall: damping adds
            (0.01, K * D - C * 0.01),  # moving out: damping subtracts
            (0.1, 0.0),  # fast out: clipped at zero, still in contact
        ],
    )
    def test_contact_forces_damping_sign(self, vy, per_point):
        fx, fy, tau, count = _call(
            straight_channel(2 * HALF), 0.0, _pressed_flat(), vy=vy
        )
        assert count == N_SIDE
        assert fy[0] == pytest.approx(N_SIDE * per_point * DX, rel=1e-9, abs=1e-15)

    @pytest.mark.parametrize(
        "vx, ratio",
        [
            (0.5e-3, 0.5 * MU_S),  # |v_T| <= v0: ramp
            (1.5e-3, MU_S - 0.5 * (MU_S - MU_K)),  # v0 < |v_T| < v1: blend
            (5e-3, MU_K),  # |v_T| >= v1: Coulomb
        ],
    )
    @pytest.mark.parametrize("direction", [1.0, -1.0])
    def test_contact_forces_friction_regimes_oppose_motion(self, vx, ratio, direction):
        fx, fy, tau, _ = _call(
            straight_channel(2 * HALF), 0.0, _pressed_flat(), vx=direction * vx
        )
        f_n = N_SIDE * K * D * DX
        assert fy[0] == pytest.approx(f_n, rel=1e-9)
        assert fx[0] == pytest.approx(-direction * ratio * f_n, rel=1e-9)
        # friction acts at r_y = -e1 below the CM: tau = -r_y F_x = e1 F_x
        assert tau[0] == pytest.approx(E1 * fx[0], rel=1e-9)

    def test_contact_forces_moment_with_rotation(self):
        # pure rotation om: point velocity om x r, v_x = om e1 (Coulomb), v_y = om a
        om = 0.1
        fx, fy, tau, count = _call(
            straight_channel(2 * HALF), 0.0, _pressed_flat(), om=om
        )
        assert count == N_SIDE
        a = -L + 0.01 * np.arange(N_SIDE)
        f_n = (K * D - C * om * a) * DX  # v_N = -v_y = -om a
        f_t = -MU_K * f_n  # opposes v_x = om e1 > v1
        assert fy[0] == pytest.approx(f_n.sum(), rel=1e-9)
        assert fx[0] == pytest.approx(f_t.sum(), rel=1e-9)
        expected = np.sum(a * f_n - (-E1) * f_t)  # r x F, r = (a, -e1)
        assert tau[0] == pytest.approx(expected, rel=1e-9)
        assert expected == pytest.approx(-C * om * DX * 0.057 - E1 * MU_K * 5.7)

    def test_contact_forces_rotated_link_on_sloped_segment(self):
        alpha = 0.3
        wx = np.array([-1.0, 1.0])
        walls = Walls(wx, wx * math.tan(alpha) - 0.2, np.full(2, 1.0))
        n = np.array([-math.sin(alpha), math.cos(alpha)])  # inward normal
        cm = np.array([0.0, -0.2]) + n * (E1 - D)
        fx, fy, tau, count = _call(walls, cm[0], cm[1], alpha)
        assert count == N_SIDE
        f = N_SIDE * K * D * DX
        assert fx[0] == pytest.approx(f * n[0], rel=1e-8)
        assert fy[0] == pytest.approx(f * n[1], rel=1e-8)
        assert tau[0] == pytest.approx(0.0, abs=1e-10)

    def test_contact_forces_nearest_segment_is_the_steep_face(self):
        # lower wall: flat at -0.2, a steep rise over x in [0, 0.01], flat at -0.1.
        # A tiny probe just right of the rise's foot is pushed along the steep
        # face's normal (mostly -x), not straight up.
        walls = Walls(
            np.array([-1.0, 0.0, 0.01, 1.0]),
            np.array([-0.2, -0.2, -0.1, -0.1]),
            np.full(4, 1.0),
        )
        e = 1e-7  # probe: a 2e-7 m square, 4 corners of weight 2e-7
        p = np.array([0.009, -0.15])
        fx, fy, tau, count = _call(walls, p[0], p[1], hl=e, e1=e)
        assert count == 4
        t = np.array([0.01, 0.1]) / math.hypot(0.01, 0.1)
        n = np.array([-t[1], t[0]])
        d_n = -np.dot(p - np.array([0.0, -0.2]), n)
        f = 4 * K * d_n * 2 * e
        assert fx[0] == pytest.approx(f * n[0], rel=1e-5)
        assert fy[0] == pytest.approx(f * n[1], rel=1e-5)
        assert fx[0] < 0 < fy[0] < abs(fx[0])

    def test_contact_forces_valley_vertex_tie_takes_larger_penetration(self):
        # asymmetric V in the lower wall: steep left face, shallow right face. Below
        # the vertex both segments are nearest at the vertex itself (an exact tie);
        # the larger d_N wins, here the right face's, though the point is under
        # the left one.
        walls = Walls(
            np.array([-1.0, -0.1, 0.0, 1.0]),
            np.array([0.1, 0.1, -0.2, 0.3]),
            np.full(4, 2.0),
        )
        e = 1e-7
        p = np.array([-0.001, -0.21])
        fx, fy, tau, count = _call(walls, p[0], p[1], hl=e, e1=e)
        assert count == 4
        vertex = np.array([0.0, -0.2])
        t_left = np.array([0.1, -0.3]) / math.hypot(0.1, 0.3)
        t_right = np.array([1.0, 0.5]) / math.hypot(1.0, 0.5)
        n_left = np.array([-t_left[1], t_left[0]])
        n_right = np.array([-t_right[1], t_right[0]])
        d_left = -np.dot(p - vertex, n_left)  # 0.0041
        d_right = -np.dot(p - vertex, n_right)  # 0.0085
        assert 0 < d_left < d_right
        f = 4 * K * d_right * 2 * e
        assert fx[0] == pytest.approx(f * n_right[0], rel=1e-5)
        assert fy[0] == pytest.approx(f * n_right[1], rel=1e-5)

    def test_contact_forces_beyond_wall_ends_flat_extension(self):
        walls = Walls(np.array([0.0, 1.0]), np.array([-0.2, 0.0]), np.array([1.0, 1.0]))
        # at x = -2 the lower wall continues flat at -0.2
        fx, fy, tau, count = _call(walls, -2.0, -0.2 + E1 - D)
        assert count == N_SIDE
        assert fy[0] == pytest.approx(N_SIDE * K * D * DX, rel=1e-9)

    def test_contact_forces_wide_channel_no_contact(self, cfg):
        hl = np.asarray(cfg["robot"]["half_length"])
        xc = np.cumsum(2 * hl) - hl - hl.sum()
        fx, fy, tau, count = _call(straight_channel(1.0), xc, 0.0, hl=hl)
        assert count == 0
        for a in (fx, fy, tau):
            np.testing.assert_array_equal(a, 0.0)

    def test_contact_forces_open_water_returns_zero(self):
        fx, fy, tau, count = _call(None, [0.0, 0.2], [0.0, 0.0])
        assert count == 0
        for a in (fx, fy, tau):
            np.testing.assert_array_equal(a, 0.0)

    def test_contact_forces_dx_segment_barely_changes_total(self):
        walls = straight_channel(2 * HALF)
        fine = P._replace(dx_segment=0.005)
        _, fy1, _, n1 = _call(walls, 0.0, _pressed_flat())
        _, fy2, _, n2 = _call(walls, 0.0, _pressed_flat(), params=fine)
        assert (n1, n2) == (19, 37)
        # force per unit outline length: 0.18 m + one corner share of the short sides
        assert fy2[0] / fy1[0] == pytest.approx((0.18 + 0.005) / (0.18 + 0.01))


def _random_poses(rng, walls, n, near=0.12):
    """Links scattered along the channel, each near one wall, random angle and speed."""
    xc = rng.uniform(walls.x[0] - 0.3, walls.x[-1] + 0.3, n)
    lo = np.interp(xc, walls.x, walls.y_lower)
    hi = np.interp(xc, walls.x, walls.y_upper)
    side = rng.random(n) < 0.5
    yc = np.where(
        side, lo + rng.uniform(-0.02, near, n), hi - rng.uniform(-0.02, near, n)
    )
    theta = rng.uniform(-np.pi, np.pi, n)
    vx, vy = rng.normal(0.0, 0.01, (2, n))
    om = rng.normal(0.0, 0.3, n)
    hl = rng.choice([0.09, 0.11], n)
    return xc, yc, theta, vx, vy, om, hl


class TestContactForcesAgainstNumpy:
    @pytest.mark.parametrize("n_links", [1, 6, 12])
    @pytest.mark.parametrize("kind", ["straight", "uneven", "short"])
    @pytest.mark.parametrize("dx_segment", [0.01, 0.0137])
    def test_contact_forces_matches_numpy_random_poses(
        self, cfg, rng, n_links, kind, dx_segment
    ):
        if kind == "straight":
            walls = straight_channel(0.2, -1.0, 3.0)
        elif kind == "uneven":
            walls = uneven_channel(1, 11, cfg["uneven"])
        else:  # a few coarse vertices, poses beyond both ends
            walls = Walls(
                np.array([0.0, 0.3, 0.35, 1.0]),
                np.array([-0.2, -0.1, -0.25, -0.2]),
                np.array([0.2, 0.25, 0.1, 0.2]),
            )
        p = P._replace(dx_segment=dx_segment)
        e1 = float(cfg["robot"]["e1"])
        total = 0
        for _ in range(25):
            pose = _random_poses(rng, walls, n_links)
            args = (*pose[:6], pose[6], e1, walls.x, walls.y_lower, walls.y_upper, p)
            out = [np.full(n_links, np.nan) for _ in range(4)]
            count = monotone_wall_forces(*args, *out)
            counts = np.full(n_links, np.nan)
            ref = monotone_wall_forces_numpy(*args, counts=counts)
            assert count == ref[3] == out[3].sum()
            np.testing.assert_array_equal(out[3], counts)  # each link's share
            for got, exp in zip(out[:3], ref[:3], strict=True):
                np.testing.assert_allclose(got, exp, rtol=1e-10, atol=1e-12)
            total += count
        assert total > 0  # the poses do touch the walls

    def test_contact_forces_numpy_fills_given_outputs(self):
        walls = straight_channel(2 * HALF)
        z = np.zeros(1)
        out = [np.full(1, np.nan) for _ in range(3)]
        args = (z, np.array([_pressed_flat()]), z, z, z, z, np.array([L]), E1)
        res = monotone_wall_forces_numpy(
            *args, walls.x, walls.y_lower, walls.y_upper, P, *out
        )
        assert res[3] == N_SIDE
        np.testing.assert_array_equal(out[1], res[1])


class TestSideSpan:
    """The points a side skips are exactly points the per-point test would skip."""

    def test_side_span_keeps_every_point_short_of_the_bound(self, rng):
        from shcsnake.contact.monotone import _side_span
        from shcsnake.contact.outline import Outline, outline_side

        kept = skipped = 0
        for _ in range(3000):
            theta = rng.uniform(-np.pi, np.pi)
            c, s = math.cos(theta), math.sin(theta)
            yc, sgn = rng.uniform(-0.2, 0.2), rng.choice([-1.0, 1.0])
            # bounds near the outline, and one that some corner touches exactly
            bound = yc + rng.uniform(-0.15, 0.15)
            side = int(rng.integers(4))
            o = Outline(L, E1, 18, 18, 0.01, 0.01, 0.01)
            a1, b1, sa, sb, ns, _ = outline_side(o, side)
            if rng.random() < 0.1:
                bound = yc + (a1 * s + b1 * c)
            j0, j1 = _side_span(a1, b1, sa, sb, ns, c, s, yc, bound, sgn)
            assert 0 <= j0 <= j1 <= ns
            for j in range(ns):  # the loop's own test, as _wall_contact writes it
                py = yc + ((a1 + j * sa) * s + (b1 + j * sb) * c)
                if sgn * (bound - py) > 0.0:
                    assert j0 <= j < j1, (side, theta, bound, j, j0, j1)
            kept += j1 - j0
            skipped += ns - (j1 - j0)
        assert skipped > kept / 4  # it does skip (most of the far sides)

    def test_side_span_keeps_the_whole_side_of_a_non_finite_state(self):
        from shcsnake.contact.monotone import _side_span

        assert _side_span(-L, -E1, 0.01, 0.0, 18, np.nan, 0.0, 0.0, 0.1, 1.0) == (0, 18)
        assert _side_span(-L, -E1, 0.01, 0.0, 18, 1.0, 0.0, np.nan, 0.1, 1.0) == (0, 18)


class TestLinkContactForces:
    def test_link_contact_forces_wrapper_matches_kernel(self, cfg):
        z = np.zeros(1)
        r = link_contact_forces(
            z,
            [_pressed_flat()],
            z,
            z,
            z,
            z,
            [L],
            E1,
            straight_channel(0.3),
            cfg["contact"],
        )
        assert r.n_contact == N_SIDE
        assert r.fy[0] == pytest.approx(N_SIDE * K * D * DX, rel=1e-9)

    def test_link_contact_forces_open_water(self):
        z = np.zeros(2)
        r = link_contact_forces(z, z, z, z, z, z, z + L, E1, None, P)
        assert r.n_contact == 0 and not r.fx.any()

    def test_link_contact_forces_rejects_bad_shapes(self):
        z = np.zeros(2)
        with pytest.raises(ValueError, match="yc must have shape"):
            link_contact_forces(z, np.zeros(3), z, z, z, z, z, E1, None, P)
        with pytest.raises(ValueError, match="v0 < v1"):
            link_contact_forces(z, z, z, z, z, z, z, E1, None, P._replace(v0=V1, v1=V0))


class TestContactParams:
    def test_pack_reads_every_field_from_config(self, cfg):
        p = pack(cfg["contact"])
        for name in ContactParams._fields[:-1]:
            assert getattr(p, name) == cfg["contact"][name]
        assert p.force_factor == 0.0  # "spacing": force per unit length (SPEC §4)

    def test_pack_missing_key(self):
        with pytest.raises(ValueError, match="dx_segment"):
            pack({k: 1.0 for k in ContactParams._fields[:-2]})

    @pytest.mark.parametrize("bad", [-0.01, "per-point"])
    def test_pack_rejects_bad_force_factor(self, cfg, bad):
        with pytest.raises(ValueError, match="force_factor|numbers"):
            pack({**cfg["contact"], "force_factor": bad})


class TestForceFactorReading:
    """§2.3.2 "points spaced dx_segment = 0.001 m" with F_N = (...)·dx_segment, Table 3
    dx_segment 0.01 m: the factor 0.01 at spacing 0.001 makes walls 10× stiffer."""

    def test_literal_factor_is_ten_times_the_per_length_force(self):
        walls = straight_channel(2 * HALF)
        spacing = P._replace(dx_segment=0.001)
        literal = spacing._replace(force_factor=0.01)
        _, fy1, _, n1 = _call(walls, 0.0, _pressed_flat(), params=spacing)
        _, fy2, _, n2 = _call(walls, 0.0, _pressed_flat(), params=literal)
        assert n1 == n2 == 181  # the same points touch, 1 mm apart
        assert fy2[0] / fy1[0] == pytest.approx(10.0, rel=1e-12)

    def test_factor_matches_numpy_twin(self):
        walls = straight_channel(2 * HALF)
        p = P._replace(dx_segment=0.001, force_factor=0.01)
        fx, fy, tau, n = _call(walls, 0.0, _pressed_flat(), params=p)
        z = np.zeros(1)
        ref = monotone_wall_forces_numpy(
            z, np.array([_pressed_flat()]), z, z, z, z, np.array([L]), E1,
            walls.x, walls.y_lower, walls.y_upper, p,
        )  # fmt: skip
        assert ref[3] == n
        assert np.allclose(ref[1], fy, rtol=1e-12)
