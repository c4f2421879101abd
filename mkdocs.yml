site_name: fishrl
site_description: The soft SCP robotic fish of Rajendran & Zhang (2022), simulated in batches and steered by deep RL from images
docs_dir: docs
site_dir: site
strict: true
extra_css:
  - stylesheets/extra.css
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - search.highlight
    - content.code.copy
exclude_docs: |
  runs/**
  !runs/*/rounds.png
  mutants/
  figures/**/*.md
  design/*.md
  figures/**/*.pdf
  figures/**/tables/
validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    unrecognized_links: warn
markdown_extensions:
  - tables
  - admonition
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: ["."]
          options:
            show_source: false
            show_root_heading: true
            docstring_style: google
            show_signature_annotations: true
            separate_signature: true
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Tutorials:
      - Reproduce Figs 7-10: tutorials/figures.md
      - Train from images: tutorials/pixels.md
      - The one agent: tutorials/agent.md
      - Your own fish, reward or task: tutorials/custom.md
  - How-to:
      - Sweeps, search and trackers: howto/sweeps.md
      - On a cluster: cluster.md
      - Resume and preemption: howto/resume.md
      - An offline GPU node: howto/gpu.md
      - From Python: howto/python.md
      - Ship a run: howto/shipping.md
  - Reference:
      - Commands: reference/cli.md
      - Config: reference/config.md
      - Metrics: metrics.md
      - Files and formats: reference/formats.md
      - Python API: reference/api.md
  - Explanation:
      - Reproduction notes: reproduction.md
      - Layout: layout.md
      - Performance: performance.md
      - Reliability: reliability.md
      - Testing: testing.md
  - Beyond the paper: beyond.md
  - Results:
      - Zoo: results/zoo.md
      - Against the paper: results/paper_comparison.md
      - Figures: results/figures.md
  - Changelog: changelog.md
