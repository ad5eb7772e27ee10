"""``shcsnake stats``: Kruskal--Wallis, Dunn--Šidák and BCa intervals of one metric.

SPEC §9::

    shcsnake stats RUNS.parquet --value COLUMN --group COLUMN --out DIR
        [--seed N] [--n-resamples B] [--confidence C] [--alpha A] [--mc-replicates R]
        [--query PANDAS_QUERY] [--order G1,G2,...] [--config FILE] [--set KEY=VALUE]

writes ``DIR/kruskal.csv``, ``DIR/dunn.csv`` and ``DIR/bca.csv`` (see
:func:`shcsnake.stats.run_stats`) and prints one line of JSON with the Kruskal--Wallis
result. The seed, resamples, confidence and alpha default to the config's ``seed`` and
``stats.n_resamples``, ``stats.confidence``, ``stats.alpha`` (packaged config unless
``--config``; ``--set`` overrides keys).

``shcsnake power [--config FILE] [--set KEY=VALUE] --out results/stats/power.csv``
writes the a priori sample size of §2.3.3 (:func:`shcsnake.stats.power_analysis`: the
config's ``stats.power_effect_size``, ``stats.power_alpha``, ``stats.power_target``, one
group per uneven-channel controller) and prints it as one line of JSON.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

from shcsnake import layout
from shcsnake.cli import UsageError
from shcsnake.cli._common import (
    add_config_options,
    add_out_dir_option,
    config_from_args,
    out_dir,
    read_parquet_table,
    to_json,
    usage_errors,
)

if TYPE_CHECKING:  # loaded where used: start-up
    import pandas as pd

__all__ = ["register", "run", "run_power"]

#: At most this many Monte-Carlo bootstrap seeds per BCa bound (the study: 20); each
#: reruns the bootstrap of every group.
MAX_MC_REPLICATES = 100


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``stats`` parser to the ``shcsnake`` sub-commands."""
    p = subparsers.add_parser(
        "stats",
        help="Kruskal-Wallis, Dunn-Sidak and BCa intervals of one metric",
        description="Kruskal-Wallis test, Dunn post-hoc with Sidak adjustment and BCa "
        "bootstrap intervals of the mean of one metric per group (paper §3.3, "
        "Table 5). Writes kruskal.csv, dunn.csv and bca.csv to --out.",
    )
    p.add_argument("runs", metavar="RUNS.parquet", help="run table (parquet)")
    p.add_argument("--value", required=True, metavar="COLUMN", help="numeric metric")
    p.add_argument("--group", required=True, metavar="COLUMN", help="grouping column")
    add_out_dir_option(p)
    p.add_argument(
        "--n-resamples",
        type=int,
        default=None,
        metavar="B",
        help="bootstrap resamples, at most the schema's stats.n_resamples maximum "
        "(default: config stats.n_resamples)",
    )
    p.add_argument(
        "--confidence",
        type=float,
        default=None,
        metavar="C",
        help="BCa confidence level (default: config stats.confidence)",
    )
    p.add_argument(
        "--alpha",
        type=float,
        default=None,
        metavar="A",
        help="family-wise level of the Dunn intervals (default: config stats.alpha)",
    )
    p.add_argument(
        "--mc-replicates",
        type=int,
        default=None,
        metavar="R",
        help="bootstrap seeds of the Monte-Carlo error of each BCa bound, at most "
        f"{MAX_MC_REPLICATES} (default: 20; 0 skips it)",
    )
    p.add_argument(
        "--query",
        default=None,
        metavar="PANDAS_QUERY",
        help="keep only rows matching this DataFrame.query expression",
    )
    p.add_argument(
        "--order",
        default=None,
        metavar="G1,G2,...",
        help="comma-separated group order (default: categorical order or first "
        "appearance)",
    )
    add_config_options(p)  # --config, --set, --seed
    p.set_defaults(func=run)

    q = subparsers.add_parser(
        "power",
        help="a priori sample size of the uneven-channel study (one-way ANOVA)",
        description="G*Power's one-way ANOVA calculation of paper §2.3.3 from the "
        "config's stats.power_effect_size, stats.power_alpha and stats.power_target, "
        "one group per uneven-channel controller: total and per-group sample size, the "
        "achieved power, and the power of the design's uneven.n_channels.",
    )
    q.add_argument(
        "--out", required=True, metavar="FILE.csv", help="output CSV (one row)"
    )
    add_config_options(q)
    q.set_defaults(func=run_power)


def _check_columns(df: pd.DataFrame, value: str, group: str) -> None:
    import pandas as pd

    for option, name in (("--value", value), ("--group", group)):
        if name not in df.columns:
            cols = ", ".join(map(str, df.columns))
            raise UsageError(f"{option}: unknown column '{name}' (columns: {cols})")
    col = df[value]
    if not pd.api.types.is_numeric_dtype(col) or pd.api.types.is_bool_dtype(col):
        raise UsageError(
            f"--value: column '{value}' is not numeric (dtype {col.dtype})"
        )


def run(args: argparse.Namespace) -> int:
    """Run ``shcsnake stats``; return the exit code."""
    from shcsnake.io import output_set
    from shcsnake.stats import MC_REPLICATES, run_stats

    df = read_parquet_table(args.runs, "RUNS.parquet")
    if args.query:
        try:
            df = df.query(args.query)
        except Exception as exc:  # pandas raises many types for a bad expression
            msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            raise UsageError(f"--query {args.query!r} failed: {msg}") from None
    _check_columns(df, args.value, args.group)

    cfg = config_from_args(args)  # validates --seed and --set
    st = cfg["stats"]
    seed = cfg["seed"]
    n_resamples = (
        args.n_resamples if args.n_resamples is not None else st["n_resamples"]
    )
    confidence = args.confidence if args.confidence is not None else st["confidence"]
    alpha = args.alpha if args.alpha is not None else st["alpha"]
    from shcsnake.config import load_schema

    most = load_schema()["properties"]["stats"]["properties"]["n_resamples"]["maximum"]
    if not 1 <= n_resamples <= most:
        raise UsageError(
            f"--n-resamples must be an integer in [1, {most:,}], got {n_resamples}"
        )
    if not 0.0 < confidence < 1.0:
        raise UsageError(f"--confidence must be in (0, 1), got {confidence}")
    if not 0.0 < alpha < 1.0:
        raise UsageError(f"--alpha must be in (0, 1), got {alpha}")
    mc_replicates = MC_REPLICATES if args.mc_replicates is None else args.mc_replicates
    if not 0 <= mc_replicates <= MAX_MC_REPLICATES:
        raise UsageError(
            f"--mc-replicates must be an integer in [0, {MAX_MC_REPLICATES}], "
            f"got {mc_replicates}"
        )

    order = None
    if args.order:
        order = _parse_order(args.order, df[args.group])

    out = out_dir(args.out)
    files = [out / layout.stats_table(name) for name in layout.STATS_FILES]
    with output_set(*files) as temps:  # all three or none
        res = run_stats(
            df,
            args.value,
            args.group,
            temps[0].parent,
            seed=seed,
            n_resamples=n_resamples,
            confidence=confidence,
            alpha=alpha,
            order=order,
            mc_replicates=mc_replicates,
        )
    kw = res.kruskal
    summary = {
        "value": args.value,
        "group": args.group,
        "H": kw.H,
        "p": kw.p,
        "df": kw.df,
        "n_total": kw.n_total,
        "seed": seed,
        "n_resamples": n_resamples,
        "mc_replicates": mc_replicates,
        "reason": kw.reason,
        "out": str(Path(args.out)),
    }
    print(to_json(summary))
    return 0


def run_power(args: argparse.Namespace) -> int:
    """Run ``shcsnake power``; return the exit code."""
    from shcsnake.io import check_output
    from shcsnake.stats import power_analysis, write_power

    cfg = config_from_args(args)
    check_output(args.out)
    with usage_errors(ValueError):
        result = power_analysis(cfg)
    path = write_power(result, args.out)
    print(to_json(result | {"out": str(path)}))
    return 0


def _parse_order(text: str, col: pd.Series) -> list[Any]:
    """Split ``--order`` and map each name onto the column's labels (by their text)."""
    import pandas as pd

    names = [s.strip() for s in text.split(",") if s.strip()]
    if len(set(names)) != len(names):
        raise UsageError(f"--order repeats a group: {text!r}")
    labels = {str(v): v for v in pd.unique(col.dropna())}
    if isinstance(col.dtype, pd.CategoricalDtype):
        labels = {str(c): c for c in col.dtype.categories} | labels
    unknown = [s for s in names if s not in labels]
    if unknown:
        raise UsageError(f"--order: unknown group(s) {', '.join(unknown)}")
    return [labels[s] for s in names]
