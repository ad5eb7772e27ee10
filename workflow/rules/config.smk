# Stage 0: the effective config, the file every shcsnake command gets as --config.
#
# It is written when the jobs start, by the Snakemake process that runs them and holds
# the lock (onstart: never on a dry run), under a name that is the config's hash. So a
# second snakemake started meanwhile, whatever its config, cannot change what a running
# workflow reads, and no job reads a config it was not planned with.
#
# It is not a rule output on purpose: every job would depend on it, and Snakemake does
# not look at the params of jobs downstream of one it reruns, so a config change would
# rerun that rule and nothing else. What decides a rerun is each rule's params: (the
# config values it depends on).


onstart:
    for path, cfg in EFFECTIVE_CONFIGS.items():
        write_effective_config(path, cfg)
