# Supplementary Videos S1-S3 (shcsnake animate). Slow (1-2 min each), so they are not
# part of the default target: snakemake --cores 2 videos. The format is the config's
# videos.format (gif by default; mp4 needs ffmpeg).


rule animate_video:
    input:
        channels=CHANNELS_IN,
    output:
        f"{RESULTS}/videos/{{video}}.{VIDEO_FORMAT}",
    log:
        f"{LOGS}/videos/{{video}}.log",
    conda:
        ENV
    threads: 1
    resources:
        runtime=30,
        mem_mb=4000,
    params:
        config=get_effective_config,
        version=VERSION,
        seed=lookup(dpath="seed", within=config),
        stage=get_video_stage,
        channels=lambda wildcards, input: (
            f"--channels {input.channels} --channel 0"
            if wildcards.video == "uneven"
            else ""
        ),
    shell:
        "shcsnake animate {wildcards.video} --config {params.config}"
        " {params.channels} --out {output} --quiet > {log} 2>&1"


rule videos:
    input:
        expand(f"{RESULTS}/videos/{{video}}.{VIDEO_FORMAT}", video=VIDEOS),
    localrule: True
