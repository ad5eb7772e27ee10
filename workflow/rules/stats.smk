# Stage 7: Kruskal-Wallis, Dunn-Sidak and BCa intervals over the uneven-channel runs
# (SPEC §7), one job per metric (v_avg, cot).


rule compute_stats:
    input:
        config=ancient(EFFECTIVE_CONFIG),
        runs=RUNS,
    output:
        kruskal="results/stats/{metric}/kruskal.csv",
        dunn="results/stats/{metric}/dunn.csv",
        bca="results/stats/{metric}/bca.csv",
    log:
        "logs/stats/{metric}.log",
    conda:
        ENV
    threads: 1
    resources:
        runtime=30,
        mem_mb=2000,
    params:
        out=lambda wildcards, output: os.path.dirname(output.bca),
        query=STATS_QUERY,
        seed=lookup(dpath="seed", within=config),
        n_resamples=lookup(dpath="stats/n_resamples", within=config),
        stats=section_json("stats"),
        version=VERSION,
    shell:
        "shcsnake stats {input.runs} --query {params.query:q}"
        " --value {wildcards.metric} --group controller --seed {params.seed}"
        " --n-resamples {params.n_resamples} --config {input.config}"
        " --out {params.out} > {log} 2>&1"
