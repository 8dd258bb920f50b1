"""The world in both engines: standing still, pad sinkage, determinism, falls, an unreachable nominal
posture and held targets."""

from __future__ import annotations

import numpy as np
import pytest

from hsrwalk.errors import SpecError
from hsrwalk.sim.engines.stand import stand
from hsrwalk.sim.engines.world import make_world
from hsrwalk.spec import RobotSpec, SimSpec, validate

ENGINES = ["pybullet", "mujoco"]
#: How much more than m g / (8 k) each engine's compliant pads may sink: Bullet's soft contact adds
#: up to 25 % at this stiffness and damping; MuJoCo's pads are mapped exactly (:mod:`hsrwalk.sim.engines.mjcf`).
SINK_TOLERANCE = {"pybullet": 0.25, "mujoco": 0.02}


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("contact", ["compliant", "rigid"])
def test_stands_ten_seconds(robot_spec, contact, engine):
    """10 s in the nominal posture: |F_l + F_r - m g| < 1 N after 1 s, ZMP inside, no drift, in
    both contact models and both engines."""
    report = stand(robot_spec, _sim(contact, engine), duration=10.0, settle=1.0)
    assert report.outcome is None
    assert report.max_grf_error < 1.0
    assert report.zmp_inside
    assert report.drift < 1e-3


def _sim(contact: str, engine: str = "pybullet", **more: object) -> SimSpec:
    return validate(SimSpec, {"engine": engine, "contact": {"model": contact}, **more})


def _sinkage(robot: RobotSpec, sim: SimSpec) -> float:
    """How far the torso sinks below the rigid nominal posture after 0.6 s of standing [m]."""
    with make_world(robot, sim) as w:
        for _ in range(120):
            w.step(w.nominal.q)
        return float(w.nominal.p_torso[2] - w.sense().base_pos[2])


@pytest.mark.parametrize("engine", ENGINES)
def test_compliant_pads_sink_as_their_springs_say(robot_spec, engine):
    """Standing on both feet, the eight corner pads in parallel carry m g: the torso sinks
    m g / (8 k) (within the engine's SINK_TOLERANCE), far more than the rigid contact's solver
    slop; without damping it is the spring alone to 3 % in PyBullet (MuJoCo's undamped pads still
    ring after 0.6 s: tests/test_mujoco.py averages them)."""
    sim = _sim("compliant", engine)
    k = sim.contact.pad.stiffness
    assert k == pytest.approx(1.6e6 * 0.015**2 / 0.003)
    mg = robot_spec.mass * sim.gravity
    assert _sinkage(robot_spec, sim) == pytest.approx(mg / (8 * k), rel=SINK_TOLERANCE[engine])
    if engine == "pybullet":
        soft = validate(SimSpec, {"contact": {"pad": {"youngs_modulus": 1e5, "viscosity": 0.0}}})
        assert _sinkage(robot_spec, soft) == pytest.approx(
            mg / (8 * soft.contact.pad.stiffness), rel=0.03
        )
    assert _sinkage(robot_spec, _sim("rigid", engine)) < 0.3 * _sinkage(robot_spec, sim)


@pytest.mark.parametrize("engine", ENGINES)
def test_bit_identical_sensor_traces(robot_spec, engine):
    """Two worlds from the same spec give bit-identical sensor traces."""
    runs = [
        stand(robot_spec, _sim("compliant", engine), duration=0.5, settle=0.1) for _ in range(2)
    ]
    assert np.array_equal(runs[0].grf_error, runs[1].grf_error)
    assert np.array_equal(runs[0].zmp, runs[1].zmp)


@pytest.mark.parametrize("engine", ENGINES)
def test_unreachable_nominal_posture(robot_data, engine):
    """A Zc the legs cannot reach is a one-line SpecError naming robot.nominal.com_height."""
    robot_data["nominal"]["com_height"] = 0.30
    spec = validate(RobotSpec, robot_data, "robot")
    with pytest.raises(SpecError) as info:
        make_world(spec, _sim("compliant", engine))
    assert str(info.value).startswith("robot.nominal.com_height: unreachable posture (")
    assert str(info.value).endswith("got 0.3")


@pytest.mark.parametrize("engine", ENGINES)
def test_fall_detected_as_outcome(robot_spec, engine):
    """A robot whose knees are dropped falls, and that is an outcome, not an exception."""
    with make_world(robot_spec, _sim("compliant", engine)) as world:
        q = world.nominal.q.copy()
        q[3] = q[9] = 2.3
        q[2] = q[8] = -1.5
        out = None
        for _ in range(600):
            world.step(q)
            out = world.outcome(world.sense())
            if out:
                break
    assert out == "fall"


@pytest.mark.parametrize("engine", ENGINES)
def test_held_targets_move_the_joint_further_than_the_ramp(robot_spec, engine):
    """A target jump held for a whole sample drives the joint further in that sample than the
    linear ramp that reaches the same target only at its last physics step; both move towards it."""
    moved = {}
    for interpolate in (True, False):
        sim = _sim("compliant", engine, interpolate_targets=interpolate)
        with make_world(robot_spec, sim) as w:
            for _ in range(20):
                w.step(w.nominal.q)
            before = w.sense().q[3]
            q = w.nominal.q.copy()
            q[3] += 0.1  # left knee
            w.step(q)
            moved[interpolate] = w.sense().q[3] - before
            assert np.allclose(w.q_target, q)
    assert 0.0 < moved[True] < moved[False]
