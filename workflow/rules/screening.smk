# The screening study (issue 31 §3 and §8, SPEC §12; docs/screening.md): Morris
# elementary effects (SALib) of the parameters the paper leaves open or states loosely
# on the uneven experiment's Table 5 quantities, and the share of points where each of
# the paper's ordering claims holds. `snakemake --cores 2 screening` (not in `all`).
#
# Each point of the design is a config (shcsnake.screening.point_configs: the base with
# the point's values and the screening's scale), given its own results tree
# results/screening/points/<point>/ by the readings' machinery: a stage whose key the
# point does not change comes from the tree that makes it (the channels of a step that
# moves no channel parameter, every learned controller's weights: the base's learned
# gait). Open water, the straight channels and the learning are never run per point.
#
# Every rule here is in the group `screening`, which the SLURM profile does not name:
# under workflow/profiles/slurm the whole study (one connected component) is one SLURM
# job, after the default tree's `simulate` group has learned the gait.


rule screening_design:
    output:
        **outputs("screening_design"),
    log:
        logfile("screening_design"),
    group:
        "screening"
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        config=get_effective_config,
        reads=SCREENING_READS,
        version=VERSION,
    shell:
        "shcsnake screening design --config {params.config} --out {output.design}"
        " > {log} 2>&1"


rule screening_channels:
    output:
        **outputs("screening_channels"),
    log:
        logfile("screening_channels"),
    group:
        "screening"
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        config=screening_config,
        stage=screening_stage("channels"),
        version=VERSION,
    shell:
        "shcsnake experiment uneven channels --config {params.config}"
        " --out {output.channels} > {log} 2>&1"


rule screening_point:
    input:
        channels=get_screening_channels,
        weights=get_screening_weights,
    output:
        **outputs("screening_point"),
    log:
        logfile("screening_point"),
    benchmark:
        benchfile("screening_point")
    group:
        "screening"
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        config=screening_config,
        weights=get_weights_arg,
        controllers=screening_controllers,
        stage=screening_stage("uneven"),
        version=VERSION,
    shell:
        "shcsnake screening point --config {params.config} --channels {input.channels}"
        " {params.weights} --controllers {params.controllers} --out {output.runs}"
        " > {log} 2>&1"


rule screening_collect:
    input:
        runs=get_screening_runs,
    output:
        **outputs("screening_collect"),
    log:
        logfile("screening_collect"),
    group:
        "screening"
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        config=get_effective_config,
        root=directory_of("points", up=2),
        reads=SCREENING_READS,
        readings=reads("aggregate"),
        version=VERSION,
    shell:
        "shcsnake screening collect --config {params.config} --runs {input.runs}"
        " --root {params.root} --out {output.points} > {log} 2>&1"


rule screening_report:
    input:
        design=rules.screening_design.output.design,
        points=rules.screening_collect.output.points,
    output:
        **outputs("screening_report"),
    log:
        logfile("screening_report"),
    group:
        "screening"
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        config=get_effective_config,
        out=directory_of("morris"),
        reads=SCREENING_READS,
        version=VERSION,
    shell:
        "shcsnake screening report --config {params.config} --design {input.design}"
        " --points {input.points} --out {params.out} > {log} 2>&1"


rule screening:
    input:
        rules.screening_report.output,
    localrule: True
