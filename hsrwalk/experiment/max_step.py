"""The paper's maximum step length: raise S until the knee-stretch singularity occurs or the robot falls.

Step lengths are searched on the grid S_k = low + k * resolution. A step "works" when the walk
completes all its steps without falling and without the singularity. :class:`GridSearch` proposes
one step length at a time and is told whether it worked, so that many searches (conditions,
repeats) advance together, one parallel round per proposal, with results that do not depend on the
number of workers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field


@dataclass
class GridSearch:
    """Largest working step length on a grid, by bisection or by stepping up.

    Attributes:
        low: First grid point [m].
        high: Last grid point (at most) [m].
        resolution: Grid spacing [m].
        method: ``"bisect"`` or ``"stepped"``.
        trials: (step length [m], worked) in the order tested.
    """

    low: float
    high: float
    resolution: float
    method: str = "bisect"
    trials: list[tuple[float, bool]] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.n = math.floor((self.high - self.low) / self.resolution + 1e-9)
        self._ok = -1  # largest grid index known to work
        self._fail = self.n + 1  # smallest grid index known to fail

    def point(self, k: int) -> float:
        """Grid point k [m] (rounded to 1e-9 m, so that equal steps give equal specs)."""
        return round(self.low + k * self.resolution, 9)

    def propose(self) -> float | None:
        """The next step length to test, or None when the search is over."""
        if self._fail - self._ok <= 1:
            return None
        if self.method == "stepped":
            return self.point(self._ok + 1)
        return self.point((self._ok + self._fail) // 2)

    def tell(self, step: float, worked: bool) -> None:
        """Record the outcome of the walk at ``step``."""
        k = round((step - self.low) / self.resolution)
        self.trials.append((step, worked))
        if worked:
            self._ok = max(self._ok, k)
        else:
            self._fail = min(self._fail, k)

    @property
    def best_index(self) -> int:
        """The largest grid index known to work (-1 for none)."""
        return self._ok

    @property
    def result(self) -> float:
        """The largest working step [m]; NaN when even ``low`` fails."""
        return self.point(self._ok) if self._ok >= 0 else math.nan

    @property
    def capped(self) -> bool:
        """Whether even the last grid point worked (the maximum is at least ``high``)."""
        return self._ok == self.n


def worked(metrics: dict[str, object]) -> bool:
    """A walk works when it completed: no fall, no blow-up, no singularity, no error."""
    return metrics.get("outcome") == "completed"


@dataclass
class ReplicatedSearch:
    """The largest grid step that at least ``fraction`` of ``n`` replicates complete, and each
    replicate's own maximum step.

    [Reconstructed: the paper raised S on its one robot.] First the grid is bisected (or stepped)
    on replicate 0 alone. Then every replicate walks at the step found, and the window of steps
    walked by all replicates grows one grid point down until all of them complete its lowest step,
    and one grid point up until none completes its highest. When each replicate's success falls
    with the step length (the assumption bisection already makes), every replicate's maximum step
    lies in that window, at far fewer walks than a search per replicate.

    Where outcomes are not monotone (a replicate that falls at random steps, whatever their
    length), the window would grow down to the grid's ``low`` one grid point per round:
    ``window`` bounds how many grid points it may grow below replicate 0's maximum. A window
    that stopped there with a replicate still failing its lowest step is :attr:`truncated`; the
    maxima then hold within the window only (a replicate that completed none of it is NaN).

    Attributes:
        nominal: The search on replicate 0.
        n: Replicates.
        fraction: Completed fraction a step needs.
        window: Grid points the window may grow below replicate 0's maximum (None: down to
            ``low``).
        completed: Per tested grid index, the replicates that completed it (index -> replicate ->
            completed).
        outcomes: Per tested grid index, each replicate's walk outcome (index -> replicate ->
            ``completed``, ``fall``, ``singularity``, ...; as told).
    """

    nominal: GridSearch
    n: int
    fraction: float = 0.9
    window: int | None = None
    completed: dict[int, dict[int, bool]] = field(default_factory=dict)
    outcomes: dict[int, dict[int, str]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self._lo: int | None = None  # lowest and highest grid index walked by every replicate
        self._hi = -1

    def _index(self, step: float) -> int:
        return round((step - self.nominal.low) / self.nominal.resolution)

    def _frac(self, k: int) -> float:
        done = self.completed.get(k, {})
        return sum(done.values()) / self.n if len(done) == self.n else math.nan

    def _next_index(self) -> int | None:
        """The grid index the window needs next, or None when it is complete."""
        if self._lo is None:
            return max(self.nominal.best_index, 0)
        if self._frac(self._lo) < 1.0 and self._lo > self._floor():
            return self._lo - 1
        if self._frac(self._hi) > 0.0 and self._hi < self.nominal.n:
            return self._hi + 1
        return None

    def _floor(self) -> int:
        """The lowest grid index the window may reach."""
        if self.window is None:
            return 0
        return max(0, max(self.nominal.best_index, 0) - self.window)

    @property
    def truncated(self) -> bool:
        """Whether the window stopped at its floor above ``low`` with a replicate still
        failing its lowest step (the maxima below it unknown)."""
        lo = self._lo
        return lo is not None and lo > 0 and lo == self._floor() and self._frac(lo) < 1.0

    def propose(self) -> list[tuple[float, int]] | None:
        """The (step [m], replicate) walks to run next, or None when the search is over."""
        step = self.nominal.propose()
        if step is not None:
            return [(step, 0)]
        while (k := self._next_index()) is not None:
            seen = self.completed.get(k, {})
            todo = [r for r in range(self.n) if r not in seen]
            if todo:
                return [(self.nominal.point(k), r) for r in todo]
            self._grow(k)  # every replicate already walked it
        return None

    def _grow(self, k: int) -> None:
        self._lo = k if self._lo is None else min(self._lo, k)
        self._hi = max(self._hi, k)

    def tell(self, step: float, replicate: int, worked: bool, outcome: str = "") -> None:
        """Record one walk's outcome (tell every walk of a proposal, then propose again);
        ``outcome`` says how it ended (see :meth:`bound_by`)."""
        k = self._index(step)
        self.outcomes.setdefault(k, {})[replicate] = outcome
        bisecting = self.nominal.propose() is not None
        if bisecting:
            self.nominal.tell(step, worked)
        self.completed.setdefault(k, {})[replicate] = worked
        if not bisecting and len(self.completed[k]) == self.n:
            self._grow(k)

    def _passing(self) -> int:
        """Largest grid index below which every tested index has enough replicates (-1: none)."""
        ok = -1 if self._lo is None or self._frac(self._lo) < self.fraction else self._lo
        for k in range(ok + 1, self._hi + 1):
            if not self._frac(k) >= self.fraction:
                break
            ok = k
        return ok

    @property
    def result(self) -> float:
        """The largest step that enough replicates complete [m]; NaN when even ``low`` fails."""
        ok = self._passing()
        return self.nominal.point(ok) if ok >= 0 else math.nan

    @property
    def capped(self) -> bool:
        """Whether the last grid point itself passed (the maximum is at least ``high``)."""
        return self._passing() == self.nominal.n

    def per_replicate(self) -> list[float]:
        """Each replicate's maximum step: the largest step of the window it completed [m] (NaN
        when it completed none)."""
        out = []
        for r in range(self.n):
            ks = [k for k, d in self.completed.items() if d.get(r) and len(d) == self.n]
            out.append(self.nominal.point(max(ks)) if ks else math.nan)
        return out

    def bound_by(self) -> list[str]:
        """What ends each replicate's maximum step: the outcome of its walk one grid step above
        it (``singularity``: the knee-stretch singularity, a property of the planned motion's
        kinematics; ``fall``: the robot's balance), ``capped`` when its maximum is the grid's
        last step, '' when that walk was not told its outcome."""
        out = []
        for r, best in enumerate(self.per_replicate()):
            if best == self.nominal.point(self.nominal.n):
                out.append("capped")
                continue
            k = 0 if math.isnan(best) else self._index(best) + 1
            out.append(self.outcomes.get(k, {}).get(r, ""))
        return out

    def fractions(self) -> dict[float, float]:
        """Completed fraction at every step walked by all replicates [m -> 1]."""
        return {
            self.nominal.point(k): self._frac(k)
            for k in sorted(self.completed)
            if len(self.completed[k]) == self.n
        }

    def non_monotone(self) -> list[int]:
        """The replicates whose outcomes are not monotone (one completed a grid step above one it
        failed): the assumption of the search fails for them, and their maxima are suspect."""
        out = []
        for r in range(self.n):
            walked = sorted((k, d[r]) for k, d in self.completed.items() if r in d)
            failed = [k for k, ok in walked if not ok]
            if failed and any(ok and k > failed[0] for k, ok in walked):
                out.append(r)
        return out
