"""Romeo (example-robot-data), a robot whose base link sits 0.20 m above its hips: it imports from
its URDF with no hand edit, and stands in MuJoCo on its imported posture (issue 37)."""

from __future__ import annotations

import pytest

from hsrwalk.robot.importing.import_file import import_file
from hsrwalk.robot.inputs import robot_inputs
from hsrwalk.sim.engines.stand import stand
from hsrwalk.spec.imported import load_any_robot
from hsrwalk.spec.sim import SimSpec

ROMEO = "package://example-robot-data/robots/romeo_description/urdf/romeo.urdf"


def test_romeo_imports_and_stands(tmp_path):
    """The written spec loads, passes the walk's own IK probe (robot_inputs), and stands 1.5 s in
    MuJoCo with its weight on the soles to 1e-6 N and its ZMP inside the feet; its mass is the
    file's 40.53 kg and its base link the one both hips hang on."""
    out = tmp_path / "romeo.yaml"
    spec = import_file(ROMEO, out).spec
    again = load_any_robot(out)
    assert again == spec and spec.base_link == "body"
    robot, model = robot_inputs(again)
    assert robot.mass == pytest.approx(40.529, abs=1e-3)
    report = stand(robot, SimSpec(engine="mujoco"), duration=1.5, settle=1.0, model=model)
    assert report.outcome is None and report.zmp_inside
    assert report.max_grf_error < 1e-6
