"""Fluid coefficients, equations of motion, conservation laws and analytic drag decay."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import make_body

from shcsnake.config import load_config
from shcsnake.dynamics import (
    accelerations,
    generalised_acceleration_numpy,
    link_states,
)
from shcsnake.fluid import coefficients, coefficients_from_config, drag_forces
from shcsnake.robot import Robot, kl_matrix, link_centres


class TestCoefficients:
    def test_coefficients_reproduce_kelasidi_2014(self):
        # Kelasidi et al. (2014): l = 0.07, e1 = 0.03, e2 = 0.05 (published values)
        c = coefficients(np.array([0.07]), 0.03, 0.05)
        assert c.c_t[0] == pytest.approx(0.2639, rel=1e-3)
        assert c.c_n[0] == pytest.approx(8.4, rel=1e-4)
        assert c.mu_n[0] == pytest.approx(0.3958, rel=1e-3)
        assert c.lambda1[0] == pytest.approx(2.2988e-7, rel=1e-3)
        assert c.lambda2[0] == pytest.approx(4.3103e-4, rel=1e-3)
        assert c.lambda3[0] == pytest.approx(2.2629e-5, rel=1e-3)

    def test_coefficients_spec_values_for_this_robot(self):
        c = coefficients(np.array([0.09]), 0.09, 0.035)
        expected = [0.5301, 32.40, 4.580, 9.021e-6, 1.431e-3, 9.662e-5]
        assert np.allclose([v[0] for v in c], expected, rtol=1e-3)

    def test_coefficients_head_link_scales_with_length(self, cfg):
        c = coefficients_from_config(cfg)
        assert c.c_n[5] / c.c_n[0] == pytest.approx(0.11 / 0.09)
        assert c.lambda3[5] / c.lambda3[0] == pytest.approx((0.11 / 0.09) ** 4)

    def test_added_mass_switch_zeroes_mu(self, cfg):
        off = load_config(overrides=["fluid.added_mass=false"])
        assert np.all(coefficients_from_config(off).mu_n == 0)
        assert np.all(coefficients_from_config(cfg).mu_n > 0)


class TestKinematics:
    def test_kl_gives_true_centre_of_mass_and_joint_constraint(self, cfg, rng):
        robot = Robot.from_config(cfg)
        theta = rng.uniform(-1, 1, 6)
        x, y = link_centres(theta, np.array(0.3), np.array(-0.2), robot)
        m = robot.mass
        assert np.dot(m, x) / m.sum() == pytest.approx(0.3)
        assert np.dot(m, y) / m.sum() == pytest.approx(-0.2)
        l = robot.half_length
        dx = np.diff(x)
        expect = l[:-1] * np.cos(theta[:-1]) + l[1:] * np.cos(theta[1:])
        assert np.allclose(dx, expect)

    def test_straight_robot_head_at_plus_x(self, cfg):
        off = Robot.from_config(cfg).straight_offsets()
        assert np.all(np.diff(off) > 0)
        assert off[-1] - off[0] == pytest.approx(0.09 * 8 + 0.09 + 0.11)


def _qdd(theta, thetad, kl, mass, mu, jt, fx, fy, tau, u):
    return accelerations(make_body(kl, mass, mu, jt), theta, thetad, fx, fy, tau, u)


class TestGeneralisedAcceleration:
    @pytest.mark.parametrize("n", [2, 3, 6, 9])
    def test_kernel_matches_matrix_reference(self, rng, n):
        l = rng.uniform(0.05, 0.15, n)
        m = rng.uniform(0.3, 1.0, n)
        kl = kl_matrix(l, m)
        mu = rng.uniform(0, 5, n)
        jt = m * l**2 / 3 + 1e-5
        theta, thetad = rng.normal(0, 0.5, n), rng.normal(0, 2, n)
        fx, fy, tau = rng.normal(size=n), rng.normal(size=n), rng.normal(size=n) * 0.1
        u = rng.normal(size=n - 1)
        got = _qdd(theta, thetad, kl, m, mu, jt, fx, fy, tau, u)
        ref = generalised_acceleration_numpy(
            theta, thetad, kl, m, mu, jt, fx, fy, tau, u
        )
        assert np.allclose(got, ref, rtol=1e-10, atol=1e-10)

    def test_identical_links_reduce_to_kelasidi_closed_form(self, rng):
        # Liljebäck/Kelasidi closed form (no added mass), D with rows (1, -1):
        # M_θ θ̈ + W_θ θ̇² − l S K f_x + l C K f_y = −Dᵀu + τ,  n m p̈ = Σ f
        n, l, m, jj = 6, 0.09, 0.5, 0.5 * 0.09**2 / 3
        d = np.zeros((n - 1, n))
        a = np.zeros((n - 1, n))
        for i in range(n - 1):
            d[i, i], d[i, i + 1] = 1.0, -1.0
            a[i, i], a[i, i + 1] = 1.0, 1.0
        k = a.T @ np.linalg.solve(d @ d.T, d)
        v = a.T @ np.linalg.solve(d @ d.T, a)
        theta, thetad = rng.normal(0, 0.4, n), rng.normal(0, 1.5, n)
        fx, fy, tau = rng.normal(size=n), rng.normal(size=n), rng.normal(size=n) * 0.05
        u = rng.normal(size=n - 1)
        s, c = np.diag(np.sin(theta)), np.diag(np.cos(theta))
        m_theta = jj * np.eye(n) + m * l**2 * (s @ v @ s + c @ v @ c)
        w_theta = m * l**2 * (s @ v @ c - c @ v @ s)
        rhs = -d.T @ u + tau - w_theta @ thetad**2 + l * s @ k @ fx - l * c @ k @ fy
        theta_dd = np.linalg.solve(m_theta, rhs)
        p_dd = np.array([fx.sum(), fy.sum()]) / (n * m)
        got = _qdd(
            theta, thetad, kl_matrix(np.full(n, l), np.full(n, m)), np.full(n, m),
            np.zeros(n), np.full(n, jj), fx, fy, tau, u,
        )  # fmt: skip
        assert np.allclose(got[:n], theta_dd, rtol=1e-9, atol=1e-9)
        assert np.allclose(got[n:], p_dd, rtol=1e-12, atol=1e-12)


def _free_motion(cfg, q0, qd0, steps, dt=1e-3, added_mass=False):
    """Semi-implicit Euler, no drag, no torque; returns (momentum, energy) per step."""
    robot = Robot.from_config(cfg)
    n = robot.n
    kl = robot.kl
    fc = coefficients(robot.half_length, robot.e1, robot.e2)
    mu = fc.mu_n if added_mass else np.zeros(n)
    jt = robot.inertia + fc.lambda1
    body = make_body(kl, robot.mass, mu, jt)
    q, qd = q0.copy(), qd0.copy()
    z = np.zeros(n)
    cs = np.zeros((2, n))
    xc, yc, vx, vy = (np.zeros(n) for _ in range(4))
    mom, en, ang = [], [], []
    for _ in range(steps):
        cs[0], cs[1] = np.cos(q[:n]), np.sin(q[:n])
        link_states(cs, qd[:n], q[n], q[n + 1], qd[n], qd[n + 1], kl, xc, yc, vx, vy)
        vn = -cs[1] * vx + cs[0] * vy
        mom.append(
            [
                np.sum(robot.mass * vx - mu * cs[1] * vn),
                np.sum(robot.mass * vy + mu * cs[0] * vn),
            ]
        )
        en.append(
            0.5 * np.sum(robot.mass * (vx**2 + vy**2) + mu * vn**2 + jt * qd[:n] ** 2)
        )
        ang.append(np.sum(robot.mass * (xc * vy - yc * vx) + jt * qd[:n]))
        qdd = accelerations(body, q[:n], qd[:n], z, z, z, np.zeros(n - 1))
        qd += dt * qdd
        q += dt * qd
    return np.array(mom), np.array(en), np.array(ang)


class TestConservation:
    def test_free_robot_conserves_momentum_energy_and_angular_momentum(self, cfg, rng):
        q0 = np.concatenate([rng.normal(0, 0.3, 6), [0.0, 0.0]])
        qd0 = np.concatenate([rng.normal(0, 1.0, 6), [0.2, -0.1]])
        mom, en, ang = _free_motion(cfg, q0, qd0, 3000)
        assert np.allclose(mom, mom[0], atol=1e-12)
        assert np.max(np.abs(en / en[0] - 1)) < 2e-3  # symplectic Euler: bounded error
        assert np.max(np.abs(ang - ang[0])) < 1e-3 * np.abs(en[0])

    def test_added_mass_translation_conserves_momentum_and_energy(self, cfg):
        # a straight robot gliding obliquely: (m_t I + Σ μ n nᵀ) ṗ is conserved
        q0 = np.zeros(8)
        qd0 = np.array([0, 0, 0, 0, 0, 0, 0.3, 0.2])
        mom, en, _ = _free_motion(cfg, q0, qd0, 500, added_mass=True)
        assert np.allclose(mom, mom[0], atol=1e-12)
        assert np.allclose(en, en[0], rtol=1e-12)

    def test_zero_torque_at_rest_stays_at_rest(self, cfg):
        mom, en, _ = _free_motion(cfg, np.zeros(8), np.zeros(8), 100, added_mass=True)
        assert np.all(en == 0)


class TestDragDecay:
    @staticmethod
    def _coast(cfg, v0, direction, t_end=2.0, dt=1e-3):
        """A straight robot coasting along (0) or across (1) its axis, no torque."""
        robot = Robot.from_config(cfg)
        n = robot.n
        fc = coefficients_from_config(cfg)
        kl = robot.kl
        jt = robot.inertia + fc.lambda1
        body = make_body(kl, robot.mass, fc.mu_n, jt, coefficients=fc)
        q = np.zeros(n + 2)
        qd = np.zeros(n + 2)
        qd[n + direction] = v0
        cs = np.zeros((2, n))
        xc, yc, vx, vy, fx, fy, tau = (np.zeros(n) for _ in range(7))
        for _ in range(int(round(t_end / dt))):
            cs[0], cs[1] = np.cos(q[:n]), np.sin(q[:n])
            link_states(
                cs, qd[:n], q[n], q[n + 1], qd[n], qd[n + 1], kl, xc, yc, vx, vy
            )
            drag_forces(cs, vx, vy, qd[:n], body, fx, fy, tau)
            qdd = accelerations(body, q[:n], qd[:n], fx, fy, tau, np.zeros(n - 1))
            qd += dt * qdd
            q += dt * qd
        return qd[n + direction], q[:n]

    @pytest.mark.parametrize("direction", [0, 1])
    def test_coasting_matches_linear_plus_quadratic_drag_law(self, cfg, direction):
        # m_eff v̇ = −C (v + v²)  ⇒  v(t) = 1 / ((1 + 1/v0) e^{C t / m_eff} − 1)
        robot = Robot.from_config(cfg)
        fc = coefficients_from_config(cfg)
        if direction == 0:  # along the axis: tangential drag, no added mass
            c_sum, m_eff = fc.c_t.sum(), robot.total_mass
        else:  # across: normal drag and normal added mass
            c_sum, m_eff = fc.c_n.sum(), robot.total_mass + fc.mu_n.sum()
        v0, t = 0.5, 2.0 if direction == 0 else 0.2
        got, theta = self._coast(cfg, v0, direction, t_end=t)
        expected = 1.0 / ((1.0 + 1.0 / v0) * np.exp(c_sum * t / m_eff) - 1.0)
        assert got == pytest.approx(expected, rel=5e-3)
        if (
            direction == 0
        ):  # axial flow exerts no moment; across it, the heavier head lags
            assert np.allclose(theta, 0.0, atol=1e-12)
