# Stage 4: straight channels of every width (paper §2.3.2), one job per controller.


rule simulate_straight:
    input:
        weights=get_weights,
    output:
        runs=f"{RESULTS}/straight/{{controller}}.parquet",
        series=f"{RESULTS}/straight/{{controller}}_series.parquet",
    log:
        f"{LOGS}/straight/{{controller}}.log",
    benchmark:
        f"{LOGS}/benchmarks/straight/{{controller}}.tsv"
    conda:
        ENV
    threads: 1
    resources:
        runtime=60,
        mem_mb=2000,
    params:
        config=get_effective_config,
        weights=get_weights_arg,
        stage=stage_param("straight"),
        version=VERSION,
    shell:
        "shcsnake experiment straight --controller {wildcards.controller}"
        " --config {params.config} {params.weights}"
        " --out {output.runs} --series {output.series} > {log} 2>&1"
