"""The engine that a sim spec names: the one place above both engines that knows them all."""

from __future__ import annotations

from hsrwalk.robot.inputs import robot_inputs
from hsrwalk.robot.model import RobotModel
from hsrwalk.sim.engines.engine import Engine
from hsrwalk.sim.engines.terrain import HeightGrid
from hsrwalk.spec.imported import ImportedRobotSpec
from hsrwalk.spec.robot import RobotSpec
from hsrwalk.spec.sim import SimSpec


def make_world(
    robot: RobotSpec | ImportedRobotSpec,
    sim: SimSpec,
    model: RobotModel | None = None,
    terrain: HeightGrid | None = None,
) -> Engine:
    """The engine that ``sim.engine`` names (``pybullet`` or ``mujoco``), holding ``robot`` on
    ``terrain`` (None: the flat plane). An imported ``robot`` (or any, without ``model``) is
    simulated by its :func:`~hsrwalk.robot.inputs.robot_inputs`; a parametric one with ``model``
    by that model."""
    if model is None or not isinstance(robot, RobotSpec):
        robot, model = robot_inputs(robot)
    if sim.engine == "mujoco":
        from hsrwalk.sim.engines.mujoco_engine import MujocoEngine

        return MujocoEngine(robot, sim, model, terrain=terrain)
    from hsrwalk.sim.engines.pybullet_engine import PybulletEngine

    return PybulletEngine(robot, sim, model, terrain=terrain)
