# shcsnake: the whole paper (Mohammadi, Rouse and Daltorio 2025) from one command.
#
#   snakemake --cores 2                                  full reproduction
#   snakemake --cores 2 --configfile config/quick.yaml   CI scale
#   snakemake --cores 2 sensitivity                      every reading of the paper
#   snakemake --report reports/report.html               HTML report
#
# The DAG, the outputs and the profiles are described in docs/workflow.md.

import os

from snakemake.utils import min_version, validate

from shcsnake.config import coerce_exponent_floats

min_version("9.0")


# The paper's config; --configfile overlays (config/quick.yaml) are merged over it. The
# path is the Snakefile's own, so --directory elsewhere still finds it.
configfile: os.path.join(workflow.basedir, "config", "config.yaml")


# Snakemake reads YAML 1.1, where 1e-9 (no dot) is a string; shcsnake reads a number.
config.update(coerce_exponent_floats(config))
validate(config, "workflow/schemas/config.schema.yaml")


report: "workflow/report/workflow.rst"


include: "workflow/pipeline.smk"
include: "workflow/rules/sensitivity.smk"


rule all:
    default_target: True
    input:
        get_final_output(),
    localrule: True
