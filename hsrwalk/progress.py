"""Progress of long work: what the library reports as it goes, and a listener that ignores it.

Long library calls (an experiment, a sweep, a sensitivity run, a calibration) take a
:class:`Progress` and report two things: each new stage of the work (a search round, the final
walks, a sweep's point) and, as walks finish, how many of the stage's walks are done. The command
line shows them (:mod:`hsrwalk.cli.progress`); a notebook may subclass :class:`Progress`, or pass
nothing and hear nothing.
"""

from __future__ import annotations


class Progress:
    """A listener to long work; this base class ignores everything (subclass it to show it)."""

    def stage(self, text: str) -> None:
        """A new stage of the work begins, e.g. ``"max-step search, round 3 (24 walks)"``."""

    def walks(self, done: int, total: int) -> None:
        """``done`` of the current batch's ``total`` walks are finished (cached ones included)."""


#: The listener of a call given none.
SILENT = Progress()
