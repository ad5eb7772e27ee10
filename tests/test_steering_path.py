"""Heading control along a centre-line path (control.steering, Eq. 3 along a path)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shcsnake.config import load_config
from shcsnake.control import steering

CFG = load_config()


def _arc(radius=2.0, angle=math.pi / 2, lead=1.0, n=60):
    h = np.linspace(0.0, angle, n)
    arc = np.column_stack([lead + radius * np.sin(h), radius * (1 - np.cos(h))])
    return np.vstack([[[-2.0, 0.0]], [[lead, 0.0]], arc[1:]])


def _errors(p, kernel, xs, ys, thetas):
    s = steering.init_state.py_func()
    out = []
    for x, y, th in zip(xs, ys, thetas, strict=True):
        theta = np.full(6, th)
        if kernel:
            err = np.zeros(3)
            steering.heading_error(p, s, theta, np.zeros(6), x, y, 1e-3, err)
        else:
            err = steering.heading_error_numpy(p, s, theta, np.zeros(6), x, y, 1e-3)
        out.append(err.copy())
    return np.array(out)


class TestHeadingErrorAlongAPath:
    def test_a_straight_path_through_y0_is_todays_line(self):
        line = steering.pack(CFG, "shc", True)
        path = steering.pack(CFG, "shc", True, np.array([[-5.0, 0.0], [60.0, 0.0]]))
        rng = np.random.default_rng(0)
        xs, ys = rng.uniform(0, 3, 50), rng.uniform(-0.2, 0.2, 50)
        th = rng.uniform(-0.3, 0.3, 50)
        np.testing.assert_array_equal(
            _errors(line, True, xs, ys, th), _errors(path, True, xs, ys, th)
        )

    def test_kernel_matches_twin_on_a_bend(self):
        p = steering.pack(CFG, "shc", True, _arc())
        t = np.linspace(0, 1, 400)
        xs = 3.0 * t
        ys = 2.0 * t**2 + 0.05 * np.sin(20 * t)
        th = 0.5 * t
        np.testing.assert_allclose(
            _errors(p, True, xs, ys, th), _errors(p, False, xs, ys, th), atol=1e-12
        )

    @pytest.mark.parametrize("kernel", [True, False])
    def test_past_its_ends_the_path_continues_as_rays(self, kernel):
        """A CM 1.5 m past the last vertex crossing the last segment's line, and one
        1 m before the first vertex: the offset is the distance from the end
        segment's line, so ψ_ref is continuous through the crossing (with the ends
        clamped the offset jumped from +d to −d there, and the steered SHC robot
        diverged on a bend under the Kirchhoff added mass)."""
        xy = _arc()
        p = steering.pack(CFG, "shc", True, xy)
        d = xy[-1] - xy[-2]
        t = d / np.hypot(*d)
        left = np.array([-t[1], t[0]])
        o = np.linspace(-0.3, 0.3, 61)
        past = xy[-1] + 1.5 * t + o[:, None] * left
        psi_ref = _errors(p, kernel, past[:, 0], past[:, 1], np.zeros(61))[:, 0]
        # 1 cm steps across the line: ~0.01/Δ each (clamped: one jump of ~2.6 rad)
        assert np.abs(np.diff(psi_ref)).max() < 1.1 * 0.01 / p.delta
        np.testing.assert_allclose(
            psi_ref, math.atan2(t[1], t[0]) - np.arctan(o / p.delta), atol=1e-9
        )
        before = _errors(p, kernel, np.full(61, -3.0), o, np.zeros(61))[:, 0]
        np.testing.assert_allclose(before, -np.arctan(o / p.delta), atol=1e-12)

    def test_psi_ref_follows_the_bend_continuously(self):
        # the CM moving along the arc, on it: ψ_ref equals the path's heading, and
        # it never jumps at a vertex
        xy = _arc()
        p = steering.pack(CFG, "shc", True, xy)
        d = np.diff(xy, axis=0)
        cum = np.concatenate([[0.0], np.cumsum(np.hypot(*d.T))])
        s = np.linspace(0.5, cum[-1] - 0.1, 2000)
        xs, ys = np.interp(s, cum, xy[:, 0]), np.interp(s, cum, xy[:, 1])
        err = _errors(p, True, xs, ys, np.zeros_like(s))
        psi_ref = err[:, 0]
        assert psi_ref[0] == pytest.approx(0.0, abs=1e-12)
        assert psi_ref[-1] == pytest.approx(math.pi / 2 - 0.1 / 2.0, abs=0.01)
        assert np.abs(np.diff(psi_ref)).max() < 0.01
        # left of the path the reference turns right, back towards it (Eq. 3)
        left = _errors(p, True, [0.5], [0.1], [0.0])[0, 0]
        assert left == pytest.approx(-math.atan(0.1 / p.delta))

    def test_pack_bad_path(self):
        with pytest.raises(ValueError, match="m >= 2"):
            steering.pack(CFG, "shc", True, np.zeros((1, 2)))


@pytest.mark.slow
def test_steered_shc_robot_gets_round_a_bend_in_open_water():
    # a 45° left bend of radius 4 m: steered along it the SHC robot goes round it
    # and never strays far from it; steered along y = 0 it does not turn. (It
    # overshoots the bend's heading and settles ~0.5 m left of the exit, and the
    # serpenoid's PI law diverges on this bend: docs/future.md.)
    from shcsnake.environments.base import PolylinePath
    from shcsnake.sim import simulate

    xy = _arc(radius=4.0, angle=math.pi / 4, lead=0.5, n=80)
    path = PolylinePath(xy)
    bent = simulate(CFG, "shc_lu", 60.0, path=xy, seed_key=(5, 2, 0))
    line = simulate(CFG, "shc_lu", 60.0, seed_key=(5, 2, 0))
    assert bent.status == line.status == "ok"
    x, y = bent.series["x_cm"].to_numpy(), bent.series["y_cm"].to_numpy()
    assert path.arc_length(x, y)[-1] > path.length + 1.0  # round the bend, beyond
    assert np.abs(path.offset(x, y)).max() < 0.6
    y_line = line.series["y_cm"].to_numpy()
    assert np.abs(y_line).max() < 0.3 and y[-1] > 3.0
