"""The docs' generated numbers (shcsnake.docblocks, ``shcsnake docs``)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pandas as pd
import pytest

from shcsnake.docblocks import (
    BLOCKS,
    DOCS,
    SUMMARY_FILES,
    render,
    stale_blocks,
    straight_summary,
    write_blocks,
)

REPO = Path(__file__).resolve().parents[1]
SUMMARY = REPO / "reports" / "full"


def test_the_committed_docs_are_what_the_committed_summary_gives():
    """CI's `shcsnake docs --check`: a block edited by hand, or a summary refreshed
    without rewriting the blocks, fails here."""
    for rel in SUMMARY_FILES:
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


def _git_repo(tmp_path):
    import subprocess

    repo = tmp_path / "repo"
    for rel, text in {
        "src/shcsnake/sim.py": "x = 1\n",
        "config/config.yaml": "seed: 1\n",
        "docs/fidelity.md": "# doc\n",
        "tests/test_x.py": "def test(): pass\n",
    }.items():
        (repo / rel).parent.mkdir(parents=True, exist_ok=True)
        (repo / rel).write_text(text)
    subprocess.run(["git", "init", "-q"], cwd=repo, check=True)
    subprocess.run(["git", "add", "."], cwd=repo, check=True)
    return repo


def test_code_fingerprint_moves_with_the_code_only(tmp_path):
    """The fingerprint that lets CI skip the full rerun: a change of the package or the
    default config moves it; docs and tests do not; the summary records it."""
    from shcsnake.docblocks import (
        code_fingerprint,
        fingerprint_matches,
        write_fingerprint,
    )

    repo = _git_repo(tmp_path)
    summary = tmp_path / "summary"
    summary.mkdir()
    assert not fingerprint_matches(repo, summary)  # none recorded
    fp = write_fingerprint(repo, summary)
    assert len(fp) == 64 and fingerprint_matches(repo, summary)
    (repo / "docs/fidelity.md").write_text("# edited\n")
    (repo / "tests/test_x.py").write_text("# edited\n")
    assert code_fingerprint(repo) == fp
    (repo / "config/config.yaml").write_text("seed: 2\n")
    assert code_fingerprint(repo) != fp
    assert not fingerprint_matches(repo, summary)
    (repo / "config/config.yaml").write_text("seed: 1\n")
    (repo / "src/shcsnake/sim.py").write_text("x = 2\n")
    assert code_fingerprint(repo) != fp
    (repo / "src/shcsnake/sim.py").write_text("x = 1\n")
    assert fingerprint_matches(repo, summary)


def test_docs_fingerprint_option_reports_a_changed_code(tmp_path, capsys):
    import argparse

    from shcsnake.cli import docs

    parser = argparse.ArgumentParser()
    docs.register(parser.add_subparsers())
    args = parser.parse_args(["docs", "--fingerprint", "--summary", str(tmp_path)])
    assert args.func(args) == 1  # an empty summary records no fingerprint
    assert "the code changed since" in capsys.readouterr().out
