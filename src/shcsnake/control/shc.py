"""Stable heteroclinic channel (SHC) movement primitives.

Eq. (8)/(18)  τ dx = x ⊙ (1 + k_T z_T)(α − xρ) dt + η dW, clipped to [x_min, x_max]
Eq. (9)–(10)  ρ block-diagonal, two independent cycles of K/2 kernels
Eq. (11)      φ̈* = α_φ (β_φ (φ_goal − φ*) − φ̇*) + f(x)
Eq. (12)      f(x) = x (wᵀ + P(z_ref − z)) / Σx
Eq. (13)–(14) w = [w^s, −w^s], w^s circulant in λ_1…λ_4
Eq. (15),(17) anguilliform: w^a_ij = w_ij g(i, n), g(i, n) = (n − i)/(n + 1)

Eq. (18) per kernel (``tactile: joint``, beyond the paper, §2.2.5's future work): kernel
k progresses at rate 1 + k_T z_k, z_k = 1 when a link next to a joint whose forcing row
reads kernel k touched a wall (:mod:`shcsnake.control.tactile`, which gives the design
and the alternatives considered). With every link or no link in contact it is Eq. (18).

Read literally (SPEC §3), ρ^s_ij = 0 for i = j ⊕ 1 so kernel j+1 does not inhibit kernel j:
kernels fire in descending index order, joint i+1 leads joint i by 360°/(K/2) = 40°.

A controller family (see :mod:`shcsnake.control`): :class:`Params`, :class:`State`,
:func:`pack`, and the compiled kernels :func:`reference` (Eqs. 11–12, before the plant
step), :func:`advance` (Eqs. 11 and 18, after it) and :func:`observe`. The SHC noise
η√dt 𝒩(0, 1) is drawn inside the loop from the run's seeded ``numpy.random.Generator``,
kernel by kernel, in the order ``rng.standard_normal((n_steps, K))`` would fill it.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numba
import numpy as np
from numpy.typing import NDArray

from shcsnake._jit import kernel
from shcsnake.control import tactile

__all__ = [
    "N_KERNELS",
    "Params",
    "State",
    "advance",
    "anguilliform_scale",
    "controller_lambda",
    "inhibition_matrix",
    "init_state",
    "kernel_reach",
    "lu_lambda",
    "observe",
    "pack",
    "reference",
    "shc_forcing",
    "shc_step",
    "weight_matrix",
]

#: K, the number of kernels: two cycles of 9 (§2.2.3.1).
N_KERNELS = 18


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


def controller_lambda(
    cfg: dict[str, Any],
    spec: dict[str, Any],
    weights: NDArray[np.float64] | None = None,
) -> NDArray[np.float64]:
    """λ (n_joints × 4) of an SHC controller: LU, anguilliform (Eq. 17) or learned.

    ``weights`` overrides the controller's own λ (learning evaluates trial weights this
    way) and is required for the learned controllers, whose λ are data
    (:mod:`shcsnake.learn` writes them; the experiment layer reads and passes them).
    """
    n_joints = len(cfg["robot"]["half_length"]) - 1
    kind = spec.get("weights", "lateral_undulation")
    if weights is not None:
        lam = np.asarray(weights, dtype=float)
        if lam.shape != (n_joints, 4) or not np.all(np.isfinite(lam)):
            raise ValueError(
                f"weights must be a finite {(n_joints, 4)} array, got {lam.shape}"
            )
        return lam
    if kind == "learned":
        raise ValueError(
            "a learned controller needs its weights: pass weights= (the λ array of "
            "the learning stage's weights file, shcsnake.layout.WEIGHTS, read with "
            "shcsnake.weights.read_weights)"
        )
    lam = lu_lambda(cfg)
    if kind == "anguilliform":
        lam = lam * anguilliform_scale(n_joints + 1)[:, None]
    return lam


def kernel_reach(n_joints: int, k_half: int = N_KERNELS // 2) -> NDArray[np.bool_]:
    """K × n_joints: kernel k serves joint j when row j of w reads it (Eq. 13's pattern,
    columns j−1 … j+2 of each cycle, whatever the λ)."""
    return (weight_matrix(np.ones((n_joints, 4)), k_half) != 0).T


# ------------------------------------------------------------------- the family


class Params(NamedTuple):
    """Eqs. (8)–(14), (18) and the steering PID of Eq. (12); k_T = 0 without sensing.

    ``reach`` (R × n_links, :mod:`shcsnake.control.tactile`): which links' contact
    speeds up which kernels; R = 1 (every kernel, z_T: the paper) or R = K (per kernel).
    """

    alpha: float  # growth rate α (uniform)
    dt_over_tau: float  # dt / τ
    x_min: float  # kernel floor
    x_max: float  # kernel ceiling
    noise_scale: float  # η √dt / τ
    alpha_phi: float  # Eq. (11)
    beta_phi: float
    phi_goal: float
    k_T: float  # tactile gain, Eq. (18)
    gains: tuple[float, float, float]  # every row of P, Eq. (12)
    w: NDArray[np.float64]  # (n_joints, K) weight matrix, Eq. (14)
    rho: NDArray[np.float64]  # (K, K) block-diagonal inhibition matrix, Eq. (10)
    x0: NDArray[np.float64]  # (K,) initial kernel activity, clipped to the bounds
    reach: NDArray[np.float64]  # (R, n_links) tactile reach, R = 1 or K


class State(NamedTuple):
    """Kernel activity, its scratch, the forcing term, the reference acceleration and
    the kernels' rates of the step (1 + k_T z, Eq. 18; one for all kernels or one each)."""

    x: NDArray[np.float64]  # (K,) kernel activity
    tmp: NDArray[np.float64]  # (K,) scratch for xρ
    f: NDArray[np.float64]  # (n_joints,) forcing term f(x), Eq. (12)
    ref_dd: NDArray[np.float64]  # (n_joints,) φ̈*, Eq. (11)
    rate: NDArray[np.float64]  # (R,) 1 + k_T z_r, Eq. (18)


def pack(
    cfg: dict[str, Any],
    spec: dict[str, Any],
    *,
    weights: NDArray[np.float64] | None = None,
    rho: NDArray[np.float64] | None = None,
    **_: Any,
) -> Params:
    """Parameters of the SHC controller ``spec`` (a ``cfg['controllers']`` entry).

    ``weights`` : λ overriding the controller's own (required for learned controllers);
    ``rho`` : (K × K) inhibition matrix overriding Eqs. (9)–(10).
    """
    h = cfg["shc"]
    dt = cfg["sim"]["dt"]
    lam = controller_lambda(cfg, spec, weights)
    w = weight_matrix(lam)
    if rho is None:
        rho = inhibition_matrix(N_KERNELS // 2, h["alpha"], h["beta"], h["nu"])
    rho = np.ascontiguousarray(rho, dtype=float)
    if rho.shape != (N_KERNELS, N_KERNELS):
        raise ValueError(f"rho must be {N_KERNELS}x{N_KERNELS}, got {rho.shape}")
    half = N_KERNELS // 2
    if np.any(rho[:half, half:]) or np.any(rho[half:, :half]):
        raise ValueError("rho must be block-diagonal (Eq. 10: two independent cycles)")
    g0, g1, g2 = (float(g) for g in h["steering"]["gains"])
    return Params(
        alpha=float(h["alpha"]),
        dt_over_tau=float(dt / h["tau"]),
        x_min=float(h["x_min"]),
        x_max=float(h["x_max"]),
        noise_scale=float(h["eta"] * np.sqrt(dt) / h["tau"]),
        alpha_phi=float(h["alpha_phi"]),
        beta_phi=float(h["beta_phi"]),
        phi_goal=float(h["phi_goal"]),
        k_T=float(h["tactile"]["k_T"]) if spec["tactile"] else 0.0,
        gains=(g0, g1, g2),
        w=np.ascontiguousarray(w),
        rho=rho,
        x0=np.clip(np.asarray(h["x0"], dtype=float), h["x_min"], h["x_max"]),
        reach=tactile.reach(spec, lam.shape[0] + 1, kernel_reach(lam.shape[0])),
    )


@numba.njit(cache=True)
def init_state(p, n_joints):
    """x(0) from Table 2 (clipped); the movement primitive starts at rest."""
    k = p.x0.size
    return State(
        p.x0.copy(), np.zeros(k), np.zeros(n_joints), np.zeros(n_joints),
        np.ones(p.reach.shape[0]),
    )  # fmt: skip


@kernel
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


@kernel
def shc_step(x, rho, alpha, rate, dt_over_tau, noise_scale, rng, x_min, x_max, tmp):
    """One Euler–Maruyama step of Eq. (18), in place; ``rate`` (R,) = 1 + k_T z, one
    value for every kernel (R = 1, the paper's z_T) or one per kernel (R = K).

    The noise η√dt 𝒩(0, 1) is ``noise_scale * rng.standard_normal()``, drawn kernel by
    kernel. ``tmp`` (K,) is scratch for xρ. ρ is block-diagonal (Eq. 10): only its two
    K/2 × K/2 diagonal blocks are read.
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
    per_kernel = rate.size > 1
    for j in range(k):
        noise = noise_scale * rng.standard_normal()
        r = rate[j] if per_kernel else rate[0]
        xn = x[j] + x[j] * r * (alpha - tmp[j]) * dt_over_tau + noise
        if xn < x_min:
            xn = x_min
        elif xn > x_max:
            xn = x_max
        x[j] = xn


@kernel
def reference(p, s, steer, err, t, ref, ref_d):
    """Eqs. (12) and (11): f(x) with the steering term, then φ̈*; ref, ref_d are kept.

    ref and ref_d are the movement primitive's own state (φ*, φ̇*), integrated by
    :func:`advance`; the steering term P(z_ref − z) = 0.8e + 0.4ė + 0.133ë.
    """
    g0, g1, g2 = p.gains
    s_term = g0 * err[0] + g1 * err[1] + g2 * err[2]
    shc_forcing(s.x, p.w, s_term, s.f)
    for i in range(ref.size):
        s.ref_dd[i] = (
            p.alpha_phi * (p.beta_phi * (p.phi_goal - ref[i]) - ref_d[i]) + s.f[i]
        )


@kernel
def advance(p, s, sensors, dt, ref, ref_d, rng):
    """Explicit Euler on the movement primitive (Eq. 11), then the kernels (Eq. 18);
    the tactile rates read the per-link ``touch`` of ``sensors``
    (:class:`shcsnake.contact.Sensors`) through ``p.reach`` (one row of ones: z_T)."""
    for i in range(ref.size):
        ref[i] += dt * ref_d[i]
        ref_d[i] += dt * s.ref_dd[i]
    for r in range(s.rate.size):
        s.rate[r] = 1.0 + p.k_T * tactile.touched(p.reach, r, sensors.touch)
    shc_step(
        s.x, p.rho, p.alpha, s.rate, p.dt_over_tau, p.noise_scale, rng, p.x_min,
        p.x_max, s.tmp,
    )  # fmt: skip


@kernel
def observe(p, s, x_out, f_out):
    """Logged: the kernel activity x and the forcing term f(x)."""
    for k in range(x_out.size):
        x_out[k] = s.x[k]
    for j in range(f_out.size):
        f_out[j] = s.f[j]


# --------------------------------------------------------------------------- NumPy
# (``observe`` and ``init_state`` are trivial: their twins are ``.py_func``.)


def shc_forcing_numpy(x, w, steer) -> NDArray[np.float64]:
    """Reference of :func:`shc_forcing`: f = x wᵀ / Σx + steer."""
    return np.asarray(w) @ np.asarray(x) / np.sum(x) + steer


def shc_step_numpy(x, rho, alpha, rate, dt_over_tau, noise, x_min, x_max):
    """Reference of :func:`shc_step` with the full ρ: x + x⊙rate(α − xρ)dt/τ + noise
    (``rate`` a scalar, (1,) or (K,))."""
    x = np.asarray(x, dtype=float)
    return np.clip(x + x * rate * (alpha - x @ rho) * dt_over_tau + noise, x_min, x_max)


def reference_numpy(p, s, steer, err, t, ref, ref_d) -> None:
    """Reference of :func:`reference`."""
    s_term = float(np.dot(p.gains, err))
    s.f[:] = shc_forcing_numpy(s.x, p.w, s_term)
    s.ref_dd[:] = p.alpha_phi * (p.beta_phi * (p.phi_goal - ref) - ref_d) + s.f


def advance_numpy(p, s, sensors, dt, ref, ref_d, rng) -> None:
    """Reference of :func:`advance`; draws the K noise values with one call."""
    ref += dt * ref_d
    ref_d += dt * s.ref_dd
    noise = p.noise_scale * rng.standard_normal(s.x.size)
    s.rate[:] = 1.0 + p.k_T * tactile.touched_numpy(p.reach, sensors.touch)
    s.x[:] = shc_step_numpy(
        s.x,
        p.rho,
        p.alpha,
        s.rate,
        p.dt_over_tau,
        noise,
        p.x_min,
        p.x_max,
    )
