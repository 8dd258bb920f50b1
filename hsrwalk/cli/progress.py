"""Progress that a person can watch: a bar on a terminal, a plain line on stderr elsewhere.

:class:`Display` listens to the library's :class:`~hsrwalk.progress.Progress` reports (stages and
walks done) and shows, for the current stage, walks done / total, the time elapsed since the
command started and an estimate of the stage's time left. On a terminal it draws a rich bar; when
stderr is not a terminal (a log file, a pipe, a batch job) it writes one plain line of counts at
most every :data:`PLAIN_INTERVAL` seconds (the first as the first walks are counted), and a last
one when the work is done.
"""

from __future__ import annotations

import sys
import time
from types import TracebackType
from typing import Any

from hsrwalk.progress import Progress

#: Seconds between two plain progress lines at most (output that is not a terminal).
PLAIN_INTERVAL = 10.0


def _clock(seconds: float) -> str:
    """``h:mm:ss`` of a duration [s]."""
    s = round(seconds)
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}"


class Display(Progress):
    """Shows a long command's progress on stderr (a context manager around the work).

    Args:
        label: The command, e.g. ``"run-experiment"``.
        unit: What is counted (``"walks"``, ``"candidates"``).
        terminal: Draw a bar (default: whether stderr is a terminal).
    """

    def __init__(self, label: str, unit: str = "walks", terminal: bool | None = None) -> None:
        self.label, self.unit = label, unit
        self.terminal = sys.stderr.isatty() if terminal is None else terminal
        self.text, self.done, self.total, self.all_done = "starting", 0, 0, 0
        self.start = self.stage_start = time.monotonic()
        self.stage_first = 0  # walks already done when the stage's timing began (cached ones)
        self.last_line = -PLAIN_INTERVAL
        self.bar: Any = None

    def __enter__(self) -> Display:
        if self.terminal:
            from rich.console import Console
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                TextColumn,
                TimeElapsedColumn,
                TimeRemainingColumn,
            )  # fmt: skip
            from rich.progress import Progress as Bar

            self.bar = Bar(
                TextColumn(f"[bold]{self.label}[/] {{task.description}}"), BarColumn(),
                MofNCompleteColumn(), TextColumn(self.unit), TimeElapsedColumn(),
                TextColumn("left"), TimeRemainingColumn(), console=Console(stderr=True),
            )  # fmt: skip
            self.bar.__enter__()
            self.task = self.bar.add_task(self.text, total=None)
        return self

    def __exit__(
        self, kind: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        if self.bar is not None:
            self.bar.__exit__(kind, exc, tb)
        elif kind is None:
            self._line(final=True)

    def stage(self, text: str) -> None:
        """A new stage: its text, and its walks counted afresh."""
        self.all_done += self.done
        self.text, self.done, self.total = text, 0, 0
        self.stage_start, self.stage_first = time.monotonic(), 0
        if self.bar is not None:
            self._show()

    def note(self, text: str) -> None:
        """Change the stage's text, its counts going on (e.g. a TPEP generation's best f)."""
        self.text = text

    def walks(self, done: int, total: int) -> None:
        """``done`` of the batch's ``total`` walks are finished."""
        if total != self.total or done < self.done:  # a new batch within the stage
            self.all_done += self.done
            self.stage_start, self.stage_first = time.monotonic(), done
        self.done, self.total = done, total
        self._show()

    def left(self) -> float | None:
        """The stage's estimated time left [s] (from its walks so far), or None."""
        fresh = self.done - self.stage_first
        if fresh <= 0 or self.total <= 0:
            return None
        rate = fresh / max(time.monotonic() - self.stage_start, 1e-9)
        return (self.total - self.done) / rate

    def _show(self, force: bool = False) -> None:
        if self.bar is not None:
            self.bar.update(self.task, description=self.text, completed=self.done,
                            total=self.total or None)  # fmt: skip
        elif force or time.monotonic() - self.last_line >= PLAIN_INTERVAL:
            self._line()

    def _line(self, final: bool = False) -> None:
        now = time.monotonic()
        self.last_line = now
        elapsed = _clock(now - self.start)
        if final:
            n = self.all_done + self.done
            print(f"{self.label}: done, {n} {self.unit} in {elapsed}", file=sys.stderr, flush=True)
            return
        left = self.left()
        eta = "" if left is None else f", about {_clock(left)} left in this stage"
        count = f"{self.unit} {self.done}/{self.total}" if self.total else f"{self.unit} -"
        print(f"{self.label}: {self.text}: {count}, {elapsed} elapsed{eta}", file=sys.stderr,
              flush=True)  # fmt: skip
