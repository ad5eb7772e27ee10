# Beyond the paper (issue 22): its §4 future work as an experiment. Seeded S and T
# channels, every configured controller in them (one job per controller and shard,
# like the uneven channels), statistics per channel type, the table, the figures and a
# report section. Its own target: snakemake --cores 2 future (not in `all`).


rule future_channels:
    output:
        channels=f"{FUTURE}/channels.parquet",
    log:
        f"{LOGS}/future/channels.log",
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        config=get_effective_config,
        stage=stage_param("future_channels"),
        version=VERSION,
    shell:
        "shcsnake future channels --config {params.config} --out {output.channels}"
        " > {log} 2>&1"


rule simulate_future_shard:
    input:
        channels=rules.future_channels.output.channels,
        weights=get_weights,
    output:
        runs=f"{FUTURE}/{{controller}}/shard{{shard}}.parquet",
        series=f"{FUTURE}/{{controller}}/shard{{shard}}_series.parquet",
    log:
        f"{LOGS}/future/{{controller}}/shard{{shard}}.log",
    benchmark:
        f"{LOGS}/benchmarks/future/{{controller}}/shard{{shard}}.tsv"
    conda:
        ENV
    threads: 1
    resources:
        runtime=EXPERIMENTS["future"].runtime,
        mem_mb=2000,
    params:
        config=get_effective_config,
        weights=get_weights_arg,
        n_shards=lookup(dpath="future/shards", within=config),
        stage=stage_param("future"),
        version=VERSION,
    shell:
        "shcsnake experiment future --controller {wildcards.controller}"
        " --config {params.config} --channels {input.channels}"
        " --shard {wildcards.shard} --n-shards {params.n_shards} {params.weights}"
        " --out {output.runs} --series {output.series} > {log} 2>&1"


rule report_future:
    input:
        channels=rules.future_channels.output.channels,
        runs=get_future_shards("runs"),
        series=get_future_shards("series"),
    output:
        runs=f"{FUTURE}/runs.parquet",
        table=report(
            f"{FUTURE}/table.csv",
            caption="../report/future_table.rst",
            category="Beyond the paper: S and T channels",
            labels={"item": "table"},
        ),
        md=f"{FUTURE}/table.md",
        tex=f"{FUTURE}/table.tex",
        kruskal=f"{FUTURE}/kruskal.txt",
        trajectories=report(
            f"{FUTURE}/figures/trajectories.png",
            caption="../report/future_trajectories.rst",
            category="Beyond the paper: S and T channels",
            labels={"item": "trajectories"},
        ),
        metrics=report(
            f"{FUTURE}/figures/metrics.png",
            caption="../report/future_metrics.rst",
            category="Beyond the paper: S and T channels",
            labels={"item": "velocity and COT"},
        ),
    log:
        f"{LOGS}/future/report.log",
    conda:
        ENV
    threads: 1
    resources:
        runtime=30,
        mem_mb=4000,
    params:
        config=get_effective_config,
        out=directory_of("table"),
        stats=lookup(dpath="stats", within=config),
        controllers=FUTURE_CONTROLLERS,
        version=VERSION,
    shell:
        "shcsnake future report --config {params.config} --channels {input.channels}"
        " --runs {input.runs} --series {input.series} --out {params.out} > {log} 2>&1"


rule future:
    input:
        rules.report_future.output,
    localrule: True
