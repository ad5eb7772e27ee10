"""The sensitivity study (shcsnake.sensitivity, ``shcsnake sensitivity``).

Two fake results trees are built from the synthetic pipeline outputs of
test_scorecard: ``a`` reproduces the paper's numbers, ``b`` is the same with one
metric per table perturbed (serpenoid open-water speed, LU-SHC (+T) progress, one BCa
interval). Their own scorecards and tables are written as the pipeline would, and the
study must show exactly those changes.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from test_scorecard import _open_water_rows, _straight_rows, _uneven_rows, _write_all

import shcsnake.cli as cli
from shcsnake.cli.sensitivity import write_sensitivity
from shcsnake.config import load_config
from shcsnake.scorecard import CLAIMS, Inputs, scorecard, write_scorecard
from shcsnake.sensitivity import (
    ABSENT,
    SensitivityError,
    ci_overlaps,
    claims_matrix,
    parse_readings,
    summary,
    table5_category_mae,
)
from shcsnake.study import Study
from shcsnake.tables import table4, table5, write_table

REFERENCE = Path(__file__).resolve().parents[1] / "reports" / "reference"

#: The paper config's study (the judged controllers are the tests' groups).
STUDY = Study.from_config(load_config())


def _tree(root: Path, perturb: bool) -> Path:
    runs = pd.DataFrame(_open_water_rows() + _straight_rows() + _uneven_rows())
    if perturb:
        ow = runs["experiment"] == "open_water"
        runs.loc[ow & (runs["controller"] == "serpenoid"), "v_avg"] = 0.20
        lu_t = (runs["experiment"] == "uneven") & (runs["controller"] == "shc_lu_T")
        runs.loc[lu_t, "progress"] = "ceased"
    _write_all(root, runs)
    stats = root / "stats"
    if perturb:  # serpenoid's velocity interval moves off the paper's 0.036–0.043
        bca = pd.read_csv(stats / "v_avg" / "bca.csv")
        bca.loc[bca["group"] == "serpenoid", ["lower", "upper"]] = 0.05, 0.06
        bca.to_csv(stats / "v_avg" / "bca.csv", index=False)
    write_scorecard(scorecard(Inputs(root)), root / "fidelity.md")
    t5 = table5(
        runs,
        pd.read_csv(stats / "cot" / "bca.csv"),
        pd.read_csv(stats / "v_avg" / "bca.csv"),
    )
    write_table(table4(runs), root / "tables", "table4", "Table 4")
    write_table(t5, root / "tables", "table5", "Table 5")
    return root


@pytest.fixture(scope="module")
def trees(tmp_path_factory):
    base = tmp_path_factory.mktemp("readings")
    return _tree(base / "a", perturb=False), _tree(base / "b", perturb=True)


@pytest.fixture(scope="module")
def readings(trees):
    a, b = trees
    return parse_readings([f"paper={a}", f"perturbed={b}"])


def _verdicts(root: Path) -> pd.Series:
    card = pd.read_csv(root / "fidelity.csv", keep_default_na=False)
    return card.set_index("id")["verdict"]


def test_claims_matrix_shows_the_verdict_flips(trees, readings):
    claims = claims_matrix(readings)
    assert len(claims) == 2 * len(CLAIMS)
    assert list(claims["id"][::2]) == [c.id for c in CLAIMS]  # scorecard order
    wide = claims.pivot(index="id", columns="reading", values="verdict")
    for cid in ("t4.v_avg.serpenoid", "ow.lu.v_comparable",
                "t5.continual_pct.shc_lu_T", "t5.v_lower.serpenoid"):  # fmt: skip
        assert (wide.loc[cid, "paper"], wide.loc[cid, "perturbed"]) == (
            "holds",
            "fails",
        )
    row = claims[
        (claims["id"] == "t4.v_avg.serpenoid") & (claims["reading"] == "perturbed")
    ]
    assert float(row["ours"].iloc[0]) == 0.2
    # exactly the claims whose verdicts differ between the two scorecards
    va, vb = _verdicts(trees[0]), _verdicts(trees[1])
    expected = set(va.index[va != vb])
    assert set(wide.index[wide["paper"] != wide["perturbed"]]) == expected
    assert {"t4.v_avg.serpenoid", "t5.v_lower.serpenoid"} <= expected


def test_summary_counts_and_errors(trees, readings):
    s = summary(readings).set_index("reading")
    va, vb = _verdicts(trees[0]), _verdicts(trees[1])
    for name, v in (("paper", va), ("perturbed", vb)):
        assert s.loc[name, "holds"] == (v == "holds").sum()
        assert s.loc[name, "fails"] == (v == "fails").sum()
        assert s.loc[name, "claims"] == len(CLAIMS)
    assert s.loc["paper", "flips_vs_reference"] == 0
    assert s.loc["perturbed", "flips_vs_reference"] == (va != vb).sum() > 0
    assert (
        s.loc["perturbed", "holds_vs_reference"]
        == (vb == "holds").sum() - (va == "holds").sum()
    )
    # Table 4: the synthetic runs are the paper's numbers; b is 0.084 m/s off in 1 cell
    assert s.loc["paper", "table4_mean_abs_error_pct"] == pytest.approx(0.0, abs=1e-9)
    off = 100 * 0.084 / 0.284
    assert s.loc["perturbed", "table4_max_abs_error_pct"] == pytest.approx(off)
    assert s.loc["perturbed", "table4_mean_abs_error_pct"] == pytest.approx(off / 12)
    assert s.loc["perturbed", "table4_cells"] == 12
    # Table 5: LU-SHC (+T) goes from (45, 20, 35) % to (0, 0, 100) % against the
    # paper's (45, 20, 34): the 15-cell mean error grows by (45 + 20 + 66 − 1) / 15
    gain = (
        s.loc["perturbed", "table5_category_mae_pp"]
        - s.loc["paper", "table5_category_mae_pp"]
    )
    assert gain == pytest.approx(130 / 15)
    assert (s["table5_category_cells"] == 15).all()
    # BCa intervals: a has the paper's, b moved serpenoid's velocity interval away
    assert (s.loc["paper", "ci_overlaps"], s.loc["paper", "ci_compared"]) == (10, 10)
    assert (s.loc["perturbed", "ci_overlaps"], s.loc["perturbed", "ci_compared"]) == (
        9,
        10,
    )


def test_reference_reading_can_be_named(readings):
    s = summary(readings, reference="perturbed").set_index("reading")
    assert s.loc["perturbed", "flips_vs_reference"] == 0
    assert s.loc["paper", "holds_vs_reference"] == (
        s.loc["paper", "holds"] - s.loc["perturbed", "holds"]
    )
    assert s.loc["paper", "flips_vs_reference"] > 0
    with pytest.raises(SensitivityError, match="reference"):
        summary(readings, reference="nope")


def test_write_sensitivity_files(trees, readings, tmp_path):
    paths = write_sensitivity(readings, tmp_path / "out")
    assert {p.name for p in (tmp_path / "out").iterdir()} == {
        "claims.csv", "summary.csv", "summary.md", "heatmap.png", "heatmap.pdf"}  # fmt: skip
    claims = pd.read_csv(paths["claims"], keep_default_na=False)
    assert set(claims["verdict"]) <= {"holds", "fails", "n/a"}
    md = paths["markdown"].read_text()
    n_flips = int(
        summary(readings).set_index("reading").loc["perturbed", "flips_vs_reference"]
    )
    assert f"## Claims whose verdict depends on the reading ({n_flips})" in md
    line = next(x for x in md.splitlines() if x.startswith("| `t4.v_avg.serpenoid`"))
    assert "| holds (0.284) | **fails** (0.2) |" in line
    assert "| `perturbed` |" in md and "9 of 10" in md
    # deterministic files: a second run writes the same bytes
    again = write_sensitivity(readings, tmp_path / "again")
    for key in ("claims", "summary", "markdown", "heatmap", "heatmap_pdf"):
        assert paths[key].read_bytes() == again[key].read_bytes(), key


def test_claim_missing_from_one_scorecard_is_absent(trees, tmp_path):
    a, b = trees
    c = tmp_path / "c"
    c.mkdir()
    card = pd.read_csv(b / "fidelity.csv", dtype=str, keep_default_na=False)
    card[card["id"] != "disc.wander"].to_csv(c / "fidelity.csv", index=False)
    claims = claims_matrix(parse_readings([f"a={a}", f"c={c}"]))
    hit = claims[(claims["id"] == "disc.wander") & (claims["reading"] == "c")]
    assert hit["verdict"].tolist() == [ABSENT]
    s = summary(parse_readings([f"a={a}", f"c={c}"])).set_index("reading")
    assert s.loc["c", "claims"] == len(CLAIMS) - 1
    assert np.isnan(s.loc["c", "table4_mean_abs_error_pct"])  # no tables/ in c


def test_real_quick_reference_tree():
    """The committed quick-run reference as one reading: counts from its own files."""
    (r,) = parse_readings([f"quick={REFERENCE}"])
    s = summary([r]).iloc[0]
    card = pd.read_csv(REFERENCE / "fidelity.csv")
    assert s["holds"] == (card["verdict"] == "holds").sum()
    t5 = pd.read_csv(REFERENCE / "tables" / "table5.csv")
    errors = [
        abs(row[f"{c}_pct"] - row[f"{c}_pct_paper"])
        for _, row in t5.iterrows()
        for c in ("continual", "intermittent", "ceased")
    ]
    assert s["table5_category_mae_pp"] == pytest.approx(sum(errors) / len(errors))
    hits = sum(
        row[lo] <= row[f"{hi}_paper"] and row[f"{lo}_paper"] <= row[hi]
        for _, row in t5.iterrows()
        for lo, hi in (("cot_lower", "cot_upper"), ("v_lower", "v_upper"))
    )
    assert ci_overlaps(t5) == (hits, 10)
    assert table5_category_mae(t5)[1] == 15


@pytest.mark.parametrize(
    "specs, message",
    [
        (["nonsense"], "NAME=DIR"),
        (["a=/no/such/dir"], "no scorecard"),
        (["bad name={a}"], "letters"),
        (["x={a}", "x={b}"], "twice"),
    ],
)
def test_parse_readings_rejects(trees, specs, message):
    a, b = trees
    with pytest.raises(SensitivityError, match=message):
        parse_readings([s.format(a=a, b=b) for s in specs])


def test_cli(trees, tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(cli, "COMMANDS", ("sensitivity",))
    a, b = trees
    out = tmp_path / "sens"
    code = cli.main(["sensitivity", "--readings", f"paper={a}", f"perturbed={b}",
                     "--out", str(out)])  # fmt: skip
    assert code == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["readings"] == ["paper", "perturbed"]
    assert printed["holds"]["paper"] == (_verdicts(a) == "holds").sum()
    assert (out / "heatmap.png").is_file() and (out / "heatmap.pdf").is_file()
    code = cli.main(["sensitivity", "--readings", f"paper={a}", "--reference", "x",
                     "--out", str(out)])  # fmt: skip
    assert code == 2 and "--reference" in capsys.readouterr().err
    code = cli.main(
        ["sensitivity", "--readings", f"none={tmp_path}", "--out", str(out)]
    )
    assert code == 2 and "no scorecard" in capsys.readouterr().err


def test_summary_counts_the_verdicts_over_draws(tmp_path):
    """A tree whose scorecard was judged over draws gets its consistent and
    inconsistent counts; one without (an older tree) counts none."""
    root = _write_tree_with_draws(tmp_path / "d")
    card = pd.read_csv(root / "fidelity.csv", keep_default_na=False)
    n = card["sampling_verdict"].value_counts()
    plain = _tree(tmp_path / "p", perturb=True)
    s = summary(parse_readings([f"drawn={root}", f"plain={plain}"]))
    row = s.set_index("reading").loc["drawn"]
    assert row["consistent"] == n.get("consistent", 0) > 0
    assert row["inconsistent"] == n.get("inconsistent", 0)
    assert row["holds"] + row["fails"] + row["n_a"] == len(CLAIMS)
    assert row["holds"] + row["consistent"] + row["inconsistent"] + row["n_a"] == len(
        CLAIMS
    )
    assert s.set_index("reading").loc["plain", "consistent"] == 0


def _write_tree_with_draws(root: Path) -> Path:
    """The perturbed tree, its failing claims that read the draw judged over two
    draws in which each such claim's value equals the paper's (so: consistent)."""
    from shcsnake.replicates import CLAIM_COLUMNS, judge

    _tree(root, perturb=True)
    card = scorecard(Inputs(root))
    rows = []
    for claim, r in zip(CLAIMS, card.itertuples(index=False), strict=True):
        paper = claim.paper if isinstance(claim.paper, int | float) else np.nan
        for draw, shift in ((0, -1e-3), (1, 1e-3)):
            k, n = (r.count_k, r.count_n) if np.isfinite(r.count_k) else (0, 0)
            rows.append({"id": r.id, "draw": draw, "seed": draw, "ours": "",
                         "value": paper + shift * abs(paper or 1), "statistic": np.nan,
                         "count_k": k, "count_n": n, "verdict": "holds",
                         "reads_draw": r.reads_draw})  # fmt: skip
    draws = pd.DataFrame(rows, columns=list(CLAIM_COLUMNS))
    write_scorecard(judge(card, draws, study=STUDY), root / "fidelity.md", draws=2)
    return root


def test_velocity_z_of_the_committed_full_run():
    """The z column of the summary, worked by hand from reports/full's draws for one
    controller, and present for every uneven controller."""
    from pathlib import Path

    from shcsnake.sensitivity import Reading, velocity_z

    full = Path(__file__).resolve().parents[1] / "reports" / "full"
    spread = pd.read_csv(full / "replicates" / "table5_spread.csv")
    z = velocity_z(spread)
    s = spread.set_index(["controller", "column"])
    lo, hi = s.loc[("shc_lu", "v_lower")], s.loc[("shc_lu", "v_upper")]
    se = (hi["paper"] - lo["paper"]) / 2 / 1.96
    by_hand = ((lo["mean"] + hi["mean"]) / 2 - (lo["paper"] + hi["paper"]) / 2) / se
    assert z["shc_lu"] == pytest.approx(by_hand, rel=1e-12)
    assert (
        z["shc_lu"] < 0
    )  # our channels are slower than the paper's (docs/fidelity.md)
    row = summary([Reading("full", full)]).iloc[0]
    assert {f"v_z.{c}" for c in spread["controller"].unique()} <= set(row.index)
    assert row["v_z.shc_lu"] == pytest.approx(by_hand)
    assert velocity_z(None) == {}
