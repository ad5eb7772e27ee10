# Stage 7: Kruskal-Wallis, Dunn-Sidak and BCa intervals over the uneven-channel runs
# (SPEC §7), one job per metric (v_avg, cot).


rule compute_stats:
    input:
        runs=RUNS,
    output:
        **outputs("compute_stats"),
    log:
        logfile("compute_stats"),
    benchmark:
        benchfile("compute_stats")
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


# The a priori sample size of §2.3.3 (one-way ANOVA, G*Power's calculation) from the
# config's stats.power_* keys, one group per uneven-channel controller.
rule power_analysis:
    output:
        **outputs("power_analysis"),
    log:
        logfile("power_analysis"),
    benchmark:
        benchfile("power_analysis")
    conda:
        ENV
    threads: 1
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        config=get_effective_config,
        reads=reads("power"),
        version=VERSION,
    shell:
        "shcsnake power --config {params.config} --out {output.power} > {log} 2>&1"
