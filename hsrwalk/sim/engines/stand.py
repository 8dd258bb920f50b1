"""Standing check: the robot held in its nominal posture, with its GRF and ZMP watched."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hsrwalk.robot.model import RobotModel
from hsrwalk.sim.engines.world import make_world
from hsrwalk.spec.robot import RobotSpec
from hsrwalk.spec.sim import SimSpec


@dataclass(frozen=True)
class StandReport:
    """Outcome of standing still.

    Attributes:
        duration: Simulated time [s].
        settle: Samples before this time are not scored [s].
        max_grf_error: max |F_l + F_r - m g| after the settle [N].
        zmp_inside: Whether the ZMP stayed inside the feet's bounding support rectangle after the settle.
        drift: Torso horizontal displacement over the run [m].
        outcome: ``None``, ``"fall"`` or ``"blowup"``.
        grf_error: Per-sample F_l + F_r - m g [N].
        zmp: Per-sample ZMP (x, y) [m].
    """

    duration: float
    settle: float
    max_grf_error: float
    zmp_inside: bool
    drift: float
    outcome: str | None
    grf_error: np.ndarray
    zmp: np.ndarray


def stand(
    robot: RobotSpec,
    sim: SimSpec,
    duration: float = 10.0,
    settle: float = 1.0,
    model: RobotModel | None = None,
) -> StandReport:
    """Hold the nominal posture for ``duration`` seconds and report the GRF error and ZMP.

    Args:
        robot: Robot spec.
        sim: Simulation spec.
        duration: Simulated standing time [s].
        settle: Initial time not scored [s].
        model: The robot's model (default: built from ``robot``; an imported robot's:
            :func:`hsrwalk.robot.importing.equivalent.engine_inputs`).
    """
    with make_world(robot, sim, model) as world:
        mg = world.mass * sim.gravity
        n = round(duration / sim.control_period)
        skip = round(settle / sim.control_period)
        err = np.zeros(n)
        zmps = np.zeros((n, 2))
        start = world.sense().base_pos
        outcome = None
        half_l = robot.legs.foot.length / 2 + 1e-9
        half_w = robot.legs.foot.width / 2 + 1e-9
        x_lo, x_hi = (
            robot.legs.foot.ankle_x_offset - half_l,
            robot.legs.foot.ankle_x_offset + half_l,
        )
        y_hi = robot.foot_spacing / 2 + half_w
        inside = True
        s = world.sense()
        for k in range(n):
            world.step(world.nominal.q)
            s = world.sense()
            err[k] = s.left.force + s.right.force - mg
            zmps[k] = s.zmp[:2]
            outcome = world.outcome(s)
            if outcome is not None:
                err, zmps = err[: k + 1], zmps[: k + 1]
                inside = False
                break
            if k >= skip:
                x, y = zmps[k]
                inside = inside and bool(x_lo <= x <= x_hi and -y_hi <= y <= y_hi)
        drift = float(np.linalg.norm((s.base_pos - start)[:2]))
    scored = np.abs(err[skip:]) if len(err) > skip else np.abs(err)
    return StandReport(duration, settle, float(np.max(scored)), inside, drift, outcome, err, zmps)
