"""Timing helper shared by the benchmark scripts."""

from __future__ import annotations

import time
from collections.abc import Callable


def verdict(value: float, target: float) -> str:
    """``(target ≤ T: met)`` or ``(target ≤ T: missed by Y %)``: issue 14's targets are
    all upper bounds."""
    if value <= target:
        return f"(target ≤ {target:g}: met)"
    return f"(target ≤ {target:g}: missed by {100 * (value / target - 1):.0f} %)"


def best_of(fn: Callable[[], object], repeats: int) -> float:
    """The shortest wall time (s) of ``repeats`` calls of ``fn`` (a shared machine
    only ever adds time)."""
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best
