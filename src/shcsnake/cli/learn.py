"""``shcsnake learn``: gradient descent on the SHC weights (§2.2.6, SPEC §6, §9).

    shcsnake learn [--iterations N] --out DIR [--config FILE] [--set KEY=VALUE ...]
                   [--workers J] [--no-progress]

Writes ``DIR/iterations.parquet`` (after every iteration; an existing one from the same
configuration is resumed) and ``DIR/weights.json``, then prints the contents of
``weights.json`` as one line of JSON on stdout.
"""

from __future__ import annotations

import argparse
import json
import math

from shcsnake import layout
from shcsnake.cli import UsageError
from shcsnake.cli._common import (
    add_config_file_option,
    add_config_overlay_option,
    add_force_option,
    check_duration,
    check_workers,
    checked_outputs,
    config_of,
    out_dir,
)


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "learn",
        help="learn the SHC weights by gradient descent (§2.2.6)",
        description="Learn the 20 SHC weight parameters lambda (5 joints x 4) by "
        "central-difference gradient descent on cost = 5000|COT| - 5000 v_avg "
        "(Eq. 21), starting from the lateral-undulation weights. Resumes "
        "DIR/iterations.parquet when it was written with the same configuration.",
    )
    p.add_argument(
        "--iterations",
        type=int,
        default=None,
        metavar="N",
        help="total iteration cap; 0 writes the starting weights, evaluated "
        "(default: learning.max_iterations)",
    )
    p.add_argument(
        "--out",
        required=True,
        metavar="DIR",
        help="output directory for iterations.parquet and weights.json",
    )
    add_config_file_option(p)
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a dotted config key (repeatable), e.g. learning.fd_step=0.02",
    )
    p.add_argument(
        "--workers",
        type=int,
        default=1,
        metavar="J",
        help="processes evaluating the runs of an iteration; the result does "
        "not depend on it",
    )
    p.add_argument(
        "--no-progress",
        dest="progress",
        action="store_false",
        help="no progress bar on stderr",
    )
    add_force_option(p)
    add_config_overlay_option(p)
    p.set_defaults(func=run)


def _check_start(cfg: dict) -> None:
    """Refuse a config under which learning's starting point does not swim.

    Every evaluation is then scored with the same penalty, the gradient is zero, and
    the descent would report convergence at once (cost 5000 x COT_PENALTY).
    """
    import numpy as np

    from shcsnake.control.shc import lu_lambda
    from shcsnake.learn import SimulatorCost

    cost, v_avg, cot = SimulatorCost(cfg)(np.asarray(lu_lambda(cfg), dtype=float))
    if not (math.isfinite(v_avg) and math.isfinite(cot)):
        lc = cfg["learning"]
        what = "diverges" if math.isnan(v_avg) else "makes no forward progress"
        raise UsageError(
            f"learning cannot start: {lc['controller']} with its starting weights "
            f"{what} in the {lc['duration']:g} s learning run under this config, so "
            "every evaluation would score the same penalty"
        )


def run(args: argparse.Namespace) -> int:
    from shcsnake.learn import learn

    if args.iterations is not None and args.iterations < 0:
        raise UsageError(f"--iterations must be >= 0, got {args.iterations}")
    check_workers("--workers", args.workers)
    cfg = config_of(args, args.overrides)
    out = out_dir(args.out)
    files = [out / name for name in layout.LEARNING_FILES.values()]
    checked_outputs(files, args.force)
    lc = cfg["learning"]
    check_duration("learning.duration", lc["duration"], cfg)
    _check_start(cfg)
    result = learn(
        cfg,
        iterations=args.iterations,
        workers=args.workers,
        out_dir=out,
        progress=args.progress,
    )
    if not math.isfinite(result.v_avg):
        for path in files:
            path.unlink(missing_ok=True)
        raise UsageError(
            f"learning ended (iteration {result.iterations}) at weights whose run "
            "diverges or makes no progress, where every evaluation scores the same "
            "penalty; no weights written"
        )
    weights = json.loads((out / layout.LEARNING_FILES["weights"]).read_text())
    print(json.dumps(weights, separators=(", ", ": ")))
    return 0
