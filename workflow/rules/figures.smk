# Stage 9: the figures, one job per figure of shcsnake.figures.registry.FIGURES, the
# table the command itself reads: the files each reads (figure_files), the config fields
# (its rerun param, figure_reads) and its report grouping. shcsnake figures writes the
# PDF beside the PNG.

for fig in FIGURES:

    rule:
        name:
            f"plot_{fig}"
        input:
            **figure_files(fig),
        output:
            **outputs(f"plot_{fig}"),
        log:
            logfile(f"plot_{fig}"),
        conda:
            ENV
        threads: 1
        resources:
            runtime=15,
            mem_mb=4000,
        params:
            reads=figure_reads(fig),
            config=get_effective_config,
            figure=fig,
            results=figure_results(fig),
            version=VERSION,
        shell:
            "shcsnake figures {params.figure} --results {params.results}"
            " --config {params.config} --out {output.png} > {log} 2>&1"
