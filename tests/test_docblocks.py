"""The docs' generated numbers (shcsnake_dev.docblocks, ``shcsnake docs``)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pandas as pd
import pytest

from shcsnake_dev.docblocks import (
    BLOCKS,
    DOCS,
    render,
    stale_blocks,
    straight_summary,
    write_blocks,
)
from shcsnake_dev.summaries import SUMMARIES

REPO = Path(__file__).resolve().parents[1]
SUMMARY = REPO / "reports" / "full"


def test_the_committed_docs_are_what_the_committed_summary_gives():
    """CI's `shcsnake docs --check`: a block edited by hand, or a summary refreshed
    without rewriting the blocks, fails here."""
    for rel in SUMMARIES["full"].files:
        assert (SUMMARY / rel).is_file(), rel
    assert stale_blocks([REPO / f for f in DOCS], SUMMARY) == []
    used = set()
    for f in DOCS:
        text = (REPO / f).read_text()
        used |= {name for name in BLOCKS if f"<!-- generated: {name} -->" in text}
    assert used == set(BLOCKS)  # every block is used somewhere


def test_a_stale_block_is_found_and_rewritten(tmp_path):
    doc = tmp_path / "README.md"
    shutil.copyfile(REPO / "README.md", doc)
    text = doc.read_text()
    assert "<!-- generated: summary -->" in text
    body = render("summary", SUMMARY)
    doc.write_text(text.replace(body, body.replace("holds", "hold", 1)))
    assert stale_blocks([doc], SUMMARY) == [(doc, "summary")]
    assert write_blocks([doc], SUMMARY) == [doc]
    assert doc.read_text() == text
    assert write_blocks([doc], SUMMARY) == []  # idempotent


def test_summary_block_counts_the_scorecard(tmp_path):
    card = pd.read_csv(SUMMARY / "fidelity.csv", keep_default_na=False)
    n = card["sampling_verdict"].value_counts()
    text = render("summary", SUMMARY)
    assert f"{n.get('holds', 0)} holds, {n.get('consistent', 0)} consistent" in text
    assert f"of {len(card)} claims" in text
    with pytest.raises(KeyError):
        render("nope", SUMMARY)


def test_straight_summary_by_hand():
    rows = []
    for w, v in ((0.25, -0.01), (0.30, 0.02), (0.35, 0.095), (0.40, 0.1)):
        rows.append({"experiment": "straight", "controller": "serpenoid", "width": w,
                     "status": "ok", "v_avg": v, "contact_fraction": 1 - w})  # fmt: skip
    s = straight_summary(pd.DataFrame(rows)).iloc[0]
    assert s["first_forward_width"] == 0.30 and s["v_at_030"] == 0.02
    assert s["width_95pct_max_v"] == 0.35  # 0.095 >= 0.95 * 0.1
    assert s["widest"] == 0.40 and s["contact_at_widest"] == pytest.approx(0.6)


def test_levels_block_by_hand(tmp_path):
    """Three points: `base` at the paper's midpoints ×(0.5, 0.5), `p000` at ×(2, 1)
    (both levels reached), `p001` at ×(1, 0.25); the counts, r and the nearest point
    follow by hand (|ln 2| + 0 < 0 + |ln 4|; two points: r = +1), and an effect within
    the noise floor gets no arrow."""
    from shcsnake.screening.analysis import _paper_midpoints

    mid = _paper_midpoints()
    screening = tmp_path / "screening"
    screening.mkdir()
    scale = {"base": (0.5, 0.5), "p000": (2.0, 1.0), "p001": (1.0, 0.25)}
    rows = [{"point": p, "controller": c, "v_mean": sv * v, "v_se": 0.0,
             "cot_mean": sc * cot, "cot_se": 0.0}
            for p, (sv, sc) in scale.items() for c, (v, cot) in mid.items()]  # fmt: skip
    pd.DataFrame(rows).to_csv(screening / "points.csv", index=False)
    pd.DataFrame({"point": list(scale), "uneven.sigma": [0.03, 0.04, 0.02],
                  "contact.force_factor": ["spacing", "0.01", "spacing"]}).to_csv(
        screening / "design.csv", index=False)  # fmt: skip
    pd.DataFrame({"quantity": ["level.v_ratio", "level.cot_ratio"] * 2,
                  "parameter": ["uneven.sigma"] * 2 + ["contact.force_factor"] * 2,
                  "mu": [1.0, -0.5, 0.01, 0.2], "mu_star": [1.0, 0.5, 0.01, 0.2],
                  "noise_ee": [0.1] * 4}).to_csv(
        screening / "morris.csv", index=False)  # fmt: skip
    text = render("levels", tmp_path / "full")
    assert "Over the screening's 2 points" in text
    assert "velocity level 0.5, COT level 0.5" in text
    assert (
        "reached at **2 of 2** points, its COT level (cot_ratio ≥ 1) at **1 of 2**"
        in text
    )
    assert "both at once at **1 of 2**" in text
    assert "v_ratio and cot_ratio is +1.00" in text
    assert "| `uneven.sigma` | 0.02 – 0.04 | +1 | -0.5 | v ↑ / COT ↓ |" in text
    assert (
        "| `contact.force_factor` | `0.01`, `spacing` | +0.01 | +0.2 | · / COT ↑ |"
        in text
    )
    assert text.index("`uneven.sigma` |") < text.index("`contact.force_factor` |")
    assert "(v ↑ / COT ↑): none;" in text
    assert "(· / COT ↑): `contact.force_factor`;" in text
    assert "COT ↓ or v ↓ / COT ↑): 1 of 2 parameters." in text
    table = [ln for ln in text.splitlines() if ln.startswith("| `") and "±" in ln]
    assert table[0].startswith("| `base` | 0.5 ± 0 | 0.5 ± 0 | 0.03 | spacing |")
    assert table[1].startswith("| `p000` | 2 ± 0 | 1 ± 0 | 0.04 | 0.01 |")
    assert table[2].startswith("| `p001` | 1 ± 0 | 0.25 ± 0 | 0.02 | spacing |")


def test_sensitivity_block_by_hand(tmp_path):
    """Two readings beside the default: the table's rows and the sentence under it
    (mean z over the two controllers: default -5, `a` +3, `b` -8; the most holds or
    consistent: `a`, 90 + 10)."""
    d = tmp_path / "sensitivity"
    d.mkdir()
    rows = [("default", 80, 5, 15, -4.0, -6.0, 9.0), ("a", 90, 10, 0, 2.0, 4.0, 30.0),
            ("b", 70, 5, 25, -7.0, -9.0, 8.0)]  # fmt: skip
    pd.DataFrame(
        [
            {
                "reading": r,
                "holds": h,
                "consistent": c,
                "inconsistent": i,
                "claims": 100,
                "table4_mean_abs_error_pct": 1.0,
                "table4_max_abs_error_pct": 2.0,
                "table5_category_mae_pp": mae,
                "v_z.serpenoid": z1,
                "v_z.shc_lu": z2,
            }
            for r, h, c, i, z1, z2, mae in rows
        ]  # fmt: skip
    ).to_csv(d / "summary.csv", index=False)
    text = render("sensitivity", tmp_path / "full")
    assert "| `a` | 90 | 10 | 0 | 100 of 100 | 1 (2) | 30 | +2.0 | +4.0 |" in text
    assert "`default` -5.0; highest under `a` (+3.0), lowest under `b` (-8.0)" in text
    assert "under `a`: 100 of 100 (Table 5 category MAE 30 pp)." in text
