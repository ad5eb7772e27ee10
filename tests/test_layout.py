"""The output contract (shcsnake.layout, issue 30 §1): every rule of the workflow writes
exactly the files, log and benchmark record its row of ``layout.stage_table`` gives,
and no rule file spells a results path.

The rules are measured, not read: one dry run of every target (the default, the bends
experiment, the sensitivity study with its readings' modules, the screening, the
videos) lists each job's outputs, log, benchmark and wildcards, and each is compared
with the table's templates filled with the job's wildcards.
"""

from __future__ import annotations

import ast
import os
import re
import string
import subprocess
import sys
from pathlib import Path

import pytest

from shcsnake import layout

REPO = Path(__file__).resolve().parents[1]
QUICK = REPO / "config" / "quick.yaml"
TARGETS = ("all", "bends", "sensitivity", "screening", "videos")


def _jobs(text: str) -> list[dict]:
    """Every job of a dry run: rule, output, log, benchmark, wildcards."""
    jobs: list[dict] = []
    for line in text.splitlines():
        m = re.match(r"^\s*(?:local)?rule (\S+):$", line)
        if m:
            jobs.append({"rule": m.group(1), "wildcards": {}})
            continue
        m = re.match(r"^\s+(output|log|benchmark|wildcards): (.*)$", line)
        if m and jobs:
            key, value = m.groups()
            if key == "wildcards":
                pairs = (p.split("=", 1) for p in value.split(", "))
                jobs[-1]["wildcards"] = dict(pairs)
            else:
                jobs[-1][key] = sorted(v.strip() for v in value.split(", "))
    return jobs


@pytest.fixture(scope="module")
def jobs(tmp_path_factory) -> list[dict]:
    work = tmp_path_factory.mktemp("layout")
    env = {k: v for k, v in os.environ.items() if k != "SNAKEMAKE_PROFILE"}
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    cmd = [sys.executable, "-m", "snakemake", "-n", "--cores", "2", *TARGETS]
    cmd += ["-s", str(REPO / "Snakefile"), "--directory", str(work)]
    cmd += ["--configfile", str(QUICK)]
    res = subprocess.run(
        cmd, cwd=REPO, env=env, capture_output=True, text=True, timeout=600
    )
    assert res.returncode == 0, res.stderr[-2000:]
    return _jobs(res.stdout)


def _tree(rule: str) -> tuple[str, str, str]:
    """(the rule's name in the layout, its results tree, its logs tree): a reading's
    module has its own (results/readings/<name>/)."""
    reading, sep, name = rule.rpartition("__")
    if not sep:
        return rule, layout.ROOT, "logs"
    return name, f"{layout.ROOT}/readings/{reading}", f"logs/readings/{reading}"


def _expected(template: str, wildcards: dict[str, str]) -> re.Pattern[str]:
    """``template`` with the job's wildcards; a field the job has none of (the config
    hash, the video format) as any value."""
    out = ""
    for literal, field, _, _ in string.Formatter().parse(template):
        out += re.escape(literal)
        if field is not None:
            out += re.escape(wildcards[field]) if field in wildcards else r"[^/]+"
    return re.compile(out)


def _check(job: dict, stages: dict) -> list[str]:
    name, tree, logs = _tree(job["rule"])
    stage = stages.get(name)
    if stage is None:  # a target rule: no outputs of its own
        return [] if "output" not in job else [f"{job['rule']}: not in the layout"]
    root = tree if stage.in_tree else "."
    wanted = [
        _expected(os.path.normpath(f"{root}/{t}"), job["wildcards"])
        for t in stage.outputs.values()
    ]
    problems = []
    outs = job.get("output", [])
    if len(outs) != len(wanted) or not all(
        any(w.fullmatch(o) for o in outs) for w in wanted
    ):
        problems.append(f"{job['rule']}: outputs {outs}")
    log = _expected(f"{logs}/{stage.log}", job["wildcards"])
    if not (len(job.get("log", [])) == 1 and log.fullmatch(job["log"][0])):
        problems.append(f"{job['rule']}: log {job.get('log')}")
    bench, got = stage.benchmark_path, job.get("benchmark")
    if (bench is None) != (got is None) or (
        bench and not _expected(f"{logs}/{bench}", job["wildcards"]).fullmatch(got[0])
    ):
        problems.append(f"{job['rule']}: benchmark {got}")
    return problems


class TestEveryRuleWritesWhatTheLayoutSays:
    def test_every_job_of_every_target(self, jobs):
        from shcsnake.figures.registry import FIGURES

        stages = layout.stage_table(figures=FIGURES)
        problems = [p for job in jobs for p in _check(job, stages)]
        assert problems == []
        # every row of the table is some job's: the table describes the workflow
        ran = {_tree(j["rule"])[0] for j in jobs}
        assert set(stages) - ran == set()

    def test_the_check_sees_a_wrong_path(self, jobs):
        from shcsnake.figures.registry import FIGURES

        stages = layout.stage_table(figures=FIGURES)
        stages["aggregate_runs"] = layout.Stage({"runs": "all.parquet"}, "x.log")
        problems = [p for job in jobs for p in _check(job, stages)]
        assert any(p.startswith("aggregate_runs: outputs") for p in problems)

    def test_one_rule_per_sharded_channel_experiment(self, jobs):
        rules = {j["rule"] for j in jobs}
        assert {"simulate_uneven_shard", "simulate_bends_shard"} <= rules
        assert {"generate_channels", "generate_bends_channels"} <= rules
        # one definition, emitted per experiment (workflow/rules/experiments.smk)
        rules_text = [p.read_text() for p in (REPO / "workflow").rglob("*.smk")]
        assert sum(t.count("--shard {wildcards.shard}") for t in rules_text) == 1


#: What a results path looks like in a rule file: a file name with a results suffix,
#: or a path built on the results tree.
_LITERAL = re.compile(r"""["'][^"'\n]*\.(parquet|csv|json|md|png|pdf|tex|txt)["']|"""
                      r"""\{RESULTS\}/(?!\{)""")  # fmt: skip


def test_no_rule_file_spells_a_results_path():
    files = [REPO / "Snakefile", *sorted((REPO / "workflow").rglob("*.smk"))]
    hits = []
    for path in files:
        for n, line in enumerate(path.read_text().splitlines(), 1):
            code = line.split("#", 1)[0]
            if _LITERAL.search(code) and not code.lstrip().startswith(('"""', "``")):
                hits.append(f"{path.relative_to(REPO)}:{n}: {line.strip()}")
    assert hits == []


# ------------------------------------------- no result-file literal outside layout.py

SRC = REPO / "src" / "shcsnake"
#: A result file's suffixes (and the tree's root): what the package may spell only in
#: ``layout.py``.
_RESULT_SUFFIXES = (".csv", ".parquet", ".json", ".md", ".png", ".pdf", ".txt",
                    ".yaml", ".tex")  # fmt: skip
#: A string that is a format alone (``.csv``) or every file of one (``*.parquet``)
#: names no file: ``path.suffix != ".png"``, ``with_suffix(".pdf")``, a glob. Inside an
#: f-string the same text is the end of a file name (``f"{name}.csv"``) and counts.
_FORMAT = re.compile(r"\*?\.[a-z]+")
#: Strings that end like a result file but are none, by (file, string), each with why.
_NOT_RESULTS = {
    ("config.py", "config.yaml"): "the packaged default config (package data)",
    ("config.py", "config.schema.yaml"): "the packaged config schema (package data)",
    ("scorecard.py", "data/claims.yaml"): "the packaged claims (package data)",
    ("scorecard.py", "claims.yaml"): "the packaged claims' name in an error message",
    ("cli/aggregate.py", "IN.parquet"): "the positional argument's metavar, naming "
    "it in an error message",
    ("cli/stats.py", "RUNS.parquet"): "the positional argument's metavar, naming it "
    "in an error message",
}  # fmt: skip


def _docstrings(tree: ast.AST) -> set[int]:
    """The ids of the module's, classes' and functions' docstring nodes."""
    out = set()
    for node in ast.walk(tree):
        if isinstance(
            node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)
        ):
            body = node.body
            if body and isinstance(body[0], ast.Expr):
                if isinstance(body[0].value, ast.Constant):
                    out.add(id(body[0].value))
    return out


def result_literals(path: Path) -> list[tuple[int, str]]:
    """The string constants of ``path`` that look like a result file or path: ending
    in a result suffix or starting with ``results/``; not in a docstring, not in an
    argparse ``metavar=`` or ``help=`` value (documentation), not a format alone."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    skip = _docstrings(tree)
    in_fstring = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.keyword) and node.arg in ("metavar", "help"):
            skip |= {id(n) for n in ast.walk(node.value)}
        if isinstance(node, ast.JoinedStr):
            in_fstring |= {id(n) for n in node.values}
    hits = []
    for node in ast.walk(tree):
        if not (isinstance(node, ast.Constant) and isinstance(node.value, str)):
            continue
        s = node.value
        if id(node) in skip or (_FORMAT.fullmatch(s) and id(node) not in in_fstring):
            continue
        if s.endswith(_RESULT_SUFFIXES) or s.startswith(f"{layout.ROOT}/"):
            hits.append((node.lineno, s))
    return sorted(hits)


def test_no_result_file_literal_outside_the_layout():
    hits, allowed = [], set()
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).as_posix()
        if rel == "layout.py":
            continue
        for line, s in result_literals(path):
            if (rel, s) in _NOT_RESULTS:
                allowed.add((rel, s))
            else:
                hits.append(f"src/shcsnake/{rel}:{line}: {s!r}")
    assert hits == [], "result paths belong in shcsnake.layout:\n" + "\n".join(hits)
    assert allowed == set(_NOT_RESULTS), "stale allow-list entries"


def test_the_literal_check_sees_a_result_path(tmp_path):
    src = tmp_path / "m.py"
    src.write_text(
        '"""Writes ``out/claims.csv``."""\n'
        "import argparse\n"
        "def f(p: argparse.ArgumentParser, out, name):\n"
        '    """Reads results/runs.parquet."""\n'
        '    p.add_argument("--out", metavar="FILE.md", help="like results/x.md")\n'
        '    if out.suffix != ".csv" or out.match("*.pdf"):\n'
        "        return None\n"
        '    return out / "claims.csv", out / f"{name}.tex", "results/sensitivity"\n'
    )
    assert result_literals(src) == [
        (8, ".tex"),
        (8, "claims.csv"),
        (8, "results/sensitivity"),
    ]
