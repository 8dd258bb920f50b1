"""The MuJoCo engine: the model equals pinocchio's, the servo acts as PyBullet's, the pads as their
springs say, the FSRs read the contact forces, and the robot walks seven steps deterministically."""

from __future__ import annotations

import ctypes
import logging

import mujoco
import numpy as np
import pybullet
import pytest

from hsrwalk.errors import SpecError
from hsrwalk.robot.urdf import joint_names
from hsrwalk.sim.engines.mjcf import UNUSED, build_model
from hsrwalk.sim.engines.mjnative import NativeLayerError, efc_force_offset, field_offset
from hsrwalk.sim.engines.mujoco_engine import MujocoEngine
from hsrwalk.sim.engines.pybullet_engine import PybulletEngine
from hsrwalk.sim.engines.sensors import cop_from_fsr, fsr_split
from hsrwalk.sim.walk.rollout import rollout
from hsrwalk.spec import SimSpec, load_robot, validate
from hsrwalk.spec.walk import load_walk

from .conftest import ROOT

WALK = ROOT / "experiments" / "walk.yaml"
CALIBRATED = ROOT / "data" / "robots" / "hsrix-calibrated.yaml"
#: The hung robot's torso, high enough that the feet never touch the floor [m].
LIFT = np.array([0.0, 0.0, 0.1])


def quat_matrix(wxyz: np.ndarray) -> np.ndarray:
    out = np.empty(9)
    mujoco.mju_quat2Mat(out, wxyz)
    return out.reshape(3, 3)


def test_masses_and_inertias_equal_pinocchio(robot_spec):
    """Every link's mass, COM and inertia tensor (about the COM, in the link frame), the total mass
    and the whole-body COM at several postures equal pinocchio's to 1e-9."""
    w = MujocoEngine(robot_spec, SimSpec())
    m, pin_model = w.mjmodel, w.model.model
    assert w.mass == pytest.approx(w.model.mass, abs=1e-9)
    assert w.mass == pytest.approx(robot_spec.mass, abs=1e-9)
    bodies = {"torso": pin_model.getJointId("root_joint")}
    bodies |= {
        m.body(m.jnt_bodyid[m.joint(n).id]).name: pin_model.getJointId(n) for n in joint_names()
    }
    for name, joint in bodies.items():
        b, inertia = m.body(name), pin_model.inertias[joint]
        R = quat_matrix(b.iquat)
        assert abs(b.mass[0] - inertia.mass) < 1e-9, name
        assert np.abs(b.ipos - inertia.lever).max() < 1e-9, name
        assert np.abs(R @ np.diag(b.inertia) @ R.T - inertia.inertia).max() < 1e-9, name
    rng = np.random.default_rng(0)
    lo, hi = m.jnt_range[1:, 0], m.jnt_range[1:, 1]
    d = w.data
    for q in (np.zeros(12), w.nominal.q, *rng.uniform(lo, hi, (3, 12))):
        d.qpos[:] = 0.0
        d.qpos[3] = 1.0  # torso at the origin, upright: COM in the torso frame
        d.qpos[w.mj.qpos] = q
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        assert np.abs(d.subtree_com[w.mj.torso] - w.model.com_local(q)).max() < 1e-9


def _hung_pybullet(robot, sim) -> PybulletEngine:
    w = PybulletEngine(robot, sim)
    p = w.nominal.p_torso + LIFT
    w.reset(p_torso=p)
    c = w.client
    at = (p + w._com_offset).tolist()
    cid = c.createConstraint(w.body, -1, -1, -1, pybullet.JOINT_FIXED, [0, 0, 0], [0, 0, 0], at)
    c.changeConstraint(cid, maxForce=1e6)
    return w


def _hung_mujoco(robot, sim) -> MujocoEngine:
    w = MujocoEngine(robot, sim, free=False)
    w.mjmodel.body_pos[w.mj.torso] = w.nominal.p_torso + LIFT
    w.reset()
    return w


def _step_response(w, joint: int, jump: float) -> np.ndarray:
    q = w.nominal.q.copy()
    for _ in range(10):
        w.step(q)
    q[joint] += jump
    out = []
    for _ in range(20):
        w.step(q)
        out.append(w.sense().q)
    return np.array(out)


def test_servo_step_response_matches_pybullet(robot_spec):
    """The robot hung by its torso, the left knee's target jumps 0.1 rad (ramped over one sample):
    the twelve joint angles over 20 samples equal PyBullet's within 1e-4 rad (0.1 % of the step).
    Both engines apply the same discrete motor law v+ = Kp (q_d - q) / h + (1 - Kd) v with the same
    torque clamp (the knee and hip saturate in the first steps); what is left is Bullet's 50 PGS
    iterations against MuJoCo's Newton solution and its 1e-4 impedance leak (measured: 9e-6 rad)."""
    sim = SimSpec()
    pb = _step_response(_hung_pybullet(robot_spec, sim), 3, 0.1)
    mj = _step_response(_hung_mujoco(robot_spec, sim), 3, 0.1)
    assert pb[-1, 3] - pb[0, 3] > 0.03  # it moved
    assert np.abs(pb - mj).max() < 1e-4


def test_servo_torque_never_exceeds_its_limit(robot_spec, monkeypatch):
    """A 1 rad knee jump of the hung robot saturates the knee and the hip pitch: every physics step
    keeps every servo torque within its limit (the limited ones at it), and the joints still track
    PyBullet's to 1 % of the jump."""
    w = _hung_mujoco(robot_spec, SimSpec())
    limits = np.array([robot_spec.joints.of(n.split("_", 1)[1]).torque for n in joint_names()])
    torques = []
    integrate = mujoco.mj_Euler

    def recording(m: mujoco.MjModel, d: mujoco.MjData) -> None:
        integrate(m, d)
        torques.append(w.servo_torque)

    monkeypatch.setattr(mujoco, "mj_Euler", recording)
    mj = _step_response(w, 3, 1.0)
    monkeypatch.undo()
    t = np.abs(np.array(torques))
    assert len(t) == 30 * SimSpec().substeps
    assert np.all(t <= limits + 1e-9)
    assert np.any(np.isclose(t[:, 3], limits[3]))
    pb = _step_response(_hung_pybullet(robot_spec, SimSpec()), 3, 1.0)
    assert np.abs(pb - mj).max() < 1e-2


def _standing_and_jump(w: MujocoEngine) -> np.ndarray:
    """Samples of the standing robot, then a knee jump that saturates: (qpos, qvel, sensors) rows."""
    q = w.nominal.q.copy()
    out = []
    for i in range(60):
        q[3] = w.nominal.q[3] + (0.8 if i >= 40 else 0.0)
        w.step(q)
        d = w.data
        out.append(np.concatenate([[d.ncon], d.qpos, d.qvel, d.sensordata, w.servo_torque]))
    return np.array(out)


def test_native_steps_equal_the_bindings(robot_spec):
    """The compiled sample loop (mjnative, its torque-limit re-solve included) gives bit for bit the
    states, FSRs and servo torques of the same steps through the bindings, on the floor and through
    a torque-limited jump; the ``mjData`` fields it reads (efc_force, efc_pos, efc_vel) still hold
    those arrays' addresses."""
    native = MujocoEngine(robot_spec, SimSpec())
    bindings = MujocoEngine(robot_spec, SimSpec())
    bindings.physics_step = lambda m, d: mujoco.mj_forward(m, d)  # the Python path
    a, b = _standing_and_jump(native), _standing_and_jump(bindings)
    assert a[:, 0].max() > 0
    assert np.array_equal(a, b)
    handle = native.native_handle()
    assert handle is not None and bindings.native_handle() is None
    fns, d = handle.step.fns, native.data
    assert np.any(np.isclose(np.abs(a[:, -12:]), handle.step.limits))  # a servo was at its limit
    assert fns[2] == d._address + efc_force_offset(d)
    for slot, field in ((3, "efc_pos"), (4, "efc_vel")):
        assert fns[slot] == d._address + field_offset(d, field)
        assert ctypes.c_uint64.from_address(int(fns[slot])).value == getattr(d, field).ctypes.data


def test_an_unreadable_mjdata_layout_falls_back_to_the_bindings(robot_spec, monkeypatch, caplog):
    """When mjnative cannot find its field (another MuJoCo's mjData), the engine builds anyway,
    logs one warning saying why, and steps through the bindings, to the same bits."""
    import hsrwalk.sim.engines.mujoco_engine as engine

    def unreadable(data):
        raise NativeLayerError(
            "mjData.efc_force: the field introspect names does not hold its address"
        )

    monkeypatch.setattr(engine, "native_functions", unreadable)
    monkeypatch.setattr(engine, "_FALLBACKS", set())
    with caplog.at_level(logging.WARNING, logger="hsrwalk.sim.engines.mujoco_engine"):
        fallback = MujocoEngine(robot_spec, SimSpec())
        MujocoEngine(robot_spec, SimSpec())  # the same reason: not logged again
    monkeypatch.undo()
    assert fallback.native_handle() is None
    (record,) = caplog.records
    assert record.getMessage() == (
        f"MuJoCo {mujoco.__version__}: compiled physics unavailable (mjData.efc_force: the field "
        "introspect names does not hold its address); walks step through the Python bindings "
        "(bit for bit the same, about 1.4x slower)"
    )
    assert np.array_equal(
        _standing_and_jump(fallback), _standing_and_jump(MujocoEngine(robot_spec, SimSpec()))
    )


def test_the_native_layer_checks_what_it_assumes(monkeypatch):
    """The C signatures are checked against mujoco.introspect (a different one is refused, naming
    both); the scan for qvel stops at the bound introspect gives (a bound below qvel's word is
    refused, not read past)."""
    from hsrwalk.sim.engines import mjnative

    mjnative.check_signatures()  # this MuJoCo's signatures are the ones the calls are written for
    bad = dict(mjnative.SIGNATURES, mj_Euler="void mj_Euler(mjModel * m)")
    monkeypatch.setattr(mjnative, "SIGNATURES", bad)
    with pytest.raises(NativeLayerError) as exc:
        mjnative.check_signatures()
    assert str(exc.value) == (
        f"MuJoCo {mujoco.__version__}: mj_Euler is 'void mj_Euler(const mjModel * m, mjData * d)',"
        " want 'void mj_Euler(mjModel * m)'"
    )
    monkeypatch.undo()
    body = "<body><joint/><geom size='0.1'/></body>"
    m = mujoco.MjModel.from_xml_string(f"<mujoco><worldbody>{body}</worldbody></mujoco>")
    d = mujoco.MjData(m)
    word = mjnative._find_qvel(d)
    assert ctypes.c_uint64.from_address(d._address + 8 * word).value == d.qvel.ctypes.data
    _, chunk, index = mjnative._layout()
    monkeypatch.setattr(mjnative, "_layout", lambda: (word - 1, chunk, index))
    with pytest.raises(NativeLayerError, match=f"no qvel pointer within its first {word} words"):
        mjnative._find_qvel(d)


def test_servo_gains_are_bullets_motor_law(robot_spec):
    """Each servo equality's reference acceleration is -(Kp / h^2) r - (Kd / h) v."""
    sim = SimSpec()
    m = build_model(robot_spec, sim).model
    h = sim.time_step
    assert np.allclose(m.eq_solref, [-sim.position_gain / h**2, -sim.velocity_gain / h])
    assert np.all(m.eq_type == mujoco.mjtEq.mjEQ_JOINT)


def _sink(robot, sim) -> float:
    """The torso's mean sinkage over 0.12 s (two periods of the undamped pads) after 0.48 s [m]."""
    with MujocoEngine(robot, sim) as w:
        z = []
        for _ in range(120):
            w.step(w.nominal.q)
            z.append(w.sense().base_pos[2])
        return float(w.nominal.p_torso[2] - np.mean(z[-24:]))


def test_pads_sink_as_their_springs_say(robot_spec):
    """On both feet the eight pads carry m g: the torso sinks m g / (8 k) within 2 % (the mapping is
    exact; the rest is the pad spheres' tilt), damped or not; rigid contact sinks far less."""
    mg = robot_spec.mass * SimSpec().gravity
    sim = SimSpec()
    assert _sink(robot_spec, sim) == pytest.approx(mg / (8 * sim.contact.pad.stiffness), rel=0.02)
    soft = validate(SimSpec, {"contact": {"pad": {"youngs_modulus": 1e5, "viscosity": 0.0}}})
    assert _sink(robot_spec, soft) == pytest.approx(mg / (8 * soft.contact.pad.stiffness), rel=0.02)
    rigid = validate(SimSpec, {"contact": {"model": "rigid"}})
    assert _sink(robot_spec, rigid) < 0.05 * _sink(robot_spec, sim)


def test_fsrs_read_the_contact_forces(robot_spec):
    """With the left ankle tilted, each pad's FSR is the normal force mj_contactForce gives for its
    contact, and the left sole's corner readings and CoP equal fsr_split / cop_from_fsr on those
    contacts (their points moved onto the floor) and the foot link frame."""
    with MujocoEngine(robot_spec, SimSpec()) as w:
        q = w.nominal.q.copy()
        q[5] += 0.05
        for _ in range(50):
            w.step(q)
        reading = w.sense().left
        m, d = w.mjmodel, w.data
        pads = list(w.mj.pads[:4])
        pts, f = [], []
        force = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            if c.geom2 in pads or c.geom1 in pads:
                mujoco.mj_contactForce(m, d, i, force)
                f.append(force[0])
                pts.append(c.pos - 0.5 * c.dist * c.frame[:3])
        assert len(f) >= 2
        assert np.isclose(sum(f), np.sum(d.sensordata[0:4]), rtol=1e-12)
        body = w.mj.feet[0]
        R = d.xmat[body].reshape(3, 3)
        centre = d.xpos[body] + R @ np.array([0.0, 0.0, -robot_spec.legs.ankle_height])
        local = (np.array(pts) - centre) @ R
        foot = robot_spec.legs.foot
        fsr = fsr_split(local[:, 0], local[:, 1], np.array(f), foot.length, foot.width)
        assert np.allclose(reading.fsr, fsr, rtol=1e-9, atol=1e-9)
        assert np.allclose(
            reading.cop, cop_from_fsr(fsr, centre, R, foot.length, foot.width), atol=1e-9
        )


def test_gui_and_restitution_are_one_line_errors(robot_spec):
    """A GUI or a bouncing contact is not available in MuJoCo: one-line SpecErrors naming the field."""
    with pytest.raises(SpecError, match=r"^sim\.gui: the mujoco engine has no GUI"):
        MujocoEngine(robot_spec, SimSpec(gui=True))
    bouncy = validate(SimSpec, {"contact": {"restitution": 0.5}})
    with pytest.raises(SpecError, match=r"^sim\.contact\.restitution: .* got 0\.5$"):
        MujocoEngine(robot_spec, bouncy)


def _walk(condition: str):
    spec = load_walk(WALK, {"condition": condition, "sim": {"engine": "mujoco"}})
    return rollout(spec.model_copy(update={"robot": load_robot(CALIBRATED)}))


@pytest.fixture(scope="module")
def walks():
    return {c: _walk(c) for c in ("constant", "cpg", "cpg-feedback")}


@pytest.mark.parametrize("condition", ["constant", "cpg", "cpg-feedback"])
def test_walks_seven_steps(walks, condition):
    """With experiments/walk.yaml and the calibrated robot, MuJoCo walks seven steps in every
    condition without falling, its ZMP inside the planned support polygon."""
    m = walks[condition].metrics
    assert m.outcome == "completed"
    assert m.n_steps == 7
    assert m.zmp_outside_frac == 0.0


def test_bit_identical_walks(walks):
    """Two MuJoCo rollouts of the same cpg-feedback spec give bit-identical trace arrays."""
    again = _walk("cpg-feedback")
    a, b = walks["cpg-feedback"].trace, again.trace
    assert np.array_equal(a.to_numpy(), b.to_numpy(), equal_nan=True)
    assert np.array_equal(walks["cpg-feedback"].cpg_trace, again.cpg_trace)


def test_sensing_reads_the_torso_link_frame(robot_spec):
    """Sensing's torso position is the torso link's origin (not its COM) and its quaternion is
    (x, y, z, w): both equal MuJoCo's body frame; tilt is the angle from upright; mass is the total."""
    with MujocoEngine(robot_spec, SimSpec()) as w:
        q = w.nominal.q.copy()
        q[1] += 0.1  # lean on the left hip roll: the torso tilts
        for _ in range(40):
            w.step(q)
        s = w.sense()
        d = w.data
        mujoco.mj_kinematics(w.mjmodel, d)
        torso = w.mj.torso
        assert np.array_equal(s.base_pos, d.xpos[torso])
        assert np.allclose(s.base_quat, d.xquat[torso][[1, 2, 3, 0]], atol=1e-15)
        assert s.tilt == pytest.approx(np.arccos(d.xmat[torso][8]), abs=1e-9)
        assert s.tilt > 1e-3
        assert np.abs(s.base_pos - d.xipos[torso]).max() > 0.05  # the COM is 9 cm up
        assert w.mass == pytest.approx(float(np.sum(w.mjmodel.body_mass)))
        assert s.finite and np.isfinite(s.max_speed)


def test_pad_rows_are_bullets_implicit_kelvin_voigt(robot_spec):
    """While the robot settles onto its pads (5 ms after the reset), every pad's normal row obeys Bullet's ERP/CFM pad
    law f = -k r - (c + h k) v - h (c + h k) a in force units (r depth, v its rate, a its
    acceleration, from MuJoCo's own row quantities) to 1e-6 relative, its inverse mass being the
    foot's body_invweight0 that the mapping assumed."""
    from hsrwalk.sim.engines.mjcf import contact_inv_mass

    sim = SimSpec()
    k, c, h = sim.contact.pad.stiffness, sim.contact.pad.damping, sim.time_step
    with MujocoEngine(robot_spec, sim) as w:
        w.step(w.nominal.q)
        m, d = w.mjmodel, w.data
        mujoco.mj_forward(m, d)  # row quantities and the acceleration of the same solve
        rows = d.contact.efc_address
        J = d.efc_J.reshape(d.nefc, m.nv)
        pads = [i for i in range(d.ncon) if np.isin(d.contact.geom[i], w.mj.pads).any()]
        assert len(pads) == 8
        for i in pads:
            row = rows[i]
            foot = m.geom_bodyid[d.contact.geom[i]].max()
            assert d.efc_diagA[row] == pytest.approx(contact_inv_mass(m, foot), rel=1e-12)
            r, v, a = d.efc_pos[row] - d.efc_margin[row], d.efc_vel[row], J[row] @ d.qacc
            law = -k * r - (c + h * k) * v - h * (c + h * k) * a
            assert d.efc_force[row] == pytest.approx(law, rel=1e-6, abs=1e-9)
            assert d.efc_force[row] > 1.0
            assert abs(v) > 1e-4  # still sinking: the damping and inertia terms count


def test_unused_features_are_off(robot_spec):
    """The compiled model has every feature of mjcf.UNUSED disabled, and no actuator, spring or
    damper that one of them would have served."""
    m = build_model(robot_spec, SimSpec()).model
    for flag in UNUSED:
        assert m.opt.disableflags & flag
    assert m.nu == 0
    assert not np.any(m.jnt_stiffness) and not np.any(m.dof_damping)


def test_without_the_jit_mujoco_steps_through_its_bindings(tmp_path):
    """With NUMBA_DISABLE_JIT=1 (the kernels as Python) the engine takes the bindings' path (its
    compiled calls into MuJoCo cannot run as Python) and steps; the swing spline's powers are
    products, so hermite gives the compiled values bit for bit."""
    import json
    import os
    import subprocess
    import sys

    from hsrwalk.gait.swing import hermite

    code = (
        "import json, numpy as np\n"
        "from hsrwalk.spec import SimSpec, load_robot\n"
        "from hsrwalk.sim.engines.mujoco_engine import MujocoEngine\n"
        "from hsrwalk.gait.swing import hermite\n"
        f"w = MujocoEngine(load_robot({str(CALIBRATED)!r}), SimSpec())\n"
        "for _ in range(3): w.step(w.nominal.q)\n"
        "print(json.dumps([w.native_handle() is None, bool(np.isfinite(w.data.qpos).all()),"
        " hermite((0.1, 0.2), (0.3, -0.1), (0.5, 0.0), (0.0, 0.0), 0.8, 0.3137)]))\n"
    )
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    native_off, finite, spline = json.loads(out.stdout.strip().splitlines()[-1])
    assert native_off and finite
    want = hermite((0.1, 0.2), (0.3, -0.1), (0.5, 0.0), (0.0, 0.0), 0.8, 0.3137)
    assert [tuple(v) for v in spline] == list(want)
