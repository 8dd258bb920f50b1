"""The MuJoCo engine: the same robot, floor, servos, pads and sensors as PyBullet's, in MuJoCo.

The model comes from :mod:`hsrwalk.sim.engines.mjcf` (the generated URDF through ``MjSpec``; its docstring
states how the servo gains, the pads and the friction map onto MuJoCo). One :class:`MujocoEngine` owns
one ``MjModel``/``MjData`` pair, so worlds in different processes or threads never share state, and
a walk is bit-identical for a given spec on one machine (MuJoCo is deterministic and the engine keeps
no state outside ``MjData`` but the targets).

Step: once per control sample the targets are interpolated linearly over the ``sim.substeps``
physics steps; each physics step writes its targets into the servo equalities' ``eq_data``, computes
the forward dynamics (``mj_forwardSkip``, the sensors on the sample's last step only: they are read
once per sample and do not feed back) and integrates (``mj_Euler``): ``mj_step`` split in two,
without its NaN checks (a NaN is a blow-up outcome here, not a silent reset). The sample's steps run
in one compiled loop over MuJoCo's C functions (:mod:`hsrwalk.sim.engines.mjnative`; the same calls as the
bindings', bit for bit, and through the bindings whenever a benchmark or a test wraps
``physics_step`` or ``mujoco.mj_Euler``). Torque limits: if a servo's equality force exceeds the
joint's torque limit, the forward dynamics are solved again with that joint's equality off and its
limit torque applied (``qfrc_applied``), by an active-set search for the box-constrained solution
Bullet's solver converges to (:func:`~hsrwalk.sim.engines.mjnative.limit_servos`; the bindings' path runs
the same kernels), before the step is integrated. It costs nothing while no joint saturates (a
walk stays mostly below half the limits).

:meth:`MujocoEngine.native_handle` is the public handle of a compiled walk loop: the engine's
physics (:class:`~hsrwalk.sim.engines.mjnative.NativeStep`) and sensing (:class:`SenseArgs`) as arrays
and addresses, and :meth:`MujocoEngine.advance_clock` to account for the samples it stepped.

Joint damping and friction: the URDF's ``<dynamics damping friction>`` become each joint's
``dof_damping`` and ``dof_frictionloss`` (MuJoCo's URDF import); the damper and the Euler
integrator's implicit damping are on only when some joint has damping (:func:`~hsrwalk.sim.engines.mjcf.unused`),
so a model without stays as it was, bit for bit.

FSRs: each pad's FSR is a touch sensor on a site around the pad, the normal force of the pad's
contact (``mj_contactForce`` along the contact frame's normal, which for an elliptic cone is the
normal row's ``efc_force``; a test holds the two equal), at the point of the floor (z = 0) below the
pad sphere's centre (PyBullet reports the point on the plane). The eight rows and the two foot link
frames go through :meth:`~hsrwalk.sim.engines.engine.Engine.sole_sensing`, the same bilinear four-FSR split,
CoP, ZMP and FSR model as PyBullet's, each pad's force first multiplied by its sole's FSR gain
(``sim.fsr.gain_error``; in :func:`read_state`, so the compiled walk loop senses it too) (with ideal FSRs its kernel runs inside the one compiled call
that gathers what a sample senses from ``mjData``). The contacts and the foot frames are those at the start of the
last physics step (the ones its forces were solved at); the torso and the joints are read after it.

What differs from PyBullet: see :mod:`hsrwalk.sim.engines.mjcf`; also ``sim.gui`` is not available (a
``SpecError``), and the base speed in the blow-up test is that of the torso origin, not its COM.
"""

from __future__ import annotations

import copy
import logging
import math
from typing import NamedTuple

import mujoco
import numpy as np
from numba import config, njit
from numpy.typing import NDArray

from hsrwalk.errors import SpecError
from hsrwalk.robot.model import RobotModel
from hsrwalk.robot.sides import SIDES
from hsrwalk.sim.engines.engine import Engine, Sensing
from hsrwalk.sim.engines.fsr import FsrModel
from hsrwalk.sim.engines.mjcf import build_model
from hsrwalk.sim.engines.mjnative import (
    NativeLayerError,
    NativeStep,
    ServoArgs,
    active_set_change,
    limited_torques,
    native_functions,
    native_step,
)
from hsrwalk.sim.engines.sensors import soles_kernel, soles_of
from hsrwalk.sim.engines.terrain import HeightGrid
from hsrwalk.spec.robot import JOINT_ORDER, RobotSpec
from hsrwalk.spec.sim import SimSpec

Vec = NDArray[np.float64]
#: The bindings' integrator (a test may replace ``mujoco.mj_Euler`` to watch every step).
_EULER = mujoco.mj_Euler
_LOG = logging.getLogger(__name__)


def _log_warning(message: str) -> None:
    """MuJoCo's warnings (e.g. a NaN in qacc, which the rollout scores as a blow-up) go to the
    ``hsrwalk.sim.engines.mujoco_engine`` logger, not into a MUJOCO_LOG.TXT in the working directory."""
    _LOG.warning("MuJoCo: %s", message)


mujoco.set_mju_user_warning(_log_warning)
#: The reasons the compiled physics was found unavailable, each logged once per process.
_FALLBACKS: set[str] = set()


def _fall_back(reason: str) -> None:
    """Log (once per reason) that walks run through the bindings, slower, and why."""
    if reason not in _FALLBACKS:
        _FALLBACKS.add(reason)
        _LOG.warning(
            "MuJoCo %s: compiled physics unavailable (%s); walks step through the Python "
            "bindings (bit for bit the same, about 1.4x slower)",
            mujoco.__version__,
            reason,
        )


class SenseArgs(NamedTuple):
    """What :func:`read_state` reads and writes.

    Attributes:
        qpos, qvel, xpos, xquat, geom_xpos, sensordata: Views of those ``mjData`` arrays.
        pads: The pads' geom ids (their FSRs are ``sensordata[0:8]``).
        feet: The foot links' body ids.
        qadr: Each joint's qpos address.
        dof: Each joint's qvel address.
        torso: The torso's body id.
        free: Whether the torso has a free joint.
        rows: Out: per pad (x, y [m] of its sphere's centre, z = 0, normal force [N]), (8, 4).
        frames: Out: per foot link, position [m] and quaternion (x, y, z, w), (2, 7).
        q: Out: joint angles [rad].
        base: Out: torso origin [m].
        quat: Out: torso quaternion (x, y, z, w).
        foot: The sole's geometry (ankle x offset [m], sole z in the link frame [m], length [m],
            width [m]), or empty for the FSR model's path.
        soles: Out, unless ``foot`` is empty: :func:`~hsrwalk.sim.engines.sensors.soles_kernel`'s
            outputs (2, 8) of the ideal FSRs.
        zmp: Out, the same: the total ZMP (3,) [m].
        gain: The left and right soles' FSR gains (``sim.fsr.gains``), which every pad's force
            is multiplied by (1: exact, the product the force itself) [1].
    """

    qpos: Vec
    qvel: Vec
    xpos: Vec
    xquat: Vec
    geom_xpos: Vec
    sensordata: Vec
    pads: NDArray[np.int64]
    feet: NDArray[np.int64]
    qadr: NDArray[np.int64]
    dof: NDArray[np.int64]
    torso: int
    free: bool
    rows: Vec
    frames: Vec
    q: Vec
    base: Vec
    quat: Vec
    foot: Vec
    soles: Vec
    zmp: Vec
    gain: Vec


class MujocoSnapshot(NamedTuple):
    """A :meth:`MujocoEngine.snapshot`: a copy of ``mjData``, of the engine's own arrays
    (:meth:`MujocoEngine._own_arrays`), the last limited step's (time [s], torques [N*m]),
    whether a push is on, the clock [s] and the FSR model."""

    data: mujoco.MjData
    arrays: tuple[Vec, ...]
    limited: tuple[float, Vec] | None
    pushed: bool
    time: float
    fsr: FsrModel | None


class NativeHandle(NamedTuple):
    """A compiled walk loop's handle on a :class:`MujocoEngine`.

    Attributes:
        step: Its physics (:func:`~hsrwalk.sim.engines.mjnative.native_step`).
        sense: Its sensing (:func:`read_state`), into arrays of the handle's own.
    """

    step: NativeStep
    sense: SenseArgs


@njit(cache=True)
def _over_limit(force: Vec, limits: Vec) -> bool:
    """Whether any of the first ``len(limits)`` constraint forces exceeds its limit in magnitude."""
    i, n = 0, limits.shape[0]
    while i < n and abs(force[i]) <= limits[i]:
        i += 1
    return i < n


@njit(cache=True)
def _torso_state(
    quat: Vec, base: Vec, q: Vec, v: Vec, dof: NDArray[np.int64], free: bool
) -> tuple[float, float, bool]:
    """(tilt [rad], largest joint or torso speed [rad/s or m/s], all finite) of the sensed state.

    The torso's linear and angular speeds count when it is free; a NaN speed is infinite (a blow-up).
    """
    x, y = quat[0], quat[1]
    tilt = math.acos(max(-1.0, min(1.0, 1.0 - 2.0 * (x * x + y * y))))
    top = 0.0
    for i in dof:
        top = max(top, abs(v[i]))
    if free:
        top = max(top, math.sqrt(v[0] ** 2 + v[1] ** 2 + v[2] ** 2))
        top = max(top, math.sqrt(v[3] ** 2 + v[4] ** 2 + v[5] ** 2))
    if not np.all(np.isfinite(v)):
        top = math.inf
    finite = bool(np.all(np.isfinite(q)) and np.all(np.isfinite(base)))
    return tilt, top, finite


@njit(cache=True)
def read_state(s) -> tuple[float, float, bool]:
    """Gather what :meth:`MujocoEngine.sense` reads from ``mjData`` in one compiled call into the
    outputs of ``s`` (a :class:`SenseArgs`); with ideal FSRs, their readings too.

    Returns:
        (tilt [rad], largest speed [rad/s or m/s], all finite), as :func:`_torso_state`.
    """
    pads, rows, frames, free = s.pads, s.rows, s.frames, s.free
    for i in range(8):
        rows[i, 0], rows[i, 1] = s.geom_xpos[pads[i], 0], s.geom_xpos[pads[i], 1]
        rows[i, 3] = s.sensordata[i] * s.gain[i // 4]
    for k in range(2):
        frames[k, 0:3] = s.xpos[s.feet[k]]
        for j in range(4):
            frames[k, 3 + j] = s.xquat[s.feet[k], (j + 1) % 4]
    for i in range(s.qadr.shape[0]):
        s.q[i] = s.qpos[s.qadr[i]]
    for j in range(4):
        s.quat[j] = s.qpos[3 + (j + 1) % 4] if free else s.xquat[s.torso, (j + 1) % 4]
    s.base[:] = s.qpos[0:3] if free else s.xpos[s.torso]
    foot = s.foot
    if foot.shape[0]:
        soles_kernel(
            rows[0:4], rows[4:8], frames, foot[0], foot[1], foot[2], foot[3], s.soles, s.zmp
        )
    return _torso_state(s.quat, s.base, s.q, s.qvel, s.dof, free)


class MujocoEngine(Engine):
    """A MuJoCo world holding one robot.

    Args:
        robot: Robot spec.
        sim: Simulation spec.
        model: Its pinocchio model (built from ``robot`` if not given).
        free: Give the torso a free joint (False: bolted to the world where :meth:`reset` puts it
            at construction, for tests).
        terrain: The ground's heights (an ``hfield``); None for the plane.

    Raises:
        SpecError: ``sim.gui`` is set (MuJoCo runs headless here).
    """

    def __init__(
        self,
        robot: RobotSpec,
        sim: SimSpec,
        model: RobotModel | None = None,
        free: bool = True,
        terrain: HeightGrid | None = None,
        controller: tuple[RobotSpec, RobotModel] | None = None,
    ) -> None:
        if sim.gui:
            raise SpecError(
                "sim.gui: the mujoco engine has no GUI (use engine: pybullet), got true"
            )
        super().__init__(robot, sim, model, terrain, controller)
        self.mj = build_model(robot, sim, free, self.model.urdf, terrain)
        m = self.mj.model
        self.mjmodel = m
        self.data = mujoco.MjData(m)
        self.mass = float(np.sum(m.body_mass))
        #: The forward dynamics of one physics step (model, data); a benchmark may wrap it to time it.
        self.physics_step = mujoco.mj_forward
        self._goal = m.eq_data[:, 0]  # the servo targets, a view into the model
        self._limits = np.array([robot.joints.of(j).torque for _ in SIDES for j in JOINT_ORDER])
        n = sim.substeps
        self._fractions = np.arange(1, n + 1) / n
        self._target = np.zeros(len(self.mj.qpos))  # the targets reached, updated in place
        self._rows = np.zeros((8, 4))  # (x, y, z = the floor's 0 [m], normal force [N]) per pad
        self._frames = np.empty((2, 7))
        self._feet = np.array(self.mj.feet)
        foot = robot.legs.foot  # the sole geometry of sole_readings, when the kernel computes them
        self._foot = (
            np.array([foot.ankle_x_offset, -robot.legs.ankle_height, foot.length, foot.width])
            if self.fsr is None
            else np.empty(0)
        )
        self._gain = np.array(sim.fsr.gains)  # each sole's FSR gain, on its pads' forces
        self._limited: tuple[float, Vec] | None = None  # (time, servo torques) of a limited step
        self._pushed = False  # whether xfrc_applied holds a push
        if not free:
            # where reset() will hold it: the nominal torso pose
            m.body_pos[self.mj.torso] = self.stance
        self.reset()
        d = self.data
        self._servo = ServoArgs(
            d.qvel, d.qacc, d.qfrc_applied, d.eq_active, self.mj.dof,
            sim.position_gain / sim.time_step, sim.velocity_gain, sim.time_step,
        )  # fmt: skip
        self._torque = np.zeros(12)
        self._native = self._native_step()

    def _native_step(self) -> NativeStep | None:
        """The compiled physics of this engine, or None (logged) when MuJoCo's library or
        ``mjData`` are not what it is written for, or numba's JIT is off."""
        if getattr(config, "DISABLE_JIT", False):
            _fall_back("NUMBA_DISABLE_JIT is set")
            return None
        try:  # after a forward: the servo rows exist
            fns = native_functions(self.data)
        except NativeLayerError as exc:
            _fall_back(str(exc))
            return None
        return NativeStep(
            fns, self.mjmodel._address, self.data._address, self._goal, self._target,
            self._fractions, self._limits, self._servo, self._torque, self.sim.interpolate_targets,
        )  # fmt: skip

    def reset(
        self, q: Vec | None = None, p_torso: Vec | None = None, fsr_seed: tuple[int, int] = (0, 0)
    ) -> None:
        """Put the robot in a posture at rest (default: the nominal one) and hold it there.

        Args:
            q: Joint angles [rad].
            p_torso: Torso origin [m] (ignored when the torso is bolted to the world).
            fsr_seed: Seed of the FSR noise (the walk's seed and replicate).
        """
        if self.fsr is not None:
            self.fsr.reset(fsr_seed)
        q = self.nominal.q if q is None else q
        p = self.stance if p_torso is None else p_torso
        m, d = self.mjmodel, self.data
        mujoco.mj_resetData(m, d)  # xfrc_applied too
        self._pushed = False
        if self.mj.free:
            d.qpos[0:3] = p
            d.qpos[3:7] = (1.0, 0.0, 0.0, 0.0)
            if self.start is not None:  # on the terrain's plane
                d.qpos[0:3] = self.start.place(p)
                x, y, z, w = self.start.quat
                d.qpos[3:7] = (w, x, y, z)
        d.qpos[self.mj.qpos] = q
        self._goal[:] = q
        self._target[:] = q
        mujoco.mj_forward(m, d)
        self._limited = None
        self.time = 0.0

    @property
    def q_target(self) -> Vec:
        """The joint targets reached at the end of the last sample [rad]."""
        return self._target.copy()

    def native_handle(self) -> NativeHandle | None:
        """The handle of a compiled walk loop on this engine, or None when it cannot have one:
        no compiled physics (:func:`~hsrwalk.sim.engines.mjnative.native_functions` failed, logged), a
        wrapped step function (a benchmark's or a test's), an FSR model, or a bolted torso.

        The handle's step writes this engine's targets; its sensing has arrays of its own. After
        the loop, :meth:`advance_clock` accounts for the samples it stepped.
        """
        wrapped = self.physics_step is not mujoco.mj_forward or mujoco.mj_Euler is not _EULER
        if self._native is None or wrapped or self.fsr is not None or not self.mj.free:
            return None
        return NativeHandle(self._native, self._sense_args(np.empty((2, 8)), np.empty(3)))

    def snapshot(self) -> MujocoSnapshot:
        """The engine's whole state (see :meth:`Engine.snapshot`): a copy of ``mjData``
        (``mj_copyData``: every field, the solver's warm start included), the servo targets
        (``eq_data``, in the model), the engine's own arrays, its clock and its FSR model."""
        data = mujoco.MjData(self.mjmodel)
        mujoco.mj_copyData(data, self.mjmodel, self.data)
        arrays = tuple(a.copy() for a in self._own_arrays())
        limited = None if self._limited is None else (self._limited[0], self._limited[1].copy())
        fsr = copy.deepcopy(self.fsr)
        return MujocoSnapshot(data, arrays, limited, self._pushed, self.time, fsr)

    def restore(self, snapshot: object) -> None:
        """Put the engine back in a :meth:`snapshot`'s state, in place (views and handles of
        ``mjData`` and of the engine's arrays stay valid)."""
        assert isinstance(snapshot, MujocoSnapshot)
        mujoco.mj_copyData(self.data, self.mjmodel, snapshot.data)
        for a, saved in zip(self._own_arrays(), snapshot.arrays, strict=True):
            a[...] = saved
        limited = snapshot.limited
        self._limited = None if limited is None else (limited[0], limited[1].copy())
        self._pushed, self.time = snapshot.pushed, snapshot.time
        self.fsr = copy.deepcopy(snapshot.fsr)

    def _own_arrays(self) -> tuple[Vec, ...]:
        """The arrays outside ``mjData`` that a step writes: the servo targets, the targets
        reached, the limited torques, the pads' rows and the feet's frames."""
        return self._goal, self._target, self._torque, self._rows, self._frames

    def push(self, force: Vec | None, torque: Vec | None = None) -> None:
        """Apply ``force`` [N] at the torso's COM and ``torque`` [N m] about it through the next
        :meth:`step` (``xfrc_applied``, which MuJoCo applies at the body's COM; see
        :meth:`Engine.push`)."""
        if force is not None:
            self.data.xfrc_applied[self.mj.torso, 0:3] = force
            self._pushed = True
        if torque is not None:
            self.data.xfrc_applied[self.mj.torso, 3:6] = torque
            self._pushed = True

    def com_points(self) -> tuple[Vec, Vec]:
        """The torso's COM (``xipos``) and the whole body's (the torso's ``subtree_com``) as the
        last forward pass computed them [m] (what the compiled loop reads too)."""
        torso = self.mj.torso
        return self.data.xipos[torso].copy(), self.data.subtree_com[torso].copy()

    def com_state(self) -> tuple[Vec, Vec]:
        """The whole body's COM (the torso's ``subtree_com``) and its velocity (``mj_subtreeVel``'s
        ``subtree_linvel``, from the same forward pass) [m], [m/s]; ``mj_subtreeVel`` writes only
        its own outputs, which the dynamics never read."""
        torso = self.mj.torso
        mujoco.mj_subtreeVel(self.mj.model, self.data)
        return self.data.subtree_com[torso].copy(), self.data.subtree_linvel[torso].copy()

    def foot_frames(self) -> Vec:
        """The foot bodies' ``xpos`` and ``xquat`` (turned to x, y, z, w) from the last forward
        pass, as the sensing reads them."""
        out = np.empty((2, 7))
        for k, body in enumerate(self._feet):
            out[k, 0:3] = self.data.xpos[body]
            out[k, 3:7] = np.roll(self.data.xquat[body], -1)
        return out

    def _unpush(self) -> None:
        """Clear a push after the step it acted on."""
        if self._pushed:
            self.data.xfrc_applied[self.mj.torso, 0:6] = 0.0
            self._pushed = False

    def advance_clock(self, samples: int, last_limited: int) -> None:
        """Account for ``samples`` control samples a compiled loop stepped through the handle:
        the clock, and the torques of the last sample's limited step (``last_limited``, -1 for
        none) for :attr:`servo_torque`."""
        for _ in range(samples):
            self._tick()
        if samples:
            self._limited_at(last_limited)

    def _tick(self) -> None:
        """The clock after one control sample (the physics steps' time added up)."""
        self.time += len(self._fractions) * self.sim.time_step

    def step(self, q_target: Vec) -> None:
        """Advance one control sample, interpolating the joint targets on every physics step.

        Args:
            q_target: Joint targets at the end of this sample [rad].
        """
        end = np.array(q_target, dtype=np.float64)
        native = self.physics_step is mujoco.mj_forward and mujoco.mj_Euler is _EULER
        if native and self._native is not None:
            self._limited_at(native_step(self._native, end))
        else:  # a benchmark or a test wraps a step function: the same steps, through Python
            # physics step k gets start + (k / n) * (end - start); held targets: start = end
            start = self._target if self.sim.interpolate_targets else end
            self._python_steps(start + self._fractions[:, None] * (end - start))
            self._target[:] = end
        self._unpush()
        self._tick()

    def _limited_at(self, last: int) -> None:
        """Keep the limited torques for :attr:`servo_torque` when the sample's last step was limited."""
        if last == len(self._fractions) - 1:
            self._limited = (self.data.time, self._torque.copy())

    def _python_steps(self, rows: Vec) -> None:
        """The physics steps of one sample through the bindings (and any wrapped step function)."""
        m, d, goal, limits = self.mjmodel, self.data, self._goal, self._limits
        forward, integrate = self.physics_step, mujoco.mj_Euler
        for row in rows:
            goal[:] = row
            forward(m, d)
            if _over_limit(d.efc_force, limits):
                self._limit_servos()
            integrate(m, d)

    def _limit_servos(self) -> None:
        """Re-solve this step with the saturated servos torque-limited, through the bindings: the
        search of :func:`~hsrwalk.sim.engines.mjnative.limit_servos`, its kernels driven from Python."""
        m, d, lim, sv = self.mjmodel, self.data, self._limits, self._servo
        v, r = np.array(d.efc_vel[:12]), np.array(d.efc_pos[:12])
        wanted = v - sv.kp_h * r - sv.kd * v  # the velocity each motor asks for
        now = d.qvel[sv.dof].copy()
        sign = np.zeros(12)  # 0: servo on; +-1: at +- its torque limit
        for _ in range(4 * 12):
            force = np.array(d.efc_force[: int(np.sum(sign == 0))])
            if not active_set_change(sign, force, wanted, now, d.qacc, sv.dof, lim, sv.h):
                break
            d.eq_active[:12] = sign == 0
            d.qfrc_applied[sv.dof] = sign * lim
            self.physics_step(m, d)
        limited_torques(sign, np.array(d.efc_force[: int(np.sum(sign == 0))]), lim, self._torque)
        self._limited = (d.time + sv.h, self._torque.copy())  # the time once integrated
        # the Euler integration uses qacc (or, with joint damping, qfrc_smooth + qfrc_constraint)
        # of the forward dynamics just solved: the servos can be restored now
        d.eq_active[:] = True
        d.qfrc_applied[:] = 0.0

    @property
    def servo_torque(self) -> Vec:
        """Each servo's torque in the last physics step [N*m], limited or not (for tests)."""
        if self._limited is not None and self._limited[0] == self.data.time:
            return self._limited[1].copy()
        return np.array(self.data.efc_force[:12])

    def _sense_args(self, soles: Vec, zmp: Vec) -> SenseArgs:
        """:func:`read_state`'s arguments, into new joint, torso and ``soles``/``zmp`` arrays."""
        d, mj = self.data, self.mj
        return SenseArgs(
            d.qpos, d.qvel, d.xpos, d.xquat, d.geom_xpos, d.sensordata, mj.pads, self._feet,
            mj.qpos, mj.dof, mj.torso, mj.free, self._rows, self._frames, np.empty(len(mj.qpos)),
            np.empty(3), np.empty(4), self._foot, soles, zmp, self._gain,
        )  # fmt: skip

    def sense(self) -> Sensing:
        """Read the FSRs, the joint angles and the torso state."""
        args = self._sense_args(np.empty((2, 8)), np.empty(3))
        tilt, max_speed, finite = read_state(args)
        if self.fsr is None:  # the readings are computed: those of sole_sensing
            left, right, total_zmp = soles_of(args.soles, args.zmp)
        else:
            rows = self._rows
            left, right, total_zmp = self.sole_sensing(rows[0:4], rows[4:8], self._frames.ravel())
        return Sensing(
            left, right, total_zmp, args.q, args.base, args.quat, tilt, max_speed, finite
        )

    def close(self) -> None:
        """Nothing to release: the model and data go with the engine."""
