"""``shcsnake figures``: draw one of the paper's figures from a results directory.

::

    shcsnake figures FIG --results DIR --out PATH.png [--config FILE] [--set KEY=VALUE]

FIG is one of ``fig04 … fig10, figS1, figS2, figS3, figR1, figE1``: the figures of
:data:`shcsnake.figures.registry.FIGURES`, which lists the files each reads (paths
relative to DIR; the workflow's rules take their inputs from the same table, and
``shcsnake figures --help`` prints it) and draws them. The PNG is written to PATH.png
and the PDF beside it (same stem), both atomically and with deterministic metadata
(:func:`shcsnake.figures._style.save_figure`). A missing input is a usage error (exit
code 2) that names the file. One line of JSON (figure, png, pdf) goes to stdout.

Without ``--config`` the packaged (paper) config is used; the workflow passes the
config of its run, ``results/config/HASH.yaml``.
"""

from __future__ import annotations

import argparse
import textwrap
from pathlib import Path

from shcsnake import layout
from shcsnake.cli import UsageError
from shcsnake.cli._common import add_config_options, config_from_args, to_json
from shcsnake.figures.registry import FIGURES, FigureInputError, figure_inputs

__all__ = ["register", "run"]


def _inputs_table() -> str:
    lines = [
        "inputs per figure (relative to --results; {open_water}, {straight}, "
        "{uneven}: each controller of that experiment in the config; {shard}: "
        "0 ... uneven.shards - 1):"
    ]
    for fig, spec in FIGURES.items():
        paths = ", ".join(p for t in spec.inputs.values() for p in t)
        lines.append(f"  {fig}  {paths}")
    return "\n".join(lines)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``figures`` parser to the ``shcsnake`` sub-commands."""
    p = subparsers.add_parser(
        "figures",
        help="draw one of Figures 4-10, S1-S3, R1 (Table 5 over channel draws) and E1 "
        "(energy accounts; PNG + PDF)",
        description=textwrap.fill(
            "Draw one figure of the paper from a results directory and write it as "
            "PNG and, beside it with the same stem, PDF (deterministic metadata), "
            "under the config given by --config (default: the paper's)."
        ),
        epilog=_inputs_table(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    names = tuple(FIGURES)
    p.add_argument(
        "figure", metavar="FIG", choices=names, help=f"one of {', '.join(names)}"
    )
    p.add_argument(
        "--results",
        default=layout.ROOT,
        metavar="DIR",
        help="results directory (layout of docs/interfaces.md; default: results)",
    )
    p.add_argument("--out", required=True, metavar="PATH.png", help="output PNG")
    add_config_options(p)  # --config, --set, --seed
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``shcsnake figures``; return the exit code."""
    from shcsnake.figures._style import save_figure
    from shcsnake.io import check_output, output_set
    from shcsnake.readings import tree_path

    root = Path(args.results)
    if not root.is_dir():
        raise UsageError(f"--results: no such directory: {root}")
    out = Path(args.out)
    if out.suffix.lower() != ".png":
        raise UsageError(f"--out must name a .png file, got {out}")
    png, pdf = check_output(out), check_output(out.with_suffix(".pdf"))
    cfg = config_from_args(args)
    # a reading's tree takes the stages it shares from the tree that made them
    files = {
        role: [Path(tree_path(cfg, p, str(root))) for p in paths]
        for role, paths in figure_inputs(args.figure, cfg).items()
    }
    try:
        fig = FIGURES[args.figure].draw(cfg, files)
    except FigureInputError as exc:  # a missing or unreadable input: it names it
        raise UsageError(str(exc)) from None
    except KeyError as exc:  # a table without a column the figure draws
        raise UsageError(
            f"{args.figure}: an input table has no column {exc} "
            f"(inputs: {', '.join(str(p) for f in files.values() for p in f)})"
        ) from None
    except ValueError as exc:  # inputs the figure's checks refuse (require_columns)
        raise UsageError(f"{args.figure}: {exc}") from None
    with output_set(png, pdf) as temps:
        save_figure(fig, temps[0])
    print(to_json({"figure": args.figure, "png": str(png), "pdf": str(pdf)}))
    return 0
