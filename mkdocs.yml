site_name: contactmech
site_description: Mechanics of robotic manipulation — contacts, friction cones, grasp analysis, planar pushing and contact dynamics
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  _ext/

theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy

hooks:
  - docs/_ext/notebooks.py   # a rendered page per notebook (notebooks/*.py, jupytext)

markdown_extensions:
  - admonition
  - pymdownx.details
  - pymdownx.arithmatex:
      generic: true
  - tables
  - toc:
      permalink: true
      toc_depth: 3
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.inlinehilite
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true

extra_css:
  - stylesheets/extra.css

extra_javascript:   # typesets the notebooks' equations (pymdownx.arithmatex, generic mode)
  - javascripts/mathjax.js
  - https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            extensions:
              - docs/_ext/rst_markup.py:RstMarkup
            show_if_no_docstring: true
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            filters: ["!^_"]
            show_signature_annotations: true
            separate_signature: true
            heading_level: 2

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - File formats: file-formats.md
  - Notes to code: notes-map.md
  - Errata: errata.md
  - Notebooks: notebooks/index.md   # filled with every notebook by docs/_ext/notebooks.py
  - API reference:
      - Core: api/core.md
      - grasp: api/grasp.md
      - pushing: api/pushing.md
      - lcp: api/lcp.md
      - dynamics: api/dynamics.md
      - planning: api/planning.md
      - control: api/control.md
      - envs: api/envs.md
      - estimation: api/estimation.md
      - perception: api/perception.md
      - files: api/files.md
      - viz: api/viz.md
      - report: api/report.md
      - cli: api/cli.md
