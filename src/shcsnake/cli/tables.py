"""``shcsnake tables`` (Tables 4 and 5 and the energy accounts from results) and
``shcsnake table4`` (standalone)."""

from __future__ import annotations

import argparse
from pathlib import Path

from shcsnake import layout
from shcsnake.cli import UsageError
from shcsnake.cli._common import (
    add_config_options,
    add_force_option,
    check_duration,
    checked_outputs,
    config_from_args,
    read_csv_table,
    read_parquet_table,
    read_weights_file,
)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "tables",
        help="write Tables 4 and 5 (CSV, Markdown, LaTeX) from pipeline results",
        description="Tables 4 and 5 with the paper's values in adjacent columns "
        "(default), or with --only energy the energy accounts per experiment and "
        "controller (from --runs alone). Reads no config (so takes no --config or "
        "--set): every number comes from --runs and --stats, which were made under "
        "one.",
    )
    p.add_argument(
        "--runs", required=True, metavar="RUNS.parquet", help="aggregated runs"
    )
    p.add_argument(
        "--stats", metavar="DIR", help="stats dir with v_avg/ and cot/ (Table 5)"
    )
    p.add_argument(
        "--out", required=True, metavar="DIR", help="directory of the table files"
    )
    p.add_argument(
        "--only",
        choices=["4", "5", "energy"],
        help="write just one table (energy: not among the default two)",
    )
    add_force_option(p)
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
    q.add_argument(
        "--out",
        default=layout.default_path(layout.TABLES),
        metavar="DIR",
        help="directory of table4.csv/.md/.tex",
    )
    q.add_argument(
        "--weights", metavar="JSON", help="learned weights (default: config's)"
    )
    add_config_options(q)
    add_force_option(q)
    q.set_defaults(func=run_table4)


# The columns each table reads from the run rows, and from the BCa intervals.
READS = {
    "table4": ("experiment", "controller", "status", "v_avg", "cot", "cot_after_1s"),
    "table5": ("experiment", "controller", "status", "progress"),
    "energy": ("experiment", "controller", "status", "duration", "v_avg", "cot")
    + ("energy_first", "energy_end", "t_first", "t_end"),
}
BCA_COLUMNS = ("group", "lower", "upper")
TABLE_FORMATS = ("csv", "md", "tex")
TITLES = {
    "table4": "Table 4: obstacle-free swimming",
    "table5": "Table 5: uneven channels (BCa bounds ± Monte-Carlo error)",
    "energy": "Energy accounts: mean power per run (W; work on the robot, sinks < 0)",
}


def _files(names: list[str], out_dir: str, force: bool = True) -> list[Path]:
    """The files of tables ``names`` in ``out_dir``, checked writable (io.check_output)
    and, without ``force``, not a Snakemake workflow's outputs."""
    out = Path(out_dir)
    return checked_outputs(
        [out / f"{n}.{ext}" for n in names for ext in TABLE_FORMATS], force
    )


def _write_tables(tables: dict[str, object], out_dir: str) -> None:
    """Write every table of ``tables`` (name -> frame) as one set of files."""
    from shcsnake.io import output_set
    from shcsnake.tables import energy_display, table5_display, write_table

    display = {"table5": table5_display, "energy": energy_display}
    with output_set(*_files(list(tables), out_dir)) as temps:
        for name, df in tables.items():
            shown = display[name](df) if name in display else None
            write_table(df, temps[0].parent, name, TITLES[name], display=shown)


def _runs(path: str, names: list[str]):
    return read_parquet_table(path, "--runs", [c for n in names for c in READS[n]])


def run_tables(args: argparse.Namespace) -> int:
    from shcsnake.tables import energy_table, table4, table5

    names = {"4": ["table4"], "5": ["table5"], "energy": ["energy"]}.get(
        args.only, ["table4", "table5"]
    )
    if "table5" in names and not args.stats:
        raise UsageError(
            "Table 5 needs --stats DIR (with v_avg/bca.csv and cot/bca.csv)"
        )
    _files(names, args.out, args.force)
    runs = _runs(args.runs, names)
    tables = {}
    if "table4" in names:
        tables["table4"] = table4(runs)
    if "table5" in names:
        stats = Path(args.stats)
        bca = {
            m: read_csv_table(
                Path(layout.stats_file(m, "bca", stats)), "--stats", BCA_COLUMNS
            )
            for m in ("cot", "v_avg")
        }
        tables["table5"] = table5(runs, bca["cot"], bca["v_avg"])
    if "energy" in names:
        try:
            tables["energy"] = energy_table(runs)
        except ValueError as exc:
            raise UsageError(f"--runs {args.runs}: {exc}") from None
    _write_tables(tables, args.out)
    return 0


def run_table4(args: argparse.Namespace) -> int:
    import pandas as pd

    from shcsnake.experiments import learned_weights, run_experiment
    from shcsnake.tables import TABLE4_ORDER, table4
    from shcsnake.weights import WeightsError

    _files(["table4"], args.out, args.force)
    if args.weights and Path(args.weights).exists():  # a bad one, before simulating
        read_weights_file(args.weights, "--weights")
    if args.runs:
        runs = _runs(args.runs, ["table4"])
    else:
        cfg = config_from_args(args)
        duration = cfg["open_water"]["duration"]
        check_duration("open_water.duration", duration, cfg)
        frames = []
        for c in TABLE4_ORDER:
            try:
                weights = learned_weights(cfg, c, args.weights)
            except FileNotFoundError:
                continue  # a learned controller without weights stays 'pending'
            except WeightsError as exc:
                raise UsageError(f"--weights: {exc}") from None
            frames.append(
                run_experiment(cfg, "open_water", c, weights=weights, progress=False)[0]
            )
        runs = pd.concat(frames, ignore_index=True)
    df = table4(runs)
    _write_tables({"table4": df}, args.out)
    print(df.to_string(index=False))
    return 0
