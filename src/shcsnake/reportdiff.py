"""Compare a results tree with a committed reference (SPEC §9 ``report-diff``).

``reports/reference`` mirrors ``results``: every file of the results tree except the
exclusions of :data:`EXCLUDED` (a pattern and a reason each), at the same relative path
(``fidelity.csv``, ``fidelity.md``, ``tables/table4.csv``, ``tables/table4.md``,
``stats/v_avg/bca.csv``, ``replicates/0/claims.csv``, ``figures/fig09.png``, ...). In
practice that is every CSV, Markdown and PNG file of ``results/``. :func:`compare_dirs`
says what changed, in the words a person would use; :func:`exact_diff` says only which
files differ byte for byte (CI's check, now that the outputs are host-independent).

Files
-----
* A file on one side only is a change (row ``(file)``); byte-identical files are
  equal. A missing directory, a reference without any CSV, a new tree holding none of
  the reference's files, or a file that cannot be read (not UTF-8, a ragged CSV, not
  an image) is *unusable input*.
* A ``.csv`` is compared as a table, a ``.png`` as a picture, any other file as text,
  line by line (the first differing lines are shown, :data:`MAX_TEXT_LINES` at most).
  Markdown is compared exactly: the outputs record no provenance (commit, config hash,
  version, date) in their Markdown or CSV, so nothing is normalised before comparing.

Tables
------
* Every cell is read as text, exactly as written (the :mod:`csv` module; no stripping,
  no missing-value guessing): ``"holds "`` differs from ``"holds"``, and ``""`` from
  ``"None"``, ``"nan"`` or ``"NA"``.
* Rows are matched by their key: the shortest run of leading reference columns whose
  every value is text (not empty, not a number) that tells the rows apart
  (``controller``; ``id``; ``group_a, group_b``; ``controller, column``). A table
  without such columns is matched by row number. A repeated key is numbered by its
  occurrence (``a #2``).
* Order is part of a table: when the rows both tables share come in another order the
  change is reported once, as ``(row order)``; likewise ``(column order)``. A keyless
  table holding the same rows in another order is one ``(row order)`` change too.
* A column or row on one side only is a change.
* Two cells with the same text are equal. Two cells that both read as finite decimal
  numbers (``[+-]digits[.digits][e[+-]digits]``, nothing else) are compared as
  numbers; any other pair (text, empty, ``nan``, ``inf``) differs when its text does.
* Numbers: ``|a - b| <= rtol * max(|a|, |b|)``, relative to the larger magnitude, so
  swapping the two sides gives the same verdict; no absolute tolerance (it hid a
  p-value of 5e-13 against 2.7e-42). ``rtol`` (default :data:`DEFAULT_RTOL`, 1e-9)
  covers the last-bit differences of a double printed with 17 digits (relative 1e-16,
  e.g. a Šidák p of 0.6814763844070537 against ...536) and stays below the rounding
  of every rounded table (at most 10 significant digits).
* The Monte-Carlo columns (the BCa bootstrap bounds and their Monte-Carlo errors,
  :data:`MONTE_CARLO_COLUMNS`) get ``bootstrap_rtol`` instead, by default the same
  1e-9: the outputs are host-independent (docs/guarantees.md), so the resamples and
  their bounds are the same numbers on every host, and a bound moved by 5 % (or by
  0.1 %) is a change. The separate tolerance loosens them alone, e.g. to compare runs
  made with another ``stats.n_resamples``.
* p-values (a column named like ``p``, ``p_adj``, ``pvalue``, ``p_value``,
  ``cot_kruskal_p``: :data:`P_COLUMN`) are compared on a log scale:
  ``|log10 a - log10 b| <= p_tol`` (default :data:`DEFAULT_P_TOL`, 1e-9 of a decade,
  a factor of 1 + 2.3e-9), as their size spans hundreds of decades. Two p-values at or
  below :data:`P_FLOOR` (1e-300, exact zeros included) are equal: below it a p-value
  is an underflow. Zero against a p-value above the floor is a change; a negative
  number in such a column is compared as a number.

Figures
-------
A PNG is decoded to RGBA (so an alpha change is a change like any other) and compared
pixel by pixel. A different size, or a different PNG mode (RGBA against RGB, a
palette), is a change. Otherwise the rule is regional: the mean absolute difference
(0-1 scale) of each channel (R, G, B, A) over every :data:`IMAGE_WINDOW` x
:data:`IMAGE_WINDOW` px window (16 px, stride 1), and the figure changed when the
largest exceeds ``image_tol`` (default :data:`DEFAULT_IMAGE_TOL`, 0.01). The
thresholds, measured (tests/test_reportdiff.py):

* the committed figures compared with themselves, and with a fresh quick run on an
  AVX-512 host, differ in no pixel at all (the PNGs are byte-identical), so any
  tolerance above zero passes them;
* tampered at the corners and the centre of each of the 11 committed figures, a
  16 x 16 px box of one colour scores 0.71-1, the label ``0.1`` in Pillow's default
  10 px font 0.055-0.10 and a single letter ``x`` 0.017-0.042: all fail;
* 0.01 is about 2.5 fully changed pixels in one window, or 10 pixels changed by a
  quarter. Anti-aliasing of a curve moved by a last-bit change of its data alters
  single pixels by a few levels of 255, far below it. What passes is what a person
  cannot find either: a lone dot (0.003), every alpha value lowered by one level
  (0.004).

The mean over the whole figure, the old rule, let a 96 x 96 px box through.

:func:`update_reference` makes the reference mirror a results tree, all files at once
(:func:`shcsnake.io.output_set`), and removes the reference files the tree no longer
has.
"""

from __future__ import annotations

import csv
import difflib
import io
import json
import math
import os
import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from fnmatch import fnmatch
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # loaded where used: start-up
    import numpy as np


__all__ = [
    "DEFAULT_BOOTSTRAP_RTOL",
    "DEFAULT_IMAGE_TOL",
    "DEFAULT_P_TOL",
    "DEFAULT_RTOL",
    "EXCLUDED",
    "IMAGE_WINDOW",
    "MAX_TEXT_LINES",
    "MONTE_CARLO_COLUMNS",
    "P_COLUMN",
    "P_FLOOR",
    "Change",
    "DiffResult",
    "ReportDiffError",
    "Tolerances",
    "check_tolerance",
    "compare_dirs",
    "compare_images",
    "compare_tables",
    "compare_text",
    "exact_diff",
    "format_exact",
    "format_markdown",
    "is_excluded",
    "is_monte_carlo",
    "is_p_column",
    "mirrored_files",
    "update_reference",
]

DEFAULT_RTOL = 1e-9
DEFAULT_BOOTSTRAP_RTOL = 1e-9
#: |log10 p_new - log10 p_ref| allowed, in decades.
DEFAULT_P_TOL = 1e-9
#: Two p-values at or below this are equal (underflow).
P_FLOOR = 1e-300
#: The largest mean absolute difference (0-1 scale) of one channel over one
#: IMAGE_WINDOW x IMAGE_WINDOW px window that a figure may show.
DEFAULT_IMAGE_TOL = 0.01
IMAGE_WINDOW = 16
#: The differing lines of a text file shown (then a count of the rest).
MAX_TEXT_LINES = 5
#: A p-value column: ``p``, ``pval``, ``p_value``, ``pvalue``, ``p_adj``,
#: ``p_value_adjusted``, ``cot_kruskal_p``, ``dunn_p_adj``, ...
P_COLUMN = re.compile(r"(?:^|_)p(?:_?val(?:ue)?)?(?:_adj(?:usted)?)?$")

#: What the reference does not mirror: a pattern and the reason, one row each. A
#: pattern without ``/`` matches a file or folder name at any depth; one ending in
#: ``/`` a folder (and all it holds) at the tree's root; ``*`` as in :mod:`fnmatch`.
#: Logs and Snakemake's benchmark records live under ``logs/``, outside the tree.
EXCLUDED: tuple[tuple[str, str], ...] = (
    (
        ".*",
        "hidden files and folders: the staging folders (.tmp-*) of an unfinished "
        "output set (shcsnake.io), editors' and Snakemake's own files",
    ),
    (
        "*.parquet",
        "run tables, time series, channels and learning iterations: "
        "intermediates (binary, the series large) whose numbers reach the mirrored "
        "tables, statistics and figures; tools/compare_results.py compares them as data",
    ),
    (
        "*.pdf",
        "the vector twin of each figures/*.png, drawn from the same figure "
        "object; the PNG is compared",
    ),
    (
        "*.tex",
        "the LaTeX twin of tables/*.csv and tables/*.md, written from the same "
        "cells by the same command",
    ),
    (
        "config/",
        "the effective configs, named by their hash: provenance of the runs, "
        "not a result",
    ),
    (
        "learning/weights.json",
        "the learned SHC weights: an intermediate whose effect "
        "is in tables/table4.csv (shc_learned), the uneven runs and the scorecard",
    ),
    (
        "videos/",
        "the optional videos target (GIF/MP4 animations, not in the default target)",
    ),
    (
        "readings/",
        "the sensitivity study's result trees, one per reading (the "
        "sensitivity target); its summary is committed as reports/physics",
    ),
    (
        "sensitivity/",
        "the sensitivity target's summary, committed as reports/physics "
        "with its own check",
    ),
    (
        "bends/",
        "the bends target's tables and figures (the paper's future work), "
        "committed as reports/future with its own check",
    ),
    (
        "FINGERPRINT",
        "the code fingerprint of a committed summary (reports/full): "
        "provenance, checked by shcsnake docs --fingerprint",
    ),
)
_MISSING = "(missing)"

#: The columns holding Monte-Carlo estimates, by file (a pattern of the path relative
#: to the results directory): the BCa bootstrap bounds and their Monte-Carlo errors
#: (``*_mcse``). What a column *is* decides its tolerance, not its name.
MONTE_CARLO_COLUMNS: dict[str, tuple[str, ...]] = {
    "stats/*/bca.csv": ("lower", "upper", "lower_mcse", "upper_mcse"),
    "*table5.csv": tuple(  # tables/, replicates/ and replicates/<draw>/
        f"{bound}{suffix}"
        for bound in ("cot_lower", "cot_upper", "v_lower", "v_upper")
        for suffix in ("", "_mcse")
    ),
}

_NUMBER = re.compile(r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?")


class ReportDiffError(ValueError):
    """Unusable input: the message names the directory, file or tolerance."""


def check_tolerance(name: str, value: float) -> float:
    """``value`` as a float, if it is a finite number >= 0; else ReportDiffError.

    An infinite tolerance would switch a comparison off without a word, a NaN one
    makes every comparison false, a negative one every comparison a change.
    """
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ReportDiffError(f"{name} must be a number, not {value!r}") from None
    if not (math.isfinite(v) and v >= 0):
        raise ReportDiffError(f"{name} must be a finite number >= 0, not {value!r}")
    return v


@dataclass(frozen=True)
class Tolerances:
    """The tolerances of a comparison (see the module rules); each is checked."""

    rtol: float = DEFAULT_RTOL
    bootstrap_rtol: float = DEFAULT_BOOTSTRAP_RTOL
    p_tol: float = DEFAULT_P_TOL
    image_tol: float = DEFAULT_IMAGE_TOL

    def __post_init__(self) -> None:
        for name in ("rtol", "bootstrap_rtol", "p_tol", "image_tol"):
            object.__setattr__(self, name, check_tolerance(name, getattr(self, name)))


@dataclass(frozen=True)
class Change:
    """One difference between the reference and the new tree."""

    file: str
    row: str
    column: str
    reference: str
    new: str
    diff: float | None = None
    #: what ``diff`` measures when it is not |new - reference| (e.g. "log10")
    unit: str = ""


@dataclass
class DiffResult:
    """The outcome of a comparison: the files compared and what changed."""

    files: list[str] = field(default_factory=list)
    changes: list[Change] = field(default_factory=list)

    @property
    def changed(self) -> bool:
        return bool(self.changes)


# --- which files ------------------------------------------------------------------


def is_excluded(rel: str, is_dir: bool = False) -> bool:
    """True when the path ``rel`` (relative to a tree, POSIX) is in :data:`EXCLUDED`."""
    parts = rel.split("/")
    for pattern, _ in EXCLUDED:
        if pattern.endswith("/"):
            top = parts[0] if (is_dir or len(parts) > 1) else None
            if top is not None and fnmatch(top, pattern[:-1]):
                return True
        elif "/" in pattern:
            if not is_dir and fnmatch(rel, pattern):
                return True
        elif any(fnmatch(part, pattern) for part in parts):
            return True
    return False


def mirrored_files(directory: str | Path) -> list[str]:
    """Every file under ``directory`` that a reference mirrors (POSIX, relative)."""
    root = Path(directory)
    found = []
    for here, dirs, files in os.walk(root):
        rel_here = Path(here).relative_to(root).as_posix()
        prefix = "" if rel_here == "." else f"{rel_here}/"
        dirs[:] = sorted(d for d in dirs if not is_excluded(prefix + d, is_dir=True))
        found += [prefix + f for f in files if not is_excluded(prefix + f)]
    return sorted(found)


def is_monte_carlo(file: str, column: str) -> bool:
    """True when ``column`` of ``file`` (relative path) holds Monte-Carlo estimates."""
    return any(
        fnmatch(file, pattern) and column in columns
        for pattern, columns in MONTE_CARLO_COLUMNS.items()
    )


def is_p_column(column: str) -> bool:
    """True when ``column`` holds p-values (:data:`P_COLUMN`)."""
    return P_COLUMN.search(column) is not None


# --- tables -----------------------------------------------------------------------

Table = tuple[list[str], list[list[str]]]  # header, rows


def _read_bytes(path: Path) -> bytes:
    from shcsnake.io import error_reason, input_problem

    problem = input_problem(path)
    if problem:
        raise ReportDiffError(f"cannot read {path}: it {problem}")
    try:
        return path.read_bytes()
    except OSError as exc:
        raise ReportDiffError(f"cannot read {path}: {error_reason(exc)}") from None


def _read_text(path: Path) -> str:
    try:
        return _read_bytes(path).decode("utf-8")
    except UnicodeDecodeError:
        raise ReportDiffError(f"cannot read {path}: not UTF-8 text") from None


def read_table(path: str | Path) -> Table:
    """The header and rows of a CSV file, every cell as written."""
    path = Path(path)
    text = _read_text(path)
    try:
        rows = list(csv.reader(io.StringIO(text, newline="")))
    except csv.Error as exc:
        raise ReportDiffError(f"cannot read {path}: {exc}") from None
    if not rows:
        raise ReportDiffError(f"cannot read {path}: empty file")
    header, body = rows[0], rows[1:]
    for i, row in enumerate(body, start=2):
        if len(row) != len(header):
            raise ReportDiffError(
                f"cannot read {path}: line {i} has {len(row)} fields, "
                f"the header {len(header)}"
            )
    return header, body


def _number(text: str) -> float | None:
    if _NUMBER.fullmatch(text) is None:
        return None
    value = float(text)
    return value if math.isfinite(value) else None


def _numbered(names: Iterable[str]) -> list[str]:
    """``names`` with a repeat numbered by its occurrence (``a``, ``a #2``)."""
    seen: dict[str, int] = {}
    out = []
    for n in names:
        seen[n] = seen.get(n, 0) + 1
        out.append(n if seen[n] == 1 else f"{n} #{seen[n]}")
    return out


def _key_columns(header: list[str], rows: list[list[str]]) -> list[int]:
    """The key of the module rules, as column indices (none: match by row number)."""
    text_cols = []
    for j in range(len(header)):
        if rows and all(r[j] != "" and _number(r[j]) is None for r in rows):
            text_cols.append(j)
        else:
            break
    for n in range(1, len(text_cols) + 1):
        if len({tuple(r[j] for j in text_cols[:n]) for r in rows}) == len(rows):
            return text_cols[:n]
    return text_cols


def _cell_change(
    ref: str, new: str, rtol: float, p_tol: float | None
) -> tuple[bool, float | None, str]:
    """(changed, measure, unit) of two cells; ``p_tol`` set for a p-value column."""
    if ref == new:
        return False, None, ""
    a, b = _number(ref), _number(new)
    if a is None or b is None:
        return True, None, ""
    if p_tol is not None and a >= 0 and b >= 0:  # a p-value (else: a number)
        if a <= P_FLOOR and b <= P_FLOOR:
            return False, None, ""
        if a > 0 and b > 0:
            d = abs(math.log10(b) - math.log10(a))
            return d > p_tol, d, "log10"
        return True, abs(a - b), ""  # zero against a p-value above the floor
    d = abs(a - b)
    return d > rtol * max(abs(a), abs(b)), d, ""


def _sequence(keys: list[str], start: int, n: int = 6) -> str:
    shown = keys[start : start + n]
    more = ", …" if start + n < len(keys) else ""
    return f"from #{start + 1}: " + ", ".join(shown) + more


def _order_change(
    name: str, what: str, where: str, ref: list[str], new: list[str]
) -> list[Change]:
    """One change when the items both lists share come in another order."""
    common = set(ref) & set(new)
    a, b = [k for k in ref if k in common], [k for k in new if k in common]
    if a == b:
        return []
    i = next(i for i, (x, y) in enumerate(zip(a, b, strict=True)) if x != y)
    return [Change(name, where, what, _sequence(a, i), _sequence(b, i))]


def compare_tables(
    name: str,
    ref: Table,
    new: Table,
    tolerances: Tolerances | None = None,
) -> list[Change]:
    """Differences between two tables (header, rows) read as text (module rules)."""
    tol = tolerances or Tolerances()
    (ref_head, ref_rows), (new_head, new_rows) = ref, new
    ref_cols, new_cols = _numbered(ref_head), _numbered(new_head)
    changes: list[Change] = [
        Change(name, "(all)", c, "column", _MISSING)
        for c in ref_cols
        if c not in new_cols
    ] + [
        Change(name, "(all)", c, _MISSING, "column")
        for c in new_cols
        if c not in ref_cols
    ]
    changes += _order_change(name, "(column order)", "(header)", ref_cols, new_cols)
    new_index = {c: j for j, c in enumerate(new_cols)}
    keys = []
    for j in _key_columns(ref_head, ref_rows):
        if ref_cols[j] not in new_index:
            break
        keys.append(j)
    common = [j for j, c in enumerate(ref_cols) if c in new_index and j not in keys]
    pairs = [(j, new_index[ref_cols[j]]) for j in common]

    def row_keys(rows: list[list[str]], cols: list[int]) -> list[str]:
        if not cols:
            return [f"row {i + 1}" for i in range(len(rows))]
        return _numbered(" / ".join(r[j] for j in cols) for r in rows)

    ref_keys = row_keys(ref_rows, keys)
    new_keys = row_keys(new_rows, [new_index[ref_cols[j]] for j in keys])
    if not keys and len(ref_rows) == len(new_rows) > 1:
        a = [tuple(r[j] for j, _ in pairs) for r in ref_rows]
        b = [tuple(r[k] for _, k in pairs) for r in new_rows]
        if a != b and sorted(a) == sorted(b):  # the same rows, reordered
            moved = [i for i in range(len(a)) if a[i] != b[i]]
            where = ", ".join(f"row {i + 1}" for i in moved[:6])
            return [
                *changes,
                Change(name, "(rows)", "(row order)", "", f"{where} moved"),
            ]
    changes += _order_change(name, "(row order)", "(rows)", ref_keys, new_keys)
    new_by_key = dict(zip(new_keys, new_rows, strict=True))
    for key, ref_row in zip(ref_keys, ref_rows, strict=True):
        new_row = new_by_key.get(key)
        if new_row is None:
            changes.append(Change(name, key, "(row)", "row", _MISSING))
            continue
        for j, k in pairs:
            col = ref_cols[j]
            rtol = tol.bootstrap_rtol if is_monte_carlo(name, col) else tol.rtol
            p_tol = tol.p_tol if is_p_column(col) else None
            changed, d, unit = _cell_change(ref_row[j], new_row[k], rtol, p_tol)
            if changed:
                changes.append(Change(name, key, col, ref_row[j], new_row[k], d, unit))
    ref_set = set(ref_keys)
    changes += [
        Change(name, k, "(row)", _MISSING, "row") for k in new_keys if k not in ref_set
    ]
    return changes


# --- text -------------------------------------------------------------------------


def compare_text(name: str, ref: str, new: str) -> list[Change]:
    """The first differing lines of two texts (:data:`MAX_TEXT_LINES`), then a count
    of the rest; row ``line N`` numbers the reference's lines (the new one's when the
    reference has no line there)."""
    if ref == new:
        return []
    a, b = ref.split("\n"), new.split("\n")
    pairs: list[tuple[str, str, str]] = []  # (row, reference line, new line)
    for op, i1, i2, j1, j2 in difflib.SequenceMatcher(
        None, a, b, autojunk=False
    ).get_opcodes():
        if op == "equal":
            continue
        for k in range(max(i2 - i1, j2 - j1)):
            i, j = i1 + k, j1 + k
            row = f"line {i + 1}" if i < i2 else f"line {j + 1} (new)"
            pairs.append(
                (row, a[i] if i < i2 else _MISSING, b[j] if j < j2 else _MISSING)
            )
    changes = [
        Change(name, row, "(text)", x, y) for row, x, y in pairs[:MAX_TEXT_LINES]
    ]
    if len(pairs) > MAX_TEXT_LINES:
        rest = len(pairs) - MAX_TEXT_LINES
        changes.append(Change(name, "…", "(text)", "", f"{rest} more differing lines"))
    return changes


# --- figures ----------------------------------------------------------------------


def _image(path: Path) -> tuple[str, np.ndarray]:
    """The PNG mode and the RGBA values (uint8, height x width x 4) of ``path``."""
    import numpy as np
    from PIL import Image, UnidentifiedImageError

    from shcsnake.io import input_problem

    problem = input_problem(path)
    if problem:
        raise ReportDiffError(f"cannot read {path}: it {problem}")
    try:
        with Image.open(path) as image:
            return image.mode, np.asarray(image.convert("RGBA"), dtype=np.uint8)
    except (OSError, UnidentifiedImageError, ValueError) as exc:
        raise ReportDiffError(f"cannot read {path} as an image: {exc}") from None


def _window_max(a: np.ndarray, b: np.ndarray, w: int) -> tuple[float, int, int, int]:
    """The largest mean absolute difference (0-1) of one channel over a ``w`` x ``w``
    window of two equal-size RGBA arrays: (value, channel, x, y of its corner)."""
    import numpy as np

    d = np.abs(a.astype(np.int32) - b.astype(np.int32))
    rows, cols = np.nonzero(d.any(axis=2))
    if rows.size == 0:
        return 0.0, 0, 0, 0
    h, width = d.shape[:2]
    wy, wx = min(w, h), min(w, width)
    # only the windows that touch a differing pixel: crop to those, exactly (integers)
    y0, y1 = max(int(rows.min()) - wy + 1, 0), min(int(rows.max()) + wy, h)
    x0, x1 = max(int(cols.min()) - wx + 1, 0), min(int(cols.max()) + wx, width)
    best = (-1, 0, 0, 0)
    for c in range(d.shape[2]):
        s = np.zeros((y1 - y0 + 1, x1 - x0 + 1), dtype=np.int64)
        s[1:, 1:] = d[y0:y1, x0:x1, c].cumsum(axis=0).cumsum(axis=1)
        m = s[wy:, wx:] - s[:-wy, wx:] - s[wy:, :-wx] + s[:-wy, :-wx]
        i, j = np.unravel_index(int(np.argmax(m)), m.shape)
        if m[i, j] > best[0]:
            best = (int(m[i, j]), c, x0 + int(j), y0 + int(i))
    total, c, x, y = best
    return total / (255.0 * wy * wx), c, x, y


def compare_images(
    name: str, ref: Path, new: Path, image_tol: float = DEFAULT_IMAGE_TOL
) -> list[Change]:
    """The changes of figure ``name``: its size, its PNG mode, and its largest windowed
    pixel difference when that exceeds ``image_tol`` (module rules)."""
    image_tol = check_tolerance("image_tol", image_tol)
    (mode_a, a), (mode_b, b) = _image(Path(ref)), _image(Path(new))
    if a.shape != b.shape:
        sizes = [f"{x.shape[1]}x{x.shape[0]} px" for x in (a, b)]
        return [Change(name, "(image)", "size", *sizes)]
    changes = []
    if mode_a != mode_b:
        changes.append(Change(name, "(image)", "mode", mode_a, mode_b))
    value, c, x, y = _window_max(a, b, IMAGE_WINDOW)
    if value > image_tol:
        w = IMAGE_WINDOW
        where = f"{'RGBA'[c]} at x {x}-{x + w - 1}, y {y}-{y + w - 1}"
        changes.append(
            Change(name, "(image)", f"{w}x{w} px window ({where})", "", "", value)
        )
    return changes


# --- trees ------------------------------------------------------------------------


def _check_dirs(ref_dir: Path, new_dir: Path) -> tuple[list[str], list[str]]:
    for d, what in ((ref_dir, "reference"), (new_dir, "new")):
        if not d.is_dir():
            raise ReportDiffError(f"{what} directory not found: {d}")
    ref_files, new_files = mirrored_files(ref_dir), mirrored_files(new_dir)
    if not any(f.endswith(".csv") for f in ref_files):
        raise ReportDiffError(f"no CSV files in reference directory {ref_dir}")
    if not set(ref_files) & set(new_files):
        raise ReportDiffError(
            f"{new_dir} holds none of the {len(ref_files)} files of {ref_dir}: "
            "not a results tree of this kind"
        )
    return ref_files, new_files


def compare_dirs(
    reference: str | Path,
    new: str | Path,
    rtol: float = DEFAULT_RTOL,
    bootstrap_rtol: float = DEFAULT_BOOTSTRAP_RTOL,
    image_tol: float = DEFAULT_IMAGE_TOL,
    p_tol: float = DEFAULT_P_TOL,
) -> DiffResult:
    """Compare every mirrored file of ``reference`` and ``new`` (module rules).

    Raises
    ------
    ReportDiffError
        A tolerance is not a finite number >= 0, a directory is missing, the
        reference holds no CSV, ``new`` none of the reference's files, or a file
        cannot be read.
    """
    tol = Tolerances(rtol, bootstrap_rtol, p_tol, image_tol)
    ref_dir, new_dir = Path(reference), Path(new)
    ref_files, new_files = _check_dirs(ref_dir, new_dir)
    result = DiffResult(files=sorted(set(ref_files) | set(new_files)))
    new_set, ref_set = set(new_files), set(ref_files)
    for f in result.files:
        if f not in new_set:
            result.changes.append(Change(f, "(file)", "", "file", _MISSING))
        elif f not in ref_set:
            result.changes.append(Change(f, "(file)", "", _MISSING, "file"))
        elif _read_bytes(ref_dir / f) == _read_bytes(new_dir / f):
            continue  # byte-identical: equal whatever the kind
        elif f.endswith(".csv"):
            a, b = read_table(ref_dir / f), read_table(new_dir / f)
            result.changes += compare_tables(f, a, b, tol)
        elif f.endswith(".png"):
            result.changes += compare_images(f, ref_dir / f, new_dir / f, tol.image_tol)
        else:
            a_text, b_text = _read_text(ref_dir / f), _read_text(new_dir / f)
            result.changes += compare_text(f, a_text, b_text)
    return result


def exact_diff(reference: str | Path, new: str | Path) -> DiffResult:
    """The mirrored files that are not byte-identical, PNGs aside (their pixels are
    what :func:`compare_dirs` compares; their bytes carry the encoder's choices), and
    those on one side only. No normalisation: no output records provenance."""
    ref_dir, new_dir = Path(reference), Path(new)
    ref_list, new_list = _check_dirs(ref_dir, new_dir)
    ref_files, new_files = set(ref_list), set(new_list)
    files = sorted(f for f in ref_files | new_files if not f.endswith(".png"))
    result = DiffResult(files=files)
    for f in files:
        a, b = ref_dir / f, new_dir / f
        if f not in new_files or f not in ref_files:
            side = "reference" if f in ref_files else "new"
            result.changes.append(Change(f, "(file)", f"only in {side}", "", ""))
        elif _read_bytes(a) != _read_bytes(b):
            result.changes.append(Change(f, "(file)", "bytes differ", "", ""))
    return result


# --- output -----------------------------------------------------------------------


def _show(text: str) -> str:
    """A cell or line as a person should see it: quoted when it is empty or has
    leading or trailing whitespace, which a Markdown table would hide."""
    if text != _MISSING and (text == "" or text != text.strip()):
        return json.dumps(text, ensure_ascii=False)
    return text


def _holds_values(c: Change) -> bool:
    """True when ``c``'s reference and new are a cell's or a line's text (not a
    description such as ``column`` or a row order)."""
    return c.row not in ("(file)", "(image)", "(header)", "(rows)", "(all)", "…") and (
        c.column != "(row)"
    )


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
        d = (
            ""
            if c.diff is None
            else f"{c.diff:.6g}" + (f" ({c.unit})" if c.unit else "")
        )
        values = (c.reference, c.new)
        if _holds_values(c):
            values = (_show(c.reference), _show(c.new))
        cells = (c.file, c.row, c.column, *values, d)
        lines.append("| " + " | ".join(_cell(x) for x in cells) + " |")
    return "\n".join(lines) + "\n"


def format_exact(result: DiffResult) -> str:
    """The files of :func:`exact_diff` that differ, one a line, with a summary."""
    n = len(result.files)
    if not result.changed:
        return f"{n} CSV and Markdown files byte-identical.\n"
    lines = [
        f"{len(result.changes)} of {n} CSV and Markdown files differ byte for byte:"
    ]
    lines += [f"{c.file}: {c.column}" for c in result.changes]
    return "\n".join(lines) + "\n"


def update_reference(reference: str | Path, new: str | Path) -> list[str]:
    """Make ``reference`` mirror ``new``: every mirrored file of ``new`` is written
    (all together, :func:`shcsnake.io.output_set`), then the mirrored files of the
    reference that ``new`` no longer has are removed (and folders left empty).

    Returns one line per action (``copied X`` / ``removed X``). Nothing is written
    when ``new`` is missing or holds no CSV.
    """
    import shutil

    from shcsnake.io import OutputError, output_set

    ref_dir, new_dir = Path(reference), Path(new)
    if not new_dir.is_dir():
        raise ReportDiffError(f"new directory not found: {new_dir}")
    selected = mirrored_files(new_dir)
    if not any(f.endswith(".csv") for f in selected):
        raise ReportDiffError(f"no CSV files in {new_dir}")
    if ref_dir.exists() and not ref_dir.is_dir():
        raise ReportDiffError(f"reference {ref_dir} exists and is not a directory")
    stale = (
        [f for f in mirrored_files(ref_dir) if f not in set(selected)]
        if ref_dir.is_dir()
        else []
    )
    try:
        with output_set(*(ref_dir / f for f in selected)) as temps:
            for f, tmp in zip(selected, temps, strict=True):
                shutil.copyfile(new_dir / f, tmp)
    except (OutputError, OSError) as exc:
        raise ReportDiffError(str(exc)) from None
    for f in stale:
        (ref_dir / f).unlink()
        for d in (ref_dir / f).parents:
            if d == ref_dir or any(d.iterdir()):
                break
            d.rmdir()
    return [f"copied {f}" for f in selected] + [f"removed {f}" for f in stale]
