"""The open-water body envelope (docs/fidelity.md §2): how far the body reaches sideways.

    python tools/plot_envelope.py [--out docs/img/body_envelope.png]

Simulates 60 s of open-water swimming per controller (the pipeline's open-water runs)
and plots, over time, the largest |y| of any link outline corner (the half width a
straight channel must have for the body never to touch) and the CM's |y|.
"""

from __future__ import annotations

import argparse

import numpy as np

from shcsnake import CONTROLLER_LABELS
from shcsnake.config import load_config
from shcsnake.experiments import learned_weights, open_environment, run_environment
from shcsnake.figures._style import save_figure
from shcsnake.robot import Robot, link_centres


def envelope(series, robot: Robot) -> np.ndarray:
    """max over links and corners of |y| of the body outline, per sample (m)."""
    theta = series[[f"theta_{i + 1}" for i in range(robot.n)]].to_numpy()
    _, yc = link_centres(theta, series["x_cm"], series["y_cm"], robot)
    s, c = np.sin(theta), np.cos(theta)
    reach = robot.half_length * np.abs(s) + robot.e1 * np.abs(c)
    return np.max(np.abs(yc) + reach, axis=1)


def main() -> None:
    from matplotlib.figure import Figure

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", default="docs/img/body_envelope.png")
    args = p.parse_args()
    cfg = load_config()
    robot = Robot.from_config(cfg)
    fig = Figure(figsize=(7.0, 3.8), layout="constrained")
    ax = fig.add_subplot()
    for c, color in (("serpenoid", "tab:blue"), ("shc_lu", "tab:orange")):
        run = run_environment(cfg, c, open_environment(), 60.0,
                              weights=learned_weights(cfg, c))  # fmt: skip
        s = run.series
        env = envelope(s, robot)
        label = CONTROLLER_LABELS[c]
        ax.plot(s["t"], env, color=color, lw=0.8, label=f"{label}: body, max |y|")
        ax.plot(s["t"], np.abs(s["y_cm"]), color=color, lw=0.8, ls=":",
                label=f"{label}: CM, |y|")  # fmt: skip
        print(f"{c}: body reaches |y| <= {env.max():.3f} m (after 10 s: "
              f"{env[s['t'] > 10].max():.3f} m); CM |y| <= {np.abs(s['y_cm']).max():.3f} m")  # fmt: skip
    ax.axhline(0.35, color="0.4", lw=0.8, ls="--")
    ax.text(59, 0.355, "half of a 0.70 m channel", ha="right", va="bottom", fontsize=7)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("|y| (m)")
    ax.set_title("Open water: how far sideways the body reaches", fontsize=9)
    fig.legend(fontsize=7, ncol=2, loc="outside lower center")
    save_figure(fig, args.out)


if __name__ == "__main__":
    main()
