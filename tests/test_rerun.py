"""The rerun recording: valid (`rerun rrd verify`), holding the robot, its motion and the series."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.record.rerun import entity_rows, joint_quaternions, record_walk, verify
from hsrwalk.robot.rotations import rot_x, rot_y, rot_z
from hsrwalk.robot.urdf import joint_names
from hsrwalk.sim.rollout import rollout
from hsrwalk.spec.walk import load_walk

from .conftest import ROOT


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    spec = load_walk(
        ROOT / "experiments" / "walk.yaml", {"condition": "cpg-feedback", "gait.n_steps": 2}
    )
    result = rollout(spec)
    path = tmp_path_factory.mktemp("rrd") / "run.rrd"
    record_walk(result.trace, spec.robot, path, cpg=True, mg=5.5 * 9.81)
    return path, len(result.trace)


def test_recording_verifies(recording):
    """`rerun rrd verify` accepts the file."""
    path, _ = recording
    assert verify(path)


def test_recording_holds_robot_and_series(recording):
    """The URDF robot, the torso and 12 joint transforms, COM/ZMP points and every series, one row a sample."""
    path, n = recording
    rows = entity_rows(path)
    assert "/robot/hsrix" in rows
    assert rows["/transforms/base"] == n
    for j in joint_names():
        assert rows[f"/transforms/{j}"] == n + 1  # a rotation a sample, frames + translation static
    for ent in ("/world/com/planned", "/world/com/measured", "/world/zmp/planned"):
        assert rows[ent] >= n
    for ent in (
        "/grf/F_l",
        "/grf/F_r",
        "/grf/F_sum_minus_mg",
        "/phase",
        "/cpg/o1",
        "/cpg/o2",
        "/cpg/feed1",
    ):
        assert rows[ent] == n
    assert "/world/footprints" in rows
    assert rows["/world/support_polygon"] >= 2 * 2


def test_corrupt_recording_fails_verify(recording, tmp_path):
    """A truncated file does not verify (the check is not vacuous)."""
    path, _ = recording
    bad = tmp_path / "bad.rrd"
    bad.write_bytes(path.read_bytes()[: len(path.read_bytes()) // 3])
    assert not verify(bad)


def _matrix(q):
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


angles = st.floats(-3.0, 3.0)


@given(angles, angles, angles, st.sampled_from([(1, 0, 0), (0, 1, 0), (0, 0, 1)]), angles)
def test_joint_quaternions_are_urdf_rotations(roll, pitch, yaw, axis, q):
    """The recorded joint rotation is URDF's Rz(yaw) Ry(pitch) Rx(roll) R(axis, q), unit norm."""
    (quat,) = joint_quaternions((roll, pitch, yaw), axis, np.array([q]))
    turn = {(1, 0, 0): rot_x, (0, 1, 0): rot_y, (0, 0, 1): rot_z}[axis](q)
    expected = rot_z(yaw) @ rot_y(pitch) @ rot_x(roll) @ turn
    assert np.linalg.norm(quat) == pytest.approx(1.0, abs=1e-12)
    assert np.allclose(_matrix(quat), expected, atol=1e-12)
