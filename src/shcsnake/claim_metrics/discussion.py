"""The claims' metrics of the Discussion (paper §4) about the uneven channels
themselves: their width and lateral wander in robot widths, each by the rule the
channel generator bounds it with (§2.3.3).
"""

from __future__ import annotations

import numpy as np

from shcsnake.claim_metrics.core import Inputs, Ours, metric


def _robot_width(inp: Inputs) -> float:
    return 2.0 * float(inp.config["robot"]["e1"])


@metric
def width_ratio(inp: Inputs, how: str) -> Ours:
    """Narrowest (``min``) or widest (``max``) channel width in robot widths, each
    measured by the rule the generator bounds it with: the W_max rule is the vertical
    gap y_upper − y_lower (§2.3.3), the W_min rule the config's
    ``uneven.width_min_rule`` (vertical gap by default, Euclidean clearance under
    ``wmin_euclidean``). Before issue 31 §7 the minimum was always the Euclidean
    clearance, a rule the default generator does not apply."""
    from shcsnake.channels import channel_width_profile, read_channel

    if how not in ("min", "max"):
        raise ValueError(f"how must be 'min' or 'max', got {how!r}")
    ch = inp.channel_table()
    uneven = inp.config["uneven"]
    lead = float(uneven["lead_in_length"])
    rule = uneven.get("width_min_rule", "vertical") if how == "min" else "vertical"
    col = "clearance" if rule == "euclidean" else "width"
    vals = []
    for c in sorted(ch["channel"].unique()):
        prof = channel_width_profile(read_channel(ch, int(c)))
        prof = prof[prof["x"] > lead]
        vals.append(prof[col].min() if how == "min" else prof[col].max())
    w = float(min(vals) if how == "min" else max(vals))
    what = {"clearance": "Euclidean clearance", "width": "vertical gap"}[col]
    word = "narrowest" if how == "min" else "widest"
    return Ours(
        w / _robot_width(inp), None, f"{word} {what} {w:.3g} m, {len(vals)} channels"
    )


@metric
def lateral_wander(inp: Inputs, how: str = "max") -> Ours:
    """Each channel's largest centre-line shift over one robot length (robot widths):
    their maximum over the channels (``max``, the text's "up to … 3.0") or minimum
    (``min``, its "1.6", §2.3.3 "1.6–3.0 robot widths … depending on the channel")."""
    if how not in ("min", "max"):
        raise ValueError(f"how must be 'min' or 'max', got {how!r}")
    from shcsnake.robot import Robot

    ch = inp.channel_table()
    sec = ch[ch["x"] > float(inp.config["uneven"]["lead_in_length"])]
    length = Robot.from_config(inp.config).length
    worst = []
    for _, g in sec.groupby("channel"):
        g = g.sort_values("x")
        x, c = g["x"].to_numpy(), 0.5 * (g["y_upper"] + g["y_lower"]).to_numpy()
        j = np.searchsorted(x, x + length, side="right")
        shifts = [np.ptp(c[i:k]) for i, k in enumerate(j) if k - i > 1]
        worst.append(max(shifts) if shifts else np.nan)
    w = np.asarray(worst) / _robot_width(inp)
    return Ours(
        float(np.nanmax(w) if how == "max" else np.nanmin(w)),
        None,
        f"per-channel max {np.nanmin(w):.2f}–{np.nanmax(w):.2f} robot widths",
    )
