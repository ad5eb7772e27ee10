# SLURM profile: snakemake --profile workflow/profiles/slurm
# Needs the executor plugin: pip install snakemake-executor-plugin-slurm
# (or pip install -e '.[slurm]'). Set slurm_partition (and slurm_account if your site
# requires one) before use. Rules set threads, runtime (min) and mem_mb themselves;
# these are the defaults for any rule that does not; threads become --cpus-per-task.
executor: slurm
jobs: 100                # at most this many jobs queued or running at once
printshellcmds: true
rerun-incomplete: true
keep-going: false
latency-wait: 60         # s; shared filesystems are slow to show new files
retries: 1               # resubmit a failed job once (e.g. a node failure)
default-resources:
  slurm_partition: "<partition>"
  # slurm_account: "<account>"
  runtime: 60
  mem_mb: 2000
