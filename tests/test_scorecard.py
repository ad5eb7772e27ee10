"""The fidelity scorecard (shcsnake.scorecard, ``shcsnake scorecard``)."""

from __future__ import annotations

import argparse
import itertools
import json

import numpy as np
import pandas as pd
import pytest

from shcsnake import STUDY_CONTROLLERS
from shcsnake.control.shc import anguilliform_scale
from shcsnake.scorecard import (
    CLAIMS,
    COLUMNS,
    DRAW_COLUMNS,
    SECTIONS,
    Inputs,
    format_markdown,
    scorecard,
    summary_counts,
)
from shcsnake.tables import PAPER_TABLE4, PAPER_TABLE5

# ------------------------------------------------------------------- synthetic data


def _open_water_rows() -> list[dict]:
    amps = {
        "serpenoid": [30.0] * 5,
        "shc_lu": [29.5] * 5,
        "shc_anguilliform": list(29.5 * anguilliform_scale(6)),
        "shc_learned": [35.0, 33.0, 31.0, 29.0, 27.0],
    }
    rows = []
    for c, (v, cot, cot1) in PAPER_TABLE4.items():
        r = {"experiment": "open_water", "controller": c, "environment": "open",
             "status": "ok", "v_avg": v, "cot": cot, "cot_after_1s": cot1,
             "duration": 60.0, "t_start": 0.0}  # fmt: skip
        r.update({f"amp_{i + 1}": a for i, a in enumerate(amps[c])})
        r.update({f"phase_{i + 1}": 40.0 for i in range(4)})
        rows.append(r)
    return rows


def _straight_rows() -> list[dict]:
    gain = {"serpenoid": 0.0, "serpenoid_T": 0.03, "shc_lu": 0.01, "shc_lu_T": 0.05,
            "shc_learned_T": 0.07}  # fmt: skip
    rows = []
    for c in STUDY_CONTROLLERS:
        for w in np.round(np.arange(0.20, 0.701, 0.05), 2):
            v = -0.01 if w <= 0.2 else -0.01 + gain[c] * min(1.0, (w - 0.2) / 0.3)
            rows.append({"experiment": "straight", "controller": c, "width": w,
                         "environment": f"straight:{w:.2f}", "status": "ok",
                         "v_avg": v, "cot": 1 / v if v > 0 else np.nan,
                         "contact_fraction": max(0.0, 0.6 - w),
                         "duration": 30.0, "t_start": 0.0})  # fmt: skip
    return rows


def _uneven_rows(n: int = 20) -> list[dict]:
    rng = np.random.default_rng(3)
    rows = []
    for c in STUDY_CONTROLLERS:
        cont, inter, _, cl, cu, vl, vu = PAPER_TABLE5[c]
        for ch in range(n):
            u = 100 * (ch + 0.5) / n
            prog = (
                "continual"
                if u < cont
                else "intermittent"
                if u < cont + inter
                else "ceased"
            )
            rows.append({"experiment": "uneven", "controller": c, "channel": ch,
                         "environment": f"uneven:{ch}", "status": "ok",
                         "v_avg": (vl + vu) / 2 * rng.lognormal(0, 0.2),
                         "cot": (cl + cu) / 2 * rng.lognormal(0, 0.2),
                         "progress": prog, "duration": 60.0, "t_start": 5.0})  # fmt: skip
    return rows


def _write_stats(root, metric: str, p_kw: float, dunn: dict | None = None) -> None:
    d = root / "stats" / metric
    d.mkdir(parents=True, exist_ok=True)
    pd.DataFrame([{"H": 100.0, "p": p_kw, "df": 4, "n_total": 100}]).to_csv(
        d / "kruskal.csv", index=False
    )
    rows = []
    for a, b in itertools.combinations(STUDY_CONTROLLERS, 2):
        p, diff = (dunn or {}).get((a, b), (0.5, 1.0))
        rows.append({"group_a": a, "group_b": b, "mean_rank_diff": diff,
                     "lower": diff - 1, "upper": diff + 1, "z": diff, "p_adj": p})  # fmt: skip
    pd.DataFrame(rows).to_csv(d / "dunn.csv", index=False)
    col = {"v_avg": (5, 6), "cot": (3, 4)}[metric]
    bca = [{"group": c, "n": 20, "mean": np.mean([PAPER_TABLE5[c][k] for k in col]),
            "lower": PAPER_TABLE5[c][col[0]], "upper": PAPER_TABLE5[c][col[1]],
            "reason": ""} for c in STUDY_CONTROLLERS]  # fmt: skip
    pd.DataFrame(bca).to_csv(d / "bca.csv", index=False)


def _write_all(root, runs: pd.DataFrame | None = None) -> None:
    root.mkdir(parents=True, exist_ok=True)
    if runs is None:
        runs = pd.DataFrame(_open_water_rows() + _straight_rows() + _uneven_rows())
    runs.to_parquet(root / "runs.parquet")
    # the paper's significant Dunn pairs, with its directions (a − b mean-rank diff)
    _write_stats(
        root, "v_avg", 2.7e-30, {("serpenoid_T", "shc_learned_T"): (0.014, -30.0)}
    )
    _write_stats(
        root,
        "cot",
        6.8e-38,
        {
            ("shc_lu", "shc_lu_T"): (2.3e-8, 40.0),
            ("shc_lu", "shc_learned_T"): (9.0e-8, 38.0),
            ("serpenoid_T", "shc_lu_T"): (1.8e-4, -20.0),
            ("serpenoid_T", "shc_learned_T"): (6.9e-4, -18.0),
        },
    )
    (root / "learning").mkdir(exist_ok=True)
    lam = np.tile([3.0, 3.0, 7.0, 7.0], (5, 1))
    lam[:2] *= 1.2
    lam[3:] *= 0.8
    (root / "learning" / "weights.json").write_text(
        json.dumps({"lambda": lam.tolist()})
    )


def _row(card: pd.DataFrame, cid: str) -> pd.Series:
    hit = card[card["id"] == cid]
    assert len(hit) == 1, cid
    return hit.iloc[0]


@pytest.fixture
def results(tmp_path):
    root = tmp_path / "results"
    _write_all(root)
    return root


# -------------------------------------------------------------------------- tests


def test_registry_is_complete_and_unique():
    ids = [c.id for c in CLAIMS]
    assert len(ids) == len(set(ids))
    assert {c.section for c in CLAIMS} == set(SECTIONS)
    for c, n in itertools.product(PAPER_TABLE4, ("v_avg", "cot", "cot_after_1s")):
        assert f"t4.{n}.{c}" in ids
    assert sum(i.startswith("t5.") for i in ids) == 5 * 7
    for cid in ("ow.learned.faster", "ow.angu.eff_vs_serp", "ow.angu.eff_vs_lu",
                "ow.angu.amp5_ratio", "ow.weights.lu_40", "ow.weights.learned_30",
                "ow.serp.transient_30pct", "ow.lu.transient_1pct", "un.kw.v_avg",
                "un.kw.cot", "un.v.learned_T_vs_serp_T", "un.dunn.v.learned_T~lu_T",
                "un.paired_further.shc_lu", "un.paired_further.serpenoid",
                "st.learned_T_fastest", "st.narrowest_backwards", "disc.shc_T_25_3pct",
                "disc.serp_T_v_min", "disc.serp_T_v_max"):  # fmt: skip
        assert cid in ids


def test_claims_that_hold(results):
    card = scorecard(Inputs(results))
    assert list(card.columns) == [*COLUMNS, *DRAW_COLUMNS]
    for cid in ("t4.v_avg.serpenoid", "t4.cot_after_1s.shc_anguilliform",
                "ow.angu.eff_vs_serp", "ow.angu.eff_vs_lu", "ow.angu.amp5_ratio",
                "ow.serp.transient_30pct", "ow.learned.faster", "ow.weights.lu_40",
                "ow.learned.weight_amps", "st.narrowest_backwards",
                "st.learned_T_fastest", "st.tactile_faster.shc_lu", "un.kw.v_avg",
                "un.dunn.v.learned_T~serpenoid_T", "un.dunn.v.learned_T~lu_T",
                "un.dunn.cot.shc_learned_T~shc_lu", "t5.v_lower.serpenoid_T",
                "t5.continual_pct.serpenoid_T"):  # fmt: skip
        assert _row(card, cid)["verdict"] == "holds", _row(card, cid).to_dict()
    r = _row(card, "t4.v_avg.serpenoid")
    assert r["paper"] == 0.284 and r["ours"] == pytest.approx(0.284)
    assert r["diff_abs"] == pytest.approx(0.0, abs=1e-12)
    # no claim function raises on complete inputs (channels absent → n/a only there)
    assert not card["note"].str.startswith("error").any(), card[
        card["note"].str.startswith("error")
    ][["id", "note"]]
    na = card[card["verdict"] == "n/a"]
    assert set(na["id"]) == {
        "disc.width_min",
        "disc.width_max",
        "disc.wander",
        "disc.wander_low",
    }


def test_claims_that_fail_are_flagged(tmp_path):
    rows = _open_water_rows() + _straight_rows() + _uneven_rows()
    runs = pd.DataFrame(rows)
    ow = runs["experiment"] == "open_water"
    runs.loc[ow & (runs["controller"] == "serpenoid"), "v_avg"] = 0.20  # 30 % off
    runs.loc[ow & (runs["controller"] == "shc_learned"), "v_avg"] = 0.25  # slower
    root = tmp_path / "results"
    _write_all(root, runs)
    # a non-significant Kruskal–Wallis and a reversed significant Dunn pair
    _write_stats(root, "v_avg", 0.4, {("serpenoid_T", "shc_learned_T"): (0.01, +30.0)})
    card = scorecard(Inputs(root))
    for cid in ("t4.v_avg.serpenoid", "ow.learned.faster", "disc.learned_12pct",
                "un.kw.v_avg", "un.dunn.v.learned_T~serpenoid_T"):  # fmt: skip
        assert _row(card, cid)["verdict"] == "fails", _row(card, cid).to_dict()
    r = _row(card, "t4.v_avg.serpenoid")
    assert r["diff_abs"] == pytest.approx(-0.084)
    assert r["diff_pct"] == pytest.approx(-0.084 / 0.284 * 100)
    assert np.isnan(_row(card, "un.kw.v_avg")["diff_abs"])  # no diff for p-values
    md = format_markdown(card)
    assert "**fails**" in md


def test_undefined_value_fails(tmp_path):
    runs = pd.DataFrame(_open_water_rows())
    runs.loc[runs["controller"] == "serpenoid", "cot"] = np.nan
    root = tmp_path / "r"
    root.mkdir()
    runs.to_parquet(root / "runs.parquet")
    card = scorecard(Inputs(root))
    r = _row(card, "t4.cot.serpenoid")
    assert r["verdict"] == "fails" and "undefined" in r["note"]


def test_missing_inputs_are_na(tmp_path):
    card = scorecard(Inputs(tmp_path / "nothing"))
    assert len(card) == len(CLAIMS)
    assert not card["note"].str.startswith("error").any()
    n = summary_counts(card)
    assert n["fails"] == 0
    # only the claims computed from the design (weights of the config) can be decided
    decided = set(card.loc[card["verdict"] != "n/a", "id"])
    assert decided == {"ow.angu.g5", "ow.weights.lu_40", "ow.weights.angu_40"}
    assert "runs.parquet" in _row(card, "t4.v_avg.serpenoid")["note"]

    # partial inputs: open water only → straight/uneven claims n/a, open water decided
    root = tmp_path / "partial"
    root.mkdir()
    pd.DataFrame(_open_water_rows()).to_parquet(root / "runs.parquet")
    card = scorecard(Inputs(root))
    assert _row(card, "t4.v_avg.shc_lu")["verdict"] == "holds"
    assert _row(card, "st.learned_T_fastest")["verdict"] == "n/a"
    assert _row(card, "un.n_valid.serpenoid")["verdict"] == "n/a"
    assert _row(card, "ow.weights.learned_30")["verdict"] == "n/a"


def test_cli_writes_markdown_and_csv(results, tmp_path, capsys):
    from shcsnake.channels import generate_uneven_channels
    from shcsnake.cli import scorecard as cli
    from shcsnake.config import load_config

    cfg = load_config()
    (results / "channels").mkdir()
    generate_uneven_channels(2, 11, cfg["uneven"]).to_parquet(
        results / "channels" / "uneven.parquet"
    )
    parser = argparse.ArgumentParser()
    cli.register(parser.add_subparsers())
    out = tmp_path / "out" / "fidelity.md"
    args = parser.parse_args(
        ["scorecard", "--results", str(results), "--out", str(out)]
    )
    assert args.func(args) == 0
    assert out.is_file() and out.with_suffix(".csv").is_file()
    md = out.read_text()
    assert "α = 0.05" in md and "Summary:" in md
    for s in SECTIONS:
        assert f"## {s}" in md
    csv = pd.read_csv(out.with_suffix(".csv"))
    assert list(csv.columns) == [*COLUMNS, *DRAW_COLUMNS]
    assert list(csv["id"]) == [c.id for c in CLAIMS]
    assert set(csv["verdict"]) <= {"holds", "fails", "n/a"}
    assert (csv["verdict"] != "n/a").all()  # every input present
    assert "holds" in capsys.readouterr().out
    # no temporary files left behind
    assert sorted(p.name for p in out.parent.iterdir()) == [
        "fidelity.csv",
        "fidelity.md",
    ]

    # without --strict a missing results dir writes n/a rows (with a warning); with
    # it (which also turns failures into exit 1) that is refused, nothing written
    # (issue 29: it reported "0 fails, 129 n/a" and exited 0)
    from shcsnake.cli import UsageError

    argv = ["scorecard", "--results", str(tmp_path / "none"), "--out", str(out)]
    args = parser.parse_args(argv)
    assert args.func(args) == 0
    assert (pd.read_csv(out.with_suffix(".csv"))["verdict"] != "fails").all()
    assert "not found" in capsys.readouterr().err
    before = out.read_bytes()
    args = parser.parse_args([*argv, "--strict"])
    with pytest.raises(UsageError, match="--strict: inputs not found"):
        args.func(args)
    assert out.read_bytes() == before


def test_cli_bad_out_is_usage_error(tmp_path):
    from shcsnake.cli import UsageError
    from shcsnake.cli import scorecard as cli

    parser = argparse.ArgumentParser()
    cli.register(parser.add_subparsers())
    args = parser.parse_args(["scorecard", "--out", str(tmp_path / "x.txt")])
    with pytest.raises(UsageError, match="--out"):
        args.func(args)


# ------------------------------------------------------------------ the claims as data


def test_table_claims_take_the_papers_table_values():
    from shcsnake.tables import TABLE4_COLUMNS, TABLE5_COLUMNS

    by_id = {c.id: c for c in CLAIMS}
    for c, values in PAPER_TABLE4.items():
        for col, v in zip(TABLE4_COLUMNS, values, strict=True):
            claim = by_id[f"t4.{col}.{c}"]
            assert claim.paper == v and claim.args == {"controller": c, "column": col}
    for c, values in PAPER_TABLE5.items():
        for col, v in zip(TABLE5_COLUMNS, values, strict=True):
            assert by_id[f"t5.{col}.{c}"].paper == v
    # a difference of two Table 5 cells
    assert by_id["un.ceased_gt_serp_T.shc_lu_T"].paper == 34 - 25


def test_every_metric_is_used_and_documented():
    from shcsnake.claim_metrics import METRICS

    used = {c.metric for c in CLAIMS}
    assert used == set(METRICS)
    assert all(METRICS[m].__doc__ for m in METRICS)


def _yaml(tmp_path, claim: str) -> str:
    path = tmp_path / "claims.yaml"
    path.write_text(
        "sections:\n  - section: S\n    claims:\n"
        + "\n".join("      " + line for line in claim.strip().splitlines())
        + "\n"
    )
    return str(path)


GOOD = """- id: x
  statement: s
  paper: {table4: [serpenoid, v_avg]}
  metric: open_water
  args: {controller: serpenoid, column: v_avg}
  check: {rel: 0.1}"""


def test_load_claims_reads_a_claim(tmp_path):
    from shcsnake.scorecard import load_claims

    sections, claims = load_claims(_yaml(tmp_path, GOOD))
    assert sections == ("S",)
    (c,) = claims
    assert (c.id, c.section, c.paper, c.check.tolerance) == ("x", "S", 0.284, "±10 %")
    runs = pd.DataFrame(_open_water_rows())
    row = c.evaluate(Inputs(tmp_path, frames={"runs": runs}))
    assert row["verdict"] == "holds" and row["ours"] == pytest.approx(0.284)


@pytest.mark.parametrize(
    "edit, message",
    [
        (("metric: open_water", "metric: nonsense"), "unknown metric"),
        (("column: v_avg}", "col: v_avg}"), "bad args"),
        (("check: {rel: 0.1}", "check: {close: 0.1}"), "unknown check"),
        (("[serpenoid, v_avg]}", "[serpenoid, speed]}"), "claim x"),
        (("statement: s", "statement: s\n  colour: red"), "unknown keys"),
    ],
)
def test_load_claims_rejects_malformed_entries(tmp_path, edit, message):
    from shcsnake.scorecard import load_claims

    with pytest.raises(ValueError, match=message):
        load_claims(_yaml(tmp_path, GOOD.replace(*edit)))


def test_load_claims_rejects_repeated_ids(tmp_path):
    from shcsnake.scorecard import load_claims

    with pytest.raises(ValueError, match="repeated"):
        load_claims(_yaml(tmp_path, GOOD + "\n" + GOOD))


@pytest.mark.parametrize(
    "spec, text, ours, paper, holds",
    [
        ({"rel": 0.1}, "±10 %", 1.09, 1.0, True),
        ({"rel": 0.1}, "±10 %", 1.11, 1.0, False),
        ({"abs": 10, "unit": " pp"}, "±10 pp", 55.0, 45.0, True),
        ("sign", "same sign", -0.1, -12.0, True),
        ({"sign": 5}, "same sign, ±5 pp", 4.0, 12.3, False),
        ({"above": 0, "unit": " m/s"}, "> 0 m/s", 0.0, "> 0", False),
        ({"at_least": 90, "unit": " %"}, "≥ 90 %", 90.0, 100.0, True),
        ({"within": 5, "unit": " %"}, "|ours| ≤ 5 %", -5.5, -1.0, False),
        ("pval", "same conclusion at α = 0.05", 0.2, 0.31, True),
        ("pval", "same conclusion at α = 0.05", 0.01, 0.31, False),
    ],
)
def test_check_from_spec(spec, text, ours, paper, holds):
    from shcsnake.scorecard import Check

    check = Check.from_spec(spec)
    assert check.tolerance == text
    assert bool(check.test(ours, paper)) == holds


def test_bca_bounds_are_reported_with_their_monte_carlo_error(results):
    bca = pd.read_csv(results / "stats" / "v_avg" / "bca.csv")
    bca["lower_mcse"], bca["upper_mcse"], bca["mc_replicates"] = 0.0001, 0.0001, 20
    serp = bca["group"] == "serpenoid"
    # paper 0.036 ± 20 % → holds above 0.0288; 0.02912 ± 2 × 0.0005 straddles that
    bca.loc[serp, ["lower", "lower_mcse"]] = 0.0291234, 0.0005
    bca.to_csv(results / "stats" / "v_avg" / "bca.csv", index=False)
    card = scorecard(Inputs(results))
    near = _row(card, "t5.v_lower.serpenoid")
    assert near["ours"] == 0.0291  # rounded to the error's decimal
    assert near["verdict"] == "holds"
    assert "0.0291 ± 0.0005" in near["note"] and "20 bootstrap seeds" in near["note"]
    assert "within 2 Monte-Carlo errors" in near["note"]
    far = _row(card, "t5.v_upper.serpenoid")
    assert far["verdict"] == "holds" and "Monte-Carlo errors" not in far["note"]
    # a bca.csv without errors: the bound as it is, no note
    card = scorecard(Inputs(results, frames={"stats/v_avg/bca": bca.drop(
        columns=["lower_mcse", "upper_mcse", "mc_replicates"])}))  # fmt: skip
    plain = _row(card, "t5.v_lower.serpenoid")
    assert plain["ours"] == 0.0291234 and plain["note"] == ""
