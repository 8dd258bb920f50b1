"""A walk's pushes resolved to control samples: which samples each push acts on, and its force.

The MWPG does not see the robot, so a push anchored to the gait (a step's single or double
support, a fraction of the way through it) falls on the same control sample whatever the robot
does: :func:`resolve_pushes` finds it in the walk's pattern before the walk. A push acts on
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
from hsrwalk.gait.mwpg import PHASES
from hsrwalk.gait.tape import PatternRecorder
from hsrwalk.sim.setup import make_pattern, max_samples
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


def no_pushes() -> PushSchedule:
    """The schedule of a walk without pushes."""
    return PushSchedule(
        np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, 3)), np.zeros(0, np.bool_)
    )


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


def _anchor_sample(p: PushSpec, samples: np.ndarray) -> int | None:
    """The first recorded sample the push is anchored to, or None."""
    if p.time is not None:
        hits = np.flatnonzero(samples["t"] >= p.time - 1e-12)
    else:
        code = SINGLE_SUPPORT if p.support == "single" else DOUBLE_SUPPORT
        hits = np.flatnonzero(
            (samples["phase"] == code)
            & (samples["step"] == p.step)
            & (samples["progress"] >= p.phase - 1e-12)
        )
    return int(hits[0]) if hits.size else None


def _samples(spec: WalkSpec) -> np.ndarray:
    """The walk's pattern, every sample (the command changes applied as the rollout does)."""
    pattern = make_pattern(spec, lambda s: 0.0)
    n_max = max_samples(spec, pattern)
    if not spec.gait.changes:
        tape = PatternRecorder(pattern, n_max)
        tape.extend(n_max)
        return tape.samples[: tape.n]
    pending = sorted(spec.gait.changes, key=lambda c: c.time)
    rows: list[tuple[float, int, int, float]] = []
    while not pattern.done and len(rows) < n_max:
        while pending and pending[0].time <= pattern.t + 1e-12:
            pattern.set_command(pattern.command.updated(pending.pop(0)))
        smp = pattern.next()
        rows.append((smp.t, PHASES.index(smp.phase), smp.step, smp.progress))
    dtype = [("t", "f8"), ("phase", "i8"), ("step", "i8"), ("progress", "f8")]
    return np.array(rows, dtype=dtype)


def resolve_pushes(spec: WalkSpec) -> PushSchedule:
    """The schedule of the walk's pushes of non-zero impulse.

    Raises:
        SpecError: A push's anchor is never reached by the walk (naming the push and its value).
    """
    pushes = spec.disturbances.active_pushes
    if not pushes:
        return no_pushes()
    samples, period = _samples(spec), spec.sim.control_period
    rows: list[tuple[int, int, list[float], bool]] = []
    for p in pushes:
        k = _anchor_sample(p, samples)
        if k is None:
            i = spec.disturbances.pushes.index(p)
            what = f"time {p.time}" if p.time is not None else f"step {p.step}"
            raise SpecError(
                f"disturbances.pushes.{i}: the walk never reaches its anchor, got {what}"
            )
        n = max(1, round(p.duration / period))
        magnitude = p.impulse / (n * period)
        rows.append((k, n, [magnitude * u for u in p.unit], p.frame == "torso"))
    return PushSchedule(
        np.array([r[0] for r in rows], np.int64),
        np.array([r[1] for r in rows], np.int64),
        np.array([r[2] for r in rows], np.float64),
        np.array([r[3] for r in rows], np.bool_),
    )
