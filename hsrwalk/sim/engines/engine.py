"""The physics-engine interface that the rollout, the standing check and the benchmarks drive.

An :class:`Engine` holds one robot on a flat floor. Once per control sample the controller gives it
joint targets (:meth:`Engine.step`, which interpolates them over the physics steps) and reads back
a :class:`Sensing` (:meth:`Engine.sense`): the same FSR readings, ZMP, joint angles and torso state
in every engine. What is common to all engines lives here: the nominal posture, the FSR model and
the fall and blow-up tests (:func:`fall_test`, which the compiled walk loop calls too).
:func:`hsrwalk.sim.engines.world.make_world` builds the engine that ``sim.engine`` names.
"""

from __future__ import annotations

import abc
import math
from typing import NamedTuple

import numpy as np
from numba import njit
from numpy.typing import NDArray

from hsrwalk.errors import HsrwalkError, SpecError
from hsrwalk.robot.kinematics.ik import BodySolution, ComTrackingIK, standing_feet
from hsrwalk.robot.model import RobotModel
from hsrwalk.robot.sides import SIDES
from hsrwalk.sim.engines.fsr import FsrModel
from hsrwalk.sim.engines.sensors import Floats, FootReading, sole_readings
from hsrwalk.sim.engines.terrain import HeightGrid, ground_plane
from hsrwalk.spec.robot import RobotSpec
from hsrwalk.spec.sim import SimSpec

Vec = NDArray[np.float64]


class Sensing(NamedTuple):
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
        finite: Whether the joint angles and the torso position are all finite.
    """

    left: FootReading
    right: FootReading
    zmp: Vec
    q: Vec
    base_pos: Vec
    base_quat: Vec
    tilt: float
    max_speed: float
    finite: bool


def nominal_posture(spec: RobotSpec, ik: ComTrackingIK) -> BodySolution:
    """The nominal posture: COM above the feet's midpoint at the spec's Zc.

    Raises:
        SpecError: The legs cannot reach that COM height (names ``robot.nominal.com_height``).
    """
    com = np.array([0.0, 0.0, spec.nominal.com_height])
    try:
        return ik.solve(com, np.eye(3), standing_feet(spec))
    except HsrwalkError as exc:
        raise SpecError(
            f"robot.nominal.com_height: unreachable posture ({exc}), got {spec.nominal.com_height}"
        ) from None


def plant_stance(model: RobotModel, nominal: BodySolution) -> Vec:
    """The torso origin [m] at which the plant (``model``), in the controller's nominal joint
    angles, stands on flat ground: the nominal torso's x and y, its height such that the lower
    of the plant's two soles is at z = 0 (its legs may be longer or shorter than believed)."""
    lowest = min(float(model.sole_pose(nominal.q, side)[0][2]) for side in SIDES)
    return np.array([nominal.p_torso[0], nominal.p_torso[1], -lowest])


class StartPose(NamedTuple):
    """Where the robot stands at rest on a terrain: the nominal posture turned by ``rotation``
    about ``pivot`` (on the sole plane, under the stance's centre) and raised by ``rise``, so that
    its soles lie on the ground's best-fit plane under them.

    Attributes:
        rotation: Rotation taking the vertical to the plane's normal (3, 3).
        quat: The same rotation (x, y, z, w).
        pivot: The point it turns about [m].
        rise: The plane's height at the pivot [m].
    """

    rotation: Vec
    quat: Vec
    pivot: Vec
    rise: float

    def place(self, p_torso: Vec) -> Vec:
        """The torso origin [m] of a nominal torso origin ``p_torso`` [m]."""
        return self.rotation @ (p_torso - self.pivot) + self.pivot + np.array([0, 0, self.rise])


def start_pose(robot: RobotSpec, terrain: HeightGrid) -> StartPose:
    """The pose in which the nominal stance's soles lie on the terrain's plane under them (its
    least-squares fit over the soles' rectangle, one grid cell around)."""
    foot, r = robot.legs.foot, terrain.resolution
    xc = foot.ankle_x_offset
    half_y = (robot.foot_spacing + foot.width) / 2 + r
    x = (xc - foot.length / 2 - r, xc + foot.length / 2 + r)
    h0, gx, gy = ground_plane(terrain, x, (-half_y, half_y))
    n = np.array([-gx, -gy, 1.0]) / math.sqrt(gx * gx + gy * gy + 1.0)
    axis = np.cross([0.0, 0.0, 1.0], n)
    sin, cos = float(np.linalg.norm(axis)), float(n[2])
    angle = math.atan2(sin, cos)
    u = axis / sin if sin > 0 else np.zeros(3)
    K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    R = np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K
    quat = np.array([*(u * math.sin(angle / 2)), math.cos(angle / 2)])
    return StartPose(R, quat, np.array([xc, 0.0, 0.0]), h0 + gx * xc)


class FallConstants(NamedTuple):
    """The fall and blow-up thresholds (``sim.fall``) as :func:`fall_test` reads them.

    Attributes:
        max_speed: A joint or torso speed above this is a blow-up [rad/s or m/s].
        min_torso_height: A torso origin below this is a fall [m].
        max_tilt: A torso tilt above this is a fall [rad].
    """

    max_speed: float
    min_torso_height: float
    max_tilt: float


#: :func:`fall_test`'s outcomes.
STANDING, FALL, BLOWUP = range(3)
#: Their names in the metrics (None: the walk goes on).
OUTCOMES = (None, "fall", "blowup")


@njit(cache=True)
def fall_test(finite: bool, max_speed: float, torso_z: float, tilt: float, c) -> int:
    """:data:`BLOWUP` for a non-finite state or a speed over the limit, :data:`FALL` for a torso
    too low or too tilted, else :data:`STANDING` (``c``: :class:`FallConstants`)."""
    if not finite or max_speed > c.max_speed:
        return BLOWUP
    if torso_z < c.min_torso_height or tilt > c.max_tilt:
        return FALL
    return STANDING


class Engine(abc.ABC):
    """One robot in one physics engine, stepped at the control sample.

    Args:
        robot: Robot spec.
        sim: Simulation spec.
        model: Its pinocchio model (built from ``robot`` if not given).
        terrain: The ground's heights (:mod:`hsrwalk.sim.engines.terrain`); None for the flat plane.
        controller: The spec and model the controller believes (its IK, COM and nominal
            posture), when they are not the simulated robot's: the plant is ``robot``, drawn
            within model error, the controller keeps the nominal (None: the plant's own).

    Attributes:
        robot_spec: The robot spec.
        terrain: The ground's heights, or None (flat).
        start: Where :meth:`reset` puts the robot on the terrain (None on flat ground: the
            nominal posture).
        sim: The simulation spec.
        model: The plant's pinocchio model (COM, inertias, kinematics).
        controller_spec: The robot spec the controller believes (``robot_spec`` by default).
        ik: The COM-tracking IK of the controller's model.
        nominal: The nominal standing posture, as the controller solves it.
        stance: Where the plant's torso origin stands in the nominal posture [m] (the nominal
            one, or lowered or raised so that the plant's lower sole touches the ground).
        fsr: The FSR lag/noise/ADC model, or None for ideal sensors.
        mass: Total mass in the engine [kg] (set by the subclass).
        time: Simulated time since the last reset [s].
    """

    def __init__(
        self,
        robot: RobotSpec,
        sim: SimSpec,
        model: RobotModel | None = None,
        terrain: HeightGrid | None = None,
        controller: tuple[RobotSpec, RobotModel] | None = None,
    ) -> None:
        self.robot_spec = robot
        self.terrain = terrain
        self.start = None if terrain is None else start_pose(robot, terrain)
        self.sim = sim
        self.model = model or RobotModel(robot)
        self.controller_spec, controller_model = controller or (robot, self.model)
        self.ik = ComTrackingIK(self.controller_spec, controller_model)
        self.nominal = nominal_posture(self.controller_spec, self.ik)
        self.stance = (
            self.nominal.p_torso if controller is None else plant_stance(self.model, self.nominal)
        )
        legs = robot.legs
        self.fsr = (
            None
            if sim.fsr.ideal
            else FsrModel(sim.fsr, sim.control_period, legs.foot, legs.ankle_height)
        )
        self.mass = 0.0
        self.time = 0.0
        f = sim.fall
        #: The fall thresholds as :func:`fall_test` reads them.
        self.fall = FallConstants(f.max_speed, f.min_torso_height, f.max_tilt)

    @abc.abstractmethod
    def reset(
        self, q: Vec | None = None, p_torso: Vec | None = None, fsr_seed: tuple[int, int] = (0, 0)
    ) -> None:
        """Put the robot in a posture at rest (default: the nominal one) and hold it there.

        Args:
            q: Joint angles [rad].
            p_torso: Torso origin [m].
            fsr_seed: Seed of the FSR noise (the walk's seed and replicate).
        """

    @abc.abstractmethod
    def step(self, q_target: Vec) -> None:
        """Advance one control sample, interpolating the joint targets on every physics step.

        Args:
            q_target: Joint targets at the end of this sample [rad].
        """

    @abc.abstractmethod
    def sense(self) -> Sensing:
        """Read the FSRs, the joint angles and the torso state."""

    @abc.abstractmethod
    def close(self) -> None:
        """Release the engine's resources."""

    @abc.abstractmethod
    def push(self, force: Vec | None, torque: Vec | None = None) -> None:
        """Apply ``force`` [N] (world frame) at the torso's COM, and ``torque`` [N m] (world frame)
        about it, on every physics step of the next :meth:`step` (None: no force, no torque; the
        default after every step).

        Args:
            force: The force (3,) [N], or None.
            torque: The torque (3,) [N m], or None (none).
        """

    @abc.abstractmethod
    def snapshot(self) -> object:
        """The engine's whole state between two control samples (physics, targets, clock, FSR
        model), for :meth:`restore` on this engine (a walk branched there:
        :mod:`hsrwalk.sim.walk.branch`)."""

    @abc.abstractmethod
    def restore(self, snapshot: object) -> None:
        """Put the engine back in the state of a :meth:`snapshot` of it: it then steps on bit for
        bit as it did from there."""

    @abc.abstractmethod
    def com_points(self) -> tuple[Vec, Vec]:
        """The torso link's COM and the whole body's COM now, world frame [m] (where a push
        acts, :mod:`hsrwalk.sim.disturb.pushes`)."""

    @abc.abstractmethod
    def com_state(self) -> tuple[Vec, Vec]:
        """The whole body's COM [m] and its velocity [m/s] now, world frame (the capture point of
        a push, :mod:`hsrwalk.sim.disturb.capture`; the ground truth of the state estimator)."""

    @abc.abstractmethod
    def foot_frames(self) -> Vec:
        """The left and right foot links' poses now, (2, 7): position [m] and quaternion
        (x, y, z, w)."""

    @property
    @abc.abstractmethod
    def q_target(self) -> Vec:
        """The joint targets reached at the end of the last sample [rad]."""

    def sole_sensing(
        self, left: Floats, right: Floats, frames: Floats
    ) -> tuple[FootReading, FootReading, Vec]:
        """Both soles' readings, through the FSR model when there is one.

        Args:
            left: The left sole's contacts, rows (x, y, z on the ground [m], normal force [N]),
                flattened or (m, 4).
            right: The right sole's, the same.
            frames: Left then right foot link pose: position [m], quaternion (x, y, z, w).

        Returns:
            (left reading, right reading, total ZMP [m]), as :func:`~hsrwalk.sim.engines.sensors.sole_readings`.
        """
        legs = self.robot_spec.legs
        readings = sole_readings(left, right, frames, legs.foot, legs.ankle_height)
        if self.fsr is None:
            return readings
        return self.fsr.read(readings[0], readings[1], frames)

    def outcome(self, s: Sensing) -> str | None:
        """``None`` while all is well, else why the run ends: ``"fall"`` or ``"blowup"``."""
        code = fall_test(
            bool(s.finite), float(s.max_speed), float(s.base_pos[2]), s.tilt, self.fall
        )
        return OUTCOMES[code]

    def __enter__(self) -> Engine:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
