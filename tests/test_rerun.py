"""The rerun recording: valid (`rerun rrd verify`), holding the robot, its motion and the series.

The read-back test goes further than parsing: it files every logged transform row by child frame as
the viewer does, composes the chain from the world through the torso to each sole, and compares the
drawn soles and knees with the measured state.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from rerun.chunk import RrdReader

from hsrwalk.record.rerun import entity_rows, joint_quaternions, record_walk, verify
from hsrwalk.robot.kinematics.rotations import rot_x, rot_y, rot_z
from hsrwalk.robot.model import RobotModel
from hsrwalk.robot.urdf import joint_names
from hsrwalk.sim.walk.rollout import rollout
from hsrwalk.sim.walk.tracing import BALANCE_TRACE
from hsrwalk.spec.balance import BalanceSpec
from hsrwalk.spec.walk import load_walk

from .conftest import ROOT


@pytest.fixture(scope="module")
def walk():
    spec = load_walk(
        ROOT / "experiments" / "walk.yaml", {"condition": "cpg-feedback", "gait.n_steps": 2}
    )
    return spec, rollout(spec).trace


@pytest.fixture(scope="module")
def recording(tmp_path_factory, walk):
    spec, trace = walk
    path = tmp_path_factory.mktemp("rrd") / "run.rrd"
    record_walk(trace, spec.robot, path, cpg=True, mg=5.5 * 9.81)
    return path, len(trace)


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
        assert rows[f"/transforms/{j}"] == n  # one complete transform a sample, nothing static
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


def _parent_path(entity: str) -> str:
    return entity.rsplit("/", 1)[0] or "/"


def _first(column: list, i: int):
    """Row ``i`` of a list column: its first value, or None where the row has none."""
    value = column[i] if column else None
    return value[0] if value else None


def _rotation(quat, axis_angle) -> np.ndarray:
    """The rotation matrix of a row: its quaternion (x, y, z, w) or its axis-angle, else identity."""
    if quat is not None:
        return _matrix(quat)
    if axis_angle is not None:
        u = np.array(axis_angle["axis"]) / np.linalg.norm(axis_angle["axis"])
        a = axis_angle["angle"]
        K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
        return np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K  # Rodrigues
    return np.eye(3)


def _transform_rows(path):
    """Every Transform3D row of the file, filed by child frame as the viewer's transform cache does.

    A row's child frame is the one on that row, or the entity's implicit frame ``tf#<entity>``
    where the row has none; a row is a whole transform (fields it leaves out are identity).

    Returns:
        {child frame: [(entity, time [ns] or None if static, parent frame, xyz [m], R)]}.
    """
    frames: dict[str, list] = {}
    for chunk in RrdReader(path).stream():
        rb = chunk.to_record_batch()
        field = {
            n.split(":")[1]: rb.column(n).to_pylist()
            for n in rb.schema.names
            if n.startswith("Transform3D:")
        }
        if not field:
            continue
        ent = chunk.entity_path
        times = rb.column("time").cast("int64").to_pylist() if "time" in rb.schema.names else None
        for i in range(chunk.num_rows):
            child = _first(field.get("child_frame"), i) or f"tf#{ent}"
            parent = _first(field.get("parent_frame"), i) or f"tf#{_parent_path(ent)}"
            xyz = _first(field.get("translation"), i) or (0.0, 0.0, 0.0)
            quat = _first(field.get("quaternion"), i)
            rot = _rotation(quat, _first(field.get("rotation_axis_angle"), i))
            row = (ent, None if chunk.is_static else times[i], parent, np.array(xyz), rot)
            frames.setdefault(child, []).append(row)
    return frames


def _world_pose(frames, frame: str, t_ns: int):
    """Pose (R, p [m]) of ``frame`` in ``tf#/world`` at ``t_ns``: latest row at or before it, else static."""
    R, p = np.eye(3), np.zeros(3)
    while frame != "tf#/world":
        rows = frames[frame]
        temporal = [r for r in rows if r[1] is not None and r[1] <= t_ns]
        _, _, parent, xyz, Rj = (
            max(temporal, key=lambda r: r[1]) if temporal else next(r for r in rows if r[1] is None)
        )
        R, p = Rj @ R, Rj @ p + xyz
        frame = parent
    return R, p


def _sole_offsets(path) -> dict[str, np.ndarray]:
    """Centre of the bottom face of each drawn foot box, in its foot link's frame [m]."""
    seen: dict[str, dict] = {}
    for chunk in RrdReader(path).stream():
        ent = chunk.entity_path
        if ent.startswith("/robot/hsrix/visual_geometries/") and ent.endswith("foot/visual_0"):
            rb = chunk.to_record_batch()
            seen.setdefault(ent, {}).update(
                {n: rb.column(n).to_pylist()[0] for n in rb.schema.names}
            )
    out = {}
    for got in seen.values():
        ((frame,), (center,), (half,)) = (
            got[k]
            for k in ("CoordinateFrame:frame", "InstancePoses3D:translations", "Boxes3D:half_sizes")
        )
        out[frame] = np.array(center) - np.array([0.0, 0.0, half[2]])
    return out


def test_each_frame_defined_once(recording):
    """The viewer's rule: a child frame has at most one static and one time-varying defining entity.

    Otherwise the viewer logs "Two entities define the same child frame" and keeps the first.
    """
    path, _ = recording
    frames = _transform_rows(path)
    for child in ("torso", *(f"{s}_{link}" for s in "lr" for link in ("thigh", "shank", "foot"))):
        assert any(r[1] is not None for r in frames[child]), f"{child} never moves"
    for child, rows in frames.items():
        for static in (True, False):
            ents = {r[0] for r in rows if (r[1] is None) == static}
            assert len(ents) <= 1, f"{child} defined on {sorted(ents)}"


def test_recording_draws_the_measured_posture(recording, walk):
    """Read back through rerun, the chain torso -> sole lands on the measured soles; knees as measured.

    The reference is the measured state: the trace's torso pose and joint angles through pinocchio's
    forward kinematics (the trace's foot_* columns are the planned feet, not the measured ones).
    """
    path, n = recording
    spec, trace = walk
    frames = _transform_rows(path)
    soles = _sole_offsets(path)
    model = RobotModel(spec.robot)
    names = joint_names()
    knees = []
    for k in np.linspace(0, n - 1, 7).astype(int):
        row = trace.iloc[k]
        t_ns = round(row["t"] * 1e9) + 1000  # 1 us after the sample: the rows are 5 ms apart
        q = row[[f"q_{j}" for j in names]].to_numpy(float)
        R_base = _matrix(row[["base_qx", "base_qy", "base_qz", "base_qw"]].to_numpy(float))
        p_base = row[["base_x", "base_y", "base_z"]].to_numpy(float)
        for leg, side in (("left", "l"), ("right", "r")):
            R_foot, p_foot = _world_pose(frames, f"{side}_foot", t_ns)
            drawn = p_foot + R_foot @ soles[f"{side}_foot"]
            measured = p_base + R_base @ model.sole_pose(q, leg)[0]
            assert np.allclose(drawn, measured, atol=1e-3), (k, side, drawn, measured)
            R_thigh, _ = _world_pose(frames, f"{side}_thigh", t_ns)
            R_shank, _ = _world_pose(frames, f"{side}_shank", t_ns)
            R_knee = R_thigh.T @ R_shank
            knees.append(np.arctan2(R_knee[0, 2], R_knee[0, 0]))
            assert knees[-1] == pytest.approx(row[f"q_{side}_knee"], abs=1e-4), (k, side)
    # Bent knees: the check is not one of straight legs against straight legs
    assert min(knees) > 0.1


def test_a_stabilized_walk_records_its_dcm_and_desired_zmp(tmp_path, walk):
    """Under the DCM stabilizer the trace holds the measured and reference DCM, the desired ZMP,
    the estimated COM and the COM shift on every sample (the reference DCM is the plan's
    c + ċ / ω, so it is finite wherever the plan is), and the recording draws them and their
    series; an open-loop walk's trace has them NaN and its recording leaves them out."""
    spec, plain = walk
    stabilized = spec.model_copy(update={"balance": BalanceSpec(kind="dcm")})
    trace = rollout(stabilized).trace
    assert trace is not None and plain is not None
    assert np.isfinite(trace[list(BALANCE_TRACE)].to_numpy()[1:]).all()
    assert plain[list(BALANCE_TRACE)].isna().all().all()
    path = tmp_path / "run.rrd"
    record_walk(trace, spec.robot, path, cpg=True, mg=5.5 * 9.81)
    rows = entity_rows(path)
    for ent in ("/world/dcm/measured", "/world/dcm/reference", "/world/zmp/desired"):
        assert rows[ent] >= len(trace) - 1
    assert rows["/zmp/x/desired"] == rows["/dcm/y/reference"] == len(trace)
    plain_path = tmp_path / "plain.rrd"
    record_walk(plain, spec.robot, plain_path, cpg=True, mg=5.5 * 9.81)
    assert "/world/dcm/measured" not in entity_rows(plain_path)
