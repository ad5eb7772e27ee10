"""The three experiments of §2.3: open water, straight channels and uneven channels.

Each experiment is a list of environments run with one controller; every run gets its
own seed, ``SeedSequence(config seed, spawn_key=(experiment id, controller id, env id))``
(:func:`shcsnake.seeds.spawn_key`, the experiment's namespace), from stable integer ids
(never list positions), so a run is identical whichever job, shard or core count
produces it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from shcsnake import ALL_CONTROLLERS, __version__
from shcsnake.config import config_hash
from shcsnake.metrics import (
    INTEGRAL_COLUMNS,
    Readings,
    integral_columns,
    integrals,
    performance,
)
from shcsnake.robot import Robot
from shcsnake.seeds import spawn_key
from shcsnake.sim import Run, RunSpec, simulate_many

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

SERIES_COLUMNS_UNEVEN = ["t", "x_cm", "y_cm", "theta_1", "theta_2", "theta_3", "theta_4",
                         "theta_5", "theta_6", "z_T", "x_tail", "x_head", "energy"]  # fmt: skip


@dataclass(frozen=True)
class Environment:
    """Where a run takes place: walls (or None), start, steering and identity."""

    experiment: str
    label: str  # "open", "straight:0.30", "uneven:17"
    env_id: int  # 0, width in mm, channel number
    walls: Any = None
    start: tuple[float, float] = (0.0, 0.0)
    steering: bool = True
    width: float = float("nan")
    channel: int = -1


def straight_widths(cfg: dict[str, Any]) -> list[float]:
    """Channel widths W_min…W_max (inclusive) in steps of width_step, rounded to 0.1 mm."""
    s = cfg["straight"]
    n = int(np.floor((s["width_max"] - s["width_min"]) / s["width_step"] + 1e-9)) + 1
    return [round(s["width_min"] + k * s["width_step"], 4) for k in range(n)]


def open_environment() -> Environment:
    return Environment("open_water", "open", 0)


def straight_environment(width: float) -> Environment:
    from shcsnake.channels import straight_channel

    if not width > 0:
        raise ValueError(f"channel width must be positive, got {width}")
    return Environment(
        "straight",
        f"straight:{width:.2f}",
        int(round(width * 1000)),
        walls=straight_channel(width),
        width=float(width),
    )


def uneven_environment(cfg: dict[str, Any], channels: Any, channel: int) -> Environment:
    """Channel ``channel`` of a channels table; the robot starts straight in the lead-in."""
    from shcsnake.channels import read_channel

    walls = read_channel(channels, channel)
    robot = Robot.from_config(cfg)
    tail = robot.straight_offsets()[0] - robot.half_length[0]  # tail tip relative to CM
    start = (cfg["uneven"]["tail_start"] - tail, 0.0)
    return Environment(
        "uneven", f"uneven:{channel}", int(channel), walls=walls, start=start,
        steering=False, channel=int(channel),
    )  # fmt: skip


def parse_environment(cfg: dict[str, Any], text: str) -> Environment:
    """``open`` | ``straight:WIDTH`` | ``uneven:FILE#CHANNEL`` (SPEC §9)."""
    if text == "open":
        return open_environment()
    kind, _, arg = text.partition(":")
    if kind == "straight":
        try:
            width = float(arg)
        except ValueError:
            raise ValueError(
                f"malformed environment '{text}': width must be a number"
            ) from None
        if not 2 * cfg["robot"]["e1"] < width < 100:
            raise ValueError(
                f"malformed environment '{text}': width must exceed the robot width "
                f"{2 * cfg['robot']['e1']:.2f} m"
            )
        return straight_environment(width)
    if kind == "uneven":
        path, sep, ch = arg.rpartition("#")
        if not sep or not path:
            raise ValueError(
                f"malformed environment '{text}': expected uneven:FILE#CHANNEL"
            )
        try:
            channel = int(ch)
        except ValueError:
            raise ValueError(
                f"malformed environment '{text}': channel must be an integer"
            ) from None
        return uneven_environment(cfg, path, channel)
    raise ValueError(
        f"unknown environment '{text}' (open | straight:WIDTH | uneven:FILE#CHANNEL)"
    )


def learned_weights(
    cfg: dict[str, Any], controller: str, path: str | None = None
) -> np.ndarray | None:
    """λ (5 × 4) a controller needs from outside: the learned weights file for the
    learned controllers (``path``, else ``learning.weights_file``), None for the others.
    """
    if cfg["controllers"][controller].get("weights") != "learned":
        return None
    from shcsnake.weights import read_weights

    return read_weights(path or cfg["learning"]["weights_file"])


def seed_key(env: Environment, controller: str) -> tuple[int, ...]:
    """Spawn key of a run: ``(experiment id, controller id, env id)``."""
    return spawn_key(env.experiment, ALL_CONTROLLERS.index(controller), env.env_id)


def _uneven_summary(
    cfg: dict[str, Any], run: Run, channel_end: float
) -> dict[str, Any]:
    """t_start, exclusion and progress for an uneven-channel run (SPEC §5)."""
    from shcsnake.progress import progress_category

    s = run.series
    u = cfg["uneven"]
    out: dict[str, Any] = {"t_start": float("nan"), "progress": None}
    if run.status != "ok":
        return out
    t = s["t"].to_numpy()
    inside = s["x_tail"].to_numpy() > u["lead_in_length"]
    if not inside.any():
        out.update(status="excluded", reason="never entered the uneven section")
        return out
    i0 = int(np.argmax(inside))
    # "remain within the uneven portion": the CM must not fall back into the lead-in
    # (the tail tip may swing back a few cm while the body undulates, SPEC §5)
    if (s["x_cm"].to_numpy()[i0:] <= u["lead_in_length"]).any():
        out.update(status="excluded", reason="fell back into the lead-in")
    elif (s["x_head"].to_numpy()[i0:] > channel_end).any():
        out.update(status="excluded", reason="reached the end of the channel")
    t0 = float(t[i0])
    x = s["x_cm"].to_numpy()
    e = s["energy"].to_numpy()
    robot = Robot.from_config(cfg)
    out["t_start"] = t0
    # COT and "COT after 1 s" both from t_start (> 1 s: the robot starts in the lead-in)
    first = integrals(t, x, e, t0)
    late = integrals(t, x, e, max(t0, cfg["metrics"]["cot_late_start"]))
    out.update(
        performance(first, late, Readings.from_config(cfg), robot.total_mass,
                    cfg["sim"]["gravity"])
    )  # fmt: skip
    out["integrals"] = integral_columns(first, late)
    out["progress"] = progress_category(
        t[i0:], x[i0:], stall_distance=u["stall_distance"], stall_time=u["stall_time"]
    )
    return out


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


def _spec(env: Environment, controller: str, weights: np.ndarray | None) -> RunSpec:
    return RunSpec(
        walls=env.walls,
        environment=env.label,
        start=env.start,
        steering=env.steering,
        seed_key=seed_key(env, controller),
        weights=weights,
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
) -> list[Run]:
    """:func:`run_environment` for each of ``envs``, ``threads`` runs at a time."""
    specs = [_spec(env, controller, weights) for env in envs]
    series = record or any(env.experiment == "uneven" for env in envs)  # progress
    runs = simulate_many(
        cfg, controller, duration, specs, threads=threads, record=series
    )
    for env, run in zip(envs, runs, strict=True):
        if env.experiment == "uneven":
            extra = _uneven_summary(cfg, run, float(env.walls.x[-1]))
            run.summary.update(extra)
            run.status = run.summary["status"]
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
        "t_start": s.get(
            "t_start", 0.0 if env.experiment != "uneven" else float("nan")
        ),
    }
    for i, a in enumerate(s["joint_amplitude_deg"]):
        row[f"amp_{i + 1}"] = a
    for i, a in enumerate(s["joint_phase_offset_deg"]):
        row[f"phase_{i + 1}"] = a
    for c in INTEGRAL_COLUMNS:
        row[c] = s["integrals"][c]
    row["config_hash"] = config_hash(cfg)
    row["version"] = __version__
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
    import pandas as pd

    if experiment == "open_water":
        return [open_environment()]
    if experiment == "straight":
        return [straight_environment(w) for w in straight_widths(cfg)]
    if experiment == "uneven":
        if channels is None:
            raise ValueError(
                "the uneven experiment needs a channels table (--channels)"
            )
        table = (
            pd.read_parquet(channels)
            if not isinstance(channels, pd.DataFrame)
            else channels
        )
        ids = sorted(int(c) for c in table["channel"].unique())
        ids = [c for c in ids if c < cfg["uneven"]["n_channels"]]
        mine = ids[shard::n_shards]
        return [uneven_environment(cfg, table, c) for c in mine]
    raise ValueError(f"unknown experiment '{experiment}'")


def _keep_series(
    cfg: dict[str, Any], env: Environment, run: Run
) -> pd.DataFrame | None:
    if run.series is None:
        return None
    if env.experiment == "open_water":
        s = run.series
    elif env.experiment == "straight":
        if not np.isclose(env.width, cfg["straight"]["series_width"]):
            return None
        s = run.series
    else:
        s = run.series[SERIES_COLUMNS_UNEVEN].iloc[:: cfg["uneven"]["series_every"]]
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
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """All runs of one controller in one experiment (or shard): (run rows, kept series).

    ``threads`` runs are simulated at a time (each exactly as alone).
    """
    import pandas as pd
    from tqdm import tqdm

    envs = environments(
        cfg, experiment, channels=channels, shard=shard, n_shards=n_shards
    )
    duration = cfg[experiment]["duration"]
    rows, series = [], []
    bar = tqdm(
        total=len(envs), desc=f"{experiment} {controller}", disable=not progress,
        leave=False,
    )  # fmt: skip
    for i in range(0, len(envs), threads):
        chunk = envs[i : i + threads]
        runs = run_environments(
            cfg, controller, chunk, duration, weights=weights, threads=threads
        )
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
