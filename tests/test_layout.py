"""The output contract (shcsnake.layout, issue 30 §1): every rule of the workflow writes
exactly the files, log and benchmark record its row of ``layout.stage_table`` gives,
and no rule file spells a results path.

The rules are measured, not read: one dry run of every target (the default, the bends
experiment, the sensitivity study with its readings' modules, the screening, the
videos) lists each job's outputs, log, benchmark and wildcards, and each is compared
with the table's templates filled with the job's wildcards.
"""

from __future__ import annotations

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
