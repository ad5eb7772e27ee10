# Local profile: snakemake --profile workflow/profiles/default
# (with the Snakefile at the repository root it is not picked up implicitly).
cores: 2                 # this machine; raise on a bigger one (or pass --cores N)
printshellcmds: true
rerun-incomplete: true   # redo jobs an interrupted run left half-done
keep-going: false        # stop at the first failing job
latency-wait: 5          # s to wait for outputs to appear
show-failed-logs: true
# Snakemake 9 starts one rate-limiter Timer thread per job submitted within the
# window and these pile up over a long run (43 % of a core by job 395 of the study
# run with the default 100/1s); a wider window keeps the scheduler's own cost flat.
max-jobs-per-timespan: "1000/10s"
