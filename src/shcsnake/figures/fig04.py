"""Figure 4: example uneven channels with randomly generated features (§2.3.3)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from shcsnake.channels import read_channel
from shcsnake.figures._style import new_figure, style_context

_WALL = "0.35"
_FILL = "0.85"


def _draw_channel(ax: Axes, walls, offset: float, lead_in: float | None) -> None:
    x, lo, hi = walls.x, walls.y_lower + offset, walls.y_upper + offset
    pad = 0.15
    ax.fill_between(x, lo, lo.min() - pad, color=_FILL, lw=0)
    ax.fill_between(x, hi, hi.max() + pad, color=_FILL, lw=0)
    ax.plot(x, lo, color=_WALL, lw=0.8)
    ax.plot(x, hi, color=_WALL, lw=0.8)
    if lead_in is not None:
        ax.axvline(lead_in, color="0.5", lw=0.6, ls="--")


def plot_fig04(
    channels_df: pd.DataFrame,
    channels: Sequence[int] = (0, 1, 2, 3),
    ax: Axes | Sequence[Axes] | None = None,
) -> Figure:
    """Plot example uneven channels (paper Fig. 4).

    Parameters
    ----------
    channels_df : DataFrame
        Channel walls, one row per vertex (``channel``, ``x``, ``y_lower``,
        ``y_upper``), as written by ``shcsnake channels``.
    channels : sequence of int, optional
        Channel ids to draw, top to bottom.
    ax : Axes or sequence of Axes, optional
        One Axes per channel, or a single Axes on which the channels are stacked
        with vertical offsets. Default: a new figure with one panel per channel.

    Returns
    -------
    Figure
        Obstacles shaded grey. The dashed line marks the end of the straight lead-in
        (``attrs["params"]["lead_in_length"]`` when known). Axes are equal-aspect in
        metres.
    """
    channels = list(channels)
    if not channels:
        raise ValueError("channels must name at least one channel")
    params = channels_df.attrs.get("params") or {}
    lead_in = params.get("lead_in_length")
    walls = [read_channel(channels_df, c) for c in channels]
    with style_context():
        return _plot(channels, walls, lead_in, ax)


def _plot(channels, walls, lead_in, ax) -> Figure:
    if ax is None:
        # equal aspect: size each panel to its channel's extent
        x_span = max(float(np.ptp(w.x)) for w in walls)
        y_span = max(float(np.ptp(np.r_[w.y_lower, w.y_upper])) for w in walls) + 0.3
        panel = 6.3 * y_span / x_span + 0.45
        fig = new_figure(7.0, panel * len(channels) + 0.3)
        axes = fig.subplots(len(channels), 1, sharex=True, squeeze=False)[:, 0]
    elif isinstance(ax, Axes):
        axes = None
        fig = ax.figure
    else:
        axes = list(ax)
        if len(axes) != len(channels):
            raise ValueError(
                f"ax must hold one Axes per channel ({len(channels)}), got {len(axes)}"
            )
        fig = axes[0].figure
    if axes is None:  # stack on one Axes
        span = max(float(np.ptp(np.r_[w.y_lower, w.y_upper])) for w in walls) + 0.4
        for k, (c, w) in enumerate(zip(channels, walls, strict=True)):
            off = -k * span - 0.5 * (w.y_lower[0] + w.y_upper[0])
            _draw_channel(ax, w, off, lead_in)
            ax.text(w.x[0], off + w.y_upper[0] + 0.1, f"channel {c}", fontsize=8)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_yticks([])
        return fig
    for a, c, w in zip(axes, channels, walls, strict=True):
        _draw_channel(a, w, 0.0, lead_in)
        a.set_aspect("equal")
        a.set_ylabel("y (m)")
        a.set_title(f"channel {c}", fontsize=9, loc="left")
        a.set_xlim(w.x[0], w.x[-1])
    axes[-1].set_xlabel("x (m)")
    return fig
