# Stages 1, 2, 4 and 5: every registered experiment (shcsnake.environments: open water,
# paper §2.3.1; straight channels of every width, §2.3.2; the uneven channels, §2.3.3;
# beyond the paper the bend and junction channels, `bends`; and any a plugin adds),
# its rules emitted from the output contract (shcsnake.layout.stage_table):
#
# - `simulate`: an unsharded experiment, one job per controller;
# - `generate_<stage>`: a channel experiment's seeded channels (the uneven channels'
#   stage is `channels`);
# - `simulate_<name>_shard`: a sharded (channel) experiment, one job per controller
#   and shard of its channels, and `merge_<name>_shards` its shards per controller
#   (an experiment of the study: the merged tables go into results/runs.parquet);
# - `report_<name>`: the report of an experiment that has its own (statistics, table,
#   figures), and `<name>`, the target of one outside the study (snakemake bends).


rule simulate:
    input:
        weights=get_weights,
    output:
        **outputs("simulate"),
    log:
        logfile("simulate"),
    benchmark:
        benchfile("simulate")
    wildcard_constraints:
        experiment="|".join(UNSHARDED_EXPERIMENTS),
    conda:
        ENV
    threads: 1
    resources:
        runtime=get_experiment_runtime,
        mem_mb=2000,
    params:
        config=get_effective_config,
        weights=get_weights_arg,
        stage=get_experiment_stage,
        version=VERSION,
    shell:
        "shcsnake experiment {wildcards.experiment} --controller {wildcards.controller}"
        " --config {params.config} {params.weights}"
        " --out {output.runs} --series {output.series} > {log} 2>&1"


for exp in [e for e in EXPERIMENTS.values() if e.needs_channels]:
    channels_rule = f"generate_{exp.channels_stage}"

    rule:
        name:
            channels_rule
        output:
            **outputs(channels_rule),
        log:
            logfile(channels_rule),
        benchmark:
            benchfile(channels_rule)
        conda:
            ENV
        threads: 1
        resources:
            runtime=10,
            mem_mb=1000,
        params:
            config=get_effective_config,
            experiment=exp.name,
            stage=stage_param(exp.channels_stage),
            version=VERSION,
        shell:
            "shcsnake experiment {params.experiment} channels --config {params.config}"
            " --out {output.channels} > {log} 2>&1"


for exp in [e for e in EXPERIMENTS.values() if e.sharded]:
    shard_rule = f"simulate_{exp.name}_shard"

    rule:
        name:
            shard_rule
        input:
            channels=channels_in(exp),
            weights=get_weights,
        output:
            **outputs(shard_rule),
        log:
            logfile(shard_rule),
        benchmark:
            benchfile(shard_rule)
        conda:
            ENV
        threads: 1
        resources:
            runtime=exp.runtime,
            mem_mb=2000,
        params:
            config=get_effective_config,
            experiment=exp.name,
            weights=get_weights_arg,
            n_shards=len(shards(exp)),
            stage=stage_param(exp.name),
            version=VERSION,
        shell:
            "shcsnake experiment {params.experiment} --controller {wildcards.controller}"
            " --config {params.config} --channels {input.channels}"
            " --shard {wildcards.shard} --n-shards {params.n_shards} {params.weights}"
            " --out {output.runs} --series {output.series} > {log} 2>&1"


for exp in [e for e in EXPERIMENTS.values() if e.sharded and e.in_study]:
    merge_rule = f"merge_{exp.name}_shards"

    rule:
        name:
            merge_rule
        input:
            shards=get_shards(exp),
        output:
            **outputs(merge_rule),
        log:
            logfile(merge_rule),
        localrule: True
        conda:
            ENV
        threads: 1
        resources:
            runtime=10,
            mem_mb=2000,
        params:
            config=get_effective_config,
            experiment=exp.name,
            reads=reads("merge"),
            version=VERSION,
        shell:
            "shcsnake experiment {params.experiment} merge --config {params.config}"
            " --runs {input.shards} --out {output.runs} > {log} 2>&1"


for exp in [e for e in EXPERIMENTS.values() if e.reported]:
    report_rule = f"report_{exp.name}"

    rule:
        name:
            report_rule
        input:
            channels=[channels_in(exp)] if exp.needs_channels else [],
            runs=experiment_runs(exp),
            series=experiment_runs(exp, "series"),
        output:
            **outputs(report_rule),
        log:
            logfile(report_rule),
        conda:
            ENV
        threads: 1
        resources:
            runtime=30,
            mem_mb=4000,
        params:
            config=get_effective_config,
            experiment=exp.name,
            channels=lambda wildcards, input: (
                f"--channels {input.channels}" if input.channels else ""
            ),
            out=directory_of("runs"),
            reads=reads("report", section=exp.config_section),
            version=VERSION,
        shell:
            "shcsnake experiment {params.experiment} report --config {params.config}"
            " {params.channels} --runs {input.runs} --series {input.series}"
            " --out {params.out} > {log} 2>&1"


for exp in [e for e in EXPERIMENTS.values() if not e.in_study]:

    rule:
        name:
            exp.name
        input:
            experiment_outputs([exp]),
        localrule: True
