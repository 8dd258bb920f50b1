"""The PyBullet engine: ground, the robot from the generated URDF, position-controlled joints, sensors.

One :class:`PybulletEngine` owns one PyBullet client (DIRECT by default), so that worlds in different
processes or threads never share state. Joint targets given once per control sample are interpolated linearly on
every physics step: a target that jumps once per 5 ms makes GRF spikes that swamp the paper's metric.

Joint damping and friction come from the URDF's ``<dynamics>`` (``getJointInfo``'s
``jointDamping`` and ``jointFriction``). Bullet applies the damping itself (``-damping * qdot``
on every step, explicit); it reads the friction but does not apply it, and each joint's one motor
is its position servo, so a joint with friction gets its Coulomb torque on every physics step as
a joint torque (``TORQUE_CONTROL``, which adds to the servo's motor):
``-friction * clip(qdot / FRICTION_SPEED, -1, 1)``, the sign law smoothed over
:data:`FRICTION_SPEED` (an explicit law cannot stick; MuJoCo's ``frictionloss`` is a constraint,
so the two engines' friction differs at rest). A joint without friction costs nothing.
Each sole's contact forces are multiplied by its FSR gain (``sim.fsr.gain_error``) before the
FSR readings are computed from them.
"""

from __future__ import annotations

import contextlib
import copy
import math
import tempfile
from pathlib import Path
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from hsrwalk.sim.engines.quiet import quiet_stdout

with quiet_stdout():
    import pybullet
    from pybullet_utils import bullet_client

from hsrwalk.robot.model import RobotModel
from hsrwalk.robot.sides import SIDES, prefix
from hsrwalk.robot.urdf import joint_names
from hsrwalk.sim.engines.engine import Engine, Sensing
from hsrwalk.sim.engines.fsr import FsrModel
from hsrwalk.sim.engines.sensors import FootReading
from hsrwalk.sim.engines.terrain import HeightGrid
from hsrwalk.spec.robot import JOINT_ORDER, RobotSpec
from hsrwalk.spec.sim import SimSpec

Vec = NDArray[np.float64]
#: Floor stiffness over the pad's in the compliant model (Bullet puts the two in series).
FLOOR_STIFFNESS_RATIO = 1e6
#: Bullet's contact breaking threshold on a height field [m] (its default is 0.02 m). A box sole on
#: a height field collects one contact point per triangle into a manifold of four, and points kept
#: until they part by 2 cm make a robot standing still on a field that is flat under it chatter:
#: sum(F) swings with a standard deviation of 28 % of m g (peaks 117 %), against 0 on the plane.
#: At 1 mm it is 2.4 % (peaks 10 %, the lowest); 0.5 mm is no better, 2 mm trades 1.6 % for peaks of
#: 13 %, 5 mm and below 0.2 mm are worse. The plane's walks keep Bullet's default, so flat-ground
#: results are unchanged.
TERRAIN_BREAKING_THRESHOLD = 0.001
#: Bullet's default contact breaking threshold [m]. The threshold is a global of the Bullet library
#: (one per process, not per client), so every engine sets its own: left at a terrain walk's, it
#: would change the flat walks that follow in the same process.
DEFAULT_BREAKING_THRESHOLD = 0.02
#: Joint speed [rad/s] below which the Coulomb joint friction of PyBullet is proportional to it
#: (the explicit law's smoothing of the sign; MuJoCo's friction rows need none).
FRICTION_SPEED = 0.01


class PybulletSnapshot(NamedTuple):
    """A :meth:`PybulletEngine.snapshot`: Bullet's saved state's id, the targets reached [rad],
    the clock [s] and the FSR model."""

    state: int
    target: list[float]
    time: float
    fsr: FsrModel | None


class PybulletEngine(Engine):
    """A PyBullet world holding one robot.

    Args:
        robot: Robot spec.
        sim: Simulation spec.
        model: Its pinocchio model (built from ``robot`` if not given).
        terrain: The ground's heights (a height field); None for the plane.
    """

    def __init__(
        self,
        robot: RobotSpec,
        sim: SimSpec,
        model: RobotModel | None = None,
        terrain: HeightGrid | None = None,
        controller: tuple[RobotSpec, RobotModel] | None = None,
    ) -> None:
        super().__init__(robot, sim, model, terrain, controller)
        # PyBullet places a base by its inertial frame, not its link frame
        t = robot.torso
        self._com_offset = np.array([t.com_x, t.com_y, t.com_height])
        if not self.model.generated:  # another URDF (an imported robot's): its torso's COM
            self._com_offset = np.array(self.model.model.inertias[1].lever, dtype=np.float64)
        self._com_offset_list = [float(v) for v in self._com_offset]
        mode = pybullet.GUI if sim.gui else pybullet.DIRECT
        with quiet_stdout():
            self.client = bullet_client.BulletClient(connection_mode=mode)
        c = self.client
        self.cid: int = c._client  # raw pybullet calls with this id skip the wrapper's overhead
        c.resetSimulation()
        c.setPhysicsEngineParameter(
            fixedTimeStep=sim.time_step,
            numSolverIterations=sim.solver_iterations,
            numSubSteps=0,
            deterministicOverlappingPairs=1,
        )
        c.setGravity(0.0, 0.0, -sim.gravity)
        threshold = DEFAULT_BREAKING_THRESHOLD if terrain is None else TERRAIN_BREAKING_THRESHOLD
        c.setPhysicsEngineParameter(contactBreakingThreshold=threshold)
        self.plane = self._ground() if terrain is not None else self._plane()
        self._push: list[float] | None = None
        self._torque: list[float] | None = None
        with tempfile.TemporaryDirectory(prefix="hsrwalk-") as tmp:
            urdf = Path(tmp) / f"{robot.name}.urdf"
            urdf.write_text(self.model.urdf, encoding="utf-8")
            self.body = c.loadURDF(
                str(urdf),
                basePosition=(self.stance + self._com_offset).tolist(),
                flags=pybullet.URDF_USE_INERTIA_FROM_FILE,
            )
        names = {
            c.getJointInfo(self.body, j)[1].decode(): j for j in range(c.getNumJoints(self.body))
        }
        self.joints = [names[n] for n in joint_names()]
        if not self.model.generated:  # the COM as PyBullet read it from the URDF, to the bit
            self._com_offset = np.array(c.getDynamicsInfo(self.body, -1)[3], dtype=np.float64)
            self._com_offset_list = [float(v) for v in self._com_offset]
        turn = tuple(c.getDynamicsInfo(self.body, -1)[4])
        #: The base's inertial frame's turn in its link, inverted (an imported robot's principal
        #: axes: PyBullet reports and resets a base by its inertial frame); None: not turned.
        self._turn = None if turn == (0.0, 0.0, 0.0, 1.0) else c.invertTransform((0, 0, 0), turn)[1]
        self._upright = [0.0, 0.0, 0.0, 1.0] if self._turn is None else list(turn)
        self.feet = {side: names[f"{prefix(side)}_ankle_roll"] for side in SIDES}
        #: Each joint's Coulomb friction as Bullet read it from the URDF [N*m] (empty: none).
        self.friction = [float(c.getJointInfo(self.body, j)[7]) for j in self.joints]
        if not any(self.friction):
            self.friction = []
        #: Each sole's FSR gain (None: both exact).
        self._gains = None if not any(sim.fsr.gain_error) else sim.fsr.gains
        self.torques = [robot.joints.of(j).torque for _ in SIDES for j in JOINT_ORDER]
        #: Advances the physics one step (given ``physicsClientId``); a benchmark may wrap it to time it.
        self.physics_step = pybullet.stepSimulation
        self._kp = [sim.position_gain] * 12
        self._kd = [sim.velocity_gain] * 12
        n = sim.substeps
        self._fractions = [k / n for k in range(1, n + 1)]
        self.mass = float(
            sum(c.getDynamicsInfo(self.body, j)[0] for j in range(-1, c.getNumJoints(self.body)))
        )
        for link in self.feet.values():
            self._set_contact(self.body, link, sole=True)
        self._set_contact(self.plane, -1, sole=False)
        self.reset()

    def _plane(self) -> int:
        """The flat floor (z = 0)."""
        c = self.client
        return int(c.createMultiBody(0, c.createCollisionShape(pybullet.GEOM_PLANE)))

    def _ground(self) -> int:
        """The terrain's height field. Bullet puts node (i, j) at ``data[i + j * nx]`` and centres
        the field on its origin, heights too (on the mid-height of their min and max), so the body
        goes to the grid's centre at that mid-height."""
        grid, c = self.terrain, self.client
        assert grid is not None
        h = grid.heights
        nx, ny = grid.shape
        shape = c.createCollisionShape(
            pybullet.GEOM_HEIGHTFIELD,
            meshScale=[grid.resolution, grid.resolution, 1.0],
            heightfieldData=h.ravel(order="F").tolist(),
            numHeightfieldRows=nx,
            numHeightfieldColumns=ny,
        )
        cx, cy = grid.centre
        mid = (float(h.max()) + float(h.min())) / 2
        return int(c.createMultiBody(0, shape, basePosition=[cx, cy, mid]))

    def _set_contact(self, body: int, link: int, sole: bool) -> None:
        """Friction on soles and ground; in the compliant model the pads on the soles.

        Bullet combines two bodies' contact stiffnesses in series and their dampings in sum, so the
        floor gets a stiffness a million times the pad's and no damping: rigid beside the pad.
        """
        k = self.sim.contact
        extra: dict[str, float] = {}
        if k.model == "compliant":
            pad = k.pad
            extra = (
                {"contactStiffness": pad.stiffness, "contactDamping": pad.damping}
                if sole
                else {
                    "contactStiffness": FLOOR_STIFFNESS_RATIO * pad.stiffness,
                    "contactDamping": 0.0,
                }
            )
        self.client.changeDynamics(
            body,
            link,
            lateralFriction=k.lateral_friction,
            spinningFriction=k.spinning_friction,
            rollingFriction=k.rolling_friction,
            restitution=k.restitution,
            frictionAnchor=int(k.friction_anchor),
            **extra,
        )

    def reset(
        self, q: Vec | None = None, p_torso: Vec | None = None, fsr_seed: tuple[int, int] = (0, 0)
    ) -> None:
        """Put the robot at rest in a posture and hold it there (see :meth:`Engine.reset`)."""
        if self.fsr is not None:
            self.fsr.reset(fsr_seed)
        q = self.nominal.q if q is None else q
        p = self.stance if p_torso is None else p_torso
        c = self.client
        if self.start is None:
            c.resetBasePositionAndOrientation(
                self.body, (p + self._com_offset).tolist(), self._upright
            )
        else:  # on the terrain's plane; PyBullet places the base by its COM
            at = self.start.place(p) + self.start.rotation @ self._com_offset
            turn = c.multiplyTransforms(
                [0, 0, 0], self.start.quat.tolist(), [0, 0, 0], self._upright
            )[1]
            c.resetBasePositionAndOrientation(self.body, at.tolist(), turn)
        c.resetBaseVelocity(self.body, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
        for j, angle in zip(self.joints, q, strict=True):
            c.resetJointState(self.body, j, float(angle), 0.0)
        self._target = [float(v) for v in q]
        self.time = 0.0

    def push(self, force: Vec | None, torque: Vec | None = None) -> None:
        """Apply ``force`` [N] at the torso's COM and ``torque`` [N m] about it through the next
        :meth:`step` (see :meth:`Engine.push`); Bullet clears external forces after every physics
        step, so the step applies them again before each."""
        self._push = None if force is None else [float(v) for v in force]
        self._torque = None if torque is None else [float(v) for v in torque]

    def com_points(self) -> tuple[Vec, Vec]:
        """The torso's COM (the base's inertial frame) and the whole body's (the links' COMs
        weighted by their masses) now [m]."""
        points, _, m = self._link_coms(velocity=False)
        return points[0], (m[:, None] * points).sum(axis=0) / m.sum()

    def com_state(self) -> tuple[Vec, Vec]:
        """The whole body's COM and its velocity: the links' COMs and COM velocities weighted by
        their masses [m], [m/s]."""
        points, vels, m = self._link_coms(velocity=True)
        w = m[:, None] / m.sum()
        return (w * points).sum(axis=0), (w * vels).sum(axis=0)

    def _link_coms(self, velocity: bool) -> tuple[Vec, Vec, Vec]:
        """Each link's COM [m], its COM velocity [m/s] (zeros unless ``velocity``) and its mass
        [kg], the base first."""
        c, body = self.cid, self.body
        base = pybullet.getBasePositionAndOrientation(body, physicsClientId=c)[0]
        masses = [pybullet.getDynamicsInfo(body, -1, physicsClientId=c)[0]]
        points, vels = [base], [pybullet.getBaseVelocity(body, physicsClientId=c)[0]]
        n = pybullet.getNumJoints(body, physicsClientId=c)
        states = pybullet.getLinkStates(
            body, list(range(n)), computeLinkVelocity=int(velocity), physicsClientId=c
        )
        for link, state in enumerate(states):
            masses.append(pybullet.getDynamicsInfo(body, link, physicsClientId=c)[0])
            points.append(state[0])
            vels.append(state[6] if velocity else (0.0, 0.0, 0.0))
        return np.array(points), np.array(vels), np.array(masses)

    def foot_frames(self) -> Vec:
        """The foot links' frames (``getLinkState``'s world link frame) now."""
        c, body = self.cid, self.body
        feet = [self.feet["left"], self.feet["right"]]
        states = pybullet.getLinkStates(
            body, feet, computeForwardKinematics=True, physicsClientId=c
        )
        return np.array([[*s[4], *s[5]] for s in states])

    def snapshot(self) -> PybulletSnapshot:
        """The engine's whole state (see :meth:`Engine.snapshot`): Bullet's in-memory state
        (``saveState``: bodies, joints, and the contact points, restored with
        ``deterministicOverlappingPairs``), the targets reached, the clock and the FSR model."""
        state = self.client.saveState()
        return PybulletSnapshot(state, list(self._target), self.time, copy.deepcopy(self.fsr))

    def restore(self, snapshot: object) -> None:
        """Put the engine back in a :meth:`snapshot`'s state (``restoreState``)."""
        assert isinstance(snapshot, PybulletSnapshot)
        self.client.restoreState(stateId=snapshot.state)
        self._target, self.time = list(snapshot.target), snapshot.time
        self._push, self.fsr = None, copy.deepcopy(snapshot.fsr)

    def _apply_push(self) -> None:
        """The push at the torso's COM (the base's inertial frame, in the world frame), and its
        torque (world frame)."""
        pos, _ = pybullet.getBasePositionAndOrientation(self.body, physicsClientId=self.cid)
        pybullet.applyExternalForce(
            self.body, -1, self._push, pos, pybullet.WORLD_FRAME, physicsClientId=self.cid
        )
        if self._torque is not None:
            pybullet.applyExternalTorque(
                self.body, -1, self._torque, pybullet.WORLD_FRAME, physicsClientId=self.cid
            )

    @property
    def q_target(self) -> Vec:
        """The joint targets reached at the end of the last sample [rad]."""
        return np.array(self._target)

    def step(self, q_target: Vec) -> None:
        """Advance one control sample, interpolating the joint targets on every physics step.

        Args:
            q_target: Joint targets at the end of this sample [rad].
        """
        end = (
            q_target.tolist() if isinstance(q_target, np.ndarray) else [float(v) for v in q_target]
        )
        body, joints, cid = self.body, self.joints, self.cid
        control, step = pybullet.setJointMotorControlArray, self.physics_step
        mode, forces, kp, kd = pybullet.POSITION_CONTROL, self.torques, self._kp, self._kd
        n = len(self._fractions)
        if self.sim.interpolate_targets:
            # physics step k gets start + (k / n) * (end - start); plain floats, as numpy costs more
            # than it saves on 12 numbers
            start = self._target
            delta = [e - a for e, a in zip(end, start, strict=True)]
            targets = [
                [a + f * d for a, d in zip(start, delta, strict=True)] for f in self._fractions
            ]
        else:
            targets = [end]  # held for the whole sample: one motor command
        for k in range(n):
            if k < len(targets):
                control(
                    body,
                    joints,
                    mode,
                    targetPositions=targets[k],
                    forces=forces,
                    positionGains=kp,
                    velocityGains=kd,
                    physicsClientId=cid,
                )
            if self._push is not None:
                self._apply_push()
            if self.friction:
                self._apply_friction()
            step(physicsClientId=cid)
        self._push = self._torque = None
        self._target = end
        self.time += n * self.sim.time_step

    def _apply_friction(self) -> None:
        """Each joint's Coulomb friction torque for the next physics step (see the module)."""
        states = pybullet.getJointStates(self.body, self.joints, physicsClientId=self.cid)
        w = FRICTION_SPEED
        torques = [
            -f * max(-1.0, min(1.0, st[1] / w)) for f, st in zip(self.friction, states, strict=True)
        ]
        pybullet.setJointMotorControlArray(
            self.body, self.joints, pybullet.TORQUE_CONTROL, forces=torques,
            physicsClientId=self.cid,
        )  # fmt: skip

    def _soles(self) -> tuple[FootReading, FootReading, Vec]:
        body, cid = self.body, self.cid
        left, right = self.feet["left"], self.feet["right"]
        # one query for both soles, split by link (getContactPoints keeps the manifold order)
        rows: dict[int, list[float]] = {left: [], right: []}
        for p in pybullet.getContactPoints(body, self.plane, physicsClientId=cid):
            if p[3] in rows:
                row = rows[p[3]]
                row += p[6]  # position on the ground [m]
                row.append(p[9])  # normal force [N]
        frames: list[float] = []
        for state in pybullet.getLinkStates(
            body, [left, right], computeForwardKinematics=True, physicsClientId=cid
        ):
            frames += state[4]
            frames += state[5]
        if self._gains is not None:  # each sole's FSR gain on its contact forces
            for link, gain in zip((left, right), self._gains, strict=True):
                row = rows[link]
                row[3::4] = [gain * f for f in row[3::4]]
        return self.sole_sensing(rows[left], rows[right], frames)

    def sense(self) -> Sensing:
        """Read the FSRs, the joint angles and the torso state."""
        cid, body = self.cid, self.body
        left, right, total_zmp = self._soles()
        states = pybullet.getJointStates(body, self.joints, physicsClientId=cid)
        pos, quat = pybullet.getBasePositionAndOrientation(body, physicsClientId=cid)
        if self._turn is not None:  # the inertial frame's orientation to the link's
            quat = pybullet.multiplyTransforms((0, 0, 0), quat, (0, 0, 0), self._turn)[1]
        lin, ang = pybullet.getBaseVelocity(body, physicsClientId=cid)
        R = pybullet.getMatrixFromQuaternion(quat, physicsClientId=cid)  # row-major 3x3
        ox, oy, oz = self._com_offset_list
        base = [pos[i] - (R[3 * i] * ox + R[3 * i + 1] * oy + R[3 * i + 2] * oz) for i in range(3)]
        tilt = math.acos(max(-1.0, min(1.0, R[8])))
        speeds = [abs(st[1]) for st in states]
        speeds += [math.hypot(*lin), math.hypot(*ang)]
        # max() would skip a NaN that is not first: a NaN speed is a blow-up
        max_speed = max(speeds) if all(map(math.isfinite, speeds)) else math.inf
        q = [st[0] for st in states]
        finite = all(map(math.isfinite, q)) and all(map(math.isfinite, base))
        return Sensing(
            left,
            right,
            total_zmp,
            np.array(q),
            np.array(base),
            np.array(quat),
            tilt,
            max_speed,
            finite,
        )

    def close(self) -> None:
        """Disconnect the PyBullet client."""
        with contextlib.suppress(pybullet.error):
            self.client.disconnect()
