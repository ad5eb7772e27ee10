"""Atomic file output: write to a temporary file beside the target, then ``os.replace``.

An interrupted job therefore never leaves a truncated output that Snakemake (or a user)
could mistake for a finished one.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

__all__ = [
    "atomic_path",
    "read_parquet_metadata",
    "write_parquet_atomic",
    "write_text_atomic",
]


def atomic_path(
    path: str | Path, writer: Callable[[Path], None], suffix: str = ".tmp"
) -> Path:
    """Call ``writer(tmp)`` on a temporary path in the target's directory, then move it.

    ``suffix`` is the temporary file's extension, for writers that infer the format from
    it (e.g. matplotlib's animation writers). The result gets the usual umask mode.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=suffix, dir=path.parent)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; outputs get the usual mode
    try:
        writer(Path(tmp))
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_text_atomic(path: str | Path, text: str) -> Path:
    return atomic_path(path, lambda p: p.write_text(text))


def write_parquet_atomic(
    df: pd.DataFrame, path: str | Path, metadata: dict[str, Any] | None = None
) -> Path:
    """Write ``df`` as parquet with JSON ``metadata`` under the key ``shcsnake`` (deterministic)."""
    table = pa.Table.from_pandas(df, preserve_index=False)
    meta = dict(table.schema.metadata or {})
    if metadata:
        meta[b"shcsnake"] = json.dumps(metadata, sort_keys=True, default=str).encode()
    table = table.replace_schema_metadata(meta)
    return atomic_path(path, lambda p: pq.write_table(table, p, compression="zstd"))


def read_parquet_metadata(path: str | Path) -> dict[str, Any]:
    """The ``shcsnake`` metadata written by :func:`write_parquet_atomic` (or {})."""
    meta = pq.read_schema(path).metadata or {}
    raw = meta.get(b"shcsnake")
    return json.loads(raw) if raw else {}
