"""Learned SHC gait: gradient descent on the weight parameters (§2.2.6, SPEC §6).

The 20 parameters are ``lam[i, k]`` = λ_{k+1} of joint i+1 (joint 1 = tail … joint 5 =
anterior; columns [λ1, λ2, λ3, λ4] of Eq. (13)). Each cost evaluation is a
``learning.duration`` (10 s) open-water run of ``learning.controller`` (SHC (+T)) with
those weights, scored by Eq. (21)::

    cost = w_cot |COT| - w_v v_avg          (w_cot = w_v = 5000)

The gradient is approximated by central finite differences and the weights follow
Eq. (22), λ ← λ − η ∇cost, until max|Δλ| ≤ tolerance (SPEC §6) or an iteration cap.

Two layers:

* :func:`descend` is the generic, simulator-free descent (tested on quadratics).
* :func:`learn` wires it to :func:`shcsnake.sim.simulate`, a process pool, a progress
  bar, a checkpoint (written after every iteration, resumable), ``iterations.parquet``
  and ``weights.json``.

The weight analyses of Figures 6–7 (Eqs. (24)–(27)) are in
:mod:`shcsnake.control.weight_phases`.

See ``docs/learning.md`` for the method, seeding, resume rules and conventions.
"""

from __future__ import annotations

import contextlib
import copy
import math
import multiprocessing
import re
import sys
import warnings
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa

from shcsnake._fixed import fixed_norm
from shcsnake.io import atomic_path, output_set, read_parquet_metadata, write_parquet
from shcsnake.seeds import spawn_key
from shcsnake.weights import json_float, write_weights
from shcsnake.weights import read_weights as load_weights

__all__ = [
    "CHECKPOINT",
    "COT_PENALTY",
    "LEARN_KEY",
    "IterationRecord",
    "LearnResult",
    "descend",
    "eq21_cost",
    "frame_to_records",
    "lambda_columns",
    "learn",
    "learning_hash",
    "load_weights",
    "parallel_map",
    "read_iterations",
    "records_to_frame",
]

#: Spawn key of every learning evaluation, ``simulate(..., seed_key=LEARN_KEY)``: the
#: learning namespace of :mod:`shcsnake.seeds`, ``(4,)``. The same key for all
#: evaluations gives common random numbers (CRN): the SHC noise realisation is identical
#: at λ + h e_k and λ − h e_k, so the finite difference sees only the effect of the
#: weights.
LEARN_KEY = spawn_key("learning")

#: Values of ``learning.cot_norm`` (the first is the default): ‖COT‖ of Eq. (21) as the
#: Euclidean norm of the per-joint COTs, or as the scalar |COT| (SPEC's first choice).
COT_NORMS = ("joint_l2", "scalar")

#: COT substituted in Eq. (21) when a run's COT is undefined (NaN: net progress ≤ 0,
#: SPEC §5) or the run diverged. Typical COT values are ≈ 0.1, so this is a large but
#: finite penalty (cost ≈ 5000 × 10 = 5e4 against ≈ −1000 for a swimming robot).
COT_PENALTY = 10.0

#: λ per joint: [λ1, λ2, λ3, λ4] of Eq. (13). The number of joints is the robot's
#: (``Robot.n - 1``; the shape of λ is (joints, 4)).
N_LAMBDA = 4

#: The checkpoint in the output directory: the iterations so far, rewritten after every
#: iteration. It is not an output (Snakemake deletes the outputs of a failed or killed
#: job, never this file), so a rerun resumes from it.
CHECKPOINT = "iterations.checkpoint.parquet"


def lambda_columns(n_joints: int, prefix: str = "lambda") -> list[str]:
    """Names of the 4 ``n_joints`` λ columns, joint-major: ``lambda1_joint1 …
    lambda4_joint{n_joints}`` (20 for the paper's five joints).

    The order is ``lam.ravel()`` of the (joints, 4) array: joint 1 (tail) λ1..λ4 first.

    >>> lambda_columns(5)[:5]
    ['lambda1_joint1', 'lambda2_joint1', 'lambda3_joint1', 'lambda4_joint1', 'lambda1_joint2']
    """
    return [
        f"{prefix}{k}_joint{i}"
        for i in range(1, n_joints + 1)
        for k in range(1, N_LAMBDA + 1)
    ]


def _n_joints(cfg: Mapping[str, Any]) -> int:
    """The joints of the robot of ``cfg`` (links − 1)."""
    return len(cfg["robot"]["half_length"]) - 1


# --------------------------------------------------------------------------- descent


@dataclass(frozen=True)
class IterationRecord:
    """One descent iteration.

    Attributes
    ----------
    iteration : int
        0-based; iteration k is evaluated at λ_k (after k updates, λ_0 = start).
    lam : ndarray
        λ_k, the parameters *before* this iteration's update (shape of ``lam0``).
    cost, v_avg, cot : float
        Eq. (21) cost, mean speed (m/s) and COT at λ_k (the learning curve).
    grad : ndarray
        Central finite-difference gradient at λ_k (shape of ``lam0``).
    grad_norm : float
        Euclidean norm of ``grad``.
    max_step : float
        max|Δλ| = η max|grad|, the stop criterion.
    n_penalized : int
        Evaluations of this iteration (of 2N + 1) whose COT or v_avg was not finite,
        i.e. scored with :data:`COT_PENALTY`.
    """

    iteration: int
    lam: np.ndarray
    cost: float
    v_avg: float
    cot: float
    grad: np.ndarray
    grad_norm: float
    max_step: float
    n_penalized: int = 0


@dataclass(frozen=True)
class LearnResult:
    """Outcome of :func:`descend` / :func:`learn`.

    ``lam``, ``cost``, ``v_avg`` and ``cot`` belong to the last *evaluated* iteration
    (the final update, at most ``tolerance`` in size when converged, is not applied),
    so the stored weights and their performance always match.
    """

    lam: np.ndarray
    cost: float
    v_avg: float
    cot: float
    iterations: int
    converged: bool
    records: tuple[IterationRecord, ...]

    @property
    def history(self) -> pd.DataFrame:
        """The records as a DataFrame (see :func:`records_to_frame`)."""
        return records_to_frame(self.records)


CostFn = Callable[[np.ndarray], tuple[float, float, float]]
MapFn = Callable[..., Iterable[Any]]


def _validate_lam0(lam0: Any) -> np.ndarray:
    lam = np.array(lam0, dtype=np.float64)
    if lam.size == 0 or not np.all(np.isfinite(lam)):
        raise ValueError(
            f"lam0 must be a non-empty finite array, got shape {lam.shape}: {lam0!r}"
        )
    return lam


def _stencil(lam: np.ndarray, h: float) -> list[np.ndarray]:
    """[λ, λ + h e_0, λ − h e_0, λ + h e_1, …]: 2N + 1 points, in this fixed order."""
    points = [lam.copy()]
    flat = lam.ravel()
    for k in range(flat.size):
        for sign in (1.0, -1.0):
            p = flat.copy()
            p[k] = flat[k] + sign * h
            points.append(p.reshape(lam.shape))
    return points


def _finite(x: float) -> bool:
    return isinstance(x, int | float | np.floating) and math.isfinite(x)


def descend(
    cost_fn: CostFn,
    lam0: Any,
    *,
    learning_rate: float,
    fd_step: float,
    tolerance: float,
    max_iterations: int,
    map_fn: MapFn = map,
    start: LearnResult | Sequence[IterationRecord] | None = None,
    on_iteration: Callable[[IterationRecord, tuple[IterationRecord, ...]], None]
    | None = None,
) -> LearnResult:
    """Gradient descent with central finite differences, Eq. (22).

    Each iteration evaluates ``cost_fn`` at the 2N + 1 points λ, λ ± h e_k (one
    ``map_fn`` call, results in input order), sets g_k = (c⁺_k − c⁻_k)/(2h) and
    Δλ = −η g. It stops at the first iteration with max|Δλ| ≤ ``tolerance``
    (converged; that final step is not applied) or after ``max_iterations``
    iterations.

    Parameters
    ----------
    cost_fn : callable(lam) -> (cost, v_avg, cot)
        Must be picklable when ``map_fn`` runs in other processes.
    lam0 : array_like(float)
        Starting parameters, any shape (N entries); (5, 4) for the SHC weights.
    learning_rate : float
        η_learn of Eq. (22).
    fd_step : float
        h > 0 of the central difference.
    tolerance : float
        Stop when max|Δλ| ≤ tolerance.
    max_iterations : int
        Cap on the total number of iterations, resumed ones included (≥ 0).
    map_fn : callable(fn, iterable) -> iterable, optional(default=map)
        Evaluation map, e.g. ``ProcessPoolExecutor.map``; must keep input order.
    start : LearnResult or sequence of IterationRecord, optional
        Earlier iterations to resume from. The run continues exactly as an
        uninterrupted one would: λ = λ_last − η g_last. Records past the first
        converged one or beyond ``max_iterations`` are dropped.
    on_iteration : callable(record, records), optional
        Called after every new iteration (e.g. to checkpoint).

    Returns
    -------
    LearnResult

    Examples
    --------
    >>> res = descend(lambda x: (float(0.5 * (x[0] - 2) ** 2), 0.0, 0.0), [0.0],
    ...               learning_rate=0.5, fd_step=0.1, tolerance=1e-3, max_iterations=50)
    >>> res.converged, round(float(res.lam[0]), 3)
    (True, 1.998)
    """
    lam = _validate_lam0(lam0)
    if not fd_step > 0:
        raise ValueError(f"fd_step must be > 0, got {fd_step!r}")
    if not learning_rate > 0:
        raise ValueError(f"learning_rate must be > 0, got {learning_rate!r}")
    if not tolerance >= 0:
        raise ValueError(f"tolerance must be >= 0, got {tolerance!r}")
    if int(max_iterations) != max_iterations or max_iterations < 0:
        raise ValueError(
            f"max_iterations must be an integer >= 0, got {max_iterations!r}"
        )
    max_iterations = int(max_iterations)
    records = _resumed(start, lam.shape, max_iterations, tolerance)
    converged = bool(records) and records[-1].max_step <= tolerance
    if records and not converged:
        last = records[-1]
        lam = last.lam - learning_rate * last.grad
    while not converged and len(records) < max_iterations:
        rec = _iteration(cost_fn, map_fn, lam, fd_step, learning_rate, len(records))
        records.append(rec)
        if on_iteration is not None:
            on_iteration(rec, tuple(records))
        if rec.max_step <= tolerance:
            converged = True
        else:
            lam = lam - learning_rate * rec.grad
    return _result(records, lam, converged)


def _resumed(
    start: LearnResult | Sequence[IterationRecord] | None,
    shape: tuple[int, ...],
    max_iterations: int,
    tolerance: float,
) -> list[IterationRecord]:
    """The records a descent resumes from: up to the first converged one and the cap."""
    prior = start.records if isinstance(start, LearnResult) else tuple(start or ())
    records: list[IterationRecord] = []
    for rec in prior[:max_iterations]:
        if rec.lam.shape != shape:
            raise ValueError(
                f"start record {rec.iteration} has lam of shape {rec.lam.shape}, "
                f"expected {shape}"
            )
        records.append(rec)
        if rec.max_step <= tolerance:
            break
    for k, rec in enumerate(records):
        if rec.iteration != k:
            raise ValueError(
                f"start records must be iterations 0, 1, 2, …; record {k} is "
                f"iteration {rec.iteration}"
            )
    return records


def _iteration(
    cost_fn: CostFn,
    map_fn: MapFn,
    lam: np.ndarray,
    fd_step: float,
    learning_rate: float,
    k: int,
) -> IterationRecord:
    """Iteration k: the cost at the stencil, the central differences and Eq. (22)'s step."""
    points = _stencil(lam, fd_step)
    results = list(map_fn(cost_fn, points))
    if len(results) != len(points):
        raise RuntimeError(
            f"map_fn returned {len(results)} results for {len(points)} points"
        )
    costs = np.array([float(r[0]) for r in results])
    if not np.all(np.isfinite(costs)):
        bad = int(np.flatnonzero(~np.isfinite(costs))[0])
        raise RuntimeError(
            f"cost_fn returned a non-finite cost {costs[bad]} at {points[bad]!r}"
        )
    n_pen = sum(1 for r in results if not (_finite(r[1]) and _finite(r[2])))
    grad = ((costs[1::2] - costs[2::2]) / (2.0 * fd_step)).reshape(lam.shape)
    return IterationRecord(
        iteration=k,
        lam=lam.copy(),
        cost=float(costs[0]),
        v_avg=float(results[0][1]),
        cot=float(results[0][2]),
        grad=grad,
        grad_norm=fixed_norm(grad),  # fixed order (shcsnake._fixed)
        max_step=float(np.max(np.abs(learning_rate * grad))),
        n_penalized=int(n_pen),
    )


def _result(
    records: list[IterationRecord], lam: np.ndarray, converged: bool
) -> LearnResult:
    if records:
        last = records[-1]
        return LearnResult(
            lam=last.lam.copy(),
            cost=last.cost,
            v_avg=last.v_avg,
            cot=last.cot,
            iterations=len(records),
            converged=converged,
            records=tuple(records),
        )
    return LearnResult(
        lam=lam.copy(),
        cost=math.nan,
        v_avg=math.nan,
        cot=math.nan,
        iterations=0,
        converged=False,
        records=(),
    )


# ---------------------------------------------------------------- history <-> frame

_SCALAR_COLUMNS = [
    "iteration",
    "cost",
    "v_avg",
    "cot",
    "grad_norm",
    "max_step",
    "n_penalized",
]


def records_to_frame(records: Sequence[IterationRecord]) -> pd.DataFrame:
    """One row per iteration: ``iteration, cost, v_avg, cot, grad_norm, max_step,
    n_penalized``, the ``lambda{k}_joint{i}`` (λ at which the row was evaluated) and
    the ``grad_lambda{k}_joint{i}`` (its gradient), 20 each for five joints. Records
    must hold λ arrays of one shape (joints, 4)."""
    shape = records[0].lam.shape if records else (0, N_LAMBDA)
    n = shape[0]
    lam_cols, grad_cols = lambda_columns(n), lambda_columns(n, "grad_lambda")
    rows = []
    for r in records:
        if r.lam.shape != shape or shape[1:] != (N_LAMBDA,):
            raise ValueError(
                f"records_to_frame needs ({n}, {N_LAMBDA}) lam, got {r.lam.shape}"
            )
        row = {
            "iteration": r.iteration,
            "cost": r.cost,
            "v_avg": r.v_avg,
            "cot": r.cot,
            "grad_norm": r.grad_norm,
            "max_step": r.max_step,
            "n_penalized": r.n_penalized,
        }
        row.update(zip(lam_cols, r.lam.ravel().tolist(), strict=True))
        row.update(zip(grad_cols, r.grad.ravel().tolist(), strict=True))
        rows.append(row)
    df = pd.DataFrame(rows, columns=_SCALAR_COLUMNS + lam_cols + grad_cols)
    df = df.astype(dict.fromkeys(lam_cols + grad_cols, "float64"))
    return df.astype(
        {
            "iteration": "int64",
            "n_penalized": "int64",
            "cost": "float64",
            "v_avg": "float64",
            "cot": "float64",
            "grad_norm": "float64",
            "max_step": "float64",
        }
    )


def frame_to_records(df: pd.DataFrame) -> tuple[IterationRecord, ...]:
    """Inverse of :func:`records_to_frame` (bit-exact for float64)."""
    n = sum(1 for c in df.columns if re.fullmatch(r"lambda1_joint\d+", str(c)))
    lam_cols, grad_cols = lambda_columns(n), lambda_columns(n, "grad_lambda")
    missing = [c for c in _SCALAR_COLUMNS + lam_cols + grad_cols if c not in df]
    if missing or not n:
        raise ValueError(f"iterations table lacks columns {missing or ['lambda*']}")
    lam = df[lam_cols].to_numpy(np.float64).reshape(-1, n, N_LAMBDA)
    grad = df[grad_cols].to_numpy(np.float64).reshape(-1, n, N_LAMBDA)
    return tuple(
        IterationRecord(
            iteration=int(row.iteration),
            lam=lam[j].copy(),
            cost=float(row.cost),
            v_avg=float(row.v_avg),
            cot=float(row.cot),
            grad=grad[j].copy(),
            grad_norm=float(row.grad_norm),
            max_step=float(row.max_step),
            n_penalized=int(row.n_penalized),
        )
        for j, row in enumerate(df.itertuples(index=False))
    )


# ------------------------------------------------------------------------ simulator


def eq21_cost(
    v_avg: float, cot: float, *, cot_weight: float, velocity_weight: float
) -> float:
    """Eq. (21): ``cot_weight·|COT| − velocity_weight·v_avg``.

    A non-finite COT (undefined: net progress ≤ 0) is replaced by :data:`COT_PENALTY`
    and a non-finite v_avg by 0, so the cost stays finite.

    >>> round(eq21_cost(0.28, 0.088, cot_weight=5000.0, velocity_weight=5000.0), 6)
    -960.0
    """
    c = abs(cot) if math.isfinite(cot) else COT_PENALTY
    v = v_avg if math.isfinite(v_avg) else 0.0
    return float(cot_weight * c - velocity_weight * v)


class SimulatorCost:
    """Picklable Eq. (21) cost of one open-water run (the evaluation of :func:`learn`).

    ``SimulatorCost(cfg)(lam) -> (cost, v_avg, cot)`` runs
    ``simulate(cfg, learning.controller, learning.duration, seed_key=LEARN_KEY,
    weights=lam, record=False)``. A diverged run is scored like an undefined COT
    (v_avg and cot are then reported as NaN).
    """

    def __init__(self, cfg: Mapping[str, Any]):
        self.cfg = copy.deepcopy(dict(cfg))
        lc = self.cfg["learning"]
        self.controller = str(lc["controller"])
        self.duration = float(lc["duration"])
        self.cot_weight = float(lc["cost_cot_weight"])
        self.velocity_weight = float(lc["cost_velocity_weight"])
        self.cot_norm = str(lc.get("cot_norm", COT_NORMS[0]))
        from shcsnake.sim import run_setup

        self.setup = run_setup(self.cfg)  # robot, readings, hash: once per learning

    def cot_term(self, summary: Mapping[str, Any]) -> float:
        """‖COT‖ of Eq. (21) under ``learning.cot_norm`` (SPEC §10).

        ``scalar``: the run's COT (Eq. 20). ``joint_l2``: the Euclidean norm of the
        per-joint COTs (:func:`shcsnake.metrics.joint_cot`).
        """
        cot = float(summary["cot"])
        if self.cot_norm == "scalar" or not math.isfinite(cot):
            return cot
        from shcsnake.metrics import INTEGRAL_COLUMNS, Integrals, joint_cot

        ig = Integrals(*(summary["integrals"][c] for c in INTEGRAL_COLUMNS[:7]))
        per_joint = joint_cot(
            ig,
            summary["joint_energy"],
            self.setup.robot.total_mass,
            self.cfg["sim"]["gravity"],
            self.setup.readings.cot_distance,
        )
        return fixed_norm(per_joint)  # Eq. (21): ‖COT‖, joint L2, fixed order (_fixed)

    def __call__(self, lam: np.ndarray) -> tuple[float, float, float]:
        return self.many([lam])[0]

    def many(
        self, lams: Sequence[np.ndarray], threads: int = 1
    ) -> list[tuple[float, float, float]]:
        """(cost, v_avg, cot) of each λ: one batch of runs, ``threads`` at a time.

        Every run is exactly the run :meth:`__call__` makes (the same seed key, so
        common random numbers across the stencil).
        """
        from shcsnake.sim import RunSpec, simulate_many

        specs = [
            RunSpec(seed_key=LEARN_KEY, weights=np.asarray(lam, dtype=np.float64))
            for lam in lams
        ]
        runs = simulate_many(
            self.cfg, self.controller, self.duration, specs, threads=threads,
            record=False, setup=self.setup,
        )  # fmt: skip
        return [self._score(run.summary) for run in runs]

    def _score(self, s: Mapping[str, Any]) -> tuple[float, float, float]:
        if s.get("status", "ok") != "ok":
            v, cot, term = math.nan, math.nan, math.nan
        else:
            v, cot, term = float(s["v_avg"]), float(s["cot"]), self.cot_term(s)
        cost = eq21_cost(
            v, term, cot_weight=self.cot_weight, velocity_weight=self.velocity_weight
        )
        return cost, v, cot


@contextlib.contextmanager
def batch_map(threads: int) -> Iterator[MapFn]:
    """A map that evaluates a whole stencil as one batch of ``threads``-wide runs."""
    yield lambda fn, points: fn.many(list(points), threads=threads)


@contextlib.contextmanager
def parallel_map(workers: int) -> Iterator[MapFn]:
    """An order-preserving map over ``workers`` processes (builtin ``map`` for 1).

    Uses a ``spawn`` ProcessPoolExecutor (no inherited threads or numba state; the
    jitted kernels are ``cache=True`` so workers load them from the cache).
    """
    if int(workers) != workers or workers < 1:
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    if workers == 1:
        yield map
        return
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=int(workers), mp_context=ctx) as pool:
        yield pool.map


#: The learning's fields that decide where the descent stops, not its course.
_STOP_RULE = ("learning.max_iterations", "learning.tolerance")


def learning_hash(cfg: Mapping[str, Any], lam0: Any) -> str:
    """12-hex hash of everything that determines the descent trajectory: the fields
    the learning reads (:func:`shcsnake.stages.reads`, whose key decides when the
    workflow reruns the learning) but its stop rule's (``learning.max_iterations``,
    ``learning.tolerance``), plus ``lam0``.

    The resume check of a checkpoint, stored in ``iterations.parquet`` and
    ``weights.json``: a checkpoint is resumed exactly when the descent it stopped is
    the one asked for, whatever the cap or the tolerance.
    """
    from shcsnake.config import config_hash
    from shcsnake.stages import reads

    fields = {k: v for k, v in reads(cfg, "learning").items() if k not in _STOP_RULE}
    return config_hash(
        {"reads": fields, "__lam0__": np.asarray(lam0, dtype=np.float64).tolist()}
    )


def _write_iterations(
    path: Path, records: Sequence[IterationRecord], meta: Mapping[str, Any]
) -> None:
    frame = records_to_frame(records)
    atomic_path(path, lambda tmp: write_parquet(frame, tmp, dict(meta), "snappy"))


def read_iterations(path: str | Path) -> tuple[pd.DataFrame, dict[str, Any]]:
    """Read ``iterations.parquet``: (table, learning metadata dict)."""
    return pd.read_parquet(path), read_parquet_metadata(path)


def _lu_lambda(cfg: Mapping[str, Any]) -> np.ndarray:
    from shcsnake.control.shc import lu_lambda

    return np.asarray(lu_lambda(cfg), dtype=np.float64)


def _checkpointed(ckpt: Path, meta: Mapping[str, Any]) -> tuple[IterationRecord, ...]:
    """The iterations of a checkpoint written with the same learning hash, else none."""
    if not ckpt.exists():
        return ()
    try:
        df, old = read_iterations(ckpt)
    except (OSError, ValueError, pa.ArrowException) as exc:
        warnings.warn(
            f"cannot resume from {ckpt} ({exc}); starting the descent over",
            stacklevel=3,
        )
        return ()
    if old.get("learning_hash") == meta["learning_hash"]:
        return frame_to_records(df)
    warnings.warn(
        f"{ckpt} was written with a different configuration "
        f"(hash {old.get('learning_hash')!r} != {meta['learning_hash']!r}); "
        "starting the descent over",
        stacklevel=3,
    )
    return ()


def _progress(
    n_max: int, n_done: int, progress: bool, ckpt: Path, meta: Mapping[str, Any]
) -> tuple[Any, Callable[[IterationRecord, tuple[IterationRecord, ...]], None]]:
    """The progress bar and the per-iteration callback (checkpoint, bar, warnings)."""
    from tqdm import tqdm

    bar = tqdm(
        total=n_max,
        initial=min(n_done, n_max),
        desc="learn",
        unit="it",
        file=sys.stderr,
        disable=not progress,
        dynamic_ncols=True,
    )

    def checkpoint(rec: IterationRecord, records: tuple[IterationRecord, ...]) -> None:
        _write_iterations(ckpt, records, meta)
        bar.update(1)
        bar.set_postfix(
            cost=f"{rec.cost:.1f}",
            v=f"{rec.v_avg:.3f}",
            cot=f"{rec.cot:.3f}",
            step=f"{rec.max_step:.3g}",
        )
        if rec.n_penalized:
            warnings.warn(
                f"iteration {rec.iteration}: {rec.n_penalized} evaluations had an "
                f"undefined COT or diverged and were scored with COT = {COT_PENALTY}",
                stacklevel=2,
            )

    return bar, checkpoint


def _write_outputs(
    out: Path, result: LearnResult, meta: Mapping[str, Any], controller: str
) -> None:
    """iterations.parquet and weights.json, both or neither.

    A final rewrite: it covers resumed records truncated by a smaller cap or a looser
    tolerance, and a run without iterations (or a stale file of another config).
    """
    from shcsnake import __version__

    info = {
        "iterations": result.iterations,
        "converged": result.converged,
        "cost": json_float(result.cost),
        "v_avg": json_float(result.v_avg),
        "cot": json_float(result.cot),
        "config_hash": meta["config_hash"],
        "learning_hash": meta["learning_hash"],
        "controller": controller,
        "seed_key": list(LEARN_KEY),
        "version": __version__,
    }
    it_path, w_path = out / "iterations.parquet", out / "weights.json"
    with output_set(it_path, w_path) as (it_tmp, w_tmp):
        _write_iterations(it_tmp, result.records, meta)
        write_weights(w_tmp, result.lam, info)


def learn(
    cfg: Mapping[str, Any],
    *,
    iterations: int | None = None,
    workers: int = 1,
    out_dir: str | Path,
    progress: bool = True,
    lam0: Any = None,
    cost_fn: CostFn | None = None,
) -> LearnResult:
    """Learn the SHC weights λ (5, 4) by gradient descent (§2.2.6, SPEC §6).

    Parameters
    ----------
    cfg : dict
        Validated config; uses the ``learning`` section.
    iterations : int, optional
        Total iteration cap (default ``learning.max_iterations``); with 0 the result
        is the starting weights, evaluated once.
    workers : int, optional(default=1)
        Threads evaluating the 41 runs of an iteration (a process pool for a cost
        without ``many``). The result does not depend
        on it (results are gathered in input order).
    out_dir : path
        Receives ``iterations.parquet`` and ``weights.json`` (at the end) and the
        checkpoint :data:`CHECKPOINT` (rewritten atomically after every iteration).
        An existing checkpoint written with the same :func:`learning_hash` is
        resumed; otherwise (with a warning) the descent starts over.
    progress : bool, optional(default=True)
        tqdm progress bar on stderr.
    lam0 : array_like (5, 4), optional
        Starting λ (default: the lateral-undulation λ, ``control.shc.lu_lambda``).
    cost_fn : callable, optional
        Replaces the simulator evaluation (testing); default :class:`SimulatorCost`.

    Returns
    -------
    LearnResult
    """
    lc = cfg["learning"]
    n_max = int(lc["max_iterations"]) if iterations is None else iterations
    if int(n_max) != n_max or n_max < 0:
        raise ValueError(f"iterations must be an integer >= 0, got {iterations!r}")
    lam_start = _lu_lambda(cfg) if lam0 is None else np.array(lam0, dtype=np.float64)
    shape = (_n_joints(cfg), N_LAMBDA)
    if lam_start.shape != shape:
        raise ValueError(f"lam0 must have shape {shape}, got {lam_start.shape}")
    fn = SimulatorCost(cfg) if cost_fn is None else cost_fn

    from shcsnake import __version__
    from shcsnake.config import config_hash

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    ckpt = out / CHECKPOINT
    meta = {
        "learning_hash": learning_hash(cfg, lam_start),
        "config_hash": config_hash(dict(cfg)),
        "version": __version__,
        "seed_key": list(LEARN_KEY),
        "lam0": lam_start.tolist(),
    }

    start = _checkpointed(ckpt, meta)
    bar, checkpoint = _progress(n_max, len(start), progress, ckpt, meta)

    # a cost with a many() method (SimulatorCost) runs its stencil as one batch in
    # threads (the compiled loop releases the GIL); any other goes through processes
    mapper = batch_map(workers) if hasattr(fn, "many") else parallel_map(workers)
    try:
        with mapper as map_fn:
            result = descend(
                fn,
                lam_start,
                learning_rate=float(lc["learning_rate"]),
                fd_step=float(lc["fd_step"]),
                tolerance=float(lc["tolerance"]),
                max_iterations=n_max,
                map_fn=map_fn,
                start=start,
                on_iteration=checkpoint,
            )
    finally:
        bar.close()
    if not result.records:  # no iteration (a cap of 0): the starting weights, evaluated
        cost, v_avg, cot = fn(lam_start)
        result = replace(result, cost=cost, v_avg=v_avg, cot=cot)

    _write_outputs(out, result, meta, str(lc["controller"]))
    return result
