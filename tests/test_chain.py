"""The leg-chain description: HSR-IX's geometry read back from pinocchio, the closed form's layout
detected only where it holds, the reach found from any leg's geometry, one-line errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from hsrwalk.errors import HsrwalkError, LegChainError
from hsrwalk.robot.kinematics.chain import is_kajita, kajita_params, leg_chain
from hsrwalk.robot.kinematics.ik import LegIK
from hsrwalk.robot.model import RobotModel
from hsrwalk.robot.urdf import generate_urdf
from tests.leg_variants import (
    backwards,
    edit_joint,
    hip_ankle_distance,
    joints,
    jvrc_like,
    knee_stop,
    model_of,
    offset_hip,
    pitch_roll_yaw,
    sole_fk,
)


@pytest.fixture(scope="module")
def hsrix(robot_spec):
    return RobotModel(robot_spec).model


def _chain(model, spec, side="l"):
    return leg_chain(model, joints(side), f"{side}_sole", spec.knee_margin)


@pytest.mark.parametrize("side", ["l", "r"])
def test_hsrix_chain_is_the_urdf_geometry(hsrix, robot_spec, side):
    """HSR-IX's chain: the URDF's principal axes, its limits, the hip centre at the closed form's
    hip offset, and the reach and fold limits equal to the closed form's to the bit."""
    chain = _chain(hsrix, robot_spec, side)
    ik = LegIK(robot_spec)
    sign = 1.0 if side == "l" else -1.0
    assert chain.axis.tolist() == [[0, 0, 1], [1, 0, 0], [0, 1, 0], [0, 1, 0], [0, 1, 0], [1, 0, 0]]
    assert chain.lower[3] == robot_spec.joints.knee.lower
    assert chain.upper[1] == robot_spec.joints.hip_roll.upper
    assert chain.hip_base.tolist() == [0.0, sign * ik.half_spacing, 0.0]
    assert chain.ankle_sole.tolist() == [-ik.ankle_x, 0.0, ik.ankle_height]
    assert chain.reach == ik.limit and chain.fold == ik.min_distance
    assert chain.centred and is_kajita(chain)


def test_calibrated_hsrix_is_kajita_with_the_closed_forms_reach():
    """The shipped calibrated robot (thigh and shank scaled): Kajita's layout, and the chain's
    reach and fold limits are the closed form's to the bit on both legs."""
    from hsrwalk.spec import load_robot

    spec = load_robot(Path(__file__).resolve().parents[1] / "data/robots/hsrix-calibrated.yaml")
    model, ik = RobotModel(spec).model, LegIK(spec)
    for side in ("l", "r"):
        chain = _chain(model, spec, side)
        assert is_kajita(chain) and chain.reach == ik.limit and chain.fold == ik.min_distance


@pytest.mark.parametrize(
    ("variant", "centred"),
    [(backwards, True), (pitch_roll_yaw, True), (jvrc_like, True), (offset_hip, False)],
)
def test_other_layouts_are_not_kajita(robot_spec, variant, centred):
    """A base whose x points backwards with negated hip roll and knee axes, a pitch-roll-yaw hip
    (straight or bent links), and a hip whose axes do not meet are not the closed form's layout;
    only the last is not centred. The reach is thigh + shank - margin on the straight links."""
    model = model_of(variant(robot_spec), robot_spec)
    for side in ("l", "r"):
        chain = _chain(model, robot_spec, side)
        assert not is_kajita(chain)
        assert chain.centred == centred
        if variant is not jvrc_like:
            assert chain.reach == pytest.approx(LegIK(robot_spec).limit, abs=1e-15)


def test_a_negative_axis_is_unaligned_and_kept_with_its_sign(robot_spec):
    """Pinocchio reads a URDF axis "0 -1 0" as a RevoluteUnaligned joint: the chain keeps (0, -1, 0)."""
    model = model_of(backwards(robot_spec), robot_spec)
    assert model.joints[model.getJointId("l_knee")].shortname() == "JointModelRevoluteUnaligned"
    assert _chain(model, robot_spec).axis[3].tolist() == [0.0, -1.0, 0.0]


@pytest.mark.parametrize(
    ("variant", "stopped"),
    [(lambda s: offset_hip(s, 0.02), False), (jvrc_like, False), (knee_stop, True)],
    ids=["offset_hip", "jvrc_like", "knee_stop"],
)
def test_reach_is_the_fk_distance_range(robot_spec, variant, stopped):
    """The hip-ankle distance (hip centre in the thigh, ankle centre in the shank, by pinocchio FK,
    whatever the other angles) is largest over the knee's range at the chain's extension (at the
    knee's stop where full extension lies beyond it) and smallest over any knee angle at its fold
    limit, to 1e-12 m: on a hip whose axes do not meet and on bent thighs and shanks."""
    from scipy.optimize import minimize_scalar

    model = model_of(variant(robot_spec), robot_spec)
    chain = _chain(model, robot_spec)
    rng = np.random.default_rng(1)
    others = rng.uniform(-0.5, 0.5, 6)

    def distance(knee):
        return hip_ankle_distance(
            model, chain, "l", np.concatenate([others[:3], [knee], others[4:]])
        )

    lower, upper = chain.lower[3], chain.upper[3]
    opts = {"xatol": 1e-12}
    far = minimize_scalar(
        lambda k: -distance(k), bounds=(lower, upper), method="bounded", options=opts
    )
    longest = max(-far.fun, distance(lower), distance(upper))
    near = minimize_scalar(distance, bounds=(1.0, 2 * np.pi - 1.0), method="bounded", options=opts)
    assert longest == pytest.approx(chain.extension, abs=1e-12)
    assert chain.reach == pytest.approx(chain.extension - robot_spec.knee_margin, abs=1e-15)
    assert near.fun == pytest.approx(chain.fold - 1e-6, abs=1e-12)
    assert (longest == pytest.approx(distance(lower), abs=1e-12)) == stopped


def test_sole_placement_is_the_models_frame(hsrix, robot_spec):
    """The chain's sole placement is the sole frame's: the chain's own FK (placements, axes)
    reproduces pinocchio's sole pose at random angles."""
    chain = _chain(hsrix, robot_spec)
    rng = np.random.default_rng(2)
    for _ in range(20):
        q = rng.uniform(-1, 1, 6)
        R, p = np.eye(3), np.zeros(3)
        for j in range(6):
            p = p + R @ chain.place_p[j]
            R = R @ chain.place_R[j] @ pin.exp3(chain.axis[j] * q[j])
        p_fk, R_fk = sole_fk(hsrix, "l", q, np.zeros(3), np.eye(3))
        assert np.max(np.abs(p + R @ chain.sole_p - p_fk)) < 1e-15
        assert np.max(np.abs(R @ chain.sole_R - R_fk)) < 1e-15


def test_kajita_params_are_the_closed_forms(hsrix, robot_spec):
    """On HSR-IX the chain's closed-form parameters are LegIK's from the spec (thigh, shank, hip y
    with the side's sign, ankle x, ankle height) to 1e-15 m; on other layouts there are none."""
    ik = LegIK(robot_spec)
    for side, sign in (("l", 1.0), ("r", -1.0)):
        found = kajita_params(_chain(hsrix, robot_spec, side))
        mine = [ik.A, ik.B, sign * ik.half_spacing, ik.ankle_x, ik.ankle_height]
        assert found is not None and np.max(np.abs(found - mine)) < 1e-15
    for variant in (backwards, pitch_roll_yaw, jvrc_like):
        assert kajita_params(_chain(model_of(variant(robot_spec), robot_spec), robot_spec)) is None


def test_pack_puts_each_field_at_its_rows(robot_spec):
    """The packed chain (what the kernels read) holds each field of the chain at the rows its
    constants name, limits row-major, the centred flag as 1.0."""
    from hsrwalk.robot.kinematics import chain as c

    chain = _chain(model_of(offset_hip(robot_spec), robot_spec), robot_spec)
    packed = c.pack(chain)
    assert packed.shape == (c.CHAIN_ROWS, 3) and packed.flags.c_contiguous
    assert np.array_equal(packed[c.PLACE_R + 3 : c.PLACE_R + 6], chain.place_R[1])
    assert np.array_equal(packed[c.PLACE_P + 1], chain.place_p[1])
    assert np.array_equal(packed[c.AXIS : c.AXIS + 6], chain.axis)
    assert np.array_equal(packed[c.SOLE_R : c.SOLE_R + 3], chain.sole_R)
    assert np.array_equal(packed[c.SOLE_P], chain.sole_p)
    assert np.array_equal(packed[c.HIP_BASE], chain.hip_base)
    assert np.array_equal(packed[c.ANKLE_SOLE], chain.ankle_sole)
    assert packed[c.LOWER + 1, 0] == chain.lower[3] and packed[c.UPPER + 1, 2] == chain.upper[5]
    assert packed[c.SIZES].tolist() == [chain.extension, chain.reach, chain.fold]
    assert (
        packed[c.FLAGS, 0] == 0.0
        and c.pack(_chain(RobotModel(robot_spec).model, robot_spec))[c.FLAGS, 0] == 1.0
    )


def _error(model, names, sole="l_sole"):
    with pytest.raises(LegChainError) as info:
        leg_chain(model, names, sole, 0.002)
    assert isinstance(info.value, HsrwalkError)
    return str(info.value)


def test_errors_name_the_joint(hsrix, robot_spec):
    """A leg of five joints, a joint named twice or missing, joints that are not a chain, a sole
    frame missing or on another joint: one-line errors naming the joint or frame."""
    leg = joints("l")
    assert _error(hsrix, leg[:5]) == (
        "leg chain: 5 joints (l_hip_yaw, l_hip_roll, l_hip_pitch, l_knee, l_ankle_pitch), "
        "a 6-DoF leg needs 6"
    )
    assert _error(hsrix, [*leg[:3], "l_hip_roll", *leg[4:]]) == (
        "leg chain: joint l_hip_roll named twice"
    )
    assert _error(hsrix, [*leg[:3], "l_kne", *leg[4:]]) == "leg chain: no joint l_kne in the model"
    assert _error(hsrix, [*leg[:3], "r_knee", *leg[4:]]) == (
        "leg chain: joint r_knee hangs on r_hip_pitch, not on l_hip_pitch"
    )
    assert _error(hsrix, leg, "l_sol") == "leg chain: no frame l_sol in the model"
    assert _error(hsrix, leg, "l_ankle") == (
        "leg chain: frame l_ankle hangs on joint l_ankle_pitch, not on the last joint l_ankle_roll"
    )


def test_errors_on_joint_kinds_and_parallel_axes(robot_spec):
    """A prismatic joint, and three parallel hip axes (no hip centre): errors naming the joints."""
    urdf = generate_urdf(robot_spec)
    prismatic = urdf.replace(
        '<joint name="l_knee" type="revolute">', '<joint name="l_knee" type="prismatic">'
    )
    model = model_of(prismatic, robot_spec)
    assert (
        _error(model, joints("l"))
        == "leg chain: joint l_knee is a JointModelPY, not a revolute joint"
    )
    parallel = edit_joint(urdf, "l_hip_yaw", axis="0 1 0")
    parallel = edit_joint(parallel, "l_hip_roll", axis="0 1 0", xyz="0.01 0 0")
    assert _error(model_of(parallel, robot_spec), joints("l")) == (
        "leg chain: the hip axes of l_hip_yaw, l_hip_roll, l_hip_pitch fix no hip centre (parallel)"
    )
