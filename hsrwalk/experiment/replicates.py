"""Replicates as micro-perturbations of a walk (see :class:`~hsrwalk.spec.replicate.ReplicateSpec`)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from hsrwalk.spec.replicate import ReplicateSpec
from hsrwalk.spec.walk import WalkSpec

#: Joints whose initial angle a seeded replicate perturbs (all twelve).
N_JOINTS = 12


class Replicate(NamedTuple):
    """One replicate's perturbation.

    Attributes:
        number: Replicate number (0 is the unperturbed robot).
        com_dx: Torso COM forward offset [m].
        com_dy: Torso COM lateral offset [m].
        posture: Initial joint-angle offsets [rad], empty for none.
    """

    number: int
    com_dx: float
    com_dy: float
    posture: tuple[float, ...]


def replicate(spec: ReplicateSpec, i: int) -> Replicate:
    """Replicate ``i`` of ``spec`` (the same on every call, machine and worker count)."""
    if i == 0:
        return Replicate(0, 0.0, 0.0, ())
    if spec.kind == "ladder":
        return Replicate(i, 0.0, i * spec.com_offset, ())
    rng = np.random.default_rng([spec.seed, i])
    dx, dy = (float(v) for v in rng.normal(0.0, spec.com_offset, 2))
    q = tuple(float(v) for v in rng.normal(0.0, spec.posture_offset, N_JOINTS))
    return Replicate(i, dx, dy, q)


def replicates(spec: ReplicateSpec) -> list[Replicate]:
    """All ``spec.n`` replicates, in order."""
    return [replicate(spec, i) for i in range(spec.n)]


def perturbed(walk: WalkSpec, r: Replicate) -> WalkSpec:
    """``walk`` with replicate ``r``'s torso COM and posture offsets added."""
    if r.number == 0:
        return walk
    torso = walk.robot.torso
    torso = torso.model_copy(
        update={"com_x": torso.com_x + r.com_dx, "com_y": torso.com_y + r.com_dy}
    )
    robot = walk.robot.model_copy(update={"torso": torso})
    return walk.model_copy(
        update={"robot": robot, "posture_offsets": r.posture, "replicate": r.number}
    )
