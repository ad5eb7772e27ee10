"""Shared look of Figures 4–10, S1–S3, R1 and E1: controller colours and labels, panel
letters, the energy sinks' colours, a local rc context and :func:`save_figure`, and the
pieces several panels draw (the zero line, legend headroom, an empty panel's note, the
kernel-activity panel, robot snapshots and channel walls).

Each figure module is one ``_panel_*`` function per panel (or group of axes) and a short
``plot_figNN`` that makes the axes and calls them.

The figure modules never touch the global ``matplotlib.rcParams``: they build a
:class:`matplotlib.figure.Figure` (no pyplot state) inside :func:`style_context`, a
temporary :func:`matplotlib.rc_context`. Only :func:`save_figure` writes files.

Controllers appear in the config's order everywhere (the keys of ``controllers``, SPEC
§3). Their labels, colours and markers come from the one registry
:data:`shcsnake.LOOKS` (Okabe–Ito colour-blind-safe palette).
"""

from __future__ import annotations

import contextlib
import re
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any

import matplotlib as mpl
import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from shcsnake import ALL_CONTROLLERS, LOOKS, _libm
from shcsnake import CONTROLLER_LABELS as _PAPER_LABELS
from shcsnake.io import atomic_path

__all__ = [
    "CONTROLLERS",
    "CONTROLLER_COLORS",
    "CONTROLLER_LABELS",
    "CONTROLLER_SHORT_LABELS",
    "ENERGY_SINK_COLORS",
    "KERNEL_NEGATIVE",
    "KERNEL_POSITIVE",
    "N_KERNELS",
    "plot_joint_angles",
    "plot_kernels",
    "PROGRESS_COLORS",
    "PROGRESS_ORDER",
    "add_headroom",
    "controller_color",
    "controller_label",
    "controller_linestyle",
    "controller_look",
    "controller_marker",
    "controllers_present",
    "draw_robot",
    "draw_walls",
    "kernel_panel",
    "joint_colors",
    "joint_label",
    "n_joints",
    "n_links",
    "new_figure",
    "no_data",
    "panel_label",
    "require_columns",
    "save_figure",
    "shade_contact",
    "style_context",
    "zero_line",
]

#: The paper's controllers in the order used in every table and plot (the default
#: config's ``controllers``); others follow in order of appearance.
CONTROLLERS: tuple[str, ...] = tuple(ALL_CONTROLLERS)

# Labels, short labels, colours and markers: views of the one registry shcsnake.LOOKS.
CONTROLLER_LABELS: dict[str, str] = dict(_PAPER_LABELS)

#: Two-line labels for crowded categorical axes (Fig. 10B–D).
CONTROLLER_SHORT_LABELS: dict[str, str] = {c: k.short for c, k in LOOKS.items()}

CONTROLLER_COLORS: dict[str, str] = {c: k.color for c, k in LOOKS.items()}

#: Kernel colours of Figs. 6A and 8C: positive (counter-clockwise) and negative cycle.
KERNEL_POSITIVE = "#00BCD4"  # cyan
KERNEL_NEGATIVE = "#E0119D"  # magenta

#: Where the motors' positive work goes (Fig. E1): sink → colour, stacked in order.
ENERGY_SINK_COLORS: dict[str, str] = {
    "drag": "#0072B2",  # blue
    "wall damping": "#D55E00",  # vermillion
    "stiction": "#E69F00",  # orange
    "kinetic friction": "#F0E442",  # yellow
    "motors' negative work": "#CC79A7",  # reddish purple
    "kinetic and elastic energy, quadrature": "#BBBBBB",  # grey
}

#: Progress categories of Fig. 10B (Table 5 order) and their colours.
PROGRESS_ORDER: tuple[str, ...] = ("continual", "intermittent", "ceased")
PROGRESS_COLORS: dict[str, str] = {
    "continual": "black",
    "intermittent": "#1F4FD8",  # blue
    "ceased": "#D62728",  # red
}


_RC: dict[str, Any] = {
    "font.size": 8.0,
    "axes.titlesize": 8.5,
    "axes.labelsize": 8.0,
    "xtick.labelsize": 7.0,
    "ytick.labelsize": 7.0,
    "legend.fontsize": 6.5,
    "legend.frameon": False,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.linewidth": 0.6,
    "lines.linewidth": 1.1,
    "lines.markersize": 3.5,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "figure.dpi": 100.0,
    "savefig.dpi": 200.0,
    "pdf.fonttype": 42,
}


def style_context() -> contextlib.AbstractContextManager[None]:
    """A temporary rc context with the figures' fonts and line widths.

    The global ``rcParams`` are restored on exit; artists created inside keep the
    style.
    """
    return mpl.rc_context(_RC)


def new_figure(width: float, height: float, **kwargs: Any) -> Figure:
    """A pyplot-free :class:`~matplotlib.figure.Figure` of ``width`` × ``height`` inches
    with the constrained layout engine."""
    kwargs.setdefault("layout", "constrained")
    return Figure(figsize=(width, height), **kwargs)


def controller_label(controller: str) -> str:
    """Display name of a controller (the paper's wording); unknown names pass through."""
    return CONTROLLER_LABELS.get(str(controller), str(controller))


def controller_marker(controller: str) -> str:
    """Marker of a controller (shared by the pairs with and without +T); a circle for
    unknown names."""
    look = LOOKS.get(str(controller))
    return look.marker if look else "o"


def controller_color(controller: str) -> str:
    """Colour of a controller; grey for unknown names."""
    return CONTROLLER_COLORS.get(str(controller), "#555555")


def controller_linestyle(controller: str) -> str:
    """Solid with tactile sensing (+T), dashed without (Figs. 8B, 9)."""
    return "-" if str(controller).endswith("_T") else "--"


def controller_look(controller: str) -> dict[str, str]:
    """``ax.plot`` keywords of a controller's marked line: its colour, marker and label."""
    return {
        "color": controller_color(controller),
        "marker": controller_marker(controller),
        "label": controller_label(controller),
    }


def controllers_present(values: Iterable[Any]) -> list[str]:
    """The distinct controllers in ``values``, in the study's order (unknown ones last,
    in order of appearance)."""
    seen = [str(v) for v in pd.unique(pd.Series(list(values), dtype=object).dropna())]
    known = [c for c in CONTROLLERS if c in seen]
    return known + [c for c in seen if c not in CONTROLLERS]


def joint_colors(n: int = 5) -> list[tuple[float, float, float, float]]:
    """``n`` colours from tail (light) to head (dark) of the viridis map."""
    cmap = mpl.colormaps["viridis"]
    return [cmap(v) for v in np.linspace(0.85, 0.05, n)]


def panel_label(ax: Axes, letter: str, *, x: float = -0.12, y: float = 1.04) -> None:
    """Bold panel letter (A, B, …) at the top left of ``ax`` (axes coordinates)."""
    ax.text(
        x,
        y,
        letter,
        transform=ax.transAxes,
        fontsize=10,
        fontweight="bold",
        va="bottom",
        ha="right",
    )


def zero_line(ax: Axes) -> None:
    """The y = 0 reference line: thin, grey, behind the data."""
    ax.axhline(0.0, color="0.6", lw=0.5, zorder=0)


def add_headroom(ax: Axes, fraction: float) -> None:
    """Raise the top of the y axis by ``fraction`` of its autoscaled span (room for a
    legend above the curves)."""
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi + fraction * (hi - lo))


def no_data(ax: Axes, text: str) -> None:
    """Say in the middle of an empty panel why it is empty."""
    ax.text(0.5, 0.5, text, ha="center", transform=ax.transAxes)


def shade_contact(
    ax: Axes, t: Sequence[float], z_t: Sequence[float], **kwargs: Any
) -> None:
    """Shade the intervals where the tactile signal z_T is 1 (grey spans)."""
    t = np.asarray(t, dtype=float)
    z = np.asarray(z_t, dtype=float) > 0.5
    if t.size == 0 or not z.any():
        return
    kwargs.setdefault("color", "0.85")
    kwargs.setdefault("lw", 0)
    kwargs.setdefault("zorder", 0)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], z.astype(int), [0]])))
    dt = float(np.median(np.diff(t))) if t.size > 1 else 0.0
    for start, stop in zip(edges[::2], edges[1::2], strict=True):
        ax.axvspan(t[start], t[stop - 1] + dt, **kwargs)


def draw_robot(
    ax: Axes,
    theta: Sequence[float],
    px: float,
    py: float,
    robot: Any,
    *,
    color: str = "0.5",
    edgecolor: str = "k",
    alpha: float = 0.85,
    lw: float = 0.5,
    zorder: float = 3,
) -> None:
    """Draw the robot in plan view: one 2l_i × 2e1 rectangle per link (SPEC §1).

    Parameters
    ----------
    theta : (n,) float, rad
        Absolute link angles, tail first.
    px, py : float, m
        Centre of mass.
    robot : shcsnake.robot.Robot
    """
    from matplotlib.patches import Polygon

    from shcsnake.robot import link_endpoints

    th = np.asarray(theta, dtype=float)
    xs, ys = link_endpoints(th, float(px), float(py), robot)
    nx, ny = -_libm.sin(th) * robot.e1, _libm.cos(th) * robot.e1
    for i in range(th.size):
        corners = np.array(
            [
                [xs[i] + nx[i], ys[i] + ny[i]],
                [xs[i + 1] + nx[i], ys[i + 1] + ny[i]],
                [xs[i + 1] - nx[i], ys[i + 1] - ny[i]],
                [xs[i] - nx[i], ys[i] - ny[i]],
            ]
        )
        head = i == th.size - 1
        ax.add_patch(
            Polygon(
                corners,
                closed=True,
                facecolor=color,
                edgecolor=edgecolor,
                alpha=alpha if not head else min(1.0, alpha + 0.15),
                lw=lw,
                zorder=zorder,
            )
        )
    ax.plot(xs, ys, color="k", lw=0.4, zorder=zorder + 0.1)
    ax.plot(xs[-1], ys[-1], "o", color="k", ms=1.5, zorder=zorder + 0.2)


def draw_walls(
    ax: Axes,
    x: Sequence[float],
    y_lower: Sequence[float],
    y_upper: Sequence[float],
    *,
    y_offset: float = 0.0,
    depth: float = 0.06,
    color: str = "0.35",
) -> None:
    """Draw channel walls as polylines with a shaded band outside the channel."""
    x = np.asarray(x, dtype=float)
    lo = np.asarray(y_lower, dtype=float) + y_offset
    hi = np.asarray(y_upper, dtype=float) + y_offset
    ax.fill_between(x, lo - depth, lo, color="0.8", lw=0, zorder=1)
    ax.fill_between(x, hi, hi + depth, color="0.8", lw=0, zorder=1)
    ax.plot(x, lo, color=color, lw=0.8, zorder=2)
    ax.plot(x, hi, color=color, lw=0.8, zorder=2)


N_KERNELS = 18


def plot_kernels(
    ax: Axes, frame: pd.DataFrame, kernels: Iterable[int], lw: float
) -> None:
    """Kernel activity x_k over time: positive cycle (1–9) cyan, negative (10–18) magenta."""
    drawn = {True: False, False: False}
    for k in kernels:
        col = f"x_{k}"
        if col not in frame.columns:
            continue
        positive = k <= N_KERNELS // 2
        label = None
        if not drawn[positive]:
            label = "positive kernels" if positive else "negative kernels"
            drawn[positive] = True
        ax.plot(
            frame["t"],
            frame[col],
            lw=lw,
            label=label,
            color=KERNEL_POSITIVE if positive else KERNEL_NEGATIVE,
        )


def kernel_panel(
    ax: Axes, frame: pd.DataFrame, kernels: Iterable[int], *, lw: float, title: str
) -> None:
    """A kernel-activity panel (Figs. 6A, 8C): :func:`plot_kernels` on the fixed
    activity axis, with its legend above and no time labels (the panel below has
    them)."""
    plot_kernels(ax, frame, kernels, lw)
    ax.set_ylim(-0.05, 1.45)
    ax.set_yticks([0.0, 0.5, 1.0])
    ax.set_ylabel("Kernel activity $x$")
    ax.set_title(title)
    ax.legend(loc="upper center", ncol=2, fontsize=6)
    ax.tick_params(labelbottom=False)


def n_joints(frame: pd.DataFrame) -> int:
    """The robot's joints in a time series: its ``phi_1`` … ``phi_n`` columns."""
    return sum(1 for c in frame.columns if re.fullmatch(r"phi_\d+", str(c)))


def n_links(frame: pd.DataFrame) -> int:
    """The robot's links in a time series: its ``theta_1`` … ``theta_n`` columns."""
    return sum(1 for c in frame.columns if re.fullmatch(r"theta_\d+", str(c)))


def joint_label(i: int, n: int) -> str:
    """Legend name of joint ``i`` (1-based) of ``n``: the tail and head ones say so."""
    return f"joint {i}" + (" (tail)" if i == 1 else " (head)" if i == n else "")


def plot_joint_angles(ax: Axes, frame: pd.DataFrame, lw: float) -> None:
    """φ_1 … φ_n over time in degrees, one colour per joint (tail light, head dark)."""
    n = n_joints(frame)
    for i, col in enumerate(joint_colors(n)):
        ax.plot(
            frame["t"],
            np.degrees(frame[f"phi_{i + 1}"]),
            color=col,
            lw=lw,
            label=joint_label(i + 1, n),
        )


def require_columns(df: pd.DataFrame, columns: Iterable[str], what: str) -> None:
    """Raise ``ValueError`` naming the missing columns of ``df`` (called ``what``)."""
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise ValueError(f"{what} lacks column(s) {', '.join(missing)}")


def _png_writer(fig: Figure, dpi: float | None) -> Any:
    def write(tmp: Path) -> None:
        fig.savefig(
            tmp,
            format="png",
            dpi=dpi if dpi is not None else _RC["savefig.dpi"],
            metadata={"Software": None},
        )

    return write


def _pdf_writer(fig: Figure) -> Any:
    def write(tmp: Path) -> None:
        fig.savefig(
            tmp,
            format="pdf",
            metadata={"CreationDate": None, "ModDate": None, "Producer": None},
        )

    return write


@contextlib.contextmanager
def _pdf_fonttype() -> Iterator[None]:
    with mpl.rc_context({"pdf.fonttype": 42}):
        yield


def _freeze_layout(fig: Figure) -> None:
    """Run the figure's layout engine once, then fix the axes where it put them."""
    from matplotlib.layout_engine import PlaceHolderLayoutEngine

    engine = fig.get_layout_engine()
    if engine is None or isinstance(engine, PlaceHolderLayoutEngine):
        return
    fig.draw_without_rendering()
    fig.set_layout_engine("none")


def save_figure(
    fig: Figure, path: str | Path, *, dpi: float | None = None
) -> tuple[Path, Path]:
    """Write ``fig`` as PNG and PDF side by side (same stem), deterministically.

    Each file is written atomically (:func:`shcsnake.io.atomic_path`) with the
    time-dependent metadata removed (no PNG ``Software``, no PDF ``CreationDate``,
    ``ModDate``, ``Producer``). The layout engine (constrained layout) is run once
    and then frozen (``fig.set_layout_engine("none")``): a constrained layout
    re-run at another resolution starts from the previous one, so without freezing
    a second save of the same figure would differ in the last pixel. Saving the same
    figure again therefore gives the same bytes.

    Parameters
    ----------
    fig : Figure
    path : path
        Target; its suffix is replaced by ``.png`` and ``.pdf``.
    dpi : float, optional
        PNG resolution (default 200).

    Returns
    -------
    (png, pdf) : tuple of Path
    """
    path = Path(path)
    png, pdf = path.with_suffix(".png"), path.with_suffix(".pdf")
    _freeze_layout(fig)
    atomic_path(png, _png_writer(fig, dpi))
    with _pdf_fonttype():
        atomic_path(pdf, _pdf_writer(fig))
    return png, pdf
