"""The pinocchio model of the generated URDF: whole-body COM, sole frames and their Jacobians.

The model has a free-flyer root (pinocchio ignores the inertia of a fixed root link in the COM), held
at the identity: the torso pose is applied outside, so that
``com_world = p_torso + R_torso @ com_local(q)``. Joint vectors everywhere in hsrwalk are in the
order of :func:`hsrwalk.robot.urdf.joint_names` (left hip yaw ... left ankle roll, then the right leg).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from hsrwalk.robot.kinematics.chain import LegChain, leg_chain
from hsrwalk.robot.sides import SIDES, Side, prefix
from hsrwalk.robot.urdf import generate_urdf, joint_names
from hsrwalk.spec.robot import JOINT_ORDER, RobotSpec

Vec = NDArray[np.float64]


class RobotModel:
    """Pinocchio kinematics of a robot spec.

    Args:
        spec: The robot spec; the URDF is generated from it.
        urdf: A URDF text to use instead, with the generated one's joint, link and frame names
            (e.g. the generated one edited: other axes, a turned base).

    Attributes:
        urdf: The URDF text (what the engines load).
        generated: Whether it is the spec's generated URDF (else the torso's COM is the URDF's).
        model: The pinocchio model (free-flyer root at the identity).
        sole_frames: Pinocchio frame ids of the left and right sole frames (sole centre, bottom face).
    """

    def __init__(self, spec: RobotSpec, urdf: str | None = None) -> None:
        self.spec = spec
        text = generate_urdf(spec) if urdf is None else urdf
        self.urdf = text
        self.generated = urdf is None
        self.model = pin.buildModelFromXML(text, pin.JointModelFreeFlyer())
        self.data = self.model.createData()
        names = joint_names()
        # pinocchio's q index of each of our joints
        self._idx = np.array([self.model.joints[self.model.getJointId(n)].idx_q for n in names])
        foot = spec.legs.foot
        placement = pin.SE3(
            np.eye(3), np.array([foot.ankle_x_offset, 0.0, -spec.legs.ankle_height])
        )
        self.sole_frames: dict[Side, int] = {}
        for side in SIDES:
            p = prefix(side)
            parent_joint = self.model.getJointId(f"{p}_ankle_roll")
            parent_frame = self.model.getFrameId(f"{p}_foot")
            frame = pin.Frame(
                f"{p}_sole", parent_joint, parent_frame, placement, pin.FrameType.OP_FRAME
            )
            self.sole_frames[side] = self.model.addFrame(frame)
        self.data = self.model.createData()
        self.mass = float(sum(inertia.mass for inertia in self.model.inertias))

    def chain(self) -> tuple[NDArray[np.int64], NDArray[np.int64], Vec, Vec, Vec, Vec, Vec]:
        """The kinematic tree as arrays for :func:`hsrwalk.robot.kinematics.kernels.chain_com`.

        Returns:
            (parent, axis, axis_vec, place_R, place_p, mass, lever): body 0 is the torso (the free
            flyer's body), body ``j + 1`` hangs on our joint ``j``; ``axis`` is 0/1/2 for
            pinocchio's RX/RY/RZ joints, 3 for a RevoluteUnaligned one (any axis, any sign); see the
            kernel for the shapes.
        """
        m = self.model
        ours = [m.getJointId(n) for n in joint_names()]
        if ours != list(range(2, m.njoints)):
            raise ValueError("the URDF's joint order differs from joint_names()")
        body = {1: 0, **{j: k + 1 for k, j in enumerate(ours)}}
        axes = {"JointModelRX": 0, "JointModelRY": 1, "JointModelRZ": 2}
        parent = np.array([body[m.parents[j]] for j in ours], dtype=np.int64)
        axis = np.array([axes.get(m.joints[j].shortname(), 3) for j in ours], dtype=np.int64)
        legs = self.leg_chains()
        axis_vec = np.concatenate([legs[side].axis for side in SIDES])
        place_R = np.array([m.jointPlacements[j].rotation for j in ours])
        place_p = np.array([m.jointPlacements[j].translation for j in ours])
        mass = np.array([m.inertias[j].mass for j in (1, *ours)])
        lever = np.array([m.inertias[j].lever for j in (1, *ours)])
        return parent, axis, axis_vec, place_R, place_p, mass, lever

    def leg_chains(self) -> dict[Side, LegChain]:
        """Each leg's chain (:func:`hsrwalk.robot.kinematics.chain.leg_chain`), hip yaw to the sole frame.

        Raises:
            LegChainError: A leg is not a 6-DoF revolute chain to its sole frame.
        """
        out: dict[Side, LegChain] = {}
        for side in SIDES:
            p = prefix(side)
            names = [f"{p}_{j}" for j in JOINT_ORDER]
            out[side] = leg_chain(self.model, names, f"{p}_sole", self.spec.knee_margin)
        return out

    def to_pin(self, q: Vec) -> Vec:
        """Our joint order to pinocchio's configuration vector."""
        out = np.zeros(self.model.nq)
        out[6] = 1.0  # identity quaternion of the free flyer
        out[self._idx] = q
        return out

    def com_local(self, q: Vec) -> Vec:
        """Whole-body COM in the torso frame [m]."""
        return np.asarray(pin.centerOfMass(self.model, self.data, self.to_pin(q), False)).copy()

    def sole_pose(self, q: Vec, side: Side) -> tuple[Vec, NDArray[np.float64]]:
        """Sole frame position [m] and rotation in the torso frame."""
        pin.framesForwardKinematics(self.model, self.data, self.to_pin(q))
        placement = self.data.oMf[self.sole_frames[side]]
        return placement.translation.copy(), placement.rotation.copy()

    def sole_jacobian(self, q: Vec, side: Side) -> NDArray[np.float64]:
        """6x12 Jacobian of the sole frame (LOCAL_WORLD_ALIGNED, linear then angular), our joint order."""
        qp = self.to_pin(q)
        pin.computeJointJacobians(self.model, self.data, qp)
        pin.framesForwardKinematics(self.model, self.data, qp)
        J = pin.getFrameJacobian(
            self.model, self.data, self.sole_frames[side], pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        )
        vidx = np.array([self.model.joints[self.model.getJointId(n)].idx_v for n in joint_names()])
        return np.asarray(J[:, vidx])

    def height(self) -> float:
        """Sole bottom to torso top with all joints at zero (straight legs) [m]."""
        p, _ = self.sole_pose(np.zeros(12), "left")
        return float(self.spec.torso_height - p[2])
