"""Serpenoid controller with PI steering and tactile amplitude admittance.

Eq. (1)  φ*_i = α_h sin(ω_h t + δ_h (i−1)) + φ_0
Eq. (4)  φ_0 = k_I ∫ e dt + k_p0 e   (both terms +, SPEC §3), e = ψ_ref − ψ
Eq. (7)  α̈_h + c_α α̇_h + k_α (α_h − α_ref) = −k_T z_T
φ̇* is the exact time derivative of Eq. (1), including α̇_h and φ̇_0.

Per joint (``tactile: joint``, beyond the paper: the per-joint form of Travers et al.'s
shape compliance, Eq. 6, where each joint senses its own external torque): joint i
keeps its own amplitude α_h,i, Eq. (7) with z_i = 1 when link i or i+1 touched a wall,
and Eq. (1) reads α_h,i (:mod:`shcsnake.control.tactile` gives the design and the
alternatives considered). With every link or no link in contact every α_h,i is the α_h
of Eq. (7).

A controller family (see :mod:`shcsnake.control`): :class:`Params`, :class:`State`,
:func:`pack`, and the compiled kernels :func:`reference` (before the plant step),
:func:`advance` (after it) and :func:`observe` (what the recorder logs), each with a
NumPy twin.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numba
import numpy as np
from numpy.typing import NDArray

from shcsnake._jit import kernel
from shcsnake.control import tactile

__all__ = [
    "Params",
    "State",
    "advance",
    "advance_numpy",
    "init_state",
    "observe",
    "pack",
    "reference",
    "reference_numpy",
]


class Params(NamedTuple):
    """Eqs. (1), (4) and (7); k_T = 0 for the controller without tactile sensing.

    ``reach`` (R × n_links, :mod:`shcsnake.control.tactile`): which links' contact
    drives which amplitude; R = 1 (one α_h from z_T: the paper) or R = n_joints.
    """

    alpha_ref: float  # α_ref = α_h(0) (rad)
    omega_h: float  # rad/s
    delta_h: float  # phase offset between joints (rad)
    k_p0: float  # steering proportional gain, Eq. (4)
    k_i0: float  # steering integral gain, Eq. (4)
    c_alpha: float  # amplitude damping, Eq. (7)
    k_alpha: float  # amplitude stiffness, Eq. (7)
    k_T: float  # tactile gain, Eq. (7)
    reach: NDArray[np.float64]  # (R, n_links) tactile reach, R = 1 or n_joints


class State(NamedTuple):
    """Amplitude admittance state of Eq. (7); each field an (R,) float64 array: one
    amplitude for every joint (R = 1) or one per joint (``reach`` of :class:`Params`)."""

    alpha: NDArray[np.float64]  # α_h (rad)
    alpha_d: NDArray[np.float64]  # α̇_h (rad/s)


def pack(cfg: dict[str, Any], spec: dict[str, Any], **_: Any) -> Params:
    """Parameters of the serpenoid controller ``spec`` (a ``cfg['controllers']`` entry)."""
    s = cfg["serpenoid"]
    return Params(
        alpha_ref=float(s["alpha_h"]),
        omega_h=float(s["omega_h"]),
        delta_h=float(s["delta_h"]),
        k_p0=float(s["steering"]["k_p"]),
        k_i0=float(s["steering"]["k_i"]),
        c_alpha=float(s["tactile"]["c_alpha"]),
        k_alpha=float(s["tactile"]["k_alpha"]),
        k_T=float(s["tactile"]["k_T"]) if spec["tactile"] else 0.0,
        reach=tactile.reach(spec, len(cfg["robot"]["half_length"])),
    )


@numba.njit(cache=True)
def init_state(p, n_joints):
    """α_h(0) = α_ref, α̇_h(0) = 0 (each amplitude)."""
    n = p.reach.shape[0]
    return State(np.full(n, p.alpha_ref), np.zeros(n))


@kernel
def reference(p, s, steer, err, t, ref, ref_d):
    """Eq. (1) with φ_0 from Eq. (4), and its exact time derivative (writes ref, ref_d)."""
    phi0 = p.k_i0 * steer.integral[0] + p.k_p0 * err[0]  # Eq. (4)
    phi0_d = p.k_i0 * err[0] + p.k_p0 * err[1]
    per_joint = s.alpha.size > 1
    for i in range(ref.size):
        a = i if per_joint else 0
        alpha = s.alpha[a]
        alpha_d = s.alpha_d[a]
        arg = p.omega_h * t + p.delta_h * i
        sn = np.sin(arg)
        ref[i] = alpha * sn + phi0  # Eq. (1)
        ref_d[i] = alpha_d * sn + alpha * p.omega_h * np.cos(arg) + phi0_d


@kernel
def advance(p, s, sensors, dt, ref, ref_d, rng):
    """One semi-implicit Euler step of the amplitude admittance, Eq. (7), for each
    amplitude; z reads the per-link ``touch`` of ``sensors`` through ``p.reach``."""
    for a in range(s.alpha.size):
        z = tactile.touched(p.reach, a, sensors.touch)
        acc = (
            -p.c_alpha * s.alpha_d[a]
            - p.k_alpha * (s.alpha[a] - p.alpha_ref)
            - p.k_T * z
        )
        s.alpha_d[a] += dt * acc
        s.alpha[a] += dt * s.alpha_d[a]


@kernel
def observe(p, s, x_out, f_out):
    """The serpenoid has no kernels and no forcing term: both are logged as 0."""
    x_out[:] = 0.0
    f_out[:] = 0.0


# --------------------------------------------------------------------------- NumPy
# (``observe`` and ``init_state`` hold no law: the reference loop runs their
# ``.py_func``.)


def reference_numpy(p, s, steer, err, t, ref, ref_d) -> None:
    """Reference of :func:`reference` (vectorised over joints)."""
    phi0 = p.k_i0 * steer.integral[0] + p.k_p0 * err[0]
    phi0_d = p.k_i0 * err[0] + p.k_p0 * err[1]
    arg = p.omega_h * t + p.delta_h * np.arange(ref.size)
    alpha, alpha_d = s.alpha, s.alpha_d  # (1,) broadcasts over the joints
    ref[:] = alpha * np.sin(arg) + phi0
    ref_d[:] = alpha_d * np.sin(arg) + alpha * p.omega_h * np.cos(arg) + phi0_d


def advance_numpy(p, s, sensors, dt, ref, ref_d, rng) -> None:
    """Reference of :func:`advance`: Eq. (7) as the first-order system
    (α, α̇)' = (α̇, −c_α α̇ − k_α (α − α_ref) − k_T z), one semi-implicit Euler step
    (the new α̇ moves α), every amplitude at once (z: its tactile signal, z_T for the
    paper's one amplitude)."""
    alpha, alpha_d = s.alpha.copy(), s.alpha_d.copy()
    z = tactile.touched_numpy(p.reach, sensors.touch)
    alpha_dd = -p.c_alpha * alpha_d - p.k_alpha * (alpha - p.alpha_ref) - p.k_T * z
    alpha_d = alpha_d + dt * alpha_dd
    s.alpha_d[:] = alpha_d
    s.alpha[:] = alpha + dt * alpha_d
