# Stages 2 and 4: the experiments run as one job per controller (obstacle-free swimming,
# paper §2.3.1; straight channels of every width, §2.3.2; and any other registered
# experiment that is not sharded, shcsnake.environments).


rule simulate:
    input:
        weights=get_weights,
    output:
        runs=f"{RESULTS}/{{experiment}}/{{controller}}.parquet",
        series=f"{RESULTS}/{{experiment}}/{{controller}}_series.parquet",
    log:
        f"{LOGS}/{{experiment}}/{{controller}}.log",
    benchmark:
        f"{LOGS}/benchmarks/{{experiment}}/{{controller}}.tsv"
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
