"""The maximum-step grid search: bisection and stepping find the same boundary."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.experiment.max_step import GridSearch, ReplicatedSearch, worked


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


# ----- the replicated search ------------------------------------------------------------------


def _search(
    maxima: list[int], fraction: float, method: str = "bisect"
) -> tuple[ReplicatedSearch, int]:
    """Search a 0..40 grid (1 mm) where replicate r completes every grid index <= maxima[r]."""
    s = ReplicatedSearch(GridSearch(0.01, 0.05, 0.001, method), len(maxima), fraction)
    walks = 0
    while (asks := s.propose()) is not None:
        assert asks, "a proposal is never empty"
        for step, r in asks:
            walks += 1
            s.tell(step, r, round((step - 0.01) / 0.001) <= maxima[r])
    return s, walks


@given(st.lists(st.integers(-1, 40), min_size=1, max_size=10), st.sampled_from([0.5, 0.9, 1.0]))
def test_replicated_search_is_exact(maxima, fraction):
    """With monotone outcomes the result is the largest grid step that at least the fraction of
    replicates complete, and each replicate's maximum is its own (NaN when it completes none)."""
    s, _ = _search(maxima, fraction)
    n = len(maxima)
    ok = [k for k in range(41) if sum(m >= k for m in maxima) >= fraction * n]
    expected = 0.01 + 0.001 * max(ok) if ok else math.nan
    assert (math.isnan(s.result) and math.isnan(expected)) or s.result == pytest.approx(expected)
    for r, m in enumerate(maxima):
        got = s.per_replicate()[r]
        assert math.isnan(got) if m < 0 else got == pytest.approx(0.01 + 0.001 * m)
    assert s.capped == (bool(ok) and max(ok) == 40)


def test_replicated_search_is_cheap():
    """Eight replicates whose maxima lie within 2 mm cost the bisection plus three steps of all
    replicates, not a search per replicate."""
    s, walks = _search([20, 21, 22, 20, 21, 22, 20, 21], 0.9)
    assert s.result == pytest.approx(0.03)
    assert walks <= len(s.nominal.trials) + 4 * 8
    assert s.fractions() == pytest.approx({0.03: 1.0, 0.031: 5 / 8, 0.032: 2 / 8, 0.033: 0.0})


def test_window_stops_a_search_that_random_failures_would_drag_to_low():
    """A replicate that fails at every step (a fall at random) would pull the window down to
    ``low`` one grid point per round; ``window`` stops it that many points below replicate 0's
    maximum, and the search says it was truncated."""
    s = ReplicatedSearch(GridSearch(0.01, 0.05, 0.001), 3, 0.5, window=5)
    while (asks := s.propose()) is not None:
        for step, r in asks:
            k = round((step - 0.01) / 0.001)
            s.tell(step, r, k <= 30 and r < 2)
    assert min(s.fractions()) == pytest.approx(0.035)  # grid index 30 - 5
    assert s.truncated
    assert s.result == pytest.approx(0.04)
    assert s.per_replicate()[:2] == pytest.approx([0.04, 0.04])
    assert math.isnan(s.per_replicate()[2])
    unbounded, _ = _search([30, 30], 1.0)
    assert not unbounded.truncated


def test_common_step_skips_conditions_without_a_maximum():
    """The common step is the smallest maximum over the conditions that have one, whatever their
    order (a NaN maximum neither wins nor hides the others); NaN when none has one."""
    from hsrwalk.experiment.run import common_of

    assert common_of({"a": math.nan, "b": 0.05, "c": 0.04}) == 0.04
    assert common_of({"b": 0.05, "a": math.nan}) == 0.05
    assert math.isnan(common_of({"a": math.nan}))


def test_walk_at_nominal_takes_replicate_0s_maximum():
    """``walk_at: nominal`` starts the protocols from replicate 0's maximum (the nominal robot's,
    found by its bisection), ``replicates`` from the step the fraction of them complete."""
    from hsrwalk.experiment.run import protocol_maxima
    from hsrwalk.spec.experiment import MaxStepSpec

    s, _ = _search([30, 20, 25, 22], 0.75)
    assert s.nominal.result == pytest.approx(0.04)
    assert s.result == pytest.approx(0.032)
    spec = MaxStepSpec(low=0.01, high=0.05, resolution=0.001)
    assert protocol_maxima(spec, {"k": s}) == {"k": pytest.approx(0.032)}
    nominal = spec.model_copy(update={"walk_at": "nominal"})
    assert protocol_maxima(nominal, {"k": s}) == {"k": pytest.approx(0.04)}
