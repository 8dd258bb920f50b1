"""The FSR electronics: an ideal spec changes nothing; lag, noise and quantisation do what they say."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hsrwalk.sim.engines.fsr import FsrModel
from hsrwalk.sim.engines.pybullet_engine import PybulletEngine as World
from hsrwalk.sim.engines.sensors import FootReading
from hsrwalk.spec import SimSpec, validate
from hsrwalk.spec.sim import FsrSpec

#: Feet level at the origin's height, 5 cm either side of the midline; link 3 cm above the sole.
FRAMES = [0.0, 0.05, 0.03, 0.0, 0.0, 0.0, 1.0, 0.0, -0.05, 0.03, 0.0, 0.0, 0.0, 1.0]


def _reading(fsr: list[float], cop: list[float]) -> FootReading:
    return FootReading(float(sum(fsr)), np.array(fsr), np.array(cop), True)


def _model(robot_spec, **kw: float | None) -> FsrModel:
    legs = robot_spec.legs
    return FsrModel(FsrSpec(**kw), 0.005, legs.foot, legs.ankle_height)


def test_ideal_spec_builds_no_model(robot_spec):
    """The default FSRs are ideal: the world reads the contact forces themselves."""
    assert SimSpec().fsr.ideal
    with World(robot_spec, SimSpec()) as w:
        assert w.fsr is None


def test_lag_is_first_order(robot_spec):
    """A constant force seen through the low-pass reads F (1 - (1 - alpha)^k) after k samples."""
    m = _model(robot_spec, bandwidth=10.0)
    alpha = 1 - math.exp(-2 * math.pi * 10.0 * 0.005)
    assert m.alpha == pytest.approx(alpha)
    left = _reading([10.0, 10.0, 10.0, 10.0], [0.0, 0.05, 0.0])
    none = FootReading(0.0, np.zeros(4), np.full(3, np.nan), False)
    for k in range(1, 6):
        sensed, _, _ = m.read(left, none, FRAMES)
        assert sensed.force == pytest.approx(40.0 * (1 - (1 - alpha) ** k), rel=1e-12)


def test_pass_through_keeps_the_cop(robot_spec):
    """Noise-free, lag-free readings recompute the CoP that the corner forces have."""
    m = _model(robot_spec, resolution=1e-9)
    fsr = [12.0, 4.0, 6.0, 2.0]  # front-left heavy
    foot = robot_spec.legs.foot
    u = foot.length / 2 * (12 + 4 - 6 - 2) / 24
    v = foot.width / 2 * (12 - 4 + 6 - 2) / 24
    sensed, _, z = m.read(_reading(fsr, [u, 0.05 + v, 0.0]), _reading([0.0] * 4, [0, 0, 0]), FRAMES)
    assert sensed.cop[:2] == pytest.approx([foot.ankle_x_offset + u, 0.05 + v], abs=1e-9)
    assert z[:2] == pytest.approx(sensed.cop[:2])


def test_noise_seeded_clipped_and_quantised(robot_spec):
    """Noise repeats with its seed and differs with the replicate; readings are multiples of the
    resolution and never negative."""
    left = _reading([1.0, 1.0, 1.0, 1.0], [0.0, 0.05, 0.0])

    def walk(seed: tuple[int, int]) -> np.ndarray:
        m = _model(robot_spec, noise=2.0, resolution=0.1)
        m.reset(seed)
        return np.array([m.read(left, left, FRAMES)[0].fsr for _ in range(50)])

    a, b, c = walk((0, 1)), walk((0, 1)), walk((0, 2))
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert np.all(a >= 0.0) and np.any(a == 0.0)
    assert np.allclose(a / 0.1, np.round(a / 0.1), atol=1e-9)


def test_noisy_fsrs_raise_f(robot_spec):
    """Standing with noisy FSRs, |F_l + F_r - m g| averages the noise's mean absolute value:
    sigma sqrt(8) sqrt(2 / pi) for eight readings (to 15 %)."""
    from hsrwalk.sim.engines.stand import stand

    sim = validate(SimSpec, {"fsr": {"noise": 3.0}})
    report = stand(robot_spec, sim, duration=2.0, settle=0.5)
    expected = 3.0 * math.sqrt(8) * math.sqrt(2 / math.pi)
    assert np.mean(np.abs(report.grf_error)) == pytest.approx(expected, rel=0.15)
