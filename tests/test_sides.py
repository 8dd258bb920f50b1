"""Leg names: full words in code, the initial as a name prefix, +y for the left leg."""

from __future__ import annotations

from hsrwalk.robot.sides import SIDES, lateral_sign, prefix
from hsrwalk.robot.urdf import joint_names


def test_sides_follow_the_joint_vector():
    """SIDES is left then right, and the joint vector's first six names carry the left prefix."""
    assert SIDES == ("left", "right")
    names = joint_names()
    assert all(n.startswith(prefix("left") + "_") for n in names[:6])
    assert all(n.startswith(prefix("right") + "_") for n in names[6:])


def test_lateral_sign():
    """The left leg is on +y, the right on -y."""
    assert lateral_sign("left") == 1.0 and lateral_sign("right") == -1.0
