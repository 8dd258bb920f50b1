# The documentation site: `nox -s docs` (mkdocs build --strict); `mkdocs serve` while editing.
# Offline: no plugin downloads anything at build time, and the theme's web fonts are off.
site_name: hsrwalk
site_description: >-
  Hong & Lee 2016 reproduced: humanoid walking with vertical COM and foot motions from an
  evolutionary optimised CPG, in PyBullet and MuJoCo.
docs_dir: docs
site_dir: site
use_directory_urls: false

theme:
  name: material
  font: false
  features:
    - navigation.sections
    - navigation.top
    - toc.follow
    - content.code.copy

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

markdown_extensions:
  - tables
  - admonition
  - attr_list
  - md_in_html
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences

hooks:
  - tools/mkdocs_hooks.py

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            docstring_options:
              warn_unknown_params: false
              warn_missing_types: false
            show_root_heading: true
            show_root_full_path: true
            heading_level: 2
            members_order: source
            show_source: false
            show_submodules: false
            show_signature_annotations: true
            separate_signature: true
            filters: ["!^_"]

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Your own robot: own-robot.md
  - Results:
      - The paper's findings: results/paper.md
      - Two engines: results/engines.md
      - Under model error: results/model-error.md
      - Three robots: results/robots.md
      - A modern balance law: results/balance.md
      - Chaos and fidelity: results/chaos.md
  - Stability under disturbance: stability.md
  - The feedback question: feedback.md
  - From the paper to the code: paper-to-code.md
  - Architecture: architecture.md
  - Performance: performance.md
  - TPEP on benchmarks: tpep.md
  - Running on a cluster: cluster.md
  - Development: development.md
  - API reference:
      - api/index.md
      - hsrwalk.spec: api/spec.md
      - hsrwalk.gait: api/gait.md
      - hsrwalk.cpg: api/cpg.md
      - hsrwalk.robot: api/robot.md
      - hsrwalk.sim: api/sim.md
      - hsrwalk.balance: api/balance.md
      - hsrwalk.optim: api/optim.md
      - hsrwalk.stats: api/stats.md
      - hsrwalk.record: api/record.md
      - hsrwalk.experiment: api/experiment.md
      - hsrwalk.report: api/report.md
      - hsrwalk.cli: api/cli.md
