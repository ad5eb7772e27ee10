# Supplementary Videos S1-S3 (shcsnake animate). Slow (1-2 min each), so they are not
# part of the default target: snakemake --cores 2 videos. The format is the config's
# videos.format (gif by default; mp4 needs ffmpeg).


rule animate_video:
    input:
        channels=CHANNELS_IN,
    output:
        **outputs("animate_video", format=VIDEO_FORMAT),
    log:
        logfile("animate_video"),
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
        " {params.channels} --out {output.video} --quiet > {log} 2>&1"


rule videos:
    input:
        [
            output_path("animate_video", "video", video=v, format=VIDEO_FORMAT)
            for v in VIDEOS
        ],
    localrule: True
