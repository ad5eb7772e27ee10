"""``shcsnake sensitivity --readings NAME=DIR ... --out results/sensitivity``.

Turns the results trees of the paper's readings (SPEC §10; one tree per
``config/readings/<name>.yaml``, laid out like ``results/``) into the sensitivity study
(:mod:`shcsnake.sensitivity`): ``claims.csv`` (claim × reading: ours, verdict),
``summary.csv`` (per reading: claims held, Table 4 errors, Table 5 category error, BCa
interval overlaps with the paper's), ``summary.md`` and ``heatmap.png``/``.pdf``. Prints
one line of JSON (readings, holds per reading, files). A reading without a
``fidelity.csv`` is a usage error (exit code 2).
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from shcsnake import layout
from shcsnake.cli._common import out_dir, to_json, usage_errors

if TYPE_CHECKING:
    from shcsnake.sensitivity import Reading

__all__ = ["register", "run", "write_sensitivity"]

#: The files it writes (claims, summary, Markdown, heatmap PNG and PDF), in order.
OUTPUTS = tuple(layout.SENSITIVITY_FILES.values())


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``sensitivity`` parser to the ``shcsnake`` sub-commands."""
    p = subparsers.add_parser(
        "sensitivity",
        help="which claims hold under which reading of the paper (claims matrix, "
        "summary, heatmap)",
        description="Collect the scorecards and tables of the results trees of the "
        "paper's readings into the sensitivity study: claims.csv, summary.csv, "
        "summary.md and heatmap.png/.pdf in --out.",
    )
    p.add_argument(
        "--readings",
        nargs="+",
        required=True,
        metavar="NAME=DIR",
        help="each reading's name and results tree (with fidelity.csv, tables/); "
        "the first is the reference unless --reference is given",
    )
    p.add_argument(
        "--out",
        default=layout.default_path(layout.SENSITIVITY),
        metavar="DIR",
        help="output directory (default: results/sensitivity)",
    )
    p.add_argument(
        "--reference", metavar="NAME", help="reading the others are compared with"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``shcsnake sensitivity``; return the exit code."""
    from shcsnake.io import output_set
    from shcsnake.sensitivity import (
        SensitivityError,
        claims_matrix,
        parse_readings,
        summary,
    )

    out = out_dir(args.out)
    files = [out / name for name in OUTPUTS]
    with usage_errors(SensitivityError):
        readings = parse_readings(args.readings)
        if args.reference and args.reference not in {r.name for r in readings}:
            raise SensitivityError(f"--reference {args.reference!r} is not a reading")
        with output_set(*files) as temps:  # all of them or none
            written = write_sensitivity(readings, temps[0].parent, args.reference)
    paths = {key: out / path.name for key, path in written.items()}
    summ = summary(readings, claims_matrix(readings), args.reference)
    print(
        to_json(
            {
                "readings": [r.name for r in readings],
                "holds": dict(
                    zip(summ["reading"], summ["holds"].tolist(), strict=True)
                ),
                "files": {k: str(v) for k, v in paths.items()},
            }
        )
    )
    return 0


def write_sensitivity(
    readings: Sequence[Reading] | Mapping[str, str | Path],
    out_dir: str | Path,
    reference: str | None = None,
) -> dict[str, Path]:
    """Write ``claims.csv``, ``summary.csv``, ``summary.md`` and ``heatmap.png``/``.pdf``
    into ``out_dir``, each atomically; returns the paths by name."""
    from shcsnake.figures._style import save_figure
    from shcsnake.figures.sensitivity import plot_sensitivity
    from shcsnake.io import write_text_atomic
    from shcsnake.sensitivity import (
        claims_matrix,
        format_markdown,
        parse_readings,
        summary,
    )

    if isinstance(readings, Mapping):
        readings = parse_readings([f"{k}={v}" for k, v in readings.items()])
    claims = claims_matrix(readings)
    summ = summary(readings, claims, reference)
    out, files = Path(out_dir), layout.SENSITIVITY_FILES
    paths = {
        "claims": write_text_atomic(
            out / files["claims"], claims.to_csv(index=False, lineterminator="\n")
        ),
        "summary": write_text_atomic(
            out / files["summary"],
            summ.to_csv(index=False, float_format="%.6g", lineterminator="\n"),
        ),
        "markdown": write_text_atomic(
            out / files["md"], format_markdown(claims, summ, reference)
        ),
    }
    png, pdf = save_figure(plot_sensitivity(claims, summ), out / files["heatmap"])
    return paths | {"heatmap": png, "heatmap_pdf": pdf}
