# How the Snakemake workflow catalog (https://snakemake.github.io/snakemake-workflow-catalog)
# shows this workflow's usage. The Snakefile is at the repository root (Snakemake finds
# it there as well as in workflow/); config/README.md documents the configuration, and
# docs/workflow.md ("Using shcsnake as a module") the deployment the catalog's
# snakedeploy instructions set up, tested by tests/test_workflow.py (TestModule and the
# slow test_module_quick_run_matches_the_plain_run).
usage:
  mandatory-flags:
    desc: >-
      None: config/config.yaml (the paper's scale) is the Snakefile's own configfile,
      and a project that uses the workflow as a module (snakedeploy deploy-workflow)
      may name it, or an overlay alone such as config/quick.yaml, as its configfile:
      the workflow merges its config over the packaged config/config.yaml. For the
      quick (CI, test) scale add --configfile config/quick.yaml after any targets;
      --profile workflow/profiles/default adds --rerun-incomplete and the job
      resources, --profile workflow/profiles/slurm runs on a SLURM cluster. The
      shcsnake package must be installed where Snakemake runs (pip install the clone or
      requirements.lock); with --software-deployment-method conda a module's project
      sets SHCSNAKE_SOURCE to the clone (or a pip URL) for the rules' environment.
    flags:
  software-stack-deployment:
    conda: true
    apptainer: false
    apptainer+conda: false
  report: true
