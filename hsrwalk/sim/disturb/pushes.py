"""A walk's pushes placed on control samples: which samples each push acts on, and its force.

The MWPG does not see the robot, so a push anchored to the gait (a step's single or double
support, a fraction of the way through it) falls on the same control sample whatever the robot
does: :class:`PushPlacer` finds it in the walk's own pattern as the walk plans it (no second
pattern is built). A push acts on
``n = max(1, round(duration / T))`` whole control samples (T the control period, so on whole
physics steps), with the constant force ``impulse / (n T)`` along its direction: its impulse is
exact. A direction in the torso frame turns with the torso: it is rotated by the torso's
orientation sensed before each sample. :func:`push_force` is the one kernel both walk loops (the
Python one and the compiled one) call, so that they push alike, bit for bit.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit
from numpy.typing import NDArray

from hsrwalk.errors import SpecError
from hsrwalk.gait.kernels import DOUBLE_SUPPORT, SINGLE_SUPPORT
from hsrwalk.spec.disturbance import PushSpec
from hsrwalk.spec.walk import WalkSpec

Vec = NDArray[np.float64]
IntArray = NDArray[np.int64]


class PushSchedule(NamedTuple):
    """The resolved pushes, one row each.

    Attributes:
        start: First control sample the push acts on.
        span: Control samples it acts on.
        force: Its force (3,) [N], in the world frame or the torso's.
        torso: Whether ``force`` is in the torso frame.
    """

    start: IntArray
    span: IntArray
    force: Vec
    torso: NDArray[np.bool_]

    @property
    def empty(self) -> bool:
        """Whether no push acts."""
        return self.start.shape[0] == 0


@njit(cache=True)
def push_force(k: int, s, quat: Vec, out: Vec) -> bool:
    """The sum of the pushes acting on sample ``k`` into ``out`` (world frame) [N].

    Args:
        k: The control sample.
        s: The :class:`PushSchedule`.
        quat: The torso's orientation (x, y, z, w) sensed before the sample.
        out: Out: the force (3,) [N].

    Returns:
        Whether any push acts on sample ``k``.
    """
    out[:] = 0.0
    acting = False
    x, y, z, w = quat[0], quat[1], quat[2], quat[3]
    for i in range(s.start.shape[0]):
        if not s.start[i] <= k < s.start[i] + s.span[i]:
            continue
        acting = True
        f = s.force[i]
        if not s.torso[i]:
            out += f
            continue
        # v' = v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z)
        cx, cy, cz = y * f[2] - z * f[1], z * f[0] - x * f[2], x * f[1] - y * f[0]
        out[0] += f[0] + 2.0 * (w * cx + y * cz - z * cy)
        out[1] += f[1] + 2.0 * (w * cy + z * cx - x * cz)
        out[2] += f[2] + 2.0 * (w * cz + x * cy - y * cx)
    return acting


#: The start of a push not yet placed: beyond any walk's samples.
UNPLACED = np.iinfo(np.int64).max // 2


class PushPlacer:
    """A walk's pushes placed on its own pattern as the pattern unfolds.

    Each push's span and force are known before the walk; its first sample is the first sample
    of the walk's pattern that meets its anchor (the time, or the step's support at a fraction of
    its way through). The walk hands the placer each sample as it plans it (:meth:`observe`) or a
    recorded chunk of samples (:meth:`observe_rows`), always before it walks them, so a push is
    placed before the sample it starts on. :attr:`schedule` is the array record both walk loops
    read; a push not yet placed starts at :data:`UNPLACED`.

    Args:
        spec: The walk (its ``disturbances.pushes`` of non-zero impulse act).
    """

    def __init__(self, spec: WalkSpec) -> None:
        self.spec = spec
        self.pushes = spec.disturbances.active_pushes
        period = spec.sim.control_period
        spans = [max(1, round(p.duration / period)) for p in self.pushes]
        self.schedule = PushSchedule(
            np.full(len(self.pushes), UNPLACED, np.int64),
            np.array(spans, np.int64),
            np.array(
                [
                    [p.impulse / (n * period) * u for u in p.unit]
                    for p, n in zip(self.pushes, spans, strict=True)
                ],
                np.float64,
            ).reshape(-1, 3),
            np.array([p.frame == "torso" for p in self.pushes], np.bool_),
        )
        self.unplaced = list(range(len(self.pushes)))

    def observe(self, k: int, t: float, phase: int, step: int, progress: float) -> None:
        """Place every unplaced push whose anchor sample ``k`` meets (time [s], phase code, step,
        progress in the phase)."""
        for i in list(self.unplaced):
            if _meets(self.pushes[i], t, phase, step, progress):
                self.schedule.start[i] = k
                self.unplaced.remove(i)

    def observe_rows(self, samples: np.ndarray, first: int, end: int) -> None:
        """Place pushes on recorded samples ``first`` to ``end - 1``
        (:data:`~hsrwalk.gait.kernels.SAMPLE` records)."""
        rows = samples[first:end]
        for i in list(self.unplaced):
            hits = np.flatnonzero(_meets(self.pushes[i], *(rows[c] for c in _FIELDS)))
            if hits.size:
                self.schedule.start[i] = first + int(hits[0])
                self.unplaced.remove(i)

    def check_reached(self) -> None:
        """After a walk whose pattern ran to its end: every push was placed.

        Raises:
            SpecError: A push's anchor is never reached by the walk (naming the push and its
                value).
        """
        if not self.unplaced:
            return
        p = self.pushes[self.unplaced[0]]
        i = self.spec.disturbances.pushes.index(p)
        what = f"time {p.time}" if p.time is not None else f"step {p.step}"
        raise SpecError(f"disturbances.pushes.{i}: the walk never reaches its anchor, got {what}")

    def rebranched(self, spec: WalkSpec) -> PushPlacer:
        """The placer of ``spec``, a walk whose pushes are this one's but for the impulse of the
        last, with the pushes placed as here so far (a walk branched at that push's first sample:
        :mod:`hsrwalk.sim.walk.branch`)."""
        placer = PushPlacer(spec)
        n = len(placer.pushes)  # this one's, or one fewer: the last push is of zero impulse
        placer.schedule.start[:] = self.schedule.start[:n]
        placer.unplaced = [i for i in self.unplaced if i < n]
        return placer


_FIELDS = ("t", "phase", "step", "progress")


def _meets(p: PushSpec, t, phase, step, progress):
    """Whether a sample (scalars) or samples (arrays) meet push ``p``'s anchor."""
    if p.time is not None:
        return t >= p.time - 1e-12
    code = SINGLE_SUPPORT if p.support == "single" else DOUBLE_SUPPORT
    return (phase == code) & (step == p.step) & (progress >= p.phase - 1e-12)
