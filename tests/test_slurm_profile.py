"""Tests of the SLURM profile (workflow/profiles/slurm) without a SLURM cluster.

What the profile asks the cluster comes from stand-in SLURM commands on PATH (the
``fake_slurm`` fixture): ``sinfo``, ``scontrol``, ``sbatch``, and every other command
that the pinned executor plugins call (``squeue``, ``sacct``, ``scancel``, ``sacctmgr``,
``sshare``, ``srun``), because snakemake-executor-plugin-slurm 2.8.0 refuses to import
where ``sinfo`` exists but neither ``squeue`` nor ``sacct`` does, and would otherwise
use the real ones where SLURM is installed. ``test_stand_ins_cover_the_plugins``
scans the plugins' sources, so a plugin that starts calling another command fails
here. The suite must pass both where SLURM is installed and where it is not; CI runs
it with the real commands hidden (``.ci/hide_slurm.sh python -m pytest``: /dev/null
bind-mounted over each in a private mount namespace; a PATH without them is not
enough, since some tests build their PATH from /usr/bin). To check both by hand, as
root on a machine with SLURM: ``python -m pytest tests/test_slurm_profile.py`` and
``.ci/hide_slurm.sh python -m pytest tests/test_slurm_profile.py``.

The plugin workarounds are checked on subclasses of the pinned plugin's executor (the
real class is left alone), and each test asserts that what it patches still exists
with the expected signature, so a plugin upgrade fails here, loudly, and not on a
cluster. The profile on a real cluster is .ci/slurm.sh's job.
"""

from __future__ import annotations

import functools
import importlib.util
import inspect
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from types import SimpleNamespace

import pytest

REPO = Path(__file__).resolve().parents[1]
PROFILE = REPO / "workflow" / "profiles" / "slurm"
WRAPPER = PROFILE / "bin" / "sbatch"


def _load_cluster():
    spec = importlib.util.spec_from_file_location(
        "slurm_cluster", PROFILE / "cluster.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


cluster = _load_cluster()


def _script(path: Path, text: str) -> None:
    path.write_text("#!/bin/sh\n" + text)
    path.chmod(0o755)


# SLURM's user commands (any the plugins call must have a stand-in in fake_slurm)
SLURM_COMMANDS = {
    "sacct", "sacctmgr", "salloc", "sattach", "sbatch", "sbcast", "scancel",
    "scontrol", "scrontab", "sdiag", "sh5util", "sinfo", "sprio", "squeue", "sreport",
    "srun", "sshare", "sstat", "strigger", "sview",
}  # fmt: skip
STAND_IN_ONLY = ("scancel", "sacctmgr", "sshare", "srun")


@pytest.fixture
def fake_slurm(tmp_path, monkeypatch):
    """Stand-in SLURM commands: partitions debug* (2 CPUs) and big (16 CPUs)."""
    bindir = tmp_path / "fakebin"
    bindir.mkdir()
    _script(
        bindir / "sinfo",
        'case "$*" in\n'
        '  *--partition=big*) echo "16 128000"; echo "8 64000" ;;\n'
        '  *--Node*) echo "2 24105" ;;\n'
        "  *%R*) echo debug; echo big ;;\n"
        '  *%P*) echo "debug* big" ;;\n'
        "esac\n",
    )
    _script(
        bindir / "scontrol",
        'echo "AccountingStorageType   = ${FAKE_ACCOUNTING:-accounting_storage/none}"\n'
        'echo "MinJobAge               = 300 sec"\n',
    )
    # the real sbatch: --test-only fails if $FAKE_REFUSE is set; records every call
    _script(
        bindir / "sbatch",
        'echo "$*" >> "$FAKE_SBATCH_LOG"\n'
        'case " $* " in *" --test-only "*)\n'
        '  if [ -n "${FAKE_REFUSE:-}" ]; then\n'
        '    echo "allocation failure: Requested node configuration is not available" >&2\n'
        "    exit 1\n"
        "  fi\n"
        "  exit 0 ;;\n"
        "esac\n"
        "echo 4242\n",
    )
    # status queries: no job known; sacct fails where SLURM keeps no accounting
    _script(bindir / "squeue", "exit 0\n")
    _script(
        bindir / "sacct",
        'case "${FAKE_ACCOUNTING:-accounting_storage/none}" in *none)\n'
        '  echo "sacct: error: Slurm accounting storage is disabled" >&2; exit 1 ;;\n'
        "esac\n",
    )
    for name in STAND_IN_ONLY:  # called by the plugins, never by these tests
        _script(
            bindir / name, f'echo "{name}: stand-in, not expected here" >&2\nexit 1\n'
        )
    monkeypatch.setenv("PATH", f"{bindir}{os.pathsep}/usr/bin{os.pathsep}/bin")
    monkeypatch.setenv("FAKE_SBATCH_LOG", str(tmp_path / "sbatch.log"))
    monkeypatch.delenv("SHCSNAKE_SLURM_PARTITION", raising=False)
    return tmp_path


def render_profile(parse=None) -> dict[str, object]:
    """The profile as Snakemake reads it: key -> value (YTE template evaluated).

    ``parse(stream)`` reads it (default: Snakemake's profile reader). What reading it
    changes in this process is undone: PATH (use_sbatch_check() prepends bin/) and
    the plugin's executor class (the workarounds patch it).
    """
    from snakemake.profiles import ProfileConfigFileParser
    from snakemake_executor_plugin_slurm import Executor

    parse = parse or ProfileConfigFileParser().parse
    path, methods = os.environ["PATH"], dict(vars(Executor))
    try:
        with open(PROFILE / "config.yaml") as stream:
            return dict(parse(stream))
    finally:
        os.environ["PATH"] = path
        for name in set(vars(Executor)) - set(methods):
            delattr(Executor, name)
        for name, value in methods.items():
            if vars(Executor)[name] is not value:
                setattr(Executor, name, value)


def test_cluster_queries(fake_slurm):
    assert cluster.partition() == "debug"
    assert cluster.largest_node("debug") == (2, 24105)
    assert cluster.largest_node("big") == (16, 128000)
    assert cluster.max_cpus() == 2
    assert cluster.status_command() == "squeue"


def test_stand_ins_cover_the_plugins(fake_slurm):
    """Every SLURM command named in the pinned plugins' sources has a stand-in."""
    named = set()
    for package in (
        "snakemake_executor_plugin_slurm",
        "snakemake_executor_plugin_slurm_jobstep",
    ):
        source = Path(importlib.util.find_spec(package).origin).parent  # not imported
        for path in source.glob("*.py"):
            named |= SLURM_COMMANDS & set(re.findall(r"\w+", path.read_text()))
    assert {"sbatch", "sinfo", "squeue", "sacct", "scontrol", "srun"} <= named
    found = {name: shutil.which(name) for name in sorted(named)}
    fakebin = str(fake_slurm / "fakebin")
    assert all(where and where.startswith(fakebin) for where in found.values()), found


def test_status_command_with_accounting(fake_slurm, monkeypatch):
    monkeypatch.setenv("FAKE_ACCOUNTING", "accounting_storage/slurmdbd")
    assert cluster.status_command() is None


def test_no_slurm_no_answers(tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", str(tmp_path))
    assert cluster.partition() is None
    assert cluster.largest_node() is None
    assert cluster.status_command() is None


def test_profile_on_a_cluster_without_accounting(fake_slurm):
    profile = render_profile()
    assert profile["executor"] == "slurm"
    assert profile["cores"] == "2"  # learn_weights' 4 threads capped to the node
    assert profile["slurm-status-command"] == "squeue"
    assert not any("slurm_partition" in r for r in profile["default-resources"])


def test_profile_with_accounting_and_a_chosen_partition(fake_slurm, monkeypatch):
    monkeypatch.setenv("FAKE_ACCOUNTING", "accounting_storage/slurmdbd")
    monkeypatch.setenv("SHCSNAKE_SLURM_PARTITION", "big")
    profile = render_profile()
    assert "slurm-status-command" not in profile  # the plugin's default, sacct
    assert profile["cores"] == "16"
    assert "slurm_partition=big" in profile["default-resources"]


def test_profile_without_slurm(tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", f"{tmp_path}{os.pathsep}/usr/bin{os.pathsep}/bin")
    if shutil.which("sinfo", path=f"/usr/bin{os.pathsep}/bin"):
        pytest.skip("SLURM is installed (and not hidden) on this machine")
    profile = render_profile()
    assert "cores" not in profile and "slurm-status-command" not in profile
    assert profile["executor"] == "slurm"


@functools.cache
def _rule_names() -> tuple[str, ...]:
    """Every rule of the workflow (``snakemake --list-rules``)."""
    with tempfile.TemporaryDirectory() as work:
        out = subprocess.run(
            [sys.executable, "-m", "snakemake", "--list-rules", "-s",
             str(REPO / "Snakefile"), "--directory", work, "--configfile",
             str(REPO / "config/quick.yaml")],
            capture_output=True, text=True, check=True, cwd=work,
        ).stdout  # fmt: skip
    return tuple(out.split())


def _local_rules() -> set[str]:
    """Rules of the workflow marked ``localrule: True``: a rule written by name, or
    one emitted in a loop (``rule:`` with a ``name:`` expression: a variable bound to
    an f-string such as ``f"merge_{exp.name}_shards"``, or an experiment's name), each
    rule of the workflow its template matches."""
    from shcsnake.environments import EXPERIMENTS

    names = _rule_names()
    local = set()
    for path in [REPO / "Snakefile", *(REPO / "workflow").rglob("*.smk")]:
        text = path.read_text()
        bound = dict(re.findall(r'^\s*(\w+) = (f"[^"\n]+")$', text, re.M))
        for block in re.split(r"^\s*rule\b", text, flags=re.M)[1:]:
            if not re.search(r"^\s+localrule:\s*True", block, re.M):
                continue
            named = re.match(r" (\w+):", block)
            if named:
                local.add(named.group(1))
                continue
            expr = re.search(r"name:\s*\n\s*(\S+)", block).group(1)
            template = bound.get(expr, expr)
            if template.startswith('f"'):
                pattern = re.sub(r"\\\{[^}]*\\\}", r"\\w+", re.escape(template[2:-1]))
                local |= {n for n in names if re.fullmatch(pattern, n)}
            else:  # exp.name: the target of an experiment outside the study
                local |= set(EXPERIMENTS) & set(names)
    return local


def test_groups_name_remote_rules_of_the_workflow(fake_slurm, tmp_path):
    profile = render_profile()
    grouped = {item.split("=")[0] for item in profile["groups"] if "__" not in item}
    rules = subprocess.run(
        [sys.executable, "-m", "snakemake", "--list-rules", "-s", str(REPO / "Snakefile"),
         "--directory", str(tmp_path), "--configfile", str(REPO / "config/quick.yaml")],
        capture_output=True, text=True, check=True, cwd=tmp_path,
    ).stdout.split()  # fmt: skip
    assert grouped <= set(rules), grouped - set(rules)
    local = _local_rules()
    assert {"merge_uneven_shards", "aggregate_runs"} <= local
    assert not grouped & local  # a local rule would make its whole group run locally
    assert {"simulate_uneven_shard", "learn_weights", "compute_stats"} <= grouped


def _dry_run(workdir: Path, *targets: str) -> str:
    env = dict(os.environ)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env['PATH']}"
    env.pop("SNAKEMAKE_PROFILE", None)
    res = subprocess.run(
        [sys.executable, "-m", "snakemake", *targets, "-n", "-s", str(REPO / "Snakefile"),
         "--directory", str(workdir), "--configfile", str(REPO / "config/quick.yaml"),
         "--profile", str(PROFILE)],
        capture_output=True, text=True, cwd=workdir, env=env, timeout=300,
    )  # fmt: skip
    out = res.stdout + res.stderr
    assert res.returncode == 0, out[-3000:]
    return out


def test_dry_run_makes_two_group_jobs(fake_slurm, tmp_path):
    out = _dry_run(tmp_path)
    assert sorted(re.findall(r"Group job (\w+)", out)) == ["simulate", "summarise"]
    ungrouped = set(re.findall(r"^(?:local)?rule (\w+):", out, re.M))
    assert ungrouped <= _local_rules(), ungrouped - _local_rules()  # no lone SLURM job


def test_bends_runs_as_one_group_job(fake_slurm, tmp_path):
    out = _dry_run(tmp_path, "bends")
    assert "simulate_bends_shard" in out and "report_bends" in out
    assert "simulate" in re.findall(r"Group job (\w+)", out)
    ungrouped = set(re.findall(r"^(?:local)?rule (\w+):", out, re.M))
    assert ungrouped <= _local_rules(), ungrouped - _local_rules()


def test_sensitivity_groups_per_reading(fake_slurm, tmp_path):
    out = _dry_run(tmp_path, "sensitivity")
    groups = re.findall(r"Group job (\w+)", out)
    assert len(groups) == len(set(groups))  # one SLURM job per group
    readings = {p.stem for p in (REPO / "config" / "readings").glob("*.yaml")}
    for group in groups:
        reading, _, stage = group.rpartition("__")
        assert stage in ("simulate", "summarise") and (
            not reading or reading in readings
        )
    ungrouped = set(re.findall(r"^(?:local)?rule (\w+):", out, re.M))
    local = _local_rules()
    assert {r.rpartition("__")[2] for r in ungrouped} <= local, ungrouped


def _wrapper(*args: str, refuse: bool = False) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    env["PATH"] = f"{WRAPPER.parent}{os.pathsep}{env['PATH']}"
    if refuse:
        env["FAKE_REFUSE"] = "1"
    return subprocess.run(
        [str(WRAPPER), *args], capture_output=True, text=True, env=env
    )


RULE_JOB = ("--parsable", "--comment", "rule_learn_weights",
            "--output", "/w/.snakemake/slurm_logs/rule_learn_weights/%j.log")  # fmt: skip
GROUP_JOB = ("--parsable", "--comment", "rule_simulate_generate_channels",
             "--output", "/w/.snakemake/slurm_logs/group_simulate_generate_channels/%j.log")  # fmt: skip


def test_sbatch_check_passes_good_jobs_through(fake_slurm):
    res = _wrapper(*RULE_JOB, "-p", "debug", "--mem", "2000", "--cpus-per-task=2",
                   "--wrap=snakemake ...")  # fmt: skip
    assert res.returncode == 0 and res.stdout.strip() == "4242", res.stderr
    calls = (fake_slurm / "sbatch.log").read_text().splitlines()
    assert len(calls) == 2 and calls[0].startswith("--test-only ")
    assert calls[1] == calls[0].removeprefix("--test-only ")  # same arguments


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("-p", "debug", "--mem", "2000", "--cpus-per-task=4"),
         "rule learn_weights: asks for 4 CPUs (--cpus-per-task=4"),
        (("-p", "debug", "--mem", "99999999", "--cpus-per-task=1"),
         "rule learn_weights: asks for 99999999 MB of memory (mem_mb) but the largest "
         "node of partition 'debug' has 24105 MB"),
        (("-p", "nope", "--mem", "2000", "--cpus-per-task=1"),
         "rule learn_weights: partition 'nope' does not exist (partitions: big,debug)"),
    ],
)  # fmt: skip
def test_sbatch_check_names_rule_and_resource(fake_slurm, args, message):
    res = _wrapper(*RULE_JOB, *args, "--wrap=x", refuse=True)
    assert res.returncode == 1
    assert message in res.stderr, res.stderr
    assert "Requested node configuration is not available" in res.stderr
    calls = (fake_slurm / "sbatch.log").read_text().splitlines()
    assert len(calls) == 1  # nothing submitted


def test_sbatch_check_names_group_jobs(fake_slurm):
    res = _wrapper(*GROUP_JOB, "--cpus-per-task=64", "--wrap=x", refuse=True)
    assert res.returncode == 1
    assert "group job simulate_generate_channels: asks for 64 CPUs" in res.stderr
    assert "partition 'debug' has 2" in res.stderr  # the default partition


def _probe():
    """A subclass of the pinned plugin's executor, for the workarounds to patch."""
    from snakemake_executor_plugin_slurm import Executor

    class Probe(Executor):
        pass

    return Probe


def test_group_jobs_run_in_parallel():
    probe = _probe()
    command = (
        "python -m snakemake --cores 8 --executor slurm-jobstep --jobs 1 --mode remote"
    )
    probe.format_job_exec = lambda self, job: command  # stands for the plugin's
    assert cluster.run_group_jobs_in_parallel(probe)
    group = SimpleNamespace(is_group=lambda: True, threads=3)
    single = SimpleNamespace(is_group=lambda: False, threads=3)
    patched = probe.format_job_exec(None, group)
    assert "slurm-jobstep" not in patched and "--jobs 1" not in patched
    assert patched.endswith("--cores 8 --executor local --cores 3 --mode remote")
    assert probe.format_job_exec(None, single) == command


def test_status_interval_capped():
    probe = _probe()
    assert cluster.cap_status_interval(5, probe)
    executor = probe.__new__(probe)  # no __init__: only the interval is used
    executor.next_seconds_between_status_checks = 50  # what the plugin would set
    assert executor.next_seconds_between_status_checks == 5
    executor.next_seconds_between_status_checks = 2
    assert executor.next_seconds_between_status_checks == 2


def test_group_job_error_message_shown():
    probe = _probe()
    printed = []
    probe.print_job_error = lambda self, job_info, msg=None, **kw: printed.append(msg)
    assert cluster.show_group_job_errors(probe)
    errors = []
    executor = probe.__new__(probe)
    executor.logger = SimpleNamespace(error=errors.append)
    job = SimpleNamespace(is_group=lambda: True, groupid="simulate")
    executor.print_job_error(SimpleNamespace(job=job), msg="sbatch said no")
    assert errors == ["Error in group job simulate: sbatch said no"]
    assert printed == ["sbatch said no"]


# --- the workarounds against the pinned versions (requirements.lock) -------------------

PINNED = ("snakemake", "snakemake-executor-plugin-slurm",
          "snakemake-executor-plugin-slurm-jobstep", "snakemake-interface-executor-plugins")  # fmt: skip


def test_installed_plugin_versions_are_the_pinned_ones():
    """The tests below check the workarounds against what requirements.lock pins."""
    from importlib import metadata

    lock = dict(
        line.split("==", 1)
        for line in (REPO / "requirements.lock").read_text().splitlines()
        if "==" in line
    )
    for name in PINNED:
        assert metadata.version(name) == lock[name], name


def test_workarounds_apply_to_the_pinned_plugin(capsys):
    """Each patch finds what it patches, as it expects it, on the real class's methods."""
    from snakemake_executor_plugin_slurm import Executor

    probe = _probe()  # inherits the real methods: nothing replaced before patching
    assert cluster.run_group_jobs_in_parallel(probe)
    assert cluster.cap_status_interval(5, probe)
    assert cluster.show_group_job_errors(probe)
    assert capsys.readouterr().err == ""  # no "not applied" warning
    for name in ("format_job_exec", "print_job_error"):
        assert getattr(probe, name) is not getattr(Executor, name), name
    assert "_shcsnake_parallel_groups" not in vars(Executor)  # the real class untouched
    assert cluster._parameters(Executor.format_job_exec) == ["self", "job"]
    assert cluster._parameters(Executor.print_job_error) == [
        "self", "job_info", "msg", "**"]  # fmt: skip


def test_workarounds_are_still_needed():
    """What each works around is still so in the pinned versions (else: remove it)."""
    import logging

    from snakemake.jobs import GroupJob
    from snakemake_executor_plugin_slurm import Executor

    # issue 469: a group job's inner Snakemake runs its rules one at a time
    settings = SimpleNamespace(pass_command_as_script=False)
    stub = SimpleNamespace(workflow=SimpleNamespace(executor_settings=settings))
    assert "--jobs 1" in Executor.additional_general_args(stub)
    # issue 319: 10 s more between checks after each check in which nothing finished
    source = inspect.getsource(Executor.check_active_jobs)
    assert "self.next_seconds_between_status_checks + 10" in source
    # issue 456: a failed group job's message is dropped
    records = []
    handler = logging.Handler()
    handler.emit = records.append
    snakemake_logger = logging.getLogger("snakemake.logging")
    snakemake_logger.addHandler(handler)
    try:
        group = SimpleNamespace(groupid="simulate", jobs=[])
        GroupJob.log_error(group, msg="sbatch said no")
    finally:
        snakemake_logger.removeHandler(handler)
    assert records and "Error in group simulate" in records[0].getMessage()
    assert not any("sbatch said no" in str(vars(r)) for r in records)


def _changed(name):
    """A subclass of the pinned executor where ``name`` is not what the patch expects."""
    probe = _probe()
    if name == "additional_general_args":
        probe.additional_general_args = lambda self: "--executor slurm-jobstep"
    elif name == "format_job_exec":
        probe.format_job_exec = lambda self, job, extra: ""
    elif name == "print_job_error":
        probe.print_job_error = lambda self, job_info: None
    else:
        probe.next_seconds_between_status_checks = 40  # a plain attribute
    return probe


@pytest.mark.parametrize(
    ("changed", "workaround", "issue"),
    [
        ("additional_general_args", cluster.run_group_jobs_in_parallel, "issues/469"),
        ("format_job_exec", cluster.run_group_jobs_in_parallel, "issues/469"),
        ("next_seconds_between_status_checks",
         lambda executor: cluster.cap_status_interval(5, executor), "issues/319"),
        ("print_job_error", cluster.show_group_job_errors, "issues/456"),
    ],
)  # fmt: skip
def test_workaround_left_out_where_the_plugin_changed(
    changed, workaround, issue, capsys
):
    probe = _changed(changed)
    before = dict(vars(probe))
    assert workaround(probe) is False
    assert dict(vars(probe)) == before  # nothing patched
    err = capsys.readouterr().err
    assert "not applied" in err and issue in err and changed in err, err


def test_profile_found_without_snakemake(fake_slurm, tmp_path, monkeypatch):
    """The template finds cluster.py and the readings from elsewhere, parsed by YTE alone.

    No Snakemake frame (its profile reader's locals) is on the stack here, and the
    working directory is not the repository's root.
    """
    import yte

    monkeypatch.chdir(tmp_path)
    profile = render_profile(
        lambda stream: yte.process_yaml(stream, require_use_yte=True)
    )
    assert profile["cores"] == 2 and profile["slurm-status-command"] == "squeue"
    readings = {p.stem for p in (REPO / "config" / "readings").glob("*.yaml")}
    assert readings and {f"{r}__simulate" for r in readings} <= set(
        profile["groups"].values()
    )
