"""The experiments of §2.3 (open water, straight channels, uneven channels, and any
other registered in :mod:`shcsnake.environments`), run with one controller each.

Each experiment is a list of environments run with one controller; every run gets its
own seed, ``SeedSequence(config seed, spawn_key=(experiment id, controller id, env id))``
(:func:`shcsnake.seeds.spawn_key`, the experiment's namespace), from stable integer ids
(never list positions: the controller's ``id`` in the config, through the run's
:class:`~shcsnake.study.Study`), so a run is identical whichever job, shard or core
count produces it, and whatever the order of the config's controllers.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from shcsnake import __version__, layout
from shcsnake import environments as registry
from shcsnake.config import config_hash
from shcsnake.environments import Environment
from shcsnake.environments.open_water import open_environment
from shcsnake.environments.straight import straight_environment, straight_widths
from shcsnake.environments.uneven import uneven_environment
from shcsnake.metrics import INTEGRAL_COLUMNS
from shcsnake.seeds import spawn_key
from shcsnake.sim import Run, RunSetup, RunSpec, run_setup, simulate_many
from shcsnake.study import Controller, Study

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "Environment",
    "environments",
    "learned_weights",
    "open_environment",
    "parse_environment",
    "run_environment",
    "run_environments",
    "run_experiment",
    "run_row",
    "straight_environment",
    "straight_widths",
    "uneven_environment",
]


def parse_environment(cfg: dict[str, Any], text: str) -> Environment:
    """``open`` | ``straight:WIDTH`` | ``uneven:FILE#CHANNEL`` | a registered
    experiment's syntax (SPEC §9, :func:`shcsnake.environments.parse`)."""
    return registry.parse(cfg, text)


#: Where a standalone command looks for the learned weights without ``--weights``:
#: the default tree's (the workflow passes the file of the tree that makes them).
DEFAULT_WEIGHTS = f"{layout.ROOT}/{layout.WEIGHTS}"


def learned_weights(
    cfg: dict[str, Any], controller: str, path: str | None = None
) -> np.ndarray | None:
    """λ (5 × 4) a controller needs from outside: the learned weights file for the
    learned controllers (``path``, else :data:`DEFAULT_WEIGHTS`), None for the others.
    """
    if not Controller.from_config(cfg, controller).learned:
        return None
    from shcsnake.weights import read_weights

    return read_weights(path or DEFAULT_WEIGHTS)


def seed_key(env: Environment, controller_id: int) -> tuple[int, ...]:
    """Spawn key of a run: ``(experiment id, controller id, env id)``; the controller
    id is its ``id`` in the config (:attr:`shcsnake.study.Controller.id`)."""
    return spawn_key(env.seed_stage, controller_id, env.env_id)


def run_environment(
    cfg: dict[str, Any],
    controller: str,
    env: Environment,
    duration: float,
    *,
    weights: np.ndarray | None = None,
    record: bool = True,
) -> Run:
    """One run of ``controller`` in ``env`` with its own seed; uneven rules applied.

    ``weights``: λ of an SHC controller (required for the learned ones, see
    :func:`learned_weights`).
    """
    return run_environments(
        cfg, controller, [env], duration, weights=weights, record=record
    )[0]


def _spec(env: Environment, controller_id: int, weights: np.ndarray | None) -> RunSpec:
    return RunSpec(
        walls=env.walls,
        environment=env.label,
        start=env.start,
        steering=env.steering,
        seed_key=seed_key(env, controller_id),
        weights=weights,
        path=env.path.steering_vertices() if env.steering else None,
    )


def run_environments(
    cfg: dict[str, Any],
    controller: str,
    envs: list[Environment],
    duration: float,
    *,
    weights: np.ndarray | None = None,
    record: bool = True,
    threads: int = 1,
    setup: RunSetup | None = None,
    study: Study | None = None,
) -> list[Run]:
    """:func:`run_environment` for each of ``envs``, ``threads`` runs at a time
    (``setup``, ``study``: the config's :class:`~shcsnake.sim.RunSetup` and
    :class:`~shcsnake.study.Study`, when the caller has them)."""
    # the run's controller (its id: the seeds), from the study when the caller has it
    if study is not None:
        mine = study.controller(controller)
    else:
        mine = Controller.from_config(cfg, controller)
    specs = [_spec(env, mine.id, weights) for env in envs]
    exps = [registry.EXPERIMENTS.get(env.experiment) for env in envs]
    series = record or any(e is not None and e.needs_series for e in exps)
    runs = simulate_many(
        cfg, controller, duration, specs, threads=threads, record=series, setup=setup
    )
    for env, exp, run in zip(envs, exps, runs, strict=True):
        if exp is not None:
            exp.finish(cfg, env, run)
        if not record:
            run.series = None
    return runs


def run_row(cfg: dict[str, Any], env: Environment, run: Run) -> dict[str, Any]:
    """The tidy run row of SPEC §8 (see docs/interfaces.md)."""
    s = run.summary
    row: dict[str, Any] = {
        "experiment": env.experiment,
        "controller": run.controller,
        "environment": env.label,
        "width": env.width,
        "channel": env.channel,
        "seed": int(cfg["seed"]),
        "spawn_key": ",".join(str(k) for k in run.seed_key),
        "duration": run.duration,
        "status": run.status,
        "reason": s.get("reason", ""),
        "v_avg": s["v_avg"],
        "cot": s["cot"],
        "cot_after_1s": s["cot_after_1s"],
        "contact_fraction": s["contact_fraction"],
        "progress": s.get("progress"),
        "t_start": s.get("t_start", 0.0),  # the uneven: from its finish
    }
    for i, a in enumerate(s["joint_amplitude_deg"]):
        row[f"amp_{i + 1}"] = a
    for i, a in enumerate(s["joint_phase_offset_deg"]):
        row[f"phase_{i + 1}"] = a
    for c in INTEGRAL_COLUMNS:
        row[c] = s["integrals"][c]
    row.update(s.get("extra", {}))  # an experiment's own columns (its finish)
    # the run's setup hashed the config once for every run of its batch
    row["config_hash"] = run.setup.config_hash if run.setup else config_hash(cfg)
    row["version"] = __version__
    row.update(s["energy"])  # the energy accounts (shcsnake.energy.COLUMNS, J), last
    return row


def environments(
    cfg: dict[str, Any],
    experiment: str,
    *,
    channels: Any = None,
    shard: int = 0,
    n_shards: int = 1,
) -> list[Environment]:
    """The environments of an experiment (for uneven: the channels of shard k of N)."""
    return registry.experiment(experiment).environments(
        cfg, channels=channels, shard=shard, n_shards=n_shards
    )


def _keep_series(
    cfg: dict[str, Any], env: Environment, run: Run
) -> pd.DataFrame | None:
    if run.series is None:
        return None
    s = registry.experiment(env.experiment).keep_series(cfg, env, run.series)
    if s is None:
        return None
    s = s.copy()
    s.insert(0, "environment", env.label)
    s.insert(0, "controller", run.controller)
    return s


def run_experiment(
    cfg: dict[str, Any],
    experiment: str,
    controller: str,
    *,
    channels: Any = None,
    shard: int = 0,
    n_shards: int = 1,
    weights: np.ndarray | None = None,
    progress: bool = True,
    threads: int = 1,
    study: Study | None = None,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """All runs of one controller in one experiment (or shard): (run rows, kept series).

    ``threads`` runs are simulated at a time (each exactly as alone); ``study``: the
    config's :class:`~shcsnake.study.Study`, when the caller has it.
    """
    import pandas as pd
    from tqdm import tqdm

    exp = registry.experiment(experiment)
    envs = exp.environments(cfg, channels=channels, shard=shard, n_shards=n_shards)
    duration = exp.duration(cfg)
    setup = run_setup(cfg)  # once for every run of the experiment
    rows, series = [], []
    bar = tqdm(
        total=len(envs), desc=f"{experiment} {controller}", disable=not progress,
        leave=False,
    )  # fmt: skip
    for i in range(0, len(envs), threads):
        chunk = envs[i : i + threads]
        runs = run_environments(
            cfg, controller, chunk, duration, weights=weights, threads=threads,
            setup=setup, study=study,
        )  # fmt: skip
        for env, run in zip(chunk, runs, strict=True):
            rows.append(run_row(cfg, env, run))
            kept = _keep_series(cfg, env, run)
            if kept is not None:
                series.append(kept)
        bar.update(len(chunk))
    bar.close()
    runs = pd.DataFrame(rows)
    ser = pd.concat(series, ignore_index=True) if series else pd.DataFrame()
    return runs, ser
