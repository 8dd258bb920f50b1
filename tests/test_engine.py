"""The engine interface: make_world picks sim.engine, and the shared fall and blow-up tests."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hsrwalk.sim.engines.engine import Engine, Sensing
from hsrwalk.sim.engines.pybullet_engine import PybulletEngine
from hsrwalk.sim.engines.sensors import NO_CONTACT
from hsrwalk.sim.engines.world import make_world
from hsrwalk.spec.sim import SimSpec


def _sensing(z: float = 0.2, tilt: float = 0.0, speed: float = 0.0, finite: bool = True) -> Sensing:
    return Sensing(NO_CONTACT, NO_CONTACT, np.zeros(3), np.zeros(12), np.array([0.0, 0.0, z]),
                   np.array([0.0, 0.0, 0.0, 1.0]), tilt, speed, finite)  # fmt: skip


def test_make_world_builds_the_named_engine(robot_spec):
    """The default engine is PyBullet, an Engine, holding the robot at rest at its nominal posture."""
    with make_world(robot_spec, SimSpec()) as world:
        assert isinstance(world, PybulletEngine) and isinstance(world, Engine)
        assert world.time == 0.0
        assert np.allclose(world.sense().q, world.nominal.q, atol=1e-9)
        assert world.mass == pytest.approx(robot_spec.mass, rel=1e-9)


@pytest.mark.parametrize(
    ("sensing", "outcome"),
    [
        (_sensing(), None),
        (_sensing(z=0.1), "fall"),
        (_sensing(tilt=0.7), "fall"),
        (_sensing(speed=1e4), "blowup"),
        (_sensing(speed=math.inf), "blowup"),
        (_sensing(finite=False), "blowup"),
    ],
)
def test_outcome_thresholds(robot_spec, sensing, outcome):
    """Below 0.12 m or tilted over 0.6 rad is a fall; a speed over 1000 or a non-finite state a
    blow-up (the FallSpec defaults), which outranks a fall."""
    with make_world(robot_spec, SimSpec()) as world:
        assert world.outcome(sensing) == outcome
        assert (
            world.outcome(sensing._replace(base_pos=np.array([0.0, 0.0, 0.05]), finite=False))
            == "blowup"
        )
