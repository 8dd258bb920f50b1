"""The robot a walk simulates, from a robot spec of either kind: the one door of the walk code.

The engines, the IK, the pattern and the scoring read a parametric
:class:`~hsrwalk.spec.robot.RobotSpec` and a :class:`~hsrwalk.robot.model.RobotModel`.
A parametric spec is both's source as it stands (a fresh model each call, as before). An imported
spec (:class:`~hsrwalk.spec.imported.ImportedRobotSpec`) is read, reduced and turned into its
equivalent spec and cleaned model (:func:`hsrwalk.robot.importing.equivalent.engine_inputs`) once per process
and spec: the import parses the file with pinocchio, so every later call returns the cached pair.
"""

from __future__ import annotations

from hsrwalk.robot.model import RobotModel
from hsrwalk.spec.imported import ImportedRobotSpec
from hsrwalk.spec.robot import RobotSpec

#: Imported robots resolved in this process, by their spec's JSON.
_IMPORTED: dict[str, tuple[RobotSpec, RobotModel]] = {}


def robot_inputs(robot: RobotSpec | ImportedRobotSpec) -> tuple[RobotSpec, RobotModel]:
    """The parametric spec and the model the engines simulate ``robot`` by.

    Raises:
        RobotImportError: An imported robot's file cannot be read, reduced or stood
            (:func:`hsrwalk.robot.importing.imported.import_robot`).
    """
    if isinstance(robot, RobotSpec):
        return robot, RobotModel(robot)
    key = robot.model_dump_json()
    if key not in _IMPORTED:
        from hsrwalk.robot.importing.equivalent import check_walkable, engine_inputs
        from hsrwalk.robot.importing.imported import import_robot

        pair = engine_inputs(import_robot(robot))
        check_walkable(*pair)
        _IMPORTED[key] = pair
    return _IMPORTED[key]


def robot_spec(robot: RobotSpec | ImportedRobotSpec) -> RobotSpec:
    """The parametric spec of ``robot`` (itself if parametric: no model is built)."""
    return robot if isinstance(robot, RobotSpec) else robot_inputs(robot)[0]
