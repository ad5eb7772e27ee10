"""Helpers shared by the sub-commands: the options several take (config, output
directory, force), checked inputs and outputs, errors as usage errors, JSON output.

Every reader here turns an unusable input into a :class:`~shcsnake.cli.UsageError` whose
one-line message names the option, the file and the problem (exit code 2).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

from shcsnake.cli import UsageError
from shcsnake.config import load_config
from shcsnake.io import error_reason, input_problem

if TYPE_CHECKING:  # numpy and pandas load where they are used (start-up)
    import numpy as np
    import pandas as pd

__all__ = [
    "MAX_SEED",
    "add_config_file_option",
    "add_config_options",
    "add_config_overlay_option",
    "add_force_option",
    "add_out_dir_option",
    "check_duration",
    "check_seed",
    "check_workers",
    "checked_outputs",
    "config_from_args",
    "config_of",
    "csv_text",
    "out_dir",
    "read_weights_file",
    "read_channels_table",
    "read_csv_table",
    "read_parquet_table",
    "refuse_workflow_outputs",
    "run_memory_bytes",
    "to_json",
    "usage_errors",
    "weights_for",
]

MAX_SEED = 2**63 - 1  # numpy seeds are arbitrary, but seeds are stored as int64
#: Threads or processes of one command (a job gets what Snakemake's --cores gives it).
MAX_WORKERS = 256
CHANNEL_COLUMNS = ("channel", "x", "y_lower", "y_upper")


def add_config_file_option(p: argparse.ArgumentParser) -> None:
    """``--config FILE``, the config YAML merged over the packaged one."""
    p.add_argument(
        "--config",
        metavar="FILE",
        help="config YAML merged over the paper's (e.g. config/quick.yaml)",
    )


def add_config_options(p: argparse.ArgumentParser) -> None:
    """``--config``, ``--set``, ``--seed`` and ``--config-overlay``
    (:func:`config_from_args` reads them)."""
    add_config_file_option(p)
    p.add_argument(
        "--set",
        metavar="KEY=VALUE",
        action="append",
        default=[],
        help="override a dotted config key, e.g. --set shc.x_min=0.0005 (repeatable)",
    )
    p.add_argument("--seed", type=int, help="override the config's root seed")
    add_config_overlay_option(p)


def add_config_overlay_option(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--config-overlay",
        metavar="JSON",
        help="the workflow's: the config's differences from the packaged one "
        "(JSON), from which --config FILE (named by the config's hash) is written "
        "when it does not exist",
    )


def config_of(args: argparse.Namespace, overrides: list[str] | None = None) -> dict:
    """The config of ``--config`` (written first from ``--config-overlay`` when that is
    given and the file is missing) with ``overrides``."""
    overlay = getattr(args, "config_overlay", None)
    if overlay is not None and not args.config:
        raise UsageError("--config-overlay needs --config FILE")
    return load_config(args.config, overrides, overlay)


def check_seed(seed: int, option: str = "--seed") -> int:
    if not 0 <= seed <= MAX_SEED:
        raise UsageError(f"{option} must be an integer in [0, 2**63 - 1], got {seed}")
    return seed


def check_workers(option: str, n: int) -> int:
    """A count of threads or processes: 1 to MAX_WORKERS."""
    if not 1 <= n <= MAX_WORKERS:
        raise UsageError(f"{option} must be an integer in [1, {MAX_WORKERS}], got {n}")
    return n


def config_from_args(args: argparse.Namespace) -> dict[str, Any]:
    overrides = list(args.set)
    if getattr(args, "seed", None) is not None:
        overrides.append(f"seed={check_seed(args.seed)}")
    return config_of(args, overrides)


# ----------------------------------------------------------------- run size


def run_memory_bytes(cfg: dict[str, Any], duration: float) -> float:
    """Memory (bytes) one simulation of ``duration`` s allocates, about (an upper bound).

    The recorded series (one row every ``sim.decimation`` steps) is held as an array,
    as a DataFrame and in the metrics' working copies; nothing else grows with the
    duration. ``tests/test_cli_errors.py`` checks it against the peak a run allocates.
    """
    from shcsnake.sim import series_columns

    steps = duration / cfg["sim"]["dt"]
    n_cols = len(series_columns(len(cfg["robot"]["half_length"])))
    return 4 * 8 * n_cols * (steps / cfg["sim"]["decimation"] + 1)


def _available_memory() -> float:
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024
    except OSError:
        pass
    return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))


def check_duration(option: str, duration: float, cfg: dict[str, Any]) -> float:
    """A simulated duration: positive, at least two recorded samples, fits in memory."""
    if not (math.isfinite(duration) and duration > 0):
        raise UsageError(
            f"{option} must be a positive number of seconds, got {duration}"
        )
    shortest = 2 * cfg["sim"]["dt"] * cfg["sim"]["decimation"]
    if duration < shortest:
        raise UsageError(
            f"{option} {duration:g} s is too short: a run needs at least {shortest:g} s "
            "(two recorded samples, 2 sim.dt sim.decimation) for its metrics"
        )
    need = run_memory_bytes(cfg, duration)
    have = _available_memory()
    if need > have:
        raise UsageError(
            f"{option} {duration:g} s would need about {need / 2**30:.3g} GiB of memory "
            f"for one run; {have / 2**30:.3g} GiB are available"
        )
    return duration


# ----------------------------------------------------------------- inputs


def _existing(path: str | Path, option: str) -> Path:
    p = Path(path)
    if not p.exists():
        raise UsageError(f"{option}: file not found: {p}")
    problem = input_problem(p)
    if problem:
        raise UsageError(f"{option}: {p} {problem}")
    return p


def _require(df: pd.DataFrame, columns: Iterable[str], what: str) -> pd.DataFrame:
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise UsageError(f"{what} has no column {', '.join(map(repr, missing))}")
    return df


def _read_table(path, option, columns, kind: str) -> pd.DataFrame:
    import pandas as pd

    p = _existing(path, option)
    reader = pd.read_parquet if kind == "parquet" else pd.read_csv
    try:
        df = reader(p)
    except Exception as exc:  # pyarrow and pandas raise several types for a bad file
        msg = f"{option}: cannot read {p} as {kind}: {error_reason(exc)}"
        raise UsageError(msg) from None
    return _require(df, columns, f"{option} {p}")


def read_parquet_table(
    path: str | Path, option: str, columns: Iterable[str] = ()
) -> pd.DataFrame:
    """A parquet table with at least ``columns``."""
    return _read_table(path, option, columns, "parquet")


def read_csv_table(
    path: str | Path, option: str, columns: Iterable[str] = ()
) -> pd.DataFrame:
    """A CSV table with at least ``columns``."""
    return _read_table(path, option, columns, "CSV")


def read_channels_table(path: str | Path, option: str) -> pd.DataFrame:
    """A channels table (``shcsnake channels``): its columns, finite, walls apart."""
    import numpy as np

    df = read_parquet_table(path, option, CHANNEL_COLUMNS)
    what = f"{option} {path}"
    if df.empty:
        raise UsageError(f"{what} has no wall vertices")
    values = df[list(CHANNEL_COLUMNS)].to_numpy(dtype=float, na_value=np.nan)
    if not np.all(np.isfinite(values)):
        raise UsageError(f"{what} has missing or non-finite values")
    bad = df[df["y_upper"] <= df["y_lower"]]
    if len(bad):
        row = bad.iloc[0]
        raise UsageError(
            f"{what}: channel {int(row['channel'])} has y_upper <= y_lower at "
            f"x = {row['x']:g} m (walls swapped?)"
        )
    return df


def weights_for(
    cfg: dict[str, Any], controller: str, path: str | None = None
) -> np.ndarray | None:
    """λ of a learned controller (``path``, default the default tree's
    ``results/learning/weights.json``), else None.

    :func:`shcsnake.experiments.learned_weights`, with a bad file a usage error.
    """
    from shcsnake.experiments import learned_weights
    from shcsnake.weights import WeightsError

    try:
        return learned_weights(cfg, controller, path)
    except (FileNotFoundError, WeightsError) as exc:
        option = "--weights" if path else "results/learning/weights.json"
        raise UsageError(f"{option}: {exc}") from None


def read_weights_file(path: str | Path, option: str) -> np.ndarray:
    """The λ (5, 4) of a weights file (``shcsnake.weights``), a bad one a usage error."""
    from shcsnake.weights import WeightsError, read_weights

    try:
        return read_weights(path)
    except (FileNotFoundError, WeightsError) as exc:
        raise UsageError(f"{option}: {exc}") from None


# ----------------------------------------------------------------- output


def add_out_dir_option(p: argparse.ArgumentParser) -> None:
    """``--out DIR``, a command's output directory (:func:`out_dir` checks it)."""
    p.add_argument("--out", required=True, metavar="DIR", help="output directory")


def out_dir(path: str | Path, option: str = "--out") -> Path:
    """``path`` as an output directory: refused when it exists as something else."""
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise UsageError(f"{option} {out} exists and is not a directory")
    return out


def checked_outputs(paths: Iterable[str | Path], force: bool) -> list[Path]:
    """``paths``, refused without ``force`` when a Snakemake workflow made them
    (:func:`refuse_workflow_outputs`), each checked writable (``io.check_output``)."""
    from shcsnake.io import check_output

    paths = list(paths)
    refuse_workflow_outputs(paths, force)
    return [check_output(p) for p in paths]


def csv_text(frame: pd.DataFrame) -> str:
    """A table as the commands write CSV: no index, 10 significant digits, ``\\n``."""
    return frame.to_csv(index=False, float_format="%.10g", lineterminator="\n")


@contextlib.contextmanager
def usage_errors(*errors: type[Exception], prefix: str = "") -> Iterator[None]:
    """Re-raise ``errors`` raised inside as a :class:`~shcsnake.cli.UsageError` with
    their message after ``prefix`` (exit code 2)."""
    try:
        yield
    except errors as exc:
        raise UsageError(f"{prefix}{exc}") from None


def add_force_option(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--force",
        action="store_true",
        help="replace outputs that a Snakemake workflow made and tracks (refused "
        "otherwise: rewriting them behind Snakemake's back mixes runs)",
    )


def _snakemake_record(path: Path) -> Path | None:
    """The workflow directory whose Snakemake metadata records ``path``, or None.

    Snakemake keeps one record per output it made, in ``.snakemake/metadata/`` of the
    working directory, named by the URL-safe base64 of the path relative to it
    (split into parts below the file-name limit, all but the last prefixed ``@``).
    """
    from base64 import urlsafe_b64encode

    p = Path(os.path.abspath(path))
    for workdir in p.parents:
        metadata = workdir / ".snakemake" / "metadata"
        if not metadata.is_dir():
            continue
        name = urlsafe_b64encode(p.relative_to(workdir).as_posix().encode()).decode()
        size = os.pathconf(metadata, "PC_NAME_MAX") - 1
        parts = [name[i : i + size] for i in range(0, len(name), size)]
        if metadata.joinpath(*[f"@{x}" for x in parts[:-1]], parts[-1]).is_file():
            return workdir
    return None


def refuse_workflow_outputs(paths: Iterable[str | Path], force: bool) -> None:
    """Refuse, without ``force``, to replace a file a Snakemake workflow made.

    Snakemake deletes a job's outputs before running it, so the workflow's own calls
    never meet an existing one; a hand-run command writing into ``results/`` would
    otherwise change an output under a workflow that still believes it current.
    """
    if force:
        return
    for path in paths:
        p = Path(path)
        workdir = _snakemake_record(p) if p.is_file() else None
        if workdir is not None:
            raise UsageError(
                f"{p} is an output of the Snakemake workflow in {workdir}; write "
                "elsewhere (--out) or pass --force to replace it"
            )


def _clean(v: Any) -> Any:
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, list | tuple):
        return [_clean(x) for x in v]
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if hasattr(v, "item"):
        return _clean(v.item())
    return v


def to_json(obj: dict[str, Any]) -> str:
    """One line of strict JSON (NaN and inf become null)."""
    return json.dumps(_clean(obj), separators=(", ", ": "))
