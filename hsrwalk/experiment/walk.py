"""One walk as a run: `hsrwalk simulate` without the command line."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hsrwalk.errors import HsrwalkError, SpecError
from hsrwalk.io import atomic_write_json
from hsrwalk.record.rerun import record_walk
from hsrwalk.record.trace import write_trace
from hsrwalk.robot.inputs import robot_inputs
from hsrwalk.robot.kinematics.ik import ComTrackingIK
from hsrwalk.robot.sides import Side
from hsrwalk.sim.walk.footholds import walk_terrain
from hsrwalk.sim.walk.rollout import Rollout, rollout
from hsrwalk.sim.walk.setup import command_of
from hsrwalk.spec.disturbance import check_disturbances
from hsrwalk.spec.robot import RobotSpec
from hsrwalk.spec.walk import WalkSpec

from .runs import init_run_dir


def check_reachable(spec: WalkSpec) -> None:
    """Refuse a step the legs cannot reach even standing still in the double-support stance.

    The stance has the rear foot at x = 0, the front foot at x = S, the feet L apart, and the COM
    midway at the lowest height the condition plans in double support (Zc for constant height;
    Zc - 2 A_com for the CPG's 'dip' reading, Zc - A_com for 'centred'). A step that fails here is a
    bad spec; one that passes may still meet the singularity while walking, which is a scored outcome.

    Raises:
        SpecError: Naming ``gait.command.step_length``.
    """
    cmd = command_of(spec)
    robot, model = robot_inputs(spec.robot)
    check_slope_of(spec)
    z = robot.nominal.com_height
    if spec.condition not in ("constant", "cpg-foot") and spec.cpg is not None:
        z -= spec.cpg.a_com * (2.0 if spec.cpg.com_reading == "dip" else 1.0)
    ik = ComTrackingIK(robot, model)
    half = cmd.lateral_step / 2
    feet: dict[Side, tuple[np.ndarray, np.ndarray]] = {
        "left": (np.array([0.0, half, 0.0]), np.eye(3)),
        "right": (np.array([cmd.step_length, -half, 0.0]), np.eye(3)),
    }
    try:
        ik.solve(np.array([cmd.step_length / 2, 0.0, z]), np.eye(3), feet)
    except HsrwalkError as exc:
        raise SpecError(
            f"gait.command.step_length: the legs cannot reach a {100 * cmd.step_length:g} cm step "
            f"with the COM at {100 * z:g} cm ({exc}), got {cmd.step_length}"
        ) from None


def check_slope_of(spec: WalkSpec) -> None:
    """Refuse a slope an imported robot cannot stand on (a parametric one's is refused by the spec:
    :func:`~hsrwalk.spec.disturbance.check_disturbances`).

    Raises:
        SpecError: Naming ``disturbances.terrain.angle_deg``.
    """
    if isinstance(spec.robot, RobotSpec):
        return
    try:
        check_disturbances(spec.disturbances, robot_inputs(spec.robot)[0], spec.sim, spec.gait)
    except ValueError as exc:
        raise SpecError(str(exc)) from None


def run_walk(spec: WalkSpec, out: Path, record: bool = True) -> Rollout:
    """Walk once and write the run directory.

    Writes ``metrics.json``, ``trace.parquet``, ``run.rrd`` (unless ``record`` is False),
    ``spec.resolved.yaml`` and ``provenance.json`` into ``out``.
    """
    check_reachable(spec)
    init_run_dir(out, spec, spec.seed)
    result = rollout(spec)
    metrics = result.metrics.to_dict()
    metrics["events"] = [
        {"time_s": e.time, "status": e.status, "fraction": e.fraction, "reason": e.reason,
         "requested_step_length_m": e.requested.step_length, "applied_step_length_m": e.applied.step_length}
        for e in result.events
    ]  # fmt: skip
    assert result.trace is not None
    write_trace(result.trace, out / "trace.parquet")
    if record:
        robot, model = robot_inputs(spec.robot)
        record_walk(
            result.trace,
            robot,
            out / "run.rrd",
            urdf=model.urdf,
            name=out.name,
            cpg=spec.condition != "constant",
            mg=robot.mass * spec.sim.gravity,
            terrain=walk_terrain(spec),
        )
    atomic_write_json(out / "metrics.json", metrics)
    return result
