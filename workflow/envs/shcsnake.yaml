# Software stack of every rule (used with --software-deployment-method conda).
# The shcsnake package itself is installed into the environment from the working
# directory (the repository root) by shcsnake.post-deploy.sh.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python =3.11
  - pip
  - numpy >=2.0
  - scipy >=1.13
  - pandas >=2.2
  - pyarrow >=15
  - numba >=0.60
  - pyyaml >=6
  - jsonschema >=4
  - scikit-posthocs >=0.9
  - statsmodels >=0.14
  - matplotlib-base >=3.8
  - tqdm >=4.66
