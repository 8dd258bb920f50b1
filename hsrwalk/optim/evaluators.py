"""Evaluation backends: serial, a local process pool, and Ray (local or a cluster by address).

Every backend evaluates a population and returns the evaluations in the population's order, so that
results never depend on the order in which workers finish. An evaluation that raises, or whose worker
dies, is retried once; a second failure is scored as an infeasible individual with the reason
recorded, and the run goes on.
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Literal, Protocol

import numpy as np

from hsrwalk.errors import HsrwalkError
from hsrwalk.optim.problem import Evaluation, Problem, Vec, failed_evaluation

Backend = Literal["serial", "pool", "ray"]


class Evaluator(Protocol):
    """Evaluates populations of one problem."""

    workers: int

    def evaluate(self, problem: Problem, xs: Sequence[Vec]) -> list[Evaluation]:
        """Evaluations of ``xs``, in order."""
        ...

    def close(self) -> None:
        """Release workers."""
        ...


def _run(problem: Problem, x: Vec) -> Evaluation:
    return problem.evaluate(np.asarray(x, dtype=float))


def _describe(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0] if text else ''}".strip()


class SerialEvaluator:
    """Evaluate in this process, one individual after the other."""

    workers = 1

    def evaluate(self, problem: Problem, xs: Sequence[Vec]) -> list[Evaluation]:
        out = []
        for x in xs:
            result: Evaluation | None = None
            reason = ""
            for _ in range(2):
                try:
                    result = _run(problem, x)
                    break
                except Exception as exc:  # a raising evaluation is retried once, then scored
                    reason = _describe(exc)
            out.append(
                result or failed_evaluation(f"raised twice: {reason}", problem.n_eq, problem.n_ineq)
            )
        return out

    def close(self) -> None:
        return None


class PoolEvaluator:
    """A local process pool (spawned workers: no state shared with the parent).

    Args:
        workers: Worker processes; default one per core.
    """

    def __init__(self, workers: int | None = None) -> None:
        self.workers = workers or os.cpu_count() or 1
        self._pool: ProcessPoolExecutor | None = None

    def _executor(self) -> ProcessPoolExecutor:
        if self._pool is None:
            self._pool = ProcessPoolExecutor(
                self.workers, mp_context=multiprocessing.get_context("spawn")
            )
        return self._pool

    def _restart(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)
        self._pool = None

    def evaluate(self, problem: Problem, xs: Sequence[Vec]) -> list[Evaluation]:
        results: list[Evaluation | None] = [None] * len(xs)
        reasons = [""] * len(xs)
        pending = list(range(len(xs)))
        for _attempt in range(2):
            if not pending:
                break
            pool = self._executor()
            futures: dict[int, Future[Evaluation]] = {
                i: pool.submit(_run, problem, xs[i]) for i in pending
            }
            retry = []
            broken = False
            for i, fut in futures.items():
                try:
                    results[i] = fut.result()
                except BrokenProcessPool as exc:
                    reasons[i] = f"worker died: {_describe(exc)}"
                    broken = True
                    retry.append(i)
                except Exception as exc:
                    reasons[i] = _describe(exc)
                    retry.append(i)
            if broken:
                self._restart()
            pending = retry
        return [
            r
            if r is not None
            else failed_evaluation(f"failed twice: {reasons[i]}", problem.n_eq, problem.n_ineq)
            for i, r in enumerate(results)
        ]

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None


class RayEvaluator:
    """Ray tasks, on an existing cluster (``address``) or a local one started on demand.

    Args:
        address: Cluster address (e.g. ``"ray://head:10001"`` or ``"auto"``); None starts a local Ray.
        workers: CPUs for a local Ray; default one per core.
    """

    def __init__(self, address: str | None = None, workers: int | None = None) -> None:
        try:
            import ray
        except ImportError:
            raise HsrwalkError(
                "backend 'ray' needs the ray extra: pip install -e '.[ray]'"
            ) from None
        self._ray = ray
        self.workers = workers or os.cpu_count() or 1
        self._started = False
        if not ray.is_initialized():
            kwargs: dict[str, Any] = {
                "include_dashboard": False,
                "log_to_driver": False,
                "configure_logging": False,
            }
            if address is None:
                kwargs["num_cpus"] = self.workers
            ray.init(address=address, **kwargs)
            self._started = True
        self._task = ray.remote(max_retries=1, retry_exceptions=True)(_run)

    def evaluate(self, problem: Problem, xs: Sequence[Vec]) -> list[Evaluation]:
        ray = self._ray
        ref = ray.put(problem)
        refs = [self._task.remote(ref, x) for x in xs]
        out = []
        for r in refs:
            try:
                out.append(ray.get(r))
            except Exception as exc:  # retried once by Ray already
                out.append(
                    failed_evaluation(
                        f"failed twice: {_describe(exc)}", problem.n_eq, problem.n_ineq
                    )
                )
        return out

    def close(self) -> None:
        if self._started and self._ray.is_initialized():
            self._ray.shutdown()
            self._started = False


def make_evaluator(
    backend: str, workers: int | None = None, address: str | None = None
) -> Evaluator:
    """The evaluator for ``backend`` (``serial``, ``pool`` or ``ray``)."""
    if backend == "serial":
        return SerialEvaluator()
    if backend == "pool":
        return PoolEvaluator(workers)
    if backend == "ray":
        return RayEvaluator(address, workers)
    raise HsrwalkError(f"backend: must be one of serial, pool, ray, got {backend!r}")
