"""Robot model: link geometry and mass properties (paper §2.3.1, Table 3; SPEC §1–2).

Links are numbered tail (1) to head (6); joint i joins links i and i+1 and
φ_i = θ_{i+1} − θ_i. At θ = 0 the robot lies along +x with the head at the +x end.
Generalised coordinates are q = [θ_1 … θ_n, p_x, p_y], with p the mass-weighted centre
of mass. Link centres follow from q through the constant matrix ``KL`` (SPEC §2):

    X = KL cos θ + e p_x,   Y = KL sin θ + e p_y,
    KL = (I − e mᵀ/m_t) Dᵀ (D Dᵀ)⁻¹ A L,

with D the (n−1)×n difference matrix (φ = Dθ), A the (n−1)×n sum matrix and
L = diag(l). D X = A L cos θ is the joint constraint r_{i+1} − r_i = l_i t_i + l_{i+1} t_{i+1}
and mᵀX = m_t p_x fixes p as the true centre of mass.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from shcsnake._fixed import fixed_matmul, fixed_solve, fixed_sum

__all__ = ["Robot", "difference_matrix", "kl_matrix", "link_centres", "link_endpoints"]


def difference_matrix(n: int) -> NDArray[np.float64]:
    """D, (n−1)×n, with (Dθ)_i = θ_{i+1} − θ_i = φ_i."""
    d = np.zeros((n - 1, n))
    idx = np.arange(n - 1)
    d[idx, idx] = -1.0
    d[idx, idx + 1] = 1.0
    return d


def kl_matrix(
    half_length: NDArray[np.float64], mass: NDArray[np.float64]
) -> NDArray[np.float64]:
    """The constant n×n matrix KL mapping (cos θ, sin θ) to link-centre offsets from the CM."""
    l = np.asarray(half_length, dtype=float)
    m = np.asarray(mass, dtype=float)
    n = l.size
    d = difference_matrix(n)
    a = np.abs(d)
    e = np.ones(n)
    # KL = (I − e mᵀ/m_t) Dᵀ (D Dᵀ)⁻¹ A L (SPEC §2), in fixed-order arithmetic (_fixed)
    centre = np.eye(n) - np.outer(e, m) / fixed_sum(m)
    k = fixed_matmul(fixed_matmul(centre, d.T), fixed_solve(fixed_matmul(d, d.T), a))
    return np.ascontiguousarray(k * l[None, :])


@dataclass(frozen=True)
class Robot:
    """Link geometry and inertia. Arrays are (n,), tail first.

    Attributes
    ----------
    half_length : l_i (m); mass : m_i (kg); inertia : J_i = m_i l_i² / 3 (kg m²);
    e1, e2 : major and minor radii of the elliptic cross-section (m).
    """

    half_length: NDArray[np.float64]
    mass: NDArray[np.float64]
    e1: float
    e2: float

    @classmethod
    def from_config(cls, cfg: dict[str, Any]) -> Robot:
        r = cfg["robot"]
        return cls(
            half_length=np.asarray(r["half_length"], dtype=float),
            mass=np.asarray(r["mass"], dtype=float),
            e1=float(r["e1"]),
            e2=float(r["e2"]),
        )

    @property
    def n(self) -> int:
        return int(self.half_length.size)

    @property
    def inertia(self) -> NDArray[np.float64]:
        return self.mass * self.half_length**2 / 3.0

    @property
    def total_mass(self) -> float:
        return fixed_sum(self.mass)

    @property
    def length(self) -> float:
        return 2.0 * fixed_sum(self.half_length)

    @property
    def kl(self) -> NDArray[np.float64]:
        return kl_matrix(self.half_length, self.mass)

    def straight_offsets(self) -> NDArray[np.float64]:
        """x of each link centre relative to the CM when θ = 0."""
        return fixed_matmul(self.kl, np.ones(self.n))


def link_centres(
    theta: NDArray[np.float64],
    px: NDArray[np.float64],
    py: NDArray[np.float64],
    robot: Robot,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Link centres (…, n) from absolute angles θ (…, n) and the CM (…,)."""
    from shcsnake import _libm  # NumPy's cos and sin are CPU-dispatched

    theta = np.asarray(theta, dtype=float)
    kl = robot.kl
    x = fixed_matmul(_libm.cos(theta), kl.T) + np.asarray(px, dtype=float)[..., None]
    y = fixed_matmul(_libm.sin(theta), kl.T) + np.asarray(py, dtype=float)[..., None]
    return x, y


def link_endpoints(
    theta: NDArray[np.float64],
    px: NDArray[np.float64],
    py: NDArray[np.float64],
    robot: Robot,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Polyline of the body axis: (…, n+1) x and y, tail tip first, head tip last."""
    from shcsnake import _libm

    x, y = link_centres(theta, px, py, robot)
    l = robot.half_length
    c, s = _libm.cos(theta), _libm.sin(theta)
    xs = np.concatenate([x[..., :1] - l[0] * c[..., :1], x + l * c], axis=-1)
    ys = np.concatenate([y[..., :1] - l[0] * s[..., :1], y + l * s], axis=-1)
    return xs, ys
