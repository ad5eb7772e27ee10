"""Serpenoid controller with PI steering and tactile amplitude admittance.

Eq. (1)  φ*_i = α_h sin(ω_h t + δ_h (i−1)) + φ_0
Eq. (4)  φ_0 = k_I ∫ e dt + k_p0 e   (both terms +, SPEC §3), e = ψ_ref − ψ
Eq. (7)  α̈_h + c_α α̇_h + k_α (α_h − α_ref) = −k_T z_T
φ̇* is the exact time derivative of Eq. (1), including α̇_h and φ̇_0.
"""

from __future__ import annotations

import numba
import numpy as np

# layout of the serpenoid state vector
A_ALPHA = 0  # α_h (rad)
A_ALPHA_D = 1  # α̇_h (rad/s)
STATE_SIZE = 2


@numba.njit(cache=True)
def serpenoid_reference(t, alpha, alpha_d, omega, delta, phi0, phi0_d, ref, ref_d):
    """Eq. (1) and its time derivative for every joint (writes ref, ref_d)."""
    for i in range(ref.size):
        arg = omega * t + delta * i
        sn = np.sin(arg)
        ref[i] = alpha * sn + phi0
        ref_d[i] = alpha_d * sn + alpha * omega * np.cos(arg) + phi0_d


@numba.njit(cache=True)
def amplitude_step(state, alpha_ref, c_alpha, k_alpha, k_t, z_t, dt):
    """One semi-implicit Euler step of the amplitude admittance, Eq. (7)."""
    acc = (
        -c_alpha * state[A_ALPHA_D] - k_alpha * (state[A_ALPHA] - alpha_ref) - k_t * z_t
    )
    state[A_ALPHA_D] += dt * acc
    state[A_ALPHA] += dt * state[A_ALPHA_D]
