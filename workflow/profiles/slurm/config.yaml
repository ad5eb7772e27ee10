__use_yte__: true
__definitions__:
  - |
    import importlib.util, sys
    from pathlib import Path
    def _profile_dir():
        # Snakemake's profile reader holds the profile's directory as `profile_dir`
        frame = sys._getframe()
        while frame is not None:
            if isinstance(frame.f_locals.get("profile_dir"), Path):
                return frame.f_locals["profile_dir"]
            frame = frame.f_back
        return Path("workflow/profiles/slurm")
    _spec = importlib.util.spec_from_file_location(
        "shcsnake_slurm_cluster", _profile_dir() / "cluster.py"
    )
    cluster = importlib.util.module_from_spec(_spec)
    _spec.loader.exec_module(cluster)
    cluster.use_sbatch_check()
    cluster.run_group_jobs_in_parallel()
    cluster.cap_status_interval(10)
    cluster.show_group_job_errors()
    PARTITION = cluster.partition()
    MAX_CPUS = cluster.max_cpus()
    STATUS_COMMAND = cluster.status_command()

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
# plugin adds 10 s per check in which nothing finished, up to 180 s; its default is 40)
slurm-init-seconds-before-status-checks: 5

# Grouped jobs: each group's jobs run in one SLURM job (one snakemake start-up instead
# of one per rule), in parallel up to `cores`. group-components: how many independent
# parts of a group go into one SLURM job (the quick and the full run: all of them).
groups:
  generate_channels: sims
  learn_weights: sims
  simulate_open_water: sims
  simulate_straight: sims
  simulate_uneven_shard: sims
  compute_stats: post
  make_tables: post
  make_scorecard: post
  plot_fig04: post
  plot_fig05: post
  plot_fig06: post
  plot_fig07: post
  plot_fig08: post
  plot_fig09: post
  plot_fig10: post
  plot_figS1: post
  plot_figS2: post
  plot_figS3: post
group-components:
  sims: 100
  post: 100

# Rules set threads, runtime (min) and mem_mb themselves; these cover any that do not.
# No partition: the cluster's default, unless $SHCSNAKE_SLURM_PARTITION names one (or
# pass --default-resources slurm_partition=NAME, with --cores N if its nodes are smaller).
default-resources:
  runtime: 60
  mem_mb: 2000
  ?if PARTITION and cluster.PARTITION_ENV in cluster.os.environ:
    slurm_partition: ?PARTITION
