"""The core of the claims' metrics: what they return, what they read, and the registry.

* :class:`Ours` -- our value of a claim (with an extra condition, a note, an error);
  :class:`Missing` -- an input a claim needs is absent.
* :class:`Inputs` -- the pipeline's outputs, loaded lazily; :data:`CONFIG_READS` --
  the config fields the metrics read.
* :data:`METRICS` and :func:`metric` -- the registry of named metrics, filled by the
  section modules (:mod:`shcsnake.claim_metrics`).
* :func:`experiment_runs`, :func:`get_column`, :func:`as_str`, :func:`relative_pct`,
  :func:`format_list` -- the access and formatting helpers the sections share.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from shcsnake import layout

if TYPE_CHECKING:
    from shcsnake.study import Study

__all__ = [
    "ALPHA",
    "CONFIG_READS",
    "METRICS",
    "Inputs",
    "Missing",
    "Ours",
    "as_str",
    "experiment_runs",
    "format_list",
    "get_column",
    "metric",
    "relative_pct",
]

#: The config fields the claims' metrics read (``Inputs.config``; a section stands for
#: every field under it), beyond their files: the workflow's rerun param of the
#: scorecard and of a draw's claims (:func:`shcsnake.stages.fields_key`).
#: tests/test_stages.py evaluates every claim on a config that records its reads. The
#: controllers a claim compares are the config's (:attr:`Inputs.controllers`).
CONFIG_READS = ("robot", "shc.lambda", "uneven.controllers", "uneven.lead_in_length")

ALPHA = 0.05  # significance level of the p-value claims


class Missing(Exception):
    """An input a claim needs is absent: the claim reads ``n/a``."""


@dataclass(frozen=True)
class Ours:
    """Our value of a claim, an optional extra condition ``ok`` and a note.

    ``error`` is the Monte-Carlo standard error of a value that comes from a random
    method (a bootstrap bound); the scorecard then says when the verdict is within
    two errors of flipping.

    Two fields serve the judgement over replicated channel draws (SPEC §11,
    :mod:`shcsnake.replicates`): ``count`` = (runs in the class, runs) of a
    percentage or a count of runs (Fisher's exact test against the paper's count),
    and ``statistic``, the test statistic behind a p-value (Kruskal–Wallis H, or the
    signed Dunn z, positive where ``a`` ranks higher).
    """

    value: Any
    ok: bool | None = None
    note: str = ""
    error: float | None = None
    count: tuple[int, int] | None = None
    statistic: float | None = None


# ----------------------------------------------------------------------------- inputs


@dataclass
class Inputs:
    """The pipeline outputs a scorecard reads, loaded lazily (missing → :class:`Missing`).

    Parameters
    ----------
    results : directory holding ``runs.parquet``, ``stats/``, ``learning/`` and
        ``channels/`` (the defaults of the other paths).
    runs, stats, weights, channels : explicit paths overriding the defaults.
    cfg : a validated config; default: the packaged paper config.
    frames : in-memory stand-ins (keys ``runs``, ``channels``, ``stats/v_avg/dunn``, …)
        used instead of files (tests).
    """

    results: str | Path = layout.ROOT
    runs: str | Path | None = None
    stats: str | Path | None = None
    weights: str | Path | None = None
    channels: str | Path | None = None
    cfg: dict[str, Any] | None = None
    frames: dict[str, Any] = field(default_factory=dict)

    #: What a claim can read that a replicated channel draw changes: the uneven runs,
    #: their statistics and the channels themselves (:attr:`reads`).
    DRAWN = frozenset({"uneven", "stats", "channels"})

    def __post_init__(self) -> None:
        r = Path(self.results)
        self.runs_path = Path(self.runs or r / layout.RUNS)
        self.stats_dir = Path(self.stats or r / layout.STATS)
        self.weights_path = Path(self.weights or r / layout.WEIGHTS)
        self.channels_path = Path(self.channels or r / layout.CHANNELS)
        self._cache: dict[str, Any] = {}
        #: the inputs read so far: experiment names of the run rows, "stats",
        #: "channels", "weights" (:meth:`reading` resets it for one claim)
        self.reads: set[str] = set()

    def reads_draw(self) -> bool:
        """Whether anything read since the last reset depends on the channel draw."""
        return bool(self.reads & self.DRAWN)

    def _load(self, key: str, path: Path, reader: Callable[[Path], Any]) -> Any:
        if key in self.frames:
            return self.frames[key]
        if key not in self._cache:
            if not path.is_file():
                self._cache[key] = Missing(f"missing {path}")
            else:
                try:
                    self._cache[key] = reader(path)
                except Exception as exc:  # unreadable counts as missing
                    self._cache[key] = Missing(f"unreadable {path}: {exc}")
        value = self._cache[key]
        if isinstance(value, Missing):
            raise value
        return value

    def run_rows(self) -> pd.DataFrame:
        """``runs.parquet``."""
        return self._load("runs", self.runs_path, pd.read_parquet)

    def stat(self, value: str, name: str) -> pd.DataFrame:
        """``stats/{value}/{name}.csv`` (``name``: kruskal, dunn or bca)."""
        path = Path(layout.stats_file(value, name, self.stats_dir))
        self.reads.add("stats")
        return self._load(f"stats/{value}/{name}", path, pd.read_csv)

    def learned_lambda(self) -> np.ndarray:
        """The learned λ (5 × 4) of ``learning/weights.json``."""
        from shcsnake.weights import read_weights as load_weights

        self.reads.add("weights")
        if "weights" in self.frames:
            return np.asarray(self.frames["weights"], dtype=float)
        return self._load("weights", self.weights_path, load_weights)

    def channel_table(self) -> pd.DataFrame:
        """``channels/uneven.parquet``: the wall vertices of the uneven channels."""
        self.reads.add("channels")
        return self._load("channels", self.channels_path, pd.read_parquet)

    @cached_property
    def config(self) -> dict[str, Any]:
        """The config given, else the packaged paper config."""
        if self.cfg is not None:
            return self.cfg
        from shcsnake.config import load_config

        return load_config()

    @cached_property
    def study(self) -> Study:
        """The study of :attr:`config` (:class:`shcsnake.study.Study`)."""
        from shcsnake.study import Study

        return Study.from_config(self.config)

    @property
    def controllers(self) -> tuple[str, ...]:
        """The controllers the claims compare, in the study's order: the judged
        experiment's of the run's config (``Study.judged_controllers``; the paper's
        five in the default config)."""
        return self.study.judged_controllers


# --------------------------------------------------------------------------- registry

#: name → metric function ``f(inputs, **args) -> float | Ours``.
METRICS: dict[str, Callable[..., Any]] = {}


def metric(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Register ``fn`` in :data:`METRICS` under its name (a name once only: the
    section modules must not shadow each other's metrics)."""
    params = list(inspect.signature(fn).parameters)
    if not params or params[0] != "inp":
        raise TypeError(f"metric {fn.__name__} must take the Inputs first (inp)")
    known = METRICS.get(fn.__name__)
    if known is not None and known.__module__ != fn.__module__:
        raise TypeError(
            f"metric {fn.__name__} of {fn.__module__} is already registered by "
            f"{known.__module__}"
        )
    METRICS[fn.__name__] = fn
    return fn


# ------------------------------------------------------------------------ data access


def as_str(s: pd.Series) -> pd.Series:
    """``s`` as strings (the run tables' categorical labels compared as text)."""
    return s.astype(str)


def experiment_runs(inp: Inputs, name: str) -> pd.DataFrame:
    """The run rows of experiment ``name``, recorded in ``inp.reads`` (Missing if
    there are none)."""
    inp.reads.add(name)
    runs = inp.run_rows()
    for col in ("experiment", "controller"):
        if col not in runs.columns:
            raise Missing(f"runs.parquet has no '{col}' column")
    sel = runs[as_str(runs["experiment"]) == name]
    if sel.empty:
        raise Missing(f"no {name} runs in {layout.RUNS}")
    return sel


def get_column(df: pd.DataFrame, col: str) -> pd.Series:
    """Column ``col`` of run rows ``df`` (Missing if runs.parquet lacks it)."""
    if col not in df.columns:
        raise Missing(f"runs.parquet has no '{col}' column")
    return df[col]


def relative_pct(a: float, b: float) -> float:
    """Relative difference of a over b in %."""
    return 100.0 * (a / b - 1.0) if b != 0 else np.nan


def format_list(xs: Iterable[float], digits: int = 3) -> str:
    """``[x1, x2, ...]`` with ``digits`` significant digits (a note's numbers)."""
    return "[" + ", ".join(f"{x:.{digits}g}" for x in xs) + "]"
