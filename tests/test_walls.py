"""The robot against walls: no tunnelling, dissipation, z_T, and walls that never touch."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import make_body

from shcsnake.channels import generate_uneven_channels, straight_channel
from shcsnake.contact import monotone_wall_forces, pack
from shcsnake.dynamics import accelerations, link_states
from shcsnake.experiments import run_environment, uneven_environment
from shcsnake.fluid import coefficients
from shcsnake.robot import Robot, link_centres
from shcsnake.sim import simulate


def _drop_onto_wall(cfg, vy0, t_end=0.6, dt=1e-3, added_mass=True):
    """A straight, unactuated robot without drag glides sideways into a flat wall."""
    robot = Robot.from_config(cfg)
    n = robot.n
    kl = robot.kl
    mu = coefficients(robot.half_length, robot.e1, robot.e2).mu_n * added_mass
    jt = robot.inertia
    body = make_body(kl, robot.mass, mu, jt)
    walls = straight_channel(0.4)
    cpar = pack(cfg["contact"])
    q, qd = np.zeros(n + 2), np.zeros(n + 2)
    qd[n + 1] = vy0
    cs = np.zeros((2, n))
    xc, yc, vx, vy, fx, fy, tau = (np.zeros(n) for _ in range(7))
    zero_u = np.zeros(n - 1)
    min_y, energy, touched = [], [], []
    for _ in range(int(t_end / dt)):
        cs[0], cs[1] = np.cos(q[:n]), np.sin(q[:n])
        link_states(cs, qd[:n], q[n], q[n + 1], qd[n], qd[n + 1], kl, xc, yc, vx, vy)
        vn = -cs[1] * vx + cs[0] * vy
        energy.append(
            0.5 * np.sum(robot.mass * (vx**2 + vy**2) + mu * vn**2 + jt * qd[:n] ** 2)
        )
        count = monotone_wall_forces(
            xc, yc, q[:n], vx, vy, qd[:n], robot.half_length, robot.e1,
            walls.x, walls.y_lower, walls.y_upper, cpar, fx, fy, tau, np.zeros(n),
        )  # fmt: skip
        touched.append(count > 0)
        min_y.append(yc.min())
        qdd = accelerations(body, q[:n], qd[:n], fx, fy, tau, zero_u)
        qd += dt * qdd
        q += dt * qd
    return np.array(min_y), np.array(energy), np.array(touched), qd[n + 1]


class TestWallCollision:
    @pytest.mark.parametrize("vy0", [-0.2, -0.5, -1.0])
    def test_robot_driven_into_wall_does_not_tunnel(self, cfg, vy0):
        min_y, _, touched, vy_end = _drop_onto_wall(cfg, vy0)
        wall = -0.2
        assert touched.any()
        assert min_y.min() > wall  # link centres never cross the wall
        assert min_y.min() > wall + cfg["robot"]["e1"] - 0.05  # penetration < 5 cm
        assert vy_end >= -1e-3  # it is not still moving into the wall

    @pytest.mark.parametrize("vy0", [-0.2, -0.5, -1.0])
    def test_contact_dissipates_energy_and_never_creates_it(self, cfg, vy0):
        # without added mass the free robot conserves energy exactly (Kelasidi's added
        # mass does not, once links rotate; see docs/fidelity.md), so any gain is contact's
        _, energy, touched, _ = _drop_onto_wall(cfg, vy0, added_mass=False)
        assert energy[-1] < 0.9 * energy[0]
        after = np.flatnonzero(touched)[-1] + 1  # after the last contact
        assert np.all(energy[after:] <= energy[0])
        free = ~touched[1:] & ~touched[:-1]  # free flight, no drag: energy constant
        assert np.all(np.diff(energy)[free] <= 1e-9 * energy[0])


class TestChannelRuns:
    def test_wide_channel_gives_open_water_trajectory_bit_for_bit(self, cfg):
        a = simulate(cfg, "shc_lu_T", 10.0, seed_key=(9, 9))
        b = simulate(
            cfg, "shc_lu_T", 10.0, seed_key=(9, 9), walls=straight_channel(5.0)
        )
        assert b.summary["contact_fraction"] == 0.0
        assert a.series.equals(b.series)

    def test_narrow_channel_keeps_robot_inside_and_toggles_z_t(self, cfg):
        w = 0.22
        run = simulate(cfg, "serpenoid", 10.0, walls=straight_channel(w))
        s = run.series
        robot = Robot.from_config(cfg)
        theta = s[[f"theta_{i + 1}" for i in range(6)]].to_numpy()
        _, y = link_centres(theta, s["x_cm"].to_numpy(), s["y_cm"].to_numpy(), robot)
        assert np.abs(y).max() < w / 2
        z = s["z_T"].to_numpy()
        assert z.max() == 1.0 and z.min() == 0.0  # starts free, then touches
        assert z[0] == 0.0

    def test_tactile_shc_speeds_up_kernels_during_contact(self, cfg):
        # Eq. (18): while z_T = 1 the kernel cycle runs (1 + k_T) times faster
        run = simulate(cfg, "shc_lu_T", 30.0, walls=straight_channel(0.24))
        s = run.series
        assert s["z_T"].mean() > 0.9
        x = s[[f"x_{k + 1}" for k in range(9)]].to_numpy()
        win = x.argmax(axis=1)
        t = s["t"].to_numpy()
        starts = t[1:][(win[1:] == 0) & (win[:-1] != 0)]
        period = np.diff(starts[1:]).mean()
        assert period == pytest.approx(
            3.62 / (1 + cfg["shc"]["tactile"]["k_T"]), rel=0.05
        )

    def test_uneven_run_reports_t_start_and_progress(self, cfg):
        channels = generate_uneven_channels(1, cfg["seed"], cfg["uneven"])
        env = uneven_environment(cfg, channels, 0)
        run = run_environment(cfg, "serpenoid_T", env, 30.0)
        s = run.summary
        assert run.status in ("ok", "excluded")
        assert s["progress"] in ("continual", "intermittent", "ceased")
        assert s["t_start"] > 0
        assert env.steering is False
