# How the Snakemake workflow catalog (https://snakemake.github.io/snakemake-workflow-catalog)
# shows this workflow's usage. The Snakefile is at the repository root (Snakemake finds
# it there as well as in workflow/); config/README.md documents the configuration.
usage:
  mandatory-flags:
    desc: >-
      None: config/config.yaml (the paper's scale) is the Snakefile's own configfile.
      For the quick (CI, test) scale add --configfile config/quick.yaml after any
      targets; --profile workflow/profiles/default adds --rerun-incomplete and the
      job resources, --profile workflow/profiles/slurm runs on a SLURM cluster.
    flags:
  software-stack-deployment:
    conda: true
    apptainer: false
    apptainer+conda: false
  report: true
