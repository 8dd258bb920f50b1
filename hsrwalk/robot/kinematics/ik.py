"""6-DoF leg inverse kinematics (closed form where it applies, numeric elsewhere) and whole-body COM
tracking.

The joint layout per leg is hip yaw (z), hip roll (x), hip pitch (y), knee (y), ankle pitch (y),
ankle roll (x), with the three hip axes meeting in one point and the two ankle axes in another. For
this layout the inverse kinematics has a closed form (Kajita et al., *Introduction to Humanoid
Robotics*, section 2.5): the knee angle follows from the hip-ankle distance, the ankle angles from the
hip position seen from the foot, the hip angles from the remaining rotation.

The workspace boundary is the knee-stretch singularity, hip-ankle distance = thigh + shank. A target
whose distance is within ``knee_margin`` of it raises :class:`~hsrwalk.errors.WorkspaceBoundaryError`:
the paper's maximum step length is defined by exactly this event.

A leg of another layout (:func:`hsrwalk.robot.kinematics.chain.is_kajita` false: other axes, signs, offsets, a
base whose x points backwards), or of this layout with other lengths than the spec's, is solved by
the numeric IK (:mod:`hsrwalk.robot.kinematics.numeric_ik`) on its chain, with the same singularity found from
the chain's geometry; the choice is made once, at construction, for both legs. HSR-IX's legs keep
the closed form, to the bit.
"""

from __future__ import annotations

from typing import NamedTuple, Protocol

import numpy as np
from numpy.typing import NDArray

from hsrwalk.errors import (
    FoldLimitError,
    HsrwalkError,
    IkConvergenceError,
    JointLimitError,
    WorkspaceBoundaryError,
)
from hsrwalk.robot.kinematics import kernels
from hsrwalk.robot.kinematics.chain import (
    FOLD_MARGIN,
    GEOMETRY_TOL,
    LegChain,
    kajita_params,
    pack,
    rest_posture,
)
from hsrwalk.robot.kinematics.numeric_ik import MAX_ITER, leg_ik_numeric
from hsrwalk.robot.kinematics.rotations import Mat3
from hsrwalk.robot.sides import SIDES, Side, lateral_sign
from hsrwalk.scalar import mat_vec
from hsrwalk.spec.robot import RobotSpec

Vec = NDArray[np.float64]

#: The probe stance's hip height as a fraction of the leg length (:meth:`ComTrackingIK.probe_height`).
PROBE_REACH = 0.92


class LegSolution(NamedTuple):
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
    """IK of one leg: the closed form, or the numeric IK where the legs' chains are not its layout.

    Args:
        spec: The robot spec (lengths, hip spacing, knee margin).
        chains: The legs' chains (:meth:`hsrwalk.robot.model.RobotModel.leg_chains`); without
            them, the closed form on the spec's lengths.

    Attributes:
        numeric: Whether the legs are solved numerically: a chain is not the closed form's layout
            (:func:`~hsrwalk.robot.kinematics.chain.is_kajita`) or not the spec's lengths.
        chains: The legs' chains, or None.
    """

    def __init__(self, spec: RobotSpec, chains: dict[Side, LegChain] | None = None) -> None:
        self.A = spec.legs.thigh_length
        self.B = spec.legs.shank_length
        self.ankle_height = spec.legs.ankle_height
        self.ankle_x = spec.legs.foot.ankle_x_offset
        self.half_spacing = spec.legs.hip_spacing / 2
        self.limit = self.A + self.B - spec.knee_margin
        self.min_distance = abs(self.A - self.B) + FOLD_MARGIN
        self.params = np.array(
            [
                self.A,
                self.B,
                self.half_spacing,
                self.ankle_x,
                self.ankle_height,
                self.limit,
                self.min_distance,
            ]
        )
        self.chains = chains
        self.numeric = chains is not None and not all(self._fits(s, c) for s, c in chains.items())
        self._last = {} if chains is None else {s: rest_posture(c) for s, c in chains.items()}
        self._packed = {} if chains is None else {s: pack(c) for s, c in chains.items()}

    def _fits(self, side: Side, chain: LegChain) -> bool:
        """Whether the closed form on the spec's lengths solves ``chain``: its layout, and its
        lengths and hip side the spec's (a URDF may differ from the spec it comes with)."""
        found = kajita_params(chain)
        if found is None:
            return False
        y = lateral_sign(side) * self.half_spacing
        mine = np.array([self.A, self.B, y, self.ankle_x, self.ankle_height])
        return bool(np.max(np.abs(found - mine)) < GEOMETRY_TOL)

    def error(self, status: int, side: Side, distance: float) -> HsrwalkError:
        """The exception for a failing leg IK status (:mod:`hsrwalk.robot.kinematics.status`)."""
        if status == kernels.STRETCHED:
            limit = self.chains[side].reach if self.numeric and self.chains else self.limit
            return WorkspaceBoundaryError(side, distance, limit)
        if status == kernels.LIMITED:
            return JointLimitError(
                f"{side} leg: no solution within the joint limits (hip-ankle distance "
                f"{distance:.6f} m)"
            )
        if status == kernels.UNCONVERGED:
            return IkConvergenceError(
                f"{side} leg: the numeric IK did not converge in {MAX_ITER} steps (hip-ankle "
                f"distance {distance:.6f} m)"
            )
        return FoldLimitError(f"{side} leg: target too close to the hip ({distance:.6f} m)")

    def extension(self, side: Side) -> float:
        """The leg's largest hip-ankle distance [m] (full knee extension: thigh + shank on HSR-IX)."""
        return self.chains[side].extension if self.numeric and self.chains else self.A + self.B

    def start(self) -> Vec:
        """A start for the numeric IK of both legs, left then right [rad] (zeros: closed form)."""
        if not self.numeric or self.chains is None:
            return np.zeros(12)
        return np.concatenate([rest_posture(self.chains[side]) for side in SIDES])

    def hip_offset(self, side: Side) -> Vec:
        """The hip joint in the torso frame [m]."""
        return np.array([0.0, lateral_sign(side) * self.half_spacing, 0.0])

    def ankle_from_sole(self, p_sole: Vec, R_sole: Mat3) -> Vec:
        """The ankle joint position for a sole frame (sole centre, bottom face) [m]."""
        return p_sole + mat_vec(R_sole, [-self.ankle_x, 0.0, self.ankle_height])

    def solve(
        self, side: Side, p_torso: Vec, R_torso: Mat3, p_sole: Vec, R_sole: Mat3
    ) -> LegSolution:
        """Joint angles that put the sole frame of leg ``side`` at (p_sole, R_sole).

        The numeric IK starts from this side's last solution (at first, the chain's rest posture).

        Args:
            side: ``"left"`` or ``"right"``.
            p_torso: Torso origin in the world [m].
            R_torso: Torso orientation in the world.
            p_sole: Sole frame origin in the world [m].
            R_sole: Sole frame orientation in the world.

        Raises:
            WorkspaceBoundaryError: The hip-ankle distance is >= thigh + shank - knee_margin (the
                chain's reach).
            FoldLimitError: The target is closer than |thigh - shank| (the leg cannot fold that far).
            JointLimitError: The numeric IK found no solution within the joint limits.
            IkConvergenceError: The numeric IK did not converge.
        """
        args = (_f64(p_torso), _f64(R_torso), _f64(p_sole), _f64(R_sole))
        if self.numeric and self.chains is not None:
            q = self._last[side].copy()
            status, C, _ = leg_ik_numeric(*args, self._packed[side], q)
        else:
            q = np.empty(6)
            status, C = kernels.leg_ik(lateral_sign(side), *args, self.params, q)
        if status != kernels.OK:
            raise self.error(status, side, C)
        if self.numeric:
            self._last[side] = q.copy()
        return LegSolution(q, C / self.extension(side), C)


class BodySolution(NamedTuple):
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


class IkArgs(NamedTuple):
    """What :func:`~hsrwalk.robot.kinematics.kernels.track_com` reads of a :class:`ComTrackingIK`.

    Attributes:
        gain: Torso move per COM error, per axis [1].
        tol: COM error at which the passes stop [m].
        max_iter: Most passes.
        leg: The legs' closed-form parameters (:attr:`LegIK.params`).
        parent, axis, axis_vec, place_R, place_p, mass, lever: The kinematic tree
            (:meth:`~hsrwalk.robot.model.RobotModel.chain`).
        numeric: Solve the legs numerically, on ``legs`` (:attr:`LegIK.numeric`).
        legs: The left and right legs' chains, packed (:func:`~hsrwalk.robot.kinematics.chain.pack`),
            (2, CHAIN_ROWS, 3).
    """

    gain: Vec
    tol: float
    max_iter: int
    leg: Vec
    parent: NDArray[np.int64]
    axis: NDArray[np.int64]
    axis_vec: Vec
    place_R: Vec  # noqa: N815 (the kernel's name)
    place_p: Vec
    mass: Vec
    lever: Vec
    numeric: bool
    legs: Vec


class ComModel(Protocol):
    """What the COM tracking reads of a robot's model (:class:`hsrwalk.robot.model.RobotModel`)."""

    def leg_chains(self) -> dict[Side, LegChain]:
        """Each leg's chain, hip yaw to the sole frame."""
        ...

    def chain(self) -> tuple[NDArray[np.int64], NDArray[np.int64], Vec, Vec, Vec, Vec, Vec]:
        """The kinematic tree as arrays (:func:`hsrwalk.robot.kinematics.kernels.chain_com`)."""
        ...

    def com_local(self, q: Vec) -> Vec:
        """Whole-body COM in the torso frame [m] at the 12 leg angles ``q`` [rad]."""
        ...


class ComTrackingIK:
    """Puts the whole-body COM on a target by correcting the torso position.

    The walking pattern gives a COM trajectory, not a torso trajectory. Each pass solves both legs
    (in closed form, or numerically where the legs are not its layout: :attr:`LegIK.numeric`) for
    the current torso position, computes the whole-body COM, and moves the torso by the COM error
    divided by the COM's sensitivity to the torso position (estimated once, by finite differences,
    at the nominal posture). The torso is kept upright with the given yaw. The passes run in
    :func:`hsrwalk.robot.kinematics.kernels.track_com`, with the COM of pinocchio's kinematic tree.

    Args:
        spec: Robot spec.
        model: Its model (a :class:`ComModel`: :class:`hsrwalk.robot.model.RobotModel`).
        tol: COM error at which the passes stop [m].
        max_iter: Most passes.

    Raises:
        LegChainError: A leg of the model is not a 6-DoF revolute chain to its sole frame.
    """

    def __init__(
        self, spec: RobotSpec, model: ComModel, tol: float = 1e-7, max_iter: int = 12
    ) -> None:
        self.spec = spec
        self.model = model
        chains = model.leg_chains()
        self.leg = LegIK(spec, chains)
        self._packed = np.stack([pack(chains[side]) for side in SIDES])
        self.tol = tol
        self.max_iter = max_iter
        self._chain = model.chain()
        self._gain = np.ones(3)
        self._gain = self._sensitivity()

    def probe_height(self) -> float:
        """The torso origin's height [m] of the probe stance: the hips (their real place below
        the torso origin, the chains' hip centres) at :data:`PROBE_REACH` of the leg length above
        the soles. A torso origin above the hips (Romeo's ``body``, 0.2 m) is raised by as much."""
        hip_z = (
            max(float(self.leg.chains[s].hip_base[2]) for s in SIDES) if self.leg.chains else 0.0
        )
        return self.spec.leg_length * PROBE_REACH - hip_z

    @property
    def args(self) -> IkArgs:
        """What the compiled COM tracking reads (:class:`IkArgs`)."""
        return IkArgs(
            self._gain, self.tol, self.max_iter, self.leg.params, *self._chain, self.leg.numeric,
            self._packed,
        )  # fmt: skip

    def _legs(
        self, p_torso: Vec, R_torso: Mat3, feet: dict[Side, tuple[Vec, Mat3]]
    ) -> tuple[Vec, float]:
        q = np.empty(12)
        stretch = 0.0
        for k, side in enumerate(SIDES):
            sol = self.leg.solve(side, p_torso, R_torso, *feet[side])
            q[6 * k : 6 * k + 6] = sol.q
            stretch = max(stretch, sol.stretch)
        return q, stretch

    def _com(self, p_torso: Vec, R_torso: Mat3, q: Vec) -> Vec:
        return p_torso + mat_vec(R_torso, self.model.com_local(q))

    def _sensitivity(self) -> Vec:
        """The torso move per COM move, per axis [1], by finite differences about the probe
        stance (:meth:`probe_height`)."""
        feet = standing_feet(self.spec)
        z = self.probe_height()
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
        feet: dict[Side, tuple[Vec, Mat3]],
        p_torso_guess: Vec | None = None,
    ) -> BodySolution:
        """Joint angles and torso position that put the whole-body COM at ``com``.

        Args:
            com: Target COM in the world [m].
            R_torso: Torso orientation (upright, with the walking yaw).
            feet: Sole frame pose per side ``"left"``/``"right"``: (position [m], rotation).
            p_torso_guess: Start of the passes, e.g. the previous sample's torso position [m].

        Raises:
            WorkspaceBoundaryError: A leg reaches the knee-stretch singularity on the way to or at the
                target.
        """
        if p_torso_guess is None:
            p0 = com - mat_vec(R_torso, self.model.com_local(np.zeros(12)))
        else:
            p0 = _f64(p_torso_guess)
        q, p, c = self.leg.start(), np.empty(3), np.empty(3)
        (pl, Rl), (pr, Rr) = feet["left"], feet["right"]
        status, it, side, distance, stretch = kernels.track_com(
            _f64(com), _f64(R_torso), _f64(pl), _f64(Rl), _f64(pr), _f64(Rr), p0, *self.args,
            q, p, c,
        )  # fmt: skip
        if status != kernels.OK:
            raise self.leg.error(status, SIDES[side], distance)
        return BodySolution(q, p, c, stretch, it)


def standing_feet(spec: RobotSpec) -> dict[Side, tuple[Vec, Mat3]]:
    """Sole poses of the nominal stance: side by side at the foot spacing, on z = 0 [m]."""
    half = spec.foot_spacing / 2
    return {
        "left": (np.array([0.0, half, 0.0]), np.eye(3)),
        "right": (np.array([0.0, -half, 0.0]), np.eye(3)),
    }


def _f64(x: object) -> Vec:
    """A C-contiguous float64 array (what the compiled kernels are specialised for)."""
    return np.ascontiguousarray(x, dtype=np.float64)
