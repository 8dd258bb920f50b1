"""Where a run directory keeps its walks and recordings: one naming for writers and readers."""

from __future__ import annotations

from pathlib import Path

from hsrwalk.errors import RunDirError


def walk_dir_prefix(condition: str) -> str:
    """The start of every final walk directory name of ``condition``, e.g. ``cpg-S``."""
    return f"{condition}-S"


def walk_dir_name(condition: str, step: float, replicate: int) -> str:
    """The directory name of a final walk, e.g. ``cpg-S0850-r00``.

    Args:
        condition: The walk's condition.
        step: Step length [m], written in 0.1 mm.
        replicate: Replicate index.
    """
    return f"{walk_dir_prefix(condition)}{round(step * 1e4):04d}-r{replicate:02d}"


def find_recordings(run_dir: Path, condition: str | None = None) -> list[Path]:
    """The rerun recordings (``*.rrd``) below ``run_dir``, sorted; only ``condition``'s final walks
    when it is given.

    Raises:
        RunDirError: ``run_dir`` is not a directory, or holds no (matching) recording.
    """
    if not run_dir.is_dir():
        raise RunDirError(f"{run_dir}: not a directory")
    files = sorted(run_dir.rglob("*.rrd"))
    if condition is not None:
        files = [f for f in files if f.parent.name.startswith(walk_dir_prefix(condition))]
    if not files:
        what = f" for condition {condition!r}" if condition else ""
        raise RunDirError(f"{run_dir}: no recordings (.rrd){what}")
    return files
