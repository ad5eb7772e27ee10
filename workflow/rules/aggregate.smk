# Stage 6: every run row of the study in one tidy table with provenance (SPEC §8), with
# v_avg and the COTs evaluated under the config's metric readings (Eqs. 19-20) from the
# integrals the run rows keep: a metrics reading reruns no simulation.


rule aggregate_runs:
    input:
        runs=get_run_tables(),
    output:
        **outputs("aggregate_runs"),
    log:
        logfile("aggregate_runs"),
    localrule: True
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=4000,
    params:
        config=get_effective_config,
        reads=reads("aggregate"),
        version=VERSION,
    shell:
        "shcsnake aggregate {input.runs} --config {params.config}"
        " --out {output.runs} > {log} 2>&1"
