# Stage 8: Tables 4 (open water) and 5 (uneven channels), ours beside the paper's, and
# the energy accounts per experiment and controller (from the run rows alone).


rule make_tables:
    input:
        runs=RUNS,
        bca_v=stats_files(metrics=("v_avg",), names=("bca",)),
        bca_cot=stats_files(metrics=("cot",), names=("bca",)),
    output:
        **outputs("make_tables"),
    log:
        logfile("make_tables"),
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        stats=directory_of("bca_v", kind="input", up=2),
        out=directory_of("table4"),
        version=VERSION,
    shell:
        "shcsnake tables --runs {input.runs} --stats {params.stats}"
        " --out {params.out} > {log} 2>&1"


rule make_energy_table:
    input:
        runs=RUNS,
    output:
        **outputs("make_energy_table"),
    log:
        logfile("make_energy_table"),
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        out=directory_of("csv"),
        version=VERSION,
    shell:
        "shcsnake tables --runs {input.runs} --only energy"
        " --out {params.out} > {log} 2>&1"


rule make_scorecard:
    input:
        runs=RUNS,
        stats=stats_files(),
        weights=WEIGHTS_IN,
        channels=CHANNELS_IN,
        replicates=REPLICATE_CLAIMS,
    output:
        **outputs("make_scorecard"),
    log:
        logfile("make_scorecard"),
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        config=get_effective_config,
        stats=directory_of("stats", kind="input", up=2),
        reads=reads("scorecard", *CLAIM_CONFIG_READS),
        version=VERSION,
    shell:
        "shcsnake scorecard --runs {input.runs} --stats {params.stats}"
        " --weights {input.weights} --channels {input.channels}"
        " --replicates {input.replicates}"
        " --config {params.config} --out {output.md} > {log} 2>&1"
