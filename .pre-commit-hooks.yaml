# emaspec as a pre-commit hook: validate and cross-check actuator specs on every commit.
# pre-commit hands the hook every YAML file of the repository; --skip-non-specs passes over
# those with no top-level `emaspec:` key (workflows, compose files) with an info, so they
# never block a commit. Narrow it further with `files:` in your .pre-commit-config.yaml.
# Its environment is `pip install` of this repository with no extra: the light core (README,
# Install), since check imports none of numba, pyarrow, h5py, matplotlib, typst.
- id: emaspec-check
  name: emaspec check
  description: Validate and cross-check emaspec actuator requirement specs.
  entry: emaspec check --skip-non-specs
  language: python
  types: [yaml]
  require_serial: true
