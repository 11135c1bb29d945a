site_name: brim_cli
site_description: Symbolic bicycle-rider models, from Python or from model files
repo_name: brim_cli
docs_dir: docs
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy

# The notebooks are jupytext text files; a hook renders each as a page (code and
# prose, not executed: tests/test_notebooks.py executes them).
hooks:
  - docs/hooks/notebooks.py

exclude_docs: |
  hooks/
  make_figures.py
  notebooks/*.py

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_submodules: false
            members_order: source
            filters: ["!^_"]
            merge_init_into_class: true
            show_signature_annotations: false

nav:
  - Home: index.md
  - Tutorial: tutorial.md
  - Model files: model_files.md
  - Sweeps: sweeps.md
  - Optimal control: optimal_control.md
  - Check: check.md
  - From SymBRiM: from_symbrim.md
  - Architecture: architecture.md
  - Notebooks:
      - The SymBRiM tutorial: notebooks/tutorial.md
      - Optimal control: notebooks/optimal_control.md
  - API reference:
      - brim_cli: api/index.md
      - bicycle: api/bicycle.md
      - rider: api/rider.md
      - brim: api/brim.md
      - other: api/other.md
      - core: api/core.md
      - dynamics: api/dynamics.md
      - simulation: api/simulation.md
      - parameters: api/parameters.md
      - model_files: api/model_files.md
      - sweeps: api/sweeps.md
      - optimal_control: api/optimal_control.md
