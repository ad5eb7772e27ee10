# Stage 9: Figures 4-10 and S1-S3, one job per figure. The files each reads come from
# shcsnake.cli.figures.FIGURE_INPUTS, the table the command itself reads them by; the
# config fields each reads come from FIGURE_READS, its rerun param (figure_reads). shcsnake
# figures writes the PDF beside the PNG.

for fig, spec in FIGURES.items():

    rule:
        name:
            f"plot_{fig}"
        input:
            **figure_files(fig),
        output:
            png=report(
                f"{RESULTS}/figures/{fig}.png",
                caption=f"../report/{fig}.rst",
                category="Figures",
                subcategory=spec["subcategory"],
                labels={"figure": spec["label"]},
            ),
            pdf=f"{RESULTS}/figures/{fig}.pdf",
        log:
            f"{LOGS}/figures/{fig}.log",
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
