# The pipeline: every rule of the study, for one configuration and one results tree.
#
# The Snakefile includes it for the default tree (results/); the sensitivity study
# (rules/sensitivity.smk) uses it once more per reading of the paper, as a module with
# that reading's config, whose `tree` section names its own tree (results/readings/
# <name>/) and the trees of the stages it shares.


include: "rules/common.smk"
include: "rules/config.smk"
include: "rules/experiments.smk"
include: "rules/learning.smk"
include: "rules/replicates.smk"
include: "rules/aggregate.smk"
include: "rules/stats.smk"
include: "rules/tables.smk"
include: "rules/figures.smk"
include: "rules/videos.smk"
