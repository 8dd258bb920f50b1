"""Closed-form leg IK: FK(IK(x)) = x, agreement with damped least squares, the singularity boundary."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.errors import WorkspaceBoundaryError
from hsrwalk.robot.kinematics.ik import ComTrackingIK, LegIK
from hsrwalk.robot.kinematics.rotations import rot_x, rot_y, rot_z
from hsrwalk.robot.model import RobotModel


@pytest.fixture(scope="module")
def model(robot_spec):
    return RobotModel(robot_spec)


def _fk(model, side, q6, p_torso, R_torso):
    q = np.zeros(12)
    k = 0 if side == "left" else 6
    q[k : k + 6] = q6
    p, R = model.sole_pose(q, side)
    return p_torso + R_torso @ p, R_torso @ R


targets = st.tuples(
    st.sampled_from(["left", "right"]),
    st.floats(-0.06, 0.06),  # sole x [m]
    st.floats(-0.03, 0.03),  # sole y offset from the hip [m]
    st.floats(0.15, 0.19),  # torso height above the sole [m]
    st.floats(-0.4, 0.4),  # sole yaw [rad]
    st.floats(-0.15, 0.15),  # sole roll [rad]
    st.floats(-0.15, 0.15),  # sole pitch [rad]
    st.floats(-0.3, 0.3),  # torso yaw [rad]
)


@given(targets)
def test_fk_of_ik_is_identity(robot_spec, model, t):
    """For reachable targets, the pinocchio FK of the closed-form IK gives the target to 1e-9."""
    side, x, dy, h, yaw, roll, pitch, tyaw = t
    ik = LegIK(robot_spec)
    sign = 1.0 if side == "left" else -1.0
    p_torso = np.array([0.0, 0.0, h + robot_spec.legs.ankle_height])
    R_torso = rot_z(tyaw)
    hip = p_torso + R_torso @ ik.hip_offset(side)
    p_sole = np.array([hip[0] + x, hip[1] + sign * dy, 0.0])
    R_sole = rot_z(yaw) @ rot_x(roll) @ rot_y(pitch)
    try:
        sol = ik.solve(side, p_torso, R_torso, p_sole, R_sole)
    except WorkspaceBoundaryError:
        return
    p, R = _fk(model, side, sol.q, p_torso, R_torso)
    assert np.max(np.abs(p - p_sole)) < 1e-9
    assert np.max(np.abs(R - R_sole)) < 1e-9


def test_agrees_with_damped_least_squares(robot_spec, model):
    """A DLS solution from pinocchio's Jacobians, started nearby, converges to the closed form."""
    ik = LegIK(robot_spec)
    p_torso, R_torso = np.array([0.0, 0.0, 0.21]), np.eye(3)
    p_sole, R_sole = np.array([0.03, 0.045, 0.01]), rot_z(0.2) @ rot_x(0.05)
    closed = ik.solve("left", p_torso, R_torso, p_sole, R_sole).q
    q = np.zeros(12)
    q[:6] = closed + np.array([0.05, -0.04, 0.06, -0.08, 0.05, 0.03])
    for _ in range(100):
        p, R = _fk(model, "left", q[:6], p_torso, R_torso)
        err_p = p_sole - p
        Re = R_sole @ R.T
        angle = np.array([Re[2, 1] - Re[1, 2], Re[0, 2] - Re[2, 0], Re[1, 0] - Re[0, 1]]) / 2
        e = np.concatenate([err_p, angle])
        J = model.sole_jacobian(q, "left")[:, :6]
        lam = 1e-6
        q[:6] += J.T @ np.linalg.solve(J @ J.T + lam * np.eye(6), e)
    assert np.max(np.abs(q[:6] - closed)) < 1e-8


def test_singularity_raised_exactly_at_the_boundary(robot_spec):
    """The error is raised at hip-ankle distance = thigh + shank - margin, and not 1 um before."""
    ik = LegIK(robot_spec)
    limit = robot_spec.legs.thigh_length + robot_spec.legs.shank_length - robot_spec.knee_margin
    hip = ik.hip_offset("left")
    ankle_h = robot_spec.legs.ankle_height

    def at(distance: float):
        p_torso = np.array([0.0, 0.0, ankle_h + distance])
        p_sole = np.array([0.0, hip[1], 0.0])
        return ik.solve("left", p_torso, np.eye(3), p_sole, np.eye(3))

    sol = at(limit - 1e-6)
    assert sol.stretch == pytest.approx((limit - 1e-6) / 0.2)
    with pytest.raises(WorkspaceBoundaryError) as info:
        at(limit)
    assert str(info.value) == (
        "left leg: target at the workspace boundary (knee-stretch singularity): "
        "hip-ankle distance 0.198000 m >= limit 0.198000 m"
    )


@given(st.floats(-0.02, 0.02), st.floats(-0.02, 0.02), st.floats(0.225, 0.245))
def test_com_tracking_reaches_target(robot_spec, model, x, y, z):
    """The whole-body COM (pinocchio) lands on the target to 1e-7 m."""
    ik = ComTrackingIK(robot_spec, model)
    feet = {
        "left": (np.array([0.02, 0.035, 0.0]), np.eye(3)),
        "right": (np.array([-0.02, -0.035, 0.0]), np.eye(3)),
    }
    com = np.array([x, y, z])
    sol = ik.solve(com, np.eye(3), feet)
    assert np.max(np.abs(sol.com - com)) < 1e-7
    p_torso, R = sol.p_torso, np.eye(3)
    com_check = p_torso + R @ model.com_local(sol.q)
    assert np.max(np.abs(com_check - com)) < 1e-7


def test_target_at_the_hip_is_a_fold_limit_error(robot_spec):
    """An ankle target 0.2 um below the hip is closer than equal thigh and shank can fold
    (|thigh - shank| + 1 um): a FoldLimitError, not the singularity, naming the leg."""
    from hsrwalk.errors import FoldLimitError

    ik = LegIK(robot_spec)
    hip = ik.hip_offset("right")
    ankle_h = robot_spec.legs.ankle_height
    p_torso = np.array([0.0, 0.0, ankle_h + 2e-7])
    with pytest.raises(FoldLimitError) as info:
        ik.solve("right", p_torso, np.eye(3), np.array([0.0, hip[1], 0.0]), np.eye(3))
    assert str(info.value) == "right leg: target too close to the hip (0.000000 m)"
