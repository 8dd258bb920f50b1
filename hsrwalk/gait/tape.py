"""A walk's whole pattern as arrays: what a compiled walk loop reads instead of calling the MWPG.

The MWPG does not see the robot: its samples depend on the command, the clock and the swing foot's
lift only, and the lift enters nothing but the swing sole's height. :func:`record_pattern` runs an
:class:`~hsrwalk.gait.mwpg.Mwpg` to its end (or to the command it cannot plan) with a zero lift and
keeps every sample, and the pattern's state before each sample (what the vertical schedule reads);
the walk then sets the swing sole's height itself. The values are the MWPG's own, bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hsrwalk.errors import InfeasibleCommandError
from hsrwalk.gait.mwpg import Mwpg, Phase, Sample

Vec = NDArray[np.float64]

#: Phase codes of the tape, in this order.
PHASES: tuple[Phase, ...] = ("init", "single", "double", "final", "rest")
#: Support and swing codes: left, right; a support of "both" and no swing are 2.
SIDE_CODES = {"left": 0, "right": 1, "both": 2, None: 2}

#: Columns of :attr:`PatternTape.before`: the pattern's state before each sample.
BEFORE = ("phase", "phase_time", "t", "time_left")
#: Columns of :attr:`PatternTape.samples`: each sample (the swing sole's height left out).
SAMPLE = (
    "t", "phase", "support", "step", "progress", "com_x", "com_y", "zmp_x", "zmp_y",
    "left_x", "left_y", "left_z", "left_yaw", "right_x", "right_y", "right_z", "right_yaw", "swing",
)  # fmt: skip
COL = {name: i for i, name in enumerate(SAMPLE)}


@dataclass(frozen=True)
class PatternTape:
    """Every sample of one MWPG run.

    Attributes:
        before: Per sample, the pattern before it: phase code, phase time [s], time [s], time
            left in the phase after the sample [s] (:data:`BEFORE`), (n, 4).
        samples: Per sample, :data:`SAMPLE` [s, codes, m, rad] (the swing sole's z is the zero lift's), (n, 18); the row of a sample whose
            planning failed is NaN.
        failed: The message of the command the MWPG could not plan at the last sample, else None.
        end: The pattern's (phase code, step) after the last sample, failed or not.
    """

    before: Vec
    samples: Vec
    failed: str | None
    end: tuple[int, int]

    @property
    def n(self) -> int:
        """Samples on the tape, a failed one included."""
        return len(self.before)


def _row(smp: Sample) -> list[float]:
    left, right = smp.left, smp.right
    return [
        smp.t, PHASES.index(smp.phase), SIDE_CODES[smp.support], smp.step, smp.progress,
        smp.com[0], smp.com[1], smp.zmp[0], smp.zmp[1],
        left.pos[0], left.pos[1], left.pos[2], left.yaw,
        right.pos[0], right.pos[1], right.pos[2], right.yaw,
        SIDE_CODES[smp.swing],
    ]  # fmt: skip


def record_pattern(pattern: Mwpg, n_max: int) -> PatternTape:
    """Run ``pattern`` (built with a zero lift, no command changes due) for at most ``n_max`` samples.

    An infeasible command ends the tape (:attr:`PatternTape.failed`); any other error propagates.
    """
    before: list[tuple[float, float, float, float]] = []
    rows: list[list[float]] = []
    failed = None
    while not pattern.done and len(before) < n_max:
        before.append(
            (PHASES.index(pattern.phase), pattern.phase_time, pattern.t, pattern.time_left)
        )
        try:
            rows.append(_row(pattern.next()))
        except InfeasibleCommandError as exc:
            failed = str(exc)
            rows.append([np.nan] * len(SAMPLE))
            break
    return PatternTape(
        np.array(before, dtype=np.float64).reshape(-1, len(BEFORE)),
        np.array(rows, dtype=np.float64).reshape(-1, len(SAMPLE)),
        failed,
        (PHASES.index(pattern.phase), pattern.step),
    )
