"""Compare result tables and figures with a committed reference (SPEC §9 ``report-diff``).

Every CSV and PNG under the reference directory is compared with the file at the same
relative path under the new directory (so ``reports/reference`` mirrors ``results``:
``tables/table4.csv``, ``stats/v_avg/bca.csv``, ``figures/fig09.png``, ...).

Rules
-----
* Rows are matched by their key: the leading columns of the reference whose every
  value is text (``controller``; ``group_a, group_b``); a table without such columns
  is matched by row number. A repeated key is numbered by its occurrence.
* A cell is numeric when both sides parse as floats. Numbers are equal when
  ``|a - b| <= rtol * max(|a|, |b|) + 1e-12`` (default ``rtol`` 1e-9): the
  tolerance is relative to the larger of the two magnitudes, so it is symmetric
  (swapping reference and new gives the same verdict). The columns
  that hold Monte-Carlo estimates, the BCa bootstrap bounds and their Monte-Carlo
  errors, are listed once in :data:`MONTE_CARLO_COLUMNS` (by file); they get
  ``bootstrap_rtol`` (default 0.05) instead. Every other number is deterministic and
  gets ``rtol``, whatever its name:
  Dunn's normal-theory ``lower``/``upper``, means, the paper's constants
  (``v_lower_paper``). Two missing values (empty, NaN) are equal.
* Any other cell is compared as text, exactly.
* A column or row present on one side only, and a file whose columns differ, is a
  *change*, reported row by row. A file of the reference's kind
  (:data:`REFERENCE_PATTERNS`) present in the new directory only is a change too
  (row ``(file)``). A missing directory, a CSV or PNG missing from the new directory,
  an unreadable file or a reference without any CSV is *unusable input*.
* A figure (PNG) is compared by its decoded pixels: it changed when its size differs
  or the mean absolute difference of its RGB values (on a 0–1 scale) exceeds
  ``image_tol`` (default 0.01). Fonts and anti-aliasing move a few pixels between
  hosts; a changed curve moves many.

:func:`update_reference` copies the selected CSVs and PNGs of a results directory into
the reference and removes reference files that the results no longer have.
"""

from __future__ import annotations

import math
import shutil
from collections.abc import Iterable
from dataclasses import dataclass, field
from fnmatch import fnmatch
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # loaded where used: start-up
    import pandas as pd


__all__ = [
    "DEFAULT_BOOTSTRAP_RTOL",
    "DEFAULT_IMAGE_TOL",
    "DEFAULT_RTOL",
    "MONTE_CARLO_COLUMNS",
    "REFERENCE_PATTERNS",
    "Change",
    "DiffResult",
    "ReportDiffError",
    "compare_dirs",
    "compare_images",
    "compare_tables",
    "format_markdown",
    "is_monte_carlo",
    "update_reference",
]

DEFAULT_RTOL = 1e-9
DEFAULT_BOOTSTRAP_RTOL = 0.05
#: Mean absolute RGB difference (0–1 scale) beyond which a figure has changed.
DEFAULT_IMAGE_TOL = 0.01
_ATOL = 1e-12
#: The files that make up the reference (relative to the results directory).
REFERENCE_PATTERNS = (
    "*.csv",
    "tables/*.csv",
    "stats/*.csv",
    "stats/*/*.csv",
    "replicates/claims.csv",
    "replicates/table5_spread.csv",
    "figures/*.png",
)
_MISSING = "(missing)"

#: The columns holding Monte-Carlo estimates, by file (a pattern of the path relative
#: to the results directory): the BCa bootstrap bounds and their Monte-Carlo errors
#: (``*_mcse``). What a column *is* decides its tolerance, not its name.
MONTE_CARLO_COLUMNS: dict[str, tuple[str, ...]] = {
    "stats/*/bca.csv": ("lower", "upper", "lower_mcse", "upper_mcse"),
    "tables/table5.csv": tuple(
        f"{bound}{suffix}"
        for bound in ("cot_lower", "cot_upper", "v_lower", "v_upper")
        for suffix in ("", "_mcse")
    ),
}


class ReportDiffError(ValueError):
    """Unusable input: the message names the directory or file."""


@dataclass(frozen=True)
class Change:
    """One difference between the reference and the new tables."""

    file: str
    row: str
    column: str
    reference: str
    new: str
    diff: float | None = None


@dataclass
class DiffResult:
    """The outcome of a comparison: the files compared and what changed."""

    files: list[str] = field(default_factory=list)
    changes: list[Change] = field(default_factory=list)

    @property
    def changed(self) -> bool:
        return bool(self.changes)


def is_monte_carlo(file: str, column: str) -> bool:
    """True when ``column`` of ``file`` (relative path) holds Monte-Carlo estimates."""
    return any(
        fnmatch(file, pattern) and column in columns
        for pattern, columns in MONTE_CARLO_COLUMNS.items()
    )


def _read_csv(path: Path) -> pd.DataFrame:
    import pandas as pd

    from shcsnake.io import input_problem

    problem = input_problem(path)
    if problem:
        raise ReportDiffError(f"cannot read {path}: it {problem}")
    try:
        return pd.read_csv(path, dtype=str, keep_default_na=False)
    except (OSError, UnicodeDecodeError, pd.errors.ParserError) as exc:
        raise ReportDiffError(f"cannot read {path}: {exc}") from None
    except pd.errors.EmptyDataError:
        raise ReportDiffError(f"cannot read {path}: empty file") from None


def _as_float(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def _is_missing(text: str) -> bool:
    return text.strip().lower() in ("", "nan", "na", "none", "null")


def _key_columns(df: pd.DataFrame) -> list[str]:
    keys = []
    for col in df.columns:
        values = df[col]
        if len(values) and all(
            not _is_missing(v) and _as_float(v) is None for v in values
        ):
            keys.append(col)
        else:
            break
    return keys


def _row_keys(df: pd.DataFrame, keys: list[str]) -> list[str]:
    if not keys:
        return [f"row {i + 1}" for i in range(len(df))]
    seen: dict[str, int] = {}
    out = []
    for _, row in df[keys].iterrows():
        k = " / ".join(str(row[c]) for c in keys)
        seen[k] = seen.get(k, 0) + 1
        out.append(k if seen[k] == 1 else f"{k} #{seen[k]}")
    return out


def _cell_change(
    ref: str, new: str, tol: float
) -> tuple[bool, float | None]:  # (changed, |diff|)
    if _is_missing(ref) and _is_missing(new):
        return False, None
    a, b = _as_float(ref), _as_float(new)
    if a is not None and b is not None:
        if math.isnan(a) and math.isnan(b):
            return False, None
        if math.isnan(a) or math.isnan(b):
            return True, None
        if math.isinf(a) or math.isinf(b):
            return (a != b), None
        d = abs(a - b)
        return d > tol * max(abs(a), abs(b)) + _ATOL, d
    return ref.strip() != new.strip(), None


def compare_tables(
    name: str,
    ref: pd.DataFrame,
    new: pd.DataFrame,
    rtol: float = DEFAULT_RTOL,
    bootstrap_rtol: float = DEFAULT_BOOTSTRAP_RTOL,
) -> list[Change]:
    """Differences between two tables read as text (see the module rules)."""
    changes: list[Change] = []
    for col in ref.columns:
        if col not in new.columns:
            changes.append(Change(name, "(all)", col, "column", _MISSING))
    for col in new.columns:
        if col not in ref.columns:
            changes.append(Change(name, "(all)", col, _MISSING, "column"))
    keys = [k for k in _key_columns(ref) if k in new.columns]
    ref_rows = dict(zip(_row_keys(ref, keys), ref.to_dict("records"), strict=True))
    new_rows = dict(zip(_row_keys(new, keys), new.to_dict("records"), strict=True))
    common = [c for c in ref.columns if c in new.columns and c not in keys]
    for key, ref_row in ref_rows.items():
        new_row = new_rows.get(key)
        if new_row is None:
            changes.append(Change(name, key, "(row)", "row", _MISSING))
            continue
        for col in common:
            tol = bootstrap_rtol if is_monte_carlo(name, col) else rtol
            changed, d = _cell_change(ref_row[col], new_row[col], tol)
            if changed:
                changes.append(Change(name, key, col, ref_row[col], new_row[col], d))
    for key in new_rows:
        if key not in ref_rows:
            changes.append(Change(name, key, "(row)", _MISSING, "row"))
    return changes


def _files(directory: Path, suffix: str) -> list[Path]:
    """Every ``*suffix`` file under ``directory``, relative to it."""
    return sorted(p.relative_to(directory) for p in directory.rglob(f"*{suffix}"))


def _selected(directory: Path, patterns: Iterable[str]) -> list[Path]:
    """The files of ``directory`` matching ``patterns``, relative to it."""
    found = {p.relative_to(directory) for pat in patterns for p in directory.glob(pat)}
    return sorted(p for p in found if (directory / p).is_file())


def _pixels(path: Path):
    """The RGB values of a PNG, in [0, 1], as a (height, width, 3) array."""
    import numpy as np
    from PIL import Image, UnidentifiedImageError

    from shcsnake.io import input_problem

    problem = input_problem(path)
    if problem:
        raise ReportDiffError(f"cannot read {path}: it {problem}")
    try:
        with Image.open(path) as image:
            return np.asarray(image.convert("RGB"), dtype=np.float64) / 255.0
    except (OSError, UnidentifiedImageError) as exc:
        raise ReportDiffError(f"cannot read {path} as an image: {exc}") from None


def compare_images(
    name: str, ref: Path, new: Path, image_tol: float = DEFAULT_IMAGE_TOL
) -> list[Change]:
    """The change of figure ``name`` (none, or one): its size, or its mean pixel
    difference when that exceeds ``image_tol``."""
    a, b = _pixels(ref), _pixels(new)
    if a.shape != b.shape:
        sizes = [f"{x.shape[1]}x{x.shape[0]} px" for x in (a, b)]
        return [Change(name, "(image)", "size", *sizes)]
    diff = float(abs(a - b).mean())
    if diff > image_tol:
        return [Change(name, "(image)", "mean pixel difference", "", "", diff)]
    return []


def compare_dirs(
    reference: str | Path,
    new: str | Path,
    rtol: float = DEFAULT_RTOL,
    bootstrap_rtol: float = DEFAULT_BOOTSTRAP_RTOL,
    image_tol: float = DEFAULT_IMAGE_TOL,
) -> DiffResult:
    """Compare every CSV and PNG under ``reference`` with its namesake under ``new``,
    and report the files of the reference's kind that only ``new`` has.

    Raises
    ------
    ReportDiffError
        A directory is missing, the reference holds no CSV, a CSV or PNG is missing
        from ``new`` or cannot be read.
    """
    ref_dir, new_dir = Path(reference), Path(new)
    for d, what in ((ref_dir, "reference"), (new_dir, "new")):
        if not d.is_dir():
            raise ReportDiffError(f"{what} directory not found: {d}")
    tables, figures = _files(ref_dir, ".csv"), _files(ref_dir, ".png")
    if not tables:
        raise ReportDiffError(f"no CSV files in reference directory {ref_dir}")
    missing = [str(f) for f in tables + figures if not (new_dir / f).is_file()]
    if missing:
        raise ReportDiffError(f"missing from {new_dir}: {', '.join(missing)}")
    result = DiffResult(files=[f.as_posix() for f in tables + figures])
    for f in tables:
        result.changes += compare_tables(
            f.as_posix(),
            _read_csv(ref_dir / f),
            _read_csv(new_dir / f),
            rtol=rtol,
            bootstrap_rtol=bootstrap_rtol,
        )
    for f in figures:
        result.changes += compare_images(
            f.as_posix(), ref_dir / f, new_dir / f, image_tol=image_tol
        )
    known = set(tables + figures)
    for f in _selected(new_dir, REFERENCE_PATTERNS):
        if f not in known:
            result.changes.append(Change(f.as_posix(), "(file)", "", _MISSING, "file"))
    return result


def _cell(text: object) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def format_markdown(result: DiffResult) -> str:
    """The changes as a Markdown table, with a one-line summary."""
    n = len(result.files)
    if not result.changed:
        return f"No changes in {n} compared file{'s' if n != 1 else ''}.\n"
    files = sorted({c.file for c in result.changes})
    lines = [
        f"{len(result.changes)} change{'s' if len(result.changes) != 1 else ''} "
        f"in {len(files)} of {n} compared files.",
        "",
        "| file | row | column | reference | new | \\|diff\\| |",
        "|---|---|---|---|---|---|",
    ]
    for c in result.changes:
        d = "" if c.diff is None else f"{c.diff:.6g}"
        cells = (c.file, c.row, c.column, c.reference, c.new, d)
        lines.append("| " + " | ".join(_cell(x) for x in cells) + " |")
    return "\n".join(lines) + "\n"


def update_reference(
    reference: str | Path,
    new: str | Path,
    patterns: Iterable[str] = REFERENCE_PATTERNS,
) -> list[str]:
    """Make ``reference`` hold the CSVs and PNGs of ``new`` matching ``patterns``.

    Returns one line per action (``copied X`` / ``removed X``). Reference CSVs and
    PNGs that no longer match a new file are removed; other files are left alone.
    """
    ref_dir, new_dir = Path(reference), Path(new)
    if not new_dir.is_dir():
        raise ReportDiffError(f"new directory not found: {new_dir}")
    selected = _selected(new_dir, patterns)
    if not any(p.suffix == ".csv" for p in selected):
        raise ReportDiffError(f"no CSV files matching {list(patterns)} in {new_dir}")
    actions = []
    keep = set(selected)
    if ref_dir.is_dir():
        for old in _files(ref_dir, ".csv") + _files(ref_dir, ".png"):
            if old not in keep:
                (ref_dir / old).unlink()
                actions.append(f"removed {old.as_posix()}")
    for rel in selected:
        target = ref_dir / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(new_dir / rel, target)
        actions.append(f"copied {rel.as_posix()}")
    return actions
