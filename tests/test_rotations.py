"""Rotation matrices: orthonormal, and Bullet's quaternion arithmetic reproduced bit for bit."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.robot.kinematics.rotations import bullet_quat_matrix, quat_matrix, rot_x, rot_y, rot_z
from hsrwalk.sim.engines.quiet import quiet_stdout

with quiet_stdout():
    import pybullet

quats = st.tuples(*(st.floats(-1.0, 1.0) for _ in range(4))).filter(
    lambda q: sum(v * v for v in q) > 1e-6
)


@given(quats)
def test_bullet_quat_matrix_is_pybullets(q):
    """The matrix equals pybullet.getMatrixFromQuaternion exactly, unit quaternion or not."""
    assert bullet_quat_matrix(q) == list(pybullet.getMatrixFromQuaternion(list(q)))


@given(quats)
def test_quat_matrix_is_a_rotation(q):
    """A normalised quaternion's matrix is orthonormal with determinant 1, and matches Bullet's."""
    u = np.array(q) / np.linalg.norm(q)
    R = quat_matrix(u)
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert abs(np.linalg.det(R) - 1.0) < 1e-12
    assert np.allclose(R.ravel(), bullet_quat_matrix(u), atol=1e-15)


@given(st.floats(-np.pi, np.pi))
def test_elementary_rotations_compose_to_quaternions(a):
    """rot_x, rot_y and rot_z equal the matrices of the half-angle quaternions about each axis."""
    c, s = np.cos(a / 2), np.sin(a / 2)
    for R, q in ((rot_x(a), (s, 0, 0, c)), (rot_y(a), (0, s, 0, c)), (rot_z(a), (0, 0, s, c))):
        assert np.allclose(R, quat_matrix(q), atol=1e-15)
