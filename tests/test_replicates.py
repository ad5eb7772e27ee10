"""Replicated channel draws and the verdicts over draws (shcsnake.replicates, SPEC §11)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy.stats import chi2, norm

from shcsnake.config import load_config
from shcsnake.replicates import (
    CLAIM_COLUMNS,
    collect,
    draw_config,
    draw_seed,
    fisher_consistent,
    judge,
    paper_statistic,
    prediction_interval,
    table5_spread,
)
from shcsnake.scorecard import CLAIMS, Claim, Inputs, Ours, sampling_counts, scorecard
from shcsnake.study import Study

BY_ID = {c.id: c for c in CLAIMS}

#: The paper config's study (the judged controllers are the tests' groups).
STUDY = Study.from_config(load_config())


# ----------------------------------------------------------------- the draws' seeds


def test_draw_zero_is_the_study_and_the_others_differ():
    assert draw_seed(1507644, 0) == 1507644
    seeds = [draw_seed(1507644, r) for r in range(20)]
    assert len(set(seeds)) == 20
    assert all(0 <= s < 2**63 for s in seeds)
    assert draw_seed(1507644, 3) == draw_seed(1507644, 3)  # deterministic
    cfg = {"seed": 7, "uneven": {"n_channels": 3}}
    out = draw_config(cfg, 2)
    assert out["seed"] == draw_seed(7, 2) and cfg["seed"] == 7  # a copy


# ------------------------------------------------------------- prediction interval


def test_prediction_interval_by_hand():
    # mean 2, s = 1, t_{0.975, 2} = 4.3027, sqrt(1 + 1/3)
    lo, hi = prediction_interval([1.0, 2.0, 3.0])
    half = 4.302652729911275 * 1.0 * math.sqrt(4 / 3)
    assert lo == pytest.approx(2 - half) and hi == pytest.approx(2 + half)
    assert all(math.isnan(x) for x in prediction_interval([1.0]))
    assert prediction_interval([1.0, np.nan, 3.0]) == prediction_interval([1.0, 3.0])


def test_prediction_interval_covers_one_more_draw_95_percent_of_the_time():
    rng = np.random.default_rng(11)
    trials, hits = 4000, 0
    for _ in range(trials):
        x = rng.normal(3.0, 2.0, size=6)
        lo, hi = prediction_interval(x[:5])
        hits += lo <= x[5] <= hi
    assert 0.94 <= hits / trials <= 0.96


# ------------------------------------------------------------------------- Fisher


def test_fisher_same_share_is_consistent_and_a_far_share_is_not():
    assert fisher_consistent((30, 300), (6, 60)) == (True, 1.0)
    ok, p = fisher_consistent((21, 300), (11, 62))  # 7 % pooled vs the paper's 17 %
    assert not ok and p < 0.05
    assert fisher_consistent((0, 0), (6, 60))[0] is False


# -------------------------------------------------------------- paper's statistic


def test_paper_statistic_inverts_the_tests_p_values():
    h = 37.5
    assert paper_statistic("kruskal_p", chi2.sf(h, 4), {}, 5) == pytest.approx(h)
    z = 2.7  # a − b ranks higher; raw p, then Šidák over the 10 pairs of 5 groups
    p_adj = 1 - (1 - 2 * norm.sf(z)) ** 10
    args = {"direction": 1}
    assert paper_statistic("dunn_p", p_adj, args, 5) == pytest.approx(z, rel=1e-9)
    assert paper_statistic("dunn_p", p_adj, {"direction": -1}, 5) == pytest.approx(-z)
    assert paper_statistic("dunn_p", p_adj, {"direction": None}, 5) > 0


# -------------------------------------------------------------------------- judge


def _draws(cid: str, values=(), statistic=(), counts=(), verdicts=()) -> pd.DataFrame:
    n = max(len(values), len(statistic), len(counts), len(verdicts))
    rows = []
    for r in range(n):
        k, m = counts[r] if counts else (np.nan, np.nan)
        rows.append({
            "id": cid, "draw": r, "seed": r, "ours": "",
            "value": values[r] if values else np.nan,
            "statistic": statistic[r] if statistic else np.nan,
            "count_k": k, "count_n": m,
            "verdict": verdicts[r] if verdicts else "fails", "reads_draw": True,
        })  # fmt: skip
    return pd.DataFrame(rows, columns=list(CLAIM_COLUMNS))


def _card(rows: list[tuple[str, str, bool]]) -> pd.DataFrame:
    return pd.DataFrame([{"id": i, "verdict": v, "reads_draw": d} for i, v, d in rows])


def test_judge_each_kind_of_claim():
    pct = "t5.intermittent_pct.shc_lu_T"  # paper 20 % of 64 valid runs = 13
    assert BY_ID[pct].metric == "progress_percentage"
    kw = "un.kw.v_avg"  # paper p = 2.7e-30 -> H = 145.3
    num = "t5.v_upper.shc_lu_T"  # paper 0.096
    flag = "un.untrapped_learned_best"  # no number: holds in some draw?
    ow = "t4.v_avg.serpenoid"  # reads no channel
    assert {pct, kw, num, flag, ow} <= set(BY_ID)
    h_paper = paper_statistic("kruskal_p", 2.7e-30, {}, 5)
    draws = pd.concat([
        _draws(pct, counts=[(4, 60), (6, 61), (5, 60)]),  # 15/181 vs 13/64: p < .05
        _draws(kw, statistic=[h_paper - 20, h_paper + 10, h_paper - 5]),
        _draws(num, values=[0.07, 0.072, 0.069]),  # PI far below 0.096
        _draws(flag, verdicts=["fails", "holds", "fails"]),
    ])  # fmt: skip
    card = _card([(pct, "fails", True), (kw, "fails", True), (num, "fails", True),
                  (flag, "fails", True), (ow, "fails", False),
                  ("t4.v_avg.shc_lu", "holds", False)])  # fmt: skip
    out = judge(card, draws, study=STUDY).set_index("id")["sampling_verdict"]
    assert out[pct] == "inconsistent"
    assert out[kw] == "consistent"
    assert out[num] == "inconsistent"
    assert out[flag] == "consistent"
    assert out[ow] == "inconsistent"
    assert out["t4.v_avg.shc_lu"] == "holds"
    # the same claims with our draws around the paper's values
    near = pd.concat([
        _draws(pct, counts=[(12, 60), (14, 61), (11, 60)]),
        _draws(num, values=[0.09, 0.1, 0.094]),
        _draws(flag, verdicts=["fails"] * 3),
    ])  # fmt: skip
    out = judge(card.iloc[[0, 2, 3]], near, study=STUDY).set_index("id")[
        "sampling_verdict"
    ]
    assert out[pct] == "consistent" and out[num] == "consistent"
    assert out[flag] == "inconsistent"
    counts = sampling_counts(judge(card, draws, study=STUDY))
    assert counts == {"holds": 1, "consistent": 2, "inconsistent": 3, "n/a": 0}


def test_judge_with_one_draw_finds_nothing_consistent_but_counts():
    num = "t5.v_upper.shc_lu_T"
    card = _card([(num, "fails", True)])
    out = judge(card, _draws(num, values=[0.096]), study=STUDY)
    assert out["sampling_verdict"].iloc[0] == "inconsistent"  # no interval from 1


# --------------------------------------------------- what a claim reads, and counts


def _runs() -> pd.DataFrame:
    rows = [{"experiment": "open_water", "controller": "serpenoid", "status": "ok",
             "v_avg": 0.1, "cot": 5.0, "cot_after_1s": 4.0}]  # fmt: skip
    for c in ("serpenoid", "serpenoid_T"):
        for ch in range(4):
            rows.append({"experiment": "uneven", "controller": c, "channel": ch,
                         "status": "ok" if ch < 3 else "excluded", "v_avg": 0.05,
                         "progress": "continual" if ch < 1 else "ceased"})  # fmt: skip
    return pd.DataFrame(rows)


def test_a_claim_reads_the_draw_only_through_uneven_runs_stats_or_channels():
    inp = Inputs(frames={"runs": _runs()})
    card = scorecard(inp, [BY_ID["t4.v_avg.serpenoid"], BY_ID["un.n_valid.serpenoid"],
                           BY_ID["t5.continual_pct.serpenoid"]])  # fmt: skip
    reads = dict(zip(card["id"], card["reads_draw"], strict=True))
    assert reads == {
        "t4.v_avg.serpenoid": False,
        "un.n_valid.serpenoid": True,
        "t5.continual_pct.serpenoid": True,
    }
    row = card.set_index("id").loc["t5.continual_pct.serpenoid"]
    assert (row["count_k"], row["count_n"]) == (1, 3)  # 1 of 3 valid runs continual
    row = card.set_index("id").loc["un.n_valid.serpenoid"]
    assert (row["count_k"], row["count_n"]) == (3, 4)


def test_a_metric_that_raises_still_records_what_it_read():
    claim = Claim("x", "s", "t", 1.0, "n_valid", BY_ID["un.n_valid.serpenoid"].check,
                  {"controller": "shc_lu"})  # fmt: skip
    row = claim.evaluate(Inputs(frames={"runs": _runs()}))
    assert row["verdict"] == "n/a" and row["reads_draw"] is True
    assert isinstance(Ours(1.0, count=(1, 2)).count, tuple)


# --------------------------------------------------------------------- collecting


def test_collect_orders_draws_and_spread_has_the_paper():
    from shcsnake.tables import PAPER_TABLE5, TABLE5_COLUMNS

    rows = []
    for draw in (1, 0):
        for c, paper in PAPER_TABLE5.items():
            row = {"draw": draw, "controller": c, "n_valid": 60 + draw}
            row |= {
                k: v * (1 + 0.1 * draw)
                for k, v in zip(TABLE5_COLUMNS, paper, strict=True)
            }
            row |= {f"{k}_paper": v for k, v in zip(TABLE5_COLUMNS, paper, strict=True)}
            rows.append(row)
    t5 = collect([pd.DataFrame(rows[5:]), pd.DataFrame(rows[:5])])
    assert t5["draw"].tolist() == [0] * 5 + [1] * 5
    spread = table5_spread(t5)
    r = spread[(spread["controller"] == "shc_lu_T") & (spread["column"] == "v_upper")]
    assert r["paper"].iloc[0] == 0.096 and r["primary"].iloc[0] == 0.096
    assert r["max"].iloc[0] == pytest.approx(0.1056) and r["n_draws"].iloc[0] == 2
