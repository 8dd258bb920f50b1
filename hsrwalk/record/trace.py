"""Per-sample traces as parquet files, written atomically."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from hsrwalk.io import atomic_write


def write_trace(trace: pd.DataFrame, path: str | Path) -> Path:
    """Write a rollout trace to ``path`` (parquet, zstd) atomically."""

    def write(tmp: Path) -> None:
        trace.to_parquet(tmp, compression="zstd", index=False)

    return atomic_write(Path(path), write)


def read_trace(path: str | Path) -> pd.DataFrame:
    """Read a trace written by :func:`write_trace`."""
    return pd.read_parquet(path)
