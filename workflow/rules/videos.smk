# Supplementary Videos S1-S3 (shcsnake animate). Slow (1-2 min each), so they are not
# part of the default target: snakemake --cores 2 videos


rule animate_video:
    input:
        channels=CHANNELS,
        config=ancient(EFFECTIVE_CONFIG),
    output:
        f"results/videos/{{video}}.{VIDEO_EXT}",
    log:
        "logs/videos/{video}.log",
    conda:
        ENV
    threads: 1
    resources:
        runtime=30,
        mem_mb=4000,
    params:
        version=VERSION,
        physics=PHYSICS_HASH,
        channels=lambda wildcards, input: (
            f"--channels {input.channels} --channel 0"
            if wildcards.video == "uneven"
            else ""
        ),
    shell:
        "shcsnake animate {wildcards.video} --config {input.config}"
        " {params.channels} --out {output} --quiet > {log} 2>&1"


rule videos:
    input:
        expand("results/videos/{video}.{ext}", video=VIDEOS, ext=VIDEO_EXT),
