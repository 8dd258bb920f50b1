"""A MuJoCo walk in one compiled loop: the rollout's controller and MuJoCo's physics, bit for bit.

:func:`~hsrwalk.sim.walk.rollout._walk`, the Python loop, spends about a third of a MuJoCo walk outside
the physics. When nothing needs Python per sample (no trace kept, no command changes, and the
engine offers a :meth:`~hsrwalk.sim.engines.mujoco_engine.MujocoEngine.native_handle`: compiled physics,
ideal FSRs; :func:`compiled_handle`), :func:`walk_compiled` drives the same kernels from numba:

- the pattern comes from a :class:`~hsrwalk.gait.tape.PatternRecorder` of the MWPG (it does not see
  the robot), recorded a chunk ahead; the loop lifts the swing sole in each sample's record;
- per sample, the kernels the Python loop calls, in its order: the CPG step fed by the last sensed
  GRF and the COM height (:func:`~hsrwalk.sim.walk.vertical.cpg_advance`,
  :func:`~hsrwalk.sim.walk.vertical.height_at`, :func:`~hsrwalk.sim.walk.vertical.swing_lift`), the
  COM-tracking IK (:func:`~hsrwalk.sim.walk.body.track_sample`), the physics
  (:func:`~hsrwalk.sim.engines.mjnative.native_step`, torque limits included), the sensing
  (:func:`~hsrwalk.sim.engines.mujoco_engine.read_state`), the scoring
  (:func:`~hsrwalk.sim.walk.scoring.score_sample`, the ZMP's distance outside the support included) and
  the fall test (:func:`~hsrwalk.sim.engines.engine.fall_test`).

The loop itself only drives. It hands back to Python for what is rare or needs Python: the next
chunk of the pattern, the closing quintic of the COM height (once a walk), an IK failure or a
pattern that cannot be planned (their exceptions), and a branch point (:meth:`_Walk.run` pauses
before a push's first sample; :meth:`_Walk.fork` copies the paused walk to walk on at another
impulse: :mod:`hsrwalk.sim.walk.branch`). Tests hold the metrics, CPG rows, events and
final engine state equal to the Python loop's, bit for bit.
"""

from __future__ import annotations

import copy
import math
from typing import NamedTuple

import numpy as np
from numba import njit
from numpy.typing import NDArray

from hsrwalk.balance.damping import ankle_turn
from hsrwalk.balance.force_difference import raise_soles, restore_soles
from hsrwalk.balance.stabilizer import balance_metrics, balance_sample
from hsrwalk.balance.state import BalanceConstants, balance_constants, new_balance
from hsrwalk.errors import WorkspaceBoundaryError
from hsrwalk.gait.mwpg import PHASES
from hsrwalk.gait.tape import PatternRecorder
from hsrwalk.robot.inputs import robot_spec
from hsrwalk.robot.kinematics import kernels
from hsrwalk.robot.kinematics.ik import IkArgs
from hsrwalk.robot.sides import SIDES
from hsrwalk.sim.disturb.pushes import NO_PUSH, WRENCH, PushPlacer, PushSchedule, push_wrench
from hsrwalk.sim.engines.engine import BLOWUP, FALL, Engine, FallConstants, Sensing, fall_test
from hsrwalk.sim.engines.mjnative import native_step, subtree_velocity
from hsrwalk.sim.engines.mujoco_engine import MujocoEngine, NativeHandle, read_state
from hsrwalk.sim.walk.body import new_tracker, track_reachable, track_sample
from hsrwalk.sim.walk.footholds import disturbance_metrics
from hsrwalk.sim.walk.scoring import ScoreConstants, WalkEnd, WalkScorer, score_sample
from hsrwalk.sim.walk.setup import make_pattern, max_samples, settle, weight_tare
from hsrwalk.sim.walk.vertical import (
    HeightConstants,
    closing_quintic,
    cpg_advance,
    height_at,
    swing_lift,
    vertical_schedule,
)
from hsrwalk.spec.walk import WalkSpec

Vec = NDArray[np.float64]

# why the loop returned
DONE, FELL, BLEW_UP, IK_FAILED, CLOSING, UNPLANNED, MORE, PAUSED = range(8)
#: Pattern samples recorded at a time.
CHUNK = 128
# where a sample resumes
START, HEIGHT, SENSE = range(3)

#: The loop's state between calls: the next sample; the CPG rows written; where the sample
#: resumes (START, HEIGHT or SENSE); the last torque-limited physics step of the last sample (or
#: -1); the pattern samples recorded, whether the pattern has ended and whether its last sample
#: failed; an IK failure's status, leg side and hip-ankle distance [m]; F_l + F_r sensed after
#: the last sample [N]; the sample before which the loop pauses (a branch point), or -1.
LOOP = np.dtype(
    [
        ("sample", np.int64), ("cpg_rows", np.int64), ("resume", np.int64),
        ("limited", np.int64), ("recorded", np.int64), ("pattern_done", np.bool_),
        ("pattern_failed", np.bool_), ("ik_status", np.int64), ("ik_side", np.int64),
        ("ik_distance", np.float64), ("force", np.float64), ("stop", np.int64),
    ]
)  # fmt: skip


class WalkConstants(NamedTuple):
    """What the loop reads of the walk: the height kernels' and the scorer's constants, the fall
    thresholds, and the robot's weight m g [N]."""

    height: HeightConstants
    score: ScoreConstants
    fall: FallConstants
    mg: float


class CpgArrays(NamedTuple):
    """The CPG's coefficients and state (advanced), its rows (t [s], o1, o2) written, and the
    weight-shift and closing quintics' coefficients."""

    coef: Vec
    state: Vec
    rows: Vec
    z_init: Vec
    z_final: Vec


class ScoreArrays(NamedTuple):
    """What :func:`~hsrwalk.sim.walk.scoring.score_sample` writes (:attr:`WalkScorer.arrays`)."""

    grf: Vec
    dev: Vec
    outside: Vec
    scored: NDArray[np.bool_]
    phase: NDArray[np.int64]


class PushArgs(NamedTuple):
    """The walk's pushes (:class:`~hsrwalk.sim.disturb.pushes.PushSchedule`), the ``xfrc_applied`` view
    they are written into, the torso's body id, the force (3,) [N] and torque (3,) [N m] of the
    sample, and the ``xipos`` and ``subtree_com`` views (the torso's and the body's COMs)."""

    schedule: PushSchedule
    xfrc: Vec
    torso: int
    force: Vec
    torque: Vec
    xipos: Vec
    subtree_com: Vec


class BalanceArgs(NamedTuple):
    """The stabilizer in the loop (:func:`~hsrwalk.balance.stabilizer.balance_sample`): its
    constants (``c.dcm`` false: the open-loop walk, nothing runs), its record, the legs' joint
    frames (work, (2, 6, 3, 3) and (2, 6, 3)), the engine's COM (x, y) and velocity (4,), the
    weight the FSRs read [N]; and what the truth is read from: ``mj_subtreeVel``'s address
    table (:func:`~hsrwalk.sim.engines.mjnative.native_functions`), the ``mjModel`` and
    ``mjData`` addresses, the ``subtree_com`` and ``subtree_linvel`` views and the torso's id."""

    c: BalanceConstants
    b: np.void
    Rw: Vec
    truth: Vec
    mg: float
    fns: NDArray[np.uintp]
    model: int
    data: int
    com: Vec
    vel: Vec
    torso: int


class PatternEnd(NamedTuple):
    """The pattern's phase and step after the walk's last sample (what completed_steps reads)."""

    phase: str
    step: int


@njit(cache=True)
def _cpg_step(k, before, c, cpg, h, loop) -> None:
    """The CPG step before sample ``k``, its row kept."""
    if cpg_advance(c.height, before, loop.force, c.mg, cpg.coef, cpg.state, h):
        n = loop.cpg_rows
        cpg.rows[n, 0], cpg.rows[n, 1], cpg.rows[n, 2] = before.t + c.height.dt, h.o1, h.o2
        loop.cpg_rows = n + 1


@njit(cache=True)
def _physics(k, q, native, push, loop) -> None:
    """Sample ``k``'s physics to the joint targets ``q`` [rad], pushed (``xfrc_applied`` on the
    torso) if a push acts on it."""
    code = NO_PUSH
    if push.schedule.start.shape[0] > 0:
        i = push.torso
        code = push_wrench(
            k, push.schedule, native.sense.quat, push.xipos[i], push.subtree_com[i], push.force,
            push.torque,
        )  # fmt: skip
    if code != NO_PUSH:
        push.xfrc[push.torso, 0:3] = push.force
    if code == WRENCH:
        push.xfrc[push.torso, 3:6] = push.torque
    loop.limited = native_step(native.step, q)
    if code != NO_PUSH:
        push.xfrc[push.torso, 0:6] = 0.0


@njit(cache=True)
def _balance(row, native, ik, bal) -> None:
    """The stabilizer's sample before the IK of ``row``, on the last sensing and the engine's
    COM state (as :meth:`~hsrwalk.balance.stabilizer.Stabilizer.shift` hands them over)."""
    s, t = native.sense, bal.torso
    subtree_velocity(bal.fns, bal.model, bal.data)
    bal.truth[0], bal.truth[1] = bal.com[t, 0], bal.com[t, 1]
    bal.truth[2], bal.truth[3] = bal.vel[t, 0], bal.vel[t, 1]
    forces, cops = np.empty(2), np.empty((2, 3))
    for side in range(2):
        on = s.soles[side, 0] > 0.0
        forces[side] = s.soles[side, 0] if on else 0.0
        for i in range(3):
            cops[side, i] = s.soles[side, 5 + i] if on else np.nan
    balance_sample(row, s.q, s.quat, forces, cops, s.zmp, bal.truth, bal.mg, bal.c, ik, bal.b,
                   bal.Rw)  # fmt: skip


@njit(cache=True)
def _move(k, row, z, c, h, ik, tracker, b, native, push, loop, bal) -> bool:
    """The COM at height ``z`` (shifted by the stabilizer), the swing sole lifted, the IK (the
    ankles turned by the stabilizer) and the physics of sample ``k``'s ``row``; False on an IK
    failure (kept in ``loop``)."""
    if row.swing < 2:
        row.feet[row.swing].pos[2] = swing_lift(c.height, row.progress, h)
    com = np.array([row.com[0], row.com[1], z])
    if bal.c.dcm:
        _balance(row, native, ik, bal)
        com[0] += bal.b.offset[0]
        com[1] += bal.b.offset[1]
    saved = np.empty(2)
    if bal.c.dcm:
        raise_soles(row, bal.b, saved)
    if bal.c.dcm and bal.c.saturate:
        status, side, distance, _, _ = track_reachable(
            row, com, bal.b.offset, bal.b.offset_vel, ik, tracker, b
        )
    else:
        status, side, distance, _, _ = track_sample(row, com, ik, tracker, b)
    if bal.c.dcm:
        restore_soles(row, saved)
    if status != kernels.OK:
        loop.ik_status, loop.ik_side, loop.ik_distance = status, side, distance
        return False
    if bal.c.dcm:
        q = b.q.copy()  # the IK's own angles stay its next start
        ankle_turn(ik.legs, bal.Rw, bal.b, q)
        _physics(k, q, native, push, loop)
    else:
        _physics(k, b.q, native, push, loop)
    return True


@njit(cache=True)
def _sense(k, row, c, native, score, loop) -> int:
    """Sense after sample ``k``'s physics, score it, and the fall test's outcome."""
    s = native.sense
    tilt, speed, finite = read_state(s)
    fl = s.soles[0, 0] if s.soles[0, 0] > 0.0 else 0.0
    fr = s.soles[1, 0] if s.soles[1, 0] > 0.0 else 0.0
    loop.force = fl + fr
    g = score
    score_sample(
        k, row, loop.force, s.zmp[0], s.zmp[1], c.score, g.grf, g.dev, g.outside, g.scored, g.phase
    )
    return fall_test(finite, speed, s.base[2], tilt, c.fall)


@njit(cache=True)
def walk_loop(tape, c, cpg, h, loop, ik, tracker, b, native, push, score, bal) -> int:
    """Samples ``loop.sample`` on until the tape ends or Python is needed; returns why it stopped.

    Args:
        tape: The recorder's (before, samples) records.
        c: :class:`WalkConstants`.
        cpg: :class:`CpgArrays`.
        h: The :data:`~hsrwalk.sim.walk.vertical.HEIGHT_STATE` record.
        loop: The :data:`LOOP` record.
        ik: :class:`~hsrwalk.robot.kinematics.ik.IkArgs`.
        tracker: The :data:`~hsrwalk.sim.walk.body.TRACKER` record.
        b: :class:`~hsrwalk.sim.walk.body.IkBuffers`.
        native: The engine's :class:`~hsrwalk.sim.engines.mujoco_engine.NativeHandle`.
        push: :class:`PushArgs`.
        score: :class:`ScoreArrays`.
        bal: :class:`BalanceArgs`.
    """
    before, samples = tape
    while True:
        k = loop.sample
        if k >= loop.recorded:
            return DONE if loop.pattern_done else MORE
        if k == loop.stop and loop.resume == START:
            return PAUSED
        row = samples[k]
        if loop.resume == START:
            if c.height.cpg:
                _cpg_step(k, before[k], c, cpg, h, loop)
            if loop.pattern_failed and k == loop.recorded - 1:
                return UNPLANNED
            loop.resume = HEIGHT
        if loop.resume == HEIGHT:
            z = height_at(c.height, row.phase, row.t, h, cpg.z_init, cpg.z_final)
            if math.isnan(z):
                return CLOSING
            if not _move(k, row, z, c, h, ik, tracker, b, native, push, loop, bal):
                return IK_FAILED
            loop.resume = SENSE
        why = _sense(k, row, c, native, score, loop)
        loop.sample, loop.resume = k + 1, START
        if why == FALL:
            return FELL
        if why == BLOWUP:
            return BLEW_UP


def compiled_handle(spec: WalkSpec, world: Engine, keep_trace: bool) -> NativeHandle | None:
    """The engine's handle if :func:`walk_compiled` can walk ``spec`` in ``world``, else None
    (the Python loop walks it): no trace kept, no command changes, a MuJoCo engine with a
    :meth:`~hsrwalk.sim.engines.mujoco_engine.MujocoEngine.native_handle`."""
    if keep_trace or spec.gait.changes or not isinstance(world, MujocoEngine):
        return None
    return world.native_handle()


def _sensed_into(handle: NativeHandle, s: Sensing) -> None:
    """The sensing ``s`` into the handle's arrays (the loop's first sample reads them as the
    Python loop reads the sensing before its first sample)."""
    h = handle.sense
    h.quat[:], h.q[:], h.base[:], h.zmp[:] = s.base_quat, s.q, s.base_pos, s.zmp
    for k, foot in enumerate((s.left, s.right)):
        h.soles[k, 0], h.soles[k, 1:5], h.soles[k, 5:8] = foot.force, foot.fsr, foot.cop


def _sensing(handle: NativeHandle) -> tuple[Vec, ...]:
    """The handle's own sensing arrays (the rest are ``mjData``'s and the engine's)."""
    s = handle.sense
    return s.q, s.base, s.quat, s.soles, s.zmp


#: What a finished compiled walk hands back: the scorer, how it ended, the pattern's state at
#: the end, and the CPG rows (t [s], o1, o2).
Walked = tuple[WalkScorer, WalkEnd, PatternEnd, Vec]


class _Walk:
    """The records :func:`walk_loop` works on, and the Python it hands back to."""

    #: The handle's sensing (:func:`_sensing`) when :meth:`run` paused at a branch point.
    sensed: tuple[Vec, ...] = ()
    #: Why :meth:`run` last returned.
    why: int = MORE

    def __init__(
        self,
        spec: WalkSpec,
        world: MujocoEngine,
        handle: NativeHandle,
        tape: PatternRecorder,
    ) -> None:
        self.spec, self.world, self.handle, self.tape = spec, world, handle, tape
        xfrc = world.data.xfrc_applied
        self.placer = PushPlacer(spec)
        d = world.data
        self.push = PushArgs(
            self.placer.schedule, xfrc, world.mj.torso, np.zeros(3), np.zeros(3), d.xipos,
            d.subtree_com,
        )  # fmt: skip
        height = vertical_schedule(spec)
        mg = weight_tare(spec, world)
        self.scorer = WalkScorer(spec, tape.n_max, mg)
        self.c = WalkConstants(height.constants, self.scorer.constants, world.fall, mg)
        rows = np.zeros((tape.n_max, 3))
        self.cpg = CpgArrays(height.coef, height.cpg, rows, height.z_init, height.z_final)
        self.h = height.state
        self.loop = np.zeros(1, LOOP)[0]
        self.loop["stop"] = -1
        s = world.sense()
        self.loop["force"] = s.left.force + s.right.force
        _sensed_into(handle, s)  # what sample 0 reads: a push turns with its quat, the stabilizer
        self.ik: IkArgs = world.ik.args
        self.tracker, self.b = new_tracker(world)
        self.bal = _balance_args(spec, world, handle, mg)

    def run(self, branch: int | None = None) -> int:
        """The loop from its next sample to its end, handing the pattern's chunks and the closing
        quintic to Python; with ``branch`` (a push's row in the schedule), until the first sample
        of that push (PAUSED before it)."""
        while True:
            why = walk_loop(
                (self.tape.before, self.tape.samples), self.c, self.cpg, self.h, self.loop,
                self.ik, self.tracker, self.b, self.handle, self.push,
                ScoreArrays(*self.scorer.arrays), self.bal,
            )  # fmt: skip
            if why == CLOSING:
                t = float(self.tape.samples[self.loop["sample"]]["t"])
                closing_quintic(self.c.height, t, self.h, self.cpg.z_final)
            elif why == MORE:
                tape, first = self.tape, self.tape.n
                tape.extend(tape.n + CHUNK)
                if self.placer.unplaced:
                    self.placer.observe_rows(tape.samples, first, tape.n)
                self.loop["recorded"], self.loop["pattern_done"] = tape.n, tape.complete
                self.loop["pattern_failed"] = tape.failed is not None
                self.loop["stop"] = self._stop(branch)
            elif why == PAUSED and self.loop["sample"] == self.placer.capture_sample:
                s = self.handle.sense
                contact = (bool(s.soles[0, 0] > 0.0), bool(s.soles[1, 0] > 0.0))
                self.placer.record_capture(self.world, contact, s.quat)
                self.loop["stop"] = self._stop(branch)
            else:
                if why == DONE:
                    self.placer.check_reached()
                if why == PAUSED:
                    self.sensed = tuple(a.copy() for a in _sensing(self.handle))
                self.why = why
                return why

    def _stop(self, branch: int | None) -> int:
        """The sample before which the loop pauses next: the first push's first sample while its
        capture-point bound is due (:meth:`~hsrwalk.sim.disturb.pushes.PushPlacer.record_capture`),
        else the ``branch`` push's first sample, else none (-1)."""
        due = self.placer.capture_sample
        if due >= 0:
            return due
        return int(self.placer.schedule.start[branch]) if branch is not None else -1

    def fork(self, spec: WalkSpec) -> _Walk:
        """A copy of this walk paused at a branch point (the engine and the handle shared, not
        copied) that walks on as ``spec``, whose pushes are this walk's but for the impulse of
        the last."""
        shared = (self.world, self.handle, self.push.xfrc, self.ik, self.spec, self.bal.com,
                  self.bal.vel)  # fmt: skip
        walk = copy.deepcopy(self, {id(x): x for x in shared})
        walk.spec, walk.placer = spec, self.placer.rebranched(spec)
        p = self.push
        walk.push = PushArgs(
            walk.placer.schedule, p.xfrc, p.torso, np.zeros(3), np.zeros(3), p.xipos,
            p.subtree_com,
        )  # fmt: skip
        walk.loop["stop"] = -1
        for a, saved in zip(_sensing(self.handle), self.sensed, strict=True):
            a[...] = saved  # what the handle sensed at the pause: a push turns with its quat
        return walk

    def end(self, why: int) -> tuple[WalkEnd, PatternEnd]:
        """How the walk ended and the pattern's state then."""
        end, tape, k = WalkEnd(), self.tape, int(self.loop["sample"])
        row = k - 1  # the last sample walked
        if why in (FELL, BLEW_UP):
            end.outcome = "fall" if why == FELL else "blowup"
        elif why == IK_FAILED:
            status, side = int(self.loop["ik_status"]), int(self.loop["ik_side"])
            exc = self.world.ik.leg.error(status, SIDES[side], float(self.loop["ik_distance"]))
            smp, row = tape.samples[k], k
            if isinstance(exc, WorkspaceBoundaryError):
                end.singular = {
                    "time_s": float(smp["t"]), "step": int(smp["step"]), "leg": exc.leg,
                    "phase": PHASES[int(smp["phase"])],
                }  # fmt: skip
            else:
                end.error = str(exc)
        elif why == UNPLANNED:
            end.error = tape.failed
        if why in (DONE, UNPLANNED):
            return end, PatternEnd(PHASES[tape.end[0]], tape.end[1])
        smp = tape.samples[row]
        return end, PatternEnd(PHASES[int(smp["phase"])], int(smp["step"]))

    def finish(self, why: int) -> Walked:
        """The scorer, the end, and the CPG rows; the engine's clock moved on."""
        k = int(self.loop["sample"])
        self.scorer.k = k
        self.scorer.extra = disturbance_metrics(self.spec, self.world.terrain, self.placer)
        if self.bal.c.dcm:
            self.scorer.extra.update(balance_metrics(self.bal.b))
        self.world.advance_clock(k, int(self.loop["limited"]))
        end, pattern = self.end(why)
        n = int(self.loop["cpg_rows"]) if self.c.height.cpg else 0
        return self.scorer, end, pattern, self.cpg.rows[:n].copy()


def _balance_args(
    spec: WalkSpec, world: MujocoEngine, handle: NativeHandle, mg: float
) -> BalanceArgs:
    """The stabilizer of ``spec`` in the loop (its constants say whether it runs)."""
    robot = robot_spec(spec.controller)
    foot = robot.legs.foot
    c = balance_constants(spec.balance, robot.nominal.com_height, spec.sim.gravity,
                          spec.sim.control_period, foot.length, foot.width)  # fmt: skip
    step, d = handle.step, world.data
    return BalanceArgs(
        c, new_balance(), np.zeros((2, 6, 3, 3)), np.zeros(4), mg,
        step.fns, step.model, step.data, d.subtree_com, d.subtree_linvel, world.mj.torso,
    )  # fmt: skip


def walk_compiled(spec: WalkSpec, world: MujocoEngine, handle: NativeHandle) -> Walked:
    """Settle, then walk ``spec`` in the compiled loop (``handle``: :func:`compiled_handle`),
    pushed by the spec's pushes, placed on the walk's own tape as it is recorded
    (:class:`~hsrwalk.sim.disturb.pushes.PushPlacer`).

    Returns:
        The scorer (its metrics are the walk's), how it ended, the pattern's state at the end, and
        the CPG rows (t [s], o1, o2).
    """
    walk = start_compiled(spec, world, handle)
    return walk.finish(walk.run())


def start_compiled(spec: WalkSpec, world: MujocoEngine, handle: NativeHandle) -> _Walk:
    """Settle ``world`` and set up the compiled walk of ``spec`` before its first sample."""
    settle(spec, world)
    pattern = make_pattern(spec, lambda s: 0.0)
    tape = PatternRecorder(pattern, max_samples(spec, pattern))
    return _Walk(spec, world, handle, tape)
