"""Run directories: everything needed to reproduce and to report a run.

A run directory holds ``spec.resolved.yaml`` (the spec with every include inlined),
``provenance.json`` (seed, package versions, git commit, command line, start time) and the run's
outputs, each written atomically.
"""

from __future__ import annotations

import datetime as dt
import json
import platform
import subprocess
import sys
from importlib import metadata
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from hsrwalk.io import atomic_write_json, atomic_write_text
from hsrwalk.spec.base import to_yaml

PACKAGES = (
    "hsrwalk",
    "numpy",
    "pybullet",
    "pin",
    "rerun-sdk",
    "pydantic",
    "pandas",
    "pyarrow",
    "typer",
    "ray",
)


def package_versions() -> dict[str, str | None]:
    """Installed versions of the packages a result depends on (None when absent)."""
    out: dict[str, str | None] = {}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out


def git_commit(cwd: Path | None = None) -> str | None:
    """The commit of the source tree (with ``-dirty`` when it has uncommitted changes), or None."""
    root = Path(cwd or Path(__file__).resolve().parent)

    def git(*args: str) -> str:
        return subprocess.run(
            ["git", *args], cwd=root, capture_output=True, text=True, timeout=10, check=True
        ).stdout.strip()

    try:
        sha = git("rev-parse", "HEAD")
        dirty = git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.SubprocessError):
        return None
    return f"{sha}-dirty" if dirty else sha


def provenance(seed: int, extra: dict[str, Any] | None = None) -> dict[str, Any]:
    """The provenance record of a run."""
    return {
        "seed": seed,
        "packages": package_versions(),
        "git_commit": git_commit(),
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "command": sys.argv,
        "started": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
        **(extra or {}),
    }


def record_resume(path: Path) -> None:
    """Append this process's commit, package versions, command and start time to the
    ``resumes`` of ``path``'s provenance.json: a run continued at another commit says so."""
    f = path / "provenance.json"
    try:
        data = json.loads(f.read_text())
    except (OSError, json.JSONDecodeError):
        return
    entry = {k: v for k, v in provenance(data.get("seed", 0)).items() if k != "seed"}
    data["resumes"] = [*data.get("resumes", []), entry]
    atomic_write_json(f, data)


def default_run_dir(kind: str, root: Path = Path("runs")) -> Path:
    """A new timestamped directory name under ``runs/`` (not created)."""
    stamp = dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    base = root / f"{stamp}-{kind}"
    path, k = base, 1
    while path.exists():
        k += 1
        path = Path(f"{base}-{k}")
    return path


def init_run_dir(
    path: Path, spec: BaseModel, seed: int, extra: dict[str, Any] | None = None
) -> Path:
    """Create ``path`` and write the resolved spec and the provenance into it."""
    path.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path / "spec.resolved.yaml", to_yaml(spec))
    atomic_write_json(path / "provenance.json", provenance(seed, extra))
    return path
