"""The command line's progress display: counts, elapsed time, an estimate of what is left, and
plain lines at most every PLAIN_INTERVAL seconds when not on a terminal."""

from __future__ import annotations

import re

import pytest

from hsrwalk.cli import progress as prog


class Clock:
    """A monotonic clock the test moves by hand."""

    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


@pytest.fixture
def clock(monkeypatch):
    c = Clock()
    monkeypatch.setattr(prog.time, "monotonic", c)
    return c


def test_plain_lines_are_throttled_and_count(clock, capsys):
    """Off a terminal: the first count is printed at once, the next only 10 s later (with the
    stage's estimate: 3 of 12 walks in 30 s leaves 90 s), and a last line sums every stage."""
    with prog.Display("run-experiment", terminal=False) as d:
        d.stage("final walks (12)")
        d.walks(0, 12)
        clock.t += 5.0
        d.walks(1, 12)  # within 10 s of the last line: not printed
        clock.t += 25.0
        d.walks(3, 12)
        d.stage("robustness search, round 1 (4 walks)")
        clock.t += 10.0
        d.walks(4, 4)
    err = capsys.readouterr().err.splitlines()
    assert err == [
        "run-experiment: final walks (12): walks 0/12, 0:00:00 elapsed",
        "run-experiment: final walks (12): walks 3/12, 0:00:30 elapsed, about 0:01:30 left in "
        "this stage",
        "run-experiment: robustness search, round 1 (4 walks): walks 4/4, 0:00:40 elapsed",
        "run-experiment: done, 7 walks in 0:00:40",
    ]


def test_cached_walks_do_not_speed_up_the_estimate(clock):
    """Walks found in the cache (counted at the batch's start) are not timed: 10 cached, then 2
    fresh walks in 20 s leave 8 walks at 10 s each."""
    d = prog.Display("x", terminal=False)
    d.walks(10, 20)
    clock.t += 20.0
    d.walks(12, 20)
    assert d.left() == pytest.approx(80.0)


def test_no_estimate_before_a_walk_is_done(clock):
    """Nothing done yet: no estimate (rather than a division by zero or a made-up one)."""
    d = prog.Display("x", terminal=False)
    d.walks(0, 5)
    assert d.left() is None


def test_clock_format():
    """h:mm:ss, rounded to the second."""
    assert [prog._clock(s) for s in (0.4, 61.0, 3599.6, 3723.0)] == [
        "0:00:00", "0:01:01", "1:00:00", "1:02:03",
    ]  # fmt: skip
    assert re.fullmatch(r"\d+:\d\d:\d\d", prog._clock(1e5))
