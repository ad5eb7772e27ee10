"""Supplementary Videos S1–S3: animations of simulated runs (MP4 with ffmpeg, else GIF).

* ``open_water`` (S1): lateral-undulation SHC and serpenoid control swimming in open
  water, one panel each.
* ``channel`` (S2): a 0.3 m straight channel; LU SHC without and with tactile sensing
  and serpenoid (+T), one panel each. The robot is drawn red while it touches a wall.
* ``uneven`` (S3): LU SHC (+T) in one uneven channel, generated from the config's seed
  (``shcsnake.channels.generate_uneven_channels``) or read from a channels table.

Each panel is simulated with :func:`shcsnake.experiments.run_environment` (the run's
seed is the experiment's, so a panel equals the pipeline's run of that controller and
environment) and the robot outline is drawn frame by frame from the link polyline of
:func:`shcsnake.robot.link_endpoints` (each link a 2l × 2e1 rectangle). The view
follows the robot. Output is written atomically: MP4 through matplotlib's
``FFMpegWriter`` when ``ffmpeg`` is on PATH, otherwise a GIF through ``PillowWriter``
(a requested ``.mp4`` then becomes ``.gif`` beside it, with a warning on stderr).
"""

from __future__ import annotations

import shutil
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from shcsnake import CONTROLLER_LABELS
from shcsnake.io import atomic_path

if TYPE_CHECKING:  # loaded where used: start-up
    import numpy as np
    import pandas as pd

__all__ = [
    "DEFAULT_FPS",
    "VIDEOS",
    "Panel",
    "VideoSpec",
    "animate",
    "choose_output",
    "render",
    "simulate_panels",
]

DEFAULT_FPS = 15


@dataclass(frozen=True)
class VideoSpec:
    """One supplementary video: title, controllers (one panel each) and experiment."""

    title: str
    controllers: tuple[str, ...]
    experiment: str  # config section giving the default duration


VIDEOS: dict[str, VideoSpec] = {
    "open_water": VideoSpec(
        "Video S1: SHC lateral undulation vs serpenoid, open water",
        ("shc_lu", "serpenoid"),
        "open_water",
    ),
    "channel": VideoSpec(
        "Video S2: 0.3 m straight channel, with and without tactile sensing",
        ("shc_lu", "shc_lu_T", "serpenoid_T"),
        "straight",
    ),
    "uneven": VideoSpec(
        "Video S3: LU SHC (+T) in an uneven channel",
        ("shc_lu_T",),
        "uneven",
    ),
}

_LABELS = CONTROLLER_LABELS


@dataclass
class Panel:
    """What one panel shows: a run's series, its walls and a label."""

    label: str
    series: pd.DataFrame
    walls: Any = None
    status: str = "ok"


# ------------------------------------------------------------------------ simulation


def simulate_panels(
    cfg: dict[str, Any],
    video: str,
    duration: float | None = None,
    *,
    channels: Any = None,
    channel: int = 0,
    controllers: Sequence[str] | None = None,
    progress: bool = True,
) -> list[Panel]:
    """Simulate every panel of ``video`` (one run per controller).

    ``channels`` (a channels table or parquet path) and ``channel`` choose the uneven
    channel; without a table, channels 0…``channel`` are generated from ``cfg["seed"]``
    and ``cfg["uneven"]`` (so channel N is the pipeline's channel N).
    """
    import numpy as np
    from tqdm import tqdm

    from shcsnake.experiments import (
        learned_weights,
        open_environment,
        run_environment,
        straight_environment,
        uneven_environment,
    )

    if video not in VIDEOS:
        raise ValueError(f"unknown video '{video}' (choose from {', '.join(VIDEOS)})")
    spec = VIDEOS[video]
    if duration is None:
        duration = float(cfg[spec.experiment]["duration"])
    if not (np.isfinite(duration) and duration > 0):
        raise ValueError(
            f"duration must be a positive number of seconds, got {duration}"
        )
    if video == "open_water":
        env = open_environment()
    elif video == "channel":
        env = straight_environment(0.30)
    else:
        if channels is None:
            from shcsnake.channels import generate_uneven_channels

            channels = generate_uneven_channels(
                int(channel) + 1, int(cfg["seed"]), cfg["uneven"]
            )
        env = uneven_environment(cfg, channels, int(channel))
    panels = []
    names = tuple(controllers) if controllers else spec.controllers
    for c in tqdm(
        names, desc="simulate", unit="run", file=sys.stderr, disable=not progress
    ):
        run = run_environment(cfg, c, env, duration, weights=learned_weights(cfg, c))
        label = _LABELS.get(c, c)
        if run.status == "diverged":
            label += " [diverged]"
        panels.append(Panel(label, run.series, env.walls, run.status))
    return panels


# ---------------------------------------------------------------------------- output


def choose_output(out: str | Path) -> tuple[Path, str, str | None]:
    """(path actually written, writer ``"ffmpeg"`` | ``"pillow"``, warning or None).

    ``.mp4`` uses ffmpeg when it is on PATH, else falls back to ``.gif`` beside it;
    ``.gif`` always uses Pillow. Other suffixes raise ``ValueError``.
    """
    out = Path(out)
    suffix = out.suffix.lower()
    if suffix == ".gif":
        return out, "pillow", None
    if suffix == ".mp4":
        if shutil.which("ffmpeg"):
            return out, "ffmpeg", None
        gif = out.with_suffix(".gif")
        return gif, "pillow", f"ffmpeg not found on PATH; writing a GIF instead: {gif}"
    raise ValueError(f"output must end in .mp4 or .gif, got '{out.name}'")


def _outline(xs: np.ndarray, ys: np.ndarray, half_width: float) -> np.ndarray:
    """Link rectangles (n, 4, 2) from the body polyline (n+1,) and the half width e1."""
    import numpy as np

    from shcsnake._fixed import fixed_norm

    p0 = np.stack([xs[:-1], ys[:-1]], axis=-1)
    p1 = np.stack([xs[1:], ys[1:]], axis=-1)
    d = p1 - p0
    n = np.stack([-d[:, 1], d[:, 0]], axis=-1)
    n /= np.maximum(fixed_norm(n, axis=-1), 1e-12)[:, None]
    off = half_width * n
    return np.stack([p0 + off, p1 + off, p1 - off, p0 - off], axis=1)


def _frames(panels, robot, fps, duration):
    """Frame times and, per panel, the body polyline, CM and contact at each frame."""
    import numpy as np

    from shcsnake.robot import link_endpoints

    t_end = max(float(p.series["t"].iloc[-1]) for p in panels)
    if duration is not None:
        t_end = min(t_end, float(duration))
    n_frames = max(1, int(np.floor(t_end * fps + 1e-9)) + 1)
    frame_t = np.arange(n_frames) / fps

    theta_cols = [f"theta_{i + 1}" for i in range(robot.n)]
    data = []
    for p in panels:
        s = p.series
        idx = np.clip(np.searchsorted(s["t"].to_numpy(), frame_t - 1e-9), 0, len(s) - 1)
        theta = s[theta_cols].to_numpy()[idx]
        xc, yc = s["x_cm"].to_numpy()[idx], s["y_cm"].to_numpy()[idx]
        xs, ys = link_endpoints(theta, xc, yc, robot)
        z = s["z_T"].to_numpy()[idx] if "z_T" in s.columns else np.zeros(n_frames)
        data.append((xs, ys, xc, yc, z))

    return frame_t, data


def _layout(panels, title, dpi):
    """The figure, one equal-aspect axes per panel and each panel's artists."""
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.collections import PolyCollection
    from matplotlib.figure import Figure

    k = len(panels)
    span_back, span_fwd, y_half = _VIEW
    # lay the axes out in inches so that the equal-aspect view fills them exactly
    width, left, right, top, bottom, gap = 8.0, 0.75, 0.15, 0.6, 0.5, 0.5
    ax_w = width - left - right
    ax_h = ax_w * 2.0 * y_half / (span_back + span_fwd)
    height = top + bottom + k * ax_h + (k - 1) * gap
    fig = Figure(figsize=(width, height), dpi=dpi)
    FigureCanvasAgg(fig)
    axes = [
        fig.add_axes(
            (
                left / width,
                (bottom + (k - 1 - j) * (ax_h + gap)) / height,
                ax_w / width,
                ax_h / height,
            )
        )  # fmt: skip
        for j in range(k)
    ]
    if any(p.walls is not None for p in panels):
        title = f"{title} (red: wall contact)" if title else "red: wall contact"
    if title:
        fig.suptitle(title, fontsize=10, y=1.0 - 0.15 / height)
    artists = []
    for ax, p in zip(axes, panels, strict=True):
        ax.set_aspect("equal")
        ax.set_title(p.label, fontsize=9, loc="left")
        ax.tick_params(labelsize=7)
        ax.set_ylabel("y (m)", fontsize=8)
        if p.walls is not None:
            wx = np.asarray(p.walls.x, dtype=float)
            ax.fill_between(wx, np.asarray(p.walls.y_upper), 10, color="0.6", lw=0)
            ax.fill_between(wx, -10, np.asarray(p.walls.y_lower), color="0.6", lw=0)
        ax.axhline(0.0, color="0.85", lw=0.6, zorder=0)
        (trail,) = ax.plot([], [], color="tab:blue", lw=0.8, alpha=0.6)
        body = PolyCollection(
            [], facecolors="tab:orange", edgecolors="k", linewidths=0.6
        )
        ax.add_collection(body)
        (head,) = ax.plot([], [], "o", color="k", ms=3)
        text = ax.text(0.99, 0.95, "", transform=ax.transAxes, ha="right", va="top",
                       fontsize=8)  # fmt: skip
        artists.append((trail, body, head, text))
    axes[-1].set_xlabel("x (m)", fontsize=8)
    return fig, axes, artists


#: The view around the CM (m): behind, ahead, half height.
_VIEW = (1.2, 1.8, 0.45)


def render(
    panels: Sequence[Panel],
    out: str | Path,
    robot: Any,
    *,
    fps: int = DEFAULT_FPS,
    duration: float | None = None,
    title: str = "",
    writer: str = "pillow",
    progress: bool = True,
    dpi: int = 80,
) -> Path:
    """Draw ``panels`` frame by frame and write ``out`` atomically with ``writer``."""
    import numpy as np
    from matplotlib.animation import FFMpegWriter, PillowWriter
    from tqdm import tqdm

    if not (isinstance(fps, int | np.integer) and fps > 0):
        raise ValueError(f"fps must be a positive integer, got {fps!r}")
    if not panels:
        raise ValueError("nothing to animate")
    frame_t, data = _frames(panels, robot, fps, duration)

    fig, axes, artists = _layout(panels, title, dpi)
    n_frames = frame_t.size
    span_back, span_fwd, y_half = _VIEW
    half_width = float(robot.e1)

    def draw(f: int) -> None:
        for ax, p, (xs, ys, xc, yc, z), (trail, body, head, text) in zip(
            axes, panels, data, artists, strict=True
        ):
            follow_y = p.walls is not None and len(p.walls.x) > 2  # uneven channel
            body.set_verts(list(_outline(xs[f], ys[f], half_width)))
            body.set_facecolor("tab:red" if z[f] > 0 else "tab:orange")
            head.set_data([xs[f, -1]], [ys[f, -1]])
            trail.set_data(xc[: f + 1], yc[: f + 1])
            ax.set_xlim(xc[f] - span_back, xc[f] + span_fwd)
            yc0 = yc[f] if follow_y or abs(yc[f]) > 0.3 else 0.0
            ax.set_ylim(yc0 - y_half, yc0 + y_half)
            v = (xc[f] - xc[0]) / frame_t[f] if frame_t[f] > 0 else 0.0
            text.set_text(
                f"t = {frame_t[f]:5.1f} s   X = {xc[f]:5.2f} m   v̄ = {v:.3f} m/s"
            )

    out = Path(out)
    w = FFMpegWriter(fps=fps) if writer == "ffmpeg" else PillowWriter(fps=fps)

    def render_to(tmp: Path) -> None:
        with w.saving(fig, str(tmp), dpi):
            for f in tqdm(range(n_frames), desc="frames", unit="frame", file=sys.stderr,
                          disable=not progress):  # fmt: skip
                draw(f)
                w.grab_frame()

    atomic_path(out, render_to)
    return out


def animate(
    cfg: dict[str, Any],
    video: str,
    out: str | Path,
    *,
    duration: float | None = None,
    fps: int = DEFAULT_FPS,
    channels: Any = None,
    channel: int = 0,
    controllers: Sequence[str] | None = None,
    progress: bool = True,
) -> Path:
    """Simulate and write Supplementary Video ``video``; returns the path written.

    A ``.mp4`` without ``ffmpeg`` on PATH is written as ``.gif`` beside it and a
    warning goes to stderr.
    """
    from shcsnake.robot import Robot

    path, writer, warning = choose_output(out)
    panels = simulate_panels(
        cfg, video, duration, channels=channels, channel=channel,
        controllers=controllers, progress=progress,
    )  # fmt: skip
    if warning:
        print(f"shcsnake animate: warning: {warning}", file=sys.stderr)
    return render(
        panels,
        path,
        Robot.from_config(cfg),
        fps=fps,
        duration=duration,
        title=VIDEOS[video].title,
        writer=writer,
        progress=progress,
    )
