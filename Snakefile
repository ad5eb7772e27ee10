# shcsnake: the whole paper (Mohammadi, Rouse and Daltorio 2025) from one command.
#
#   snakemake --cores 2                                  full reproduction
#   snakemake --cores 2 --configfile config/quick.yaml   CI scale
#   snakemake --cores 2 sensitivity                      every reading of the paper
#   snakemake --cores 2 screening                        what moves Table 5 (Morris)
#   snakemake --cores 2 bends                            beyond the paper: S and T channels
#   snakemake --report reports/report.html               HTML report (of a full run;
#                                                        add the run's --configfile)
#
# The DAG, the outputs, the profiles and how to use this workflow as a module of
# another project are described in docs/workflow.md.

import os
import sys

from snakemake.utils import min_version

from shcsnake.config import ConfigError, snakefile_config

min_version("9.0")


# The paper's config; --configfile overlays (config/quick.yaml) are merged over it. The
# path is the Snakefile's own, so --directory elsewhere still finds it. (A workflow used
# as a module reads its project's configfiles instead.)
configfile: os.path.join(workflow.basedir, "config", "config.yaml")


# The config contract of the shcsnake commands (shcsnake.config.snakefile_config):
# every config file read again strictly (a key given twice is an error naming it and
# its line; the size is bounded), the config merged over the packaged
# config/config.yaml (so an overlay alone works in a module's project), its strings
# read as the schema's types (Snakemake's --config "uneven={shards: 5}" passes the 5
# as a string), then the schema and the cross-field rules. A bad config stops here,
# before any job, with one line (not Snakemake's schema dump).
try:
    config.update(snakefile_config(config, workflow.configfiles))
except ConfigError as exc:
    sys.exit(f"config error: {exc}")


report: "workflow/report/workflow.rst"


include: "workflow/pipeline.smk"
include: "workflow/rules/sensitivity.smk"
include: "workflow/rules/screening.smk"


rule all:
    default_target: True
    input:
        get_final_output(),
    localrule: True
