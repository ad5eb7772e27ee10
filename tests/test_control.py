"""Controllers: SHC matrices and dynamics, serpenoid reference and amplitude admittance,
the steering law, the PD motors, every kernel against its NumPy twin, and the family
registry (a toy family added with one module and one registration)."""

from __future__ import annotations

import copy
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from numba_cache import seeded_numba_cache

from shcsnake import control
from shcsnake.contact import Sensors
from shcsnake.control import motor, shc, steering
from shcsnake.control import serpenoid as serp


class TestInhibitionMatrix:
    def test_inhibition_matrix_entries_follow_eq9_literally(self):
        rho = shc.inhibition_matrix(9, 23.2, 1.0, 1.0)
        rs = rho[:9, :9]
        assert np.all(np.diag(rs) == 23.2)
        for j in range(9):
            assert rs[(j + 1) % 9, j] == 0.0  # i = j ⊕ 1: (α − α/ν)/β = 0
        off = np.ones((9, 9), bool)
        off[np.arange(9), np.arange(9)] = False
        off[(np.arange(9) + 1) % 9, np.arange(9)] = False
        assert np.all(rs[off] == 46.4)
        assert np.all(rho[:9, 9:] == 0) and np.all(rho[9:, :9] == 0)
        assert np.array_equal(rho[9:, 9:], rs)

    def test_inhibition_matrix_nu_enters_next_kernel_term(self):
        rs = shc.inhibition_matrix(9, 2.0, 0.5, 2.0)[:9, :9]
        assert rs[1, 0] == pytest.approx((2.0 - 1.0) / 0.5)
        assert rs[0, 0] == pytest.approx(4.0)


class TestWeightMatrix:
    def test_weight_matrix_rows_read_0_3_7_7_3_0(self, cfg):
        w = shc.weight_matrix(shc.lu_lambda(cfg))
        assert w.shape == (5, 18)
        # joint 3 (row 2): λ1 at col 1, λ3 at 2, λ4 at 3, λ2 at 4
        assert list(w[2, :9]) == [0, 3, 7, 7, 3, 0, 0, 0, 0]
        assert np.array_equal(w[:, 9:], -w[:, :9])
        assert list(w[0, :9]) == [7, 7, 3, 0, 0, 0, 0, 0, 3]  # circulant wrap

    def test_weight_matrix_rejects_bad_shape(self):
        with pytest.raises(ValueError, match="shape"):
            shc.weight_matrix(np.ones((5, 3)))

    def test_anguilliform_scale_is_g_of_i_n(self):
        g = shc.anguilliform_scale(6)
        assert np.allclose(g, [5 / 7, 4 / 7, 3 / 7, 2 / 7, 1 / 7])
        assert g[-1] == pytest.approx(0.14, abs=0.005)  # "g5 = 14 %" (§3.1.2)

    def test_learned_controller_needs_explicit_weights(self, cfg):
        spec = cfg["controllers"]["shc_learned_T"]
        with pytest.raises(ValueError, match="learned controller needs its weights"):
            shc.controller_lambda(cfg, spec)
        lam = np.full((5, 4), 2.0)
        assert np.array_equal(shc.controller_lambda(cfg, spec, lam), lam)


def _shc_period(rate, cfg, t_end=30.0, dt=1e-3):
    h = cfg["shc"]
    rho = shc.inhibition_matrix(9, h["alpha"], h["beta"], h["nu"])
    x = np.clip(np.array(h["x0"], float), h["x_min"], 1.0)
    tmp = np.zeros(18)
    rates = np.array([rate])  # one rate for every kernel (z_T)
    rng = np.random.default_rng(0)
    n = int(t_end / dt)
    win = np.empty(n, int)
    for k in range(n):
        shc.shc_step(x, rho, h["alpha"], rates, dt, 0.0, rng, h["x_min"], 1.0, tmp)
        win[k] = np.argmax(x[:9])
    change = np.flatnonzero(np.diff(win) != 0) + 1
    order = win[change]
    t0 = change[order == 0] * dt
    return np.diff(t0[1:]).mean(), order


class TestShcDynamics:
    def test_shc_cycle_fires_in_descending_order_with_period_3_6_s(self, cfg):
        period, order = _shc_period(1.0, cfg)
        assert period == pytest.approx(3.6, rel=0.02)
        steps = np.mod(np.diff(order), 9)
        assert np.all(steps == 8)  # every transition is j → j − 1 (mod 9)

    def test_shc_tactile_rate_shortens_period_by_one_plus_kt(self, cfg):
        k_t = cfg["shc"]["tactile"]["k_T"]
        p1, _ = _shc_period(1.0, cfg)
        p2, _ = _shc_period(1.0 + k_t, cfg)
        assert p1 / p2 == pytest.approx(1.0 + k_t, rel=0.01)

    def test_shc_step_clips_to_floor_and_ceiling(self):
        x = np.array([0.5, 1e-6, 2.0, 0.3])
        rng = np.random.default_rng(0)
        shc.shc_step(
            x, np.zeros((4, 4)), 0.0, np.ones(1), 1e-3, 0.0, rng, 4e-4, 1.0, np.zeros(4)
        )
        assert np.allclose(x, [0.5, 4e-4, 1.0, 0.3])

    def test_shc_step_matches_full_matrix_product_with_the_same_draws(self, cfg, rng):
        h = cfg["shc"]
        rho = shc.inhibition_matrix(9, h["alpha"], h["beta"], h["nu"])
        x = rng.uniform(0.001, 1.0, 18)
        noise = 1e-6 * np.random.default_rng(7).standard_normal(18)
        expected = shc.shc_step_numpy(x, rho, h["alpha"], 1.3, 1e-3, noise, 4e-4, 1.0)
        shc.shc_step(
            x, rho, h["alpha"], np.array([1.3]), 1e-3, 1e-6, np.random.default_rng(7),
            4e-4, 1.0, np.zeros(18),
        )  # fmt: skip
        assert np.allclose(x, expected, rtol=1e-14, atol=1e-15)

    def test_shc_noise_is_drawn_in_the_order_of_a_steps_by_kernels_array(self):
        # the in-loop draws reproduce rng.standard_normal((n_steps, K)) row by row
        x = np.full(18, 0.5)
        rho = np.zeros((18, 18))
        tmp = np.zeros(18)
        rng = np.random.default_rng(11)
        got = []
        for _ in range(3):
            before = x.copy()
            shc.shc_step(x, rho, 0.0, np.ones(1), 1e-3, 1e-3, rng, -10.0, 10.0, tmp)
            got.append((x - before) / 1e-3)
        expected = np.random.default_rng(11).standard_normal((3, 18))
        assert np.allclose(got, expected, rtol=1e-9)

    def test_shc_forcing_normalises_by_total_activity(self):
        x = np.array([1.0, 1.0, 2.0])
        w = np.array([[4.0, 0.0, 1.0]])
        f = np.zeros(1)
        shc.shc_forcing(x, w, 0.25, f)
        assert f[0] == pytest.approx((4 + 2) / 4 + 0.25)


def _sensors(z_t, n_links=6):
    """The Sensors record of a step with z_T = ``z_t`` (every link touching or none)."""
    touch = np.full(n_links, z_t)
    return Sensors(np.array([z_t]), touch, 0.1 * touch, -0.2 * touch)


def _serpenoid(cfg, tactile=False):
    return serp.pack(cfg, {"tactile": tactile})


class TestSerpenoid:
    def test_serpenoid_reference_and_exact_derivative(self, cfg):
        p = _serpenoid(cfg)._replace(k_p0=0.3, k_i0=0.0)
        st = steering.init_state()
        a, d = p.alpha_ref, p.delta_h

        def at(t, alpha, alpha_d, e, e_d):
            s = serp.State(np.array([alpha]), np.array([alpha_d]))
            ref, ref_d = np.zeros(5), np.zeros(5)
            serp.reference(p, s, st, np.array([e, e_d, 0.0]), t, ref, ref_d)
            return ref, ref_d

        ref, _ = at(0.0, a, 0.0, 0.0, 0.0)
        assert np.allclose(ref, a * np.sin(d * np.arange(5)))  # φ*(0) ≠ 0: no ramp-in
        h = 1e-6  # α̇ = 0.2 and ė = 1 (so φ̇0 = 0.3): the derivative includes both
        r1, _ = at(1.3 - h, a - 0.2 * h, 0.2, 0.1 - h, 1.0)
        r2, _ = at(1.3 + h, a + 0.2 * h, 0.2, 0.1 + h, 1.0)
        _, ref_d = at(1.3, a, 0.2, 0.1, 1.0)
        assert np.allclose((r2 - r1) / (2 * h), ref_d, atol=1e-6)

    def test_pi_steering_uses_integral_and_error_with_plus_signs(self, cfg):
        p = _serpenoid(cfg)
        st = steering.init_state()
        st.integral[0] = 0.5
        s = serp.init_state(p, 5)
        ref, ref_d = np.zeros(5), np.zeros(5)
        serp.reference(p, s, st, np.array([0.2, 0.0, 0.0]), 0.0, ref, ref_d)
        phi0 = p.k_i0 * 0.5 + p.k_p0 * 0.2  # Eq. (4), both terms + (SPEC §3)
        assert ref[0] == pytest.approx(phi0)

    def test_amplitude_admittance_settles_at_alpha_ref_minus_kt_over_kalpha(self, cfg):
        p = _serpenoid(cfg, tactile=True)
        s = serp.init_state(p, 5)
        rng = np.random.default_rng(0)
        z = np.zeros(5)
        for _ in range(20000):
            serp.advance(p, s, _sensors(1.0), 1e-3, z, z, rng)
        assert s.alpha[0] == pytest.approx(p.alpha_ref - p.k_T / p.k_alpha, rel=1e-6)
        for _ in range(20000):
            serp.advance(p, s, _sensors(0.0), 1e-3, z, z, rng)
        assert s.alpha[0] == pytest.approx(p.alpha_ref, rel=1e-6)


class TestSteering:
    def test_heading_error_derivatives_are_backward_differences(self):
        p = steering.SteeringParams(True, 0.36)
        s = steering.init_state()
        theta, thetad = np.full(6, 0.1), np.full(6, 0.5)
        err = np.zeros(3)
        ys = [0.01, 0.02, 0.04]
        psi_ref = [-np.arctan(y / 0.36) for y in ys]
        for y in ys:
            steering.heading_error(p, s, theta, thetad, 0.0, y, 1e-3, err)
        assert err[0] == pytest.approx(psi_ref[2] - 0.1)  # Eq. (3) minus Eq. (2)
        d1 = (psi_ref[2] - psi_ref[1]) / 1e-3
        d0 = (psi_ref[1] - psi_ref[0]) / 1e-3
        assert err[1] == pytest.approx(d1 - 0.5)  # ψ̇ = mean θ̇
        assert err[2] == pytest.approx((d1 - d0) / 1e-3)  # ψ̈ = 0 so far

    def test_heading_error_subtracts_psi_dd_of_the_previous_solve(self):
        # the ψ̈ term of z = [ψ, ψ̇, ψ̈] (Eq. 12): deleting it changes ë by ψ̈
        p = steering.SteeringParams(True, 0.36)
        s = steering.init_state()
        qdd = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 0.0, 0.0])
        steering.advance(s, np.zeros(3), qdd, 6, 1e-3)
        assert s.psi_dd[0] == pytest.approx(3.5)  # mean θ̈, not the CM rows
        err = np.zeros(3)
        steering.heading_error(p, s, np.zeros(6), np.zeros(6), 0.0, 0.0, 1e-3, err)
        assert err[2] == pytest.approx(-3.5)

    def test_steering_off_gives_zero_error_and_keeps_state(self):
        p = steering.SteeringParams(False, 0.36)
        s = steering.init_state()
        err = np.ones(3)
        steering.heading_error(p, s, np.ones(6), np.ones(6), 0.0, 0.3, 1e-3, err)
        assert np.all(err == 0) and s.steps[0] == 0

    def test_integral_accumulates_error(self):
        s = steering.init_state()
        for _ in range(10):
            steering.advance(s, np.array([0.2, 0, 0]), np.zeros(8), 6, 1e-3)
        assert s.integral[0] == pytest.approx(2e-3)


class TestMotor:
    def test_pd_torques_eq5_and_power(self, rng):
        p = motor.MotorParams(50.0, 0.5)
        theta, thetad = rng.normal(size=6), rng.normal(size=6)
        ref, ref_d = rng.normal(size=5), rng.normal(size=5)
        phi, phid, u, power = (np.zeros(5) for _ in range(4))
        total = motor.pd_torques(p, theta, thetad, ref, ref_d, phi, phid, u, power)
        e_phi, e_phid, e_u = motor.pd_torques_numpy(p, theta, thetad, ref, ref_d)
        assert np.allclose(phi, theta[1:] - theta[:-1])  # φ_i = θ_{i+1} − θ_i
        assert np.allclose(u, 50 * (ref - phi) + 0.5 * (ref_d - phid))
        assert np.allclose([phid, u], [e_phid, e_u], rtol=1e-14)
        assert total == pytest.approx(np.sum(np.abs(u * phid)))
        assert np.allclose(power, np.abs(u * phid))


def _family_params(cfg, controller):
    spec = cfg["controllers"][controller]
    kw = {"weights": np.full((5, 4), 4.0)} if "learned" in controller else {}
    return control.FAMILIES[spec["family"]].pack(cfg, spec, **kw)


@pytest.mark.parametrize("controller", ["serpenoid_T", "shc_lu_T", "shc_anguilliform"])
class TestFamilyKernelsMatchTwins:
    """reference, then advance, over random states: compiled kernel vs NumPy twin."""

    def test_reference_and_advance_match_twins(self, cfg, rng, controller):
        p = _family_params(cfg, controller)
        s1 = control.init_state(p, 5)
        for field in s1:
            field[:] = rng.uniform(0.01, 0.5, field.shape)
        s2 = copy.deepcopy(s1)
        st = steering.init_state()
        st.integral[0] = 0.05
        err = rng.normal(0, 0.1, 3)
        ref1, refd1 = rng.normal(size=5), rng.normal(size=5)
        ref2, refd2 = ref1.copy(), refd1.copy()
        module = control.family_of(p)
        module.reference(p, s1, st, err, 0.7, ref1, refd1)
        control.twin(p, "reference")(p, s2, st, err, 0.7, ref2, refd2)
        module.advance(
            p, s1, _sensors(1.0), 1e-3, ref1, refd1, np.random.default_rng(3)
        )
        control.twin(p, "advance")(
            p, s2, _sensors(1.0), 1e-3, ref2, refd2, np.random.default_rng(3)
        )
        names = list(s1._fields) + ["ref", "ref_d"]
        got, expected = list(s1) + [ref1, refd1], list(s2) + [ref2, refd2]
        for name, a, b in zip(names, got, expected, strict=True):
            if name != "tmp":  # the compiled kernel's scratch
                assert np.allclose(a, b, rtol=1e-12, atol=1e-15), name


TOY_RUN = """
import copy, json, sys
import numpy as np
import toy_family
from shcsnake import control
from shcsnake.contact import Sensors
from shcsnake.config import load_config
from shcsnake.sim import simulate

control.register("toy", toy_family)  # the one registration
cfg = copy.deepcopy(load_config())
cfg["controllers"]["toy"] = {"family": "toy", "tactile": False, "amplitude": 0.3,
                             "omega": 2.0}
run = simulate(cfg, "toy", 8.0, steering=False)
print(json.dumps({"status": run.status, "f_1": sorted(set(run.series["f_1"])),
                  **{k: run.summary[k] for k in ("joint_phase_offset_deg",
                                                 "joint_amplitude_deg")}}))
"""


class TestRegistry:
    def test_toy_family_needs_one_module_and_one_registration(self, tmp_path):
        # in a fresh process with its own numba cache: the loop specialised for the
        # toy type must not enter the project's cache index (other processes could
        # not unpickle it without tests/ on their path)
        env = {
            **os.environ,
            "NUMBA_CACHE_DIR": str(seeded_numba_cache(tmp_path)),
            "PYTHONPATH": os.pathsep.join(
                [str(Path(__file__).parent), os.environ.get("PYTHONPATH", "")]
            ),
        }
        out = subprocess.run(
            [sys.executable, "-c", TOY_RUN], env=env, capture_output=True, text=True,
            check=True,
        )  # fmt: skip
        s = json.loads(out.stdout.strip().splitlines()[-1])
        assert s["status"] == "ok"
        # a standing wave: the joints move in phase, with the commanded amplitude
        assert np.all(np.abs(s["joint_phase_offset_deg"]) < 10)  # serpenoid: 40°
        assert np.allclose(s["joint_amplitude_deg"], np.degrees(0.3), rtol=0.15)
        assert s["f_1"] == [1.0]  # its own observe() is what the recorder logs

    def test_register_rejects_incomplete_module(self):
        class Incomplete:
            Params = tuple

        with pytest.raises(TypeError, match="lacks"):
            control.register("broken", Incomplete)

    def test_unknown_params_type_is_not_a_family(self):
        with pytest.raises(TypeError, match="not a registered family"):
            control.family_of((1.0, 2.0))
