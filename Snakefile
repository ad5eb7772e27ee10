# shcsnake: the whole paper (Mohammadi, Rouse and Daltorio 2025) from one command.
#
#   snakemake --cores 2                                  full reproduction
#   snakemake --cores 2 --configfile config/quick.yaml   CI scale
#   snakemake --report reports/report.html               HTML report
#
# The DAG, the outputs and the profiles are described in docs/workflow.md.

import os

from snakemake.utils import min_version, validate

min_version("9.0")


# The paper's config; --configfile overlays (config/quick.yaml) are merged over it. The
# path is the Snakefile's own, so --directory elsewhere still finds it.
configfile: os.path.join(workflow.basedir, "config", "config.yaml")


validate(config, "workflow/schemas/config.schema.yaml")


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/config.smk"
include: "workflow/rules/channels.smk"
include: "workflow/rules/open_water.smk"
include: "workflow/rules/learning.smk"
include: "workflow/rules/straight.smk"
include: "workflow/rules/uneven.smk"
include: "workflow/rules/aggregate.smk"
include: "workflow/rules/stats.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/videos.smk"


localrules:
    all,
    videos,
    merge_uneven_shards,
    aggregate_runs,


rule all:
    default_target: True
    input:
        get_final_output(),
