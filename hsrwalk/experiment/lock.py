"""Run directories on shared storage: one run at a time, and one spec per directory.

:func:`claim_run_dir` takes an exclusive ``flock`` on ``<run>/.hsrwalk.lock`` (on NFS, Linux maps it
to a POSIX record lock, which the server arbitrates between hosts) and writes the holder's pid, host
and start time into it. The kernel releases the lock when its process dies, so a lock file that still
names a holder but is not locked was left by a killed run: it is taken over, with a warning. A second
run on a locked directory gets :class:`~hsrwalk.errors.RunDirBusyError` naming the holder.

A directory belongs to the spec in its ``spec.resolved.yaml``. The same spec resumes; where the
simulations run (``backend``, ``workers``, ``ray_address``) and an optimisation's budget
(``tpep.max_evals``) may change between sessions. Another spec gets
:class:`~hsrwalk.errors.RunDirSpecError`, unless ``force`` starts the directory afresh.
"""

from __future__ import annotations

import datetime as dt
import fcntl
import json
import logging
import os
import shutil
import socket
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from hsrwalk.errors import RunDirBusyError, RunDirSpecError
from hsrwalk.experiment.runs import init_run_dir, record_resume
from hsrwalk.spec.base import load_yaml

LOCK_NAME = ".hsrwalk.lock"
#: Spec fields that say where and how long a run computes, not what it computes.
EXECUTION_FIELDS = ("backend", "workers", "ray_address", "tpep.max_evals")

log = logging.getLogger("hsrwalk")


def _holder_text(raw: str) -> str:
    """``pid P on host H since T`` from a lock file's record (or a placeholder)."""
    try:
        rec = json.loads(raw)
        return f"pid {rec['pid']} on host {rec['host']} since {rec['started']}"
    except (ValueError, KeyError, TypeError):
        return "a process that has not yet written its pid"


class RunDirLock:
    """An exclusive lock on one run directory, held by this process until :meth:`release`.

    Args:
        run_dir: The run directory (created if missing).

    Raises:
        RunDirBusyError: Another process holds the lock.
    """

    def __init__(self, run_dir: Path) -> None:
        self.run_dir = Path(run_dir)
        self.run_dir.mkdir(parents=True, exist_ok=True)
        self.path = self.run_dir / LOCK_NAME
        self._fd: int | None = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(self._fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(self._fd)
            self._fd = None
            holder = _holder_text(self.path.read_text(encoding="utf-8", errors="replace"))
            raise RunDirBusyError(
                f"{self.run_dir}: in use by {holder} (use another --out, or wait for it)"
            ) from None
        stale = os.pread(self._fd, 65536, 0).decode("utf-8", errors="replace")
        if stale.strip():
            log.warning(
                "%s: taking over the stale lock of %s (that run was stopped)",
                self.run_dir,
                _holder_text(stale),
            )
        self._write_record()

    def _write_record(self) -> None:
        assert self._fd is not None
        record = {
            "pid": os.getpid(),
            "host": socket.gethostname(),
            "started": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
            "command": sys.argv,
        }
        os.ftruncate(self._fd, 0)
        os.pwrite(self._fd, (json.dumps(record) + "\n").encode(), 0)
        os.fsync(self._fd)

    def release(self) -> None:
        """Empty the record (a clean stop leaves no stale lock) and unlock."""
        if self._fd is None:
            return
        try:
            os.ftruncate(self._fd, 0)
            os.fsync(self._fd)
        finally:
            fcntl.flock(self._fd, fcntl.LOCK_UN)
            os.close(self._fd)
            self._fd = None


def _comparable(data: dict[str, Any]) -> dict[str, Any]:
    """``data`` without :data:`EXECUTION_FIELDS`."""
    out = json.loads(json.dumps(data))
    for dotted in EXECUTION_FIELDS:
        *parents, leaf = dotted.split(".")
        node = out
        for key in parents:
            node = node.get(key) if isinstance(node, dict) else None
        if isinstance(node, dict):
            node.pop(leaf, None)
    return out


def same_spec(run_dir: Path, spec: BaseModel) -> bool:
    """Whether ``run_dir``'s ``spec.resolved.yaml`` is ``spec`` (up to :data:`EXECUTION_FIELDS`)."""
    try:
        theirs = type(spec).model_validate(load_yaml(run_dir / "spec.resolved.yaml"))
    except Exception:  # unreadable or of another schema: not this spec
        return False
    mine = spec.model_dump(mode="json")
    return _comparable(theirs.model_dump(mode="json")) == _comparable(mine)


def _wipe(run_dir: Path) -> None:
    """Remove everything in ``run_dir`` but its lock file."""
    for entry in run_dir.iterdir():
        if entry.name == LOCK_NAME:
            continue
        if entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry)
        else:
            entry.unlink()


@contextmanager
def claim_run_dir(
    run_dir: Path, spec: BaseModel, seed: int, *, force: bool = False
) -> Iterator[bool]:
    """Hold ``run_dir`` for one run of ``spec``: lock it, check that it is ``spec``'s, initialise it.

    Args:
        run_dir: The run directory (created if missing).
        spec: The run's spec.
        seed: The run's seed (for the provenance of a new directory).
        force: Start a directory that belongs to another spec (or to this one) afresh.

    Yields:
        True when an existing run of ``spec`` is being continued, False for a fresh start.

    Raises:
        RunDirBusyError: Another process holds the directory.
        RunDirSpecError: The directory belongs to another spec and ``force`` is false.
    """
    lock = RunDirLock(run_dir)
    try:
        existing = (run_dir / "spec.resolved.yaml").exists()
        if existing and force:
            _wipe(run_dir)
            existing = False
        elif existing and not same_spec(run_dir, spec):
            raise RunDirSpecError(
                f"{run_dir}: belongs to another spec (its spec.resolved.yaml differs); "
                "use a new --out, or --force to start it afresh"
            )
        if existing:
            record_resume(run_dir)
        else:
            init_run_dir(run_dir, spec, seed)
        yield existing
    finally:
        lock.release()
