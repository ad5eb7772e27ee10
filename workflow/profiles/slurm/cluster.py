"""What the SLURM profile (config.yaml beside this file) asks the cluster and changes.

config.yaml is a YTE template: Snakemake runs it while it reads the profile, before
any job. What it asks puts values into the profile's keys; every query degrades to
"no answer" (None, the key is left out) where SLURM is not installed, so the profile
still parses on a laptop (a dry-run, ``snakemake --lint``).

Queries:
- ``partition()``: ``$SHCSNAKE_SLURM_PARTITION`` if set, else the cluster's default
  partition (the one ``sinfo`` marks with ``*``).
- ``largest_node(partition)``: (CPUs, memory in MB) of its biggest node; ``max_cpus()``
  gives the profile's ``cores``, which caps every rule's threads and the width of every
  group job (a job asking for more CPUs than any node has stays PENDING for ever on a
  cluster without EnforcePartLimits).
- ``status_command()``: ``"squeue"`` where the cluster keeps no accounting database
  (``sacct`` exists but fails, and the executor plugin would wait for ever), else None.

Changes, each applied only where what it changes is found as expected:
- ``use_sbatch_check()``: ``bin/`` first on PATH, so every submission goes through
  ``bin/sbatch``, which fails a job at once, naming the rule and the resource, when
  ``sbatch --test-only`` says no node of the partition can ever run it.
- Workarounds for what snakemake-executor-plugin-slurm 2.8.0 has no setting for, each
  citing its upstream issue: ``run_group_jobs_in_parallel`` (#469),
  ``cap_status_interval`` (#319) and ``show_group_job_errors`` (#456); where the
  plugin no longer looks as they expect, they warn and change nothing.

config.yaml loads this file from ``workflow/profiles/slurm`` of the checkout the
``shcsnake`` package is installed from (editable, by tools/bootstrap.sh), else of the
working directory; this file finds the repository (``REPO``, for the readings of the
sensitivity study) from its own ``__file__``.
"""

from __future__ import annotations

import inspect
import os
import shutil
import subprocess
import sys
from importlib import metadata
from pathlib import Path
from types import SimpleNamespace

PARTITION_ENV = "SHCSNAKE_SLURM_PARTITION"
HERE = Path(__file__).resolve().parent
REPO = HERE.parents[2]  # HERE is REPO/workflow/profiles/slurm


def _run(*cmd: str) -> str | None:
    """stdout of ``cmd``, or None if it is not installed, fails or hangs."""
    if shutil.which(cmd[0]) is None:
        return None
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.SubprocessError):
        return None
    return res.stdout if res.returncode == 0 else None


def partition() -> str | None:
    """``$SHCSNAKE_SLURM_PARTITION``, else the cluster's default partition."""
    chosen = os.environ.get(PARTITION_ENV, "").strip()
    if chosen:
        return chosen
    out = _run("sinfo", "--noheader", "--format=%P")
    for name in (out or "").split():
        if name.endswith("*"):
            return name[:-1]
    return None


def largest_node(part: str | None = None) -> tuple[int, int] | None:
    """(CPUs, memory MB) of the largest node of ``part`` (all nodes if None)."""
    cmd = ["sinfo", "--noheader", "--Node", "--format=%c %m"]
    if part:
        cmd.append(f"--partition={part}")
    out = _run(*cmd)
    nodes = []
    for line in (out or "").splitlines():
        fields = line.split()
        if len(fields) == 2 and all(f.rstrip("+").isdigit() for f in fields):
            nodes.append(tuple(int(f.rstrip("+")) for f in fields))
    if not nodes:
        return None
    return max(c for c, _ in nodes), max(m for _, m in nodes)


def max_cpus() -> int | None:
    """CPUs of the largest node of the partition jobs go to (None: unknown)."""
    node = largest_node(partition())
    return node[0] if node else None


def status_command() -> str | None:
    """``squeue`` where SLURM keeps no accounting, None (plugin default) otherwise."""
    out = _run("scontrol", "show", "config")
    for line in (out or "").splitlines():
        key, _, value = line.partition("=")
        if key.strip() == "AccountingStorageType":
            return "squeue" if value.strip() == "accounting_storage/none" else None
    return None


def use_sbatch_check() -> None:
    """Put this profile's ``bin/sbatch`` (the pre-flight check) first on PATH."""
    bindir = str(HERE / "bin")
    path = os.environ.get("PATH", "").split(os.pathsep)
    if bindir not in path and shutil.which("sbatch"):
        os.environ["PATH"] = os.pathsep.join([bindir, *path])


def readings(repo: Path = REPO) -> list[str]:
    """The readings of the sensitivity study: the names of config/readings/*.yaml."""
    return sorted(path.stem for path in (repo / "config" / "readings").glob("*.yaml"))


def group_settings(
    stages: dict[str, list[str]], reading_names: list[str], per_job: int = 100
) -> tuple[dict[str, str], dict[str, int]]:
    """The profile's ``groups`` and ``group-components``.

    ``stages`` maps a group to its rules in the default tree. The sensitivity study
    runs the pipeline once more per reading, as a module whose rules are named
    ``READING__RULE``; each reading gets groups of its own (``READING__GROUP``), so the
    readings can run side by side on different nodes. Names of rules that a reading
    does not have are ignored by Snakemake. ``per_job``: how many independent parts of
    a group one SLURM job takes.
    """
    default = {rule: group for group, rules in stages.items() for rule in rules}
    groups = dict(default)
    for name in reading_names:
        groups.update({f"{name}__{r}": f"{name}__{g}" for r, g in default.items()})
    components = {group: per_job for group in sorted(set(groups.values()))}
    return groups, components


# The workarounds below are for what the pinned snakemake-executor-plugin-slurm (2.8.0,
# requirements.lock) has no setting for; what it has settings for, config.yaml sets
# (slurm-status-command, slurm-init-seconds-before-status-checks). Each patches one
# method of the plugin's executor class, only after checking that the method is still
# there with the signature it was written for; otherwise it warns and changes nothing
# (the profile then works as the plugin alone would). tests/test_slurm_profile.py
# asserts, against the pinned versions, that each still applies and is still needed.
PLUGIN = "snakemake-executor-plugin-slurm"
JOBSTEP_ARGS = "--executor slurm-jobstep --jobs 1"


def _plugin_executor():
    """The executor class of snakemake-executor-plugin-slurm (None: not installed).

    The functions below patch it (or, in the tests, a subclass passed as ``executor``).
    """
    try:
        from snakemake_executor_plugin_slurm import Executor
    except ImportError:
        return None
    return Executor


def _parameters(function) -> list[str] | None:
    """``function``'s parameters: names, ``*`` and ``**`` (None: not a function)."""
    try:
        parameters = inspect.signature(function).parameters.values()
    except (TypeError, ValueError):
        return None
    stars = {inspect.Parameter.VAR_POSITIONAL: "*", inspect.Parameter.VAR_KEYWORD: "**"}
    return [stars.get(p.kind, p.name) for p in parameters]


def _not_applied(workaround: str, issue: str, what: str) -> bool:
    """Warn that a workaround was left out because the plugin changed; False."""
    try:
        version = metadata.version(PLUGIN)
    except metadata.PackageNotFoundError:
        version = "?"
    print(
        f"shcsnake SLURM profile: {workaround} not applied: {what} in {PLUGIN} "
        f"{version} (written for 2.8.0; see {issue}: is the workaround still needed?)",
        file=sys.stderr,
    )
    return False


def run_group_jobs_in_parallel(executor=None) -> bool:
    """Let a group job run its rules side by side inside its allocation.

    Upstream: snakemake-executor-plugin-slurm#469 ("Group jobs run sequentially on
    Slurm", open), also snakemake/snakemake#4223. The plugin (2.8.0) starts a group
    job's inner Snakemake with ``--executor slurm-jobstep --jobs 1``: the group's rules
    then run one after the other, each through ``srun`` and a Snakemake of its own,
    however many CPUs the group was given; no setting changes it. For group jobs only,
    this swaps those arguments for the local executor with the group's CPUs
    (``--executor local --cores N``), which is how Snakemake ran cluster jobs before
    version 8: one Snakemake per SLURM job, the group's rules in parallel up to N.
    Single-rule jobs keep the plugin's srun. Patches ``Executor.format_job_exec(self,
    job)`` (the executor interface's method that builds a job's command line). Returns
    whether the plugin was patched (False: plugin absent, or changed).
    """
    executor = executor or _plugin_executor()
    if executor is None:
        return False
    if vars(executor).get("_shcsnake_parallel_groups"):
        return True
    issue = "https://github.com/snakemake/snakemake-executor-plugin-slurm/issues/469"
    # what the plugin adds to every job's command line (a stand-in for its executor)
    settings = SimpleNamespace(pass_command_as_script=False)
    stub = SimpleNamespace(workflow=SimpleNamespace(executor_settings=settings))
    try:
        args = executor.additional_general_args(stub)
    except Exception as error:  # any change of the plugin: warn, do not fail
        args = repr(error)
    if args != JOBSTEP_ARGS:
        return _not_applied(
            "run_group_jobs_in_parallel", issue, f"additional_general_args is {args!r}"
        )
    if _parameters(executor.format_job_exec) != ["self", "job"]:
        return _not_applied(
            "run_group_jobs_in_parallel", issue, "format_job_exec(self, job) changed"
        )
    plugin_format_job_exec = executor.format_job_exec

    def format_job_exec(self, job):
        command = plugin_format_job_exec(self, job)
        if job.is_group() and JOBSTEP_ARGS in command:
            command = command.replace(
                JOBSTEP_ARGS, f"--executor local --cores {job.threads}"
            )
        return command

    executor.format_job_exec = format_job_exec
    executor._shcsnake_parallel_groups = True
    return True


def cap_status_interval(seconds: int, executor=None) -> bool:
    """Check the status of running SLURM jobs at least every ``seconds`` s.

    Upstream: snakemake-executor-plugin-slurm#319 (open: the plugin does not respect
    Snakemake's ``--seconds-between-status-checks``). The plugin (2.8.0) waits
    ``--slurm-init-seconds-before-status-checks`` (config.yaml sets it) between checks
    after a job has finished, and 10 s more after every check in which none has, up to
    180 s (``check_active_jobs``): a group job that runs for a minute is noticed up to
    40 s after it ended, and the workflow's next stage waits that long. This caps the
    wait (one squeue or sacct call per check) by wrapping the setter of the executor
    interface's ``next_seconds_between_status_checks`` property. Returns whether the
    plugin was patched.
    """
    executor = executor or _plugin_executor()
    if executor is None:
        return False
    if vars(executor).get("_shcsnake_status_interval") is not None:
        executor._shcsnake_status_interval = seconds
        return True
    plugin_interval = getattr(executor, "next_seconds_between_status_checks", None)
    if not isinstance(plugin_interval, property) or plugin_interval.fset is None:
        return _not_applied(
            "cap_status_interval",
            "https://github.com/snakemake/snakemake-executor-plugin-slurm/issues/319",
            "next_seconds_between_status_checks is no settable property",
        )

    def set_interval(self, value):
        cap = executor._shcsnake_status_interval
        plugin_interval.fset(self, value if value is None else min(value, cap))

    executor.next_seconds_between_status_checks = property(
        plugin_interval.fget, set_interval
    )
    executor._shcsnake_status_interval = seconds
    return True


def show_group_job_errors(executor=None) -> bool:
    """Print the plugin's error message for a failed group job.

    Upstream: snakemake-executor-plugin-slurm#456 ("Silent failure when grouped job
    runtime exceeds partition time limit", open): Snakemake (9.27) drops the message
    when a group job fails (``GroupJob.log_error`` ignores it), so a group job that
    sbatch refused, or that SLURM reports FAILED or TIMEOUT, shows only "Error in group
    NAME". This logs the plugin's message first, from the executor interface's
    ``print_job_error(self, job_info, msg=None, **kwargs)``. Returns whether the plugin
    was patched.
    """
    executor = executor or _plugin_executor()
    if executor is None:
        return False
    if vars(executor).get("_shcsnake_group_errors"):
        return True
    if _parameters(executor.print_job_error) != ["self", "job_info", "msg", "**"]:
        return _not_applied(
            "show_group_job_errors",
            "https://github.com/snakemake/snakemake-executor-plugin-slurm/issues/456",
            "print_job_error(self, job_info, msg=None, **kwargs) changed",
        )
    plugin_print_job_error = executor.print_job_error

    def print_job_error(self, job_info, msg=None, **kwargs):
        if msg and job_info.job.is_group():
            self.logger.error(f"Error in group job {job_info.job.groupid}: {msg}")
        plugin_print_job_error(self, job_info, msg=msg, **kwargs)

    executor.print_job_error = print_job_error
    executor._shcsnake_group_errors = True
    return True


if __name__ == "__main__":  # python workflow/profiles/slurm/cluster.py: what it found
    part = partition()
    print(f"partition: {part}", f"largest node (CPUs, MB): {largest_node(part)}")
    print(f"status command: {status_command() or 'plugin default (sacct)'}")
