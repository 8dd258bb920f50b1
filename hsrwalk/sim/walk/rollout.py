"""One walk at the paper's 5 ms sample: pattern -> CPG -> COM-tracking IK -> physics -> sensors.

:func:`rollout` is pure apart from its own physics engine: given a :class:`~hsrwalk.spec.walk.WalkSpec`
it returns the per-sample trace and the metrics, the same in a worker process or a Ray task, and the
same code drives every engine (:mod:`hsrwalk.sim.engines.engine`). A fall, a numerical blow-up or the
knee-stretch singularity ends the walk and is reported in the metrics, never raised. Joint targets
come only from the pattern and the IK: there is no stabiliser that the paper does not have.

A MuJoCo walk that keeps no trace (an optimisation's, a replicate's, a search's) runs the same loop
compiled with its physics (:mod:`hsrwalk.sim.walk.compiled`, bit for bit this one, tested); everything
else runs :func:`_walk`.

The sagittal and lateral COM come from the MWPG at the constant Zc; the COM height and the swing
foot's lift come from the condition's schedule (:mod:`hsrwalk.sim.walk.vertical`). The mismatch is the
disturbance that the feedback compensates, and it is not hidden.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from hsrwalk.errors import HsrwalkError, InfeasibleCommandError, WorkspaceBoundaryError
from hsrwalk.gait.mwpg import PHASES, CommandEvent, Mwpg
from hsrwalk.sim.disturb.pushes import PushPlacer, PushSchedule, push_force
from hsrwalk.sim.engines.engine import Engine, Sensing
from hsrwalk.sim.engines.terrain import height_grid
from hsrwalk.sim.engines.world import make_world
from hsrwalk.sim.walk import compiled
from hsrwalk.sim.walk.body import BodyTracker
from hsrwalk.sim.walk.scoring import WalkEnd, WalkMetrics, WalkScorer
from hsrwalk.sim.walk.setup import make_pattern, max_samples, settle
from hsrwalk.sim.walk.tracing import TraceWriter
from hsrwalk.sim.walk.vertical import vertical_schedule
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
    w = world or make_world(spec.robot, spec.sim, terrain=height_grid(spec.disturbances))
    try:
        handle = compiled.compiled_handle(spec, w, keep_trace)
        if handle is not None:
            assert isinstance(w, compiled.MujocoEngine)
            scorer, end, pattern, rows = compiled.walk_compiled(spec, w, handle)
            return _with_advance(Rollout(scorer.metrics(pattern, end, rows), None, [], rows), w)
        return _walk(spec, w, keep_trace)
    finally:
        if own:
            w.close()


def _with_advance(result: Rollout, world: Engine) -> Rollout:
    """``result`` with the torso's advance along x since it was put down [m]."""
    start = (
        world.nominal.p_torso if world.start is None else world.start.place(world.nominal.p_torso)
    )
    advance = float(world.sense().base_pos[0] - start[0])
    result.metrics = dataclasses.replace(result.metrics, advance_m=advance)
    return result


class Pusher:
    """The pushes of a walk, handed to the engine before each control sample they act on."""

    def __init__(self, schedule: PushSchedule) -> None:
        self.schedule, self.force = schedule, np.zeros(3)

    def apply(self, k: int, world: Engine, sensed: Sensing) -> Vec | None:
        """Push ``world`` through sample ``k`` if a push acts on it; returns the force [N]."""
        if self.schedule.empty or not push_force(k, self.schedule, sensed.base_quat, self.force):
            return None
        world.push(self.force.copy())
        return self.force


def _walk(spec: WalkSpec, world: Engine, keep_trace: bool) -> Rollout:
    settle(spec, world)
    mg = world.mass * spec.sim.gravity
    height = vertical_schedule(spec)
    pattern = make_pattern(spec, height.lift)
    commands = CommandSchedule(list(spec.gait.changes))
    n_max = max_samples(spec, pattern)
    scorer = WalkScorer(spec, n_max, mg)
    trace = TraceWriter(n_max) if keep_trace else None
    body = BodyTracker(world)
    placer = PushPlacer(spec)
    pusher = Pusher(placer.schedule)
    sensed = world.sense()
    end = WalkEnd()
    while not pattern.done and scorer.k < n_max:
        commands.apply(pattern)
        height.advance(pattern, sensed, mg)
        try:
            smp = pattern.next()
            com = np.array([smp.com[0], smp.com[1], height.com_height(smp)])
            sol = body.solve(pattern.row, com)
        except InfeasibleCommandError as exc:
            end.error = str(exc)
            break
        except WorkspaceBoundaryError as exc:
            end.singular = {"time_s": smp.t, "step": smp.step, "leg": exc.leg, "phase": smp.phase}
            break
        except HsrwalkError as exc:
            end.error = str(exc)
            break
        if placer.unplaced:
            placer.observe(scorer.k, smp.t, PHASES.index(smp.phase), smp.step, smp.progress)
        pushed = pusher.apply(scorer.k, world, sensed)
        world.step(sol.q)
        sensed = world.sense()
        grf_error = scorer.add(pattern.row, sensed)
        if trace is not None:
            lift = (float(com[2]), height.foot_lift(smp))
            trace.add(smp, com, sensed, sol, height.outputs, lift, grf_error, pushed)
        end.outcome = world.outcome(sensed)
        if end.outcome is not None:
            break
    if pattern.done:
        placer.check_reached()
    rows = height.trace()
    result = Rollout(
        scorer.metrics(pattern, end, rows),
        trace.frame(world.model) if trace is not None else None,
        list(pattern.events),
        rows,
    )
    return _with_advance(result, world)
