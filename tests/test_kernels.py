"""The compiled kinematics kernels against pinocchio and against their own contracts."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.robot.kinematics import kernels
from hsrwalk.robot.kinematics.ik import ComTrackingIK
from hsrwalk.robot.kinematics.rotations import rot_z
from hsrwalk.robot.model import RobotModel


@pytest.fixture(scope="module")
def model(robot_spec):
    return RobotModel(robot_spec)


@given(st.lists(st.floats(-1.5, 1.5), min_size=12, max_size=12))
def test_chain_com_equals_pinocchio(model, q):
    """chain_com over the model's tree equals pinocchio's centerOfMass to 1e-15 m for any posture."""
    q = np.array(q)
    out = np.empty(3)
    kernels.chain_com(q, *model.chain(), np.empty((13, 3, 3)), np.empty((13, 3)), out)
    assert np.max(np.abs(out - model.com_local(q))) < 1e-15


def test_chain_is_the_urdf_tree(model, robot_spec):
    """The chain has the URDF's 12 joints, a torso root, and the robot's total mass."""
    parent, axis, axis_vec, place_R, place_p, mass, lever = model.chain()
    assert parent.shape == (12,) and axis.shape == (12,) and place_R.shape == (12, 3, 3)
    assert axis_vec.shape == (12, 3) and np.array_equal(axis_vec, np.eye(3)[axis])
    assert place_p.shape == (12, 3) and mass.shape == (13,) and lever.shape == (13, 3)
    assert list(parent[:6]) == [0, 1, 2, 3, 4, 5] and list(parent[6:]) == [0, 7, 8, 9, 10, 11]
    assert list(axis[:6]) == [2, 0, 1, 1, 1, 0]  # hip yaw z, roll x, pitch y, knee y, ankle y, x
    assert mass.sum() == pytest.approx(robot_spec.mass, abs=1e-12)


@given(
    st.floats(-0.03, 0.03),  # COM x [m]
    st.floats(-0.03, 0.03),  # COM y [m]
    st.floats(0.17, 0.215),  # COM z [m]
    st.floats(-0.4, 0.4),  # walking yaw [rad]
)
def test_track_com_reaches_the_target(model, robot_spec, x, y, z, yaw):
    """The COM of the returned posture (pinocchio) is on the target within the solver tolerance."""
    ik = ComTrackingIK(robot_spec, model)
    R = rot_z(yaw)
    half = robot_spec.foot_spacing / 2
    feet = {"left": (R @ [0.0, half, 0.0], R), "right": (R @ [0.0, -half, 0.0], R)}
    com = np.array([x, y, z])
    sol = ik.solve(com, R, feet)
    reached = sol.p_torso + R @ model.com_local(sol.q)
    assert np.max(np.abs(reached - com)) < ik.tol
    assert np.max(np.abs(sol.com - reached)) < 1e-15
    assert 1 <= sol.iterations <= ik.max_iter


def test_leg_status_codes(robot_spec):
    """leg_ik reports STRETCHED at the knee limit and FOLDED closer than |thigh - shank|."""
    from hsrwalk.robot.kinematics.ik import LegIK

    leg = LegIK(robot_spec)
    eye = np.eye(3)
    q = np.empty(6)
    hip = np.array([0.0, leg.half_spacing, 0.0])
    ankle_up = leg.ankle_height
    for drop, expected in (
        (leg.limit + 1e-9, kernels.STRETCHED),
        (leg.limit - 1e-6, kernels.OK),
        (leg.min_distance / 2, kernels.FOLDED),
    ):
        sole = hip - np.array([0.0, 0.0, drop + ankle_up])
        status, distance = kernels.leg_ik(1.0, np.zeros(3), eye, sole, eye, leg.params, q)
        assert status == expected
        assert distance == pytest.approx(drop, abs=1e-12)
