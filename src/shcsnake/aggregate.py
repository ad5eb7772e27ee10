"""Aggregation of run tables into one tidy table with provenance (SPEC §8).

The experiment commands write one table of run rows per job (a controller, or a shard
of channels). :func:`aggregate_runs` concatenates them, turns the label columns into
ordered categoricals in the study's order, and sorts the rows deterministically;
:func:`write_runs` stores the result atomically with its provenance (config hash, git
commit, package versions) in the parquet schema metadata. Identical inputs give a
byte-identical file: nothing time-dependent is recorded.

Examples
--------
>>> import pandas as pd
>>> a = pd.DataFrame({"experiment": ["uneven"], "controller": ["shc_lu_T"]})
>>> b = pd.DataFrame({"experiment": ["open_water"], "controller": ["serpenoid"]})
>>> aggregate_runs([a, b], ["serpenoid", "shc_lu_T"])["controller"].tolist()
['serpenoid', 'shc_lu_T']
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from shcsnake import environments
from shcsnake.io import read_parquet_metadata, write_parquet_atomic

__all__ = [
    "CATEGORIES",
    "EXTRA_CATEGORIES",
    "PROVENANCE_KEY",
    "RUN_COLUMNS",
    "SORT_KEYS",
    "aggregate_files",
    "aggregate_frames",
    "aggregate_runs",
    "categories",
    "git_commit",
    "make_provenance",
    "package_versions",
    "read_provenance",
    "read_runs",
    "write_runs",
]

# Column order of a run table (docs/interfaces.md); other columns follow in the order
# they first appear.
RUN_COLUMNS = (
    ("experiment", "controller", "environment", "width", "channel", "seed")
    + ("spawn_key", "duration", "status", "reason", "v_avg", "cot", "cot_after_1s")
    + ("contact_fraction", "progress", "t_start")
    + ("amp_*", "phase_*")  # amp_1 ... amp_n (one per joint), phase_1 ... phase_n-1
    + ("config_hash", "version")
)

# Label columns stored as ordered categoricals, with their order; ``experiment`` and
# ``controller`` are those of the study when the table is aggregated (categories()).
CATEGORIES: dict[str, tuple[str, ...]] = {
    "status": ("ok", "diverged", "excluded"),
    "progress": ("continual", "intermittent", "ceased"),
}
# Labels a column may also hold, appended to its categories only when present (so the
# study's tables keep their categories): the rows of ``shcsnake simulate --out``.
EXTRA_CATEGORIES: dict[str, tuple[str, ...]] = {"experiment": ("single",)}

# Integer columns that may be missing in some experiments (kept as nullable Int64).
_INT_COLUMNS = ("channel", "seed")

# Rows are sorted by these (those present), stably, missing values last.
SORT_KEYS = (
    "experiment",
    "controller",
    "width",
    "channel",
    "environment",
    "seed",
    "spawn_key",
)

PROVENANCE_KEY = b"shcsnake"  # the key shcsnake.io writes
_PACKAGES = ("numpy", "scipy", "pandas", "pyarrow", "numba", "shcsnake")


def categories(controllers: Sequence[str]) -> dict[str, tuple[str, ...]]:
    """Every categorical column's categories: the experiments registered now (a
    plugin's too), ``controllers`` in order, and :data:`CATEGORIES`."""
    return {
        "experiment": tuple(environments.names()),
        "controller": tuple(controllers),
        **CATEGORIES,
    }


def aggregate_runs(
    frames: Sequence[pd.DataFrame], controllers: Sequence[str]
) -> pd.DataFrame:
    """Concatenate run tables into one tidy, deterministically ordered table.

    Parameters
    ----------
    frames : sequence of DataFrame
        Run tables with at least a ``controller`` column. Columns missing from a table
        are filled with missing values.
    controllers : sequence of str
        The categories of ``controller``, in order: the run's controllers
        (:attr:`shcsnake.study.Study.order`).

    Returns
    -------
    DataFrame
        Columns in :data:`RUN_COLUMNS` order, then any others; the
        :func:`categories` columns as ordered categoricals (missing, ``None`` or ``""`` become NaN);
        ``channel``/``seed`` as integers (nullable where missing); rows sorted by
        :data:`SORT_KEYS` with a stable sort and a fresh index.

    Raises
    ------
    ValueError
        No table given, no ``controller`` column, or a label outside its categories
        (the message names the column and the values).
    """
    if not frames:
        raise ValueError("no run tables to aggregate")
    df = pd.concat([f.reset_index(drop=True) for f in frames], ignore_index=True)
    if "controller" not in df.columns:
        raise ValueError("run tables have no 'controller' column")
    for col, cats in categories(controllers).items():
        if col in df.columns:
            present = set(df[col].dropna().astype(str))
            extra = [c for c in EXTRA_CATEGORIES.get(col, ()) if c in present]
            df[col] = _as_category(df[col], col, cats + tuple(extra))
    for col in _INT_COLUMNS:
        if col in df.columns:
            df[col] = _as_integer(df[col])
    first = [c for c in _run_columns(df.columns) if c in df.columns]
    df = df[first + [c for c in df.columns if c not in first]]
    keys = [c for c in SORT_KEYS if c in df.columns]
    df = df.sort_values(keys, kind="mergesort", na_position="last")
    df = df.reset_index(drop=True)
    df.attrs = {}
    return df


def _run_columns(columns: Sequence[str]) -> list[str]:
    """:data:`RUN_COLUMNS` with ``amp_*``/``phase_*`` expanded to the joints present."""
    out = []
    for col in RUN_COLUMNS:
        if col.endswith("_*"):
            stem = col[:-1]
            numbered = [
                c for c in columns if c.startswith(stem) and c[len(stem) :].isdigit()
            ]
            out += sorted(numbered, key=lambda c: int(c[len(stem) :]))
        else:
            out.append(col)
    return out


def _as_category(values: pd.Series, name: str, categories: tuple[str, ...]):
    obj = values.astype(object)
    obj = obj.where(~(obj.isna() | (obj == "")), None)
    present = {v for v in obj.dropna().unique()}
    unknown = sorted(str(v) for v in present - set(categories))
    if unknown:
        raise ValueError(
            f"column '{name}' has values outside {list(categories)}: {unknown}"
        )
    return pd.Categorical(obj, categories=list(categories), ordered=True)


def _as_integer(values: pd.Series) -> pd.Series:
    if not pd.api.types.is_numeric_dtype(values) or pd.api.types.is_bool_dtype(values):
        return values
    if pd.api.types.is_integer_dtype(values):
        return values
    finite = values.dropna()
    if len(finite) and not np.all(np.equal(np.mod(finite, 1), 0)):
        return values
    return values.astype("Int64")


def package_versions() -> dict[str, str]:
    """Installed versions of the packages that determine the results."""
    out = {}
    for name in _PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def git_commit(start: str | Path | None = None) -> str:
    """The commit checked out in the repository holding the code, or ``"unknown"``.

    ``SHCSNAKE_GIT_COMMIT`` overrides it. Otherwise ``.git`` is looked for above the
    installed package, then above ``start`` (default: the working directory), and
    HEAD is resolved by reading the repository files (no ``git`` process is run).
    """
    env = os.environ.get("SHCSNAKE_GIT_COMMIT")
    if env:
        return env.strip()
    here = Path(__file__).resolve().parent
    for base in (here, Path(start or os.getcwd()).resolve()):
        for d in (base, *base.parents):
            if (d / ".git").exists():
                commit = _read_head(d / ".git")
                if commit:
                    return commit
                break
    return "unknown"


def _read_head(git: Path) -> str | None:
    try:
        if git.is_file():  # a worktree or submodule: "gitdir: <path>"
            text = git.read_text().strip()
            if not text.startswith("gitdir:"):
                return None
            git = (git.parent / text.split(":", 1)[1].strip()).resolve()
        common = git
        if (git / "commondir").is_file():
            common = (git / (git / "commondir").read_text().strip()).resolve()
        head = (git / "HEAD").read_text().strip()
        if not head.startswith("ref:"):
            return head or None
        ref = head.split(":", 1)[1].strip()
        for d in (git, common):
            if (d / ref).is_file():
                return (d / ref).read_text().strip() or None
        packed = common / "packed-refs"
        if packed.is_file():
            for line in packed.read_text().splitlines():
                parts = line.split()
                if len(parts) == 2 and parts[1] == ref:
                    return parts[0]
    except OSError:
        return None
    return None


def make_provenance(
    df: pd.DataFrame, cfg: dict[str, Any] | None = None
) -> dict[str, Any]:
    """Provenance of an aggregated table.

    ``config_hash`` is the config the rows were simulated under: the single value of
    their ``config_hash`` column; when they have none or several, the hash of ``cfg``
    (:func:`shcsnake.config.config_hash`) if given, else ``"unknown"``. So the table
    does not depend on config keys that change no row (a rerun of the aggregation after
    ``stats.n_resamples`` changed would record the same hash).
    """
    from shcsnake.config import config_hash

    row_hashes: list[str] = []
    if "config_hash" in df.columns:
        row_hashes = sorted({str(v) for v in df["config_hash"].dropna().unique()})
    if len(row_hashes) == 1:
        chash = row_hashes[0]
    elif cfg is not None:
        chash = config_hash(cfg)
    else:
        chash = "unknown"
    return {
        "config_hash": chash,
        "git_commit": git_commit(),
        "versions": package_versions(),
        "n_rows": int(len(df)),
        "run_config_hashes": row_hashes,
    }


def write_runs(df: pd.DataFrame, path: str | Path, provenance: dict[str, Any]) -> None:
    """Write ``df`` to parquet atomically, ``provenance`` in the schema metadata.

    The file is written beside ``path`` and moved into place with :func:`os.replace`
    (:func:`shcsnake.io.write_parquet_atomic`), so a reader never sees a partial file.
    """
    df = df.copy()
    df.attrs = {}
    write_parquet_atomic(df, path, provenance)


def read_runs(path: str | Path) -> pd.DataFrame:
    """Read an aggregated run table (categoricals restored)."""
    return pd.read_parquet(path)


def read_provenance(path: str | Path) -> dict[str, Any]:
    """The provenance stored by :func:`write_runs` (empty if there is none)."""
    return read_parquet_metadata(path)


def aggregate_files(
    inputs: Iterable[str | Path],
    out: str | Path,
    cfg: dict[str, Any] | None = None,
) -> pd.DataFrame:
    """Read run tables, aggregate them and write ``out``; return the table."""
    return aggregate_frames([pd.read_parquet(p) for p in inputs], out, cfg)


def aggregate_frames(
    frames: Sequence[pd.DataFrame],
    out: str | Path,
    cfg: dict[str, Any] | None = None,
) -> pd.DataFrame:
    """Aggregate run tables and write ``out`` with its provenance; return the table.

    With ``cfg``, v_avg and the COTs are evaluated under its metric readings
    (:func:`shcsnake.metrics.apply_readings`), so one set of simulations serves every
    reading of Eqs. (19)–(20). The controllers' order is ``cfg``'s study's (without
    one, the default config's, as every command without ``--config``).
    """
    from shcsnake import controllers
    from shcsnake.config import load_config

    # the order of the ids (Study.order); without a config, the config every command
    # runs under without --config
    order = controllers(load_config() if cfg is None else cfg)
    df = aggregate_runs(frames, order)
    if cfg is not None:
        from shcsnake.metrics import apply_readings

        df = apply_readings(df, cfg)
    write_runs(df, out, make_provenance(df, cfg))
    return df
