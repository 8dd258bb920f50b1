"""The robustness spec's tests: a rough test's grounds are seeded per replicate (the same for every
condition of a replicate, different across replicates and grounds, reproducible), a push test
carries its named direction and point into the push, and the shipped robustness experiment pushes
at the body's COM in the four named directions."""

from __future__ import annotations

import pytest

from hsrwalk.spec.disturbance import DisturbanceSpec, RoughTerrain
from hsrwalk.spec.experiment import load_experiment
from hsrwalk.spec.robustness import RobustnessTest, terrain_seed, terrain_seeds

from .conftest import ROOT


def _test(**more: object) -> RobustnessTest:
    return RobustnessTest.model_validate({"name": "t", "low": 0, "high": 1, "resolution": 0.1,
                                          **more})  # fmt: skip


def test_terrain_seeds_are_per_replicate():
    """The seeds of (test, replicate seed, k) are pure, distinct across replicates, grounds and
    base seeds, and non-negative 31-bit ints; k beyond ``seeds`` is refused in one line."""
    t = _test(kind="rough", high=0.02, resolution=0.001, seeds=3)
    assert terrain_seeds(t, 7) == terrain_seeds(t, 7)
    seeds = {s for r in range(20) for s in terrain_seeds(t, r)}
    assert len(seeds) == 60 and all(0 <= s < 2**31 for s in seeds)
    other = _test(kind="rough", high=0.02, resolution=0.001, seeds=3, seed=1)
    assert not set(terrain_seeds(other, 7)) & set(terrain_seeds(t, 7))
    with pytest.raises(ValueError, match=r"^test t: seeds: k must be in \[0, 3\), got 3$"):
        terrain_seed(t, 7, 3)


def test_disturbance_takes_the_replicate_ground():
    """A rough test's disturbance has the given terrain seed (default: the test's own seed)."""
    t = _test(kind="rough", high=0.02, resolution=0.001, seed=5)
    ground = t.disturbance(DisturbanceSpec(), 0.004, terrain_seed(t, 2)).terrain
    assert isinstance(ground, RoughTerrain) and ground.seed == terrain_seed(t, 2)
    default = t.disturbance(DisturbanceSpec(), 0.004).terrain
    assert isinstance(default, RoughTerrain) and default.seed == 5
    assert default.amplitude_of == "footholds"


def test_push_tests_carry_name_and_point():
    """A push test's direction name, point and frame reach its push; the default point is the
    body's COM; a lateral name in a double support is refused in one line."""
    (p,) = (
        _test(kind="push", direction="outward", point="torso_com")
        .disturbance(DisturbanceSpec(), 0.5)
        .pushes
    )
    assert (p.direction, p.point, p.impulse) == ("outward", "torso_com", 0.5)
    assert _test(kind="push").point == "body_com"
    with pytest.raises(ValueError, match="test t: a push's direction: a lateral direction"):
        _test(kind="push", direction="inward", support="double")


def test_a_push_grid_beyond_the_impulse_ceiling_is_refused_before_any_walk():
    """A push grid may reach TALOS's scaled pushes (125.6 N s, the push it walks is valid), but
    not beyond the ceiling :data:`~hsrwalk.spec.disturbance.MAX_IMPULSE`: refused in one line
    when the spec is read, not by the push of the first walk that reaches it."""
    t = _test(kind="push", direction="forward", low=31.39, high=125.6, resolution=7.847)
    assert t.disturbance(DisturbanceSpec(), 125.6).pushes[0].impulse == 125.6
    with pytest.raises(ValueError, match=r"high must be <= 1000 N\*s for a push, got 1500\.0 "):
        _test(kind="push", high=1500.0, resolution=10.0)


def test_shipped_robustness_experiment():
    """paper-robustness.yaml pushes inward, outward, forward and backward at the body's COM, draws
    its rough ground per replicate, and accepts its step under the soles explicitly."""
    e = load_experiment(ROOT / "experiments" / "paper-robustness.yaml")
    assert e.robustness is not None
    tests = {t.name: t for t in e.robustness.tests}
    for d in ("inward", "outward", "forward", "backward"):
        assert (tests[f"{d}-push"].direction, tests[f"{d}-push"].point) == (d, "body_com")
    assert tests["rough"].seeds == 1 and tests["step-up"].allow_straddle
