"""Figures' common frame: matplotlib on its file-only backend, and a figure titled, laid out and
written as a PNG atomically (every figure of :mod:`hsrwalk.report.figures` and
:mod:`hsrwalk.cpg.plot`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hsrwalk.io import atomic_write


def pyplot() -> Any:
    """``matplotlib.pyplot`` on the Agg backend (no display needed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def subplots(*args: Any, **kwargs: Any) -> Any:
    """``matplotlib.pyplot.subplots`` on the Agg backend: (figure, axes)."""
    return pyplot().subplots(*args, **kwargs)


def save(fig: Any, path: Path, dpi: int = 110) -> Path:
    """Write ``fig`` to ``path`` (PNG, atomically) and close it."""

    def write(tmp: Path) -> None:
        fig.savefig(tmp, format="png", dpi=dpi)

    out = atomic_write(Path(path), write)
    pyplot().close(fig)
    return out


def finish(fig: Any, path: Path, title: str | None = None, dpi: int = 110) -> Path:
    """Title (10 pt) and lay out ``fig`` (``tight_layout``), then :func:`save` it."""
    if title is not None:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save(fig, path, dpi)
