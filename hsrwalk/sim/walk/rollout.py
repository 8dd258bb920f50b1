"""One walk at the paper's 5 ms sample: pattern -> CPG -> COM-tracking IK -> physics -> sensors.

:func:`rollout` is pure apart from its own physics engine: given a :class:`~hsrwalk.spec.walk.WalkSpec`
it returns the per-sample trace and the metrics, the same in a worker process or a Ray task, and the
same code drives every engine (:mod:`hsrwalk.sim.engines.engine`). A fall, a numerical blow-up or the
knee-stretch singularity ends the walk and is reported in the metrics, never raised. Joint targets
come only from the pattern and the IK, open loop as in the paper, unless the spec's ``balance``
names a stabilizer (:mod:`hsrwalk.balance.stabilizer`: it shifts the COM the IK tracks and turns
the ankles, from the sensed state).

A MuJoCo walk that keeps no trace (an optimisation's, a replicate's, a search's) runs the same loop
compiled with its physics (:mod:`hsrwalk.sim.walk.compiled`, bit for bit this one, tested); everything
else runs :func:`_walk`. Both loops walk in three parts, the set-up (:func:`start_walk`), the samples
from the next one to the end (:func:`walk_on`) and the result (:func:`finish_walk`), so that a walk
paused at a push can be copied and walked on at other impulses (:mod:`hsrwalk.sim.walk.branch`).

The sagittal and lateral COM come from the MWPG at the constant Zc; the COM height and the swing
foot's lift come from the condition's schedule (:mod:`hsrwalk.sim.walk.vertical`). The mismatch is the
disturbance that the feedback compensates, and it is not hidden.
"""

from __future__ import annotations

import copy
import dataclasses
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from hsrwalk.balance.stabilizer import Stabilizer
from hsrwalk.errors import HsrwalkError, InfeasibleCommandError, WorkspaceBoundaryError
from hsrwalk.gait.mwpg import PHASES, CommandEvent, Mwpg, Sample
from hsrwalk.robot.kinematics.ik import BodySolution
from hsrwalk.sim.disturb.pushes import WRENCH, PushPlacer, PushSchedule, push_force, push_wrench
from hsrwalk.sim.engines.engine import Engine, Sensing
from hsrwalk.sim.engines.world import make_world
from hsrwalk.sim.walk import compiled
from hsrwalk.sim.walk.body import BodyTracker
from hsrwalk.sim.walk.footholds import disturbance_metrics, walk_terrain
from hsrwalk.sim.walk.scoring import WalkEnd, WalkMetrics, WalkScorer
from hsrwalk.sim.walk.setup import make_pattern, max_samples, settle, weight_tare
from hsrwalk.sim.walk.tracing import TraceWriter
from hsrwalk.sim.walk.vertical import VerticalSchedule, vertical_schedule
from hsrwalk.spec.gait import CommandChange
from hsrwalk.spec.walk import WalkSpec

Vec = NDArray[np.float64]


@dataclass
class Rollout:
    """The result of one walk.

    Attributes:
        metrics: Scalar results.
        trace: Per-sample columns (see :data:`~hsrwalk.sim.walk.tracing.TRACE_COLUMNS`), or None when
            not kept.
        events: Command changes and what became of them.
        cpg_trace: Rows (t [s], o1, o2) of the CPG while it runs (single and double support), for
            the constraint analysis; empty in the constant-height condition.
    """

    metrics: WalkMetrics
    trace: pd.DataFrame | None
    events: list[CommandEvent] = field(default_factory=list)
    cpg_trace: Vec = field(default_factory=lambda: np.zeros((0, 3)))


class CommandSchedule:
    """The spec's command changes, handed to the pattern when their time comes."""

    def __init__(self, changes: list[CommandChange]) -> None:
        self.pending = sorted(changes, key=lambda c: c.time)

    def apply(self, pattern: Mwpg) -> None:
        """Give the pattern every change due at its current time."""
        while self.pending and self.pending[0].time <= pattern.t + 1e-12:
            pattern.set_command(pattern.command.updated(self.pending.pop(0)))


def rollout(spec: WalkSpec, keep_trace: bool = True, world: Engine | None = None) -> Rollout:
    """Walk once and score it.

    Args:
        spec: The walk.
        keep_trace: Build the per-sample trace (the metrics need only a few columns).
        world: An existing engine for this robot and sim spec to reuse (it is reset); default a new
            one of ``spec.sim.engine``.

    Returns:
        The metrics, trace and command events.
    """
    own = world is None
    w = world or new_world(spec)
    try:
        handle = compiled.compiled_handle(spec, w, keep_trace)
        if handle is not None:
            assert isinstance(w, compiled.MujocoEngine)
            return compiled_result(compiled.walk_compiled(spec, w, handle), w)
        return _walk(spec, w, keep_trace)
    finally:
        if own:
            w.close()


def new_world(spec: WalkSpec) -> Engine:
    """A new engine of ``spec.sim.engine`` for the walk's robot, sim spec and ground."""
    return make_world(
        spec.robot,
        spec.sim,
        terrain=walk_terrain(spec),
        controller=spec.controller_robot,
    )


def compiled_result(walked: compiled.Walked, world: Engine) -> Rollout:
    """The result of a compiled walk in ``world`` (:func:`~hsrwalk.sim.walk.compiled.walk_compiled`'s
    scorer, end, pattern state and CPG rows)."""
    scorer, end, pattern, rows = walked
    return _with_advance(Rollout(scorer.metrics(pattern, end, rows), None, [], rows), world)


def _with_advance(result: Rollout, world: Engine) -> Rollout:
    """``result`` with the torso's advance along x since it was put down [m]."""
    start = world.stance if world.start is None else world.start.place(world.stance)
    advance = float(world.sense().base_pos[0] - start[0])
    result.metrics = dataclasses.replace(result.metrics, advance_m=advance)
    return result


class Pusher:
    """The pushes of a walk, handed to the engine before each control sample they act on."""

    def __init__(self, schedule: PushSchedule) -> None:
        self.schedule, self.force, self.torque = schedule, np.zeros(3), np.zeros(3)

    def apply(self, k: int, world: Engine, sensed: Sensing) -> Vec | None:
        """Push ``world`` through sample ``k`` if a push acts on it; returns the force [N]."""
        s = self.schedule
        if s.empty or not push_force(k, s, sensed.base_quat, self.force):
            return None
        torso_com, body_com = world.com_points()
        code = push_wrench(k, s, sensed.base_quat, torso_com, body_com, self.force, self.torque)
        world.push(self.force.copy(), self.torque.copy() if code == WRENCH else None)
        return self.force


def _walk(spec: WalkSpec, world: Engine, keep_trace: bool) -> Rollout:
    state = start_walk(spec, world, keep_trace)
    walk_on(state)
    return finish_walk(state)


@dataclass
class WalkState:
    """A walk of the Python loop between two of its steps: the controller, the engine it drives
    and the last sensing (:func:`start_walk`, :func:`walk_on`, :func:`finish_walk`).

    Attributes:
        pending: A sample planned (pattern, CPG, IK and push placement done) but not yet walked:
            (pattern sample, COM [m], IK solution); None between samples.
    """

    spec: WalkSpec
    world: Engine
    mg: float
    height: VerticalSchedule
    pattern: Mwpg
    commands: CommandSchedule
    n_max: int
    scorer: WalkScorer
    trace: TraceWriter | None
    body: BodyTracker
    placer: PushPlacer
    pusher: Pusher
    sensed: Sensing
    balance: Stabilizer | None = None
    end: WalkEnd = field(default_factory=WalkEnd)
    pending: tuple[Sample, Vec, BodySolution] | None = None

    def fork(self, spec: WalkSpec) -> WalkState:
        """A copy of this walk (its engine shared, not copied) that walks on as ``spec``, whose
        pushes are this walk's but for the impulse of the last (placed as here so far)."""
        shared = (
            self.world,
            self.spec,
            *((self.balance.world, self.balance.ik) if self.balance else ()),
        )
        state = copy.deepcopy(self, {id(x): x for x in shared})
        state.spec, state.placer = spec, state.placer.rebranched(spec)
        state.pusher = Pusher(state.placer.schedule)
        return state


def start_walk(spec: WalkSpec, world: Engine, keep_trace: bool) -> WalkState:
    """Settle ``world`` and set up the walk of ``spec`` before its first sample."""
    settle(spec, world)
    mg = weight_tare(spec, world)
    height = vertical_schedule(spec)
    pattern = make_pattern(spec, height.lift)
    n_max = max_samples(spec, pattern)
    placer = PushPlacer(spec)
    return WalkState(
        spec, world, mg, height, pattern, CommandSchedule(list(spec.gait.changes)), n_max,
        WalkScorer(spec, n_max, mg), TraceWriter(n_max) if keep_trace else None,
        BodyTracker(world), placer, Pusher(placer.schedule), world.sense(),
        None if spec.balance.open_loop else Stabilizer(spec, world, mg),
    )  # fmt: skip


def walk_on(state: WalkState, branch: int | None = None) -> bool:
    """Walk ``state`` on from its next sample to the walk's end.

    Args:
        state: The walk, advanced in place.
        branch: A push's row in the schedule: pause once it is placed on the sample about to be
            walked (that sample planned, kept in ``state.pending``, its physics not run).

    Returns:
        Whether it paused at ``branch`` (else the walk ended).
    """
    while True:
        if state.pending is None:
            if state.pattern.done or state.scorer.k >= state.n_max:
                return False
            state.pending = _plan(state)
            if state.pending is None:
                return False
            if branch is not None and state.placer.schedule.start[branch] == state.scorer.k:
                return True
        smp, com, sol = state.pending
        state.pending = None
        if not _act(state, smp, com, sol):
            return False


def _plan(state: WalkState) -> tuple[Sample, Vec, BodySolution] | None:
    """The next sample's command changes, CPG step, pattern sample, COM, IK and push placement;
    None when the walk ends there (kept in ``state.end``)."""
    pattern, height, end = state.pattern, state.height, state.end
    state.commands.apply(pattern)
    height.advance(pattern, state.sensed, state.mg)
    try:
        smp = pattern.next()
        com = np.array([smp.com[0], smp.com[1], height.com_height(smp)])
        reach = None
        if state.balance is not None:
            com[:2] += state.balance.shift(pattern.row, state.sensed)
            reach = state.balance.b if state.balance.c.saturate else None
        if state.balance is None:
            sol = state.body.solve(pattern.row, com, reach)
        else:
            state.balance.raise_soles(pattern.row)
            try:
                sol = state.body.solve(pattern.row, com, reach)
            finally:
                state.balance.restore_soles(pattern.row)
            state.balance.turn_ankles(sol.q)
    except InfeasibleCommandError as exc:
        end.error = str(exc)
        return None
    except WorkspaceBoundaryError as exc:
        end.singular = {"time_s": smp.t, "step": smp.step, "leg": exc.leg, "phase": smp.phase}
        return None
    except HsrwalkError as exc:
        end.error = str(exc)
        return None
    if state.placer.unplaced:
        support = int(state.pattern.row["support"])
        state.placer.observe(
            state.scorer.k, smp.t, PHASES.index(smp.phase), smp.step, smp.progress, support
        )
    return smp, com, sol


def _act(state: WalkState, smp: Sample, com: Vec, sol: BodySolution) -> bool:
    """A planned sample's push, physics, sensing, scoring and trace row; False when the robot
    fell or blew up (kept in ``state.end``)."""
    world, scorer, placer = state.world, state.scorer, state.placer
    if scorer.k == placer.capture_sample:
        s = state.sensed
        placer.record_capture(world, (s.left.contact, s.right.contact), s.base_quat)
    pushed = state.pusher.apply(scorer.k, world, state.sensed)
    world.step(sol.q)
    state.sensed = sensed = world.sense()
    grf_error = scorer.add(state.pattern.row, sensed)
    if state.trace is not None:
        lift = (float(com[2]), state.height.foot_lift(smp))
        balance = state.balance.b if state.balance is not None else None
        state.trace.add(
            smp, com, sensed, sol, state.height.outputs, lift, grf_error, pushed, balance
        )
    state.end.outcome = world.outcome(sensed)
    return state.end.outcome is None


def finish_walk(state: WalkState) -> Rollout:
    """The result of a walk that :func:`walk_on` walked to its end."""
    if state.pattern.done:
        state.placer.check_reached()
    rows = state.height.trace()
    trace = state.trace
    state.scorer.extra = disturbance_metrics(state.spec, state.world.terrain, state.placer)
    if state.balance is not None:
        state.scorer.extra.update(state.balance.metrics())
    result = Rollout(
        state.scorer.metrics(state.pattern, state.end, rows),
        trace.frame(state.world.model) if trace is not None else None,
        list(state.pattern.events),
        rows,
    )
    return _with_advance(result, state.world)
