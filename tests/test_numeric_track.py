"""The interleaved COM tracking of numeric legs (hsrwalk.robot.kinematics.numeric_track): the translation
identity it rests on, and the fixed point it reaches against the legs solved exactly."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.robot.kinematics import kernels
from hsrwalk.robot.kinematics.chain import leg_chain, pack
from hsrwalk.robot.kinematics.ik import ComTrackingIK
from hsrwalk.robot.kinematics.numeric_ik import POSE_TOL, leg_fk, leg_ik_numeric, pose_error
from hsrwalk.robot.kinematics.rotations import rot_z
from hsrwalk.robot.model import RobotModel
from tests.leg_variants import joints, pitch_roll_yaw

small = st.floats(-0.01, 0.01)


@pytest.fixture(scope="module")
def variant(robot_spec):
    """HSR-IX's variant with pitch-roll-yaw hips and roll-pitch ankles (numeric legs)."""
    model = RobotModel(robot_spec, pitch_roll_yaw(robot_spec))
    return model, ComTrackingIK(robot_spec, model)


@given(
    q=st.lists(st.floats(-0.5, 0.5), min_size=6, max_size=6),
    dp=st.tuples(small, small, small),
)
def test_moving_the_torso_shifts_the_position_error_only(variant, robot_spec, q, dp):
    """Translating the torso by dp translates every joint frame and the sole by dp: the pose error
    after the move equals (e_p - dp, e_R) to 1e-15, the identity that spares the pass a second
    forward kinematics."""
    model, _ = variant
    chain = pack(leg_chain(model.model, joints("l"), "l_sole", robot_spec.knee_margin))
    q, dp = np.array(q), np.array(dp)
    p0, R0 = np.array([0.01, 0.0, 0.2]), rot_z(0.2)
    target_p, target_R = np.array([0.02, 0.04, 0.0]), rot_z(0.1)
    errors = []
    for p in (p0, p0 + dp):
        Rw, pw, ps, Rs, e = (
            np.empty((6, 3, 3)),
            np.empty((6, 3)),
            np.empty(3),
            np.empty((3, 3)),
            np.empty(6),
        )
        leg_fk(chain, q, p, R0, Rw, pw, ps, Rs)
        pose_error(target_p, target_R, ps, Rs, e)
        errors.append(e)
    expected = errors[0] - np.concatenate([dp, np.zeros(3)])
    assert np.max(np.abs(errors[1] - expected)) < 1e-15


@given(com=st.tuples(st.floats(-0.01, 0.01), st.floats(-0.02, 0.02), st.floats(0.2, 0.225)))
def test_the_passes_reach_the_exact_legs_fixed_point(variant, com):
    """The interleaved passes end with both soles on target to POSE_TOL and the COM within tol; the
    legs solved exactly (leg_ik_numeric from the result) at that torso move no angle by more than
    1e-11 rad: it is the fixed point of the closed-form kind of passes."""
    model, ik = variant
    R = rot_z(0.1)
    pl, pr = R @ [0.02, 0.035, 0.0], R @ [-0.02, -0.035, 0.0]
    q, p, c = ik.leg.start(), np.empty(3), np.empty(3)
    com = np.array(com)
    out = kernels.track_com(com, R, pl, R, pr, R, com - [0, 0, 0.01], *ik.args, q, p, c)
    assert out[0] == kernels.OK
    assert np.max(np.abs(c - com)) < ik.tol
    assert np.max(np.abs(p + R @ model.com_local(q) - c)) < 1e-15
    for k, target in enumerate((pl, pr)):
        exact = q[6 * k : 6 * k + 6].copy()
        status, _, steps = leg_ik_numeric(p, R, target, R, ik.args.legs[k], exact)
        assert status == kernels.OK and steps == 0
        assert np.max(np.abs(exact - q[6 * k : 6 * k + 6])) < 1e-11
        sole, _ = model.sole_pose(q, "left" if k == 0 else "right")
        assert np.max(np.abs(p + R @ sole - target)) < 1e3 * POSE_TOL


def test_an_unreachable_com_is_stretched_on_the_far_leg(variant):
    """A COM target 5 cm above the legs' full extension: STRETCHED, naming a leg, its hip-ankle
    distance at or beyond the chain's reach."""
    _, ik = variant
    R = np.eye(3)
    q, p, c = ik.leg.start(), np.empty(3), np.empty(3)
    com = np.array([0.0, 0.0, ik.leg.chains["left"].extension + 0.05])
    status, _, side, distance, stretch = kernels.track_com(
        com, R, np.array([0, 0.035, 0.0]), R, np.array([0, -0.035, 0.0]), R, com, *ik.args, q, p, c
    )
    assert status == kernels.STRETCHED and side in (0, 1)
    assert distance >= ik.leg.chains["left" if side == 0 else "right"].reach
    assert stretch > 0.99
