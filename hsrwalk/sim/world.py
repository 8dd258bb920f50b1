"""The engine that a sim spec names: the one place above both engines that knows them all."""

from __future__ import annotations

from hsrwalk.robot.model import RobotModel
from hsrwalk.sim.engine import Engine
from hsrwalk.sim.terrain import HeightGrid
from hsrwalk.spec.robot import RobotSpec
from hsrwalk.spec.sim import SimSpec


def make_world(
    robot: RobotSpec,
    sim: SimSpec,
    model: RobotModel | None = None,
    terrain: HeightGrid | None = None,
) -> Engine:
    """The engine that ``sim.engine`` names (``pybullet`` or ``mujoco``), holding ``robot`` on
    ``terrain`` (None: the flat plane)."""
    if sim.engine == "mujoco":
        from hsrwalk.sim.mujoco_engine import MujocoEngine

        return MujocoEngine(robot, sim, model, terrain=terrain)
    from hsrwalk.sim.pybullet_engine import PybulletEngine

    return PybulletEngine(robot, sim, model, terrain=terrain)
