"""The MuJoCo model of a robot spec: the generated URDF through ``mujoco.MjSpec``, plus floor, pads and servos.

Nothing is hand-written or downloaded: :func:`build_model` parses
:func:`~hsrwalk.robot.urdf.generate_urdf` with the inertias taken from the ``<inertial>`` elements only
(``inertiafromgeom=false``, ``balanceinertia=false``, ``fusestatic=false``, no mass or inertia bounds;
a test holds every link's mass, COM and inertia tensor equal to pinocchio's), gives the torso a free
joint, and adds what the URDF cannot say:

Servo (PyBullet POSITION_CONTROL). Bullet's joint motor (``btMultiBodyJointMotor``) is a velocity-level
constraint row solved with the contacts: it asks for the joint velocity after the step
``v+ = Kp (q_d - q) / h + v + Kd (0 - v)`` (``Kp = sim.position_gain``, ``Kd = sim.velocity_gain``,
``h = sim.time_step``) with the impulse clamped to ``torque * h``. Its acceleration
``(v+ - v) / h = -(Kp / h^2) r - (Kd / h) v`` with ``r = q - q_d`` is in acceleration units, whatever
the inertia. Each joint here gets a joint equality ``q = q_d`` (``q_d`` in ``eq_data[:, 0]``) whose
reference acceleration is exactly that: ``solref = (-Kp / h^2, -Kd / h)`` and an impedance of 0.9999
(MuJoCo's hardest), so MuJoCo's solver, like Bullet's, finds the coupled forces that reach the
requested joint accelerations alongside the contacts. The torque limit is applied by
:class:`~hsrwalk.sim.engines.mujoco_engine.MujocoEngine` (an equality has no force bound): a step whose servo
torque exceeds a joint's limit is solved again with that joint's equality off and the limit torque
applied.

Sole pads (``sim.contact.model: compliant``). Four pads per sole at the sole's bottom corners, where
PyBullet's box-plane manifold puts its four points: spheres of :data:`PAD_RADIUS` touching the floor
through explicit ``<pair>`` elements, elliptic cones (the sole boxes themselves do not collide).
Bullet turns a contact's stiffness ``k`` and damping ``c`` into ``ERP = h k / (h k + c)`` and
``CFM = 1 / (h k + c)``, which is the implicit-Euler Kelvin-Voigt pad: the normal force is
``f = -k r - (c + h k) v - h (c + h k) a`` (r penetration, v its rate, a its acceleration at the
step's end). A MuJoCo constraint row with constant impedance ``d``, ``solref = (-k_u, -b_u)``
(MuJoCo then uses ``b = b_u / d``, ``k = k_u / d^2``, ``a_ref = -b v - k d r``) and regulariser
``R = (1 - d) / d * A`` (``A`` = the row's ``efc_diagA``, MuJoCo's approximate inverse mass: for a pad
its foot's ``body_invweight0``, constant) gives ``f = (a_ref - a) / R``, i.e.
``f = -[k_u r + b_u v] / ((1 - d) A) - d a / ((1 - d) A)``. Matching term by term:
``d / (1 - d) = h (c + h k) A``, ``k_u = k (1 - d) A``, ``b_u = (c + h k) (1 - d) A``: each pad is
Bullet's pad in force units, whatever its effective mass (:func:`pad_solref`; with the defaults
``d = 0.61``). Each pad also carries a site and a touch sensor, its FSR (``sensordata[0:8]``).
``sim.contact.model: rigid`` gives the pads a stiff contact instead: ``solref = (2 h, 1)`` (MuJoCo's
stiffest recommended time constant) and an impedance of :data:`RIGID_IMPEDANCE`.

Friction: ``lateral_friction`` is the cone's tangential coefficient, ``spinning_friction`` the
torsional one (condim 4) and ``rolling_friction`` the rolling one (condim 6, when non-zero). Friction
rows are made nearly hard: ``impratio`` :data:`IMPRATIO` (their regulariser is the normal row's over
it) and a damping-only ``solreffriction`` whose reference acceleration is ``-v / h``, the sliding
velocity removed in one step (:func:`friction_solref`).

Options: Euler integration, the Newton solver, elliptic cones; the features the model does not use
(:data:`UNUSED`: constraint islands, the collision midphase, actuation, springs, dampers) are off,
which saves about a tenth of each physics step and changes no result (the fingerprinted walks are
bit-identical with them on or off).

What differs from PyBullet: no friction anchors (MuJoCo friction has no position memory; the hard
friction rows leave a creep of order ``h R_f f_t``, measured by the standing-drift test); no
restitution (MuJoCo contacts are inelastic: a non-zero ``sim.contact.restitution`` is an error);
``solver_iterations`` bounds MuJoCo's Newton iterations (it converges in a few); the torso box
collides with the floor with MuJoCo's default soft contact.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from hsrwalk.errors import SpecError
from hsrwalk.robot.sides import SIDES, prefix
from hsrwalk.robot.urdf import generate_urdf, joint_names
from hsrwalk.sim.engines.terrain import HeightGrid
from hsrwalk.spec.robot import RobotSpec
from hsrwalk.spec.sim import SimSpec

#: Radius of the sphere that stands for each pad's contact [m] (its bottom is the sole corner).
PAD_RADIUS = 1e-3
#: Friction-to-normal impedance ratio of the elliptic cones (friction rows nearly hard).
IMPRATIO = 1000.0
#: The servo equalities' impedance (MuJoCo's largest: the requested acceleration is reached).
SERVO_IMPEDANCE = 0.9999
#: The rigid contact's impedance (MuJoCo's default solimp is 0.9 to 0.95: harder here).
RIGID_IMPEDANCE = 0.99
#: Thickness of the height field's base below its lowest point [m].
HFIELD_BASE = 0.01
#: Impedance bounds MuJoCo accepts (mjMINIMP, mjMAXIMP).
MIN_IMPEDANCE, MAX_IMPEDANCE = 1e-4, 0.9999

#: Features this model does not use, off (the same physics, bit for bit, in less time): constraint
#: islands (one robot: a single island, solved alike), the midphase (a conservative filter of the
#: collision pairs: the same contacts), actuators, springs, dampers and the Euler integrator's
#: implicit damping (on when a joint has damping: :func:`unused`), and control clamping.
UNUSED = [
    mujoco.mjtDisableBit.mjDSBL_ISLAND,
    mujoco.mjtDisableBit.mjDSBL_MIDPHASE,
    mujoco.mjtDisableBit.mjDSBL_ACTUATION,
    mujoco.mjtDisableBit.mjDSBL_SPRING,
    mujoco.mjtDisableBit.mjDSBL_DAMPER,
    mujoco.mjtDisableBit.mjDSBL_EULERDAMP,
    mujoco.mjtDisableBit.mjDSBL_CLAMPCTRL,
]

#: What a model with joint damping uses of :data:`UNUSED`: the dampers and the Euler integrator's
#: implicit damping (MuJoCo's default, stable at any damping).
DAMPING = (mujoco.mjtDisableBit.mjDSBL_DAMPER, mujoco.mjtDisableBit.mjDSBL_EULERDAMP)

IntArray = NDArray[np.int64]


def unused(damped: bool) -> list[mujoco.mjtDisableBit]:
    """The features turned off: :data:`UNUSED`, but those of :data:`DAMPING` when ``damped`` (a
    joint has damping)."""
    return [f for f in UNUSED if not (damped and f in DAMPING)]


@dataclass(frozen=True)
class MjRobot:
    """A compiled MuJoCo model of the robot and the indices the engine reads it by.

    Attributes:
        model: The compiled model.
        qpos: qpos address of each joint, :func:`~hsrwalk.robot.urdf.joint_names` order.
        dof: qvel address of each joint, the same order.
        feet: Body ids of the left and right foot links (the ankle_roll children).
        torso: Body id of the torso.
        pads: Geom ids of the eight pads, left sole then right, each (front-left, front-right,
            back-left, back-right); their touch sensors are ``sensordata[0:8]`` in the same order.
        free: Whether the torso has a free joint (False: bolted to the world, for tests).
    """

    model: mujoco.MjModel
    qpos: IntArray
    dof: IntArray
    feet: tuple[int, int]
    torso: int
    pads: IntArray
    free: bool


def build_model(
    robot: RobotSpec,
    sim: SimSpec,
    free: bool = True,
    urdf: str | None = None,
    terrain: HeightGrid | None = None,
) -> MjRobot:
    """The MuJoCo model of ``robot`` on a floor, with servos and pads from ``sim``.

    Args:
        robot: Robot spec.
        sim: Simulation spec.
        free: Give the torso a free joint (False: the torso is bolted to the world).
        urdf: The URDF text (default: generated from ``robot``; an imported robot's cleaned one).
        terrain: The ground's heights (an ``hfield`` floor); None for the plane.

    Raises:
        SpecError: ``sim.contact.restitution`` is not 0 (MuJoCo contacts are inelastic).
    """
    if sim.contact.restitution != 0.0:
        raise SpecError(
            f"sim.contact.restitution: the mujoco engine has inelastic contacts only, got "
            f"{sim.contact.restitution}"
        )
    spec = mujoco.MjSpec.from_string(generate_urdf(robot) if urdf is None else urdf)
    _options(spec, sim, any(bool(np.any(np.asarray(j.damping) > 0.0)) for j in spec.joints))
    if free:
        spec.body("torso").add_freejoint()
    _add_floor(spec, sim, terrain)
    pads = _add_pads(spec, robot, sim)
    _add_servos(spec, sim)
    model = spec.compile()
    if sim.contact.model == "compliant":
        _tune_pads(model, sim, pads)
    names = joint_names()
    return MjRobot(
        model=model,
        qpos=np.array([model.joint(n).qposadr[0] for n in names], dtype=np.int64),
        dof=np.array([model.joint(n).dofadr[0] for n in names], dtype=np.int64),
        feet=(model.body("l_foot").id, model.body("r_foot").id),
        torso=model.body("torso").id,
        pads=np.array([model.geom(g).id for side in pads for g in side], dtype=np.int64),
        free=free,
    )


def _options(spec: mujoco.MjSpec, sim: SimSpec, damped: bool = False) -> None:
    """Compiler (inertias from the URDF only) and physics options (``damped``: a joint has
    damping, see :func:`unused`)."""
    c = spec.compiler
    c.fusestatic = False
    c.balanceinertia = False
    c.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    c.boundmass = 0.0
    c.boundinertia = 0.0
    c.discardvisual = True
    o = spec.option
    o.timestep = sim.time_step
    o.gravity = [0.0, 0.0, -sim.gravity]
    o.integrator = mujoco.mjtIntegrator.mjINT_EULER
    o.solver = mujoco.mjtSolver.mjSOL_NEWTON
    o.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    o.impratio = IMPRATIO
    o.iterations = sim.solver_iterations
    for flag in unused(damped):
        o.disableflags |= flag


def _condim(sim: SimSpec) -> int:
    k = sim.contact
    return 6 if k.rolling_friction > 0 else 4 if k.spinning_friction > 0 else 3


def _add_floor(spec: mujoco.MjSpec, sim: SimSpec, terrain: HeightGrid | None = None) -> None:
    """The floor (a plane, or the terrain's height field); only robot-floor contacts exist
    (PyBullet has no self-collision either)."""
    k = sim.contact
    friction = [k.lateral_friction, k.spinning_friction, k.rolling_friction]
    for geom in spec.geoms:  # the URDF's collision boxes: the torso collides, the soles do not
        geom.contype, geom.conaffinity, geom.condim = 1, 0, _condim(sim)
        geom.friction = friction
    for side in SIDES:
        for geom in spec.body(f"{prefix(side)}_foot").geoms:
            geom.contype = 0
    if terrain is None:
        floor = spec.worldbody.add_geom(
            name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0.0, 0.0, 1.0]
        )
    elif terrain.plane is not None:
        floor = _add_incline(spec, terrain.plane)
    else:
        floor = _add_hfield(spec, terrain)
    floor.contype, floor.conaffinity, floor.friction = 0, 1, friction


def _add_incline(spec: mujoco.MjSpec, plane: tuple[float, float, float]) -> mujoco.MjsGeom:
    """An inclined plane ``h = h0 + gx x + gy y`` as a plane geom named ``floor`` (its normal
    turned from the vertical to (-gx, -gy, 1))."""
    h0, gx, gy = plane
    n = np.array([-gx, -gy, 1.0]) / np.sqrt(gx * gx + gy * gy + 1.0)
    quat = np.zeros(4)
    mujoco.mju_quatZ2Vec(quat, n)
    return spec.worldbody.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0.0, 0.0, 1.0],
        pos=[0.0, 0.0, h0], quat=quat.tolist(),
    )  # fmt: skip


def _add_hfield(spec: mujoco.MjSpec, grid: HeightGrid) -> mujoco.MjsGeom:
    """The terrain as an ``hfield`` geom named ``floor``. MuJoCo's field spans +-size[0] in x and
    +-size[1] in y about the geom, row r at y = -size[1] + r dy (the data row-major, y the row),
    and its heights are the data (normalised to [0, 1]) times size[2] above the geom."""
    h = grid.heights
    nx, ny = grid.shape
    low, top = float(h.min()), float(h.max())
    rise = top - low
    rx, ry = grid.half_extent
    spec.add_hfield(
        name="terrain",
        size=[rx, ry, rise, HFIELD_BASE],
        nrow=ny,
        ncol=nx,
        userdata=((h.T - low) / rise).ravel().tolist(),
    )
    cx, cy = grid.centre
    return spec.worldbody.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_HFIELD, hfieldname="terrain", pos=[cx, cy, low]
    )


def _add_pads(spec: mujoco.MjSpec, robot: RobotSpec, sim: SimSpec) -> list[list[str]]:
    """Four pad spheres per sole at its bottom corners, each in a ``<pair>`` with the floor.

    Returns:
        The pad geom names, left sole then right, (front-left, front-right, back-left, back-right).
    """
    foot, k = robot.legs.foot, sim.contact
    z = -robot.legs.ankle_height + PAD_RADIUS
    corners = [(u, v) for u in (1.0, -1.0) for v in (1.0, -1.0)]
    pads: list[list[str]] = []
    for side in SIDES:
        body, names = spec.body(f"{prefix(side)}_foot"), []
        for u, v in corners:
            name = f"{prefix(side)}_pad_{'f' if u > 0 else 'b'}{'l' if v > 0 else 'r'}"
            pos = [foot.ankle_x_offset + u * foot.length / 2, v * foot.width / 2, z]
            g = body.add_geom(
                name=name, type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[PAD_RADIUS, 0, 0], pos=pos
            )
            g.contype = g.conaffinity = 0  # it touches the floor through its pair only
            # the pad's FSR: the normal force of the contacts in a site around it
            body.add_site(name=name, size=[2.0 * PAD_RADIUS, 0, 0], pos=pos)
            spec.add_sensor(
                name=name,
                type=mujoco.mjtSensor.mjSENS_TOUCH,
                objtype=mujoco.mjtObj.mjOBJ_SITE,
                objname=name,
            )
            pair = spec.add_pair(name=name, geomname1="floor", geomname2=name)
            pair.condim = _condim(sim)
            pair.friction = (
                [k.lateral_friction, k.lateral_friction]
                + [k.spinning_friction]
                + [k.rolling_friction] * 2
            )
            if k.model == "rigid":
                pair.solref = [2.0 * sim.time_step, 1.0]
                pair.solimp = [RIGID_IMPEDANCE, RIGID_IMPEDANCE, 0.001, 0.5, 2.0]
                pair.solreffriction = friction_solref(RIGID_IMPEDANCE, sim.time_step)
            names.append(name)
        pads.append(names)
    return pads


def _add_servos(spec: mujoco.MjSpec, sim: SimSpec) -> None:
    """One joint equality ``q = eq_data[0]`` per joint with Bullet's motor as reference acceleration."""
    h = sim.time_step
    d = SERVO_IMPEDANCE
    for name in joint_names():
        eq = spec.add_equality(
            name=name, type=mujoco.mjtEq.mjEQ_JOINT, objtype=mujoco.mjtObj.mjOBJ_JOINT, name1=name
        )
        eq.solref = [-sim.position_gain / h**2, -sim.velocity_gain / h]
        eq.solimp = [d, d, 0.001, 0.5, 2.0]


def pad_solref(
    stiffness: float, damping: float, time_step: float, inv_mass: float
) -> tuple[float, float, float]:
    """MuJoCo's impedance and (negative) solref that make a row Bullet's implicit Kelvin-Voigt pad.

    Args:
        stiffness: Pad stiffness k [N/m].
        damping: Pad damping c [N*s/m].
        time_step: Physics step h [s].
        inv_mass: The row's ``efc_diagA`` A [1/kg].

    Returns:
        (d, k_u, b_u): impedance [1] and ``solref = (-k_u, -b_u)`` [1/s^2, 1/s].
    """
    c_eff = damping + time_step * stiffness  # Bullet's implicit damping c + h k [N*s/m]
    x = time_step * c_eff * inv_mass
    d = min(max(x / (1.0 + x), MIN_IMPEDANCE), MAX_IMPEDANCE)
    return d, stiffness * (1.0 - d) * inv_mass, c_eff * (1.0 - d) * inv_mass


def friction_solref(impedance: float, time_step: float) -> list[float]:
    """Damping-only ``solreffriction`` whose reference ``-(b_u / d) v`` is ``-v / h``: the sliding
    velocity removed in one step (MuJoCo divides a negative solref's damping by the impedance d)."""
    return [0.0, -impedance / time_step]


def contact_inv_mass(model: mujoco.MjModel, body: int) -> float:
    """The normal row's ``efc_diagA`` of a pad on ``body`` against the (static) floor [1/kg]."""
    return float(model.body_invweight0[body, 0])


def _tune_pads(model: mujoco.MjModel, sim: SimSpec, pads: list[list[str]]) -> None:
    """Set each pad pair's impedance and solref from its body's inverse mass (needs the compiled model)."""
    pad = sim.contact.pad
    for names in pads:
        for name in names:
            i = model.pair(name).id
            body = int(model.geom_bodyid[model.geom(name).id])
            d, k_u, b_u = pad_solref(
                pad.stiffness, pad.damping, sim.time_step, contact_inv_mass(model, body)
            )
            model.pair_solref[i] = [-k_u, -b_u]
            model.pair_solimp[i] = [d, d, 0.001, 0.5, 2.0]
            model.pair_solreffriction[i] = friction_solref(d, sim.time_step)
