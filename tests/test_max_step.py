"""The maximum-step grid search: bisection and stepping find the same boundary."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.experiment.max_step import GridSearch, worked


def _run(search: GridSearch, limit: float) -> GridSearch:
    while (s := search.propose()) is not None:
        search.tell(s, s <= limit + 1e-12)
    return search


@given(st.floats(0.0, 0.2))
def test_bisect_and_stepped_agree(limit):
    """On a monotone predicate both methods return the largest grid point <= the limit."""
    a = _run(GridSearch(0.01, 0.16, 0.001, "bisect"), limit)
    b = _run(GridSearch(0.01, 0.16, 0.001, "stepped"), limit)
    expected = (
        math.nan
        if limit < 0.01
        else min(0.01 + math.floor((limit - 0.01) / 0.001 + 1e-9) * 0.001, 0.16)
    )
    for s in (a, b):
        if math.isnan(expected):
            assert math.isnan(s.result)
        else:
            assert s.result == pytest.approx(expected, abs=1e-9)
    assert len(a.trials) <= 9  # log2(151) rounds


def test_capped_when_everything_works():
    """A robot that walks the largest step searched reports capped = True."""
    s = _run(GridSearch(0.01, 0.05, 0.01), 1.0)
    assert s.result == pytest.approx(0.05) and s.capped


def test_worked_means_completed():
    """Only a completed walk counts: singularity, fall, blow-up and errors do not."""
    assert worked({"outcome": "completed"})
    for o in ("singularity", "fall", "blowup", "infeasible", "error"):
        assert not worked({"outcome": o})
