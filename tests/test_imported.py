"""An imported biped's cleaned 12-joint URDF describes the same bodies as its file, in pinocchio,
PyBullet and MuJoCo: every body's mass, world COM and rotational inertia about the COM (in the
world, at the posture and at a second posture that moves every leg joint), the total mass and the
whole-body COM agree to 1e-9 relative."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pybullet
import pytest

from hsrwalk.robot.importing.cleaned import CHILD, cleaned_urdf
from hsrwalk.robot.importing.imported import ImportedRobot, import_robot
from hsrwalk.robot.sides import SIDES
from hsrwalk.robot.urdf import joint_names
from hsrwalk.spec.robot import JOINT_ORDER
from tests import imported_robots

RTOL = 1e-9
#: A body as (mass [kg], world COM [m], world rotational inertia about the COM [kg*m^2]).
Body = tuple[float, np.ndarray, np.ndarray]


def _links() -> list[str]:
    """The cleaned URDF's links, body order: torso, then each leg's six links hip down."""
    return ["torso"] + [f"{s[0]}_{CHILD[j]}" for s in SIDES for j in JOINT_ORDER]


def _body(mass: float, com: np.ndarray, R: np.ndarray, diag: np.ndarray) -> Body:
    return float(mass), np.asarray(com, dtype=float), R @ np.diag(diag) @ R.T


def _pin_bodies(model: pin.Model, q: np.ndarray, joints: list[str]) -> list[Body]:
    """Pinocchio's bodies: the root's, then those of ``joints`` (the leg joints, body order)."""
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    out = []
    for j in [1, *(model.getJointId(n) for n in joints)]:
        oMi, inertia = data.oMi[j], model.inertias[j]
        R = oMi.rotation
        I_world = R @ inertia.inertia @ R.T
        out.append((float(inertia.mass), oMi.act(inertia.lever), I_world))
    return out


def _reference(robot: ImportedRobot, q: np.ndarray) -> list[Body]:
    """The reduced model of the file, root at the identity (the base at ``robot.base``)."""
    names = [n for side in SIDES for n in robot.joints[side]]
    return _pin_bodies(robot.reduced, robot.q_reduced(q), names)


def _base_q(robot: ImportedRobot) -> np.ndarray:
    """The cleaned model's free flyer (xyz, quaternion xyzw) at the base link's pose."""
    return np.asarray(pin.SE3ToXYZQUAT(robot.base), dtype=float)


def _cleaned_pin(robot: ImportedRobot, urdf: str, q: np.ndarray) -> list[Body]:
    model = pin.buildModelFromXML(urdf, pin.JointModelFreeFlyer())
    qp = pin.neutral(model)
    qp[:7] = _base_q(robot)
    for name, angle in zip(joint_names(), q, strict=True):
        qp[model.joints[model.getJointId(name)].idx_q] = angle
    return _pin_bodies(model, qp, joint_names())


def _pybullet(robot: ImportedRobot, path: Path, q: np.ndarray) -> list[Body]:
    """PyBullet's bodies (inertia from the file: its local diagonal in the inertial frame)."""
    c = pybullet.connect(pybullet.DIRECT)
    try:
        base = _base_q(robot)
        body = pybullet.loadURDF(
            str(path), base[:3].tolist(), base[3:].tolist(), useFixedBase=False,
            flags=pybullet.URDF_USE_INERTIA_FROM_FILE, physicsClientId=c,
        )  # fmt: skip
        index = {}
        for i in range(pybullet.getNumJoints(body, physicsClientId=c)):
            info = pybullet.getJointInfo(body, i, physicsClientId=c)
            index[info[1].decode()] = i
            index[info[12].decode()] = i
        for name, angle in zip(joint_names(), q, strict=True):
            pybullet.resetJointState(body, index[name], float(angle), physicsClientId=c)
        out = []
        for link in _links():
            i = -1 if link == "torso" else index[link]
            dyn = pybullet.getDynamicsInfo(body, i, physicsClientId=c)
            if i < 0:
                pos, orn = pybullet.getBasePositionAndOrientation(body, physicsClientId=c)
            else:
                pos, orn = pybullet.getLinkState(
                    body, i, computeForwardKinematics=True, physicsClientId=c
                )[:2]
            R = np.array(pybullet.getMatrixFromQuaternion(orn)).reshape(3, 3)
            out.append(_body(dyn[0], np.array(pos), R, np.array(dyn[2])))
        return out
    finally:
        pybullet.disconnect(c)


def _mujoco(robot: ImportedRobot, urdf: str, q: np.ndarray) -> list[Body]:
    """MuJoCo's bodies (the URDF import, a free joint added on the torso)."""
    spec = mujoco.MjSpec.from_string(urdf)
    spec.body("torso").add_freejoint()
    model = spec.compile()
    data = mujoco.MjData(model)
    base = _base_q(robot)
    data.qpos[:3] = base[:3]
    data.qpos[3:7] = (base[6], base[3], base[4], base[5])
    for name, angle in zip(joint_names(), q, strict=True):
        data.qpos[model.joint(name).qposadr[0]] = angle
    mujoco.mj_forward(model, data)
    out = []
    for link in _links():
        b = model.body(link).id
        R = data.ximat[b].reshape(3, 3)
        out.append(_body(model.body_mass[b], data.xipos[b], R, model.body_inertia[b]))
    return out


def _worst(ref: list[Body], got: list[Body]) -> dict[str, float]:
    """The largest relative differences: masses (each to its own), COMs (to the largest COM
    distance from the origin), inertias (to the largest inertia's norm); total mass and COM."""
    com_scale = max(float(np.linalg.norm(b[1])) for b in ref)
    inertia_scale = max(float(np.linalg.norm(b[2])) for b in ref)

    def total(bodies: list[Body]) -> tuple[float, np.ndarray]:
        m = sum(b[0] for b in bodies)
        return m, sum((b[0] * b[1] for b in bodies), np.zeros(3)) / m

    (m0, c0), (m1, c1) = total(ref), total(got)
    return {
        "mass": max(abs(a[0] - b[0]) / a[0] for a, b in zip(ref, got, strict=True)),
        "com": max(float(np.linalg.norm(a[1] - b[1])) for a, b in zip(ref, got, strict=True))
        / com_scale,
        "inertia": max(float(np.linalg.norm(a[2] - b[2])) for a, b in zip(ref, got, strict=True))
        / inertia_scale,
        "total_mass": abs(m1 - m0) / m0,
        "total_com": float(np.linalg.norm(c1 - c0)) / com_scale,
    }


@pytest.fixture(scope="module", params=["hsrix", "hsrix_mjcf", "jvrc", "talos"])
def imported(request, tmp_path_factory) -> tuple[ImportedRobot, str, Path]:
    """(the imported robot, its cleaned URDF text, the text's file)."""
    tmp = tmp_path_factory.mktemp(request.param)
    make = getattr(imported_robots, request.param)
    spec = make(tmp) if request.param.startswith("hsrix") else make()
    robot = import_robot(spec)
    urdf = cleaned_urdf(robot)
    path = tmp / "cleaned.urdf"
    path.write_text(urdf)
    return robot, urdf, path


def _postures(robot: ImportedRobot) -> list[np.ndarray]:
    """The standing posture, and one that moves every leg joint (a third into its range)."""
    lower = np.concatenate([robot.chains[s].lower for s in SIDES])
    upper = np.concatenate([robot.chains[s].upper for s in SIDES])
    return [
        robot.q_stand,
        robot.q_stand + (np.clip(lower + (upper - lower) / 3, -1, 1) - robot.q_stand) * 0.5,
    ]


@pytest.mark.parametrize("engine", ["pinocchio", "pybullet", "mujoco"])
def test_cleaned_bodies_agree_with_the_file(imported, engine):
    """Each engine's reading of the cleaned URDF has the reduced file's bodies to 1e-9 relative:
    per body mass, world COM, world inertia about the COM; total mass and whole-body COM."""
    robot, urdf, path = imported
    for q in _postures(robot):
        ref = _reference(robot, q)
        if engine == "pinocchio":
            got = _cleaned_pin(robot, urdf, q)
        elif engine == "pybullet":
            got = _pybullet(robot, path, q)
        else:
            got = _mujoco(robot, urdf, q)
        worst = _worst(ref, got)
        assert max(worst.values()) < RTOL, worst


def test_reduction_keeps_the_whole_body(imported):
    """Locking the other joints at the posture keeps the file's total mass and its whole-body COM
    at the posture (pinocchio's full model against the reduced one)."""
    robot, _, _ = imported
    full, reduced = robot.full, robot.reduced
    c_full = pin.centerOfMass(full, full.createData(), robot.q_full)
    c_red = pin.centerOfMass(reduced, reduced.createData(), robot.q_reduced(robot.q_stand))
    m_full = sum(i.mass for i in full.inertias)
    assert abs(robot.mass - m_full) <= RTOL * m_full
    assert np.linalg.norm(c_full - c_red) <= RTOL * max(1.0, float(np.linalg.norm(c_full)))


def test_cleaned_urdf_is_twelve_joints_without_meshes(imported):
    """The cleaned URDF has hsrwalk's 12 joints in its order, an inertial on every link, three box
    collisions (torso, two soles), no mesh and no visual."""
    _, urdf, _ = imported
    model = pin.buildModelFromXML(urdf, pin.JointModelFreeFlyer())
    assert [model.names[j] for j in range(2, model.njoints)] == joint_names()
    assert urdf.count("<inertial>") == urdf.count("<link ") == 13
    assert urdf.count("<collision>") == urdf.count("<box ") == 3
    assert "mesh" not in urdf and "<visual" not in urdf


def test_the_comparison_sees_pybullets_default_mass(imported, tmp_path):
    """The agreement test is not vacuous: a cleaned URDF whose hip roll link lost its inertial
    loads in PyBullet with a default mass and inertia (1 kg; JVRC-1's link weighs 1 kg, its
    inertia tells), far from the file's."""
    robot, urdf, _ = imported
    head, tail = urdf.split('<link name="l_hip_roll_link">\n', 1)
    tail = tail.split("\n", 1)[1]  # drop the inertial line
    path = tmp_path / "no_inertial.urdf"
    path.write_text(head + '<link name="l_hip_roll_link">\n' + tail)
    worst = _worst(_reference(robot, robot.q_stand), _pybullet(robot, path, robot.q_stand))
    assert max(worst["mass"], worst["inertia"]) > 1e-3


def test_mjcf_and_urdf_of_one_robot_import_alike(tmp_path):
    """HSR-IX's MJCF (MuJoCo's conversion, keyframe posture) and its URDF import to the same
    bodies at the posture, to MuJoCo's XML writer's six significant digits (1e-5 relative)."""
    from_urdf = import_robot(imported_robots.hsrix(tmp_path))
    from_mjcf = import_robot(imported_robots.hsrix_mjcf(tmp_path))
    assert from_mjcf.joints == from_urdf.joints
    np.testing.assert_array_equal(from_mjcf.q_stand, from_urdf.q_stand)
    worst = _worst(
        _reference(from_urdf, from_urdf.q_stand), _reference(from_mjcf, from_mjcf.q_stand)
    )
    assert max(worst.values()) < 1e-5, worst


def test_cleaned_legs_are_the_files_chains(imported):
    """Each leg of the cleaned URDF is the file's chain, renamed: the same joint placements, unit
    axes (any direction and sign) and limits, to 1e-12, and torque limits as the file gives them."""
    from hsrwalk.robot.importing.cleaned import sole_placement
    from hsrwalk.robot.kinematics.chain import leg_chain

    robot, urdf, _ = imported
    model = pin.buildModelFromXML(urdf, pin.JointModelFreeFlyer())
    for side in SIDES:
        frame = pin.Frame(
            f"{side}_sole", model.getJointId(f"{side[0]}_ankle_roll"), 0,
            sole_placement(robot, side), pin.FrameType.OP_FRAME,
        )  # fmt: skip
        model.addFrame(frame)
        names = [f"{side[0]}_{j}" for j in JOINT_ORDER]
        got, want = leg_chain(model, names, f"{side}_sole", 0.0), robot.chains[side]
        base = robot.base.inverse()
        hip = base * pin.SE3(want.place_R[0], want.place_p[0])
        np.testing.assert_allclose(got.place_R[0], hip.rotation, atol=1e-12)
        np.testing.assert_allclose(got.place_p[0], hip.translation, atol=1e-12)
        for field in ("place_R", "place_p", "axis", "lower", "upper", "sole_R", "sole_p"):
            a, b = getattr(got, field), getattr(want, field)
            rows = slice(1, None) if field.startswith("place") else slice(None)
            np.testing.assert_allclose(a[rows], b[rows], atol=1e-12, err_msg=field)
        for ours, theirs in zip(names, robot.joints[side], strict=True):
            v_ours = model.joints[model.getJointId(ours)].idx_v
            v_file = robot.reduced.joints[robot.reduced.getJointId(theirs)].idx_v
            limit = robot.reduced.effortLimit[v_file]
            assert model.effortLimit[v_ours] == (limit if np.isfinite(limit) else 0.0)


def test_cleaned_urdf_is_deterministic(imported):
    """The same import gives the same text, byte for byte."""
    robot, urdf, _ = imported
    assert cleaned_urdf(robot) == urdf
