# Stage 3: finite-difference gradient descent on the SHC weights (paper §2.2.6).


rule learn_weights:
    output:
        **outputs("learn_weights"),
    log:
        logfile("learn_weights"),
    benchmark:
        benchfile("learn_weights")
    # the longest job, and the learned controllers wait for it: start it first
    priority: 10
    conda:
        ENV
    threads: 4
    resources:
        runtime=240,
        mem_mb=4000,
    params:
        config=get_effective_config,
        out=directory_of("weights"),
        iterations=lookup(dpath="learning/max_iterations", within=config),
        stage=stage_param("learning"),
        version=VERSION,
    shell:
        "shcsnake learn --config {params.config} --out {params.out}"
        " --iterations {params.iterations} --workers {threads} > {log} 2>&1"
