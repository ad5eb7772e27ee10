"""``shcsnake simulate``: one run, summary as one line of JSON on stdout (SPEC §9)."""

from __future__ import annotations

import argparse
import dataclasses

from shcsnake import ALL_CONTROLLERS, controllers
from shcsnake.cli import UsageError
from shcsnake.cli._common import (
    add_config_options,
    check_duration,
    config_from_args,
    read_channels_table,
    to_json,
    usage_errors,
    weights_for,
)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "simulate",
        help="simulate one controller in one environment",
        description="Simulate one run and print its summary as one line of JSON: "
        "controller, environment, duration, status, v_avg, cot, cot_after_1s, "
        "joint_amplitude_deg, joint_phase_offset_deg, contact_fraction, progress.",
    )
    p.add_argument(
        "--controller",
        required=True,
        help="a controller of the config (one of "
        f"{', '.join(ALL_CONTROLLERS)} in the default one)",
    )
    p.add_argument("--duration", required=True, type=float, help="simulated seconds")
    p.add_argument(
        "--environment",
        default="open",
        help="open | straight:WIDTH | uneven:FILE#CHANNEL (default: open)",
    )
    add_config_options(p)
    p.add_argument(
        "--weights", metavar="JSON", help="learned weights (for shc_learned*)"
    )
    p.add_argument("--out", metavar="RUN.parquet", help="write the run row here")
    p.add_argument(
        "--series", metavar="SERIES.parquet", help="write the time series here"
    )
    p.set_defaults(func=run)


def _environment(cfg: dict, text: str):
    """The parsed ``--environment``; an uneven channels file is checked first."""
    from shcsnake.experiments import parse_environment

    kind, _, arg = text.partition(":")
    if kind == "uneven" and "#" in arg:
        path, _, channel = arg.rpartition("#")
        table = read_channels_table(path, f"--environment {text}")
        if channel.isdigit() and int(channel) not in set(table["channel"]):
            raise UsageError(
                f"--environment {text}: {path} has no channel {channel} "
                f"(channels {table['channel'].min()}..{table['channel'].max()})"
            )
    with usage_errors(ValueError, KeyError, prefix=f"--environment {text}: "):
        return parse_environment(cfg, text)


def run(args: argparse.Namespace) -> int:
    from shcsnake.experiments import run_environment, run_row
    from shcsnake.io import check_output, output_set, write_parquet
    from shcsnake.sim import SimulationError

    cfg = config_from_args(args)
    if args.controller not in controllers(cfg):
        raise UsageError(
            f"unknown controller '{args.controller}' "
            f"(choose from {', '.join(controllers(cfg))})"
        )
    check_duration("--duration", args.duration, cfg)
    outputs = [p for p in (args.out, args.series) if p]
    if args.out and args.series and args.out == args.series:
        raise UsageError("--out and --series must name different files")
    for path in outputs:
        check_output(path)
    weights = weights_for(cfg, args.controller, args.weights)
    env = _environment(cfg, args.environment)
    if env.experiment == "open_water":  # a single run gets its own seed identity
        env = dataclasses.replace(env, experiment="single")
    with usage_errors(SimulationError):
        result = run_environment(  # the series only where it is written
            cfg, args.controller, env, args.duration, weights=weights,
            record=bool(args.series),
        )  # fmt: skip
    s = result.summary
    out = {
        "controller": args.controller,
        "environment": args.environment,
        "duration": args.duration,
        "status": result.status,
        "v_avg": s["v_avg"],
        "cot": s["cot"],
        "cot_after_1s": s["cot_after_1s"],
        "joint_amplitude_deg": s["joint_amplitude_deg"],
        "joint_phase_offset_deg": s["joint_phase_offset_deg"],
        "contact_fraction": s["contact_fraction"],
    }
    if "t_start" in s:  # added by the experiment's finish (the uneven channels')
        out["progress"] = s.get("progress")
        out["t_start"] = s.get("t_start")
    if s.get("reason"):
        out["reason"] = s["reason"]
    if outputs:
        import pandas as pd

        row = pd.DataFrame([run_row(cfg, env, result)])
        with output_set(*outputs) as temps:
            files = dict(zip(outputs, temps, strict=True))
            if args.out:
                write_parquet(row, files[args.out], result.meta)
            if args.series:
                write_parquet(result.series, files[args.series], result.meta)
    print(to_json(out))
    return 0
