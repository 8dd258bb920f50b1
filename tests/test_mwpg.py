"""The MWPG: a whole walk, command changes mid-walk, infeasible commands replaced and reported."""

from __future__ import annotations

import numpy as np
import pytest

from hsrwalk.gait.mwpg import Command, Mwpg

ZC = 0.2395


def _walk(**kw) -> Mwpg:
    return Mwpg(Command(0.04, 0.07, 0.0, 0.8, 0.4), ZC, 0.10, 0.06, **kw)


def test_walk_structure_and_footsteps():
    """Seven single supports alternate feet; the feet advance S per step and end side by side."""
    g = _walk()
    samples = g.samples()
    assert len(samples) == round(g.duration / 0.005)
    supports = []
    for s in samples:
        if s.phase == "single" and (not supports or supports[-1][0] != s.step):
            supports.append((s.step, s.support))
    assert [sup for _, sup in supports] == ["left", "right"] * 3 + ["left"]
    last = samples[-1]
    assert last.left.pos[0] == pytest.approx(0.24)
    assert last.right.pos[0] == pytest.approx(0.24)
    assert last.com[0] == pytest.approx(0.24, abs=1e-9)
    assert np.allclose(last.com_vel, 0.0)


def test_com_is_continuous():
    """The planned COM position is continuous (no jump larger than v_max * dt)."""
    samples = _walk().samples()
    com = np.array([s.com for s in samples])
    assert np.max(np.abs(np.diff(com, axis=0))) < 0.5 * 0.005


def test_zmp_inside_support_foot_in_single_support():
    """In single support the planned ZMP stays inside the allowable area of the support foot."""
    for s in _walk().samples():
        if s.phase == "single":
            foot = s.left if s.support == "left" else s.right
            d = s.zmp[:2] - foot.pos[:2]
            assert abs(d[0]) <= 0.045 + 1e-12
            assert abs(d[1]) <= 0.025 + 1e-12


def test_double_support_constant_velocity():
    """In double support the COM velocity is constant (paper sec. 2.4)."""
    samples = [s for s in _walk().samples() if s.phase == "double" and s.step == 2]
    v = np.array([s.com_vel for s in samples])
    assert np.allclose(v, v[0])


def test_command_change_is_followed():
    """A longer step commanded mid-walk is applied in that step, without extra footsteps."""
    g = _walk()
    while g.t < 3.6 - 1e-9:
        g.next()
    g.set_command(Command(0.06, 0.07, 0.0, 0.8, 0.4))
    samples = g.samples()
    assert [e.status for e in g.events] == ["applied"]
    n_single = len({s.step for s in samples if s.phase == "single"})
    assert n_single == 7 - 2  # steps 2..6 remain, none added
    lands = sorted({round(s.right.pos[0], 6) for s in samples if s.phase == "double"})
    assert lands[0] == pytest.approx(0.08 + 0.06)  # the step in progress lands 6 cm ahead of 8 cm


def test_infeasible_command_is_replaced_and_reported():
    """A command needing the ZMP outside the foot is replaced by the nearest feasible one."""
    g = _walk()
    while g.t < 5.8 + 0.55 - 1e-9:
        g.next()
    g.set_command(Command(0.30, 0.07, 0.0, 0.8, 0.4))
    g.next()
    (event,) = g.events
    assert event.status == "replaced"
    assert 0.0 < event.fraction < 1.0
    assert 0.04 < event.applied.step_length < 0.30
    assert event.reason.startswith("ZMP variation leaves the allowable area: sagittal")
    assert max(abs(p) for p in g._ss.zmp_x.levels) == pytest.approx(0.045, abs=1e-6)


def test_late_change_is_deferred_to_next_step():
    """A change with too little single-support time left waits for the next step."""
    g = _walk()
    while g.t < 1.0 + 0.75 - 1e-9:
        g.next()
    g.set_command(Command(0.05, 0.07, 0.0, 0.8, 0.4))
    g.samples()
    assert [e.status for e in g.events] == ["deferred", "applied"]


def test_turning_walk_rotates_footsteps():
    """With theta per step, each landing turns by theta; the closing step puts the feet side by side."""
    g = Mwpg(Command(0.03, 0.07, 0.1, 0.8, 0.4), ZC, 0.10, 0.06)
    samples = g.samples()
    last = samples[-1]
    assert last.left.yaw == pytest.approx(0.6) and last.right.yaw == pytest.approx(0.6)
    # the feet end L apart across the final heading
    d = last.left.pos[:2] - last.right.pos[:2]
    assert np.hypot(*d) == pytest.approx(0.07, abs=1e-9)
    assert np.arctan2(d[1], d[0]) == pytest.approx(0.6 + np.pi / 2)


def test_command_updated_replaces_only_what_a_change_sets():
    """Command.updated takes every field a change sets and keeps those it leaves None."""
    from hsrwalk.spec.gait import CommandChange

    base = Command(0.04, 0.07, 0.0, 0.8, 0.4)
    assert base.updated(CommandChange(time=1.0)) == base
    new = base.updated(CommandChange(time=1.0, step_length=0.06, double_support=0.3))
    assert new == Command(0.06, 0.07, 0.0, 0.8, 0.3)
    every = CommandChange(
        time=0.0, step_length=0.05, lateral_step=0.08, turn=0.1, single_support=0.7,
        double_support=0.2,
    )  # fmt: skip
    assert base.updated(every) == Command(0.05, 0.08, 0.1, 0.7, 0.2)


def test_numerical_error_is_not_read_as_infeasible(monkeypatch):
    """A ValueError inside the ZMP solve (a numerical bug, e.g. a math domain error) propagates as
    itself: it is neither reported as an infeasible command nor bisected away."""
    import hsrwalk.gait.mwpg as mwpg

    def broken(*args, **kwargs):
        raise ValueError("math domain error")

    g = _walk()
    while g.t < 3.6 - 1e-9:
        g.next()
    monkeypatch.setattr(mwpg, "solve_two_level", broken)
    with pytest.raises(ValueError, match="math domain error"):
        g.set_command(Command(0.06, 0.07, 0.0, 0.8, 0.4))
        g.samples()
    assert g.events == []
    with pytest.raises(ValueError, match="math domain error"):
        _walk().samples()


def test_singular_solve_is_an_infeasible_command():
    """A single support with no time left has no ZMP variation: an InfeasibleCommandError."""
    from hsrwalk.errors import InfeasibleCommandError
    from hsrwalk.gait._infeasible import InfeasiblePlanError
    from hsrwalk.gait.lipm import solve_two_level

    assert not issubclass(InfeasiblePlanError, ValueError)
    with pytest.raises(InfeasiblePlanError, match="Singular matrix"):
        solve_two_level(0.0, 0.1, 0.02, 0.1, 0.0, 0.156)
    with pytest.raises(InfeasibleCommandError, match=r"^step 0: Singular matrix$"):
        Mwpg(Command(0.04, 0.07, 0.0, 1e-300, 0.4), ZC, 0.10, 0.06).samples()
