"""``shcsnake screening design|point|collect|report``: the screening study (SPEC §12).

* ``design`` writes the Morris design of the config's ``screening`` section
  (:func:`shcsnake.screening.design`: SALib's, seeded from the config's seed) as
  ``design.csv``: one row per point, the base first.
* ``point`` runs one point: every controller of ``uneven.controllers`` in the point's
  channels, under the point's config (``results/config/HASH.yaml``, which the workflow
  writes for each point), and writes ``OUT/uneven/<controller>.parquet`` (the layout
  of a results tree).
* ``collect`` reads every point's run tables into ``points.csv`` (the Table 5
  quantities per point and controller).
* ``report`` writes ``morris.csv`` (mu, mu*, sigma, mu_star_conf per parameter and
  quantity), ``robustness.csv`` and ``.md`` (the share of points where each ordering
  claim holds), ``summary.md`` and the figure ``mu_star.png`` (and ``.pdf``).

Bad input (a config without a screening section, a range that makes an invalid
point, a missing or foreign point table) is a one-line error, exit code 2, nothing
written.
"""

from __future__ import annotations

import argparse

from shcsnake import layout
from shcsnake.cli import UsageError
from shcsnake.cli._common import (
    add_config_options,
    add_out_dir_option,
    config_from_args,
    csv_text,
    out_dir,
    read_channels_table,
    read_csv_table,
    read_parquet_table,
    to_json,
    usage_errors,
    weights_for,
)

__all__ = ["register", "run_collect", "run_design", "run_point", "run_report"]

#: The report's text files, its figure (PNG) and the figure's PDF twin.
REPORT_FILES = tuple(
    layout.SCREENING_FILES[k]
    for k in ("morris", "robustness", "robustness_md", "summary")
)
FIGURE, FIGURE_PDF = layout.SCREENING_FILES["figure"], layout.SCREENING_FILES["pdf"]


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "screening",
        help="the screening study: Morris design, one point's runs, collect, report",
        description="The screening study (SPEC §12, docs/screening.md): Morris "
        "elementary effects (SALib) of the parameters the paper leaves open on the "
        "uneven experiment's Table 5 quantities, and the robustness of the paper's "
        "ordering claims. 'snakemake --cores 2 screening' runs all four steps.",
    )
    sub = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    for add in (_register_design, _register_point, _register_collect, _register_report):
        add(sub)


def _register_design(sub: argparse._SubParsersAction) -> None:
    d = sub.add_parser(
        "design",
        help="write the Morris design (design.csv)",
        description="Write SALib's Morris design of the config's screening section, "
        "seeded from its seed, to OUT: one row per point (the base first), each "
        "screened key's value and grid level.",
    )
    add_config_options(d)
    d.add_argument("--out", required=True, metavar="design.csv", help="output CSV")
    d.set_defaults(func=run_design)


def _register_point(sub: argparse._SubParsersAction) -> None:
    q = sub.add_parser(
        "point",
        help="run one point: its controllers in its channels",
        description="Run each controller of --controllers (default: every one of "
        "uneven.controllers) in the first uneven.n_channels channels of CHANNELS "
        "under the point's config (--config) and write their run rows to OUT.",
    )
    add_config_options(q)
    q.add_argument(
        "--channels", required=True, metavar="FILE", help="the point's channels"
    )
    q.add_argument(
        "--weights",
        metavar="JSON",
        help="learned weights (for the learned controllers)",
    )
    q.add_argument(
        "--controllers",
        nargs="+",
        metavar="NAME",
        help="the controllers to run (default: uneven.controllers)",
    )
    q.add_argument("--out", required=True, metavar="RUNS.parquet", help="run rows")
    q.add_argument(
        "--threads", type=int, default=1, help="runs simulated at a time, in threads"
    )
    q.set_defaults(func=run_point)


def _register_collect(sub: argparse._SubParsersAction) -> None:
    c = sub.add_parser(
        "collect",
        help="the Table 5 quantities of every point (points.csv)",
        description="Read every point's uneven runs (from the files of --runs, each "
        "point's from the tree that makes them) and write the quantities per point "
        "and controller to OUT, under the config's metric readings.",
    )
    add_config_options(c)
    c.add_argument(
        "--runs",
        nargs="+",
        required=True,
        metavar="FILE",
        help="the run files of the points' trees (and any other tree they share)",
    )
    c.add_argument(
        "--root",
        default=layout.ROOT,
        metavar="DIR",
        help="the results tree the points' trees lie in (default: results)",
    )
    c.add_argument("--out", required=True, metavar="points.csv", help="output CSV")
    c.set_defaults(func=run_collect)


def _register_report(sub: argparse._SubParsersAction) -> None:
    r = sub.add_parser(
        "report",
        help="Morris indices, robustness of the ordering claims, summary, figure",
        description="From the design and the points' quantities write OUT/morris.csv, "
        "OUT/robustness.csv, OUT/robustness.md, OUT/summary.md and OUT/mu_star.png "
        "(and .pdf).",
    )
    add_config_options(r)
    r.add_argument("--design", required=True, metavar="design.csv", help="the design")
    r.add_argument("--points", required=True, metavar="points.csv", help="quantities")
    add_out_dir_option(r)
    r.set_defaults(func=run_report)


def _screening_config(args: argparse.Namespace) -> dict:
    from shcsnake.screening import ScreeningError, parameters

    cfg = config_from_args(args)
    with usage_errors(ScreeningError):
        parameters(cfg)
    return cfg


def run_design(args: argparse.Namespace) -> int:
    from shcsnake.io import check_output, write_text_atomic
    from shcsnake.screening import ScreeningError, design, point_configs

    cfg = _screening_config(args)
    check_output(args.out)
    with usage_errors(ScreeningError):
        table = design(cfg)
        point_configs(cfg)  # every point must be a valid config
    write_text_atomic(args.out, csv_text(table))
    print(to_json({"out": args.out, "points": len(table)}))
    return 0


def run_point(args: argparse.Namespace) -> int:
    import pandas as pd

    import shcsnake
    from shcsnake.config import config_hash
    from shcsnake.experiments import run_experiment
    from shcsnake.io import check_output, write_parquet_atomic

    cfg = config_from_args(args)
    if args.threads < 1:
        raise UsageError(f"--threads must be >= 1, got {args.threads}")
    study = list(shcsnake.study_controllers(cfg))
    chosen = args.controllers or study
    unknown = [c for c in chosen if c not in study]
    if unknown:
        raise UsageError(
            f"--controllers: {unknown[0]!r} is not one of uneven.controllers "
            f"({', '.join(study)})"
        )
    if len(set(chosen)) != len(chosen):
        raise UsageError("--controllers: a controller is given twice")
    check_output(args.out)
    channels = read_channels_table(args.channels, "--channels")
    n = int(cfg["uneven"]["n_channels"])
    have = int(channels["channel"].nunique())
    if have < n:
        raise UsageError(
            f"--channels {args.channels} has {have} channels, the point needs {n}"
        )
    weights = {c: weights_for(cfg, c, args.weights) for c in chosen}
    tables = []
    for c in chosen:
        runs, _ = run_experiment(
            cfg, "uneven", c, channels=channels, weights=weights[c], progress=False,
            threads=args.threads,
        )  # fmt: skip
        tables.append(runs)
    meta = {"config_hash": config_hash(cfg), "experiment": "uneven"}
    write_parquet_atomic(pd.concat(tables, ignore_index=True), args.out, meta)
    print(
        to_json(
            {
                "out": args.out,
                "controllers": chosen,
                "runs": len(tables[0]) * len(chosen),
            }
        )
    )
    return 0


def run_collect(args: argparse.Namespace) -> int:
    import os

    import shcsnake
    from shcsnake.io import check_output, write_text_atomic
    from shcsnake.screening import ScreeningError, collect, point_configs, run_file

    cfg = _screening_config(args)
    check_output(args.out)
    study = list(shcsnake.study_controllers(cfg))
    with usage_errors(ScreeningError):
        points = point_configs(cfg, args.root)
    given = {os.path.normpath(p): p for p in args.runs}
    read: dict[str, object] = {}
    tables = {}
    for name in points:
        frames = []
        for c in study:
            path = os.path.normpath(run_file(points, name, c))
            if path not in given:
                raise UsageError(
                    f"--runs: point {name}'s runs of {c} are in {path}, which is not "
                    "given"
                )
            if path not in read:
                read[path] = read_parquet_table(
                    given[path],
                    "--runs",
                    ("experiment", "controller", "status", "v_avg"),
                )
            frame = read[path]
            mine = frame[frame["controller"].astype(str) == c]
            if mine.empty:
                raise UsageError(f"--runs {given[path]} holds no runs of {c}")
            frames.append(mine)
        tables[name] = frames
    with usage_errors(ScreeningError):
        result = collect(cfg, tables)
    write_text_atomic(args.out, csv_text(result))
    print(to_json({"out": args.out, "points": len(tables), "files": len(read)}))
    return 0


def run_report(args: argparse.Namespace) -> int:
    from shcsnake.figures._style import save_figure
    from shcsnake.figures.screening import plot_screening
    from shcsnake.io import output_set, write_text_atomic
    from shcsnake.screening import (
        POINT_COLUMNS,
        ScreeningError,
        design,
        format_robustness,
        format_summary,
        morris_indices,
        robustness,
    )

    cfg = _screening_config(args)
    table = read_csv_table(args.design, "--design", ("point", "trajectory"))
    points = read_csv_table(args.points, "--points", POINT_COLUMNS)
    expected = design(cfg)
    if list(table["point"]) != list(expected["point"]) or not table[
        [c for c in expected.columns if c.startswith("level:")]
    ].equals(expected[[c for c in expected.columns if c.startswith("level:")]]):
        raise UsageError(
            f"--design {args.design} is not the design of this config's screening "
            "section (rerun shcsnake screening design)"
        )
    out = out_dir(args.out)
    with usage_errors(ScreeningError):
        morris = morris_indices(cfg, table, points)
        rob = robustness(points)
    report = layout.SCREENING_FILES
    texts = {
        report["morris"]: csv_text(morris),
        report["robustness"]: csv_text(rob),
        report["robustness_md"]: format_robustness(rob, cfg),
        report["summary"]: format_summary(cfg, points, morris, rob),
    }
    files = [out / n for n in (*REPORT_FILES, FIGURE, FIGURE_PDF)]
    with output_set(*files) as temps:
        for name, tmp in zip(REPORT_FILES, temps, strict=False):
            write_text_atomic(tmp, texts[name])
        save_figure(plot_screening(morris, cfg), temps[len(REPORT_FILES)])
    print(to_json({"out": [str(f) for f in files]}))
    return 0
