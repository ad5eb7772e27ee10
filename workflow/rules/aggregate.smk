# Stage 6: every run row of the study in one tidy table with provenance (SPEC §8). The
# table records the config hash of its rows, so it depends on no config value itself.


rule aggregate_runs:
    input:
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
        version=VERSION,
    shell:
        "shcsnake aggregate {input.runs} --out {output.runs} > {log} 2>&1"
