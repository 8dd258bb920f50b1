"""The pattern recorder: the MWPG's own samples and states, recorded in any chunks, and where it
could not plan."""

from __future__ import annotations

import numpy as np
import pytest

from hsrwalk.errors import InfeasibleCommandError
from hsrwalk.gait.kernels import SAMPLE
from hsrwalk.gait.mwpg import PHASES, Command, Mwpg
from hsrwalk.gait.tape import PatternRecorder

ZC = 0.2395


def _pattern(step: float = 0.04, margin: float = 0.005) -> Mwpg:
    return Mwpg(Command(step, 0.07, 0.1, 0.8, 0.4), ZC, 0.10, 0.06, zmp_margin=margin,
                vertical=lambda s: 0.0)  # fmt: skip


def test_rows_are_the_mwpgs_samples():
    """Each recorded row holds the sample Mwpg.next() returns (time, phase, support, step, progress,
    COM, its velocity, ZMP, both soles, swing) and the state before it holds the pattern's phase,
    phase time, time and time left before that call, exactly; the run ends when the pattern does."""
    rec, ref = PatternRecorder(_pattern(), 5000), _pattern()
    rec.extend(5000)
    assert rec.complete and rec.failed is None
    side = {"left": 0, "right": 1, "both": 2, None: 2}
    for k in range(rec.n):
        before = [PHASES.index(ref.phase), ref.phase_time, ref.t, ref.time_left]
        smp = ref.next()
        want = (
            smp.t, PHASES.index(smp.phase), side[smp.support], smp.step, smp.progress,
            [*smp.com[:2]], [*smp.com_vel[:2]], [*smp.zmp[:2]],
            [([*smp.left.pos], smp.left.yaw), ([*smp.right.pos], smp.right.yaw)],
            side[smp.swing],
        )  # fmt: skip
        assert rec.before[k].tolist() == tuple(before)
        assert rec.samples[k].tobytes() == np.array(want, dtype=SAMPLE).tobytes()
    assert ref.done
    assert rec.end == (PHASES.index("rest"), ref.step)


def test_chunks_record_the_same_run():
    """Recording in chunks of 7 samples gives the same arrays as recording at once."""
    whole, chunks = PatternRecorder(_pattern(), 5000), PatternRecorder(_pattern(), 5000)
    whole.extend(5000)
    while not chunks.complete:
        chunks.extend(chunks.n + 7)
    assert chunks.n == whole.n
    assert np.array_equal(chunks.samples[: whole.n], whole.samples[: whole.n])
    assert np.array_equal(chunks.before[: whole.n], whole.before[: whole.n])


def test_a_command_it_cannot_plan_ends_the_run():
    """A margin that leaves no allowable ZMP area: the recorder stops at the sample whose planning
    raises, keeps the exception's message, a NaN time in its row, and the pattern's state after the failure."""
    rec = PatternRecorder(_pattern(margin=0.034), 5000)
    rec.extend(5000)
    ref = _pattern(margin=0.034)
    with pytest.raises(InfeasibleCommandError) as exc:
        for _ in range(rec.n):
            ref.next()
    assert rec.complete and rec.failed == str(exc.value)
    assert np.isnan(rec.samples[rec.n - 1]["t"])
    assert rec.end == (PHASES.index(ref.phase), ref.step)


def test_at_most_n_max_samples():
    """The recorder never records more than n_max samples, and is then complete."""
    rec = PatternRecorder(_pattern(), 50)
    rec.extend(10_000)
    assert rec.n == 50 and rec.complete
