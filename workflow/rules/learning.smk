# Stage 3: finite-difference gradient descent on the SHC weights (paper §2.2.6).


rule learn_weights:
    input:
        config=ancient(EFFECTIVE_CONFIG),
    output:
        iterations=ITERATIONS,
        weights="results/learning/weights.json",
    log:
        "logs/learning/learn.log",
    conda:
        ENV
    threads: 4
    resources:
        runtime=240,
        mem_mb=4000,
    params:
        out=lambda wildcards, output: os.path.dirname(output.weights),
        iterations=lookup(dpath="learning/max_iterations", within=config),
        seed=lookup(dpath="seed", within=config),
        physics=PHYSICS_HASH,
        learning=section_json("learning", drop=("weights_file",)),
        version=VERSION,
    shell:
        "shcsnake learn --config {input.config} --out {params.out}"
        " --iterations {params.iterations} --workers {threads} > {log} 2>&1"
