# The documentation site: `pip install -e ".[docs]"`, then `mkdocs serve` (or `mkdocs build --strict`).
site_name: unidomain
site_description: Learn a unified PDDL domain from robot demonstrations, fuse meta-domains, plan with Fast Downward.
docs_dir: docs
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    unrecognized_links: warn
nav:
  - Home: index.md
  - Getting started:
      - Install: install.md
      - Real models: real-models.md
  - Stage guides:
      - PDDL and the planner: pddl.md
      - Keyframes: keyframes.md
      - Pretraining: pretraining.md
      - Structured pretraining: pretraining-structured.md
      - Fusion: fusion.md
      - Fusion judges: fusion-judges.md
      - Online planning: online-planning.md
      - Evaluation: evaluation.md
      - Exploring domains: explore.md
  - Reference:
      - Commands: cli.md
      - LLM endpoints: llm.md
      - Formats: formats.md
      - Inputs and limits: inputs.md
  - Running at scale:
      - Ray: ray.md
      - Benchmarks: benchmarks.md
