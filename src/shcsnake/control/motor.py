"""Joint motors: PD control of the relative joint angles (Eq. 5), shared by all controllers.

    u_i = k_p (φ*_i − φ_i) + k_d (φ̇*_i − φ̇_i),   φ_i = θ_{i+1} − θ_i

and the actuator power P = Σ_i |u_i φ̇_i| of §2.3.1 (the integrand of Eq. 20).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from shcsnake._jit import kernel

__all__ = ["MotorParams", "pack", "pd_torques", "pd_torques_numpy"]


class MotorParams(NamedTuple):
    """PD gains of Eq. (5)."""

    k_p: float  # N m / rad
    k_d: float  # N m s / rad


def pack(cfg: dict[str, Any]) -> MotorParams:
    return MotorParams(float(cfg["motor"]["k_p"]), float(cfg["motor"]["k_d"]))


@kernel
def pd_torques(p, theta, thetad, ref, ref_d, phi, phid, u, power):
    """Eq. (5): joint angles, rates and torques; returns Σ_i |u_i φ̇_i| (W).

    Writes phi, phid, u (n−1,) and power (n−1,), each joint's |u_i φ̇_i|.
    """
    total = 0.0
    for i in range(u.size):
        phi[i] = theta[i + 1] - theta[i]
        phid[i] = thetad[i + 1] - thetad[i]
        u[i] = p.k_p * (ref[i] - phi[i]) + p.k_d * (ref_d[i] - phid[i])
        power[i] = np.abs(u[i] * phid[i])
        total += power[i]
    return total


def pd_torques_numpy(
    p: MotorParams,
    theta: NDArray[np.float64],
    thetad: NDArray[np.float64],
    ref: NDArray[np.float64],
    ref_d: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Reference of :func:`pd_torques`: (phi, phid, u) with φ = Dθ."""
    phi = np.diff(theta)
    phid = np.diff(thetad)
    return phi, phid, p.k_p * (ref - phi) + p.k_d * (ref_d - phid)
