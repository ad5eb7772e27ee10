# Stage 1: the seeded uneven channels (SPEC §4), one table of wall vertices.


rule generate_channels:
    output:
        channels=CHANNELS,
    log:
        f"{LOGS}/channels/uneven.log",
    benchmark:
        f"{LOGS}/benchmarks/channels/uneven.tsv"
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        config=get_effective_config,
        n=lookup(dpath="uneven/n_channels", within=config),
        seed=lookup(dpath="seed", within=config),
        stage=stage_param("channels"),
        version=VERSION,
    shell:
        "shcsnake channels --n {params.n} --seed {params.seed}"
        " --config {params.config} --out {output.channels} > {log} 2>&1"
