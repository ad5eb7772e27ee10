# Stage 6: every run row of the study in one tidy table with provenance (SPEC §8).


rule aggregate_runs:
    input:
        config=ancient(EFFECTIVE_CONFIG),
        runs=get_run_tables(),
    output:
        runs=RUNS,
    log:
        "logs/aggregate/runs.log",
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=4000,
    params:
        config_hash=CONFIG_HASH,
        version=VERSION,
    shell:
        "shcsnake aggregate {input.runs} --config {input.config}"
        " --out {output.runs} > {log} 2>&1"
