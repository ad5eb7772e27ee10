"""``shcsnake animate VIDEO --out PATH``: Supplementary Videos S1–S3.

VIDEO is ``open_water`` (S1), ``channel`` (S2) or ``uneven`` (S3); see
:mod:`shcsnake.animate`. MP4 needs ``ffmpeg`` on PATH; without it a ``.gif`` is written
beside the requested ``.mp4`` (with a warning on stderr).
"""

from __future__ import annotations

import argparse

from shcsnake.cli import UsageError
from shcsnake.cli._common import (
    add_config_options,
    check_duration,
    config_from_args,
    read_channels_table,
    usage_errors,
)

__all__ = ["MAX_FPS", "MAX_FRAMES", "register", "run"]

#: Bounds of a video: its frame rate and its frames (duration x fps; each frame is
#: drawn by matplotlib, ~30 ms). The videos use 15 fps for up to 60 s: 900 frames.
MAX_FPS = 60
MAX_FRAMES = 10_000


def register(subparsers: argparse._SubParsersAction) -> None:
    from shcsnake.animate import DEFAULT_FPS, VIDEOS

    p = subparsers.add_parser(
        "animate",
        help="render Supplementary Videos S1-S3 (MP4 with ffmpeg, else GIF)",
        description="Simulate and animate a supplementary video: open_water (S1: LU "
        "SHC vs serpenoid), channel (S2: 0.3 m channel, LU SHC with and without "
        "sensing and serpenoid (+T)), uneven (S3: LU SHC (+T) in one uneven channel). "
        "Writes MP4 when ffmpeg is on PATH, otherwise GIF.",
    )
    p.add_argument("video", choices=list(VIDEOS), help="which video")
    p.add_argument("--out", required=True, metavar="PATH", help="output .mp4 or .gif")
    p.add_argument(
        "--duration",
        type=float,
        metavar="S",
        help="simulated seconds (default: the experiment's duration in the config)",
    )
    p.add_argument(
        "--fps",
        type=int,
        default=DEFAULT_FPS,
        help=f"frames per second, 1 to {MAX_FPS}",
    )
    p.add_argument(
        "--channels", metavar="FILE", help="uneven channels parquet (video uneven)"
    )
    p.add_argument(
        "--channel",
        type=int,
        default=0,
        metavar="N",
        help="uneven channel number (default: 0): one of the config's "
        "uneven.n_channels channels, generated from its seed, or of --channels",
    )
    p.add_argument(
        "--controllers",
        metavar="C1,C2",
        help="comma-separated controllers replacing the video's default panels",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    add_config_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from shcsnake import ALL_CONTROLLERS
    from shcsnake.animate import VIDEOS, animate, choose_output
    from shcsnake.io import check_output

    if not 1 <= args.fps <= MAX_FPS:
        raise UsageError(f"--fps must be an integer in [1, {MAX_FPS}], got {args.fps}")
    if args.channel < 0:
        raise UsageError(
            f"--channel must be a non-negative integer, got {args.channel}"
        )
    with usage_errors(ValueError, prefix="--out: "):
        written, _, _ = choose_output(args.out)
    check_output(written)
    controllers = None
    if args.controllers:
        controllers = [c.strip() for c in args.controllers.split(",") if c.strip()]
        bad = [c for c in controllers if c not in ALL_CONTROLLERS]
        if bad or not controllers:
            raise UsageError(
                f"unknown controller '{','.join(bad) or args.controllers}' "
                f"(choose from {', '.join(ALL_CONTROLLERS)})"
            )
    channels = None
    if args.channels:
        if args.video != "uneven":
            raise UsageError("--channels only applies to the uneven video")
        channels = read_channels_table(args.channels, "--channels")
    cfg = config_from_args(args)
    n_channels = cfg["uneven"]["n_channels"]
    if channels is None and args.channel >= n_channels:
        raise UsageError(
            f"--channel {args.channel} is not one of the config's uneven.n_channels "
            f"= {n_channels} channels (0 ... {n_channels - 1}); give --channels for "
            "another table"
        )
    spec = VIDEOS[args.video]
    duration = args.duration
    if duration is None:
        duration = cfg[spec.experiment]["duration"]
    check_duration("--duration", duration, cfg)
    frames = duration * args.fps
    if frames > MAX_FRAMES:
        raise UsageError(
            f"--duration {duration:g} s at --fps {args.fps} is {frames:,.0f} frames; "
            f"a video has at most {MAX_FRAMES:,}"
        )
    with usage_errors(ValueError, FileNotFoundError):
        path = animate(
            cfg,
            args.video,
            args.out,
            duration=args.duration,
            fps=args.fps,
            channels=channels,
            channel=args.channel,
            controllers=controllers,
            progress=not args.quiet,
        )
    print(f"wrote {path}")
    return 0
