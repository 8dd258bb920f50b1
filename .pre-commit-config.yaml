# The lint of `nox -s lint` (noxfile.py) before every commit: `pre-commit install` once.
# Local hooks run the ruff and mypy of the active environment (pip install -e ".[dev]"):
# nothing is downloaded.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: ruff check hsrwalk tests bench tools noxfile.py
        language: system
        types: [python]
        pass_filenames: false
      - id: ruff-format
        name: ruff format --check
        entry: ruff format --check hsrwalk tests bench tools noxfile.py
        language: system
        types: [python]
        pass_filenames: false
      - id: mypy
        name: mypy
        entry: mypy hsrwalk
        language: system
        types: [python]
        pass_filenames: false
