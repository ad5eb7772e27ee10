"""The simulation: one compiled time loop for every controller and environment.

``simulate`` validates once, packs the config into flat float arrays, draws the SHC noise
from a seeded ``numpy.random.Generator`` and calls the compiled ``_run`` loop, which
allocates nothing per step. Each step (dt = 1 ms, SPEC §2):

1. the controller writes the joint reference φ*, φ̇* (serpenoid Eq. 1 or SHC state),
   reading z_T sensed on the previous step;
2. the plant is advanced ``substeps`` times by semi-implicit Euler: link kinematics,
   contact (Eq. 23), drag, PD torques (Eq. 5) and q̈ (``dynamics``);
3. the controller's own state is advanced: SHC kernels (Eq. 18, Euler–Maruyama) and the
   movement primitive (Eq. 11, explicit Euler), or the serpenoid amplitude (Eq. 7) and
   the steering integral (Eq. 4).

A non-finite state or a speed above ``sim.max_speed`` ends the run as ``diverged``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numba
import numpy as np
import pandas as pd
from numpy.typing import NDArray

from shcsnake import ALL_CONTROLLERS, __version__
from shcsnake.config import config_hash
from shcsnake.contact import contact_forces
from shcsnake.control import serpenoid as serp
from shcsnake.control import shc
from shcsnake.control import steering as steer
from shcsnake.dynamics import generalised_acceleration, link_states
from shcsnake.fluid import coefficients_from_config, drag_forces
from shcsnake.metrics import summarise
from shcsnake.robot import Robot

__all__ = ["Run", "SimulationError", "controller_weights", "series_columns", "simulate"]

N_KERNELS = 18

# ---- packed scalar parameters (indices into ``par``) -------------------------------
P_DT = 0
P_KP = 1
P_KD = 2
P_FAMILY = 3  # 0 serpenoid, 1 SHC
P_STEER = 4  # 1 steering on, 0 off
P_DELTA = 5  # steering look-ahead Δ
P_SERP_KP = 6
P_SERP_KI = 7
P_ALPHA_H = 8
P_OMEGA_H = 9
P_DELTA_H = 10
P_C_ALPHA = 11
P_K_ALPHA = 12
P_KT_SERP = 13
P_SHC_ALPHA = 14
P_DT_TAU = 15  # dt / τ
P_XMIN = 16
P_XMAX = 17
P_ALPHA_PHI = 18
P_BETA_PHI = 19
P_PHI_GOAL = 20
P_KT_SHC = 21
P_G0 = 22
P_G1 = 23
P_G2 = 24
P_MAX_SPEED = 25
P_HALF_WIDTH = 26
P_X0 = 27  # initial CM
P_Y0 = 28
N_PAR = 29

STATUS_OK = 0
STATUS_DIVERGED = 1


def series_columns(n_links: int = 6) -> list[str]:
    """Column names of the recorded time series, in ``rec`` column order."""
    nj = n_links - 1
    cols = ["t", "x_cm", "y_cm"]
    cols += [f"theta_{i + 1}" for i in range(n_links)]
    cols += [f"phi_{i + 1}" for i in range(nj)]
    cols += [f"phi_ref_{i + 1}" for i in range(nj)]
    cols += [f"u_{i + 1}" for i in range(nj)]
    cols += [f"x_{k + 1}" for k in range(N_KERNELS)]
    cols += [f"f_{i + 1}" for i in range(nj)]
    cols += ["z_T", "power", "energy", "x_tail", "x_head"]
    return cols


@numba.njit(cache=True)
def _put(rec, r, c, values):
    """Write ``values`` into row r of ``rec`` from column c; return the next column."""
    for i in range(values.size):
        rec[r, c + i] = values[i]
    return c + values.size


@numba.njit(cache=True)
def _record(rec, r, t, q, phi, ref, u, x, f, z_t, power, energy, xc, cs, l, theta_n):
    n = theta_n
    rec[r, 0] = t
    rec[r, 1] = q[n]
    rec[r, 2] = q[n + 1]
    c = _put(rec, r, 3, q[:n])
    c = _put(rec, r, c, phi)
    c = _put(rec, r, c, ref)
    c = _put(rec, r, c, u)
    c = _put(rec, r, c, x)
    c = _put(rec, r, c, f)
    rec[r, c] = z_t
    rec[r, c + 1] = power
    rec[r, c + 2] = energy
    xmin = 1e300
    xmax = -1e300
    for i in range(n):
        dx = l[i] * np.abs(cs[0, i])
        if xc[i] - dx < xmin:
            xmin = xc[i] - dx
        if xc[i] + dx > xmax:
            xmax = xc[i] + dx
    rec[r, c + 3] = xmin
    rec[r, c + 4] = xmax


@numba.njit(cache=True)
def _run(  # noqa: PLR0912, PLR0915
    par,
    n_steps,
    substeps,
    decimation,
    links,
    kl,
    v,
    w,
    rho,
    x0,
    noise,
    wall_x,
    wall_lo,
    wall_hi,
    cpar,
    rec,
):
    """The time loop. Returns (status, last step, steps in contact).

    links : (9, n) rows l, m, J + λ1, c_t, c_n, μ_n, λ2, λ3, J. rec : (n_steps//dec + 1, C).
    """
    n = kl.shape[0]
    nj = n - 1
    dt = par[P_DT]
    h = dt / substeps
    l = links[0]
    mass = links[1]
    j_total = links[2]
    c_t = links[3]
    c_n = links[4]
    mu_n = links[5]
    lam2 = links[6]
    lam3 = links[7]
    family = int(par[P_FAMILY])
    # state
    q = np.zeros(n + 2)
    qd = np.zeros(n + 2)
    qdd = np.zeros(n + 2)
    q[n] = par[P_X0]
    q[n + 1] = par[P_Y0]
    theta = q[:n]
    thetad = qd[:n]
    xc = np.zeros(n)
    yc = np.zeros(n)
    vx = np.zeros(n)
    vy = np.zeros(n)
    fx = np.zeros(n)
    fy = np.zeros(n)
    tau = np.zeros(n)
    fcx = np.zeros(n)
    fcy = np.zeros(n)
    tauc = np.zeros(n)
    u = np.zeros(nj)
    phi = np.zeros(nj)
    phid = np.zeros(nj)
    ref = np.zeros(nj)
    ref_d = np.zeros(nj)
    ref_dd = np.zeros(nj)
    f = np.zeros(nj)
    err = np.zeros(3)
    sstate = np.zeros(steer.STATE_SIZE)
    astate = np.zeros(serp.STATE_SIZE)
    astate[serp.A_ALPHA] = par[P_ALPHA_H]
    x = x0.copy()
    xtmp = np.zeros(x.size)
    zero_noise = np.zeros(x.size)
    # scratch for the dynamics kernel
    cs = np.zeros((2, n))
    mm = np.zeros((n + 2, n + 2))
    rhs = np.zeros(n + 2)
    hh = np.zeros((n, n))
    energy = 0.0
    z_t = 0.0
    contact_steps = 0
    status = STATUS_OK
    r = 0
    step = 0
    steer_on = par[P_STEER] > 0.5
    for step in range(n_steps + 1):
        t = step * dt
        # ---- 1. controller output -------------------------------------------------
        if steer_on:
            steer.heading_error(theta, thetad, q[n + 1], par[P_DELTA], dt, sstate, err)
        else:
            err[0] = 0.0
            err[1] = 0.0
            err[2] = 0.0
        if family == 0:
            phi0 = par[P_SERP_KI] * sstate[steer.S_INTEGRAL] + par[P_SERP_KP] * err[0]
            phi0_d = par[P_SERP_KI] * err[0] + par[P_SERP_KP] * err[1]
            serp.serpenoid_reference(
                t,
                astate[serp.A_ALPHA],
                astate[serp.A_ALPHA_D],
                par[P_OMEGA_H],
                par[P_DELTA_H],
                phi0,
                phi0_d,
                ref,
                ref_d,
            )
        else:
            s_term = par[P_G0] * err[0] + par[P_G1] * err[1] + par[P_G2] * err[2]
            shc.shc_forcing(x, w, s_term, f)
            for i in range(nj):
                ref_dd[i] = (
                    par[P_ALPHA_PHI]
                    * (par[P_BETA_PHI] * (par[P_PHI_GOAL] - ref[i]) - ref_d[i])
                    + f[i]
                )
        # ---- 2. plant --------------------------------------------------------------
        power = 0.0
        touched = 0
        for _sub in range(substeps):
            for i in range(n):
                cs[0, i] = np.cos(theta[i])
                cs[1, i] = np.sin(theta[i])
            link_states(
                cs, thetad, q[n], q[n + 1], qd[n], qd[n + 1], kl, xc, yc, vx, vy
            )
            cnt = contact_forces(
                xc,
                yc,
                theta,
                vx,
                vy,
                thetad,
                l,
                par[P_HALF_WIDTH],
                wall_x,
                wall_lo,
                wall_hi,
                cpar,
                fcx,
                fcy,
                tauc,
            )
            if cnt > 0:
                touched = 1
            drag_forces(cs, vx, vy, thetad, c_t, c_n, lam2, lam3, fx, fy, tau)
            for i in range(n):
                fx[i] += fcx[i]
                fy[i] += fcy[i]
                tau[i] += tauc[i]
            p_sub = 0.0
            for i in range(nj):
                phi[i] = theta[i + 1] - theta[i]
                phid[i] = thetad[i + 1] - thetad[i]
                u[i] = par[P_KP] * (ref[i] - phi[i]) + par[P_KD] * (ref_d[i] - phid[i])
                p_sub += np.abs(u[i] * phid[i])
            power += p_sub / substeps
            energy += p_sub * h
            if step % decimation == 0 and _sub == 0:
                _record(
                    rec,
                    r,
                    t,
                    q,
                    phi,
                    ref,
                    u,
                    x,
                    f,
                    z_t,
                    p_sub,
                    energy - p_sub * h,
                    xc,
                    cs,
                    l,
                    n,
                )
                r += 1
            if step == n_steps:
                break
            generalised_acceleration(
                cs, thetad, kl, v, mass, mu_n, j_total, fx, fy, tau, u, mm, rhs, hh, qdd
            )
            bad = False
            for k in range(n + 2):
                qd[k] += h * qdd[k]
                if not np.abs(qd[k]) <= par[P_MAX_SPEED]:
                    bad = True
            if bad:
                status = STATUS_DIVERGED
                break
            for k in range(n + 2):
                q[k] += h * qd[k]
        if status != STATUS_OK or step == n_steps:
            break
        if touched:
            contact_steps += 1
        # ---- 3. controller state ---------------------------------------------------
        psidd = 0.0
        for i in range(n):
            psidd += qdd[i]
        sstate[steer.S_PSI_DD] = psidd / n
        sstate[steer.S_INTEGRAL] += err[0] * dt
        if family == 0:
            serp.amplitude_step(
                astate,
                par[P_ALPHA_H],
                par[P_C_ALPHA],
                par[P_K_ALPHA],
                par[P_KT_SERP],
                z_t,
                dt,
            )
        else:
            for i in range(nj):
                ref[i] += dt * ref_d[i]
                ref_d[i] += dt * ref_dd[i]
            rate = 1.0 + par[P_KT_SHC] * z_t
            if noise.shape[0] > step:
                shc.shc_step(
                    x,
                    rho,
                    par[P_SHC_ALPHA],
                    rate,
                    par[P_DT_TAU],
                    noise[step],
                    par[P_XMIN],
                    par[P_XMAX],
                    xtmp,
                )
            else:
                shc.shc_step(
                    x,
                    rho,
                    par[P_SHC_ALPHA],
                    rate,
                    par[P_DT_TAU],
                    zero_noise,
                    par[P_XMIN],
                    par[P_XMAX],
                    xtmp,
                )
        z_t = 1.0 if touched else 0.0
    return status, step, contact_steps, r


# ---- Python side ---------------------------------------------------------------------


class SimulationError(ValueError):
    """Unusable simulation input (unknown controller, bad duration or weights)."""


@dataclass
class Run:
    """One simulation: identity, status, SPEC §5 summary and (optionally) the time series."""

    controller: str
    environment: str
    duration: float
    status: str
    summary: dict[str, Any]
    series: pd.DataFrame | None = None
    seed_key: tuple[int, ...] = ()
    meta: dict[str, Any] = field(default_factory=dict)


def controller_weights(
    cfg: dict[str, Any], controller: str, weights: NDArray[np.float64] | None = None
) -> NDArray[np.float64]:
    """λ (n_joints × 4) of an SHC controller: LU, anguilliform (Eq. 17) or learned."""
    spec = cfg["controllers"][controller]
    if weights is not None:
        lam = np.asarray(weights, dtype=float)
        expected = (len(cfg["robot"]["half_length"]) - 1, 4)
        if lam.shape != expected or not np.all(np.isfinite(lam)):
            raise SimulationError(
                f"weights must be a finite {expected} array, got {lam.shape}"
            )
        return lam
    kind = spec.get("weights", "lateral_undulation")
    lam = shc.lu_lambda(cfg)
    if kind == "anguilliform":
        lam = lam * shc.anguilliform_scale(len(cfg["robot"]["half_length"]))[:, None]
    elif kind == "learned":
        from shcsnake.learn import load_weights

        lam = load_weights(cfg["learning"]["weights_file"])
    return lam


def _pack(
    cfg: dict[str, Any],
    controller: str,
    steering: bool,
    start: tuple[float, float],
) -> NDArray[np.float64]:
    spec = cfg["controllers"][controller]
    s, h = cfg["serpenoid"], cfg["shc"]
    par = np.zeros(N_PAR)
    par[P_DT] = cfg["sim"]["dt"]
    par[P_KP] = cfg["motor"]["k_p"]
    par[P_KD] = cfg["motor"]["k_d"]
    family = spec["family"]
    par[P_FAMILY] = 0.0 if family == "serpenoid" else 1.0
    par[P_STEER] = 1.0 if steering else 0.0
    par[P_DELTA] = (
        s["steering"]["delta"] if family == "serpenoid" else h["steering"]["delta"]
    )
    par[P_SERP_KP] = s["steering"]["k_p"]
    par[P_SERP_KI] = s["steering"]["k_i"]
    par[P_ALPHA_H] = s["alpha_h"]
    par[P_OMEGA_H] = s["omega_h"]
    par[P_DELTA_H] = s["delta_h"]
    par[P_C_ALPHA] = s["tactile"]["c_alpha"]
    par[P_K_ALPHA] = s["tactile"]["k_alpha"]
    par[P_KT_SERP] = s["tactile"]["k_T"] if spec["tactile"] else 0.0
    par[P_SHC_ALPHA] = h["alpha"]
    par[P_DT_TAU] = cfg["sim"]["dt"] / h["tau"]
    par[P_XMIN] = h["x_min"]
    par[P_XMAX] = h["x_max"]
    par[P_ALPHA_PHI] = h["alpha_phi"]
    par[P_BETA_PHI] = h["beta_phi"]
    par[P_PHI_GOAL] = h["phi_goal"]
    par[P_KT_SHC] = h["tactile"]["k_T"] if spec["tactile"] else 0.0
    par[P_G0], par[P_G1], par[P_G2] = h["steering"]["gains"]
    par[P_MAX_SPEED] = cfg["sim"]["max_speed"]
    par[P_HALF_WIDTH] = cfg["robot"]["e1"]
    par[P_X0], par[P_Y0] = start
    return par


def _links(cfg: dict[str, Any]) -> tuple[Robot, NDArray[np.float64]]:
    robot = Robot.from_config(cfg)
    fc = coefficients_from_config(cfg)
    links = np.vstack(
        [
            robot.half_length,
            robot.mass,
            robot.inertia + fc.lambda1,
            fc.c_t,
            fc.c_n,
            fc.mu_n,
            fc.lambda2,
            fc.lambda3,
            robot.inertia,
        ]
    )
    return robot, np.ascontiguousarray(links)


def contact_params(cfg: dict[str, Any]) -> NDArray[np.float64]:
    c = cfg["contact"]
    return np.array(
        [
            c["k_wall"],
            c["c_wall"],
            c["mu_s"],
            c["mu_k"],
            c["v0"],
            c["v1"],
            c["dx_segment"],
        ]
    )


def simulate(
    cfg: dict[str, Any],
    controller: str,
    duration: float,
    *,
    walls: Any = None,
    environment: str = "open",
    start: tuple[float, float] = (0.0, 0.0),
    steering: bool = True,
    seed_key: tuple[int, ...] = (),
    weights: NDArray[np.float64] | None = None,
    rho: NDArray[np.float64] | None = None,
    record: bool = True,
) -> Run:
    """Simulate ``controller`` for ``duration`` seconds.

    Parameters
    ----------
    cfg : validated config (``shcsnake.config.load_config``).
    controller : one of ``shcsnake.ALL_CONTROLLERS``.
    duration : simulated time (s), > 0.
    walls : ``shcsnake.channels.Walls`` or None (open water).
    environment : label stored with the run (``open``, ``straight:0.30``, ``uneven:17``).
    start : initial CM (m); the robot starts straight along +x and at rest.
    steering : heading control on (off in uneven channels, SPEC §3).
    seed_key : spawn key of the run's ``SeedSequence(cfg["seed"], spawn_key=seed_key)``.
    weights : λ (5 × 4) overriding the controller's SHC weights (used by learning).
    rho : (18 × 18) inhibition matrix overriding Eqs. (9)–(10) (for experiments on ρ).
    record : keep the time series (every ``sim.decimation`` steps).
    """
    if controller not in cfg["controllers"] or controller not in ALL_CONTROLLERS:
        raise SimulationError(
            f"unknown controller '{controller}' (choose from {', '.join(ALL_CONTROLLERS)})"
        )
    if not (np.isfinite(duration) and duration > 0):
        raise SimulationError(
            f"duration must be a positive number of seconds, got {duration}"
        )
    dt = cfg["sim"]["dt"]
    n_steps = int(round(duration / dt))
    decimation = int(cfg["sim"]["decimation"])
    substeps = int(cfg["contact"]["substeps"])
    robot, links = _links(cfg)
    kl = robot.kl
    v = np.ascontiguousarray(kl.T @ np.diag(robot.mass) @ kl)
    spec = cfg["controllers"][controller]
    family = spec["family"]
    h = cfg["shc"]
    if family == "shc":
        lam = controller_weights(cfg, controller, weights)
        w = shc.weight_matrix(lam)
        if rho is None:
            rho = shc.inhibition_matrix(N_KERNELS // 2, h["alpha"], h["beta"], h["nu"])
        rho = np.ascontiguousarray(rho, dtype=float)
        if rho.shape != (N_KERNELS, N_KERNELS):
            raise SimulationError(
                f"rho must be {N_KERNELS}x{N_KERNELS}, got {rho.shape}"
            )
        half = N_KERNELS // 2
        if np.any(rho[:half, half:]) or np.any(rho[half:, :half]):
            raise SimulationError(
                "rho must be block-diagonal (Eq. 10: two independent cycles)"
            )
        x0 = np.clip(np.asarray(h["x0"], dtype=float), h["x_min"], h["x_max"])
        rng = np.random.default_rng(
            np.random.SeedSequence(cfg["seed"], spawn_key=seed_key)
        )
        noise = (
            h["eta"]
            * np.sqrt(dt)
            / h["tau"]
            * rng.standard_normal((n_steps, N_KERNELS))
        )
    else:
        lam = None
        w = np.zeros((robot.n - 1, N_KERNELS))
        rho = np.zeros((N_KERNELS, N_KERNELS))
        x0 = np.zeros(N_KERNELS)
        noise = np.zeros((0, N_KERNELS))
    if walls is None:
        wall_x = wall_lo = wall_hi = np.zeros(0)
    else:
        wall_x = np.ascontiguousarray(walls.x, dtype=float)
        wall_lo = np.ascontiguousarray(walls.y_lower, dtype=float)
        wall_hi = np.ascontiguousarray(walls.y_upper, dtype=float)
    par = _pack(cfg, controller, steering, start)
    cols = series_columns(robot.n)
    n_rec = n_steps // decimation + 1
    rec = np.full((n_rec, len(cols)), np.nan)
    status, last, contact_steps, r = _run(
        par,
        n_steps,
        substeps,
        decimation,
        links,
        kl,
        v,
        np.ascontiguousarray(w),
        rho,
        x0,
        noise,
        wall_x,
        wall_lo,
        wall_hi,
        contact_params(cfg),
        rec,
    )
    series = pd.DataFrame(rec[:r], columns=cols)
    status_s = "ok" if status == STATUS_OK else "diverged"
    summary = summarise(
        series,
        status=status_s,
        m_total=robot.total_mass,
        gravity=cfg["sim"]["gravity"],
        cot_late_start=cfg["metrics"]["cot_late_start"],
        steady_fraction=cfg["metrics"]["steady_fraction"],
        contact_fraction=contact_steps / max(last, 1),
    )
    if status_s == "diverged":
        summary["reason"] = (
            f"diverged at t = {last * dt:.3f} s (controller {controller}, "
            f"environment {environment}, seed_key {tuple(seed_key)})"
        )
    meta = {"config_hash": config_hash(cfg), "version": __version__}
    if lam is not None:
        meta["lambda"] = lam.tolist()
    return Run(
        controller=controller,
        environment=environment,
        duration=float(duration),
        status=status_s,
        summary=summary,
        series=series if record else None,
        seed_key=tuple(seed_key),
        meta=meta,
    )
