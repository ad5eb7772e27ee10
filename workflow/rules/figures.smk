# Stage 9: Figures 4-10 and S1-S3, one job per figure; what each reads is listed in
# FIGURES (common.smk). shcsnake figures writes the PDF beside the PNG.

for fig, spec in FIGURES.items():

    rule:
        name:
            f"plot_{fig}"
        input:
            **spec["input"],
        output:
            png=report(
                f"results/figures/{fig}.png",
                caption=f"../report/{fig}.rst",
                category="Figures",
                subcategory=spec["subcategory"],
                labels={"figure": spec["label"]},
            ),
            pdf=f"results/figures/{fig}.pdf",
        log:
            f"logs/figures/{fig}.log",
        conda:
            ENV
        threads: 1
        resources:
            runtime=15,
            mem_mb=4000,
        params:
            **spec["params"],
            figure=fig,
            version=VERSION,
        shell:
            "shcsnake figures {params.figure} --results results"
            " --out {output.png} > {log} 2>&1"
