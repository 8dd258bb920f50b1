"""Rerun recordings of walks. Every rerun call of hsrwalk lives in this module.

A recording holds the robot (the generated URDF through rerun's URDF support) animated from the
simulated joint angles and torso pose, planned and measured COM and ZMP, the footprints and the
support polygon, and time series of F_l, F_r, F_l + F_r - m g, the phase, and for the CPG
conditions o1, o2, the feedback signals (Fig. 14) and the planned z_com and z_foot. Columns are sent in
bulk (``send_columns``), never one call per sample. Time is the ``time`` timeline, in seconds.

Frames: ``/transforms/base`` places the torso link in ``tf#/world``; each ``/transforms/<joint>``
places the joint's child link in its parent link, a complete transform a sample; the URDF's
``/tf_static`` holds the one static definition of every link frame. :func:`viewer_blueprint` is the
stored viewer layout of ``nox -s viewer`` (tools/viewer_screenshots.py).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa

from hsrwalk.geometry import convex_hull, sole_corners
from hsrwalk.io import atomic_write
from hsrwalk.robot.urdf import generate_urdf, joint_names
from hsrwalk.sim.engines.terrain import HeightGrid
from hsrwalk.spec.robot import FootSpec, RobotSpec

os.environ.setdefault("RERUN_ANALYTICS", "0")

import rerun as rr
import rerun.blueprint as rrb
from rerun.urdf import UrdfJoint, UrdfTree

WORLD = "world"
WORLD_FRAME = "tf#/world"

SERIES = {
    "grf/F_l": "F_l",
    "grf/F_r": "F_r",
    "grf/F_sum_minus_mg": "grf_error",
    "zmp/x/measured": "zmp_x",
    "zmp/x/planned": "zmp_plan_x",
    "zmp/y/measured": "zmp_y",
    "zmp/y/planned": "zmp_plan_y",
    "com/z/planned": "z_com_plan",
    "foot/z_foot_planned": "z_foot_plan",
    "phase": "phase",
}
CPG_SERIES = {"cpg/o1": "o1", "cpg/o2": "o2", "cpg/feed1": "feed1", "cpg/feed2": "feed2"}
#: The DCM stabilizer's series, logged when the trace has them (a stabilized walk).
BALANCE_SERIES = {"zmp/x/desired": "zmp_des_x", "zmp/y/desired": "zmp_des_y",
                  "dcm/x/measured": "dcm_x", "dcm/x/reference": "dcm_ref_x",
                  "dcm/y/measured": "dcm_y", "dcm/y/reference": "dcm_ref_y",
                  "feet/height_difference": "sole_dz"}  # fmt: skip


def _rect(cx: float, cy: float, yaw: float, length: float, width: float) -> np.ndarray:
    """A closed sole outline (5 points) slightly above the ground."""
    xy = sole_corners(cx, cy, yaw, length, width)
    xy = np.vstack([xy, xy[:1]])
    return np.column_stack([xy, np.full(len(xy), 0.001)])


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product of (x, y, z, w) quaternions, broadcast over rows."""
    ax, ay, az, aw = np.moveaxis(a, -1, 0)
    bx, by, bz, bw = np.moveaxis(b, -1, 0)
    return np.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        axis=-1,
    )


def joint_quaternions(
    origin_rpy: tuple[float, float, float], axis: tuple[float, float, float], q: np.ndarray
) -> np.ndarray:
    """Child-in-parent rotation of a revolute URDF joint at angles ``q`` [rad]: (n, 4) as (x, y, z, w).

    URDF: R = R_origin(rpy) * R(axis, q), with R_origin = Rz(yaw) Ry(pitch) Rx(roll).
    """
    r, p, y = (np.array([0.5 * a]) for a in origin_rpy)
    zero = np.zeros(1)
    qx = np.stack([np.sin(r), zero, zero, np.cos(r)], axis=-1)
    qy = np.stack([zero, np.sin(p), zero, np.cos(p)], axis=-1)
    qz = np.stack([zero, zero, np.sin(y), np.cos(y)], axis=-1)
    origin = _quat_mul(_quat_mul(qz, qy), qx)
    u = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    half = 0.5 * np.asarray(q, dtype=float)[:, None]
    turn = np.concatenate([np.sin(half) * u, np.cos(half)], axis=1)
    return _quat_mul(origin, turn)


def axis_angle_column(axis: tuple[float, float, float], q: np.ndarray) -> pa.Array:
    """Rotations by angles ``q`` [rad] about one unit ``axis``, as rerun's RotationAxisAngle column.

    Built directly in Arrow: rerun's conversion of per-value objects costs more than the rest of the
    recording. The constant axis compresses to almost nothing, so a row costs little more than its
    angle (a quaternion column is four changing numbers a row).
    """
    dtype = rr.components.RotationAxisAngleBatch([]).as_arrow_array().type
    u = np.asarray(axis, dtype=np.float64) / np.linalg.norm(axis)
    flat = pa.array(np.tile(u.astype(np.float32), len(q)), pa.float32())
    axes = pa.FixedSizeListArray.from_arrays(flat, type=dtype.field(0).type)
    return pa.StructArray.from_arrays(
        [axes, pa.array(np.asarray(q, dtype=np.float32), pa.float32())], fields=list(dtype)
    )


def _send_joint(
    rec: rr.RecordingStream, entity: str, joint: UrdfJoint, idx: list, q: np.ndarray
) -> None:
    """A revolute joint's transform over time: one complete row a sample on ``entity``.

    rerun resolves each row of a ``Transform3D`` on its own (the archetype is reset by every row), so
    every row carries the child and parent frames (the joint's child and parent links) and the whole
    transform, translation [m] and rotation: a row without a child frame would move the entity's
    implicit frame instead of the link. The only static definition of the joint frame is the URDF's, which
    ``UrdfTree.log_urdf_to_recording`` writes to ``/tf_static``; this entity holds no static row, as
    two static definitions of one frame are an error in the viewer.

    A joint whose origin has no rotation turns by ``q`` about its axis (an axis-angle column, the
    smaller); any other by the quaternion R_origin(rpy) R(axis, q). A zero origin offset is left out:
    a row without a translation has none.
    """
    parent, child = joint.parent_link, joint.child_link  # the frame ids: the tree has no prefix
    n = len(q)
    origin = np.array(joint.origin_xyz, dtype=np.float64)
    xyz = np.broadcast_to(origin, (n, 3)) if np.any(origin) else None
    rpy = np.any(joint.origin_rpy)
    columns = rr.Transform3D.columns(
        translation=xyz,
        quaternion=joint_quaternions(joint.origin_rpy, joint.axis, q) if rpy else None,
        rotation_axis_angle=None if rpy else axis_angle_column(joint.axis, q),
        parent_frame=[parent] * n,
        child_frame=[child] * n,
    )
    rec.send_columns(entity, indexes=idx, columns=columns)


def record_walk(
    trace: pd.DataFrame,
    robot: RobotSpec,
    path: str | Path,
    *,
    name: str = "walk",
    cpg: bool = False,
    mg: float | None = None,
    terrain: HeightGrid | None = None,
    urdf: str | None = None,
) -> Path:
    """Write a rerun recording of one walk to ``path`` (atomically).

    Args:
        trace: A rollout trace (:data:`hsrwalk.sim.walk.rollout.TRACE_COLUMNS`).
        robot: The robot spec (its URDF is generated and embedded).
        path: Output ``.rrd`` file.
        name: Recording name shown in the viewer.
        cpg: Also record the CPG outputs and feedback signals.
        mg: Robot weight m g [N], drawn as a reference line on the GRF plot.
        terrain: The ground's heights, drawn as a mesh (None: flat ground, not drawn).
        urdf: The URDF text drawn (an imported robot's cleaned URDF); None: ``robot``'s generated.
    """
    path = Path(path)

    def write(tmp: Path) -> None:
        with tempfile.TemporaryDirectory(prefix="hsrwalk-rrd-") as d:
            urdf_file = Path(d) / f"{robot.name}.urdf"
            urdf_file.write_text(generate_urdf(robot) if urdf is None else urdf, encoding="utf-8")
            rec = rr.RecordingStream(application_id="hsrwalk", recording_id=name)
            rec.save(tmp)
            _log(rec, trace, robot, urdf_file, cpg, mg)
            if terrain is not None:
                _log_terrain(rec, terrain)
            rec.flush()
            rec.disconnect()

    return atomic_write(path, write)


Columns = dict[str, np.ndarray]


def _cols(c: Columns, *names: str) -> np.ndarray:
    """The named trace columns side by side, one row a sample."""
    return np.column_stack([c[name] for name in names])


def _log(
    rec: rr.RecordingStream,
    trace: pd.DataFrame,
    robot: RobotSpec,
    urdf: Path,
    cpg: bool,
    mg: float | None,
) -> None:
    """Log a walk into ``rec``: the robot, its motion, COM and ZMP, footprints, time series."""
    c = {name: trace[name].to_numpy() for name in trace.columns}  # pandas indexing is slow
    t = c["t"]
    idx = [rr.TimeColumn("time", duration=t)]
    rec.log(WORLD, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    tree = UrdfTree.from_file_path(urdf, entity_path_prefix="robot")
    tree.log_urdf_to_recording(rec)
    _log_motion(rec, c, idx, tree)
    _log_com_zmp(rec, c)
    _log_footprints(rec, c, robot.legs.foot)
    _log_support_polygon(rec, c, robot.legs.foot)
    _log_series(rec, c, idx, cpg, mg)
    if "push_x" in c:
        _log_pushes(rec, c)


#: Length of a push's arrow per newton of force [m/N].
ARROW_SCALE = 0.01
#: The most grid nodes per axis the terrain mesh keeps (the grid is subsampled beyond).
MESH_NODES = 200


def _log_pushes(rec: rr.RecordingStream, c: Columns) -> None:
    """Each push as an arrow on the torso (from its origin, along the force) while it acts,
    cleared on the first sample without it."""
    force = _cols(c, "push_x", "push_y", "push_z")
    base = _cols(c, "base_x", "base_y", "base_z")
    acting = np.any(force != 0.0, axis=1)
    for k in np.flatnonzero(acting | np.r_[False, acting[:-1]]):
        rec.set_time("time", duration=float(c["t"][k]))
        if acting[k]:
            arrow = rr.Arrows3D(origins=[base[k]], vectors=[ARROW_SCALE * force[k]],
                                colors=[[220, 40, 200]], radii=[0.003])  # fmt: skip
            rec.log(f"{WORLD}/push", arrow)
        else:
            rec.log(f"{WORLD}/push", rr.Clear(recursive=False))


def terrain_mesh(grid: HeightGrid) -> tuple[np.ndarray, np.ndarray]:
    """The grid's nodes (subsampled to at most :data:`MESH_NODES` per axis) as a triangle mesh:
    (vertices (n, 3) [m], triangles (m, 3) vertex indices), two triangles per cell."""
    nx, ny = grid.shape
    sx, sy = max(1, -(-nx // MESH_NODES)), max(1, -(-ny // MESH_NODES))
    i, j = np.arange(0, nx, sx), np.arange(0, ny, sy)
    X, Y = np.meshgrid(grid.x0 + grid.resolution * i, grid.y0 + grid.resolution * j, indexing="ij")
    verts = np.column_stack([X.ravel(), Y.ravel(), grid.heights[np.ix_(i, j)].ravel()])
    a = (np.arange(len(i) - 1)[:, None] * len(j) + np.arange(len(j) - 1)[None, :]).ravel()
    b, d = a + len(j), a + 1
    tris = np.concatenate([np.column_stack([a, b, d]), np.column_stack([b, b + 1, d])])
    return verts, tris


def _log_terrain(rec: rr.RecordingStream, grid: HeightGrid) -> None:
    """The terrain as a static grey mesh."""
    verts, tris = terrain_mesh(grid)
    rec.log(
        f"{WORLD}/terrain",
        rr.Mesh3D(vertex_positions=verts, triangle_indices=tris,
                  vertex_colors=[[170, 170, 160]] * len(verts)),
        static=True,
    )  # fmt: skip


def _log_motion(rec: rr.RecordingStream, c: Columns, idx: list, tree: UrdfTree) -> None:
    """Torso pose, then the 12 joints from the measured angles."""
    n = len(c["t"])
    rec.send_columns(
        "transforms/base",
        indexes=idx,
        columns=rr.Transform3D.columns(
            translation=_cols(c, "base_x", "base_y", "base_z"),
            quaternion=_cols(c, "base_qx", "base_qy", "base_qz", "base_qw"),
            parent_frame=[WORLD_FRAME] * n,
            child_frame=[tree.root_link().name] * n,
        ),
    )
    for jname in joint_names():
        joint = tree.get_joint_by_name(jname)
        assert joint is not None, jname
        _send_joint(rec, f"transforms/{jname}", joint, idx, c[f"q_{jname}"])


def _log_com_zmp(rec: rr.RecordingStream, c: Columns) -> None:
    """COM and ZMP, planned and measured, as moving points in the world (non-finite samples left
    out); under the DCM stabilizer its measured and reference DCM and its desired ZMP too."""
    t = c["t"]
    ground = np.zeros(len(t))
    points = {
        "com/planned": (_cols(c, "com_plan_x", "com_plan_y", "com_plan_z"), [40, 120, 255]),
        "com/measured": (_cols(c, "com_x", "com_y", "com_z"), [255, 140, 0]),
        "zmp/planned": (np.column_stack([c["zmp_plan_x"], c["zmp_plan_y"], ground]), [40, 200, 80]),
        "zmp/measured": (np.column_stack([c["zmp_x"], c["zmp_y"], ground]), [230, 30, 30]),
    }
    if "dcm_x" in c and np.isfinite(c["dcm_x"]).any():  # the stabilizer's, on the ground
        points["dcm/measured"] = (np.column_stack([c["dcm_x"], c["dcm_y"], ground]), [160, 40, 200])
        points["dcm/reference"] = (
            np.column_stack([c["dcm_ref_x"], c["dcm_ref_y"], ground]), [90, 160, 230]
        )  # fmt: skip
        points["zmp/desired"] = (np.column_stack([c["zmp_des_x"], c["zmp_des_y"], ground]),
                                 [250, 200, 0])  # fmt: skip
    for ent, (xyz, color) in points.items():
        ok = np.all(np.isfinite(xyz), axis=1)
        if not ok.any():
            continue
        rec.log(
            f"{WORLD}/{ent}", rr.Points3D.from_fields(colors=[color], radii=[0.004]), static=True
        )
        rec.send_columns(
            f"{WORLD}/{ent}",
            indexes=[rr.TimeColumn("time", duration=t[ok])],
            columns=rr.Points3D.columns(positions=xyz[ok]),
        )


def _log_footprints(rec: rr.RecordingStream, c: Columns, foot: FootSpec) -> None:
    """Every landing's sole outline, static (a foot is grounded where its z is 0)."""
    prints: list[np.ndarray] = []
    for side in ("l", "r"):
        poses = _cols(c, f"foot_{side}_x", f"foot_{side}_y", f"foot_{side}_z", f"foot_{side}_yaw")
        grounded = poses[np.abs(poses[:, 2]) < 1e-9]
        uniq = np.unique(np.round(grounded[:, [0, 1, 3]], 6), axis=0)
        prints.extend(_rect(x, y, yaw, foot.length, foot.width) for x, y, yaw in uniq)
    rec.log(
        f"{WORLD}/footprints",
        rr.LineStrips3D(prints, colors=[[150, 150, 150]], radii=[0.0008]),
        static=True,
    )


def _log_support_polygon(rec: rr.RecordingStream, c: Columns, foot: FootSpec) -> None:
    """The support polygon (convex hull of the grounded soles), one row per phase change."""
    t, support = c["t"], c["support"]
    changes = np.flatnonzero(np.diff(support, prepend=-1))
    strips, lengths = [], []
    for k in changes:
        sides = {0: ("l", "r"), 1: ("l",), 2: ("r",)}[int(support[k])]
        rects = [
            _rect(
                c[f"foot_{s}_x"][k],
                c[f"foot_{s}_y"][k],
                c[f"foot_{s}_yaw"][k],
                foot.length,
                foot.width,
            )
            for s in sides
        ]
        pts = np.vstack([r[:-1] for r in rects])
        hull = convex_hull(pts[:, :2])
        strip = np.column_stack([hull, np.full(len(hull), 0.002)])
        strips.append(np.vstack([strip, strip[:1]]))
        lengths.append(1)
    rec.log(
        f"{WORLD}/support_polygon",
        rr.LineStrips3D.from_fields(colors=[[60, 60, 220]], radii=[0.001]),
        static=True,
    )
    rec.send_columns(
        f"{WORLD}/support_polygon",
        indexes=[rr.TimeColumn("time", duration=t[changes])],
        columns=rr.LineStrips3D.columns(strips=strips).partition(lengths),
    )


def _log_series(
    rec: rr.RecordingStream, c: Columns, idx: list, cpg: bool, mg: float | None
) -> None:
    """The time series (:data:`SERIES`, with :data:`CPG_SERIES` for ``cpg`` and
    :data:`BALANCE_SERIES` for a stabilized walk) and the m g line [N]."""
    series = dict(SERIES)
    if cpg:
        series.update(CPG_SERIES)
    if "dcm_x" in c and np.isfinite(c["dcm_x"]).any():
        series.update(BALANCE_SERIES)
    for ent, col in series.items():
        rec.send_columns(ent, indexes=idx, columns=rr.Scalars.columns(scalars=c[col].astype(float)))
    if mg is not None:
        n = len(c["t"])
        rec.send_columns("grf/mg", indexes=idx, columns=rr.Scalars.columns(scalars=np.full(n, mg)))


def _eye(name: str, offset: tuple[float, float, float], target: np.ndarray) -> rrb.Spatial3DView:
    """A 3D view of the whole scene from the eye at ``target + offset`` [m], z up, collision boxes hidden."""
    return rrb.Spatial3DView(
        name=name,
        origin="/",
        eye_controls=rrb.EyeControls3D(
            position=(target + np.asarray(offset)).tolist(),
            look_target=target.tolist(),
            eye_up=[0.0, 0.0, 1.0],
        ),
        overrides={"robot/hsrix/collision_geometries": rrb.EntityBehavior(visible=False)},
    )


def viewer_blueprint(look_at: tuple[float, float, float] = (0.14, 0.0, 0.2)) -> rrb.Blueprint:
    """The stored viewer layout: the walk from the side and obliquely, beside the GRFs and ZMP.

    Args:
        look_at: The point both 3D views look at [m], e.g. the middle of the walk at mid height.

    Returns:
        A blueprint for recordings of application ``hsrwalk`` (save it with ``.save``).
    """
    target = np.asarray(look_at, dtype=float)
    # The side eye sits 5 mm above the ground, so that the ground is a line and a lifted foot shows
    side = _eye("side", (0.0, -0.7, 0.005 - target[2]), target)
    oblique = _eye("oblique", (0.45, -0.5, 0.3), target)
    plots = rrb.Vertical(
        rrb.TimeSeriesView(name="GRF [N]", origin="/grf"),
        rrb.TimeSeriesView(name="ZMP x [m]", origin="/zmp/x"),
        rrb.TimeSeriesView(name="ZMP y [m]", origin="/zmp/y"),
    )
    return rrb.Blueprint(
        rrb.Horizontal(side, oblique, plots, column_shares=[2, 2, 1.4]),
        rrb.TimePanel(state="collapsed", timeline="time", play_state="paused"),
        collapse_panels=True,
    )


def rerun_cli() -> str:
    """Path of the ``rerun`` executable installed with rerun-sdk."""
    import shutil
    import sys

    beside = Path(sys.executable).parent / "rerun"
    if beside.exists():
        return str(beside)
    found = shutil.which("rerun")
    if found is None:
        from hsrwalk.errors import MissingToolError

        raise MissingToolError("the rerun executable (from rerun-sdk) is not on PATH")
    return found


def verify(path: str | Path) -> bool:
    """Whether ``rerun rrd verify`` accepts the recording."""
    import subprocess

    env = {**os.environ, "RERUN_ANALYTICS": "0"}
    proc = subprocess.run(
        [rerun_cli(), "rrd", "verify", str(path)], capture_output=True, text=True, env=env
    )
    return proc.returncode == 0


def entity_rows(path: str | Path) -> dict[str, int]:
    """Rows per entity path in a recording (from ``rerun rrd print``)."""
    import re
    import subprocess

    env = {**os.environ, "RERUN_ANALYTICS": "0"}
    out = subprocess.run(
        [rerun_cli(), "rrd", "print", str(path)],
        capture_output=True,
        text=True,
        env=env,
        check=True,
    ).stdout
    rows: dict[str, int] = {}
    for m in re.finditer(r"with (\d+) rows \([^)]*\) - (\S+) - data columns", out):
        rows[m.group(2)] = rows.get(m.group(2), 0) + int(m.group(1))
    return rows


__all__ = ["entity_rows", "record_walk", "verify", "viewer_blueprint"]
