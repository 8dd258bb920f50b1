"""Foot force difference control (:mod:`hsrwalk.balance.force_difference`): the weight split that
puts the ZMP at p_d, the height difference's rate against its closed form, its limit and leak,
and the soles' planned heights restored bit for bit."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.balance.force_difference import (
    force_difference,
    left_share,
    raise_soles,
    restore_soles,
)
from hsrwalk.balance.state import balance_constants, new_balance
from hsrwalk.errors import SpecError
from hsrwalk.gait.kernels import SAMPLE
from hsrwalk.spec import validate
from hsrwalk.spec.balance import BalanceSpec
from hsrwalk.spec.walk import load_walk

from .conftest import ROOT

WALK = ROOT / "experiments" / "walk.yaml"

ZC, G, DT, L, W = 0.2395, 9.81, 0.005, 0.10, 0.06


def _row(left=(0.0, 0.05, 0.0), right=(0.0, -0.05, 0.0)):
    """A pattern sample with its soles at ``left`` and ``right`` (x, y, z) [m]."""
    row = np.zeros(1, SAMPLE)[0]
    row["feet"][0]["pos"], row["feet"][1]["pos"] = left, right
    return row


def _constants(**spec: object):
    return balance_constants(validate(BalanceSpec, {"kind": "dcm", **spec}), ZC, G, DT, L, W)


def test_share_is_all_on_the_one_sole_planned_down():
    """In single support the support sole carries everything, wherever p_d is."""
    c = _constants()
    lifted = _row(right=(0.0, -0.05, 0.02))
    assert left_share(lifted, c, np.array([0.0, -0.05])) == 1.0
    assert left_share(_row(left=(0.0, 0.05, 0.02)), c, np.array([0.0, 0.05])) == 0.0


@given(st.floats(-0.02, 0.02))
def test_share_between_the_soles_is_the_lever_rule(y):
    """Soles at y = ±5 cm (3 cm half-width): a p_d at y between their inner edges (±2 cm) splits
    the weight by the lever rule on those edges, α = (y + 0.02) / 0.04."""
    c = _constants()
    assert left_share(_row(), c, np.array([0.01, y])) == pytest.approx((y + 0.02) / 0.04)


def test_share_inside_a_sole_is_all_of_it():
    """A p_d inside the left sole puts all the weight on it (α = 1), inside the right none."""
    c = _constants()
    assert left_share(_row(), c, np.array([0.0, 0.04])) == 1.0
    assert left_share(_row(), c, np.array([0.0, -0.06])) == 0.0


def test_height_difference_moves_at_its_closed_form():
    """Δż = K √(g Zc) ((F_l - F_r) - (2α - 1) F) / F, so 60 N on the left and 40 N on the right
    with p_d midway (α = 1/2) raise the left sole by K √(g Zc) 0.2 dt in one sample."""
    c, b = _constants(force_difference=0.02), new_balance()
    b["p_d"] = (0.0, 0.0)
    force_difference(_row(), np.array([60.0, 40.0]), c, b)
    assert b["dz"] == pytest.approx(0.02 * math.sqrt(G * ZC) * 0.2 * DT)


def test_the_desired_split_moves_nothing():
    """Forces already split as p_d needs leave the height difference where it is, whatever
    their total (the CPG's vertical force)."""
    c, b = _constants(force_difference=0.02), new_balance()
    b["p_d"], b["dz"] = (0.0, 0.01), 0.003  # α = 3/4
    for total in (30.0, 54.0, 90.0):
        force_difference(_row(), np.array([0.75 * total, 0.25 * total]), c, b)
    assert b["dz"] == 0.003


def test_height_difference_is_limited_and_leaks():
    """|Δz| stops at height_limit Zc; with no force on the soles it decays at force_leak ω."""
    c, b = _constants(force_difference=1.0, height_limit=0.01), new_balance()
    for _ in range(2000):
        force_difference(_row(), np.array([100.0, 0.0]), c, b)
    assert b["dz"] == pytest.approx(0.01 * ZC)
    c = _constants(force_leak=0.5)
    b["dz"] = 0.002
    force_difference(_row(), np.array([0.0, 0.0]), c, b)
    assert b["dz"] == pytest.approx(0.002 * (1.0 - DT * 0.5 * math.sqrt(G / ZC)))


def test_soles_are_raised_apart_and_restored_bit_for_bit():
    """The left sole rises by Δz / 2, the right sinks by as much; the planned heights come back
    exactly."""
    row, b, saved = _row((0.0, 0.05, 0.0123456789), (0.1, -0.05, 0.0)), new_balance(), np.zeros(2)
    b["dz"] = 0.004
    raise_soles(row, b, saved)
    assert row["feet"][0]["pos"][2] == pytest.approx(0.0143456789)
    assert row["feet"][1]["pos"][2] == pytest.approx(-0.002)
    restore_soles(row, saved)
    assert row["feet"][0]["pos"][2] == 0.0123456789 and row["feet"][1]["pos"][2] == 0.0


def test_force_difference_spec_errors_name_the_field():
    """A negative gain and a height limit beyond 0.2 Zc are one-line errors naming the field."""
    with pytest.raises(SpecError) as err:
        load_walk(WALK, {"balance": {"kind": "dcm", "force_difference": -0.1}})
    assert str(err.value) == "balance.force_difference: must be >= 0, got -0.1"
    with pytest.raises(SpecError) as err:
        load_walk(WALK, {"balance": {"kind": "dcm", "height_limit": 0.5}})
    assert str(err.value) == "balance.height_limit: must be <= 0.2, got 0.5"
