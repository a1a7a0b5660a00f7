site_name: hunting-env
site_description: Cooperative hunting with car-like pursuers, a PettingZoo and Gymnasium benchmark
docs_dir: docs
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
  palette:
    - scheme: default
      primary: indigo
nav:
  - Home: index.md
  - Installation: install.md
  - The command line: cli.md
  - Environments:
      - The pursuers' task: environments/hunting.md
      - The prey as an agent: environments/prey.md
      - The real world: environments/world.md
  - The model: model.md
  - Baselines and the reproduction: baselines.md
  - Training and evaluation: training.md
  - Multi-agent algorithms: marl.md
  - Train with your library: train_with_your_library.md
  - The benchmark:
      - Tiers and protocol: benchmark/README.md
      - Leaderboard: benchmark/leaderboard.md
      - Calibration: benchmark/calibration.md
      - Version 1 leaderboard: benchmark/v1/leaderboard.md
  - Speed: speed.md
  - Layout: architecture.md
  - Glossary: glossary.md
  - API reference: api.md
  - Results in detail:
      - The learning study: eval/README.md
      - The paper's reproduction: paper/README.md
markdown_extensions:
  - tables
  - def_list
  - toc:
      permalink: true
  - admonition
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          options:
            docstring_style: google
            force_inspection: true
            show_source: false
            show_root_heading: true
            heading_level: 2
            members_order: source
validation:
  omitted_files: info
  unrecognized_links: warn
  anchors: warn
