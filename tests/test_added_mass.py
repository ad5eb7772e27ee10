"""The added-mass forms (``fluid.added_mass_form``) tested as physics.

``kelasidi``: f_A = −μ_n n nᵀ r̈ per link (Kelasidi et al. 2014). ``kirchhoff``: each
link's potential-flow force and moment, F = −d/dt(μ_n v n), M = −λ1 ω̇ − μ_n u v (Lamb,
*Hydrodynamics*, ch. VI; Newman, *Marine Hydrodynamics*, ch. 4), the form that the
paper's "incompressible, and irrotational in the reference frame of the robot" (§2.3.1)
implies. Body plus fluid kinetic energy: ½ Σ (m |ṙ|² + (J + λ1) θ̇² + μ_n v²).
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import make_body

from shcsnake.config import load_config
from shcsnake.dynamics import (
    accelerations,
    generalised_acceleration_numpy,
    integrate,
    link_states,
    pack_body,
)
from shcsnake.fluid import (
    added_mass_rotation,
    added_mass_rotation_numpy,
    coefficients,
    drag_forces,
    drag_forces_numpy,
)
from shcsnake.robot import Robot

FORMS = ("kelasidi", "kirchhoff")


def _ideal_fluid_body(cfg, form):
    """The paper's robot in ideal fluid: added mass and added inertia, no drag."""
    robot = Robot.from_config(cfg)
    fc = coefficients(robot.half_length, robot.e1, robot.e2)
    jt = robot.inertia + fc.lambda1
    body = make_body(robot.kl, robot.mass, fc.mu_n, jt, kirchhoff=form == "kirchhoff")
    return robot, body


def _serpenoid_joint_rates(cfg):
    """Joint rates φ̇ of Eq. (1) at t = 0 (φ = 0 then: the straight robot)."""
    s = cfg["serpenoid"]
    k = np.arange(5)
    return s["alpha_h"] * s["omega_h"] * np.cos(k * s["delta_h"])


def _passive(cfg, form, dt, t_end=1.0, mutate=None):
    """A passive robot in ideal fluid, started straight with joint rates only.

    Drag and motor torques off; the sim's fluid loads (``drag_forces``, here the
    Kirchhoff terms alone) and its semi-implicit Euler step. Returns per step the
    kinetic energy of body plus fluid, the total impulse Σ (m ṙ + μ_n v n) and the
    total angular impulse about the origin.
    """
    robot, body = _ideal_fluid_body(cfg, form)
    n, kl, m, mu = robot.n, robot.kl, robot.mass, body.mu_n
    q, qd = np.zeros(n + 2), np.zeros(n + 2)
    qd[1:n] = np.cumsum(_serpenoid_joint_rates(cfg))  # θ̇_1 = 0, CM at rest
    cs = np.zeros((2, n))
    xc, yc, vx, vy, fx, fy, tau = (np.zeros(n) for _ in range(7))
    energy, impulse, angular = [], [], []
    for _ in range(int(round(t_end / dt)) + 1):
        cs[0], cs[1] = np.cos(q[:n]), np.sin(q[:n])
        link_states(cs, qd[:n], q[n], q[n + 1], qd[n], qd[n + 1], kl, xc, yc, vx, vy)
        vn = -cs[1] * vx + cs[0] * vy
        px, py = m * vx - mu * vn * cs[1], m * vy + mu * vn * cs[0]
        energy.append(
            0.5 * np.sum(m * (vx**2 + vy**2) + mu * vn**2 + body.j_total * qd[:n] ** 2)
        )
        impulse.append([px.sum(), py.sum()])
        angular.append(np.sum(xc * py - yc * px + body.j_total * qd[:n]))
        drag_forces(cs, vx, vy, qd[:n], body, fx, fy, tau)
        if mutate is not None:
            mutate(fx, fy, tau)
        qdd = accelerations(body, q[:n], qd[:n], fx, fy, tau, np.zeros(n - 1))
        assert integrate(q, qd, qdd, dt, 1e3)
    return np.array(energy), np.array(impulse), np.array(angular)


def _energy_drift(cfg, form, dt, **kw):
    energy = _passive(cfg, form, dt, **kw)[0]
    return float(np.max(np.abs(energy / energy[0] - 1.0)))


class TestEnergy:
    def test_kirchhoff_conserves_energy_of_passive_robot_converged_in_dt(self, cfg):
        """Ideal fluid, drag and torques off, the straight robot started with Eq. (1)'s
        joint rates: body plus fluid keep their kinetic energy over 1 s. The sim's
        semi-implicit Euler step drifts at first order in dt (0.12 % at 1 ms); the drift
        halves with dt, so it is the step's, not the model's, and is ≤ 0.1 % from
        0.5 ms on."""
        drift = [_energy_drift(cfg, "kirchhoff", dt) for dt in (1e-3, 5e-4, 2.5e-4)]
        assert drift[1] <= 1e-3 and drift[2] <= 0.5e-3
        for coarse, fine in zip(drift, drift[1:], strict=False):
            assert 1.7 < coarse / fine < 2.3  # first order: converges to 0

    def test_kelasidi_gains_energy_the_known_defect_of_that_form(self, cfg):
        """The known defect of Kelasidi's form: in the same passive motion the body plus
        fluid gain 93 % of their kinetic energy within 1 s (measured: +92.6 % at 1 ms,
        the same at 0.5 ms: a property of the model, not of the step). Its power is
        off by −μ_n ω u v per link, the Munk moment's work."""
        gain = [_energy_drift(cfg, "kelasidi", dt) for dt in (1e-3, 5e-4)]
        kirchhoff = _energy_drift(cfg, "kirchhoff", 1e-3)
        assert min(gain) > 0.05 and min(gain) > 20 * kirchhoff
        assert gain[1] == pytest.approx(gain[0], rel=0.01)  # does not shrink with dt

    def test_force_terms_without_munk_moment_do_not_conserve(self, cfg):
        """Both parts of the form matter: the rotational force terms alone leave the
        power off by +μ_n ω u v per link (measured −27 % here)."""

        def drop_munk(fx, fy, tau):
            tau[:] = 0.0  # no drag: tau holds only the Munk moment

        assert _energy_drift(cfg, "kirchhoff", 1e-3, mutate=drop_munk) > 0.05


class TestImpulse:
    def test_kirchhoff_conserves_the_fluid_and_body_impulse_while_rotating(self, cfg):
        # F = −dP/dt for each link, joint forces internal: Σ (m ṙ + μ_n v n) and its
        # moment Σ (r × (m ṙ + μ_n v n) + (J + λ1) θ̇) stay constant; Kelasidi's force
        # misses μ_n ω (u n + v t), so its robot drifts
        drift = {}
        for form in FORMS:
            energy, imp, ang = _passive(cfg, form, 5e-4)
            scale = np.sqrt(2.0 * energy[0] * Robot.from_config(cfg).total_mass)
            drift[form] = np.max(np.abs(imp - imp[0])) / scale
            if form == "kirchhoff":
                assert np.max(np.abs(ang - ang[0])) / (scale * 0.5) < 1e-3
        assert drift["kirchhoff"] < 1e-3 < 0.05 < drift["kelasidi"]

    def test_forms_agree_without_rotation(self, cfg, rng):
        # θ̇ = 0 and each link moving along or across its axis (u v = 0): the added
        # terms vanish and the forms give the same q̈ for any θ and external load
        n = 6
        for direction in ((1.0, 0.0), (0.0, 1.0)):
            theta = np.full(n, rng.uniform(-np.pi, np.pi))
            t = np.array([np.cos(theta[0]), np.sin(theta[0])])
            nrm = np.array([-t[1], t[0]])
            vel = 0.4 * (direction[0] * t + direction[1] * nrm)
            load = rng.normal(size=(3, n))
            qdd = {form: self._qdd(cfg, form, theta, vel, load) for form in FORMS}
            assert np.allclose(qdd["kelasidi"], qdd["kirchhoff"], rtol=0, atol=1e-12)

    @pytest.mark.parametrize("a", [(0.3, 0.0), (0.0, -0.5)])
    def test_impulse_balance_in_pure_translation(self, cfg, a):
        # a straight robot (along x), each link pushed by f_i = (m_i I + μ_i n nᵀ) a
        # along or across its axis (so u v = 0: no Munk moment), translates rigidly
        # (θ̈ = 0, p̈ = a) under both forms: Σ (m + μ n nᵀ) Δṗ = Σ f Δt
        robot, body = _ideal_fluid_body(cfg, "kelasidi")
        n, a, dt, steps = robot.n, np.array(a), 1e-3, 200
        nrm, mu = np.array([0.0, 1.0]), body.mu_n
        f = robot.mass[:, None] * a + mu[:, None] * (nrm @ a) * nrm
        for form in FORMS:
            _, body = _ideal_fluid_body(cfg, form)
            q, qd = np.zeros(n + 2), np.zeros(n + 2)
            cs, lv = np.zeros((2, n)), [np.zeros(n) for _ in range(4)]
            fx, fy, tau = np.zeros(n), np.zeros(n), np.zeros(n)
            for _ in range(steps):
                cs[0], cs[1] = np.cos(q[:n]), np.sin(q[:n])
                link_states(cs, qd[:n], q[n], q[n + 1], qd[n], qd[n + 1], robot.kl, *lv)
                drag_forces(cs, *lv[2:], qd[:n], body, fx, fy, tau)
                fx += f[:, 0]
                fy += f[:, 1]
                qdd = accelerations(body, q[:n], qd[:n], fx, fy, tau, np.zeros(n - 1))
                assert np.allclose(qdd, np.r_[np.zeros(n), a], atol=1e-12)
                integrate(q, qd, qdd, dt, 1e3)
            m_eff = robot.total_mass * np.eye(2) + mu.sum() * np.outer(nrm, nrm)
            assert np.allclose(m_eff @ qd[n:], f.sum(axis=0) * steps * dt, rtol=1e-12)

    @staticmethod
    def _qdd(cfg, form, theta, vel, load):
        _, body = _ideal_fluid_body(cfg, form)
        n = theta.size
        cs = np.ascontiguousarray(np.vstack([np.cos(theta), np.sin(theta)]))
        vx, vy = np.full(n, vel[0]), np.full(n, vel[1])
        fx, fy, tau = np.zeros(n), np.zeros(n), np.zeros(n)
        drag_forces(cs, vx, vy, np.zeros(n), body, fx, fy, tau)
        fx, fy, tau = fx + load[0], fy + load[1], tau + 0.1 * load[2]
        return accelerations(body, theta, np.zeros(n), fx, fy, tau, np.zeros(n - 1))


class TestSingleLink:
    @pytest.mark.parametrize(
        "state", [(0.4, 0.15, 0.8), (-0.3, 0.2, -1.5), (0.5, 0.0, 2.0)]
    )
    def test_one_link_obeys_kirchhoffs_equations(self, state):
        """One free link (n = 1), velocity u along its axis, v across, rate ω, with
        added masses m_t = 0, m_n = μ and added inertia λ1. Kirchhoff's equations in the
        body frame (Lamb ch. VI; Newman ch. 4, in the plane):
            (m + m_t) u̇ − (m + m_n) v ω = 0,   (m + m_n) v̇ + (m + m_t) u ω = 0,
            (J + λ1) ω̇ + (m_n − m_t) u v = 0   (the Munk moment).
        Kelasidi's form instead gives u̇ = v ω, v̇ = −u ω, ω̇ = 0."""
        u, v, w = state
        m, mu, jt, theta = 0.8, 4.58, 2.5e-3, 0.3
        t = np.array([np.cos(theta), np.sin(theta)])
        nrm = np.array([-t[1], t[0]])
        vel = u * t + v * nrm
        textbook = {
            "kirchhoff": (
                (m + mu) * v * w / m,
                -m * u * w / (m + mu),
                -mu * u * v / jt,
            ),
            "kelasidi": (v * w, -u * w, 0.0),
        }
        for form in FORMS:
            body = make_body(
                np.zeros((1, 1)), [m], [mu], [jt], kirchhoff=form == "kirchhoff"
            )
            cs = np.array([[np.cos(theta)], [np.sin(theta)]])
            fx, fy, tau = np.zeros(1), np.zeros(1), np.zeros(1)
            drag_forces(cs, vel[:1], vel[1:], np.array([w]), body, fx, fy, tau)
            qdd = accelerations(body, [theta], [w], fx, fy, tau, np.zeros(0))
            acc = qdd[1:]  # r̈ of the link's centre
            # body-frame rates: u̇ = t·r̈ + ω v, v̇ = n·r̈ − ω u
            got = (t @ acc + w * v, nrm @ acc - w * u, qdd[0])
            assert np.allclose(got, textbook[form], rtol=1e-12, atol=1e-12), form
        assert not np.allclose(textbook["kirchhoff"], textbook["kelasidi"])


class TestTwins:
    @pytest.mark.parametrize("form", FORMS)
    def test_kernels_equal_numpy_twins(self, cfg, rng, form):
        c = load_config(overrides=[f"fluid.added_mass_form={form}"])
        body = pack_body(c)
        assert body.kirchhoff == (form == "kirchhoff")
        n = body.mass.size
        for _ in range(5):
            theta = rng.normal(0, 0.6, n)
            vx, vy, w = (
                rng.normal(0, 0.5, n),
                rng.normal(0, 0.5, n),
                rng.normal(0, 2, n),
            )
            u = rng.normal(size=n - 1)
            cs = np.ascontiguousarray(np.vstack([np.cos(theta), np.sin(theta)]))
            fx, fy, tau = np.zeros(n), np.zeros(n), np.zeros(n)
            drag_forces(cs, vx, vy, w, body, fx, fy, tau)
            ref = drag_forces_numpy(theta, vx, vy, w, body)
            assert np.allclose([fx, fy, tau], ref, rtol=1e-12, atol=1e-14)
            got = accelerations(body, theta, w, fx, fy, tau, u)
            want = generalised_acceleration_numpy(
                theta, w, body.kl, body.mass, body.mu_n, body.j_total, *ref, u
            )
            assert np.allclose(got, want, rtol=1e-10, atol=1e-10)

    def test_rotation_terms_kernel_and_twin_agree_and_vanish_for_kelasidi(self, rng):
        n = 6
        theta, vx, vy, w = (rng.normal(size=n) for _ in range(4))
        mu = rng.uniform(1, 5, n)
        cs = np.ascontiguousarray(np.vstack([np.cos(theta), np.sin(theta)]))
        out = [np.zeros(n) for _ in range(3)]
        added_mass_rotation(cs, vx, vy, w, mu, *out)
        ref = added_mass_rotation_numpy(theta, vx, vy, w, mu)
        assert np.allclose(out, ref, rtol=1e-12, atol=1e-14)
        assert np.all(np.abs(out[2]) > 0)  # the Munk moment is there
        body = make_body(np.eye(n), np.ones(n), mu, np.ones(n))  # kelasidi
        f = [np.zeros(n) for _ in range(3)]
        drag_forces(cs, vx, vy, w, body, *f)
        assert not np.any(np.concatenate(f))  # no drag coefficients: nothing added
