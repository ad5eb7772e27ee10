# Stage 9: Figures 4-10 and S1-S3, one job per figure. The files each reads come from
# shcsnake.cli.figures.FIGURE_INPUTS, the table the command itself reads them by; the
# config fields each reads come from FIGURE_READS, its rerun param (figure_reads). shcsnake
# figures writes the PDF beside the PNG.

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
