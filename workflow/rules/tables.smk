# Stage 8: Tables 4 (open water) and 5 (uneven channels), ours beside the paper's, and
# the energy accounts per experiment and controller (from the run rows alone).


rule make_tables:
    input:
        runs=RUNS,
        bca_v=stats_files(metrics=("v_avg",), names=("bca",)),
        bca_cot=stats_files(metrics=("cot",), names=("bca",)),
    output:
        table4=report(
            f"{RESULTS}/tables/table4.csv",
            caption="../report/table4.rst",
            category="Tables",
            subcategory="Open water",
            labels={"table": "Table 4"},
        ),
        table4_md=f"{RESULTS}/tables/table4.md",
        table4_tex=f"{RESULTS}/tables/table4.tex",
        table5=report(
            f"{RESULTS}/tables/table5.csv",
            caption="../report/table5.rst",
            category="Tables",
            subcategory="Uneven channels",
            labels={"table": "Table 5"},
        ),
        table5_md=f"{RESULTS}/tables/table5.md",
        table5_tex=f"{RESULTS}/tables/table5.tex",
    log:
        f"{LOGS}/tables/tables.log",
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
        csv=report(
            f"{RESULTS}/tables/energy.csv",
            caption="../report/energy.rst",
            category="Tables",
            subcategory="Energy accounts",
            labels={"table": "Energy accounts"},
        ),
        md=f"{RESULTS}/tables/energy.md",
        tex=f"{RESULTS}/tables/energy.tex",
    log:
        f"{LOGS}/tables/energy.log",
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
        md=report(
            f"{RESULTS}/fidelity.md",
            caption="../report/fidelity.rst",
            category="Fidelity",
            labels={"table": "Scorecard"},
        ),
        csv=f"{RESULTS}/fidelity.csv",
    log:
        f"{LOGS}/tables/scorecard.log",
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        config=get_effective_config,
        stats=directory_of("stats", kind="input", up=2),
        claims=CLAIM_READS,
        uneven=section_json("uneven"),
        version=VERSION,
    shell:
        "shcsnake scorecard --runs {input.runs} --stats {params.stats}"
        " --weights {input.weights} --channels {input.channels}"
        " --replicates {input.replicates}"
        " --config {params.config} --out {output.md} > {log} 2>&1"
