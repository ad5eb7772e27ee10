# Stage 7: Kruskal-Wallis, Dunn-Sidak and BCa intervals over the uneven-channel runs
# (SPEC §7), one job per metric (v_avg, cot).


rule compute_stats:
    input:
        runs=RUNS,
    output:
        kruskal=f"{RESULTS}/stats/{{metric}}/kruskal.csv",
        dunn=f"{RESULTS}/stats/{{metric}}/dunn.csv",
        bca=f"{RESULTS}/stats/{{metric}}/bca.csv",
    log:
        "logs/stats/{metric}.log",
    conda:
        ENV
    threads: 1
    resources:
        runtime=30,
        mem_mb=2000,
    params:
        out=directory_of("bca"),
        query=STATS_QUERY,
        seed=lookup(dpath="seed", within=config),
        n_resamples=lookup(dpath="stats/n_resamples", within=config),
        confidence=lookup(dpath="stats/confidence", within=config),
        alpha=lookup(dpath="stats/alpha", within=config),
        version=VERSION,
    shell:
        "shcsnake stats {input.runs} --query {params.query:q}"
        " --value {wildcards.metric} --group controller --seed {params.seed}"
        " --n-resamples {params.n_resamples} --confidence {params.confidence}"
        " --alpha {params.alpha} --out {params.out} > {log} 2>&1"
