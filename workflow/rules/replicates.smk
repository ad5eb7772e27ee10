# Stage 5b: replicated channel draws (SPEC §11) of the replicated experiment (the
# uneven channels, REPLICATED). Draw 0 is the study's own channels and runs; draws
# 1 ... replicates - 1 redraw the channels and every noise stream of its runs from
# their own root seed (shcsnake.replicates.draw_seed), one job per draw and controller. Each draw's claims and Table 5 are evaluated beside the study's
# other runs, then stacked for the scorecard's verdicts over draws and Figure R1.


rule generate_replicate_channels:
    output:
        **outputs("generate_replicate_channels"),
    log:
        logfile("generate_replicate_channels"),
    benchmark:
        benchfile("generate_replicate_channels")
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
        experiment=REPLICATED,
        seed=get_draw_seed,
        stage=stage_param(EXPERIMENTS[REPLICATED].channels_stage),
        version=VERSION,
    shell:
        "shcsnake experiment {params.experiment} channels --config {params.config}"
        " --seed {params.seed} --out {output.channels} > {log} 2>&1"


rule simulate_replicate:
    input:
        channels=result(layout.draw("{draw}", layout.channels(REPLICATED))),
        weights=get_weights,
    output:
        **outputs("simulate_replicate"),
    log:
        logfile("simulate_replicate"),
    benchmark:
        benchfile("simulate_replicate")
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
        experiment=REPLICATED,
        weights=get_weights_arg,
        seed=get_draw_seed,
        stage=stage_param("replicate"),
        version=VERSION,
    shell:
        "shcsnake experiment {params.experiment} --controller {wildcards.controller}"
        " --config {params.config} --seed {params.seed} --channels {input.channels}"
        " --threads {threads} {params.weights} --out {output.runs} --quiet"
        " > {log} 2>&1"


rule summarise_replicate:
    input:
        unpack(get_draw_inputs),
        runs=RUNS,
        weights=WEIGHTS_IN,
    output:
        **outputs("summarise_replicate"),
    log:
        logfile("summarise_replicate"),
    benchmark:
        benchfile("summarise_replicate")
    conda:
        ENV
    threads: 1
    resources:
        runtime=30,
        mem_mb=2000,
    params:
        config=get_effective_config,
        out=directory_of("claims"),
        reads=reads("replicate_summary", *CLAIM_CONFIG_READS),
        version=VERSION,
    shell:
        "shcsnake replicates draw --draw {wildcards.draw} --config {params.config}"
        " --runs {input.runs} --uneven {input.uneven} --channels {input.channels}"
        " --weights {input.weights} --out {params.out} > {log} 2>&1"


rule collect_replicates:
    input:
        claims=[output_path("summarise_replicate", "claims", draw=d) for d in DRAWS],
        table5=[output_path("summarise_replicate", "table5", draw=d) for d in DRAWS],
    output:
        **outputs("collect_replicates"),
    log:
        logfile("collect_replicates"),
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
