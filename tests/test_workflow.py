"""Tests of the Snakemake workflow (Snakefile, workflow/rules/*.smk, config/quick.yaml).

The fast tests build the DAG with dry-runs in a temporary working directory
(``--directory``), so nothing is written under the repository's results/. The tests
marked slow run the quick configuration for real and need the simulator, the
statistics, tables and figures commands: ``pytest -m slow tests/test_workflow.py``.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
SNAKEFILE = REPO / "Snakefile"
FULL = REPO / "config" / "config.yaml"
QUICK = REPO / "config" / "quick.yaml"
BIN = Path(sys.executable).parent

SIMULATION_RULES = {
    "generate_channels",
    "simulate:open_water",
    "learn_weights",
    "simulate:straight",
    "simulate_uneven_shard",
}
FIGURES = [f"fig{n:02d}" for n in range(4, 11)]
FIGURES += ["figS1", "figS2", "figS3", "figR1", "figE1"]


def _env(bin_dir: Path = BIN) -> dict[str, str]:
    """The environment of the snakemake runs: ``shcsnake`` is found in ``bin_dir``."""
    env = dict(os.environ)
    env["PATH"] = f"{bin_dir}{os.pathsep}{env.get('PATH', '')}"
    env.pop("SNAKEMAKE_PROFILE", None)
    return env


def snakemake(
    workdir: Path,
    *args: str,
    configfiles=(QUICK,),
    timeout: float = 600,
    bin_dir: Path = BIN,
) -> subprocess.CompletedProcess:
    """Run snakemake on the repository's Snakefile in ``workdir``; never raises."""
    cmd = [sys.executable, "-m", "snakemake", *args, "-s", str(SNAKEFILE)]
    cmd += ["--directory", str(workdir)]
    if configfiles:
        cmd += ["--configfile", *map(str, configfiles)]
    return subprocess.run(
        cmd,
        cwd=REPO,
        env=_env(bin_dir),
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def job_counts(output: str) -> dict[str, int]:
    """The 'Job stats' table of a snakemake run (first occurrence), with the generic
    rule's jobs counted per experiment (``simulate:open_water``: n, see
    :func:`experiment_jobs`)."""
    lines = output.splitlines()
    try:
        start = lines.index("Job stats:")
    except ValueError:
        return {}
    counts = {}
    for line in lines[start + 3 :]:
        m = re.match(r"^(\w+)\s+(\d+)$", line.strip())
        if not m:
            break
        counts[m.group(1)] = int(m.group(2))
    per_experiment = experiment_jobs(output)
    for rule in [r for r in counts if r.endswith("simulate")]:
        mine = {k: n for k, n in per_experiment.items() if k.split(":")[0] == rule}
        assert sum(mine.values()) == counts.pop(rule), "jobs listed per experiment"
        counts.update(mine)
    return counts


def experiment_jobs(output: str) -> dict[str, int]:
    """Jobs of the generic rule ``simulate`` (of any module) per experiment, from the
    job listing of a run: ``{"simulate:straight": 5, ...}``."""
    counts: dict[str, int] = {}
    rule = None
    for line in output.splitlines():
        m = re.match(r"^(?:local)?rule (\S+):$", line)
        if m:
            rule = m.group(1)
            continue
        m = re.match(r"^\s+wildcards: experiment=(\w+)", line)
        if m and rule is not None and rule.endswith("simulate"):
            key = f"{rule}:{m.group(1)}"
            counts[key] = counts.get(key, 0) + 1
            rule = None
    return counts


def shell_commands(output: str) -> list[str]:
    """The shell commands a ``snakemake -n -p`` run prints."""
    marker = "Shell command: "
    cmds = [
        ln.split(marker, 1)[1].strip() for ln in output.splitlines() if marker in ln
    ]
    return [c for c in cmds if c != "None"]


def _keys(node, prefix=""):
    if isinstance(node, dict):
        out = set()
        for k, v in node.items():
            out |= {f"{prefix}{k}"} | _keys(v, f"{prefix}{k}.")
        return out
    return set()


# ---------------------------------------------------------------- fast tests


@pytest.fixture(scope="module")
def quick_dry_run(tmp_path_factory) -> subprocess.CompletedProcess:
    """``snakemake -n -p --cores 2`` of the quick config, in an empty directory."""
    res = snakemake(tmp_path_factory.mktemp("dry"), "-n", "-p", "--cores", "2")
    assert res.returncode == 0, res.stderr
    return res


class TestDag:
    def test_dry_run_full_config_builds_dag(self, tmp_path):
        res = snakemake(tmp_path, "-n", "--cores", "1", configfiles=(FULL,))
        assert res.returncode == 0, res.stderr + res.stdout
        counts = job_counts(res.stdout + res.stderr)
        cfg = yaml.safe_load(FULL.read_text())
        n_uneven = len(cfg["uneven"]["controllers"]) * cfg["uneven"]["shards"]
        assert counts["simulate_uneven_shard"] == n_uneven
        assert counts["merge_uneven_shards"] == len(cfg["uneven"]["controllers"])
        assert counts["simulate:open_water"] == len(cfg["open_water"]["controllers"])
        assert counts["simulate:straight"] == len(cfg["straight"]["controllers"])
        for rule in ("generate_channels", "learn_weights", "aggregate_runs"):
            assert counts[rule] == 1
        assert counts["compute_stats"] == 2
        assert counts["make_tables"] == 1
        assert counts["make_energy_table"] == 1
        # replicated channel draws: draw 0 is the study's; the others, one job each
        # for the channels, per controller, and the claims
        draws = cfg["replicates"]
        assert counts["generate_replicate_channels"] == draws - 1
        assert counts["simulate_replicate"] == (draws - 1) * len(
            cfg["uneven"]["controllers"]
        )
        assert counts["summarise_replicate"] == draws
        assert counts["collect_replicates"] == 1
        for fig in FIGURES:
            assert counts[f"plot_{fig}"] == 1
        # parsing writes nothing into results/ (issue 12 §1)
        assert not (tmp_path / "results").exists()

    def test_dry_run_without_configfile_uses_the_papers_config(self, tmp_path):
        res = snakemake(tmp_path, "-n", "--cores", "1", configfiles=())
        assert res.returncode == 0, res.stderr + res.stdout
        assert job_counts(res.stdout)["simulate_uneven_shard"] == 5 * 5

    @pytest.mark.parametrize(
        ("target", "expected"),
        [
            (
                "results/uneven/shc_lu_T.parquet",
                {"generate_channels", "simulate_uneven_shard", "merge_uneven_shards"},
            ),
            ("results/figures/fig04.png", {"generate_channels", "plot_fig04"}),
            ("results/figures/figS1.png", {"learn_weights", "plot_figS1"}),
        ],
    )
    def test_single_target_builds_only_its_upstream(self, tmp_path, target, expected):
        res = snakemake(tmp_path, target, "-n", "--cores", "1")
        assert res.returncode == 0, res.stderr
        counts = job_counts(res.stdout)
        assert set(counts) - {"total"} == expected

    def test_single_figure_target_fig09(self, tmp_path):
        res = snakemake(tmp_path, "results/figures/fig09.png", "-n", "--cores", "1")
        assert res.returncode == 0, res.stderr
        counts = job_counts(res.stdout)
        assert counts["plot_fig09"] == 1 and counts["aggregate_runs"] == 1
        assert not any(k.startswith("plot_") and k != "plot_fig09" for k in counts)

    def test_learned_controllers_get_the_weights(self, tmp_path):
        res = snakemake(
            tmp_path,
            "results/open_water/shc_learned.parquet",
            "results/open_water/serpenoid.parquet",
            "-n",
            "-p",
            "--cores",
            "2",
        )
        assert res.returncode == 0, res.stderr
        cmds = [c for c in shell_commands(res.stdout) if "shcsnake experiment" in c]
        learned = [c for c in cmds if "--controller shc_learned " in c]
        plain = [c for c in cmds if "--controller serpenoid " in c]
        assert learned and "--weights results/learning/weights.json" in learned[0]
        assert plain and "--weights" not in plain[0]
        assert job_counts(res.stdout)["learn_weights"] == 1
        assert "--workers 2" in res.stdout  # learning uses the threads it gets

    def test_quick_dry_run_commands_read_the_effective_config(
        self, tmp_path, quick_dry_run
    ):
        from shcsnake.config import config_hash, load_config

        res = quick_dry_run
        counts = job_counts(res.stdout)
        assert counts["simulate_uneven_shard"] == 5 * 2
        cmds = shell_commands(res.stdout)
        # rule all has no command, effective_config runs Python (run:)
        assert len(cmds) == counts["total"] - 2
        effective = f"results/config/{config_hash(load_config(QUICK))}.yaml"
        for cmd in cmds:
            if cmd.split()[1] in ("channels", "experiment", "learn", "figures"):
                assert f"--config {effective}" in cmd, cmd
        assert not (tmp_path / "results").exists()

    def test_effective_config_is_a_rule_output_named_by_its_hash(
        self, tmp_path, stub_bin
    ):
        """Issue 29: rule effective_config writes results/config/HASH.yaml (no onstart:
        handler, which a module's Snakemake does not run); a job run without it (a
        single target after a config change) writes its own from --config-overlay,
        and neither touches the file of another config."""
        from shcsnake.config import config_hash, load_config

        def configs():
            found = (tmp_path / "results" / "config").glob("*.yaml")
            return {p.name: p.read_bytes() for p in found}

        quick = load_config(QUICK)
        name = f"{config_hash(quick)}.yaml"
        res = snakemake(tmp_path, f"results/config/{name}", "--cores", "1")
        assert res.returncode == 0, res.stderr
        written = configs()
        assert list(written) == [name]  # only the config of this run
        assert yaml.safe_load(written[name]) == quick
        # a dry run with another config plans its jobs but writes nothing
        other = ("--config", "seed=11")
        target = "results/channels/uneven.parquet"
        res = snakemake(tmp_path, target, "-n", "--cores", "1", *other)
        assert res.returncode == 0, res.stderr
        assert set(job_counts(res.stdout)) == {"generate_channels", "total"}
        assert configs() == written
        # the job of a single target writes its own config (the real command)
        res = snakemake(tmp_path, target, "--cores", "1", *other)
        assert res.returncode == 0, res.stderr
        seed11 = load_config(QUICK, ["seed=11"])
        now = configs()
        assert yaml.safe_load(now[f"{config_hash(seed11)}.yaml"]) == seed11
        assert {k: v for k, v in now.items() if k in written} == written

    @pytest.mark.parametrize(
        ("overlay", "ext"), [({}, "gif"), ({"format": "mp4"}, "mp4")]
    )
    def test_video_format_is_a_config_choice(self, tmp_path, overlay, ext):
        files = [QUICK]
        if overlay:
            files.append(tmp_path / "videos.yaml")
            files[-1].write_text(yaml.safe_dump({"videos": overlay}))
        work = tmp_path / "w"
        work.mkdir()
        res = snakemake(work, "videos", "-n", "--cores", "1", configfiles=files)
        assert res.returncode == 0, res.stderr
        outputs = set(re.findall(r"results/videos/\w+\.(\w+)", res.stdout))
        assert outputs == {ext}


class TestConfig:
    @pytest.mark.parametrize(
        ("overlay", "name"),
        [
            ({"uneven": {"n_chanels": 3}}, "n_chanels"),
            ({"stats": {"n_resamples": "many"}}, "n_resamples"),
            # issue 12 §3: these validated, then failed inside a job
            ({"uneven": {"n_channels": 6, "shards": 10}}, "uneven.shards"),
            ({"open_water": {"duration": float("nan")}}, "open_water.duration"),
            ({"straight": {"series_width": 0.305}}, "straight.series_width"),
            ("uneven:\n  shards: 2\n  shards: 3\n", "duplicate key 'shards'"),
        ],
    )
    def test_bad_config_stops_before_any_job(self, tmp_path, overlay, name):
        """... with one line of its own (issue 29), after Snakemake's line that the
        configfile is extended: never the schema dump (2,294 lines for an unknown
        key before)."""
        bad = tmp_path / "bad.yaml"
        bad.write_text(overlay if isinstance(overlay, str) else yaml.safe_dump(overlay))
        work = tmp_path / "work"
        work.mkdir()
        res = snakemake(work, "--cores", "1", configfiles=(QUICK, bad))
        out = res.stdout + res.stderr
        assert res.returncode != 0
        assert name in out
        assert "rule " not in out and "Job stats" not in out
        assert not (work / "results").exists()
        lines = out.strip().splitlines()
        assert len(lines) <= 3, out
        assert lines[-1].startswith("config error: ") and name in lines[-1], out

    def test_yaml_11_exponent_floats_and_quoted_numbers_are_numbers(self, tmp_path):
        """1e-9 (YAML 1.1: a string) and seed "123" are numbers for the workflow as
        for the commands: the jobs read the config load_config gives (issue 29 §3)."""
        from shcsnake.config import config_hash, load_config

        overlay = tmp_path / "eta.yaml"
        overlay.write_text('shc:\n  eta: 1e-9\nseed: "123"\n')
        work = tmp_path / "w"
        work.mkdir()
        res = snakemake(work, "-n", "-p", "--cores", "1", configfiles=(QUICK, overlay))
        assert res.returncode == 0, res.stdout + res.stderr
        cfg = load_config(QUICK, ["shc.eta=1e-9", "seed=123"])
        assert cfg == load_config(QUICK) | {"seed": 123, "shc": cfg["shc"]}
        assert f"--config results/config/{config_hash(cfg)}.yaml" in res.stdout

    def test_nested_command_line_override_is_validated_and_used(self, tmp_path):
        """--config "section={key: value}" (issue 23): Snakemake passes the nested
        values as strings; they are read as the schema's types, then validated."""
        from shcsnake.config import config_hash, load_config

        override = "uneven={shards: 3, width_max: 0.6}"
        res = snakemake(tmp_path, "-n", "-p", "--cores", "1", "--config", override)
        assert res.returncode == 0, res.stdout + res.stderr
        assert job_counts(res.stdout)["simulate_uneven_shard"] == 5 * 3
        # the jobs read the same config as --configfile with the same values would
        cfg = load_config(QUICK, ["uneven.shards=3", "uneven.width_max=0.6"])
        assert f"--config results/config/{config_hash(cfg)}.yaml" in res.stdout
        bad = snakemake(
            tmp_path, "-n", "--cores", "1", "--config", "uneven={shards: x}"
        )
        assert bad.returncode != 0
        assert "shards" in bad.stdout + bad.stderr

    def test_cross_field_check_stops_before_any_job(self, tmp_path):
        bad = tmp_path / "bad.yaml"
        bad.write_text(yaml.safe_dump({"robot": {"mass": [0.5, 0.5]}}))
        res = snakemake(tmp_path, "-n", "--cores", "1", configfiles=(QUICK, bad))
        assert res.returncode != 0
        assert "robot.mass" in res.stdout + res.stderr

    def test_quick_config_is_an_overlay_of_what_differs(self):
        from shcsnake.config import load_config

        full = yaml.safe_load(FULL.read_text())
        overlay = yaml.safe_load(QUICK.read_text())
        assert _keys(overlay) <= _keys(full)
        for section, values in overlay.items():
            if not isinstance(values, dict):  # a top-level value (replicates)
                assert values != full[section], f"{section} is the paper's"
                continue
            for key, value in values.items():
                assert value != full[section][key], f"{section}.{key} is the paper's"
        quick = load_config(QUICK)
        assert _keys(quick) == _keys(full)
        assert quick["uneven"]["n_channels"] == 6
        assert quick["uneven"]["shards"] == 2
        assert quick["uneven"]["duration"] == 20
        assert quick["open_water"]["duration"] == 10
        assert quick["straight"]["duration"] == 10
        assert quick["straight"]["width_step"] == 0.05
        assert quick["straight"]["width_min"] == 0.20
        assert quick["straight"]["width_max"] == 0.70
        assert quick["learning"]["max_iterations"] == 5
        assert quick["stats"]["n_resamples"] == 1000
        assert quick["replicates"] == 2 and full["replicates"] == 5
        # everything else is the paper's
        for section in ("robot", "fluid", "motor", "sim", "shc", "contact"):
            assert quick[section] == full[section]


# ---------------------------------------------------------------- as a module
# The workflow used as a module of another project, as snakedeploy sets one up: the
# project's Snakefile is the one docs/workflow.md documents, with this clone's path.


def module_project(root: Path, configfile: str = "config/config.yaml") -> Path:
    """A project in ``root`` using this clone's workflow as a module: ``config/`` copied
    from the clone and ``workflow/Snakefile`` the documented one."""
    doc = (REPO / "docs" / "workflow.md").read_text()
    section = doc.split("## Using shcsnake as a module", 1)[1]
    snakefile = section.split("```python\n", 1)[1].split("```", 1)[0]
    assert '"/path/to/shcsnake/Snakefile"' in snakefile
    snakefile = snakefile.replace("/path/to/shcsnake/Snakefile", str(SNAKEFILE))
    snakefile = snakefile.replace('"config/config.yaml"', f'"{configfile}"')
    (root / "workflow").mkdir(parents=True)
    (root / "workflow" / "Snakefile").write_text(snakefile)
    shutil.copytree(REPO / "config", root / "config")
    return root


def snakemake_in(project: Path, *args: str, timeout: float = 600):
    """snakemake in ``project`` (its workflow/Snakefile, found as snakemake does)."""
    return subprocess.run(
        [sys.executable, "-m", "snakemake", *args],
        cwd=project,
        env=_env(),
        capture_output=True,
        text=True,
        timeout=timeout,
    )


class TestModule:
    def test_module_dry_run_plans_the_plain_jobs(self, tmp_path, quick_dry_run):
        """Issue 29: a project whose configfile is the quick overlay alone plans the
        plain quick run's jobs, as shcsnake_*, reading the same effective config."""
        project = module_project(tmp_path / "project", "config/quick.yaml")
        res = snakemake_in(project, "-n", "-p", "--cores", "2")
        assert res.returncode == 0, res.stdout + res.stderr
        plain = quick_dry_run
        module = job_counts(res.stdout)
        assert {k.removeprefix("shcsnake_"): n for k, n in module.items()} == (
            job_counts(plain.stdout)
        )
        commands = [c.replace("shcsnake_", "") for c in shell_commands(res.stdout)]
        assert sorted(commands) == sorted(shell_commands(plain.stdout))
        assert not (project / "results").exists()  # parsing wrote nothing


# ---------------------------------------------------------------- lint


class TestLint:
    def test_snakemake_lint_is_clean(self, tmp_path):
        res = snakemake(tmp_path, "--lint", configfiles=(FULL,))
        assert res.returncode == 0, res.stdout + res.stderr

    def test_snakefmt_check_is_clean(self):
        exe = shutil.which("snakefmt", path=str(BIN)) or shutil.which("snakefmt")
        if exe is None:
            pytest.skip("snakefmt not installed")
        res = subprocess.run(
            [exe, "--check", "Snakefile", "workflow/"],
            cwd=REPO,
            capture_output=True,
            text=True,
        )
        assert res.returncode == 0, res.stderr

    def test_the_workflow_imports_no_cli_module(self):
        """The rules read the package's own tables (layout, figures.registry, ...),
        never a command's module: the CLI sits above what the workflow imports."""
        cli_import = re.compile(
            r"^\s*(?:from\s+shcsnake\.cli\b|import\s+shcsnake\.cli\b"
            r"|from\s+shcsnake\s+import\s+(?:[^\n]*[\s,(])?cli\b)",
            re.MULTILINE,
        )
        for old in (
            "from shcsnake.cli.figures import FIGURE_READS, figure_inputs",
            "import shcsnake.cli._common as common",
            "from shcsnake import layout, cli",
        ):
            assert cli_import.search(old), old
        assert not cli_import.search("from shcsnake.figures.registry import FIGURES")
        files = [SNAKEFILE, *sorted((REPO / "workflow").rglob("*.smk"))]
        assert len(files) > 10
        importing = [
            str(p.relative_to(REPO)) for p in files if cli_import.search(p.read_text())
        ]
        assert importing == []

    def test_conda_env_pins_the_lock_files_versions(self):
        """workflow/envs/shcsnake.yaml is requirements.lock's stack (issue 23): every
        package pinned to the locked version, and every dependency of the package."""
        import tomllib

        def norm(name: str) -> str:
            return re.sub(r"[-_.]+", "-", name).lower()

        lock = {}
        for line in (REPO / "requirements.lock").read_text().splitlines():
            if "==" in line and not line.startswith("#"):
                name, version = line.split("==", 1)
                lock[norm(name)] = version.strip()
        env = yaml.safe_load((REPO / "workflow/envs/shcsnake.yaml").read_text())
        pins = {}
        for dep in env["dependencies"]:
            name, _, version = dep.partition(" ==")
            if version:
                pins[norm(name).replace("matplotlib-base", "matplotlib")] = version
        assert pins, "no pinned package"
        assert {n: lock.get(n) for n in pins} == pins
        project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
        needed = {norm(re.split(r"[<>=!~ \[]", d)[0]) for d in project["dependencies"]}
        assert needed - {"snakemake"} <= set(pins)

    def test_report_states_the_scale_of_its_config(self):
        """workflow.rst renders the scale of the config the report is made with, so a
        quick run's report does not read as the paper's (issue 23)."""
        from types import SimpleNamespace

        import jinja2

        from shcsnake.config import load_config

        template = jinja2.Template((REPO / "workflow/report/workflow.rst").read_text())
        for cfg in (load_config(), load_config(QUICK)):
            text = " ".join(
                template.render(snakemake=SimpleNamespace(config=cfg)).split()
            )
            u = cfg["uneven"]
            assert f"{u['duration']} s in {u['n_channels']} channels" in text
            assert f"{cfg['stats']['n_resamples']} bootstrap resamples" in text
            assert f"at most {cfg['learning']['max_iterations']} learning" in text

    def test_every_report_item_has_a_caption(self):
        report = REPO / "workflow" / "report"
        for name in ["workflow", "table4", "table5", "power", *FIGURES]:
            text = (report / f"{name}.rst").read_text().strip()
            assert text and "TODO" not in text, name


# ------------------------------------------------- workflow mechanics, stubbed
# A stand-in for the shcsnake CLI that writes every output the rules declare (its
# content is the command line, so it is deterministic). It runs the whole DAG in
# seconds, without the simulator, to test reruns, targets and the report.

STUB = """#!{python}
import sys
from pathlib import Path

cmd, args = sys.argv[1], sys.argv[2:]
line = " ".join(sys.argv[1:]) + "\\n"


def write(path, text=line):
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(text)


out = Path(args[args.index("--out") + 1])
if cmd in ("channels", "aggregate"):
    write(out)
elif cmd == "experiment":
    write(out)
    if "--series" in args:
        write(args[args.index("--series") + 1])
elif cmd == "replicates" and args[0] == "draw":
    for name in ("claims", "table5"):
        write(out / f"{{name}}.csv", "a,b\\n1,2\\n")
elif cmd == "replicates" and args[0] == "collect":
    for name in ("claims", "table5", "table5_spread"):
        write(out / f"{{name}}.csv", "a,b\\n1,2\\n")
elif cmd == "learn":
    write(out / "iterations.parquet")
    write(out / "weights.json", "{{}}")
elif cmd == "stats":
    for name in ("kruskal", "dunn", "bca"):
        write(out / f"{{name}}.csv", "a,b\\n1,2\\n")
elif cmd == "power":
    write(out, "a,b\\n1,2\\n")
elif cmd == "tables":
    names = ("energy",) if "energy" in args else ("table4", "table5")
    for name in names:
        for ext in ("csv", "md", "tex"):
            write(out / f"{{name}}.{{ext}}", "a,b\\n1,2\\n")
elif cmd == "figures":
    write(out, "png")
    write(out.with_suffix(".pdf"), "pdf")
elif cmd == "scorecard":
    write(out)
    write(out.with_suffix(".csv"))
else:
    sys.exit(2)
"""

RUNS_DEPENDANTS = {
    "merge_uneven_shards",
    "aggregate_runs",
    "compute_stats",
    "make_tables",
    "make_scorecard",
    *(f"plot_{f}" for f in ("fig06", "fig09", "fig10")),
    "plot_figS2",
    "plot_figS3",
    "summarise_replicate",
    "collect_replicates",
    "plot_figR1",
    "make_energy_table",
    "plot_figE1",
}


@pytest.fixture(scope="module")
def stub_bin(tmp_path_factory) -> Path:
    bin_dir = tmp_path_factory.mktemp("stub-bin")
    exe = bin_dir / "shcsnake"
    exe.write_text(STUB.format(python=sys.executable))
    exe.chmod(0o755)
    return bin_dir


@pytest.fixture(scope="module")
def stub_run(tmp_path_factory, stub_bin) -> Path:
    """The quick workflow run once with the stub commands; tests copy it."""
    work = tmp_path_factory.mktemp("stub-run")
    res = snakemake(work, "--cores", "2", bin_dir=stub_bin)
    assert res.returncode == 0, res.stderr[-3000:]
    # the shcsnake on PATH ran (the workflow does not put its own first)
    assert (work / "results" / "runs.parquet").read_text().startswith("aggregate ")
    return work


def _planned(
    work: Path, bin_dir: Path, configfiles=(QUICK,), extra: tuple[str, ...] = ()
) -> set[str]:
    res = snakemake(
        work, "-n", "--cores", "2", *extra, configfiles=configfiles, bin_dir=bin_dir
    )
    assert res.returncode == 0, res.stderr
    return set(job_counts(res.stdout)) - {"total", "all"}


class TestMechanics:
    def test_stub_run_then_delete_rebuilds_only_dependants(
        self, stub_run, stub_bin, tmp_path
    ):
        work = _copy_run(stub_run, tmp_path / "w")
        assert _planned(work, stub_bin) == set()
        before = _mtimes(work)
        (work / "results" / "uneven" / "shc_lu_T.parquet").unlink()
        assert _planned(work, stub_bin) == RUNS_DEPENDANTS
        assert snakemake(work, "--cores", "2", bin_dir=stub_bin).returncode == 0
        after = _mtimes(work)
        rebuilt = {p for p in before if after[p] != before[p]}
        sims = [p for p in before if "/shard" in p or "/open_water/" in p]
        assert sims and not rebuilt & set(sims)
        assert "results/runs.parquet" in rebuilt
        assert "results/figures/fig04.png" not in rebuilt

    def test_stub_deleted_figure_is_the_only_job(self, stub_run, stub_bin, tmp_path):
        work = _copy_run(stub_run, tmp_path / "w")
        (work / "results" / "figures" / "fig09.png").unlink()
        assert _planned(work, stub_bin) == {"plot_fig09"}

    def test_stub_config_change_reruns_only_affected_rules(
        self, stub_run, stub_bin, tmp_path
    ):
        work = _copy_run(stub_run, tmp_path / "w")
        overlay = tmp_path / "ow.yaml"
        overlay.write_text("open_water:\n  duration: 12.0\n")
        planned = _planned(work, stub_bin, configfiles=(QUICK, overlay))
        assert "simulate:open_water" in planned
        assert planned.isdisjoint(SIMULATION_RULES - {"simulate:open_water"})
        overlay.write_text("stats:\n  n_resamples: 500\n")
        planned = _planned(work, stub_bin, configfiles=(QUICK, overlay))
        assert "compute_stats" in planned and "plot_figS2" in planned
        assert planned.isdisjoint(SIMULATION_RULES)
        # each rule's params hold only what affects it (issue 12 §6)
        assert planned.isdisjoint({"merge_uneven_shards", "aggregate_runs"})
        assert "plot_fig09" not in planned
        # the results of the original config are still up to date
        assert _planned(work, stub_bin) == set()

    def test_stub_contact_fields_rerun_exactly_the_stages_reading_them(
        self, stub_run, stub_bin, tmp_path
    ):
        """Each rule reruns by its stage key (shcsnake.stages, issue 21): the outline
        sampling is read by the runs between walls only, the sub-steps by every run."""
        work = _copy_run(stub_run, tmp_path / "w")
        override = ("--config", "contact={dx_segment: 0.005}")
        planned = _planned(work, stub_bin, extra=override)
        assert planned.isdisjoint(
            {"simulate:open_water", "learn_weights", "generate_channels"}
        )
        walls = {"simulate:straight", "simulate_uneven_shard", "simulate_replicate"}
        assert walls <= planned
        # a figure reruns for its inputs and the fields it reads (its spec.reads), not
        # for every model edit: Figs. 5 and 7 read open water and the weights only
        assert planned.isdisjoint({"plot_fig05", "plot_fig07"})
        assert {"plot_fig08", "plot_fig10", "make_scorecard"} & planned
        planned = _planned(work, stub_bin, extra=("--config", "contact={substeps: 2}"))
        assert {"simulate:open_water", "learn_weights"} | walls <= planned
        assert "generate_channels" not in planned
        assert _planned(work, stub_bin) == set()

    def test_stub_report_is_built(self, stub_run, stub_bin):
        (stub_run / "reports").mkdir(exist_ok=True)
        res = snakemake(stub_run, "--report", "reports/report.html", bin_dir=stub_bin)
        assert res.returncode == 0, res.stderr[-3000:]
        html = (stub_run / "reports" / "report.html").read_text()
        assert "Uneven channel performance" in html


# ---------------------------------------------------------------- slow tests
# These run the quick configuration for real (about a minute each on 2 cores).

TABLE_GLOBS = ("results/tables/*.csv", "results/stats/*/*.csv")


def _outputs(work: Path) -> dict[str, bytes]:
    return {
        p.relative_to(work).as_posix(): p.read_bytes()
        for pattern in TABLE_GLOBS
        for p in sorted(work.glob(pattern))
    }


def _mtimes(work: Path) -> dict[str, int]:
    return {
        p.relative_to(work).as_posix(): p.stat().st_mtime_ns
        for p in (work / "results").rglob("*")
        if p.is_file()
    }


def _run_quick(work: Path, cores: int = 2) -> subprocess.CompletedProcess:
    res = snakemake(work, "--cores", str(cores), timeout=1800)
    assert res.returncode == 0, res.stderr[-5000:]
    return res


#: A directory where this checkout's quick workflow already ran to the end with
#: --cores 2 (CI: the repository, after .ci/workflow.sh), to copy instead of rerunning.
QUICK_RUN_ENV = "SHCSNAKE_QUICK_RUN"


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory) -> Path:
    """The quick workflow, run once with --cores 2, or a copy of the finished run that
    ``$SHCSNAKE_QUICK_RUN`` names (its results/, logs/ and Snakemake's metadata, with
    their mtimes). A copy must be complete for this checkout: made at its commit, with
    nothing left to do in a dry run, or the fixture fails rather than rerun."""
    work = tmp_path_factory.mktemp("quick")
    done = os.environ.get(QUICK_RUN_ENV)
    if not done:
        _run_quick(work)
        return work
    from shcsnake.aggregate import git_commit, read_provenance

    made_by = read_provenance(Path(done) / "results" / "runs.parquet")["git_commit"]
    assert made_by == git_commit(), (
        f"${QUICK_RUN_ENV}={done} was made at commit {made_by}, this checkout is "
        f"{git_commit()}: the provenance of rerun outputs would differ"
    )
    for sub in ("results", "logs", ".snakemake/metadata"):
        shutil.copytree(Path(done) / sub, work / sub, symlinks=True)
    res = snakemake(work, "-n", "--cores", "2")
    assert "Nothing to be done" in res.stdout + res.stderr, (
        f"${QUICK_RUN_ENV}={done} is not a finished quick run of this checkout:\n"
        + (res.stdout + res.stderr)[-3000:]
    )
    return work


def _copy_run(src: Path, dst: Path) -> Path:
    shutil.copytree(src, dst, symlinks=True)  # copy2 keeps the mtimes
    return dst


@pytest.mark.slow
def test_quick_workflow_runs_end_to_end(quick_run):
    from shcsnake.aggregate import read_provenance, read_runs

    res = snakemake(quick_run, "-n", "--cores", "2")
    assert "Nothing to be done" in res.stdout + res.stderr
    for t in ("table4", "table5"):
        for ext in ("csv", "md", "tex"):
            assert (quick_run / "results" / "tables" / f"{t}.{ext}").is_file()
    for fig in FIGURES:
        for ext in ("png", "pdf"):
            assert (quick_run / "results" / "figures" / f"{fig}.{ext}").is_file()
    runs = read_runs(quick_run / "results" / "runs.parquet")
    assert set(runs["experiment"].astype(str)) == {"open_water", "straight", "uneven"}
    assert (runs["experiment"] == "uneven").sum() == 5 * 6
    prov = read_provenance(quick_run / "results" / "runs.parquet")
    assert {"config_hash", "git_commit", "versions"} <= set(prov)


@pytest.mark.slow
def test_quick_draw_zero_is_the_study_and_the_scorecard_is_three_way(quick_run):
    """Draw 0 of the replicates gives every claim the scorecard's own value (the BCa
    bounds unrounded: draws carry no Monte-Carlo error), the other draw differs, and
    fidelity.md opens with the three counts."""
    res = quick_run / "results"
    card = pd.read_csv(res / "fidelity.csv").set_index("id")
    draws = pd.read_csv(res / "replicates" / "claims.csv")
    assert sorted(draws["draw"].unique()) == [0, 1]
    d0 = draws[draws["draw"] == 0].set_index("id")
    assert list(d0.index) == list(card.index)
    assert (d0["reads_draw"] == card["reads_draw"]).all()
    for cid, row in card.iterrows():
        ours, mine = row["ours"], d0.loc[cid, "ours"]
        if cid.startswith("t5.") and ("_lower" in cid or "_upper" in cid):
            assert float(mine) == pytest.approx(float(ours), abs=0.006), cid
        elif pd.isna(ours):
            assert pd.isna(mine) or str(mine) in ("", "nan"), cid
        else:
            try:
                assert float(mine) == pytest.approx(float(ours), rel=1e-9), cid
            except ValueError:
                assert str(mine) == str(ours), cid
    d1 = draws[draws["draw"] == 1].set_index("id")
    drawn = card.index[card["reads_draw"]]
    assert (d1.loc[drawn, "value"] != d0.loc[drawn, "value"]).any()
    fixed = card.index[~card["reads_draw"]]
    pd.testing.assert_series_equal(d1.loc[fixed, "ours"], d0.loc[fixed, "ours"])
    first = (res / "fidelity.md").read_text().splitlines()[0]
    n = card["sampling_verdict"].value_counts()
    assert first == (
        f"Summary: {n.get('holds', 0)} holds, {n.get('consistent', 0)} consistent, "
        f"{n.get('inconsistent', 0)} inconsistent (of {len(card)} claims; 2 draws)"
    )


@pytest.mark.slow
def test_quick_workflow_matches_reference(quick_run):
    reference = REPO / "reports" / "reference"
    if not any(reference.rglob("*.csv")):
        pytest.skip("no committed reference yet")
    res = subprocess.run(
        [str(BIN / "shcsnake"), "report-diff", str(reference), "results"],
        cwd=quick_run,
        capture_output=True,
        text=True,
    )
    assert res.returncode == 0, res.stdout + res.stderr


@pytest.mark.slow
@pytest.mark.parametrize(
    "name", sorted(p.name for p in (REPO / "reports/reference/figures").glob("*.png"))
)
def test_quick_figures_match_reference_images(quick_run, name):
    """Image regression: each quick-run figure is within report-diff's image
    tolerance of the committed one (``shcsnake report-diff`` compares them too).

    Update after an intended change: ``shcsnake report-diff reports/reference results
    --update``.
    """
    from shcsnake.reportdiff import compare_images

    ref = REPO / "reports" / "reference" / "figures" / name
    new = quick_run / "results" / "figures" / name
    assert compare_images(name, ref, new) == []


@pytest.mark.slow
def test_report_is_built(quick_run, tmp_path):
    work = _copy_run(quick_run, tmp_path / "w")
    (work / "reports").mkdir()
    res = snakemake(work, "--report", "reports/report.html")
    assert res.returncode == 0, res.stderr[-3000:]
    assert (work / "reports" / "report.html").stat().st_size > 0


@pytest.mark.slow
def test_rerun_after_delete_rebuilds_only_dependants(quick_run, tmp_path):
    work = _copy_run(quick_run, tmp_path / "w")
    before = _mtimes(work)
    (work / "results" / "uneven" / "shc_lu_T.parquet").unlink()
    dry = snakemake(work, "-n", "--cores", "2")
    planned = set(job_counts(dry.stdout)) - {"total", "all"}
    assert planned.isdisjoint(SIMULATION_RULES), planned
    assert job_counts(dry.stdout)["merge_uneven_shards"] == 1
    _run_quick(work)
    after = _mtimes(work)
    rebuilt = {p for p in before if after.get(p) != before[p]}
    assert "results/uneven/shc_lu_T.parquet" in after
    assert "results/runs.parquet" in rebuilt
    untouched = [
        p
        for p in before
        if p.startswith(
            ("results/open_water/", "results/straight/", "results/learning/")
        )
        or "/shard" in p
        or p
        in (
            "results/channels/uneven.parquet",
            "results/figures/fig04.png",
            "results/figures/fig07.png",
            "results/figures/figS1.png",
        )
    ]
    assert untouched and not (set(untouched) & rebuilt), set(untouched) & rebuilt
    assert _outputs(work) == _outputs(quick_run)


@pytest.mark.slow
def test_one_and_two_cores_give_identical_tables(quick_run, tmp_path):
    work = tmp_path / "one"
    work.mkdir()
    _run_quick(work, cores=1)
    assert _outputs(work) == _outputs(quick_run)
    assert _outputs(work)


def _start_quick_run(
    work: Path, *extra: str, log: Path | None = None
) -> subprocess.Popen:
    """The quick workflow in ``work``, in the background, in its own process group
    (Snakemake's log, which it writes to stderr, in ``log`` if given)."""
    cmd = [sys.executable, "-m", "snakemake", "--cores", "2", "-s", str(SNAKEFILE)]
    cmd += ["--directory", str(work), "--configfile", str(QUICK), *extra]
    with open(log or os.devnull, "wb") as err:
        return subprocess.Popen(
            cmd,
            cwd=REPO,
            env=_env(),
            stdout=subprocess.DEVNULL,
            stderr=err,
            start_new_session=True,
            # SIGINT at its default, so Python turns it into KeyboardInterrupt: a
            # test run started in the background by a non-interactive shell
            # (`pytest &`) has SIGINT ignored, and children inherit that
            preexec_fn=_default_sigint,
        )


def _default_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)


#: What Snakemake logs when it takes a SIGINT (scheduling/job_scheduler.py).
TERMINATING = "Terminating processes on user request"


def _interrupt(proc: subprocess.Popen, log: Path, tries: int = 3) -> None:
    """SIGINT the run's process group, as Ctrl-C does, and wait for it to end.

    The interrupt is sent again, as a user presses Ctrl-C again, while Snakemake still
    runs and its ``log`` does not show it took one: Snakemake 9's log handler swallows
    a KeyboardInterrupt that lands while it writes (logging.py, ``emit``: ``except
    (KeyboardInterrupt, SystemExit): pass``), and a job's end, which this test waits
    for, is when it writes. A run that neither took an interrupt nor failed (a job of
    the group killed) fails the test: it was not cut short (as when SIGINT was
    ignored, see :func:`_start_quick_run`)."""

    def taken() -> bool:
        return TERMINATING in log.read_text(errors="replace")

    for _ in range(tries):
        os.killpg(proc.pid, signal.SIGINT)  # the group of the process started here
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline and proc.poll() is None and not taken():
            time.sleep(0.1)
        if taken() or proc.poll() is not None:
            break
    try:
        proc.wait(timeout=120)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    assert taken() or proc.returncode != 0, (
        f"the run was not interrupted (exit {proc.returncode}):\n"
        + log.read_text(errors="replace")[-3000:]
    )


def _any_newer(paths, t: float) -> bool:
    """Whether any of ``paths`` (that still exists) was modified after time ``t``."""
    for p in paths:
        try:
            if p.stat().st_mtime > t:
                return True
        except FileNotFoundError:  # removed by the run meanwhile
            pass
    return False


@pytest.mark.slow
def test_interrupted_run_resumes_to_identical_outputs(quick_run, tmp_path):
    """The uneven shards of a finished run forced to rerun, interrupted (SIGINT) once
    the first new shard is written, then resumed: the outputs equal a clean run's."""
    work = _copy_run(quick_run, tmp_path / "w")
    started = time.time()
    log = tmp_path / "snakemake.log"
    proc = _start_quick_run(work, "--forcerun", "simulate_uneven_shard", log=log)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and proc.poll() is None:
        if _any_newer((work / "results").glob("uneven/*/shard*.parquet"), started):
            break
        time.sleep(0.2)
    assert proc.poll() is None, "the run ended before it was interrupted"
    _interrupt(proc, log)
    left = snakemake(work, "-n", "--cores", "2", "--rerun-incomplete")
    assert "Nothing to be done" not in left.stdout + left.stderr  # it was cut short
    res = snakemake(work, "--cores", "2", "--rerun-incomplete", timeout=1800)
    assert res.returncode == 0, res.stderr[-5000:]
    assert _outputs(work) == _outputs(quick_run)


def _result_files(work: Path) -> dict[str, bytes]:
    """Every file under results/ (outputs and the effective config), by content."""
    root = work / "results"
    return {
        p.relative_to(root).as_posix(): p.read_bytes()
        for p in sorted(root.rglob("*"))
        if p.is_file()
    }


@pytest.mark.slow
def test_second_snakemake_does_not_change_a_run_in_progress(quick_run, tmp_path):
    """Issue 12 §1: a dry run with another config during a run leaves it unchanged.

    ``snakemake --forcerun learn_weights`` on a finished quick run, and while it runs
    ``snakemake -n`` with the full config: the outputs must equal the clean run's.
    """
    work = _copy_run(quick_run, tmp_path / "w")
    started = time.time()
    proc = _start_quick_run(work, "--forcerun", "learn_weights")
    try:
        deadline = time.monotonic() + 120
        log = work / "logs" / "learning" / "learn.log"
        while time.monotonic() < deadline and proc.poll() is None:
            if log.is_file() and log.stat().st_mtime > started:
                break
            time.sleep(0.2)
        dry = snakemake(work, "-n", "--cores", "2", configfiles=(FULL,))
        # it parses the Snakefile; it may then stop at the running jobs' markers
        out = dry.stdout + dry.stderr
        assert dry.returncode == 0 or "Incomplete files" in out, out[-3000:]
        assert proc.poll() is None, "the run ended before the dry run: no overlap"
        assert proc.wait(timeout=1800) == 0
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert _result_files(work) == _result_files(quick_run)
    res = snakemake(work, "-n", "--cores", "2")
    assert "Nothing to be done" in res.stdout + res.stderr


@pytest.mark.slow
def test_module_quick_run_matches_the_plain_run(quick_run, tmp_path):
    """Issue 29: the workflow as a module of a project (the Snakefile of
    docs/workflow.md) runs the quick config to the end, and every file of its results/
    equals the plain quick run's, byte for byte."""
    project = module_project(tmp_path / "project")
    res = snakemake_in(
        project, "--cores", "2", "--configfile", "config/quick.yaml", timeout=1800
    )
    assert res.returncode == 0, res.stderr[-5000:]
    ours, plain = _result_files(project), _result_files(quick_run)
    assert sorted(ours) == sorted(plain)
    assert [f for f in plain if ours[f] != plain[f]] == []
    done = snakemake_in(
        project, "-n", "--cores", "2", "--configfile", "config/quick.yaml"
    )
    assert "Nothing to be done" in done.stdout + done.stderr
