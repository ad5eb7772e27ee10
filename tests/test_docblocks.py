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
