# For `snakemake --sw-env-policy conda` users; the README's venv route needs none of this.
channels: [conda-forge]
dependencies:
  - python=3.11
  - pip
  - pip:
      - -e ../..
