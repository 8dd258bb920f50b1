"""The COM tracking and the chain COM on legs that are not HSR-IX's layout: the numeric IK chosen
once at construction, pinocchio's COM on any axis, HSR-IX's solutions on a sign-flipped copy."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.errors import IkConvergenceError, JointLimitError, WorkspaceBoundaryError
from hsrwalk.robot.kinematics import kernels
from hsrwalk.robot.kinematics.ik import ComTrackingIK
from hsrwalk.robot.kinematics.rotations import rot_z
from hsrwalk.robot.model import RobotModel
from hsrwalk.sim.engines.engine import nominal_posture
from hsrwalk.sim.walk.body import BodyTracker
from hsrwalk.sim.walk.setup import make_pattern
from hsrwalk.spec.walk import load_walk
from tests.leg_variants import (
    BACKWARDS_SIGNS,
    backwards,
    longer_thigh,
    negated,
    pitch_roll_yaw,
    tilted_axes,
)

SIGNS = np.concatenate([BACKWARDS_SIGNS, BACKWARDS_SIGNS])
ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def models(robot_spec):
    """HSR-IX's model and its variants' (:mod:`tests.leg_variants`), by name."""
    variants = {"negated": negated, "backwards": backwards, "pitch_roll_yaw": pitch_roll_yaw}
    variants["tilted_axes"] = tilted_axes
    variants["longer_thigh"] = longer_thigh
    out = {name: RobotModel(robot_spec, f(robot_spec)) for name, f in variants.items()}
    out["hsrix"] = RobotModel(robot_spec)
    return out


@pytest.fixture(scope="module")
def iks(robot_spec, models):
    """The COM tracking of HSR-IX and of the variants whose base faces forwards."""
    names = ("hsrix", "negated", "pitch_roll_yaw", "tilted_axes", "longer_thigh")
    return {name: ComTrackingIK(robot_spec, models[name]) for name in names}


@pytest.mark.parametrize("name", ["backwards", "tilted_axes", "pitch_roll_yaw"])
@given(q=st.lists(st.floats(-1.5, 1.5), min_size=12, max_size=12))
def test_chain_com_equals_pinocchio_on_any_axis(models, name, q):
    """chain_com over the tree of a model with negated, tilted or reordered axes and a turned base
    equals pinocchio's centerOfMass to 1e-15 m for any posture."""
    model = models[name]
    q = np.array(q)
    out = np.empty(3)
    kernels.chain_com(q, *model.chain(), np.empty((13, 3, 3)), np.empty((13, 3)), out)
    assert np.max(np.abs(out - model.com_local(q))) < 1e-15


def test_the_ik_is_chosen_once_by_layout(iks):
    """HSR-IX's legs are solved in closed form; a leg with a negated axis, tilted axes or a
    pitch-roll-yaw hip numerically, and so is one of the closed form's layout whose thigh is not
    the spec's (the closed form would take the spec's)."""
    assert not iks["hsrix"].leg.numeric and not iks["hsrix"].args.numeric
    for name in ("negated", "pitch_roll_yaw", "tilted_axes", "longer_thigh"):
        assert iks[name].leg.numeric and iks[name].args.numeric


coms = st.tuples(st.floats(-0.02, 0.02), st.floats(-0.02, 0.02), st.floats(0.2, 0.235))


@given(coms, st.floats(-0.3, 0.3))
def test_negated_axes_track_hsrix_posture(iks, models, c, yaw):
    """The variant with a negated hip roll axis and a negative-bending knee puts its COM on the
    target (pinocchio, within the tolerance) with HSR-IX's closed-form posture, the hip roll and
    knee signs flipped, to 1e-6 rad (the two trackings stop within 1e-7 m of the target)."""
    R = rot_z(yaw)
    feet = {"left": (R @ [0.01, 0.035, 0.0], R), "right": (R @ [-0.01, -0.035, 0.0], R)}
    com = np.array(c)
    ref = iks["hsrix"].solve(com, R, feet)
    ik = iks["negated"]
    sol = ik.solve(com, R, feet)
    reached = sol.p_torso + R @ models["negated"].com_local(sol.q)
    assert np.max(np.abs(reached - com)) < ik.tol
    assert np.max(np.abs(sol.q - SIGNS * ref.q)) < 1e-6
    assert np.all(sol.q[[3, 9]] < 0.0)
    assert sol.stretch == pytest.approx(ref.stretch, abs=1e-6)


@pytest.mark.parametrize("name", ["pitch_roll_yaw", "tilted_axes", "longer_thigh"])
@given(c=coms)
def test_other_legs_track_the_com_with_the_soles_on_target(iks, models, name, c):
    """A pitch-roll-yaw hip with roll-pitch ankles, tilted roll axes, a longer thigh than the
    spec's: the COM on the target within the tolerance and both soles (pinocchio FK) on their
    targets to 1e-9 m."""
    R = rot_z(0.1)
    feet = {"left": (R @ [0.02, 0.035, 0.0], R), "right": (R @ [-0.02, -0.035, 0.0], R)}
    ik, model = iks[name], models[name]
    sol = ik.solve(np.array(c), R, feet)
    assert np.max(np.abs(sol.p_torso + R @ model.com_local(sol.q) - np.array(c))) < ik.tol
    for side in ("left", "right"):
        p, Rs = model.sole_pose(sol.q, side)
        assert np.max(np.abs(sol.p_torso + R @ p - feet[side][0])) < 1e-9
        assert np.max(np.abs(R @ Rs - feet[side][1])) < 1e-9


def test_tracking_along_a_walk_warm_starts(iks, robot_spec):
    """track_com along COM targets 5 ms apart, each warm-started from the last sample's angles and
    torso: the negated variant follows HSR-IX's closed form (signs flipped) to 1e-6 rad with at most
    one pass more per warm-started sample (the numeric passes take one LM step per leg each, so the
    first sample, from the nominal angles, takes more)."""
    ik_ref, ik = iks["hsrix"], iks["negated"]
    R = np.eye(3)
    feet = {"left": (np.array([0.0, 0.035, 0.0]), R), "right": (np.array([0.03, -0.035, 0.0]), R)}
    state = {}
    for name, tracker in (("hsrix", ik_ref), ("negated", ik)):
        q, p, c = tracker.leg.start(), np.empty(3), np.empty(3)
        p_start = np.array([0.0, 0.0, 0.22])
        rows = []
        for k in range(100):
            com = np.array([0.015 * k / 100, 0.01 * np.sin(k / 15), 0.225])
            (pl, Rl), (pr, Rr) = feet["left"], feet["right"]
            out = kernels.track_com(com, R, pl, Rl, pr, Rr, p_start, *tracker.args, q, p, c)
            assert out[0] == kernels.OK
            rows.append((q.copy(), out[1]))
            p_start = p.copy()
        state[name] = rows
    for k, ((q_ref, it_ref), (q, it)) in enumerate(
        zip(state["hsrix"], state["negated"], strict=True)
    ):
        assert np.max(np.abs(q - SIGNS * q_ref)) < 1e-6
        assert k == 0 or it <= it_ref + 1


def test_numeric_failures_are_one_line_errors(iks, robot_spec):
    """The numeric IK's LIMITED and UNCONVERGED statuses raise errors naming the leg."""
    leg = iks["negated"].leg
    limited = leg.error(kernels.LIMITED, "left", 0.15)
    assert isinstance(limited, JointLimitError)
    assert str(limited) == (
        "left leg: no solution within the joint limits (hip-ankle distance 0.150000 m)"
    )
    unconverged = leg.error(kernels.UNCONVERGED, "right", 0.1)
    assert isinstance(unconverged, IkConvergenceError)
    assert str(unconverged) == (
        "right leg: the numeric IK did not converge in 60 steps (hip-ankle distance 0.100000 m)"
    )


def test_a_sole_beyond_the_hip_yaw_limit_raises(iks):
    """A sole yawed 1.2 rad from the torso (hip yaw limit 0.8 rad): JointLimitError on the left."""
    leg = iks["negated"].leg
    p_torso = np.array([0.0, 0.0, 0.2])
    with pytest.raises(JointLimitError, match=r"^left leg: no solution within the joint limits"):
        leg.solve("left", p_torso, np.eye(3), np.array([0.0, 0.035, 0.0]), rot_z(1.2))


def _planned_walk(robot, ik, step_length):
    """The COM-tracking IK along the planned walk at constant COM height (no physics): the angles of
    each sample, and (time [s], leg) of the knee-stretch singularity if the walk meets it."""
    spec = load_walk(
        ROOT / "experiments" / "walk.yaml", {"gait": {"command": {"step_length": step_length}}}
    )
    pattern = make_pattern(spec.model_copy(update={"robot": robot}))
    world = SimpleNamespace(ik=ik, nominal=nominal_posture(robot, ik))
    body, angles = BodyTracker(world), []
    while not pattern.done:
        smp = pattern.next()
        com = np.array([smp.com[0], smp.com[1], robot.nominal.com_height])
        try:
            angles.append(body.solve(pattern.row, com).q)
        except WorkspaceBoundaryError as exc:
            return np.array(angles), (smp.t, exc.leg)
    return np.array(angles), None


@pytest.mark.parametrize("step_length", [0.086, 0.09])
def test_the_planned_walk_meets_the_singularity_at_the_same_sample(robot_spec, iks, step_length):
    """Along a whole planned walk (constant COM height), the numeric IK on the negated variant gives
    HSR-IX's closed-form angles (signs flipped) at every sample, and meets the
    knee-stretch singularity at the same sample and leg (S = 9 cm) or not at all (8.6 cm): the
    maximum-step search ends at the same place with either IK. The angles agree to 1e-5 rad: the
    numeric passes (one LM step per leg each) stop at another point within the COM tolerance
    (1e-7 m) than the closed form's."""
    ref, ref_end = _planned_walk(robot_spec, iks["hsrix"], step_length)
    got, got_end = _planned_walk(robot_spec, iks["negated"], step_length)
    assert got_end == ref_end and (ref_end is None) == (step_length < 0.088)
    assert got.shape == ref.shape
    assert np.max(np.abs(got - SIGNS * ref)) < 1e-5
