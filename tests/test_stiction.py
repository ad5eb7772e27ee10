"""The stiction step of Eq. (23) as physics (``contact.stiction``, issue 20 §2).

A rigid link (one 0.18 × 0.18 m rectangle, 1 kg) rests on the flat lower wall of a
straight channel, pressed down by a constant F = 5.7 N (the penalty wall takes it at
1 mm, 19 outline points), and is pushed along the wall by P at its CM. Eq. (23)'s
ramp gives each point the viscous slope c = μ_s F_N / v0: 19 · 240 N s/m on the link,
so h c / m = 4.6 at h = 1 ms, past the explicit step's limit of 2. Analytic cases:
P < F_S = μ_s F sticks (the friction balances P and the points creep below v0);
P > F_S slides with the Coulomb force μ_k F and the acceleration (P − μ_k F) / m.
The link is stepped here with the real contact kernel, its ``implicit`` damping
matrix (:func:`shcsnake.contact.add_stiction_damping`) and the link's own mass
matrix diag(J, m, m), by semi-implicit Euler as in :mod:`shcsnake.sim`.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

from shcsnake.channels import straight_channel
from shcsnake.config import ConfigError, load_config
from shcsnake.contact import (
    ContactParams,
    add_stiction_damping,
    monotone_wall_forces,
    monotone_wall_forces_numpy,
    stiction_damping_numpy,
    stiction_mode,
)

K, C, MU_S, MU_K, V0, V1 = 3e4, 500.0, 0.8, 0.6, 1e-3, 2e-3
P = ContactParams(K, C, MU_S, MU_K, V0, V1, 0.01, 0.0)
L = E1 = 0.09
MASS = 1.0
J = MASS * ((2 * L) ** 2 + (2 * E1) ** 2) / 12.0
PRESS = 5.7  # N: 1 mm into the wall (19 points × k 1 mm × 0.01 m)
F_S, F_C = MU_S * PRESS, MU_K * PRESS
WALLS = straight_channel(0.3)  # lower wall at y = −0.15


@functools.cache
def _push(push, substeps, implicit, t_end=0.5, dt=1e-3):
    """Step the pressed, pushed link; per sub-step friction force along x and x_CM,
    and the final velocities (θ̇, ẋ, ẏ)."""
    h = dt / substeps
    q = np.array([0.0, 0.0, -0.15 + E1 - PRESS / (K * 0.19)])  # [θ, x, y]
    qd = np.zeros(3)
    kl, cs = np.zeros((1, 1)), np.zeros((2, 1))
    fx, fy, tau, counts = (np.zeros(1) for _ in range(4))
    damp = np.zeros((1, 6))
    hl = np.array([L])
    f_t, x = [], []
    for _ in range(int(round(t_end / h))):
        args = (q[1:2], q[2:3], q[0:1], qd[1:2], qd[2:3], qd[0:1], hl, E1,
                WALLS.x, WALLS.y_lower, WALLS.y_upper, P, fx, fy, tau, counts)  # fmt: skip
        mm = np.diag([J, MASS, MASS])
        if implicit:
            monotone_wall_forces(*args, damp)
            cs[0, 0], cs[1, 0] = np.cos(q[0]), np.sin(q[0])
            add_stiction_damping(mm, cs, kl, damp, h)
        else:
            monotone_wall_forces(*args)
        qdd = np.linalg.solve(mm, [tau[0], fx[0] + push, fy[0] - PRESS])
        qd += h * qdd
        q += h * qd
        f_t.append(fx[0])
        x.append(q[1])
    return np.array(f_t), np.array(x), qd.copy()


def _sign_changes(f):
    """Sign changes of the friction force over the second half of a run."""
    late = f[f.size // 2 :]
    return int(np.sum(np.sign(late[1:]) != np.sign(late[:-1])))


class TestStick:
    """P = F_S / 2: the link sticks."""

    PUSH = 0.5 * F_S

    def test_implicit_sticks_at_1ms_without_chatter(self):
        f_t, x, qd = _push(self.PUSH, 1, implicit=True)
        late = f_t[f_t.size // 2 :]
        # the friction balances the push (to the link's rocking on the penalty wall,
        # the same with 64 explicit sub-steps: −2.2939 N)
        assert late.mean() == pytest.approx(-self.PUSH, rel=0.01)
        assert _sign_changes(f_t) == 0
        assert np.all(late < 0)  # opposes the push at every step
        # stuck: the CM moves only by the link's elastic tilt on the penalty wall
        assert abs(x[-1]) < 2e-3 and abs(qd[1]) < 2 * V0

    def test_explicit_chatters_at_1ms(self):
        """The known defect: at 1 ms the explicit ramp overshoots, the friction flips
        sign 86 times in the last 250 steps (measured) and swings by its full
        range (std 2.5 N against a mean of 2.3 N); 16 sub-steps remove it."""
        f_t, x, _ = _push(self.PUSH, 1, implicit=False)
        assert _sign_changes(f_t) > 40
        assert f_t[f_t.size // 2 :].std() > 0.5 * self.PUSH
        f16, x16, _ = _push(self.PUSH, 16, implicit=False)
        assert _sign_changes(f16) == 0
        # chatter lets the stuck link creep: 2.7x the converged displacement
        assert x[-1] > 2 * x16[-1] > 0

    def test_implicit_agrees_with_fine_explicit_steps(self):
        _, x64, qd64 = _push(self.PUSH, 64, implicit=False)
        _, x1, qd1 = _push(self.PUSH, 1, implicit=True)
        _, x16, _ = _push(self.PUSH, 16, implicit=True)
        assert x1[-1] == pytest.approx(x64[-1], rel=0.01)
        assert x16[-1] == pytest.approx(x64[-1], rel=1e-3)


class TestSlide:
    """P = 1.5 F_S: the link slides with the Coulomb force μ_k F_N."""

    PUSH = 1.5 * F_S

    @pytest.mark.parametrize(("substeps", "implicit"), [(1, True), (16, False)])
    def test_slides_with_coulomb_friction(self, substeps, implicit):
        t_end = 0.5
        f_t, x, qd = _push(self.PUSH, substeps, implicit, t_end=t_end)
        late = f_t[f_t.size // 2 :]
        assert late.mean() == pytest.approx(-F_C, rel=0.02)
        # v = (P − μ_k F) t / m, less the short stick-to-slide transient
        assert qd[1] == pytest.approx((self.PUSH - F_C) * t_end / MASS, rel=0.01)

    def test_implicit_agrees_with_fine_explicit_steps(self):
        _, x64, _ = _push(self.PUSH, 64, implicit=False)
        _, x1, _ = _push(self.PUSH, 1, implicit=True)
        assert x1[-1] == pytest.approx(x64[-1], rel=0.005)


class TestTwins:
    def _state(self, rng, n=6):
        """Links along the lower wall of a rough channel, 0–2 mm deep, moving at
        tangential speeds around v0 (some points on the ramp, some beyond it)."""
        from shcsnake.channels import generate_uneven_channels, read_channel

        cfg = load_config()
        walls = read_channel(generate_uneven_channels(1, 7, cfg["uneven"]), 0)
        xc = 2.0 + 0.2 * np.arange(n)
        th = rng.uniform(-0.1, 0.1, n)
        yc = np.interp(xc, walls.x, walls.y_lower) + E1 - rng.uniform(0, 2e-3, n)
        v = rng.uniform(-2e-3, 2e-3, (3, n))
        return walls, (xc, yc, th, v[0], v[1], 0.01 * v[2], np.full(n, L), E1)

    def test_damping_matrices_match_the_numpy_twin(self, rng):
        walls, state = self._state(rng)
        n = state[0].size
        args = (*state, walls.x, walls.y_lower, walls.y_upper, P)
        out = [np.zeros(n) for _ in range(4)]
        damp = np.zeros((n, 6))
        monotone_wall_forces(*args, *out, damp)
        ref = np.zeros((n, 6))
        got = monotone_wall_forces_numpy(*args, damp=ref)
        assert np.any(damp[:, 5] > 0) and np.any(damp == 0.0)  # ramp and beyond
        np.testing.assert_allclose(damp, ref, rtol=1e-12, atol=1e-9)
        # the forces are the explicit ones whether or not damp is asked for
        plain = [np.zeros(n) for _ in range(4)]
        monotone_wall_forces(*args, *plain)
        for a, b in zip(out[:3], plain[:3], strict=True):
            assert np.array_equal(a, b)
        np.testing.assert_allclose(out[0], got[0], rtol=1e-12, atol=1e-12)

    def test_mass_matrix_term_matches_the_numpy_twin(self, rng):
        from shcsnake.robot import Robot

        kl = Robot.from_config(load_config()).kl
        theta = rng.uniform(-1, 1, 6)
        a = rng.normal(size=(6, 3, 3))
        c = np.einsum("nij,nkj->nik", a, a)  # symmetric positive semi-definite
        damp = np.stack([c[:, 0, 0], c[:, 0, 1], c[:, 0, 2], c[:, 1, 1], c[:, 1, 2],
                         c[:, 2, 2]], axis=1)  # fmt: skip
        damp[3] = 0.0  # a link off the wall adds nothing
        mm = np.eye(8)
        cs = np.ascontiguousarray(np.vstack([np.cos(theta), np.sin(theta)]))
        add_stiction_damping(mm, cs, kl, damp, 1e-3)
        ref = np.eye(8) + stiction_damping_numpy(theta, kl, damp, 1e-3)
        np.testing.assert_allclose(mm, ref, rtol=1e-12, atol=1e-15)
        assert np.all(np.linalg.eigvalsh(mm - np.eye(8)) > -1e-12)  # it only damps

    def test_compiled_loop_matches_numpy_twin_in_contact(self):
        from shcsnake.sim import _run, pack_run, run_numpy, series_columns

        c = load_config(overrides=["sim.decimation=1", "contact.stiction=implicit"])
        packed = pack_run(c, "shc_lu_T", 0.3, walls=straight_channel(0.20),
                          start=(0.0, 0.015))  # fmt: skip
        assert packed.sim.stiction == 1
        rec = np.full((packed.sim.n_steps + 1, len(series_columns())), np.nan)
        status, _, contact_steps, r, *_ = _run(*packed, np.random.default_rng(5), rec)
        ref = run_numpy(packed, np.random.default_rng(5))
        assert status == 0 and r == ref.shape[0] and contact_steps > 100
        scale = np.maximum(np.abs(ref).max(axis=0), 1e-3)
        assert np.all(np.abs(rec - ref) <= 1e-10 * scale)


class TestRobot:
    def test_implicit_at_1ms_agrees_with_fine_explicit_steps(self):
        """The whole robot pressed into a 0.20 m channel for 2 s (shc_lu_T, in contact
        99 % of the steps). Largest CM distance from the explicit 64-sub-step motion
        (measured under the default Kirchhoff added mass; 100 sub-steps are within
        0.5 µm of 64): explicit 1 ms 29 mm, explicit 16 sub-steps 4.3 mm; implicit
        1 ms 0.11 mm, 4 sub-steps 0.018 mm (Kelasidi's: 30, 3.9, 0.11, 0.018 mm)."""
        from shcsnake.sim import simulate

        def x_cm(mode, sub):
            c = load_config(overrides=[f"contact.stiction={mode}",
                                       f"contact.substeps={sub}"])  # fmt: skip
            run = simulate(c, "shc_lu_T", 2.0, walls=straight_channel(0.20),
                           start=(0.0, 0.015))  # fmt: skip
            return run.series[["x_cm", "y_cm"]].to_numpy()

        fine = x_cm("explicit", 64)

        def err(mode, sub):
            return np.abs(x_cm(mode, sub) - fine).max()

        assert err("implicit", 1) < 1e-3
        assert err("explicit", 1) > 1e-2
        assert err("explicit", 16) > 2 * err("implicit", 1)
        assert err("implicit", 4) < err("implicit", 1)  # converging in the step


class TestKey:
    def test_default_is_implicit(self, cfg):
        """Adopted by the study's rule: it converges in time (docs/fidelity.md §6)."""
        assert cfg["contact"]["stiction"] == "implicit"
        assert stiction_mode(cfg["contact"]) == 1
        assert stiction_mode({"stiction": "explicit"}) == 0

    def test_schema_rejects_an_unknown_update(self):
        with pytest.raises(ConfigError, match="stiction"):
            load_config(overrides=["contact.stiction=semi_implicit"])
        with pytest.raises(ValueError, match="stiction"):
            stiction_mode({"stiction": "semi_implicit"})
