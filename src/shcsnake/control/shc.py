"""Stable heteroclinic channel (SHC) movement primitives.

Eq. (8)/(18)  τ dx = x ⊙ (1 + k_T z_T)(α − xρ) dt + η dW, clipped to [x_min, x_max]
Eq. (9)–(10)  ρ block-diagonal, two independent cycles of K/2 kernels
Eq. (11)      φ̈* = α_φ (β_φ (φ_goal − φ*) − φ̇*) + f(x)
Eq. (12)      f(x) = x (wᵀ + P(z_ref − z)) / Σx
Eq. (13)–(14) w = [w^s, −w^s], w^s circulant in λ_1…λ_4
Eq. (15),(17) anguilliform: w^a_ij = w_ij g(i, n), g(i, n) = (n − i)/(n + 1)

Read literally (SPEC §3), ρ^s_ij = 0 for i = j ⊕ 1 so kernel j+1 does not inhibit kernel j:
kernels fire in descending index order, joint i+1 leads joint i by 360°/(K/2) = 40°.
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np
from numpy.typing import NDArray

__all__ = [
    "anguilliform_scale",
    "inhibition_matrix",
    "lu_lambda",
    "shc_forcing",
    "shc_step",
    "weight_matrix",
]


def inhibition_matrix(
    k_half: int, alpha: float, beta: float, nu: float
) -> NDArray[np.float64]:
    """ρ (K×K) of Eqs. (9)–(10) for uniform α, β, ν: two identical diagonal blocks.

    ρ^s_ii = α/β; ρ^s_ij = (α − α/ν)/β for i = j ⊕ 1 (i.e. i = j + 1 mod K/2);
    ρ^s_ij = 2α/β otherwise.
    """
    rs = np.full((k_half, k_half), 2.0 * alpha / beta)
    idx = np.arange(k_half)
    rs[(idx + 1) % k_half, idx] = (alpha - alpha / nu) / beta
    rs[idx, idx] = alpha / beta
    rho = np.zeros((2 * k_half, 2 * k_half))
    rho[:k_half, :k_half] = rs
    rho[k_half:, k_half:] = rs
    return rho


def weight_matrix(lam: NDArray[np.float64], k_half: int = 9) -> NDArray[np.float64]:
    """w = [w^s, −w^s] (Eqs. 13–14) from λ (n_joints × 4, columns λ_1…λ_4).

    Row i of w^s has λ1 at column i−1, λ3 at i, λ4 at i+1, λ2 at i+2 (mod K/2).
    """
    lam = np.asarray(lam, dtype=float)
    if lam.ndim != 2 or lam.shape[1] != 4:
        raise ValueError(f"lam must have shape (n_joints, 4), got {lam.shape}")
    nj = lam.shape[0]
    ws = np.zeros((nj, k_half))
    for i in range(nj):
        ws[i, (i - 1) % k_half] += lam[i, 0]
        ws[i, (i + 2) % k_half] += lam[i, 1]
        ws[i, i % k_half] += lam[i, 2]
        ws[i, (i + 1) % k_half] += lam[i, 3]
    return np.ascontiguousarray(np.hstack([ws, -ws]))


def lu_lambda(cfg: dict[str, Any]) -> NDArray[np.float64]:
    """λ of the lateral-undulation SHC: the config's [λ1, λ2, λ3, λ4] for every joint."""
    n_joints = len(cfg["robot"]["half_length"]) - 1
    return np.tile(np.asarray(cfg["shc"]["lambda"], dtype=float), (n_joints, 1))


def anguilliform_scale(n_links: int) -> NDArray[np.float64]:
    """g(i, n) = (n − i)/(n + 1) for joints i = 1…n−1 (Eq. 15)."""
    i = np.arange(1, n_links)
    return (n_links - i) / (n_links + 1.0)


@numba.njit(cache=True)
def shc_step(x, rho, alpha, rate, dt_over_tau, noise, x_min, x_max, tmp):
    """One Euler–Maruyama step of Eq. (18), in place. ``noise`` = η√dt 𝒩(0,1) per kernel.

    rate = 1 + k_T z_T. ``tmp`` (K,) is scratch for xρ. ρ is block-diagonal (Eq. 10):
    only its two K/2 × K/2 diagonal blocks are read.
    """
    k = x.size
    half = k // 2
    for b in range(2):
        lo = b * half
        for j in range(lo, lo + half):
            acc = 0.0
            for i in range(lo, lo + half):
                acc += x[i] * rho[i, j]
            tmp[j] = acc
    for j in range(k):
        xn = x[j] + x[j] * rate * (alpha - tmp[j]) * dt_over_tau + noise[j]
        if xn < x_min:
            xn = x_min
        elif xn > x_max:
            xn = x_max
        x[j] = xn


@numba.njit(cache=True)
def shc_forcing(x, w, steer, f):
    """Eq. (12): f_j = Σ_k x_k w_jk / Σ_k x_k + steer (every row of P is the same)."""
    total = 0.0
    for k in range(x.size):
        total += x[k]
    for j in range(f.size):
        acc = 0.0
        for k in range(x.size):
            acc += x[k] * w[j, k]
        f[j] = acc / total + steer
