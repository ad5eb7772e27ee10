"""Claim metrics that must read the study as its adopted rules do (issue 31 §6-§7)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from shcsnake.claim_metrics import METRICS, Inputs
from shcsnake.config import load_config


def _channels(walls: dict[int, tuple[list, list, list]]) -> pd.DataFrame:
    rows = [
        {"channel": c, "x": x, "y_lower": lo, "y_upper": hi}
        for c, (xs, los, his) in walls.items()
        for x, lo, hi in zip(xs, los, his, strict=True)
    ]
    return pd.DataFrame(rows)


@pytest.fixture
def cfg():
    return load_config()


def _uneven_walls(lead: float) -> dict:
    """Two channels past the lead-in: a step (the upper wall dips to 0.05 m where the
    lower one then rises to 0 m, 0.025 m on) and a straight one, 0.45 m wide."""
    xs = [0.0, lead, lead + 0.025, lead + 0.05, lead + 0.075]
    step = (xs, [-0.2, -0.2, -0.2, 0.0, 0.0], [0.2, 0.2, 0.05, 0.3, 0.3])
    flat = (xs, [-0.2] * 5, [0.25] * 5)
    return {0: step, 1: flat}


def test_width_min_uses_the_generators_rule(cfg):
    """Vertical gap under the default W_min rule, Euclidean clearance under the
    euclidean reading; the maximum is always the vertical gap (the W_max rule)."""
    lead = float(cfg["uneven"]["lead_in_length"])
    inp = Inputs(cfg=cfg, frames={"channels": _channels(_uneven_walls(lead))})
    width = 2 * cfg["robot"]["e1"]
    lo = METRICS["width_ratio"](inp, how="min")
    assert lo.value == pytest.approx(0.25 / width)  # min vertical gap: 0.05 + 0.2
    hi = METRICS["width_ratio"](inp, how="max")
    assert hi.value == pytest.approx(0.45 / width)  # the straight channel
    eu = {**cfg, "uneven": {**cfg["uneven"], "width_min_rule": "euclidean"}}
    inp = Inputs(cfg=eu, frames={"channels": _channels(_uneven_walls(lead))})
    # the upper vertex at the dip (y 0.05) is √(0.025² + 0.05²) from the lower
    # wall's vertex where it has risen to 0, 0.025 m on
    assert METRICS["width_ratio"](inp, how="min").value == pytest.approx(
        np.hypot(0.025, 0.05) / width
    )
    with pytest.raises(ValueError, match="'min' or 'max'"):
        METRICS["width_ratio"](inp, how="mean")


def test_wander_low_and_high_are_the_channels_extremes(cfg):
    lead = float(cfg["uneven"]["lead_in_length"])
    inp = Inputs(cfg=cfg, frames={"channels": _channels(_uneven_walls(lead))})
    width = 2 * cfg["robot"]["e1"]
    # centre lines past the lead-in: step -0.075, 0.15, 0.15 (ptp 0.225); flat 0
    assert METRICS["lateral_wander"](inp, how="max").value == pytest.approx(
        0.225 / width
    )
    assert METRICS["lateral_wander"](inp, how="min").value == pytest.approx(0.0)


def _straight_runs(rows):
    return pd.DataFrame(
        [
            {"experiment": "straight", "controller": c, "width": w, "status": "ok",
             "cot": cot, "contact_fraction": touch, "v_avg": 0.1}
            for w, c, cot, touch in rows
        ]
    )  # fmt: skip


def test_tactile_cot_lower_counts_only_widths_with_contact(cfg):
    """At a width where neither robot touches a wall the two are one controller
    (equal COTs): that width says nothing about "consistently lower"."""
    runs = _straight_runs(
        [
            (0.25, "serpenoid", 2.0, 0.9), (0.25, "serpenoid_T", 1.5, 0.8),
            (0.40, "serpenoid", 1.0, 0.2), (0.40, "serpenoid_T", 0.9, 0.0),
            (0.65, "serpenoid", 0.5, 0.0), (0.65, "serpenoid_T", 0.5, 0.0),
        ]
    )  # fmt: skip
    got = METRICS["tactile_cot_lower_share"](
        Inputs(cfg=cfg, frames={"runs": runs}), base="serpenoid"
    )
    assert got.value == 100.0  # 2 of 2 widths with contact (the old rule: 2 of 3)
    assert "1 without contact left out" in got.note
    runs.loc[(runs["width"] == 0.40) & (runs["controller"] == "serpenoid_T"), "cot"] = (
        np.nan  # an undefined COT counts as worst
    )
    got = METRICS["tactile_cot_lower_share"](
        Inputs(cfg=cfg, frames={"runs": runs}), base="serpenoid"
    )
    assert got.value == 50.0


def test_metrics_registered_by_their_section_module():
    """Every metric is registered under its function's name by the module of its paper
    section; a second module registering the same name is refused."""
    from shcsnake.claim_metrics import core, metric

    sections = {
        "shcsnake.claim_metrics.swimming": {"open_water", "amplitude_slope"},
        "shcsnake.claim_metrics.straight": {"first_forward_width", "fastest_share"},
        "shcsnake.claim_metrics.uneven": {"bca_bound", "dunn_p", "kruskal_p"},
        "shcsnake.claim_metrics.discussion": {"width_ratio", "lateral_wander"},
    }
    assert all(fn.__name__ == name for name, fn in METRICS.items())
    for module, names in sections.items():
        assert all(METRICS[n].__module__ == module for n in names)
    assert {fn.__module__ for fn in METRICS.values()} == set(sections)

    def dunn_p(inp):  # the name of an uneven metric, from another module
        return 0.0

    before = dict(core.METRICS)
    with pytest.raises(TypeError, match="dunn_p .* already registered by "
                       "shcsnake.claim_metrics.uneven"):  # fmt: skip
        metric(dunn_p)
    assert core.METRICS == before


def test_the_claims_compare_the_configs_controllers(cfg):
    """The controllers a claim compares are the run's config's (its judged
    experiment's, ``Study.judged_controllers``) in the config's order, not the
    packaged config's; for the default config the paper's five, as before."""
    from shcsnake import STUDY_CONTROLLERS

    five = ("serpenoid", "serpenoid_T", "shc_lu", "shc_lu_T", "shc_learned_T")
    assert Inputs(cfg=cfg).controllers == STUDY_CONTROLLERS == five
    speeds = dict(zip(five, (0.5, 0.4, 0.3, 0.2, 0.1), strict=True))
    straight = pd.DataFrame(
        [{"experiment": "straight", "controller": c, "width": w, "status": "ok",
          "v_avg": v * w} for c, v in speeds.items() for w in (0.3, 0.4)]
    )  # fmt: skip
    uneven = pd.DataFrame(
        [{"experiment": "uneven", "controller": c, "channel": k, "status": "ok",
          "v_avg": v, "progress": "continual" if k < 10 * v else "ceased"}
         for c, v in speeds.items() for k in range(4)]
    )  # fmt: skip
    runs = pd.concat([straight, uneven], ignore_index=True)
    two = {**cfg, "uneven": {**cfg["uneven"], "controllers": ["shc_lu_T", "shc_lu"]}}
    default, mine = (Inputs(cfg=c, frames={"runs": runs}) for c in (cfg, two))
    assert mine.controllers == ("shc_lu_T", "shc_lu")
    assert METRICS["fastest_share"](default, controller="shc_lu").value == 0.0
    assert METRICS["fastest_share"](mine, controller="shc_lu").value == 100.0
    best = METRICS["most_continual"](default, controller="shc_lu")
    assert best.ok is False and best.note.startswith("serpenoid 100")
    best = METRICS["most_continual"](mine, controller="shc_lu")
    assert best.ok is True and best.note == "shc_lu_T 50, shc_lu 75"
    rho = METRICS["velocity_width_correlation"](mine).note
    assert rho == "Spearman ρ(width, v): shc_lu_T 1.00, shc_lu 1.00"
