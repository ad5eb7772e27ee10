# Stage 8: Tables 4 (open water) and 5 (uneven channels), ours beside the paper's.


rule make_tables:
    input:
        runs=RUNS,
        stats=stats_files(),
    output:
        table4=report(
            "results/tables/table4.csv",
            caption="../report/table4.rst",
            category="Tables",
            subcategory="Open water",
            labels={"table": "Table 4"},
        ),
        table4_md="results/tables/table4.md",
        table4_tex="results/tables/table4.tex",
        table5=report(
            "results/tables/table5.csv",
            caption="../report/table5.rst",
            category="Tables",
            subcategory="Uneven channels",
            labels={"table": "Table 5"},
        ),
        table5_md="results/tables/table5.md",
        table5_tex="results/tables/table5.tex",
    log:
        "logs/tables/tables.log",
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        version=VERSION,
    shell:
        "shcsnake tables --runs {input.runs} --stats results/stats"
        " --out results/tables > {log} 2>&1"


rule make_scorecard:
    input:
        runs=RUNS,
        stats=stats_files(),
        weights=WEIGHTS_FILE,
        channels=CHANNELS,
        config=ancient(EFFECTIVE_CONFIG),
    output:
        md=report(
            "results/fidelity.md",
            caption="../report/fidelity.rst",
            category="Fidelity",
            labels={"table": "Scorecard"},
        ),
        csv="results/fidelity.csv",
    log:
        "logs/tables/scorecard.log",
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        version=VERSION,
        config_hash=CONFIG_HASH,
    shell:
        "shcsnake scorecard --results results --config {input.config}"
        " --out {output.md} > {log} 2>&1"
