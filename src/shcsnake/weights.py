"""The learned-weights file, ``weights.json``: its format, reading and writing.

``shcsnake learn`` writes it; the learned controllers (``shc_learned``,
``shc_learned_T``), Figures 6–7 and the scorecard read it. It is one JSON object::

    {
      "lambda": [[λ1, λ2, λ3, λ4], ...],   # 5 joints (tail first) x 4, finite numbers
      "iterations": 155, "converged": true, "cost": -1000.0, "v_avg": 0.3, "cot": 0.1,
      "config_hash": "...", "learning_hash": "...", "controller": "shc_lu_T",
      "seed_key": [4], "version": "0.1.0"
    }

Only ``lambda`` is read back; the other keys record how it was learned (``cost``,
``v_avg`` and ``cot`` are ``null`` when undefined). :func:`read_weights` rejects a
missing, empty, truncated or non-JSON file, a missing ``lambda``, a wrong shape and
non-finite values, each with a one-line message naming the file.

>>> import tempfile, pathlib
>>> p = pathlib.Path(tempfile.mkdtemp()) / "weights.json"
>>> _ = write_weights(p, [[3.0, 3.0, 7.0, 7.0]] * 5, {"iterations": 0})
>>> read_weights(p).shape
(5, 4)
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from shcsnake.io import json_depth, read_input_text, write_text_atomic

__all__ = [
    "LAMBDA_SHAPE",
    "WeightsError",
    "format_weights",
    "json_float",
    "read_weights",
    "write_weights",
]

#: λ of Eq. (13): joints 1 (tail) … 5 by [λ1, λ2, λ3, λ4].
LAMBDA_SHAPE = (5, 4)
#: A weights file is at most this large and this deeply nested (``learn`` writes
#: about 600 bytes, 3 levels deep), checked before it is parsed.
MAX_WEIGHTS_BYTES = 100_000
MAX_WEIGHTS_DEPTH = 8


class WeightsError(ValueError):
    """A weights file is unusable; the message names the file and the problem."""


def json_float(x: float) -> float | None:
    """``x`` for JSON: ``None`` when it is not finite (JSON has no NaN)."""
    return float(x) if math.isfinite(x) else None


def _missing(p: Path) -> FileNotFoundError:
    from shcsnake.layout import WEIGHTS  # lazily: layout reads the config

    return FileNotFoundError(
        f"learned weights not found: {p}; run `shcsnake learn --out {p.parent}` "
        f"or `snakemake results/{WEIGHTS}` first"
    )


def read_weights(path: str | Path) -> np.ndarray:
    """The learned λ (5, 4) of a ``weights.json``.

    Raises
    ------
    FileNotFoundError
        No such file (the message says how to make it).
    WeightsError
        Anything else that makes the file unusable (the message says what).
    """
    p = Path(path)
    text = read_input_text(
        p,
        what="learned weights file",
        limit=MAX_WEIGHTS_BYTES,
        error=WeightsError,
        too_big=lambda size: (
            f"{size:,} bytes; a weights file is at most {MAX_WEIGHTS_BYTES:,}"
        ),
        missing=_missing,
    )
    if not text.strip():
        raise WeightsError(f"learned weights file {p} is empty")
    if json_depth(text) > MAX_WEIGHTS_DEPTH:
        raise WeightsError(
            f"learned weights file {p} is nested more than {MAX_WEIGHTS_DEPTH} "
            "levels deep"
        )
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise WeightsError(
            f"learned weights file {p} is not valid JSON (truncated?): {exc}"
        ) from None
    if not isinstance(data, dict) or "lambda" not in data:
        raise WeightsError(f"learned weights file {p} has no 'lambda' key")
    try:
        lam = np.array(data["lambda"], dtype=np.float64)
    except (TypeError, ValueError):
        raise WeightsError(
            f"learned weights file {p}: 'lambda' must be a 5-by-4 array of numbers, "
            f"got {data['lambda']!r}"
        ) from None
    if lam.shape != LAMBDA_SHAPE:
        raise WeightsError(
            f"learned weights file {p}: 'lambda' must have shape (5, 4) "
            f"(joints x [lambda1..lambda4]), got {lam.shape}"
        )
    if not np.all(np.isfinite(lam)):
        raise WeightsError(f"learned weights file {p}: 'lambda' has non-finite values")
    return lam


def format_weights(lam: Any, info: Mapping[str, Any]) -> str:
    """The text of a ``weights.json``: ``lambda`` first, then ``info`` in its order."""
    arr = np.asarray(lam, dtype=np.float64)
    if arr.shape != LAMBDA_SHAPE or not np.all(np.isfinite(arr)):
        raise WeightsError(f"lambda must be a finite (5, 4) array, got {arr.shape}")
    return json.dumps({"lambda": arr.tolist(), **info}, indent=2) + "\n"


def write_weights(path: str | Path, lam: Any, info: Mapping[str, Any]) -> Path:
    """Write a ``weights.json`` atomically (see :func:`format_weights`)."""
    return write_text_atomic(path, format_weights(lam, info))
