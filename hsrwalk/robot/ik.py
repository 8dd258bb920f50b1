"""Closed-form 6-DoF leg inverse kinematics and whole-body COM tracking.

The joint layout per leg is hip yaw (z), hip roll (x), hip pitch (y), knee (y), ankle pitch (y),
ankle roll (x), with the three hip axes meeting in one point and the two ankle axes in another. For
this layout the inverse kinematics has a closed form (Kajita et al., *Introduction to Humanoid
Robotics*, section 2.5): the knee angle follows from the hip-ankle distance, the ankle angles from the
hip position seen from the foot, the hip angles from the remaining rotation.

The workspace boundary is the knee-stretch singularity, hip-ankle distance = thigh + shank. A target
whose distance is within ``knee_margin`` of it raises :class:`~hsrwalk.errors.WorkspaceBoundaryError`:
the paper's maximum step length is defined by exactly this event.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hsrwalk.errors import HsrwalkError, WorkspaceBoundaryError
from hsrwalk.robot.rotations import Mat3
from hsrwalk.spec.robot import RobotSpec

Vec = NDArray[np.float64]


Mat = list[list[float]]


def _mt(a: Mat) -> Mat:
    return [[a[j][i] for j in range(3)] for i in range(3)]


def _mm(a: Mat, b: Mat) -> Mat:
    return [
        [a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j] for j in range(3)]
        for i in range(3)
    ]


def _rx(t: float) -> Mat:
    c, s = math.cos(t), math.sin(t)
    return [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]


def _ry(t: float) -> Mat:
    c, s = math.cos(t), math.sin(t)
    return [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]


@dataclass(frozen=True)
class LegSolution:
    """One leg's IK result.

    Attributes:
        q: Joint angles hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll [rad].
        stretch: Hip-ankle distance over thigh + shank [1]; 1 is the knee-stretch singularity.
        distance: Hip-ankle distance [m].
    """

    q: Vec
    stretch: float
    distance: float


class LegIK:
    """Closed-form IK of one leg.

    Args:
        spec: The robot spec (lengths, hip spacing, knee margin).
    """

    def __init__(self, spec: RobotSpec) -> None:
        self.A = spec.legs.thigh_length
        self.B = spec.legs.shank_length
        self.ankle_height = spec.legs.ankle_height
        self.ankle_x = spec.legs.foot.ankle_x_offset
        self.half_spacing = spec.legs.hip_spacing / 2
        self.limit = self.A + self.B - spec.knee_margin
        self.min_distance = abs(self.A - self.B) + 1e-6

    def hip_offset(self, side: str) -> Vec:
        """The hip joint in the torso frame [m]."""
        sign = 1.0 if side == "l" else -1.0
        return np.array([0.0, sign * self.half_spacing, 0.0])

    def ankle_from_sole(self, p_sole: Vec, R_sole: Mat3) -> Vec:
        """The ankle joint position for a sole frame (sole centre, bottom face) [m]."""
        return p_sole + R_sole @ np.array([-self.ankle_x, 0.0, self.ankle_height])

    def solve(
        self, side: str, p_torso: Vec, R_torso: Mat3, p_sole: Vec, R_sole: Mat3
    ) -> LegSolution:
        """Joint angles that put the sole frame of leg ``side`` at (p_sole, R_sole).

        Args:
            side: ``"l"`` or ``"r"``.
            p_torso: Torso origin in the world [m].
            R_torso: Torso orientation in the world.
            p_sole: Sole frame origin in the world [m].
            R_sole: Sole frame orientation in the world.

        Raises:
            WorkspaceBoundaryError: The hip-ankle distance is >= thigh + shank - knee_margin.
            HsrwalkError: The target is closer than |thigh - shank| (the leg cannot fold that far).
        """
        # plain floats: this runs twice per IK pass, several passes per 5 ms sample
        Rt, Rs = R_torso.tolist(), R_sole.tolist()
        pt, ps = p_torso.tolist(), p_sole.tolist()
        hy = self.half_spacing if side == "l" else -self.half_spacing
        hip = [pt[i] + Rt[i][1] * hy for i in range(3)]
        ax, ah = -self.ankle_x, self.ankle_height
        ankle = [ps[i] + Rs[i][0] * ax + Rs[i][2] * ah for i in range(3)]
        d = [hip[i] - ankle[i] for i in range(3)]
        r0, r1, r2 = (Rs[0][j] * d[0] + Rs[1][j] * d[1] + Rs[2][j] * d[2] for j in range(3))
        C = math.sqrt(r0 * r0 + r1 * r1 + r2 * r2)
        leg = "left" if side == "l" else "right"
        if self.limit <= C:
            raise WorkspaceBoundaryError(leg, C, self.limit)
        if self.min_distance >= C:
            raise HsrwalkError(f"{leg} leg: target too close to the hip ({C:.6f} m)")
        A, B = self.A, self.B
        cos_knee = (C * C - A * A - B * B) / (2 * A * B)
        q4 = math.acos(max(-1.0, min(1.0, cos_knee)))
        q6 = math.atan2(r1, r2)
        alpha = math.atan2(A * math.sin(q4), A * math.cos(q4) + B)
        q5 = -math.atan2(r0, math.copysign(math.hypot(r1, r2), r2)) - alpha
        # R = R_torso^T R_sole Rx(-q6) Ry(-(q4 + q5)): the hip's yaw-roll-pitch rotation
        M = _mm(_mt(Rt), Rs)
        R = _mm(_mm(M, _rx(-q6)), _ry(-(q4 + q5)))
        q1 = math.atan2(-R[0][1], R[1][1])
        s1, c1 = math.sin(q1), math.cos(q1)
        q2 = math.atan2(R[2][1], -s1 * R[0][1] + c1 * R[1][1])
        q3 = math.atan2(-R[2][0], R[2][2])
        return LegSolution(np.array([q1, q2, q3, q4, q5, q6]), C / (A + B), C)


@dataclass(frozen=True)
class BodySolution:
    """Whole-body IK result.

    Attributes:
        q: The 12 joint angles, left leg then right leg [rad].
        p_torso: Torso origin in the world [m].
        com: Whole-body COM reached [m].
        stretch: The larger of the two legs' stretch ratios [1].
        iterations: Fixed-point passes used.
    """

    q: Vec
    p_torso: Vec
    com: Vec
    stretch: float
    iterations: int


class ComTrackingIK:
    """Puts the whole-body COM (pinocchio) on a target by correcting the torso position.

    The walking pattern gives a COM trajectory, not a torso trajectory. Each pass solves both legs in
    closed form for the current torso position, computes the whole-body COM, and moves the torso by
    the COM error divided by the COM's sensitivity to the torso position (estimated once, by finite
    differences, at the nominal posture). The torso is kept upright with the given yaw.

    Args:
        spec: Robot spec.
        model: Its pinocchio model (:class:`hsrwalk.robot.model.RobotModel`).
        tol: COM error at which the passes stop [m].
        max_iter: Most passes.
    """

    def __init__(
        self, spec: RobotSpec, model: object, tol: float = 1e-7, max_iter: int = 12
    ) -> None:
        from hsrwalk.robot.model import RobotModel

        assert isinstance(model, RobotModel)
        self.spec = spec
        self.model = model
        self.leg = LegIK(spec)
        self.tol = tol
        self.max_iter = max_iter
        self._gain = np.ones(3)
        self._gain = self._sensitivity()

    def _legs(
        self, p_torso: Vec, R_torso: Mat3, feet: dict[str, tuple[Vec, Mat3]]
    ) -> tuple[Vec, float]:
        q = np.empty(12)
        stretch = 0.0
        for k, side in enumerate(("l", "r")):
            sol = self.leg.solve(side, p_torso, R_torso, *feet[side])
            q[6 * k : 6 * k + 6] = sol.q
            stretch = max(stretch, sol.stretch)
        return q, stretch

    def _com(self, p_torso: Vec, R_torso: Mat3, q: Vec) -> Vec:
        return p_torso + R_torso @ self.model.com_local(q)

    def _sensitivity(self) -> Vec:
        half = self.spec.foot_spacing / 2
        feet = {
            "l": (np.array([0.0, half, 0.0]), np.eye(3)),
            "r": (np.array([0.0, -half, 0.0]), np.eye(3)),
        }
        z = self.spec.leg_length * 0.92
        h = 1e-4
        gain = np.empty(3)
        for axis in range(3):
            p0 = np.array([0.0, 0.0, z])
            p1 = p0.copy()
            p1[axis] += h
            c0 = self._com(p0, np.eye(3), self._legs(p0, np.eye(3), feet)[0])
            c1 = self._com(p1, np.eye(3), self._legs(p1, np.eye(3), feet)[0])
            gain[axis] = h / (c1[axis] - c0[axis])
        return gain

    def solve(
        self,
        com: Vec,
        R_torso: Mat3,
        feet: dict[str, tuple[Vec, Mat3]],
        p_torso_guess: Vec | None = None,
    ) -> BodySolution:
        """Joint angles and torso position that put the whole-body COM at ``com``.

        Args:
            com: Target COM in the world [m].
            R_torso: Torso orientation (upright, with the walking yaw).
            feet: Sole frame pose per side ``"l"``/``"r"``: (position [m], rotation).
            p_torso_guess: Start of the passes, e.g. the previous sample's torso position [m].

        Raises:
            WorkspaceBoundaryError: A leg reaches the knee-stretch singularity on the way to or at the
                target.
        """
        if p_torso_guess is None:
            p = com - R_torso @ self.model.com_local(np.zeros(12))
        else:
            p = np.array(p_torso_guess, dtype=float)
        err = np.full(3, np.inf)
        q = np.zeros(12)
        stretch = 0.0
        c = com
        for it in range(1, self.max_iter + 1):
            q, stretch = self._legs(p, R_torso, feet)
            c = self._com(p, R_torso, q)
            err = com - c
            if float(np.max(np.abs(err))) < self.tol:
                return BodySolution(q, p, c, stretch, it)
            p = p + self._gain * err
        q, stretch = self._legs(p, R_torso, feet)
        c = self._com(p, R_torso, q)
        return BodySolution(q, p, c, stretch, self.max_iter)
