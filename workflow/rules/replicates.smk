# Stage 5b: replicated channel draws (SPEC §11). Draw 0 is the study's own channels and
# uneven runs; draws 1 ... replicates - 1 redraw the channels and every uneven-channel
# noise stream from their own root seed (shcsnake.replicates.draw_seed), one job per
# draw and controller. Each draw's claims and Table 5 are evaluated beside the study's
# other runs, then stacked for the scorecard's verdicts over draws and Figure R1.


rule generate_replicate_channels:
    output:
        channels=f"{RESULTS}/{layout.draw('{draw}', layout.CHANNELS)}",
    log:
        f"{LOGS}/replicates/{{draw}}/channels.log",
    benchmark:
        f"{LOGS}/benchmarks/replicates/{{draw}}/channels.tsv"
    wildcard_constraints:
        draw=r"[1-9]\d*",
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        config=get_effective_config,
        n=lookup(dpath="uneven/n_channels", within=config),
        seed=get_draw_seed,
        stage=stage_param("channels"),
        version=VERSION,
    shell:
        "shcsnake channels --n {params.n} --seed {params.seed}"
        " --config {params.config} --out {output.channels} > {log} 2>&1"


rule simulate_replicate:
    input:
        channels=result(layout.draw("{draw}", layout.CHANNELS)),
        weights=get_weights,
    output:
        runs=f"{RESULTS}/{layout.draw('{draw}', layout.runs('uneven', '{controller}'))}",
    log:
        f"{LOGS}/replicates/{{draw}}/{{controller}}.log",
    benchmark:
        f"{LOGS}/benchmarks/replicates/{{draw}}/{{controller}}.tsv"
    wildcard_constraints:
        draw=r"[1-9]\d*",
    conda:
        ENV
    threads: 2
    resources:
        runtime=240,
        mem_mb=2000,
    params:
        config=get_effective_config,
        weights=get_weights_arg,
        seed=get_draw_seed,
        stage=stage_param("replicate"),
        version=VERSION,
    shell:
        "shcsnake experiment uneven --controller {wildcards.controller}"
        " --config {params.config} --seed {params.seed} --channels {input.channels}"
        " --threads {threads} {params.weights} --out {output.runs} --quiet"
        " > {log} 2>&1"


rule summarise_replicate:
    input:
        unpack(get_draw_inputs),
        runs=RUNS,
        weights=WEIGHTS_IN,
    output:
        claims=f"{RESULTS}/replicates/{{draw}}/claims.csv",
        table5=f"{RESULTS}/replicates/{{draw}}/table5.csv",
    log:
        f"{LOGS}/replicates/{{draw}}/summary.log",
    benchmark:
        f"{LOGS}/benchmarks/replicates/{{draw}}/summary.tsv"
    conda:
        ENV
    threads: 1
    resources:
        runtime=30,
        mem_mb=2000,
    params:
        config=get_effective_config,
        out=directory_of("claims"),
        claims=CLAIM_READS,
        readings=metric_readings(),
        stats=section_json("stats", drop=()),
        version=VERSION,
    shell:
        "shcsnake replicates draw --draw {wildcards.draw} --config {params.config}"
        " --runs {input.runs} --uneven {input.uneven} --channels {input.channels}"
        " --weights {input.weights} --out {params.out} > {log} 2>&1"


rule collect_replicates:
    input:
        claims=expand(f"{RESULTS}/replicates/{{draw}}/claims.csv", draw=DRAWS),
        table5=expand(f"{RESULTS}/replicates/{{draw}}/table5.csv", draw=DRAWS),
    output:
        claims=f"{RESULTS}/replicates/claims.csv",
        table5=report(
            f"{RESULTS}/replicates/table5.csv",
            caption="../report/replicates.rst",
            category="Tables",
            subcategory="Uneven channels",
            labels={"table": "Table 5 over channel draws"},
        ),
        spread=f"{RESULTS}/replicates/table5_spread.csv",
    log:
        f"{LOGS}/replicates/collect.log",
    conda:
        ENV
    threads: 1
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        draws=lambda wildcards, input: [os.path.dirname(p) for p in input.claims],
        out=directory_of("claims"),
        version=VERSION,
    shell:
        "shcsnake replicates collect {params.draws} --out {params.out} > {log} 2>&1"
