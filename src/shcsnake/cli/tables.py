"""``shcsnake tables`` (Tables 4 and 5 from results) and ``shcsnake table4`` (standalone)."""

from __future__ import annotations

import argparse
from pathlib import Path

from shcsnake.cli import UsageError
from shcsnake.cli._common import add_config_options, config_from_args


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "tables",
        help="write Tables 4 and 5 (CSV, Markdown, LaTeX) from pipeline results",
        description="Tables 4 and 5 with the paper's values in adjacent columns.",
    )
    p.add_argument(
        "--runs", required=True, metavar="RUNS.parquet", help="aggregated runs"
    )
    p.add_argument(
        "--stats", metavar="DIR", help="stats dir with v_avg/ and cot/ (Table 5)"
    )
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--only", choices=["4", "5"], help="write just one table")
    p.set_defaults(func=run_tables)

    q = sub.add_parser(
        "table4",
        help="simulate the open-water controllers and write Table 4",
        description="Run the open-water experiment (or read --runs) and write "
        "table4.csv/.md/.tex. Learned rows read 'pending' until weights exist.",
    )
    q.add_argument(
        "--runs", metavar="RUNS.parquet", help="use these runs instead of simulating"
    )
    q.add_argument("--out", default="results/tables", metavar="DIR")
    q.add_argument(
        "--weights", metavar="JSON", help="learned weights (default: config's)"
    )
    add_config_options(q)
    q.set_defaults(func=run_table4)


def _read(path: str):
    import pandas as pd

    p = Path(path)
    if not p.exists():
        raise UsageError(f"file not found: {p}")
    return pd.read_parquet(p) if p.suffix == ".parquet" else pd.read_csv(p)


def run_tables(args: argparse.Namespace) -> int:
    from shcsnake.tables import table4, table5, write_table

    runs = _read(args.runs)
    if args.only in (None, "4"):
        write_table(table4(runs), args.out, "table4", "Table 4: obstacle-free swimming")
    if args.only in (None, "5"):
        if not args.stats:
            raise UsageError(
                "Table 5 needs --stats DIR (with v_avg/bca.csv and cot/bca.csv)"
            )
        bca_cot = _read(str(Path(args.stats) / "cot" / "bca.csv"))
        bca_v = _read(str(Path(args.stats) / "v_avg" / "bca.csv"))
        write_table(
            table5(runs, bca_cot, bca_v), args.out, "table5", "Table 5: uneven channels"
        )
    return 0


def run_table4(args: argparse.Namespace) -> int:
    import pandas as pd

    from shcsnake.experiments import learned_weights, run_experiment
    from shcsnake.tables import TABLE4_ORDER, table4, write_table

    if args.runs:
        runs = _read(args.runs)
    else:
        cfg = config_from_args(args)
        frames = []
        for c in TABLE4_ORDER:
            try:
                weights = learned_weights(cfg, c, args.weights)
            except FileNotFoundError:
                continue  # a learned controller without weights stays 'pending'
            frames.append(
                run_experiment(cfg, "open_water", c, weights=weights, progress=False)[0]
            )
        runs = pd.concat(frames, ignore_index=True)
    df = table4(runs)
    write_table(df, args.out, "table4", "Table 4: obstacle-free swimming")
    print(df.to_string(index=False))
    return 0
