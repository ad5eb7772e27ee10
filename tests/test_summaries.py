"""The committed summaries' fingerprints (shcsnake_dev.summaries, issue 28 §2).

Each way the full-run shortcut used to be fooled is refused here, or fails the check
CI uses to decide whether to rerun the full reproduction (``shcsnake docs
--fingerprint``): ``docs --update`` of a quick run, a results tree whose scorecard was
falsified, a hand edit of a committed summary, an edited checkout run with a venv
installed from another checkout.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from shcsnake.aggregate import make_provenance, write_runs
from shcsnake.config import config_hash, load_config
from shcsnake_dev import summaries
from shcsnake_dev.summaries import SUMMARIES, Summary

REPO = Path(__file__).resolve().parents[1]
QUICK_RUN = os.environ.get("SHCSNAKE_QUICK_RUN")


def _git(repo: Path, *args: str) -> str:
    return subprocess.run(
        ["git", *args], cwd=repo, capture_output=True, text=True, check=True
    ).stdout


def _toy_repo(tmp_path: Path) -> Path:
    """A tiny checkout with the packaged default config and one summary."""
    repo = tmp_path / "repo"
    for rel, text in {
        "src/shcsnake/sim.py": "x = 1\n",
        "docs/fidelity.md": "# doc\n",
        "tests/test_x.py": "def test(): pass\n",
        "reports/toy/table.csv": "a,b\n1,2\n",
    }.items():
        (repo / rel).parent.mkdir(parents=True, exist_ok=True)
        (repo / rel).write_text(text)
    (repo / "config").mkdir()
    shutil.copyfile(REPO / "config" / "config.yaml", repo / "config" / "config.yaml")
    _git(repo, "init", "-q")
    _git(repo, "-c", "user.name=t", "-c", "user.email=t@t", "add", ".")
    _git(repo, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "init")
    return repo


TOY = Summary("toy", "reports/toy", ("table.csv",), make="make toy", ci_rerun=True)
#: a study CI does not rerun (the sensitivity, screening and future studies)
STUDY = Summary("toy", "reports/toy", ("table.csv",), make="make toy")


def _results(tmp_path: Path, cfg: dict, commit: str, name="results") -> Path:
    """A results tree whose runs.parquet records ``cfg``'s hash and ``commit``."""
    res = tmp_path / name
    res.mkdir()
    df = pd.DataFrame({"v_avg": [0.1], "config_hash": [config_hash(cfg)]})
    prov = {**make_provenance(df, cfg), "git_commit": commit}
    write_runs(df, res / "runs.parquet", prov)
    (res / "table.csv").write_text("a,b\n1,2\n")
    return res


def _record(repo: Path, summary: Summary = TOY) -> None:
    head = _git(repo, "rev-parse", "HEAD").strip()
    prov = {
        "commit": head,
        "config": summaries.default_config_hash(repo),
        "scale": "full",
    }
    summaries.write_fingerprint(repo, summary, prov, None)


def test_a_fresh_record_is_current_and_the_code_moves_it(tmp_path):
    repo = _toy_repo(tmp_path)
    assert summaries.problems(repo, TOY) == ["reports/toy has no FINGERPRINT: make toy"]
    _record(repo)
    assert summaries.problems(repo, TOY) == []
    (repo / "docs/fidelity.md").write_text("# edited\n")  # docs and tests: no change
    (repo / "tests/test_x.py").write_text("# edited\n")
    assert summaries.problems(repo, TOY) == []
    (repo / "src/shcsnake/sim.py").write_text("x = 2\n")
    assert any("the code changed" in p for p in summaries.problems(repo, TOY))


def test_a_hand_edit_of_a_summary_is_caught(tmp_path):
    repo = _toy_repo(tmp_path)
    _record(repo)
    (repo / "reports/toy/table.csv").write_text("a,b\n1,3\n")
    found = summaries.problems(repo, TOY)
    assert any("edited after its run" in p for p in found)
    assert any(p.startswith("unverified:") for p in found)


def test_a_summary_committed_after_its_run_is_unverified_until_reproduced(tmp_path):
    """CI reruns the full reproduction when the commit range changed reports/full:
    after an update the summary's files differ from its run's commit."""
    repo = _toy_repo(tmp_path)
    _record(repo)  # the run was made at the first commit ...
    (repo / "reports/toy/table.csv").write_text("a,b\n1,9\n")  # ... new bytes
    _record(repo)  # FINGERPRINT records them: current, but made at the old commit
    (found,) = summaries.problems(repo, TOY)
    assert found.startswith("unverified:")
    _git(repo, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qam", "upd")
    _record(repo)  # a run at a commit that holds the bytes reproduces them
    assert summaries.problems(repo, TOY) == []


def test_a_study_ci_does_not_rerun_is_bound_by_its_fingerprint_alone(tmp_path):
    """The same history for a summary CI never reruns: committed after its run it is
    current (no second run could ever verify it), but an edit still shows."""
    repo = _toy_repo(tmp_path)
    _record(repo, STUDY)
    (repo / "reports/toy/table.csv").write_text("a,b\n1,9\n")
    _record(repo, STUDY)
    assert summaries.problems(repo, STUDY) == []
    (repo / "reports/toy/table.csv").write_text("a,b\n1,8\n")
    (found,) = summaries.problems(repo, STUDY)
    assert "edited after its run" in found


def test_a_foreign_commit_does_not_bind(tmp_path):
    repo = _toy_repo(tmp_path)
    prov = {"commit": "0" * 40, "config": summaries.default_config_hash(repo),
            "scale": "full"}  # fmt: skip
    summaries.write_fingerprint(repo, TOY, prov, None)
    assert any("does not hold" in p for p in summaries.problems(repo, TOY))


def test_update_refuses_a_quick_run(tmp_path):
    repo = _toy_repo(tmp_path)
    head = _git(repo, "rev-parse", "HEAD").strip()
    quick = load_config(REPO / "config" / "quick.yaml")
    res = _results(tmp_path, quick, head)
    with pytest.raises(ValueError, match="not a full-scale run of this checkout"):
        summaries.update(repo, res, TOY)
    assert (repo / "reports/toy/table.csv").read_text() == "a,b\n1,2\n"  # untouched


def test_update_refuses_another_commit_and_a_dirty_checkout(tmp_path):
    repo = _toy_repo(tmp_path)
    full = load_config(repo / "config" / "config.yaml")
    head = _git(repo, "rev-parse", "HEAD").strip()
    with pytest.raises(ValueError, match="was made at commit"):
        summaries.update(repo, _results(tmp_path, full, "f" * 40, "a"), TOY)
    (repo / "src/shcsnake/sim.py").write_text("x = 3\n")
    with pytest.raises(ValueError, match="uncommitted changes"):
        summaries.update(repo, _results(tmp_path, full, head, "b"), TOY)
    (repo / "src/shcsnake/sim.py").write_text("x = 1\n")
    summaries.update(repo, _results(tmp_path, full, head, "c"), TOY)
    assert summaries.problems(repo, TOY) == []


def test_docs_update_of_a_quick_run_is_one_line_exit_2(tmp_path):
    repo = _toy_repo(tmp_path)
    head = _git(repo, "rev-parse", "HEAD").strip()
    res = _results(tmp_path, load_config(REPO / "config" / "quick.yaml"), head)
    done = subprocess.run(
        [sys.executable, "-m", "shcsnake", "docs", "--update", str(res)],
        cwd=repo,
        capture_output=True,
        text=True,
    )
    assert done.returncode == 2
    assert "not a full-scale run" in done.stderr and done.stderr.count("\n") == 1


def test_an_edited_checkout_with_a_foreign_venv_is_not_current(tmp_path):
    """`shcsnake docs --fingerprint` answers for the working directory's checkout:
    this interpreter's package is installed from another checkout (REPO)."""
    clone = tmp_path / "clone"
    subprocess.run(
        ["git", "clone", "-q", "--shared", str(REPO), str(clone)], check=True
    )
    sim = clone / "src" / "shcsnake" / "sim.py"
    sim.write_text(sim.read_text() + "\n# edited\n")
    done = subprocess.run(
        [sys.executable, "-m", "shcsnake", "docs", "--fingerprint"],
        cwd=clone,
        capture_output=True,
        text=True,
    )
    assert done.returncode == 1
    assert "the code changed since reports/full was made" in done.stdout


def test_a_hand_edit_of_reports_full_fails_the_fingerprint(tmp_path):
    clone = tmp_path / "clone"
    subprocess.run(
        ["git", "clone", "-q", "--shared", str(REPO), str(clone)], check=True
    )
    t4 = clone / "reports" / "full" / "tables" / "table4.csv"
    t4.write_text(t4.read_text().replace("0.", "0.9", 1))
    done = subprocess.run(
        [sys.executable, "-m", "shcsnake", "docs", "--fingerprint"],
        cwd=clone,
        capture_output=True,
        text=True,
    )
    assert done.returncode == 1
    assert "reports/full's files were edited after its run" in done.stdout


def test_the_committed_summaries_are_current():
    """`shcsnake docs --check`: a summary whose code changed since, or whose files
    were edited, fails (the full one may only be awaiting CI's rerun)."""
    for s in SUMMARIES.values():
        found = summaries.problems(REPO, s)
        found = [p for p in found if not (s.ci_rerun and p.startswith("unverified:"))]
        assert found == [], s.name


@pytest.mark.slow
@pytest.mark.skipif(not QUICK_RUN, reason="needs SHCSNAKE_QUICK_RUN (CI's quick run)")
def test_a_falsified_scorecard_is_refused(tmp_path):
    """A results tree whose fidelity.csv is not what the scorecard gives for its own
    inputs (a falsified `ours`) is refused by the update's check."""
    res = tmp_path / "results"
    shutil.copytree(Path(QUICK_RUN) / "results", res)
    quick = REPO / "config" / "quick.yaml"
    summaries._check_scorecard(REPO, res, quick)  # the real one passes
    card = res / "fidelity.csv"
    lines = card.read_text().splitlines(keepends=True)
    head, row = lines[0].split(","), lines[1].split(",")
    row[head.index("ours")] = "0.123"
    card.write_text("".join([lines[0], ",".join(row), *lines[2:]]))
    with pytest.raises(ValueError, match="is not what the scorecard gives"):
        summaries._check_scorecard(REPO, res, quick)
