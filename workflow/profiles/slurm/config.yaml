__use_yte__: true
__definitions__:
  - |
    # load cluster.py from this profile's folder, workflow/profiles/slurm of the checkout
    # that the shcsnake package is installed from (editable: tools/bootstrap.sh; the
    # Snakefile imports it too), else of the working directory. (YTE gives a template
    # no path of its own; find_spec locates the package without importing it.)
    import importlib.util, os
    from pathlib import Path
    def _profile_dir():
        package = importlib.util.find_spec("shcsnake")
        roots = [Path(package.origin).resolve().parents[2]] if package and package.origin else []
        for root in [*roots, Path.cwd()]:
            if (root / "workflow/profiles/slurm/cluster.py").is_file():
                return root / "workflow/profiles/slurm"
        raise FileNotFoundError(
            "SLURM profile: workflow/profiles/slurm/cluster.py not found beside the "
            "shcsnake package nor in the working directory; run snakemake at the "
            "repository's root, with the environment of tools/bootstrap.sh"
        )
    _spec = importlib.util.spec_from_file_location(
        "shcsnake_slurm_cluster", _profile_dir() / "cluster.py"
    )
    cluster = importlib.util.module_from_spec(_spec)
    _spec.loader.exec_module(cluster)
    cluster.use_sbatch_check()            # every sbatch first asks --test-only
    cluster.run_group_jobs_in_parallel()  # a group job's rules side by side
    cluster.cap_status_interval(5)        # status checks at most 5 s apart
    cluster.show_group_job_errors()       # print why a group job failed
    CHOSEN_PARTITION = os.environ.get(cluster.PARTITION_ENV, "").strip()
    MAX_CPUS = cluster.max_cpus()              # of the largest node of the partition
    STATUS_COMMAND = cluster.status_command()  # "squeue" without accounting, else None
    STAGES = {  # the rules of each group (see groups: below)
        "simulate": [
            "generate_channels", "learn_weights", "simulate",
            "simulate_uneven_shard",
            "generate_replicate_channels", "simulate_replicate",
            "plot_fig04", "plot_fig05", "plot_fig07", "plot_fig08", "plot_figS1",
            "power_analysis",
            "generate_bends_channels", "simulate_bends_shard", "report_bends",
        ],
        "summarise": [
            "compute_stats", "make_tables", "make_energy_table", "make_scorecard",
            "summarise_replicate", "collect_replicates",
            "plot_fig06", "plot_fig09", "plot_fig10", "plot_figS2", "plot_figS3",
            "plot_figR1", "plot_figE1",
        ],
    }
    GROUPS, GROUP_COMPONENTS = cluster.group_settings(
        STAGES, cluster.readings(), per_job=100
    )

# SLURM profile: snakemake --profile workflow/profiles/slurm (docs/workflow.md, "Running
# on SLURM"). Needs snakemake-executor-plugin-slurm (pinned in requirements.lock).
# This file is a YTE template: the `?` values come from cluster.py, which asks sinfo and
# scontrol while Snakemake reads the profile (None where SLURM is absent: key left out).

executor: slurm          # submit every non-local job with sbatch
jobs: 100                # at most this many SLURM jobs queued or running at once
cores: ?MAX_CPUS         # CPUs of the largest node of the partition: caps each rule's
                         # threads (learn_weights asks for 4) and each group job's width
printshellcmds: true     # show each rule's shell command in the log
rerun-incomplete: true   # redo jobs that an interrupted run left half-done
keep-going: false        # stop at the first failing job
latency-wait: 60         # s to wait for outputs; shared filesystems are slow to show them
retries: 1               # resubmit a failed job once (e.g. after a node failure)

# Job status: where the cluster has no accounting database (no slurmdbd), sacct fails
# and the plugin would wait for ever, so ask squeue instead; elsewhere the plugin's
# default (sacct). Override with --slurm-status-command sacct|squeue.
slurm-status-command: ?STATUS_COMMAND
# s before the first status check, and between checks after a job has finished (the
# plugin's default is 40, and it adds 10 s per check in which nothing finished, up to
# 180 s; cap_status_interval(5) above keeps checks at most 5 s apart)
slurm-init-seconds-before-status-checks: 2

# Grouped jobs: the jobs of a group run in one SLURM job, side by side up to `cores`
# CPUs, under one Snakemake (cluster.py: run_group_jobs_in_parallel), instead of one
# SLURM job and two Snakemake start-ups per rule. Two groups, because the merge of the
# shards and results/runs.parquet are made on the submitting host (local rules):
# `simulate` is everything before them (channels, learning, every simulation, the
# figures drawn from those alone, the power analysis); `summarise` everything that
# reads runs.parquet. A remote rule in neither group is a SLURM job of its own (the
# videos, which are not in the default target).
# Each reading of the sensitivity study gets its own two (READING__simulate, ...).
# A rule of `simulate` that comes to need runs.parquet makes Snakemake stop at once
# ("depends on rule(s) ... from outside the group"): move it to `summarise`.
groups: ?GROUPS
# how many independent parts of a group one SLURM job takes: all of them (100), so the
# quick and the full run are two SLURM jobs (lower it to spread a group over nodes)
group-components: ?GROUP_COMPONENTS

# Rules set threads, runtime (min) and mem_mb themselves; these cover any that do not.
# No partition: the cluster's default, unless $SHCSNAKE_SLURM_PARTITION names one (or
# pass --default-resources slurm_partition=NAME, with --cores N if its nodes are smaller).
default-resources:
  runtime: 60
  mem_mb: 2000
  ?if CHOSEN_PARTITION:
    slurm_partition: ?CHOSEN_PARTITION
