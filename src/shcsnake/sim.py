"""The simulation: one compiled time loop for every controller family and environment.

``simulate`` validates once, packs the config into typed records (one per concept:
:class:`SimParams`, :class:`shcsnake.dynamics.Body`, :class:`shcsnake.control.motor.
MotorParams`, the controller family's ``Params``, :class:`shcsnake.control.steering.
SteeringParams`, :class:`shcsnake.contact.ContactParams`) and calls the compiled
:func:`_run`, which allocates nothing per step. Each step (dt = 1 ms, SPEC §2):

1. heading error e, ė, ë (Eqs. 2–3), then the controller's reference φ*, φ̇* (serpenoid
   Eq. 1 with Eq. 4; SHC Eqs. 11–12);
2. ``substeps`` times: kinematics, contact (§2.3.2, Eq. 23), drag, PD torques (Eq. 5),
   recording, q̈ (``dynamics``; under ``contact.stiction: implicit`` from the mass
   matrix plus h Σ A_iᵀ C_i A_i, :func:`shcsnake.contact.add_stiction_damping`) and
   semi-implicit Euler;
3. the steering memory and the controller's own state advance (serpenoid Eq. 7; SHC
   Eq. 11 by explicit Euler and Eq. 18 by Euler–Maruyama, drawing its noise from the
   run's seeded ``numpy.random.Generator``), reading the
   :class:`shcsnake.contact.Sensors` of the previous step (z_T, per-link contact);
   then the sensors take this step's contact.

A non-finite state or a speed above ``sim.max_speed`` ends the run as ``diverged``.
:func:`run_numpy` is the same loop built from the kernels' plain-NumPy twins (the test
reference of the whole step).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, NamedTuple

import numba
import numpy as np
from numpy.typing import NDArray

from shcsnake import __version__, control
from shcsnake import contact as wall_contact
from shcsnake import energy as budget  # the energy accounts (`energy` is Eq. 20's sum)
from shcsnake._jit import kernel
from shcsnake.channels import Walls
from shcsnake.config import config_hash
from shcsnake.contact import PolyWalls
from shcsnake.control import motor, steering
from shcsnake.control.shc import N_KERNELS, controller_lambda
from shcsnake.dynamics import (
    Body,
    generalised_acceleration,
    generalised_acceleration_numpy,
    integrate,
    integrate_numpy,
    kinematics,
    link_states_numpy,
    mass_system,
    pack_body,
    solve_mass_system,
)
from shcsnake.fluid import drag_forces, drag_forces_numpy
from shcsnake.metrics import Readings, summarise
from shcsnake.robot import Robot
from shcsnake.seeds import key_rng

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "Run",
    "SimParams",
    "RunSpec",
    "SimulationError",
    "pack_run",
    "run_numpy",
    "series_columns",
    "simulate",
    "simulate_many",
]

STATUS_OK = 0
STATUS_DIVERGED = 1

#: Refuse runs whose recorded series would need more memory than this (bytes).
MAX_RECORD_BYTES = 2 * 1024**3


class SimulationError(ValueError):
    """Unusable simulation input (unknown controller, bad duration or weights)."""


class SimParams(NamedTuple):
    """Time stepping and the start of a run."""

    dt: float  # s
    n_steps: int
    substeps: int  # plant sub-steps per dt (contact.substeps)
    stiction: int  # contact.stiction: 0 explicit, 1 implicit (shcsnake.contact)
    decimation: int  # record every ``decimation`` steps
    max_speed: float  # |q̇| above this is divergence
    x0: float  # initial CM (m)
    y0: float
    vx0: float  # initial CM velocity (m/s; 0 in every experiment: they start at rest)
    vy0: float


class Workspace(NamedTuple):
    """Scratch arrays of one run, allocated once."""

    cs: NDArray[np.float64]  # (2, n) cos θ, sin θ
    xc: NDArray[np.float64]  # (n,) link centres and their velocities
    yc: NDArray[np.float64]
    vx: NDArray[np.float64]
    vy: NDArray[np.float64]
    fx: NDArray[np.float64]  # (n,) drag + contact force and torque per link
    fy: NDArray[np.float64]
    tau: NDArray[np.float64]
    fcx: NDArray[np.float64]  # (n,) contact force and torque per link
    fcy: NDArray[np.float64]
    tauc: NDArray[np.float64]
    mm: NDArray[np.float64]  # (n+2, n+2), (n+2,), (n, n): dynamics scratch
    rhs: NDArray[np.float64]
    hh: NDArray[np.float64]
    phi: NDArray[np.float64]  # (n−1,) joint angles, rates, torques, |u φ̇|
    phid: NDArray[np.float64]
    u: NDArray[np.float64]
    power: NDArray[np.float64]
    obs_x: NDArray[np.float64]  # (K,), (n−1,) what the controller reports
    obs_f: NDArray[np.float64]
    joint_energy: NDArray[np.float64]  # (n−1,) Σ |u_i φ̇_i| dt so far
    joint_energy_rec: NDArray[np.float64]  # (n−1,) the same at the last record
    counts: NDArray[np.float64]  # (n,) outline points in contact per link (sub-step)
    touch: NDArray[np.float64]  # (n,) 1 for the links that touched during the step
    damp: NDArray[np.float64]  # (n, 6) the implicit stiction step's C_i per link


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
def _workspace(n):
    z = np.zeros
    return Workspace(
        z((2, n)), z(n), z(n), z(n), z(n), z(n), z(n), z(n), z(n), z(n), z(n),
        z((n + 2, n + 2)), z(n + 2), z((n, n)), z(n - 1), z(n - 1), z(n - 1),
        z(n - 1), z(N_KERNELS), z(n - 1), z(n - 1), z(n - 1), z(n), z(n), z((n, 6)),
    )  # fmt: skip


@kernel
def _put(rec, r, c, values):
    """Write ``values`` into row r of ``rec`` from column c; return the next column."""
    for i in range(values.size):
        rec[r, c + i] = values[i]
    return c + values.size


@kernel
def _record(rec, r, t, q, ref, ws, z_t, power, energy, half_length):
    """Row r of the series (column order: :func:`series_columns`)."""
    n = half_length.size
    rec[r, 0] = t
    rec[r, 1] = q[n]
    rec[r, 2] = q[n + 1]
    c = _put(rec, r, 3, q[:n])
    c = _put(rec, r, c, ws.phi)
    c = _put(rec, r, c, ref)
    c = _put(rec, r, c, ws.u)
    c = _put(rec, r, c, ws.obs_x)
    c = _put(rec, r, c, ws.obs_f)
    rec[r, c] = z_t
    rec[r, c + 1] = power
    rec[r, c + 2] = energy
    xmin = 1e300
    xmax = -1e300
    for i in range(n):
        dx = half_length[i] * np.abs(ws.cs[0, i])
        if ws.xc[i] - dx < xmin:
            xmin = ws.xc[i] - dx
        if ws.xc[i] + dx > xmax:
            xmax = ws.xc[i] + dx
    rec[r, c + 3] = xmin
    rec[r, c + 4] = xmax
    for i in range(n - 1):
        ws.joint_energy_rec[i] = ws.joint_energy[i]


@numba.njit(cache=True)
def _initial_state(sp, ctrl, n):
    """The run's state at t = 0: q, q̇ (n+2,) (CM and its velocity; the links
    straight along +x), q̈, the sensors (:class:`shcsnake.contact.Sensors`), the
    family's state, the steering memory, φ*, φ̇* (n−1,) and the heading error e, ė,
    ë (3,)."""
    q = np.zeros(n + 2)
    qd = np.zeros(n + 2)
    q[n] = sp.x0
    q[n + 1] = sp.y0
    qd[n] = sp.vx0
    qd[n + 1] = sp.vy0
    return (q, qd, np.zeros(n + 2), wall_contact.init_sensors(n),
            control.init_state(ctrl, n - 1), steering.init_state(), np.zeros(n - 1),
            np.zeros(n - 1), np.zeros(3))  # fmt: skip


@kernel
def _energy_at(end, q, qd, ws, body, epar, walls, contact, load, acc):
    """The kinetic and the walls' elastic energy of the state (q, q̇) into the start
    (``end`` = 0) or end (1) accounts (:func:`shcsnake.energy.kinetic`). At the start
    the kinematics and contact of the state come first (the first step computes them
    again; the contact kernel has no other effect); the end takes the last step's."""
    n = body.kl.shape[0]
    if end == 0:
        kinematics(body.kl, q, qd, ws.cs, ws.xc, ws.yc, ws.vx, ws.vy)
        wall_contact.wall_forces(ws.xc, ws.yc, q[:n], ws.vx, ws.vy, qd[:n],
                                 body.half_length, body.half_width, walls, contact,
                                 ws.fcx, ws.fcy, ws.tauc, ws.counts, None,
                                 load)  # fmt: skip
    budget.kinetic(ws.vx, ws.vy, qd[:n], ws.cs, body.mass, epar.inertia, body.mu_n,
                   epar.lambda1, load, ws.counts, acc, end)  # fmt: skip


@numba.njit(cache=True, nogil=True)
def _run(sp, body, mot, ctrl, steer, contact, walls, epar, rng, rec):
    """One run: its state, scratch and energy accounts, the energies at the start,
    the time loop (:func:`_steps`) and the energies at the end. Returns (status, last
    step, steps in contact, rows, joint energy, energy accounts
    (:data:`shcsnake.energy.ACCOUNTS`)).

    rec : (n_steps // decimation + 1, len(series_columns)) NaN-filled output.
    """
    n = body.kl.shape[0]
    state = _initial_state(sp, ctrl, n)
    ws = _workspace(n)
    # the energy accounts (shcsnake.energy), apart from the state
    acc = np.zeros(len(budget.ACCOUNTS))
    load = np.zeros((n, wall_contact.N_PARTS))  # contact load parts
    q, qd = state[0], state[1]
    _energy_at(0, q, qd, ws, body, epar, walls, contact, load, acc)
    status, step, contact_steps, r = _steps(
        sp, body, mot, ctrl, steer, contact, walls, epar, rng, rec, state, ws, acc,
        load,
    )  # fmt: skip
    if status == STATUS_OK:  # the last step's kinematics and contact: the end
        _energy_at(1, q, qd, ws, body, epar, walls, contact, load, acc)
    return status, step, contact_steps, r, ws.joint_energy_rec, acc


@numba.njit(cache=True, nogil=True)
def _steps(sp, body, mot, ctrl, steer, contact, walls, epar, rng, rec, state, ws, acc,
           load):  # fmt: skip
    """The time loop from ``state`` (:func:`_initial_state`), with the workspace ``ws``,
    the energy accounts ``acc`` and the contact load parts ``load``. Returns (status,
    last step, steps in contact, rows).

    The records' arrays are unpacked once, here: taking an array out of a record
    inside the step loop would cost an atomic reference-count pair per use.
    """
    n = body.kl.shape[0]
    nj = n - 1
    dt = sp.dt
    h = dt / sp.substeps
    q, qd, qdd, sensors, cst, sst, ref, ref_d, err = state
    theta = q[:n]
    thetad = qd[:n]
    cs, xc, yc, vx, vy = ws.cs, ws.xc, ws.yc, ws.vx, ws.vy
    fx, fy, tau, fcx, fcy, tauc = ws.fx, ws.fy, ws.tau, ws.fcx, ws.fcy, ws.tauc
    phi, phid, u, power, joint_energy = ws.phi, ws.phid, ws.u, ws.power, ws.joint_energy
    counts, touch, damp = ws.counts, ws.touch, ws.damp
    mu_n, kirchhoff, lambda1 = body.mu_n, body.kirchhoff_links, epar.lambda1
    implicit = sp.stiction == 1
    l, kl, e1 = body.half_length, body.kl, body.half_width
    z_t = sensors.z_t  # (1,) z_T sensed on the previous step
    energy = 0.0
    contact_steps = 0
    status = STATUS_OK
    r = 0
    step = 0
    for step in range(sp.n_steps + 1):
        t = step * dt
        # 1. controller output: heading error (Eqs. 2-3), joint reference
        steering.heading_error(steer, sst, theta, thetad, q[n], q[n + 1], dt, err)
        control.reference(ctrl, cst, sst, err, t, ref, ref_d)
        # 2. plant: kinematics, contact (Eq. 23), drag, PD torques (Eq. 5), q̈, Euler
        for sub in range(sp.substeps):
            kinematics(kl, q, qd, cs, xc, yc, vx, vy)
            if implicit:  # the ramp's damping matrices too (contact.stiction)
                wall_contact.wall_forces(
                    xc, yc, theta, vx, vy, thetad, l, e1, walls, contact, fcx, fcy,
                    tauc, counts, damp, load,
                )  # fmt: skip
            else:
                wall_contact.wall_forces(
                    xc, yc, theta, vx, vy, thetad, l, e1, walls, contact, fcx, fcy,
                    tauc, counts, None, load,
                )  # fmt: skip
            wall_contact.feel(counts, touch)
            drag_forces(cs, vx, vy, thetad, body, fx, fy, tau)
            for i in range(n):
                fx[i] += fcx[i]
                fy[i] += fcy[i]
                tau[i] += tauc[i]
            p_sub = motor.pd_torques(
                mot, theta, thetad, ref, ref_d, phi, phid, u, power
            )
            energy += p_sub * h
            if step % sp.decimation == 0 and sub == 0:
                control.observe(ctrl, cst, ws.obs_x, ws.obs_f)
                _record(rec, r, t, q, ref, ws, z_t[0], p_sub, energy - p_sub * h, l)
                r += 1
            if step == sp.n_steps:
                break
            for i in range(nj):
                joint_energy[i] += power[i] * h
            if implicit:  # (M + h D) q̈ = f: linearised backward Euler of the ramp
                mass_system(cs, thetad, body, fx, fy, tau, u, ws)
                wall_contact.add_stiction_damping(ws.mm, cs, kl, damp, h)
                solve_mass_system(ws, body, qdd)
            else:
                generalised_acceleration(cs, thetad, body, fx, fy, tau, u, ws, qdd)
            if not integrate(q, qd, qdd, h, sp.max_speed):
                status = STATUS_DIVERGED
                break
            budget.step_work(cs, vx, vy, qd, qdd, u, fx, fy, tau, fcx, fcy, tauc, kl,
                             mu_n, lambda1, kirchhoff, load, counts, damp, h,
                             acc)  # fmt: skip
        if status != STATUS_OK or step == sp.n_steps:
            break
        # 3. controller state: steering memory, the family's own state, the sensors
        steering.advance(sst, err, qdd, n, dt)
        control.advance(ctrl, cst, sensors, dt, ref, ref_d, rng)
        wall_contact.sense(sensors, touch, fcx, fcy)
        if z_t[0] > 0.0:
            contact_steps += 1
    return status, step, contact_steps, r


# ---- Python side ---------------------------------------------------------------------


class RunSetup(NamedTuple):
    """The records every run of a config shares, built once per batch of runs
    (:func:`run_setup`) and passed down: to the packing, each run's summary and
    its experiment's ``finish`` (through :attr:`Run.setup`)."""

    robot: Robot
    readings: Readings
    config_hash: str


def run_setup(cfg: dict[str, Any]) -> RunSetup:
    """The :class:`RunSetup` of ``cfg``: its robot, metric readings and hash."""
    return RunSetup(Robot.from_config(cfg), Readings.from_config(cfg), config_hash(cfg))


@dataclass
class Run:
    """One simulation: identity, status, SPEC §5 summary and (optionally) the time
    series; ``setup``, the records of the config it ran under."""

    controller: str
    environment: str
    duration: float
    status: str
    summary: dict[str, Any]
    series: pd.DataFrame | None = None
    seed_key: tuple[int, ...] = ()
    meta: dict[str, Any] = field(default_factory=dict)
    setup: RunSetup | None = None


class Packed(NamedTuple):
    """Everything :func:`_run` takes, packed from the config (see :func:`pack_run`)."""

    sim: SimParams
    body: Body
    motor: motor.MotorParams
    controller: Any  # the family's Params
    steering: steering.SteeringParams
    contact: wall_contact.ContactParams
    walls: Walls | PolyWalls
    energy: budget.EnergyParams


_OPEN_WATER = Walls(np.zeros(0), np.zeros(0), np.zeros(0))


@dataclass(frozen=True)
class RunSpec:
    """Where one run takes place and with what (the arguments of :func:`simulate`)."""

    walls: Walls | PolyWalls | None = None
    environment: str = "open"
    start: tuple[float, float] = (0.0, 0.0)
    velocity: tuple[float, float] = (0.0, 0.0)  # initial CM velocity, body translating
    steering: bool = True
    seed_key: tuple[int, ...] = ()
    weights: NDArray[np.float64] | None = None
    rho: NDArray[np.float64] | None = None
    path: NDArray[np.float64] | None = None  # (m, 2) centre line to steer along


def _check_run(cfg: dict[str, Any], controller: str, duration: float) -> SimParams:
    if controller not in cfg["controllers"]:
        raise SimulationError(
            f"unknown controller '{controller}' (choose from "
            f"{', '.join(cfg['controllers'])})"
        )
    if not (np.isfinite(duration) and duration > 0):
        raise SimulationError(
            f"duration must be a positive number of seconds, got {duration}"
        )
    family = cfg["controllers"][controller]["family"]
    if family not in control.FAMILIES:
        raise SimulationError(f"controller '{controller}': unknown family '{family}'")
    dt = cfg["sim"]["dt"]
    sp = SimParams(
        dt=float(dt),
        n_steps=int(round(duration / dt)),
        substeps=int(cfg["contact"]["substeps"]),
        stiction=wall_contact.stiction_mode(cfg["contact"]),
        decimation=int(cfg["sim"]["decimation"]),
        max_speed=float(cfg["sim"]["max_speed"]),
        x0=0.0,
        y0=0.0,
        vx0=0.0,
        vy0=0.0,
    )
    rec_bytes = (sp.n_steps // sp.decimation + 1) * len(series_columns()) * 8
    if rec_bytes > MAX_RECORD_BYTES:
        raise SimulationError(
            f"a {duration:g} s run would record {rec_bytes / 1024**3:.1f} GiB of time "
            f"series (limit {MAX_RECORD_BYTES / 1024**3:.0f} GiB): shorten the run or "
            "raise sim.decimation"
        )
    return sp


def _pack_spec(
    cfg: dict[str, Any], controller: str, base: Packed, spec: RunSpec
) -> Packed:
    """``base`` with the records that differ from run to run: start, controller
    (its weights), steering and walls."""
    cspec = cfg["controllers"][controller]
    family = cspec["family"]
    try:
        ctrl = control.FAMILIES[family].pack(
            cfg, cspec, weights=spec.weights, rho=spec.rho
        )
    except ValueError as exc:
        raise SimulationError(f"controller '{controller}': {exc}") from None
    walls = spec.walls
    if walls is None:
        walls = _OPEN_WATER
    elif not isinstance(
        walls, PolyWalls
    ):  # those are built contiguous, once per channel
        walls = Walls(*(np.ascontiguousarray(a, dtype=float) for a in walls))
    return base._replace(
        sim=base.sim._replace(
            x0=float(spec.start[0]),
            y0=float(spec.start[1]),
            vx0=float(spec.velocity[0]),
            vy0=float(spec.velocity[1]),
        ),
        controller=ctrl,
        steering=steering.pack(cfg, family, spec.steering, spec.path),
        walls=walls,
    )


def pack_run(
    cfg: dict[str, Any], controller: str, duration: float, **spec: Any
) -> Packed:
    """Validate a run's inputs and pack them into the records of :func:`_run`.

    ``spec``: the fields of :class:`RunSpec` (``steering_on`` for ``steering``).
    """
    if "steering_on" in spec:
        spec["steering"] = spec.pop("steering_on")
    return _pack_many(cfg, controller, duration, [RunSpec(**spec)])[0]


def _pack_many(
    cfg: dict[str, Any],
    controller: str,
    duration: float,
    specs: list[RunSpec],
    robot: Robot | None = None,
) -> list[Packed]:
    sp = _check_run(cfg, controller, duration)
    base = Packed(
        sim=sp,
        body=pack_body(cfg, robot),
        motor=motor.pack(cfg),
        controller=None,
        steering=None,
        contact=wall_contact.pack(cfg["contact"]),
        walls=_OPEN_WATER,
        energy=budget.pack(cfg, robot),
    )
    return [_pack_spec(cfg, controller, base, s) for s in specs]


def _rng(cfg: dict[str, Any], seed_key: tuple[int, ...]) -> np.random.Generator:
    """The run's generator: ``SeedSequence(cfg seed, spawn_key=seed_key)``."""
    return key_rng(cfg["seed"], seed_key)


def simulate(
    cfg: dict[str, Any],
    controller: str,
    duration: float,
    *,
    record: bool = True,
    **spec: Any,
) -> Run:
    """Simulate ``controller`` for ``duration`` seconds.

    Parameters
    ----------
    cfg : validated config (``shcsnake.config.load_config``).
    controller : a key of ``cfg["controllers"]``.
    duration : simulated time (s), > 0.
    record : keep the time series (every ``sim.decimation`` steps).
    **spec : the fields of :class:`RunSpec`:
        walls (``shcsnake.channels.Walls`` or None: open water); environment (label
        stored with the run: ``open``, ``straight:0.30``, ``uneven:17``); start (initial
        CM, m; the robot starts straight along +x); velocity (initial CM velocity,
        m/s, every link translating with it; default at rest); steering (heading
        control, off in uneven channels, SPEC §3); seed_key (spawn key of the run's
        ``SeedSequence(cfg["seed"], spawn_key=seed_key)``, made by
        ``shcsnake.seeds.spawn_key``); weights (λ 5 × 4 of an SHC
        controller; required for the learned controllers, which
        ``shcsnake.weights.read_weights`` reads; overrides the others' λ); rho (18 × 18
        inhibition matrix overriding Eqs. 9–10).
    """
    return simulate_many(cfg, controller, duration, [RunSpec(**spec)], record=record)[0]


def simulate_many(
    cfg: dict[str, Any],
    controller: str,
    duration: float,
    specs: list[RunSpec],
    *,
    threads: int = 1,
    record: bool = True,
    setup: RunSetup | None = None,
) -> list[Run]:
    """Independent runs of one controller, each exactly as :func:`simulate` makes it.

    ``setup``: the config's :class:`RunSetup` when the caller has it (built here
    otherwise, once for the batch).

    The compiled loops release the GIL, so ``threads`` > 1 runs them concurrently in
    one process (a thread pool over the runs: the same arithmetic per run, whatever
    the thread count or the order the runs finish in). Results are in ``specs`` order.
    """
    if int(threads) != threads or threads < 1:
        raise SimulationError(f"threads must be an integer >= 1, got {threads!r}")
    setup = run_setup(cfg) if setup is None else setup
    packs = _pack_many(cfg, controller, duration, list(specs), setup.robot)
    cols = series_columns(packs[0].body.kl.shape[0]) if packs else []
    recs = [np.full((p.sim.n_steps // p.sim.decimation + 1, len(cols)), np.nan)
            for p in packs]  # fmt: skip
    rngs = [_rng(cfg, s.seed_key) for s in specs]

    def one(i: int) -> tuple[Any, ...]:
        return _run(*packs[i], rngs[i], recs[i])

    if threads == 1 or len(packs) < 2:
        outs = [one(i) for i in range(len(packs))]
    else:
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(max_workers=int(threads)) as pool:
            outs = list(pool.map(one, range(len(packs))))
    return [
        _finish(cfg, setup, controller, duration, s, p, rec, out, cols, record)
        for s, p, rec, out in zip(specs, packs, recs, outs, strict=True)
    ]


def _finish(
    cfg, setup, controller, duration, spec, packed, rec, out, cols, record
) -> Run:
    """The :class:`Run` of one finished loop: status, SPEC §5 summary, series."""
    status, last, contact_steps, r, joint_energy, accounts = out
    rows = rec[:r]
    series = None
    if record:
        import pandas as pd

        series = pd.DataFrame(rows, columns=cols)
    status_s = "ok" if status == STATUS_OK else "diverged"
    summary = summarise(
        series if record else dict(zip(cols, rows.T, strict=True)),
        status=status_s,
        m_total=packed.body.total_mass,
        gravity=cfg["sim"]["gravity"],
        cot_late_start=cfg["metrics"]["cot_late_start"],
        steady_fraction=cfg["metrics"]["steady_fraction"],
        contact_fraction=contact_steps / max(last, 1),
        readings=setup.readings,
    )
    summary["joint_energy"] = [float(e) for e in joint_energy]
    summary["energy"] = budget.accounts(accounts if status_s == "ok" else None)
    if status_s == "diverged":
        summary["reason"] = (
            f"diverged at t = {last * packed.sim.dt:.3f} s (controller {controller}, "
            f"environment {spec.environment}, seed_key {tuple(spec.seed_key)})"
        )
    meta = {"config_hash": setup.config_hash, "version": __version__}
    cspec = cfg["controllers"][controller]
    if cspec["family"] == "shc":
        meta["lambda"] = controller_lambda(cfg, cspec, spec.weights).tolist()
    return Run(
        controller=controller,
        environment=spec.environment,
        duration=float(duration),
        status=status_s,
        summary=summary,
        series=series,
        seed_key=tuple(spec.seed_key),
        meta=meta,
        setup=setup,
    )


# ---- the same loop from the NumPy twins (test reference) ------------------------------


def run_numpy(
    packed: Packed,
    rng: np.random.Generator,
    accounts: NDArray[np.float64] | None = None,
) -> NDArray[np.float64]:
    """Every step of :func:`_run` from the kernels' plain-NumPy twins; returns ``rec``.

    Slow (~1 ms per step): for tests over a few hundred steps. Records every step
    whatever ``sim.decimation`` says; the row layout is :func:`series_columns`.
    ``accounts`` ((len(shcsnake.energy.ACCOUNTS),), zeros), if given, receives the
    energy accounts from their twins.
    """
    sp, body, mot, ctrl, steer, contact, walls, epar = packed
    n = body.kl.shape[0]
    nj = n - 1
    h = sp.dt / sp.substeps
    q, qd = np.zeros(n + 2), np.zeros(n + 2)
    q[n], q[n + 1] = sp.x0, sp.y0
    qd[n], qd[n + 1] = sp.vx0, sp.vy0
    cst = control.twin(ctrl, "init_state")(ctrl, nj)
    sst = steering.init_state.py_func()
    ref, ref_d = np.zeros(nj), np.zeros(nj)
    obs_x, obs_f = np.zeros(N_KERNELS), np.zeros(nj)
    sensors = wall_contact.init_sensors_numpy(n)
    counts, touch, damp = np.zeros(n), np.zeros(n), np.zeros((n, 6))
    load = np.zeros((n, wall_contact.N_PARTS))
    acc = np.zeros(len(budget.ACCOUNTS)) if accounts is None else accounts
    rows, energy = [], 0.0
    for step in range(sp.n_steps + 1):
        t = step * sp.dt
        err = steering.heading_error_numpy(
            steer, sst, q[:n], qd[:n], q[n], q[n + 1], sp.dt
        )
        control.twin(ctrl, "reference")(ctrl, cst, sst, err, t, ref, ref_d)
        for sub in range(sp.substeps):
            xc, yc, vx, vy = link_states_numpy(q[:n], qd, q[n:], body.kl)
            fcx, fcy, tauc, _ = wall_contact.wall_forces_numpy(
                xc, yc, q[:n], vx, vy, qd[:n], body.half_length, body.half_width,
                walls, contact, counts=counts, damp=damp, load=load,
            )  # fmt: skip
            touch[counts > 0] = 1.0
            fx, fy, tau = drag_forces_numpy(q[:n], vx, vy, qd[:n], body)
            phi, _, u = motor.pd_torques_numpy(mot, q[:n], qd[:n], ref, ref_d)
            power = float(np.sum(np.abs(u * np.diff(qd[:n]))))
            if sub == 0:
                control.twin(ctrl, "observe")(ctrl, cst, obs_x, obs_f)
                half = body.half_length * np.abs(np.cos(q[:n]))
                rows.append(np.concatenate([
                    [t, q[n], q[n + 1]], q[:n], phi, ref, u, obs_x, obs_f,
                    [sensors.z_t[0], power, energy, np.min(xc - half), np.max(xc + half)],
                ]))  # fmt: skip
            energy += power * h
            if (step == 0 and sub == 0) or step == sp.n_steps:
                end = int(step == sp.n_steps)
                t_body, t_fluid, pe = budget.kinetic_numpy(q[:n], qd, body, epar, load)
                acc[budget.KE + end] = t_body
                acc[budget.KE_FLUID + end] = t_fluid
                acc[budget.PE_WALL + end] = pe
            if step == sp.n_steps:
                break
            pos, neg = budget.motor_work_numpy(u, np.diff(qd[:n]), h)
            acc[budget.E_MOTOR_POS] += pos
            acc[budget.E_MOTOR_NEG] += neg
            extra = None
            if sp.stiction == 1:
                extra = wall_contact.stiction_damping_numpy(q[:n], body.kl, damp, h)
            qdd = generalised_acceleration_numpy(
                q[:n], qd[:n], body.kl, body.mass, body.mu_n, body.j_total,
                fx + fcx, fy + fcy, tau + tauc, u, damping=extra,
            )  # fmt: skip
            theta0, qd0 = q[:n].copy(), qd.copy()
            if not integrate_numpy(q, qd, qdd, h, sp.max_speed):
                return np.array(rows)
            budget.add_numpy(acc, budget.step_work_numpy(
                theta0, qd0, qd, qdd, u, body, epar, (fcx, fcy, tauc), load, h,
                stiction_damping=extra,
            ))  # fmt: skip
        if step == sp.n_steps:
            break
        steering.advance_numpy(sst, err, qdd, n, sp.dt)
        control.twin(ctrl, "advance")(ctrl, cst, sensors, sp.dt, ref, ref_d, rng)
        wall_contact.sense_numpy(sensors, touch, fcx, fcy)
        touch[:] = 0.0
    return np.array(rows)
