"""Controllers: SHC matrices and dynamics, serpenoid reference and amplitude admittance."""

from __future__ import annotations

import numpy as np
import pytest

from shcsnake.control import serpenoid as serp
from shcsnake.control import shc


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


def _shc_period(rate, cfg, t_end=30.0, dt=1e-3):
    h = cfg["shc"]
    rho = shc.inhibition_matrix(9, h["alpha"], h["beta"], h["nu"])
    x = np.clip(np.array(h["x0"], float), h["x_min"], 1.0)
    tmp = np.zeros(18)
    zero = np.zeros(18)
    n = int(t_end / dt)
    win = np.empty(n, int)
    for k in range(n):
        shc.shc_step(x, rho, h["alpha"], rate, dt, zero, h["x_min"], 1.0, tmp)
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
        rho = np.zeros((4, 4))
        shc.shc_step(x, rho, 0.0, 1.0, 1e-3, np.zeros(4), 4e-4, 1.0, np.zeros(4))
        assert np.allclose(x, [0.5, 4e-4, 1.0, 0.3])

    def test_shc_step_matches_full_matrix_product(self, cfg, rng):
        h = cfg["shc"]
        rho = shc.inhibition_matrix(9, h["alpha"], h["beta"], h["nu"])
        x = rng.uniform(0.001, 1.0, 18)
        noise = rng.normal(0, 1e-6, 18)
        expected = np.clip(
            x + x * 1.3 * (h["alpha"] - x @ rho) * 1e-3 + noise, 4e-4, 1.0
        )
        shc.shc_step(x, rho, h["alpha"], 1.3, 1e-3, noise, 4e-4, 1.0, np.zeros(18))
        assert np.allclose(x, expected, rtol=1e-14, atol=1e-15)

    def test_shc_forcing_normalises_by_total_activity(self):
        x = np.array([1.0, 1.0, 2.0])
        w = np.array([[4.0, 0.0, 1.0]])
        f = np.zeros(1)
        shc.shc_forcing(x, w, 0.25, f)
        assert f[0] == pytest.approx((4 + 2) / 4 + 0.25)


class TestSerpenoid:
    def test_serpenoid_reference_and_exact_derivative(self):
        ref, ref_d = np.zeros(5), np.zeros(5)
        a, w, d = np.pi / 6, 5 * np.pi / 9, 2 * np.pi / 9
        serp.serpenoid_reference(0.0, a, 0.0, w, d, 0.0, 0.0, ref, ref_d)
        assert np.allclose(ref, a * np.sin(d * np.arange(5)))  # φ*(0) ≠ 0: no ramp-in
        h = 1e-6
        r1, r2, dummy = np.zeros(5), np.zeros(5), np.zeros(5)
        serp.serpenoid_reference(
            1.3 - h, a - 0.2 * h, 0.2, w, d, 0.1 - 0.3 * h, 0.3, r1, dummy
        )
        serp.serpenoid_reference(
            1.3 + h, a + 0.2 * h, 0.2, w, d, 0.1 + 0.3 * h, 0.3, r2, dummy
        )
        serp.serpenoid_reference(1.3, a, 0.2, w, d, 0.1, 0.3, ref, ref_d)
        assert np.allclose((r2 - r1) / (2 * h), ref_d, atol=1e-6)

    def test_amplitude_admittance_settles_at_alpha_ref_minus_kt_over_kalpha(self, cfg):
        t = cfg["serpenoid"]["tactile"]
        a0 = cfg["serpenoid"]["alpha_h"]
        state = np.array([a0, 0.0])
        for _ in range(20000):
            serp.amplitude_step(
                state, a0, t["c_alpha"], t["k_alpha"], t["k_T"], 1.0, 1e-3
            )
        assert state[0] == pytest.approx(a0 - t["k_T"] / t["k_alpha"], rel=1e-6)
        for _ in range(20000):
            serp.amplitude_step(
                state, a0, t["c_alpha"], t["k_alpha"], t["k_T"], 0.0, 1e-3
            )
        assert state[0] == pytest.approx(a0, rel=1e-6)
