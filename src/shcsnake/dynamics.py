"""Equations of motion of the planar underwater snake (SPEC §2; Kelasidi et al. 2014).

With q = [θ, p_x, p_y], link-centre velocities ṙ = G(θ) q̇ and accelerations
r̈ = G q̈ + γ(θ, θ̇), virtual work gives

    (Gᵀ 𝕄 G + blkdiag(J + Λ1, 0₂)) q̈ = Gᵀ (f − 𝕄 γ) + [Dᵀu + τ ; 0₂]

where 𝕄_i = m_i I + μ_n,i n_i n_iᵀ (mass plus normal added mass), f the drag and contact
forces on each link, τ the fluid and contact torques and u the joint torques.

The added-mass form (``fluid.added_mass_form``, a reading of §2.3.1's "incompressible,
and irrotational in the reference frame of the robot", SPEC §10). ``kelasidi``: the
force −μ_n n nᵀ r̈ above and the torque −λ1 θ̈, which is not energy-consistent (a
passive robot in ideal fluid gains ~12 % of its kinetic energy in 1 s,
tests/test_added_mass.py). ``kirchhoff``: the potential-flow force and moment of each
link, F = −d/dt(μ_n v n) and M = −λ1 ω̇ − μ_n u v (Lamb, *Hydrodynamics*, ch. VI; Newman,
*Marine Hydrodynamics*, ch. 4), which conserve body plus fluid kinetic energy
½ Σ (m |ṙ|² + J θ̇² + μ_n v² + λ1 θ̇²). The two differ by velocity terms only,
f_K = μ_n θ̇ (u n + v t) and τ_K = −μ_n u v (u = t·ṙ, v = n·ṙ; derived in
:mod:`shcsnake.fluid`), so 𝕄 and γ are the same for both and the equation reads
f → f + f_K, τ → τ + τ_K: :func:`shcsnake.fluid.drag_forces` adds them for
:attr:`Body.kirchhoff_links`, since it holds the link velocities this kernel is not
given.
(SPEC writes −Dᵀu for Kelasidi's D, whose rows are (1, −1); here D has rows (−1, 1) so
that φ = Dθ, and the generalised torque is +Dᵀu, the same force.)

Because p is the true centre of mass, mᵀKL = 0 and the mass part decouples:
Σ m_i G_iᵀG_i = blkdiag(V ∘ cos(θ_j − θ_k), m_t I₂), V = KLᵀ diag(m) KL.

``generalised_acceleration`` is the compiled kernel; ``generalised_acceleration_numpy``
is a literal transcription of the matrix equation, kept as the test reference.
:class:`Body` carries the robot's constant arrays (geometry, inertia, fluid
coefficients) into the compiled loop; :func:`integrate` is the semi-implicit Euler step.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from shcsnake import _libm
from shcsnake._fixed import fixed_matmul
from shcsnake._jit import kernel
from shcsnake.fluid import coefficients_from_config
from shcsnake.robot import Robot

__all__ = [
    "Body",
    "Scratch",
    "accelerations",
    "generalised_acceleration",
    "generalised_acceleration_numpy",
    "integrate",
    "integrate_numpy",
    "kinematics",
    "link_states",
    "link_states_numpy",
    "mass_system",
    "pack_body",
    "solve_mass_system",
    "velocity_map_numpy",
]


class Body(NamedTuple):
    """The robot's constant arrays, (n,) per link unless noted (SPEC §1–2)."""

    half_length: NDArray[np.float64]  # l_i (m)
    mass: NDArray[np.float64]  # m_i (kg)
    j_total: NDArray[np.float64]  # J_i + λ1,i (kg m²), rotational inertia with added
    c_t: NDArray[np.float64]  # tangential drag
    c_n: NDArray[np.float64]  # normal drag
    mu_n: NDArray[np.float64]  # normal added mass (kg)
    lambda2: NDArray[np.float64]  # linear rotational drag
    lambda3: NDArray[np.float64]  # quadratic rotational drag
    kl: NDArray[np.float64]  # (n, n) KL, link centres from (cos θ, sin θ)
    v: NDArray[np.float64]  # (n, n) KLᵀ diag(m) KL
    half_width: float  # e1 (m): each link is a 2 l_i × 2 e1 rectangle in plan view
    total_mass: float  # m_total (kg)
    #: (0, 1, …, n−1). A tuple's length is a compile-time constant, so the kernels that
    #: take n from it get loops of fixed trip count, which LLVM unrolls and schedules
    #: across iterations (the same operations in the same order: the bits do not
    #: change; q̈ costs 390 ns instead of 530 ns with n read from an array's shape).
    links: tuple[int, ...]
    #: The links whose added mass takes Kirchhoff's rotational terms
    #: (:func:`shcsnake.fluid.added_mass_rotation`): :attr:`links` under
    #: ``fluid.added_mass_form: kirchhoff``, () under ``kelasidi``. Its length is a
    #: compile-time constant, so the kelasidi build carries no trace of them (a bool
    #: field and a run-time branch cost 6 % of the open-water step).
    kirchhoff_links: tuple[int, ...]

    @property
    def kirchhoff(self) -> bool:
        """Whether the fluid loads include Kirchhoff's terms (not for compiled code)."""
        return len(self.kirchhoff_links) > 0


def pack_body(cfg: dict[str, Any], robot: Robot | None = None) -> Body:
    """:class:`Body` of the config's robot (``robot``, when the caller has built it)
    in the config's fluid."""
    robot = Robot.from_config(cfg) if robot is None else robot
    fc = coefficients_from_config(cfg)
    kl = robot.kl
    links = tuple(range(kl.shape[0]))
    return Body(
        half_length=robot.half_length,
        mass=robot.mass,
        j_total=robot.inertia + fc.lambda1,
        c_t=fc.c_t,
        c_n=fc.c_n,
        mu_n=fc.mu_n,
        lambda2=fc.lambda2,
        lambda3=fc.lambda3,
        kl=kl,
        # V = KLᵀ diag(m) KL, in fixed order (shcsnake._fixed)
        v=np.ascontiguousarray(fixed_matmul(kl.T * robot.mass[None, :], kl)),
        half_width=robot.e1,
        total_mass=robot.total_mass,
        links=links,
        kirchhoff_links=links if cfg["fluid"]["added_mass_form"] == "kirchhoff" else (),
    )


class Scratch(NamedTuple):
    """Caller-owned scratch of :func:`generalised_acceleration` for n links."""

    mm: NDArray[np.float64]  # (n+2, n+2) mass matrix
    rhs: NDArray[np.float64]  # (n+2,)
    hh: NDArray[np.float64]  # (n, n)

    @classmethod
    def zeros(cls, n: int) -> Scratch:
        return cls(np.zeros((n + 2, n + 2)), np.zeros(n + 2), np.zeros((n, n)))


def accelerations(
    body: Body,
    theta: NDArray[np.float64],
    thetad: NDArray[np.float64],
    fx: NDArray[np.float64],
    fy: NDArray[np.float64],
    tau: NDArray[np.float64],
    u: NDArray[np.float64],
) -> NDArray[np.float64]:
    """q̈ (n+2,) of one state: the allocating front end of :func:`generalised_acceleration`.

    theta, thetad, fx, fy, tau : (n,); u : (n−1,) joint torques.
    """
    n = body.kl.shape[0]
    arrs = [
        np.ascontiguousarray(a, dtype=np.float64) for a in (theta, thetad, fx, fy, tau)
    ]
    for name, a in zip(("theta", "thetad", "fx", "fy", "tau"), arrs, strict=True):
        if a.shape != (n,):
            raise ValueError(f"{name} must have shape ({n},), got {a.shape}")
    u = np.ascontiguousarray(u, dtype=np.float64)
    if u.shape != (n - 1,):
        raise ValueError(f"u must have shape ({n - 1},), got {u.shape}")
    theta, thetad, fx, fy, tau = arrs
    cs = np.ascontiguousarray(np.vstack([_libm.cos(theta), _libm.sin(theta)]))
    out = np.zeros(n + 2)
    generalised_acceleration(cs, thetad, body, fx, fy, tau, u, Scratch.zeros(n), out)
    return out


@kernel
def kinematics(kl, q, qd, cs, xc, yc, vx, vy):
    """cos θ, sin θ (into cs (2, n)) and the link-centre positions and velocities.

    q, qd : (n+2,) generalised coordinates [θ, p_x, p_y] and their rates.
    """
    n = kl.shape[0]
    for i in range(n):
        cs[0, i] = np.cos(q[i])
        cs[1, i] = np.sin(q[i])
    link_states(cs, qd[:n], q[n], q[n + 1], qd[n], qd[n + 1], kl, xc, yc, vx, vy)


@kernel
def integrate(q, qd, qdd, h, max_speed):
    """Semi-implicit Euler: q̇ += h q̈, then q += h q̇ (SPEC §2).

    Returns False, leaving q unchanged, when any |q̇| exceeds ``max_speed`` or is
    not finite (the run has diverged).
    """
    ok = True
    for k in range(q.size):
        qd[k] += h * qdd[k]
        if not np.abs(qd[k]) <= max_speed:
            ok = False
    if not ok:
        return False
    for k in range(q.size):
        q[k] += h * qd[k]
    return True


def integrate_numpy(q, qd, qdd, h, max_speed) -> bool:
    """Reference of :func:`integrate`."""
    qd += h * qdd
    if not np.all(np.abs(qd) <= max_speed):
        return False
    q += h * qd
    return True


def link_states_numpy(
    theta: NDArray[np.float64],
    q_dot: NDArray[np.float64],
    p: NDArray[np.float64],
    kl: NDArray[np.float64],
) -> tuple[NDArray[np.float64], ...]:
    """Reference of :func:`link_states`: r = KL(cos θ, sin θ) + p, ṙ = G(θ) q̇.

    theta (n,), q_dot = [θ̇, ṗ_x, ṗ_y] (n+2,), p = [p_x, p_y]. Returns xc, yc, vx, vy.
    """
    n = theta.size
    c, s = np.cos(theta), np.sin(theta)
    thetad = q_dot[:n]
    return (
        kl @ c + p[0],
        kl @ s + p[1],
        -(kl * s[None, :]) @ thetad + q_dot[n],
        (kl * c[None, :]) @ thetad + q_dot[n + 1],
    )


def velocity_map_numpy(
    theta: NDArray[np.float64], kl: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """cos θ, sin θ and G(θ) (2n × n+2) of ṙ = G q̇: rows (x_1, y_1, x_2, y_2, …),
    columns q = [θ, p_x, p_y] (the matrix form of the twins)."""
    n = theta.size
    c, s = np.cos(theta), np.sin(theta)
    g = np.zeros((2 * n, n + 2))
    g[0::2, :n] = -kl * s[None, :]
    g[1::2, :n] = kl * c[None, :]
    g[0::2, n] = 1.0
    g[1::2, n + 1] = 1.0
    return c, s, g


@kernel
def link_states(cs, thetad, px, py, pxd, pyd, kl, xc, yc, vx, vy):
    """Link-centre positions and velocities (writes xc, yc, vx, vy).

    cs : (2, n) cos θ and sin θ. r_i = KL_i (cos θ, sin θ) + p and ṙ_i = G_i(θ) q̇.
    """
    n = thetad.size
    c = cs[0]
    s = cs[1]
    for i in range(n):
        x = 0.0
        y = 0.0
        ax = 0.0
        ay = 0.0
        for j in range(n):
            k = kl[i, j]
            x += k * c[j]
            y += k * s[j]
            a = k * thetad[j]
            ax -= a * s[j]
            ay += a * c[j]
        xc[i] = x + px
        yc[i] = y + py
        vx[i] = ax + pxd
        vy[i] = ay + pyd


@kernel
def _cholesky_solve(a, b, out, links):
    """Solve a x = b for symmetric positive definite a (overwritten by its factor).

    a is (n+2) × (n+2) for the n links of ``links`` (:attr:`Body.links`), whose
    length is a compile-time constant, so the loops unroll.
    """
    n = len(links) + 2
    for j in range(n):
        d = a[j, j]
        for k in range(j):
            d -= a[j, k] * a[j, k]
        if not d > 0.0:
            for i in range(n):
                out[i] = np.nan
            return
        d = np.sqrt(d)
        a[j, j] = d
        for i in range(j + 1, n):
            s = a[i, j]
            for k in range(j):
                s -= a[i, k] * a[j, k]
            a[i, j] = s / d
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= a[i, k] * out[k]
        out[i] = s / a[i, i]
    for i in range(n - 1, -1, -1):
        s = out[i]
        for k in range(i + 1, n):
            s -= a[k, i] * out[k]
        out[i] = s / a[i, i]


@kernel
def generalised_acceleration(cs, thetad, body, fx, fy, tau, u, scratch, qdd):
    """q̈ of the robot; writes qdd (n+2,).

    cs : (2, n) cos θ and sin θ; thetad : (n,) absolute link rates. body : :class:`Body`
    (KL, V = KLᵀ diag(m) KL, m, μ_n, J + λ1). fx, fy, tau : (n,) external force and
    torque on each link (drag, rotational drag, contact). u : (n−1,) joint torques.
    scratch : a record with caller-owned arrays mm (n+2, n+2), rhs (n+2,), hh (n, n).
    """
    mass_system(cs, thetad, body, fx, fy, tau, u, scratch)
    _cholesky_solve(scratch.mm, scratch.rhs, qdd, body.links)


@kernel
def solve_mass_system(scratch, body, qdd):
    """q̈ from the system :func:`mass_system` wrote into ``scratch`` (mm destroyed).

    A caller may add to ``scratch.mm`` in between (the implicit stiction step,
    :func:`shcsnake.contact.add_stiction_damping`).
    """
    _cholesky_solve(scratch.mm, scratch.rhs, qdd, body.links)


@kernel
def mass_system(cs, thetad, body, fx, fy, tau, u, scratch):
    """The mass matrix and right-hand side of the module docstring's equation, into
    ``scratch.mm`` and ``scratch.rhs`` (arguments as :func:`generalised_acceleration`).
    """
    n = len(body.links)
    kl = body.kl
    v = body.v
    mass = body.mass
    mu_n = body.mu_n
    j_total = body.j_total
    mm = scratch.mm
    rhs = scratch.rhs
    h = scratch.hh
    c = cs[0]
    s = cs[1]
    m_t = 0.0
    for i in range(n):
        m_t += mass[i]
    # right-hand side: Gᵀ(f − 𝕄γ) + Dᵀu + τ
    for j in range(n):
        rhs[j] = tau[j]
    for i in range(n - 1):
        rhs[i] -= u[i]
        rhs[i + 1] += u[i]
    rhs[n] = 0.0
    rhs[n + 1] = 0.0
    for i in range(n):
        gx = 0.0
        gy = 0.0
        for j in range(n):
            w2 = kl[i, j] * thetad[j] * thetad[j]
            gx -= w2 * c[j]
            gy -= w2 * s[j]
        ng = -s[i] * gx + c[i] * gy
        fex = fx[i] - mass[i] * gx + mu_n[i] * s[i] * ng
        fey = fy[i] - mass[i] * gy - mu_n[i] * c[i] * ng
        for j in range(n):
            rhs[j] += kl[i, j] * (c[j] * fey - s[j] * fex)
        rhs[n] += fex
        rhs[n + 1] += fey
    # mass matrix: V ∘ cos(θ_j − θ_k) + Σ_i μ_i h_iᵀ h_i + diag(J + λ1), h = n_i · G_i
    for i in range(n):
        for j in range(n):
            h[i, j] = kl[i, j] * (c[i] * c[j] + s[i] * s[j])
    for j in range(n):
        for k in range(j, n):
            acc = v[j, k] * (c[j] * c[k] + s[j] * s[k])
            for i in range(n):
                acc += mu_n[i] * h[i, j] * h[i, k]
            mm[j, k] = acc
            mm[k, j] = acc
        mm[j, j] += j_total[j]
        ax = 0.0
        ay = 0.0
        for i in range(n):
            ax -= mu_n[i] * h[i, j] * s[i]
            ay += mu_n[i] * h[i, j] * c[i]
        mm[j, n] = ax
        mm[n, j] = ax
        mm[j, n + 1] = ay
        mm[n + 1, j] = ay
    sxx = 0.0
    sxy = 0.0
    syy = 0.0
    for i in range(n):
        sxx += mu_n[i] * s[i] * s[i]
        sxy -= mu_n[i] * s[i] * c[i]
        syy += mu_n[i] * c[i] * c[i]
    mm[n, n] = m_t + sxx
    mm[n, n + 1] = sxy
    mm[n + 1, n] = sxy
    mm[n + 1, n + 1] = m_t + syy


def generalised_acceleration_numpy(
    theta: NDArray[np.float64],
    thetad: NDArray[np.float64],
    kl: NDArray[np.float64],
    mass: NDArray[np.float64],
    mu_n: NDArray[np.float64],
    j_total: NDArray[np.float64],
    fx: NDArray[np.float64],
    fy: NDArray[np.float64],
    tau: NDArray[np.float64],
    u: NDArray[np.float64],
    damping: NDArray[np.float64] | None = None,
) -> NDArray[np.float64]:
    """Reference: the matrix equation of the module docstring, built literally.

    ``damping`` (n+2, n+2), if given, is added to the mass matrix (the implicit
    stiction step, :func:`shcsnake.contact.stiction_damping_numpy`).
    """
    n = theta.size
    c, s, g = velocity_map_numpy(theta, kl)
    gamma = np.zeros(2 * n)
    gamma[0::2] = -(kl * c[None, :]) @ thetad**2
    gamma[1::2] = -(kl * s[None, :]) @ thetad**2
    big_m = np.zeros((2 * n, 2 * n))
    for i in range(n):
        nv = np.array([-s[i], c[i]])
        big_m[2 * i : 2 * i + 2, 2 * i : 2 * i + 2] = mass[i] * np.eye(2) + mu_n[
            i
        ] * np.outer(nv, nv)
    f = np.zeros(2 * n)
    f[0::2] = fx
    f[1::2] = fy
    d = np.zeros((n - 1, n))
    d[np.arange(n - 1), np.arange(n - 1)] = -1.0
    d[np.arange(n - 1), np.arange(1, n)] = 1.0
    lhs = g.T @ big_m @ g
    lhs[:n, :n] += np.diag(j_total)
    rhs = g.T @ (f - big_m @ gamma)
    rhs[:n] += d.T @ u + tau
    if damping is not None:
        lhs = lhs + damping
    return np.linalg.solve(lhs, rhs)
