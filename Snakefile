# shcsnake: the whole paper (Mohammadi, Rouse and Daltorio 2025) from one command.
#
#   snakemake --cores 2                                  full reproduction
#   snakemake --cores 2 --configfile config/quick.yaml   CI scale
#   snakemake --cores 2 sensitivity                      every reading of the paper
#   snakemake --cores 2 screening                        what moves Table 5 (Morris)
#   snakemake --report reports/report.html               HTML report (of a full run;
#                                                        add the run's --configfile)
#
# The DAG, the outputs and the profiles are described in docs/workflow.md.

import os

from snakemake.utils import min_version, validate

from shcsnake.config import coerce_to_schema, load_schema

min_version("9.0")


# The paper's config; --configfile overlays (config/quick.yaml) are merged over it. The
# path is the Snakefile's own, so --directory elsewhere still finds it.
configfile: os.path.join(workflow.basedir, "config", "config.yaml")


# Strings where the schema wants a number, an integer or a boolean are read as YAML:
# Snakemake's --config "uneven={shards: 5}" passes the nested 5 as a string, and YAML
# 1.1 reads 1e-9 (no dot) as one (shcsnake.config.coerce_to_schema).
config.update(coerce_to_schema(config, load_schema()))
validate(config, "workflow/schemas/config.schema.yaml")


report: "workflow/report/workflow.rst"


include: "workflow/pipeline.smk"
include: "workflow/rules/sensitivity.smk"
include: "workflow/rules/future.smk"
include: "workflow/rules/screening.smk"


rule all:
    default_target: True
    input:
        get_final_output(),
    localrule: True
