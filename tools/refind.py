"""Recompute the shipped runs' verdicts from their files, without walking: every
``data/runs/*/findings.csv`` (under the run's ``findings`` rule), ``sensitivity.csv`` (model runs)
and ``robustness_findings.csv``.

Usage: python tools/refind.py [RUN_DIR ...]   (default: every directory in data/runs)

Run it after a change to how verdicts, intervals or shares are computed, then
``python tools/readme_tables.py --write``.
"""

from __future__ import annotations

import sys
from pathlib import Path

from hsrwalk.report.report import rewrite_findings, rewrite_robustness_findings

ROOT = Path(__file__).resolve().parents[1]


def main(argv: list[str]) -> int:
    """Rewrite each run directory's findings; print what was written."""
    runs = [Path(a) for a in argv] or sorted(p for p in (ROOT / "data" / "runs").iterdir())
    for run in runs:
        if (run / "results.csv").exists():
            rewrite_findings(run)
        else:
            rewrite_robustness_findings(run)
        print(f"rewrote {run}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
