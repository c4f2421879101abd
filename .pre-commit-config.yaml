# pre-commit run --all-files: the lint make test runs, before each commit (pre-commit install).
# Local hooks on the venv's ruff (the version pyproject.toml's dev extra pins), so nothing is fetched.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: ruff check
        language: system
        types: [python]
      - id: ruff-format
        name: ruff format --check
        entry: ruff format --check
        language: system
        types: [python]
      - id: mypy
        name: mypy fishrl/
        entry: mypy
        args: [fishrl]
        language: system
        pass_filenames: false
        types: [python]
