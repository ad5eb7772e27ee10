# The sensitivity study (SPEC §10): the pipeline under every reading of the paper's
# ambiguous words, config/readings/<name>.yaml, each into results/readings/<name>/, and
# the claims x readings matrix. `snakemake --cores 2 sensitivity`.
#
# Each reading is the same pipeline (../pipeline.smk) used as a module with the
# reading's config. Its `tree` section (shcsnake.readings.tree_configs) sends every stage
# the reading cannot change to the first tree that makes it (the default tree, then the
# readings in name order), so those jobs run once for all.

# The repository's config/readings/, found from this file (a workflow used as a module
# from a local path finds it too; one fetched from a remote has no readings to list).
READINGS_DIR = os.path.join(
    str(workflow.current_basedir), "..", "..", "config", "readings"
)
READINGS = (
    tree_configs(config, load_readings(READINGS_DIR), RESULTS)
    if os.path.isdir(READINGS_DIR)
    else {}
)

for reading_name, reading_config in READINGS.items():
    # each reading's module has its own rule effective_config (its config and marker)
    reading_prefix = f"{reading_name}__"

    module:
        name: reading_name
        snakefile:
            "../pipeline.smk"
        config:
            reading_config

    use rule * from reading_name as reading_prefix*


rule sensitivity:
    input:
        reading_inputs(READINGS),
    output:
        **outputs("sensitivity"),
    log:
        logfile("sensitivity"),
    localrule: True
    conda:
        ENV
    params:
        readings=" ".join(f"{n}={t}" for n, t in reading_trees(READINGS).items()),
        out=directory_of("claims"),
        version=VERSION,
    shell:
        "shcsnake sensitivity --readings {params.readings} --out {params.out}"
        " > {log} 2>&1"
