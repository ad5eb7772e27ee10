# Software stack of every rule (used with --software-deployment-method conda): the
# versions of requirements.lock, the environment the tests and the reference ran in
# (tests/test_workflow.py checks they agree). The shcsnake package itself is installed
# into the environment from the working directory (the repository root) by
# shcsnake.post-deploy.sh. conda-forge's matplotlib-base is pip's matplotlib without
# the Qt backend.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python =3.11
  - pip
  - numpy ==2.4.6
  - scipy ==1.17.1
  - pandas ==3.1.2
  - pyarrow ==26.0.1
  - numba ==0.68.1
  - llvmlite ==0.50.0
  - pyyaml ==6.0.4
  - jsonschema ==4.26.0
  - scikit-posthocs ==0.17.1
  - statsmodels ==0.15.0
  - matplotlib-base ==3.11.2
  - pillow ==13.0.0
  - tqdm ==4.70.1
  - salib ==1.6.0
