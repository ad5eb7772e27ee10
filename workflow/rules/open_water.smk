# Stage 2: obstacle-free swimming (paper §2.3.1), one job per controller.


rule simulate_open_water:
    input:
        weights=get_weights,
    output:
        runs=f"{RESULTS}/open_water/{{controller}}.parquet",
        series=f"{RESULTS}/open_water/{{controller}}_series.parquet",
    log:
        f"{LOGS}/open_water/{{controller}}.log",
    benchmark:
        f"{LOGS}/benchmarks/open_water/{{controller}}.tsv"
    conda:
        ENV
    threads: 1
    resources:
        runtime=30,
        mem_mb=2000,
    params:
        config=get_effective_config,
        weights=get_weights_arg,
        stage=stage_param("open_water"),
        version=VERSION,
    shell:
        "shcsnake experiment open_water --controller {wildcards.controller}"
        " --config {params.config} {params.weights}"
        " --out {output.runs} --series {output.series} > {log} 2>&1"
