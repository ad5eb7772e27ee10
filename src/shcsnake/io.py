"""Output files: written to temporary names beside their targets, then moved into place.

An interrupted or failing command therefore never leaves a truncated output that
Snakemake (or a user) could mistake for a finished one, and a command's outputs appear
together or not at all:

* :func:`input_problem` says why an input path that exists cannot be read as a file
  (a directory, a FIFO, a device), so that a reader refuses it rather than blocking
  on a FIFO with no writer; every reader of a named input file asks it first;
* :func:`read_input_text` is the one reader of a small named text input (a config,
  a weights file): it refuses a non-file and an oversized file before reading, and
  turns each way a read fails into the caller's error class, naming the file;
* :func:`check_output` refuses a target that exists and is not a regular file (a
  directory, a device such as ``/dev/full``, a FIFO), before anything is computed;
* :func:`output_set` hands out temporary paths for a set of targets and, when the
  block succeeds, renames them all into place while holding a lock on their
  directories, so two commands writing the same set cannot leave a mixed pair; when
  the block fails, the temporaries and the directories it made are removed and no
  target is touched; the temporaries a killed command left (``.tmp-HOST-PID-*`` of
  a process of this host that no longer runs) are removed by the next one writing
  there;
* :func:`atomic_path` is the one-file case;
* :func:`write_parquet` is the one parquet writer of the package (run tables, series,
  channels, learning iterations): its metadata is one JSON object under the key
  ``shcsnake``, read back by :func:`read_parquet_metadata`.

Failures to write (a read-only directory, a full disk) raise :class:`OutputError`,
whose one-line message names the target.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import re
import secrets
import shutil
import socket
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pandas and pyarrow are imported where they are used (start-up)
    import pandas as pd
    import pyarrow as pa

__all__ = [
    "METADATA_KEY",
    "OutputError",
    "atomic_path",
    "check_output",
    "error_reason",
    "input_problem",
    "json_depth",
    "output_set",
    "output_tree",
    "read_input_text",
    "read_parquet_metadata",
    "remove_stale_temporaries",
    "write_parquet",
    "write_parquet_atomic",
    "write_text_atomic",
]

#: The parquet schema-metadata key of :func:`write_parquet` (a JSON object).
METADATA_KEY = b"shcsnake"


class OutputError(Exception):
    """An output cannot be written; the message names it and says why."""


def input_problem(path: str | Path) -> str | None:
    """Why the existing ``path`` is not a readable input file, or None.

    None for a regular file and for a path that does not exist (each reader says
    "not found" in its own words); otherwise "is a directory" or "is not a regular
    file (a FIFO, socket or device)". Opening a FIFO blocks until something writes to
    it, so a reader must not try.
    """
    p = Path(path)
    try:
        if not p.exists() or p.is_file():
            return None
    except OSError:  # e.g. a path too long: the reader's own open reports it
        return None
    if p.is_dir():
        return "is a directory"
    return "is not a regular file (a FIFO, socket or device)"


def read_input_text(
    p: Path,
    *,
    what: str,
    limit: int,
    error: type[Exception],
    too_big: Callable[[int], str],
    missing: Callable[[Path], Exception],
) -> str:
    """The UTF-8 text of the input file ``p``, whose kind ``what`` names it in errors.

    Raises ``error`` ("{what} {p} is a directory", "... is not text (UTF-8)", "cannot
    read {what} {p}: ...") when ``p`` is no readable text file, and
    "{what} {p} is {too_big(size)}" when it holds more than ``limit`` bytes (checked
    before reading, so a huge file costs nothing); ``missing(p)`` is raised when
    ``p`` does not exist.
    """
    problem = input_problem(p)
    if problem:
        raise error(f"{what} {p} {problem}")
    try:
        size = p.stat().st_size
    except OSError:
        size = 0  # the read below says what is wrong
    if size > limit:
        raise error(f"{what} {p} is {too_big(size)}")
    try:
        return p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise missing(p) from None
    except IsADirectoryError:
        raise error(f"{what} {p} is a directory") from None
    except UnicodeDecodeError:
        raise error(f"{what} {p} is not text (UTF-8)") from None
    except OSError as exc:
        raise error(f"cannot read {what} {p}: {exc.strerror}") from None


_JSON_TOKEN = re.compile(r'"(?:[^"\\]|\\.)*"|[\[\]{}]')


def json_depth(text: str) -> int:
    """The deepest nesting of arrays and objects in the JSON ``text`` (strings
    skipped), found without parsing it: Python's parser recurses and fails with a
    RecursionError on deep input, so readers check the depth first."""
    depth = deepest = 0
    for m in _JSON_TOKEN.finditer(text):
        token = m.group()
        if token in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif token in "]}":
            depth -= 1
    return deepest


def check_output(path: str | Path) -> Path:
    """``path``, unless it exists and is not a regular file, or a directory above it
    is a file (then :class:`OutputError`)."""
    p = Path(path)
    if p.exists() and not p.is_file():
        kind = "a directory" if p.is_dir() else "not a regular file"
        raise OutputError(f"output {p} exists and is {kind}; refusing to replace it")
    for d in p.parents:
        if d.exists():
            if not d.is_dir():
                raise OutputError(f"cannot write {p}: {d} is not a directory")
            break
    return p


def error_reason(exc: BaseException) -> str:
    """One line for an error message: an OSError's strerror, else the first line."""
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror
    text = str(exc).strip()
    return text.splitlines()[0] if text else type(exc).__name__


@contextlib.contextmanager
def _locked(directories: list[Path]) -> Iterator[None]:
    """Exclusive locks on ``directories`` (in a fixed order, so no deadlock)."""
    with contextlib.ExitStack() as stack:
        for d in sorted(set(directories)):
            fd = os.open(d, os.O_RDONLY)
            stack.callback(os.close, fd)
            fcntl.flock(fd, fcntl.LOCK_EX)
        yield


#: A temporary directory of :func:`output_set`: ``.tmp-HOST-PID-HEX`` (before issue
#: 29 ``.tmp-PID-HEX``, taken as this host's).
_TEMPORARY = re.compile(r"^\.tmp-(?:(?P<host>.+)-)?(?P<pid>\d+)-[0-9a-f]{8}$")


def _host() -> str:
    return re.sub(r"[^A-Za-z0-9.]", "_", socket.gethostname()) or "host"


def _running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # e.g. another user's process: it runs
        return True
    return True


def remove_stale_temporaries(directory: str | Path) -> list[Path]:
    """Remove the temporary directories that killed commands left in ``directory``.

    Only those of this host whose process no longer runs (a live one is writing);
    another host's are left alone, since its processes cannot be asked. Returns
    what was removed.
    """
    removed: list[Path] = []
    host = _host()
    try:
        entries = list(Path(directory).iterdir())
    except OSError:
        return removed
    for d in entries:
        m = _TEMPORARY.match(d.name)
        if not m or m["host"] not in (None, host) or not d.is_dir():
            continue
        pid = int(m["pid"])
        if pid != os.getpid() and not _running(pid):
            shutil.rmtree(d, ignore_errors=True)
            removed.append(d)
    return removed


def _make_parents(directory: Path) -> list[Path]:
    """Create ``directory`` and its missing parents; the ones made, deepest first."""
    made = []
    d = directory
    while not d.exists() and d != d.parent:
        made.append(d)
        d = d.parent
    directory.mkdir(parents=True, exist_ok=True)
    return made


@contextlib.contextmanager
def output_set(*paths: str | Path) -> Iterator[list[Path]]:
    """Temporary paths for ``paths``, renamed over them together if the block succeeds.

    A temporary has its target's name, in a new hidden directory beside the target
    (one per target directory), so writers that infer the format from the suffix, or
    write several files of a set at once (``table4.csv``, ``.md``, ``.tex`` into one
    directory), work unchanged. Parent directories are created (and removed again
    when the block fails). Raises :class:`OutputError` for a target that is not a
    regular file or cannot be written; the temporaries are removed in any case.
    """
    targets = [check_output(p) for p in paths]
    if len(set(targets)) != len(targets):
        raise OutputError(f"the same output is named twice: {', '.join(paths)}")
    token = f"{_host()}-{os.getpid()}-{secrets.token_hex(4)}"
    staging: dict[Path, Path] = {}  # target directory -> its temporary directory
    made: list[Path] = []  # the directories this call created
    done = False
    try:
        for t in targets:
            if t.parent not in staging:
                made += _make_parents(t.parent)
                remove_stale_temporaries(t.parent)
                staging[t.parent] = t.parent / f".tmp-{token}"
                staging[t.parent].mkdir()
        temps = [staging[t.parent] / t.name for t in targets]
        yield temps
        missing = [
            str(t) for tmp, t in zip(temps, targets, strict=True) if not tmp.exists()
        ]
        if missing:
            raise OutputError(f"{', '.join(missing)} not written")
        with _locked(list(staging)):
            for tmp, target in zip(temps, targets, strict=True):
                os.replace(tmp, target)
        done = True
    except OSError as exc:
        names = ", ".join(map(str, targets))
        raise OutputError(f"cannot write {names}: {error_reason(exc)}") from None
    finally:
        for d in staging.values():
            shutil.rmtree(d, ignore_errors=True)
        if not done:  # a failed command leaves no empty directory behind
            for d in sorted(made, key=lambda p: len(p.parts), reverse=True):
                with contextlib.suppress(OSError):
                    d.rmdir()  # only if empty


@contextlib.contextmanager
def output_tree(root: str | Path, names: list[str]) -> Iterator[Path]:
    """A work directory whose files ``names`` (relative paths) become ``root/NAME``,
    as one :func:`output_set`.

    For writers that lay out a tree of files themselves (``stats/S/v_avg/*.csv``,
    figures with their PDFs): they write under the work directory, and the files are
    renamed into place together when the block succeeds, or none of them.
    """
    root = Path(root)
    with output_set(*(root / n for n in names)) as temps:
        work = temps[0].parent / ".work"
        work.mkdir()
        yield work
        missing = [n for n in names if not (work / n).is_file()]
        if missing:
            raise OutputError(
                f"{', '.join(str(root / n) for n in missing)} not written"
            )
        for name, tmp in zip(names, temps, strict=True):
            os.replace(work / name, tmp)


def atomic_path(path: str | Path, writer: Callable[[Path], None]) -> Path:
    """Call ``writer(tmp)`` on a temporary path beside ``path``, then move it there.

    The temporary has the target's name (see :func:`output_set`), so writers that infer
    the format from the suffix work.
    """
    with output_set(path) as (tmp,):
        writer(tmp)
    return Path(path)


def write_text_atomic(path: str | Path, text: str) -> Path:
    return atomic_path(path, lambda p: p.write_text(text))


def write_parquet(
    data: pd.DataFrame | pa.Table,
    path: str | Path,
    metadata: dict[str, Any] | None = None,
    compression: str = "zstd",
) -> None:
    """Write ``data`` as parquet at ``path`` (not atomically: a temporary of a set).

    ``metadata`` is stored as JSON under :data:`METADATA_KEY` (deterministic: sorted
    keys, nothing time-dependent).
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = (
        data
        if isinstance(data, pa.Table)
        else pa.Table.from_pandas(data, preserve_index=False)
    )
    meta = dict(table.schema.metadata or {})
    if metadata:
        meta[METADATA_KEY] = json.dumps(metadata, sort_keys=True, default=str).encode()
    pq.write_table(table.replace_schema_metadata(meta), path, compression=compression)


def write_parquet_atomic(
    df: pd.DataFrame, path: str | Path, metadata: dict[str, Any] | None = None
) -> Path:
    """:func:`write_parquet` to ``path`` atomically."""
    return atomic_path(path, lambda p: write_parquet(df, p, metadata))


def read_parquet_metadata(path: str | Path) -> dict[str, Any]:
    """The ``shcsnake`` metadata written by :func:`write_parquet` (or {})."""
    import pyarrow.parquet as pq

    meta = pq.read_schema(path).metadata or {}
    raw = meta.get(METADATA_KEY)
    return json.loads(raw) if raw else {}
