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
