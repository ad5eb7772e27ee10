"""Energy accounts of a run: where the motors' work goes (issue 31 §2, SPEC §12).

The work-energy theorem for the robot's rigid links: with the body's kinetic energy
T = ½ Σ_i (m_i |ṙ_i|² + J_i θ̇_i²) (the links only; the water's share, below, is an
account of its own),

    T(t_end) − T(0) = W_motor + W_drag + W_added_mass
                      + W_wall_spring + W_wall_damping + W_friction,

each W the work of one kind of load on the links (the joints' constraint forces do
none). Every account is the work done *on* the robot (J, signed), so a sink is
negative:

* ``e_motor_pos``, ``e_motor_neg``: Σ_t Σ_i max(u_i φ̇_i, 0) dt and
  Σ_t Σ_i min(u_i φ̇_i, 0) dt (Eq. 5's torques on the joint rates at each sub-step's
  start; the generalised torque Dᵀu has the power uᵀφ̇). ``e_motor_pos −
  e_motor_neg`` is Eq. (20)'s numerator Σ |u φ̇| dt from t = 0: the same products at
  the same samples (φ̇ rebuilt from the sub-step's end as φ̇' − h φ̈), equal within
  rounding. ``e_motor``: the motors' net work with
  the pairing of the other loads (below), the one the balance takes; it differs from
  ``e_motor_pos + e_motor_neg`` by h Σ u (φ̇_mid − φ̇), first order in dt.
* ``e_drag``: the linear and quadratic drag forces and the fluid torques λ2, λ3
  (:func:`shcsnake.fluid.drag_forces` without the Kirchhoff terms), ≤ 0.
* ``e_added_mass``: every added-mass load on the links, −μ_n n nᵀ r̈ and −λ1 θ̈ and,
  under ``fluid.added_mass_form: kirchhoff``, the rotational terms and the Munk moment
  (:func:`shcsnake.fluid.added_mass_rotation`). Under Kirchhoff's form these loads are
  conservative: their power is −d/dt of the water's kinetic energy
  T_f = ½ Σ_i (μ_n v_n,i² + λ1 θ̇_i²) (v_n = n·ṙ, the link's normal speed), so
  ``e_added_mass = −(ke_fluid_end − ke_fluid_start)`` up to the integrator's error:
  the water lends the robot kinetic energy and gives it back, and dissipates nothing.
  Under ``kelasidi`` it differs from that by −∫ Σ μ_n θ̇ u v dt, the form's spurious
  power (:mod:`shcsnake.fluid`).
* ``e_wall_spring``: the walls' elastic part k_wall d_N Δs of each touching point's
  F_N (:func:`shcsnake.contact.add_point_energy`); conservative up to the switching of
  the nearest segment, so ≈ −(pe_wall_end − pe_wall_start), the change of the elastic
  energy ½ k_wall d_N² Δs stored in the walls.
* ``e_wall_damping``: the rest of F_N, c_wall v_N Δs, and, where F_N is clipped to 0,
  −k_wall d_N Δs (the wall cannot pull: what the spring would return is absorbed);
  ≤ 0.
* ``e_stiction``, ``e_kinetic_friction``: Eq. (23)'s friction at points on its
  stiction ramp (|v_T| ≤ v0) and off it (the blend and Coulomb, |v_T| > v0).
  ``e_stiction_implicit``: under ``contact.stiction: implicit`` the linearised
  backward-Euler step adds −h D q̈ to the generalised force (D = Σ A_iᵀ C_i A_i,
  :func:`shcsnake.contact.add_stiction_damping`), the ramp's friction at the step's
  end velocity less that at its start; 0 under ``explicit``. ``e_friction`` is the
  sum of the three.
* ``ke_start``, ``ke_end``: T at t = 0 (0: the robot starts at rest) and at the last
  step; ``ke_fluid_start``, ``ke_fluid_end``: T_f (not included in T);
  ``pe_wall_start``, ``pe_wall_end``: the walls' elastic energy.
* ``e_residual``: ke_end − ke_start minus the works of :data:`BALANCE_WORKS` (with
  ``e_motor``): the integrator's error of the balance (first order in dt,
  tests/test_energy.py).

Quadrature. Each sub-step of semi-implicit Euler takes q̇' = q̇ + h q̈ with q̈ from the
loads at (q, q̇). Each load is paired with the sub-step's midpoint velocity
(ṙ + ṙ')/2 = G(θ)(q̇ + q̇')/2: with the mass matrix M(θ) frozen over the sub-step,
½ q̇'ᵀMq̇' − ½ q̇ᵀMq̇ = h Qᵀ(q̇ + q̇')/2 exactly, so the stiff loads (the PD motors in
the serpenoid's start, the stiction ramp that the implicit step relaxes in one step)
are counted exactly, and the residual is M's change over the sub-step against the
Coriolis terms, O(h²) per sub-step. Eq. (20)'s pairing (the sub-step's start) is the
other's: with it in the balance the residual is ~100× larger (0.1 J of 18 J for the
serpenoid's first 2 s at dt = 1 ms, from its start transient), still first order.

The accounts are accumulated inside the compiled loop (:func:`shcsnake.sim._run`,
one call of :func:`step_work` per sub-step, :func:`kinetic` before and after the loop)
in arrays of their own, apart from the state, so they change no bit of the motion; the
NumPy twins (``*_numpy``) rebuild them from the matrix form for
:func:`shcsnake.sim.run_numpy`. NaN for a run that diverged.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from shcsnake._fixed import fixed_matmul as mm
from shcsnake._jit import kernel
from shcsnake.dynamics import link_states_numpy
from shcsnake.fluid import (
    added_mass_rotation_numpy,
    drag_forces_numpy,
    kirchhoff_terms,
)

__all__ = [
    "ACCOUNTS",
    "BALANCE_WORKS",
    "COLUMNS",
    "EnergyParams",
    "accounts",
    "add_numpy",
    "kinetic",
    "kinetic_numpy",
    "motor_work_numpy",
    "pack",
    "step_work",
    "step_work_numpy",
]

#: The accumulators (the loop's ``acc``), in order (J). The ``*_start``/``*_end``
#: pairs are states, the others integrals over the run.
ACCOUNTS = (
    "e_motor_pos",
    "e_motor_neg",
    "e_motor",
    "e_drag",
    "e_added_mass",
    "e_wall_spring",
    "e_wall_damping",
    "e_stiction",
    "e_kinetic_friction",
    "e_stiction_implicit",
    "ke_start",
    "ke_end",
    "ke_fluid_start",
    "ke_fluid_end",
    "pe_wall_start",
    "pe_wall_end",
)
_I = {name: k for k, name in enumerate(ACCOUNTS)}
E_MOTOR_POS, E_MOTOR_NEG, E_MOTOR, E_DRAG, E_ADDED_MASS = 0, 1, 2, 3, 4
E_WALL_SPRING, E_WALL_DAMPING, E_STICTION, E_KINETIC, E_IMPLICIT = 5, 6, 7, 8, 9
KE, KE_FLUID, PE_WALL = 10, 12, 14  # + 0 at the start, + 1 at the end
N_ACCOUNTS = len(ACCOUNTS)

#: The works whose sum is ke_end − ke_start (the balance).
BALANCE_WORKS = (
    "e_motor",
    "e_drag",
    "e_added_mass",
    "e_wall_spring",
    "e_wall_damping",
    "e_stiction",
    "e_kinetic_friction",
    "e_stiction_implicit",
)

#: The run-row columns (:func:`accounts`), in order.
COLUMNS = (*ACCOUNTS[:10], "e_friction", *ACCOUNTS[10:], "e_residual")


class EnergyParams(NamedTuple):
    """What the accounts need of the robot beyond :class:`shcsnake.dynamics.Body`,
    (n,) per link (a record of its own: a bigger ``Body`` slows every kernel that
    takes it, 8 % of the open-water step for one more array)."""

    inertia: NDArray[np.float64]  # J_i (kg m²), the link's own
    lambda1: NDArray[np.float64]  # λ1,i (kg m²), the water's added inertia


def pack(cfg: dict[str, Any], robot: Any = None) -> EnergyParams:
    """:class:`EnergyParams` of the config's robot (``robot``, when the caller has
    built it) in the config's fluid."""
    from shcsnake.fluid import coefficients_from_config
    from shcsnake.robot import Robot

    robot = Robot.from_config(cfg) if robot is None else robot
    lam = coefficients_from_config(cfg).lambda1
    return EnergyParams(np.ascontiguousarray(robot.inertia, dtype=np.float64),
                        np.ascontiguousarray(lam, dtype=np.float64))  # fmt: skip


# The kernels take arrays, not records (the loop unpacks its records once), and the
# loop calls one of them per sub-step: every call site added to the step loop slows
# its code beyond the call's own cost (measured: three calls of ~150 ns together
# cost 0.4 µs per step of the serpenoid in open water, one call 0.1 µs).


@kernel
def step_work(cs, vx, vy, qd, qdd, u, fx, fy, tau, fcx, fcy, tauc, kl, mu_n, lambda1,
              kirchhoff_links, load, counts, damp, h, acc):  # fmt: skip
    """Add one sub-step's works (:data:`ACCOUNTS`), called after
    :func:`shcsnake.dynamics.integrate`.

    cs (2, n), vx, vy (n,): the sub-step's start (the loads' state); qd (n+2,) its
    end and qdd the q̈ it took, so q̇ at the start is qd − h qdd; u (n−1,) the joint
    torques; fx, fy, tau (n,) the loads on the links (fluid plus contact), fcx, fcy,
    tauc their contact part; kl (n, n), mu_n, lambda1 (n,): KL, μ_n, λ1;
    ``kirchhoff_links``: :attr:`shcsnake.dynamics.Body.kirchhoff_links` (its length
    a compile-time constant); load (n, N_PARTS) the contact parts
    (:func:`shcsnake.contact.add_point_energy`, read for the links with ``counts`` >
    0), damp (n, 6) the implicit stiction step's C_i (zeros under ``explicit``).

    The motors' positive and negative work pair u with the start's φ̇ (Eq. 20's
    pairing); every other load, and ``e_motor``, with the midpoint velocity: link i's
    is ṙ_i + h/2 G_i q̈ (G at the start) and ω_i + h/2 θ̈_i; its acceleration is
    r̈_i = G_i q̈ + γ_i (γ_i = −Σ_j KL_ij θ̇_j² (cos θ_j, sin θ_j), as in
    :func:`shcsnake.dynamics.mass_system`).
    """
    n = vx.size
    half = 0.5 * h
    w_drag = 0.0
    w_am = 0.0
    w_spring = 0.0
    w_damping = 0.0
    w_stiction = 0.0
    w_kinetic = 0.0
    w_implicit = 0.0
    for i in range(n):
        c = cs[0, i]
        s = cs[1, i]
        w0 = qd[i] - h * qdd[i]  # θ̇_i at the start
        ax = 0.0  # G_i q̈ and γ_i
        ay = 0.0
        gx = 0.0
        gy = 0.0
        for j in range(n):
            k = kl[i, j]
            a = k * qdd[j]
            wj = qd[j] - h * qdd[j]
            w2 = k * wj * wj
            ax -= a * cs[1, j]
            ay += a * cs[0, j]
            gx -= w2 * cs[0, j]
            gy -= w2 * cs[1, j]
        ax += qdd[n]
        ay += qdd[n + 1]
        mx = vx[i] + half * ax
        my = vy[i] + half * ay
        mw = w0 + half * qdd[i]
        kx = 0.0
        ky = 0.0
        kt = 0.0
        if len(kirchhoff_links) > 0:  # a compile-time constant
            kx, ky, kt = kirchhoff_terms(c, s, vx[i], vy[i], w0, mu_n[i])
        # the fluid loads (all but the contact's) less Kirchhoff's terms: the drag
        w_drag += (fx[i] - fcx[i] - kx) * mx + (fy[i] - fcy[i] - ky) * my
        w_drag += (tau[i] - tauc[i] - kt) * mw
        # added mass: −μ_n (n·r̈) n − λ1 θ̈ and Kirchhoff's terms
        n_acc = -s * (ax + gx) + c * (ay + gy)
        n_vel = -s * mx + c * my
        w_am += -mu_n[i] * n_acc * n_vel - lambda1[i] * qdd[i] * mw
        w_am += kx * mx + ky * my + kt * mw
        if counts[i] == 0.0:
            continue  # no contact load, no ramp damping
        w_spring += load[i, 0] * mx + load[i, 1] * my + load[i, 2] * mw
        w_stiction += load[i, 3] * mx + load[i, 4] * my + load[i, 5] * mw
        w_kinetic += load[i, 6] * mx + load[i, 7] * my + load[i, 8] * mw
        # the walls' damping: the contact load less the spring and the friction
        dx = fcx[i] - load[i, 0] - load[i, 3] - load[i, 6]
        dy = fcy[i] - load[i, 1] - load[i, 4] - load[i, 7]
        dt = tauc[i] - load[i, 2] - load[i, 5] - load[i, 8]
        w_damping += dx * mx + dy * my + dt * mw
        cxx = damp[i, 0]
        cyy = damp[i, 3]
        cww = damp[i, 5]
        if cxx != 0.0 or cyy != 0.0 or cww != 0.0:
            # the implicit step's load on link i, −h C_i A_i q̈ (A_i q̈ = ax, ay, θ̈_i)
            cxy = damp[i, 1]
            cxw = damp[i, 2]
            cyw = damp[i, 4]
            bx = cxx * ax + cxy * ay + cxw * qdd[i]
            by = cxy * ax + cyy * ay + cyw * qdd[i]
            bw = cxw * ax + cyw * ay + cww * qdd[i]
            w_implicit -= h * (bx * mx + by * my + bw * mw)
    pos, neg, w_motor = _motor_works(u, qd, qdd, h, half)
    acc[E_MOTOR_POS] += pos * h
    acc[E_MOTOR_NEG] += neg * h
    acc[E_MOTOR] += w_motor * h
    acc[E_DRAG] += w_drag * h
    acc[E_ADDED_MASS] += w_am * h
    acc[E_WALL_SPRING] += w_spring * h
    acc[E_WALL_DAMPING] += w_damping * h
    acc[E_STICTION] += w_stiction * h
    acc[E_KINETIC] += w_kinetic * h
    acc[E_IMPLICIT] += w_implicit * h


@kernel
def _motor_works(u, qd, qdd, h, half):
    """The motors' powers over a sub-step (:func:`step_work`): positive and negative
    with φ̇ at the start (Eq. 20's pairing), and net at the midpoint velocity."""
    pos = 0.0
    neg = 0.0
    w_motor = 0.0
    for i in range(u.size):
        rate0 = (qd[i + 1] - h * qdd[i + 1]) - (qd[i] - h * qdd[i])  # φ̇ at the start
        p = u[i] * rate0
        pos += max(p, 0.0)  # branch-free: the sign of u φ̇ is not predictable
        neg += min(p, 0.0)
        w_motor += u[i] * (rate0 + half * (qdd[i + 1] - qdd[i]))
    return pos, neg, w_motor


@kernel
def kinetic(vx, vy, thetad, cs, mass, inertia, mu_n, lambda1, load, counts, acc, end):
    """Write the body's and the water's kinetic energy and the walls' elastic energy
    (``load`` column 9 of the links in contact, ``counts`` > 0) into the start
    (``end`` = 0) or end (1) accounts."""
    t_body = 0.0
    t_fluid = 0.0
    pe = 0.0
    for i in range(thetad.size):
        w = thetad[i]
        t_body += mass[i] * (vx[i] * vx[i] + vy[i] * vy[i]) + inertia[i] * w * w
        vn = -cs[1, i] * vx[i] + cs[0, i] * vy[i]
        t_fluid += mu_n[i] * vn * vn + lambda1[i] * w * w
        if counts[i] > 0.0:
            pe += load[i, 9]
    acc[KE + end] = 0.5 * t_body
    acc[KE_FLUID + end] = 0.5 * t_fluid
    acc[PE_WALL + end] = pe


# ---- Python side ---------------------------------------------------------------------


def accounts(acc: NDArray[np.float64] | None) -> dict[str, float]:
    """The run-row columns (:data:`COLUMNS`) of a ledger's accounts; NaN for None
    (a run that diverged)."""
    if acc is None:
        return dict.fromkeys(COLUMNS, float("nan"))
    out = {name: float(acc[k]) for k, name in enumerate(ACCOUNTS)}
    friction = ("e_stiction", "e_kinetic_friction", "e_stiction_implicit")
    out = {
        **{k: out[k] for k in ACCOUNTS[:10]},
        "e_friction": sum(out[k] for k in friction),
        **{k: out[k] for k in ACCOUNTS[10:]},
    }
    out["e_residual"] = (
        out["ke_end"] - out["ke_start"] - sum(out[k] for k in BALANCE_WORKS)
    )
    return out


# ---- NumPy twins (matrix form; the references of sim.run_numpy) ----------------------


def _g_gamma_numpy(theta, thetad, kl):
    """G (2n × n+2, rows x_1, y_1, …) and γ (2n,) of r̈ = G q̈ + γ."""
    n = theta.size
    c, s = np.cos(theta), np.sin(theta)
    g = np.zeros((2 * n, n + 2))
    g[0::2, :n] = -kl * s[None, :]
    g[1::2, :n] = kl * c[None, :]
    g[0::2, n] = 1.0
    g[1::2, n + 1] = 1.0
    gamma = np.zeros(2 * n)
    gamma[0::2] = -mm(kl * c[None, :], thetad**2)
    gamma[1::2] = -mm(kl * s[None, :], thetad**2)
    return g, gamma


def motor_work_numpy(u, phid, h) -> tuple[float, float]:
    """Reference of :func:`motor_work`: (positive, negative) work of one sub-step."""
    p = np.asarray(u) * np.asarray(phid)
    return float(np.sum(np.maximum(p, 0.0)) * h), float(np.sum(np.minimum(p, 0.0)) * h)


def step_work_numpy(
    theta, qd0, qd1, qdd, u, body, epar, contact, load, h, *, stiction_damping=None
) -> dict[str, float]:
    """Reference of :func:`step_work` from the matrix form: each load as a
    generalised force Q on the midpoint q̇ (q̇0 + q̇1)/2, works h Qᵀ q̇_mid.

    ``contact``: (fx, fy, tau) the contact load; ``load`` its parts;
    ``stiction_damping``: h Σ A_iᵀ C_i A_i (n+2, n+2) under ``implicit``
    (:func:`shcsnake.contact.stiction_damping_numpy`), else None.
    """
    n = theta.size
    g, gamma = _g_gamma_numpy(theta, qd0[:n], body.kl)
    mid = 0.5 * (qd0 + qd1)
    r_mid = mm(g, mid)  # link-centre velocities (x_1, y_1, …)
    w_mid = mid[:n]
    _, _, vx, vy = link_states_numpy(theta, qd0, np.zeros(2), body.kl)
    drag = drag_forces_numpy(theta, vx, vy, qd0[:n], body._replace(kirchhoff_links=()))

    def work(fx, fy, tau):
        f = np.zeros(2 * n)
        f[0::2], f[1::2] = fx, fy
        return float(h * (np.sum(f * r_mid) + np.sum(tau * w_mid)))

    d = np.zeros((n - 1, n + 2))  # φ̇ = D θ̇: the motors' generalised torque Dᵀu
    d[np.arange(n - 1), np.arange(n - 1)] = -1.0
    d[np.arange(n - 1), np.arange(1, n)] = 1.0
    out = {"e_motor": float(h * np.sum(u * mm(d, mid)))}
    out["e_drag"] = work(*drag)
    nrm = np.stack([-np.sin(theta), np.cos(theta)])
    acc = (mm(g, qdd) + gamma).reshape(n, 2).T
    f_am = -body.mu_n * np.sum(nrm * acc, axis=0) * nrm
    tau_am = -epar.lambda1 * qdd[:n]
    if body.kirchhoff:
        dfx, dfy, dtau = added_mass_rotation_numpy(theta, vx, vy, qd0[:n], body.mu_n)
        f_am, tau_am = f_am + np.stack([dfx, dfy]), tau_am + dtau
    out["e_added_mass"] = work(f_am[0], f_am[1], tau_am)
    spring, ramp, kinetic = load[:, 0:3].T, load[:, 3:6].T, load[:, 6:9].T
    out["e_wall_spring"] = work(*spring)
    out["e_wall_damping"] = work(*(np.asarray(contact) - spring - ramp - kinetic))
    out["e_stiction"] = work(*ramp)
    out["e_kinetic_friction"] = work(*kinetic)
    implicit = 0.0
    if stiction_damping is not None:
        implicit = -float(h * np.sum(mm(stiction_damping, qdd) * mid))
    out["e_stiction_implicit"] = implicit
    return out


def kinetic_numpy(theta, qd, body, epar, load) -> tuple[float, float, float]:
    """Reference of :func:`kinetic`: (body T, water T_f, walls' elastic energy)."""
    n = theta.size
    g, _ = _g_gamma_numpy(theta, qd[:n], body.kl)
    r = mm(g, qd).reshape(n, 2)
    w = qd[:n]
    t_body = 0.5 * float(
        np.sum(body.mass * np.sum(r * r, axis=1) + epar.inertia * w**2)
    )
    vn = -np.sin(theta) * r[:, 0] + np.cos(theta) * r[:, 1]
    t_fluid = 0.5 * float(np.sum(body.mu_n * vn**2 + epar.lambda1 * w**2))
    return t_body, t_fluid, float(np.sum(load[:, 9]))


def add_numpy(acc: NDArray[np.float64], works: dict[str, Any]) -> None:
    """Add named works (:func:`step_work_numpy`) into a ledger's ``acc``."""
    for name, value in works.items():
        acc[_I[name]] += value
