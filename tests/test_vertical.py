"""The vertical schedules: Zc held, or the CPG's height joined to Zc by C2-continuous quintics."""

from __future__ import annotations

import numpy as np
import pytest

from hsrwalk.cpg.matsuoka import z_com
from hsrwalk.sim.walk.setup import make_pattern
from hsrwalk.sim.walk.vertical import VerticalSchedule, vertical_schedule
from hsrwalk.spec.walk import load_walk

from .conftest import ROOT

WALK = ROOT / "experiments" / "walk.yaml"


class _Quiet:
    """A sensing stand-in whose soles carry exactly m g: zero GRF error."""

    def __init__(self, mg: float) -> None:
        half = type("Foot", (), {"force": mg / 2})()
        self.left = self.right = half


def _heights(condition: str, n_steps: int = 2) -> tuple[np.ndarray, list[str], VerticalSchedule]:
    spec = load_walk(WALK, {"condition": condition, "gait.n_steps": n_steps})
    height = vertical_schedule(spec)
    assert height.constants.cpg
    pattern = make_pattern(spec, height.lift)
    zs, phases = [], []
    while not pattern.done:
        height.advance(pattern, _Quiet(1.0), 1.0)  # type: ignore[arg-type]
        smp = pattern.next()
        zs.append(height.com_height(smp))
        phases.append(smp.phase)
    return np.array(zs), phases, height


def test_schedule_per_condition():
    """Constant height for 'constant'; the CPG with feedback gains only for 'cpg-feedback'."""
    spec = load_walk(WALK)
    assert not vertical_schedule(spec).constants.cpg
    cpg = vertical_schedule(spec.model_copy(update={"condition": "cpg"})).constants
    fb = vertical_schedule(spec.model_copy(update={"condition": "cpg-feedback"})).constants
    assert cpg.cpg and fb.cpg
    assert (cpg.k_com, cpg.k_foot) == (0.0, 0.0)
    assert (fb.k_com, fb.k_foot) == (spec.cpg.k_com, spec.cpg.k_foot)


def test_constant_height_is_zc():
    """The constant schedule gives Zc at every sample and the swing sole's planned height."""
    spec = load_walk(WALK, {"gait.n_steps": 2})
    height = vertical_schedule(spec)
    pattern = make_pattern(spec, height.lift)
    while not pattern.done:
        smp = pattern.next()
        assert height.com_height(smp) == spec.robot.nominal.com_height
        swing = {"left": smp.left, "right": smp.right}.get(smp.swing or "")
        assert height.foot_lift(smp) == (swing.pos[2] if swing else 0.0)
    assert height.trace().shape == (0, 3)


def test_cpg_height_starts_and_ends_at_zc():
    """The walk starts and ends at Zc, and the height never jumps by more than the CPG's own
    largest change per sample (the quintics join it without a step)."""
    zs, phases, height = _heights("cpg")
    zc = height.constants.zc
    assert zs[0] == pytest.approx(zc, abs=1e-6)
    assert zs[-1] == pytest.approx(zc, abs=1e-12)
    walking = np.array([p in ("single", "double") for p in phases])
    cpg_step = np.max(np.abs(np.diff(zs[walking])))
    assert np.max(np.abs(np.diff(zs))) <= 1.5 * cpg_step


def test_cpg_height_is_eq_z_com_while_walking():
    """In single and double support the height is z_com(o1) of the CPG step made for that very
    sample, and the CPG's rows are one per step, in time order."""
    spec = load_walk(WALK, {"condition": "cpg", "gait.n_steps": 2})
    height = vertical_schedule(spec)
    assert height.constants.cpg
    pattern = make_pattern(spec, height.lift)
    checked = 0
    while not pattern.done:
        before = len(height.rows)
        height.advance(pattern, _Quiet(1.0), 1.0)  # type: ignore[arg-type]
        smp = pattern.next()
        z = height.com_height(smp)
        if smp.phase in ("single", "double"):
            assert len(height.rows) == before + 1
            assert z == z_com(height.rows[-1][1], height.constants.zc, spec.cpg)
            checked += 1
    assert checked == 2 * 160 + 1 * 80
    assert np.all(np.diff(height.trace()[:, 0]) > 0)
