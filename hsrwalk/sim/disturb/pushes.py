"""A walk's pushes placed on control samples: which samples each push acts on, and its force.

The MWPG does not see the robot, so a push anchored to the gait (a step's single or double
support, a fraction of the way through it) falls on the same control sample whatever the robot
does: :class:`PushPlacer` finds it in the walk's own pattern as the walk plans it (no second
pattern is built). A push acts on
``n = max(1, round(duration / T))`` whole control samples (T the control period, so on whole
physics steps), with the constant force ``impulse / (n T)`` along its direction: its impulse is
exact. A direction in the torso frame turns with the torso: it is rotated by the torso's
orientation sensed before each sample. A named direction (``inward``, ``outward``, ``forward``,
``backward``) is resolved against the support foot of the push's first sample when the push is
placed. :func:`push_wrench` is the one kernel both walk loops (the Python one and the compiled one)
call, so that they push alike, bit for bit.

Where the force acts: at the torso link's COM (``point: torso_com``, the engines' external force
on the torso), or at the whole body's COM (``body_com``): the force on the torso's COM plus the
torque ``r x F`` of the lever ``r`` from the torso's COM to the body's, both taken as the engine
knows them before the sample (:meth:`~hsrwalk.sim.engines.engine.Engine.com_points`) and held over
its physics steps. Each push's point (its world position [m]) at its first sample is kept in
:attr:`PushSchedule.at`.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numba import njit
from numpy.typing import NDArray

from hsrwalk.errors import SpecError
from hsrwalk.gait.kernels import DOUBLE_SUPPORT, SINGLE_SUPPORT
from hsrwalk.sim.disturb.capture import CaptureBound, capture_bound, sole_poses
from hsrwalk.spec.disturbance import SUPPORT_NONE, PushSpec
from hsrwalk.spec.walk import WalkSpec

if TYPE_CHECKING:
    from hsrwalk.sim.engines.engine import Engine

Vec = NDArray[np.float64]
IntArray = NDArray[np.int64]


class PushSchedule(NamedTuple):
    """The resolved pushes, one row each.

    Attributes:
        start: First control sample the push acts on.
        span: Control samples it acts on.
        force: Its force (3,) [N], in the world frame or the torso's.
        torso: Whether ``force`` is in the torso frame.
        body_com: Whether it acts at the whole body's COM (else at the torso's).
        at: Out: where it acted at its first sample (3,) [m] (NaN until then).
    """

    start: IntArray
    span: IntArray
    force: Vec
    torso: NDArray[np.bool_]
    body_com: NDArray[np.bool_]
    at: Vec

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


@njit(cache=True)
def _turned(f: Vec, torso: bool, quat: Vec) -> tuple[float, float, float]:
    """``f`` in the world frame: turned by ``quat`` (x, y, z, w) if in the torso frame."""
    if not torso:
        return f[0], f[1], f[2]
    x, y, z, w = quat[0], quat[1], quat[2], quat[3]
    cx, cy, cz = y * f[2] - z * f[1], z * f[0] - x * f[2], x * f[1] - y * f[0]
    return (
        f[0] + 2.0 * (w * cx + y * cz - z * cy),
        f[1] + 2.0 * (w * cy + z * cx - x * cz),
        f[2] + 2.0 * (w * cz + x * cy - y * cx),
    )


#: What :func:`push_wrench` returns: no push acts, a force at the torso's COM only, or a force
#: and a torque about the torso's COM.
NO_PUSH, FORCE, WRENCH = 0, 1, 2


@njit(cache=True)
def push_wrench(
    k: int, s, quat: Vec, torso_com: Vec, body_com: Vec, force: Vec, torque: Vec
) -> int:
    """The pushes acting on sample ``k`` as a force at the torso's COM and a torque about it
    (world frame), each push's point kept in ``s.at`` at its first sample.

    Args:
        k: The control sample.
        s: The :class:`PushSchedule`.
        quat: The torso's orientation (x, y, z, w) sensed before the sample.
        torso_com: The torso link's COM before the sample [m].
        body_com: The whole body's COM before the sample [m].
        force: Out: the force (3,) [N] (:func:`push_force`'s).
        torque: Out: the torque (3,) [N m] of the ``body_com`` pushes about the torso's COM.

    Returns:
        :data:`NO_PUSH`, :data:`FORCE` (no torque) or :data:`WRENCH`.
    """
    if not push_force(k, s, quat, force):
        return NO_PUSH
    torque[:] = 0.0
    code = FORCE
    rx, ry, rz = body_com[0] - torso_com[0], body_com[1] - torso_com[1], body_com[2] - torso_com[2]
    for i in range(s.start.shape[0]):
        if not s.start[i] <= k < s.start[i] + s.span[i]:
            continue
        if k == s.start[i]:
            s.at[i, :] = body_com if s.body_com[i] else torso_com
        if not s.body_com[i]:
            continue
        fx, fy, fz = _turned(s.force[i], s.torso[i], quat)
        torque[0] += ry * fz - rz * fy
        torque[1] += rz * fx - rx * fz
        torque[2] += rx * fy - ry * fx
        code = WRENCH
    return code


#: The push metrics of a walk without any push.
NO_PUSH_METRICS: dict[str, float | str] = {
    "push_point_x_m": math.nan,
    "push_point_y_m": math.nan,
    "push_point_z_m": math.nan,
    "push_start_s": math.nan,
    "push_support": "",
    "push_com_vel_x_mps": math.nan,
    "push_com_vel_y_mps": math.nan,
    "push_omega_per_s": math.nan,
    "push_capture_x_m": math.nan,
    "push_capture_y_m": math.nan,
    "push_capture_margin_m": math.nan,
    "push_capture_bound_ns": math.nan,
}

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
        n = len(self.pushes)
        self.spans = [max(1, round(p.duration / period)) for p in self.pushes]
        self.schedule = PushSchedule(
            np.full(n, UNPLACED, np.int64),
            np.array(self.spans, np.int64),
            np.zeros((n, 3), np.float64),
            np.array([p.frame == "torso" for p in self.pushes], np.bool_),
            np.array([p.point == "body_com" for p in self.pushes], np.bool_),
            np.full((n, 3), np.nan),
        )
        for i, p in enumerate(self.pushes):
            if not isinstance(p.direction, str):
                self.resolve(i, SUPPORT_NONE)
        self.unplaced = list(range(n))
        #: Each push's start time [s] and support foot code at its first sample (once placed).
        self.placed: dict[int, tuple[float, int]] = {}
        #: The capture-point bound before the first push's first sample (:meth:`record_capture`).
        self.capture: CaptureBound | None = None

    def first(self) -> int:
        """The placed push that starts first (the one the walk's push metrics describe)."""
        return min(self.placed, key=lambda j: (int(self.schedule.start[j]), j))

    @property
    def capture_sample(self) -> int:
        """The sample before whose physics :meth:`record_capture` is due (the first placed
        push's first sample), or -1 (recorded already, or no push placed yet)."""
        if self.capture is not None or not self.placed:
            return -1
        return int(self.schedule.start[self.first()])

    def record_capture(self, world: Engine, contact: tuple[bool, bool], quat: Vec) -> None:
        """Keep the capture-point bound of the first push (:func:`~hsrwalk.sim.disturb.capture.capture_bound`)
        from ``world``'s state before its first sample: the body's COM and velocity, the soles
        in ``contact`` as last sensed, the push's direction turned by the torso's sensed ``quat``
        (x, y, z, w) when it is in the torso frame."""
        i = self.first()
        s, legs = self.schedule, world.robot_spec.legs
        com, vel = world.com_state()
        soles = sole_poses(world.foot_frames(), legs.foot, legs.ankle_height)
        # the push's unit direction, not its force: a walk branched from another's capture
        # (another impulse) gets the bound to the bit
        unit = np.array(self.pushes[i].unit_at(self.placed[i][1]), np.float64)
        direction = np.array(_turned(unit, bool(s.torso[i]), np.asarray(quat, np.float64)))
        self.capture = capture_bound(
            world.mass, self.spec.sim.gravity, com, vel, soles, contact, direction, legs.foot
        )

    def resolve(self, i: int, support: int) -> None:
        """Set push ``i``'s force [N] along its direction resolved for ``support`` (0 left,
        1 right, 2 both).

        Raises:
            SpecError: A lateral name and no single support (naming the push and the value).
        """
        p, n, period = self.pushes[i], self.spans[i], self.spec.sim.control_period
        try:
            unit = p.unit_at(support)
        except ValueError as exc:
            j = self.spec.disturbances.pushes.index(p)
            raise SpecError(f"disturbances.pushes.{j}.{exc}") from None
        self.schedule.force[i] = [p.impulse / (n * period) * u for u in unit]

    def _place(self, i: int, k: int, t: float, support: int) -> None:
        self.schedule.start[i] = k
        self.placed[i] = (float(t), int(support))
        if isinstance(self.pushes[i].direction, str):
            self.resolve(i, int(support))
        self.unplaced.remove(i)

    def observe(
        self, k: int, t: float, phase: int, step: int, progress: float, support: int = SUPPORT_NONE
    ) -> None:
        """Place every unplaced push whose anchor sample ``k`` meets (time [s], phase code, step,
        progress in the phase, support foot code: 0 left, 1 right, 2 both)."""
        for i in list(self.unplaced):
            if _meets(self.pushes[i], t, phase, step, progress):
                self._place(i, k, t, support)

    def observe_rows(self, samples: np.ndarray, first: int, end: int) -> None:
        """Place pushes on recorded samples ``first`` to ``end - 1``
        (:data:`~hsrwalk.gait.kernels.SAMPLE` records)."""
        rows = samples[first:end]
        for i in list(self.unplaced):
            hits = np.flatnonzero(_meets(self.pushes[i], *(rows[c] for c in _FIELDS)))
            if hits.size:
                row = rows[int(hits[0])]
                self._place(i, first + int(hits[0]), row["t"], row["support"])

    def metrics(self) -> dict[str, float | str]:
        """The walk metrics of its first push (by start): where it acted at its first sample
        (``push_point_x_m``, ``_y_m``, ``_z_m`` [m]), its start time ``push_start_s`` [s] and its
        support foot ``push_support`` (``left``, ``right`` or ``double``); NaN and '' with no push
        placed (or a point not reached: the walk ended before)."""
        out: dict[str, float | str] = dict(NO_PUSH_METRICS)
        if not self.placed:
            return out
        i = self.first()
        t, support = self.placed[i]
        x, y, z = (float(v) for v in self.schedule.at[i])
        side = ("left", "right", "double")[min(support, SUPPORT_NONE)]
        out.update(push_point_x_m=x, push_point_y_m=y, push_point_z_m=z, push_start_s=t)
        out["push_support"] = side
        c = self.capture
        if c is not None:
            out.update(
                push_com_vel_x_mps=float(c.com_vel[0]), push_com_vel_y_mps=float(c.com_vel[1]),
                push_omega_per_s=c.omega, push_capture_x_m=float(c.capture[0]),
                push_capture_y_m=float(c.capture[1]), push_capture_margin_m=c.margin,
                push_capture_bound_ns=c.bound,
            )  # fmt: skip
        return out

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
        placer.schedule.at[:] = self.schedule.at[:n]
        placer.unplaced = [i for i in self.unplaced if i < n]
        placer.placed = {i: placed for i, placed in self.placed.items() if i < n}
        if placer.placed and self.capture is not None and self.first() == placer.first():
            placer.capture = self.capture
        for i, (_, support) in placer.placed.items():
            if isinstance(placer.pushes[i].direction, str):
                placer.resolve(i, support)  # a named direction, resolved where it was placed
        return placer


_FIELDS = ("t", "phase", "step", "progress")


def _meets(p: PushSpec, t, phase, step, progress):
    """Whether a sample (scalars) or samples (arrays) meet push ``p``'s anchor."""
    if p.time is not None:
        return t >= p.time - 1e-12
    code = SINGLE_SUPPORT if p.support == "single" else DOUBLE_SUPPORT
    return (phase == code) & (step == p.step) & (progress >= p.phase - 1e-12)
