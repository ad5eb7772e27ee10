# Stage 6: every run row of the study in one tidy table with provenance (SPEC §8): v_avg
# and the COTs evaluated under the config's metric readings (Eqs. 19-20), the config
# hash of the rows recorded. So it depends on the metrics section alone.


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
        config=get_effective_config,
        metrics=section_json("metrics"),
        version=VERSION,
    shell:
        "shcsnake aggregate {input.runs} --config {params.config}"
        " --out {output.runs} > {log} 2>&1"
