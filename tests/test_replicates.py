"""Replicates: replicate 0 is the robot itself, the others are reproducible micro-perturbations."""

from __future__ import annotations

import pytest

from hsrwalk.errors import SpecError
from hsrwalk.experiment.replicates import perturbed, replicate, replicates
from hsrwalk.spec.base import validate
from hsrwalk.spec.replicate import ReplicateSpec
from hsrwalk.spec.walk import WalkSpec


@pytest.fixture()
def walk(robot_spec):
    return WalkSpec(robot=robot_spec)


def test_replicate_zero_is_unperturbed(walk):
    """Replicate 0 changes nothing: the walk spec is the same object."""
    r = replicate(ReplicateSpec(), 0)
    assert (r.com_dx, r.com_dy, r.posture) == (0.0, 0.0, ())
    assert perturbed(walk, r) is walk


def test_seeded_replicates_reproducible_and_distinct():
    """The same spec gives bit-identical offsets; a new seed gives new ones; all at the um scale."""
    spec = ReplicateSpec(n=6, com_offset=1e-6, posture_offset=2e-6, seed=3)
    a, b = replicates(spec), replicates(spec)
    assert a == b
    assert replicates(spec.model_copy(update={"seed": 4}))[1] != a[1]
    assert len({r.com_dy for r in a[1:]}) == 5
    for r in a[1:]:
        assert len(r.posture) == 12
        assert max(abs(r.com_dx), abs(r.com_dy)) < 6e-6  # 6 sigma
        assert max(map(abs, r.posture)) < 12e-6


def test_ladder_offsets_exact():
    """The ladder moves the torso COM sideways by exactly i * com_offset, and nothing else."""
    for r in replicates(ReplicateSpec(n=5, kind="ladder", com_offset=1e-6)):
        assert (r.com_dx, r.com_dy, r.posture) == (0.0, r.number * 1e-6, ())


def test_perturbed_adds_offsets(walk):
    """perturbed adds the COM offsets to the robot's torso and sets posture and replicate."""
    r = replicate(ReplicateSpec(posture_offset=1e-6), 2)
    w = perturbed(walk, r)
    assert w.robot.torso.com_x == walk.robot.torso.com_x + r.com_dx
    assert w.robot.torso.com_y == walk.robot.torso.com_y + r.com_dy
    assert w.posture_offsets == r.posture
    assert w.replicate == 2


def test_bare_count_and_bad_values():
    """``replicates: 8`` means n = 8; bad values get one line naming the field."""
    assert validate(ReplicateSpec, 8).n == 8
    with pytest.raises(SpecError, match=r"^replicates\.n: must be >= 1, got 0$"):
        validate(ReplicateSpec, {"n": 0}, "replicates")
    with pytest.raises(SpecError, match=r"^replicates\.com_offset: must be >= 0 m, got -1e-06$"):
        validate(ReplicateSpec, {"com_offset": -1e-6}, "replicates")


def test_posture_offsets_length(robot_spec):
    """A walk's posture offsets are empty or twelve joint angles."""
    with pytest.raises(SpecError, match="posture_offsets must hold 0 or 12 joint offsets, got 3"):
        validate(WalkSpec, {"robot": robot_spec.model_dump(), "posture_offsets": [0, 0, 0]})
