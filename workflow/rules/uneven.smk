# Stage 5: the uneven channels (paper §2.3.3), one job per controller and shard of
# channels, merged per controller.


rule simulate_uneven_shard:
    input:
        channels=CHANNELS_IN,
        weights=get_weights,
    output:
        runs=f"{RESULTS}/uneven/{{controller}}/shard{{shard}}.parquet",
        series=f"{RESULTS}/uneven/{{controller}}/shard{{shard}}_series.parquet",
    log:
        f"{LOGS}/uneven/{{controller}}/shard{{shard}}.log",
    benchmark:
        f"{LOGS}/benchmarks/uneven/{{controller}}/shard{{shard}}.tsv"
    conda:
        ENV
    threads: 1
    resources:
        runtime=EXPERIMENTS["uneven"].runtime,
        mem_mb=2000,
    params:
        config=get_effective_config,
        weights=get_weights_arg,
        n_shards=lookup(dpath="uneven/shards", within=config),
        stage=stage_param("uneven"),
        version=VERSION,
    shell:
        "shcsnake experiment uneven --controller {wildcards.controller}"
        " --config {params.config} --channels {input.channels}"
        " --shard {wildcards.shard} --n-shards {params.n_shards} {params.weights}"
        " --out {output.runs} --series {output.series} > {log} 2>&1"


rule merge_uneven_shards:
    input:
        shards=get_uneven_shards,
    output:
        runs=f"{RESULTS}/uneven/{{controller}}.parquet",
    log:
        f"{LOGS}/uneven/{{controller}}.log",
    localrule: True
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        version=VERSION,
    shell:
        "shcsnake aggregate {input.shards} --out {output.runs} > {log} 2>&1"
