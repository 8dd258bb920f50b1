"""A walk's whole pattern as arrays: what a compiled walk loop reads instead of calling the MWPG.

The MWPG does not see the robot: its samples depend on the command, the clock and the swing foot's
lift only, and the lift enters nothing but the swing sole's height. :class:`PatternRecorder` runs an
:class:`~hsrwalk.gait.mwpg.Mwpg` with a zero lift and keeps every sample, and the pattern's state
before each sample (what the vertical schedule reads), a chunk at a time as the walk gets there (a
walk that ends early does not pay for the rest); the walk sets the swing sole's height itself. The values are the MWPG's own, bit for bit.
"""

from __future__ import annotations

import numpy as np

from hsrwalk.errors import InfeasibleCommandError
from hsrwalk.gait.kernels import BEFORE, SAMPLE
from hsrwalk.gait.mwpg import PHASES, Mwpg


def _no_lift(s: float) -> float:
    """The recorded pattern's swing lift: none (the walk sets the sole's height)."""
    return 0.0


class PatternRecorder:
    """An MWPG run recorded sample by sample into arrays, as far as a walk has asked for.

    Args:
        pattern: The MWPG, with no command changes due (its lift is set to zero).
        n_max: The most samples the walk can have.

    Attributes:
        before: Per sample, the pattern before it (:data:`~hsrwalk.gait.kernels.BEFORE` records:
            phase code, phase time [s], time [s], time left in the phase after the sample [s]).
        samples: Per sample, a :data:`~hsrwalk.gait.kernels.SAMPLE` record (the swing sole's z
            that of the zero lift); the time of a sample whose planning failed is NaN.
        n: Samples recorded, a failed one included.
        complete: Whether the run has ended (done, failed or ``n_max`` samples).
        failed: The message of the command the MWPG could not plan at sample ``n - 1``, else None.
    """

    def __init__(self, pattern: Mwpg, n_max: int) -> None:
        pattern.vertical = _no_lift  # what Mwpg.record assumes
        self.pattern, self.n_max = pattern, n_max
        self.before, self.samples = np.zeros(n_max, BEFORE), np.zeros(n_max, SAMPLE)
        self.n, self.complete = 0, False
        self.failed: str | None = None

    def extend(self, upto: int) -> None:
        """Record samples until there are ``upto`` (or the run ends): each phase's samples in one
        compiled call (:meth:`~hsrwalk.gait.mwpg.Mwpg.record`), the sample that changes phase
        through :meth:`~hsrwalk.gait.mwpg.Mwpg.next_into`.

        An infeasible command ends the run (:attr:`failed`); any other error propagates.
        """
        p, upto = self.pattern, min(upto, self.n_max)
        while self.n < upto and not p.done and self.failed is None:
            self.n = p.record(self.before, self.samples, self.n, upto)
            if self.n == upto or p.done:
                break
            k = self.n
            self.before[k] = (PHASES.index(p.phase), p.phase_time, p.t, p.time_left)
            self.n = k + 1
            try:
                p.next_into(self.samples[k])
            except InfeasibleCommandError as exc:
                self.failed = str(exc)
                self.samples[k]["t"] = np.nan
        self.complete = p.done or self.failed is not None or self.n >= self.n_max

    @property
    def end(self) -> tuple[int, int]:
        """The pattern's (phase code, step) after the last sample recorded."""
        return PHASES.index(self.pattern.phase), self.pattern.step
