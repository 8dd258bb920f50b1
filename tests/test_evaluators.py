"""The local pool's workers end with their parent: a parent killed by a signal cannot shut its
pool down, and a worker must not go on computing for nobody."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

ORPHAN = """
import os, sys, time
from hsrwalk.optim.evaluators import PoolEvaluator
pool = PoolEvaluator(1)._executor()
pool.submit(time.sleep, 60)
while not pool._processes:
    time.sleep(0.05)
print(next(iter(pool._processes)), flush=True)
time.sleep(1.0)
os._exit(0)  # as a SIGKILL would: no shutdown
"""


def _alive(pid: int) -> bool:
    """Whether ``pid`` runs (a zombie waiting for its reaper counts as ended)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, IndexError):
        return False
    return state != "Z"


def test_worker_ends_when_its_parent_is_killed():
    """A worker busy with a 60 s task ends within 5 s of its parent's death without shutdown."""
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1])}
    out = subprocess.run(
        [sys.executable, "-c", ORPHAN], capture_output=True, text=True, env=env, timeout=60
    )
    worker = int(out.stdout.split()[0])
    deadline = time.monotonic() + 5.0
    while _alive(worker) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not _alive(worker)


def test_a_pool_ships_one_walk_per_task():
    """A batch of walks is cut down to the one walk a task evaluates (its spec alone, index 0),
    with the same metrics as the whole batch's evaluation of that index; other problems are
    shipped whole."""
    import numpy as np

    from hsrwalk.experiment.tasks import BranchTasks, WalkTasks
    from hsrwalk.optim.problem import part_of
    from hsrwalk.spec.walk import load_walk

    from .conftest import ROOT

    walk = load_walk(ROOT / "experiments" / "walk.yaml", {"gait.n_steps": 1})
    other = walk.model_copy(update={"seed": 3})
    batch = WalkTasks((walk, other), (None, None), (False, False))
    one, x = part_of(batch, np.array([1.0]))
    assert isinstance(one, WalkTasks) and one.specs == (other,) and list(x) == [0.0]
    assert one.evaluate(x).info == batch.evaluate(np.array([1.0])).info
    groups = BranchTasks(((walk,), (other, walk)))
    g, x = part_of(groups, np.array([1.0]))
    assert isinstance(g, BranchTasks) and g.groups == ((other, walk),) and list(x) == [0.0]
    plain = object()
    assert part_of(plain, np.array([2.0]))[0] is plain  # type: ignore[arg-type]
