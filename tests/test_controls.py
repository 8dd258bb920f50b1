"""Height-matched controls and ablations: the commanded heights computed without physics equal a
cpg walk's; the controls walk at constant height at their mean and lowest, plant and controller;
the ablations take exactly one of the CPG's two motions."""

from __future__ import annotations

import numpy as np
import pytest

from hsrwalk.experiment.controls import at_com_height, commanded_heights, height_matched
from hsrwalk.experiment.run import walk_spec
from hsrwalk.robot.inputs import robot_spec
from hsrwalk.sim.walk.rollout import rollout
from hsrwalk.spec.experiment import load_experiment

from .conftest import ROOT

WALKING = [1, 2]  # single and double support in the trace's phase column


@pytest.fixture(scope="module")
def spec():
    return load_experiment(ROOT / "experiments" / "paper.yaml", {"gait.n_steps": 3})


def _walk(spec, condition: str):
    return walk_spec(spec, spec.perturbations[0], condition, 0.05)


@pytest.fixture(scope="module")
def traces(spec):
    return {c: rollout(_walk(spec, c), keep_trace=True).trace
            for c in ("constant", "cpg", "cpg-com", "cpg-foot")}  # fmt: skip


def test_commanded_heights_equal_the_cpg_walks(spec, traces):
    """The heights computed without walking are the cpg walk's commanded COM heights over its
    single and double supports, bit for bit, and dip below Zc on average."""
    tr = traces["cpg"]
    walked = tr.loc[tr["phase"].isin(WALKING), "z_com_plan"].to_numpy()
    z = commanded_heights(_walk(spec, "cpg"))
    assert np.array_equal(walked, z)
    assert z.mean() < robot_spec(spec.robot).nominal.com_height


def test_commanded_heights_need_a_cpg_walk(spec):
    """The heights are a cpg walk's: another condition is refused, naming it."""
    with pytest.raises(ValueError, match="condition: the heights are a cpg walk's, got 'constant'"):
        commanded_heights(_walk(spec, "constant"))


@pytest.mark.parametrize(("which", "stat"), [("constant-mean", np.mean), ("constant-low", np.min)])
def test_controls_walk_constant_at_the_cpg_heights(spec, which, stat):
    """A control is the constant-height walk with Zc (plant and controller) at the cpg walk's
    mean or lowest commanded height; the experiment builds it from its cpg walk."""
    cpg = _walk(spec, "cpg")
    z = float(stat(commanded_heights(cpg)))
    c = height_matched(cpg, which)
    assert c.condition == "constant" and c.cpg is None
    assert robot_spec(c.robot).nominal.com_height == z
    assert robot_spec(c.controller).nominal.com_height == z
    assert _walk(spec, which) == c


def test_at_com_height_sets_an_imported_robots_posture():
    """An imported robot's Zc is its posture's com_height."""
    from hsrwalk.spec.imported import load_any_robot

    robot = load_any_robot(ROOT / "data" / "robots" / "jvrc1.yaml")
    assert at_com_height(robot, 0.7).posture.com_height == 0.7


def test_ablations_take_one_motion_each(traces):
    """cpg-com commands the CPG's COM heights with the constant condition's cycloid foot;
    cpg-foot the constant COM height with the CPG's foot lift."""
    walk = {c: t[t["phase"].isin(WALKING)] for c, t in traces.items()}
    assert np.array_equal(walk["cpg-com"]["z_com_plan"], walk["cpg"]["z_com_plan"])
    assert np.array_equal(walk["cpg-com"]["z_foot_plan"], walk["constant"]["z_foot_plan"])
    assert np.array_equal(walk["cpg-foot"]["z_com_plan"], walk["constant"]["z_com_plan"])
    assert np.array_equal(walk["cpg-foot"]["z_foot_plan"], walk["cpg"]["z_foot_plan"])
    assert not np.array_equal(walk["cpg"]["z_foot_plan"], walk["constant"]["z_foot_plan"])


def test_disturbances_do_not_move_the_heights(spec):
    """A push or a terrain changes the walk, not the heights its CPG commands: the control of a
    disturbed cpg walk is at the undisturbed walk's height."""
    from hsrwalk.experiment.controls import matched_height
    from hsrwalk.spec.disturbance import DisturbanceSpec, PushSpec

    cpg = _walk(spec, "cpg")
    push = PushSpec(step=1, phase=0.5, direction=(0.0, 1.0, 0.0), impulse=0.5, duration=0.1)
    pushed = cpg.model_copy(update={"disturbances": DisturbanceSpec(pushes=(push,))})
    assert np.array_equal(commanded_heights(pushed), commanded_heights(cpg))
    assert matched_height(pushed, "constant-low") == float(commanded_heights(cpg).min())
