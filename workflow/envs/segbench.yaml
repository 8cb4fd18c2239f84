# Software of every rule, for `snakemake --software-deployment-method conda`. The default
# deployment is the README's set-up (Debian's LAMMPS, pip install of this package); this file
# is the equivalent for machines without Debian packages (conda-forge's LAMMPS has the
# GRANULAR package too).
channels:
  - conda-forge
dependencies:
  - python>=3.10
  - numpy
  - scipy
  - pandas
  - matplotlib
  - pyyaml
  - jsonschema
  - lammps
  - openmpi
  - pip
  - pip:
      - -e ../..
