"""The PyBullet world: ground, the robot from the generated URDF, position-controlled joints, sensors.

One :class:`World` owns one PyBullet client (DIRECT by default), so that worlds in different processes
or threads never share state. Joint targets given once per control sample are interpolated linearly on
every physics step: a target that jumps once per 5 ms makes GRF spikes that swamp the paper's metric.
"""

from __future__ import annotations

import contextlib
import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from hsrwalk.sim.quiet import quiet_stdout

with quiet_stdout():
    import pybullet
    from pybullet_utils import bullet_client

from hsrwalk.robot.ik import BodySolution, ComTrackingIK
from hsrwalk.robot.model import RobotModel
from hsrwalk.robot.urdf import generate_urdf, joint_names
from hsrwalk.sim.sensors import FootReading, foot_reading, zmp
from hsrwalk.spec.robot import JOINT_ORDER, RobotSpec
from hsrwalk.spec.sim import SimSpec

Vec = NDArray[np.float64]


@dataclass(frozen=True)
class Sensing:
    """What the robot senses at one control sample.

    Attributes:
        left: Left sole reading.
        right: Right sole reading.
        zmp: Total ZMP [m] (NaN when neither foot touches).
        q: Measured joint angles [rad], :func:`~hsrwalk.robot.urdf.joint_names` order.
        base_pos: Torso origin [m].
        base_quat: Torso orientation quaternion (x, y, z, w).
        tilt: Torso tilt from upright [rad].
        max_speed: Largest base linear/angular speed or joint speed [m/s or rad/s].
    """

    left: FootReading
    right: FootReading
    zmp: Vec
    q: Vec
    base_pos: Vec
    base_quat: Vec
    tilt: float
    max_speed: float


def nominal_feet(spec: RobotSpec) -> dict[str, tuple[Vec, NDArray[np.float64]]]:
    """Sole poses of the nominal standing posture: side by side at the foot spacing, on z = 0."""
    half = spec.foot_spacing / 2
    return {
        "l": (np.array([0.0, half, 0.0]), np.eye(3)),
        "r": (np.array([0.0, -half, 0.0]), np.eye(3)),
    }


def nominal_posture(spec: RobotSpec, ik: ComTrackingIK) -> BodySolution:
    """The nominal posture: COM above the feet's midpoint at the spec's Zc.

    Raises:
        SpecError: The legs cannot reach that COM height (names ``robot.nominal.com_height``).
    """
    from hsrwalk.errors import HsrwalkError, SpecError

    com = np.array([0.0, 0.0, spec.nominal.com_height])
    try:
        return ik.solve(com, np.eye(3), nominal_feet(spec))
    except HsrwalkError as exc:
        raise SpecError(
            f"robot.nominal.com_height: unreachable posture ({exc}), got {spec.nominal.com_height}"
        ) from None


class World:
    """A PyBullet world holding one robot.

    Args:
        robot: Robot spec.
        sim: Simulation spec.
        model: Its pinocchio model (built from ``robot`` if not given).
    """

    def __init__(self, robot: RobotSpec, sim: SimSpec, model: RobotModel | None = None) -> None:
        self.robot_spec = robot
        self.sim = sim
        self.model = model or RobotModel(robot)
        self.ik = ComTrackingIK(robot, self.model)
        self.nominal = nominal_posture(robot, self.ik)
        # PyBullet places a base by its inertial frame, not its link frame
        t = robot.torso
        self._com_offset = np.array([t.com_x, t.com_y, t.com_height])
        mode = pybullet.GUI if sim.gui else pybullet.DIRECT
        with quiet_stdout():
            self.client = bullet_client.BulletClient(connection_mode=mode)
        c = self.client
        c.resetSimulation()
        c.setPhysicsEngineParameter(
            fixedTimeStep=sim.time_step,
            numSolverIterations=sim.solver_iterations,
            numSubSteps=0,
            deterministicOverlappingPairs=1,
        )
        c.setGravity(0.0, 0.0, -sim.gravity)
        plane = c.createCollisionShape(pybullet.GEOM_PLANE)
        self.plane = c.createMultiBody(0, plane)
        with tempfile.TemporaryDirectory(prefix="hsrwalk-") as tmp:
            urdf = Path(tmp) / f"{robot.name}.urdf"
            urdf.write_text(generate_urdf(robot), encoding="utf-8")
            self.body = c.loadURDF(
                str(urdf),
                basePosition=(self.nominal.p_torso + self._com_offset).tolist(),
                flags=pybullet.URDF_USE_INERTIA_FROM_FILE,
            )
        names = {
            c.getJointInfo(self.body, j)[1].decode(): j for j in range(c.getNumJoints(self.body))
        }
        self.joints = [names[n] for n in joint_names()]
        self.feet = {"l": names["l_ankle_roll"], "r": names["r_ankle_roll"]}
        self.torques = [robot.joints.of(j).torque for _ in ("l", "r") for j in JOINT_ORDER]
        self.mass = float(
            sum(c.getDynamicsInfo(self.body, j)[0] for j in range(-1, c.getNumJoints(self.body)))
        )
        for link in self.feet.values():
            self._set_contact(self.body, link)
        self._set_contact(self.plane, -1)
        self.reset()

    def _set_contact(self, body: int, link: int) -> None:
        k = self.sim.contact
        self.client.changeDynamics(
            body,
            link,
            lateralFriction=k.lateral_friction,
            spinningFriction=k.spinning_friction,
            rollingFriction=k.rolling_friction,
            restitution=k.restitution,
            frictionAnchor=int(k.friction_anchor),
        )

    def reset(self, q: Vec | None = None, p_torso: Vec | None = None) -> None:
        """Put the robot in a posture at rest (default: the nominal one) and hold it there."""
        q = self.nominal.q if q is None else q
        p = self.nominal.p_torso if p_torso is None else p_torso
        c = self.client
        c.resetBasePositionAndOrientation(
            self.body, (p + self._com_offset).tolist(), [0.0, 0.0, 0.0, 1.0]
        )
        c.resetBaseVelocity(self.body, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
        for j, angle in zip(self.joints, q, strict=True):
            c.resetJointState(self.body, j, float(angle), 0.0)
        self.q_target = np.array(q, dtype=float)
        self.time = 0.0

    def step(self, q_target: Vec) -> None:
        """Advance one control sample, interpolating the joint targets on every physics step.

        Args:
            q_target: Joint targets at the end of this sample [rad].
        """
        c = self.client
        n = self.sim.substeps
        start = self.q_target
        delta = np.asarray(q_target, dtype=float) - start
        kp = [self.sim.position_gain] * 12
        kd = [self.sim.velocity_gain] * 12
        for k in range(1, n + 1):
            target = (start + delta * (k / n)).tolist()
            c.setJointMotorControlArray(
                self.body,
                self.joints,
                pybullet.POSITION_CONTROL,
                targetPositions=target,
                forces=self.torques,
                positionGains=kp,
                velocityGains=kd,
            )
            c.stepSimulation()
        self.q_target = np.array(q_target, dtype=float)
        self.time += n * self.sim.time_step

    def _foot(self, side: str) -> FootReading:
        c = self.client
        link = self.feet[side]
        pts = c.getContactPoints(bodyA=self.body, bodyB=self.plane, linkIndexA=link)
        if not pts:
            return FootReading(0.0, np.zeros(4), np.full(3, np.nan), False)
        state = c.getLinkState(self.body, link, computeForwardKinematics=True)
        R = c.getMatrixFromQuaternion(state[5])  # row-major 3x3
        contacts = [(p[6], p[9]) for p in pts]
        return foot_reading(
            contacts, state[4], R, self.robot_spec.legs.foot, self.robot_spec.legs.ankle_height
        )

    def sense(self) -> Sensing:
        """Read the FSRs, the joint angles and the torso state."""
        c = self.client
        left, right = self._foot("l"), self._foot("r")
        states = c.getJointStates(self.body, self.joints)
        q = np.array([s[0] for s in states])
        dq = np.array([s[1] for s in states])
        pos, quat = c.getBasePositionAndOrientation(self.body)
        lin, ang = c.getBaseVelocity(self.body)
        R = np.array(c.getMatrixFromQuaternion(quat)).reshape(3, 3)
        base = np.array(pos) - R @ self._com_offset
        tilt = math.acos(max(-1.0, min(1.0, float(R[2, 2]))))
        speeds = np.concatenate([np.abs(dq), [np.linalg.norm(lin), np.linalg.norm(ang)]])
        max_speed = float(np.max(speeds)) if np.all(np.isfinite(speeds)) else math.inf
        return Sensing(left, right, zmp(left, right), q, base, np.array(quat), tilt, max_speed)

    def outcome(self, s: Sensing) -> str | None:
        """``None`` while all is well, else why the run ends: ``"fall"`` or ``"blowup"``."""
        fall = self.sim.fall
        finite = np.all(np.isfinite(s.base_pos)) and np.all(np.isfinite(s.q))
        if not finite or s.max_speed > fall.max_speed:
            return "blowup"
        if s.base_pos[2] < fall.min_torso_height or s.tilt > fall.max_tilt:
            return "fall"
        return None

    def close(self) -> None:
        """Disconnect the PyBullet client."""
        with contextlib.suppress(pybullet.error):
            self.client.disconnect()

    def __enter__(self) -> World:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
