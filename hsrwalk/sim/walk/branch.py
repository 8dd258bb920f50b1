"""The walks of a push grid branched at the push: walked once up to it, then each impulse on.

A robustness search walks one condition and replicate at many impulses of one push (the last of
``disturbances.pushes``, :meth:`~hsrwalk.spec.robustness.RobustnessTest.disturbance`). Those walks
are one walk up to the push's first control sample. :func:`rollout_branches` walks that trunk
once, keeps the engine's whole state there (:meth:`~hsrwalk.sim.engines.engine.Engine.snapshot`)
with the controller's (the paused walk: the pattern, the CPG and height schedule, the IK tracker,
the scorer, the pushes placed; in the compiled loop its numba records too), and walks each impulse
on from a copy of it (:meth:`~hsrwalk.sim.walk.rollout.WalkState.fork`, the compiled walk's
``fork``) by the very function that walks a whole walk on from its first sample
(:func:`~hsrwalk.sim.walk.rollout.walk_on`, the compiled walk's ``run``). The metrics are those of
the walks run whole, bit for bit (tested in both engines and both loops).

The trunk walks the push at a non-zero impulse, so that it is placed (the branch point); a trunk
that falls or ends before it is every branch's walk. Walks that differ elsewhere (a terrain grid:
their ground differs from the first sample) are walked whole.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Protocol, TypeVar

from hsrwalk.errors import SpecError
from hsrwalk.sim.engines.engine import Engine
from hsrwalk.sim.walk import compiled
from hsrwalk.sim.walk.rollout import (
    Rollout,
    compiled_result,
    finish_walk,
    new_world,
    rollout,
    start_walk,
    walk_on,
)
from hsrwalk.sim.walk.scoring import WalkMetrics
from hsrwalk.spec.walk import WalkSpec

W = TypeVar("W", bound="_Forkable")


class _Forkable(Protocol):
    """A walk of either loop paused at a branch point."""

    def fork(self: W, spec: WalkSpec) -> W:
        """A copy that walks on as ``spec``."""
        ...


def branchable(specs: Sequence[WalkSpec]) -> bool:
    """Whether ``specs`` are one walk but for the impulse of their last push (at least one push
    each): the walks :func:`rollout_branches` branches."""
    if not specs or not all(s.disturbances.pushes for s in specs):
        return False
    first = _with_impulse(specs[0], 0.0)
    return all(_with_impulse(s, 0.0) == first for s in specs[1:])


def rollout_branches(specs: Sequence[WalkSpec]) -> list[WalkMetrics]:
    """The metrics of each walk, in order, those of ``rollout(spec, keep_trace=False)`` bit for
    bit; branched at the last push when :func:`branchable` (else each walked whole).

    Raises:
        SpecError: As :func:`~hsrwalk.sim.walk.rollout.rollout` would for a walk.
    """
    if len(specs) < 2 or not branchable(specs):
        return [rollout(s, keep_trace=False).metrics for s in specs]
    trunk = _trunk(specs)
    world = new_world(trunk)
    try:
        handle = compiled.compiled_handle(trunk, world, keep_trace=False)
        if handle is not None:
            assert isinstance(world, compiled.MujocoEngine)
            return _branches(
                specs, trunk, world,
                lambda s: compiled.start_compiled(s, world, handle),
                lambda w, row: w.run(row) == compiled.PAUSED,
                lambda w: compiled_result(w.finish(w.why), world),
            )  # fmt: skip
        return _branches(
            specs, trunk, world, lambda s: start_walk(s, world, False), walk_on, finish_walk
        )
    finally:
        world.close()


def _branches(
    specs: Sequence[WalkSpec],
    trunk: WalkSpec,
    world: Engine,
    start: Callable[[WalkSpec], W],
    walk: Callable[[W, int | None], bool],
    finish: Callable[[W], Rollout],
) -> list[WalkMetrics]:
    """Walk ``trunk`` in ``world`` to its last push's first sample, then each spec on from there.

    Args:
        specs: The walks.
        trunk: The walk to the branch point (:func:`_trunk`).
        world: The engine.
        start: The loop's walk of a spec before its first sample.
        walk: Walks a walk on to its end, or until a push's row is placed on the next sample
            (then True).
        finish: The result of a walk walked to its end.
    """
    root = start(trunk)
    try:
        paused = walk(root, len(trunk.disturbances.active_pushes) - 1)
        if not paused:  # it ended before the push: every branch's walk
            metrics = finish(root).metrics
            return [metrics] * len(specs)
    except SpecError:  # the push's anchor is never reached: a zero impulse does not raise
        return [rollout(s, keep_trace=False).metrics for s in specs]
    snapshot = world.snapshot()
    out = []
    for spec in specs:
        world.restore(snapshot)
        branch = root.fork(spec)
        walk(branch, None)
        out.append(finish(branch).metrics)
    return out


def _trunk(specs: Sequence[WalkSpec]) -> WalkSpec:
    """The walk to the branch point: the specs' walk with the last push at their largest
    impulse (1 N s if all are zero), so that the push is placed."""
    largest = max(s.disturbances.pushes[-1].impulse for s in specs)
    return _with_impulse(specs[0], largest if largest > 0.0 else 1.0)


def _with_impulse(spec: WalkSpec, impulse: float) -> WalkSpec:
    """``spec`` with its last push's impulse set to ``impulse`` [N s]."""
    d = spec.disturbances
    last = d.pushes[-1].model_copy(update={"impulse": impulse})
    pushes = (*d.pushes[:-1], last)
    return spec.model_copy(update={"disturbances": d.model_copy(update={"pushes": pushes})})
