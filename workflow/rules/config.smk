# Stage 0: the effective config, the file every shcsnake command gets as --config.
#
# results/config/HASH.yaml: the config Snakemake validated (config/config.yaml merged
# with any --configfile or --config), named by its hash and written atomically, so a
# file of that name always holds that config and a second snakemake, whatever its
# config, cannot change what a running workflow reads (issue 12). Parsing writes
# nothing (not even a dry run's).
#
# It is a rule output (rule all lists it) that no rerun logic depends on: it is no
# job's input. A hash-named input would change every job's set of inputs at every
# config change, and Snakemake reruns a job whose set of inputs changed; a file of
# fixed name in between (ancient) either reruns every reader when it is rewritten or
# keeps the rule from running for a single target (measured with Snakemake 9.27,
# issue 29). What decides a rerun is each rule's params: (the config values it depends
# on). So that a job finds its file whatever ran before it (a single target after a
# config change, a workflow used as a module, whose onstart: handlers Snakemake does
# not run), every job gets with it the config's differences from the packaged one and
# writes the file itself when it is missing (get_effective_config in common.smk;
# shcsnake.config.ensure_effective_config: the same bytes, and only a config whose
# hash is its name).


rule effective_config:
    output:
        **outputs("effective_config", hash=CONFIG_HASH),
    log:
        logfile("effective_config", hash=CONFIG_HASH),
    priority: 100
    localrule: True
    run:
        write_text_atomic(output.config, effective_config_text(config))
        write_text_atomic(log[0], f"wrote {output.config}\n")
