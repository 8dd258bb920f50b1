"""Evaluation backends: serial, a local process pool, and Ray (local or a cluster by address).

Every backend evaluates a population and returns the evaluations in the population's order, so that
results never depend on the order in which workers finish. An evaluation that raises, or whose worker
dies, is retried once (on Ray, a lost worker or node up to three times); a last failure is scored as
an infeasible individual with the reason recorded, and the run goes on.
"""

from __future__ import annotations

import multiprocessing
import os
import threading
import time
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any, Literal, Protocol

import numpy as np

from hsrwalk.errors import BackendError, ClusterError
from hsrwalk.optim.problem import Evaluation, Problem, Vec, failed_evaluation, part_of

Backend = Literal["serial", "pool", "ray"]


class Evaluator(Protocol):
    """Evaluates populations of one problem."""

    workers: int

    def evaluate(
        self, problem: Problem, xs: Sequence[Vec], done: Callable[[], None] | None = None
    ) -> list[Evaluation]:
        """Evaluations of ``xs``, in order; ``done`` is called once per evaluation as it ends."""
        ...

    def close(self) -> None:
        """Release workers."""
        ...


def _run(problem: Problem, x: Vec) -> Evaluation:
    return problem.evaluate(np.asarray(x, dtype=float))


def _nothing() -> None:
    """The ``done`` of an evaluation nobody watches."""


def _describe(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0] if text else ''}".strip()


class SerialEvaluator:
    """Evaluate in this process, one individual after the other."""

    workers = 1

    def evaluate(
        self, problem: Problem, xs: Sequence[Vec], done: Callable[[], None] | None = None
    ) -> list[Evaluation]:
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
            if done is not None:
                done()
        return out

    def close(self) -> None:
        return None


#: How often a pool worker checks that its parent lives [s].
PARENT_POLL = 0.5


def watch_parent(parent: int, poll: float = PARENT_POLL) -> None:
    """Start a daemon thread that ends this process once ``parent`` (a pid) is no longer its
    parent: a pool worker outlives a parent killed by a signal (SIGTERM, SIGKILL), which cannot
    shut its pool down, and would go on walking with nobody to take its results."""

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(poll)
        os._exit(1)

    threading.Thread(target=watch, name="hsrwalk-parent-watch", daemon=True).start()


class PoolEvaluator:
    """A local process pool (spawned workers: no state shared with the parent; each ends when the
    parent dies, :func:`watch_parent`).

    Args:
        workers: Worker processes; default one per core.
    """

    def __init__(self, workers: int | None = None) -> None:
        self.workers = workers or os.cpu_count() or 1
        self._pool: ProcessPoolExecutor | None = None

    def _executor(self) -> ProcessPoolExecutor:
        if self._pool is None:
            self._pool = ProcessPoolExecutor(
                self.workers,
                mp_context=multiprocessing.get_context("spawn"),
                initializer=watch_parent,
                initargs=(os.getpid(),),
            )
        return self._pool

    def _restart(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)
        self._pool = None

    def evaluate(
        self, problem: Problem, xs: Sequence[Vec], done: Callable[[], None] | None = None
    ) -> list[Evaluation]:
        results: list[Evaluation | None] = [None] * len(xs)
        reasons = [""] * len(xs)
        pending = list(range(len(xs)))
        tick = done or _nothing
        for _attempt in range(2):
            if not pending:
                break
            pool = self._executor()
            futures: dict[int, Future[Evaluation]] = {
                i: pool.submit(_run, *part_of(problem, xs[i])) for i in pending
            }
            retry = []
            broken = False
            for i, fut in futures.items():
                try:
                    results[i] = fut.result()
                    tick()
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
        for _ in pending:
            tick()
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


def cluster_address(address: str | None = None) -> str | None:
    """The Ray cluster to connect to: ``address``, else ``RAY_ADDRESS``, else None (a local Ray)."""
    return address or os.environ.get("RAY_ADDRESS") or None


def package_runtime_env() -> dict[str, Any]:
    """The runtime environment that ships this process's ``hsrwalk`` package to every node.

    Ray uploads the package directory once per job and puts it first on the workers' ``sys.path``,
    so every node runs exactly the driver's code (whatever copy, if any, is installed there). The
    third-party dependencies (PyBullet, numpy, ...) must be installed on every node.
    """
    import hsrwalk

    return {
        "py_modules": [str(Path(hsrwalk.__file__).resolve().parent)],
        "excludes": ["__pycache__", "*.pyc"],
    }


def _connect(ray: Any, address: str | None, workers: int) -> None:
    """``ray.init`` a local Ray (``address`` None) or connect to a cluster, with one-line errors."""
    kwargs: dict[str, Any] = {
        "include_dashboard": False,
        "log_to_driver": False,
        "configure_logging": False,
    }
    if address is None:
        ray.init(num_cpus=workers, **kwargs)
        return
    from ray.exceptions import AuthenticationError

    _check_reachable(address)
    try:
        ray.init(address=address, runtime_env=package_runtime_env(), **kwargs)
    except AuthenticationError as exc:  # token authentication: Ray's own fix, on one line
        raise ClusterError(f"ray cluster {address}: {_one_line(exc)}") from None
    except (ConnectionError, TimeoutError, ValueError) as exc:
        raise ClusterError(f"ray cluster {address}: cannot connect: {_one_line(exc)}") from None


def _check_reachable(address: str, timeout: float = 10.0) -> None:
    """Fail fast when nothing listens at a ``HOST:PORT`` (or ``ray://HOST:PORT``) address: Ray
    itself retries for minutes. Other forms (``auto``) are left to Ray."""
    import socket

    host, sep, port = address.removeprefix("ray://").rpartition(":")
    if not sep or not port.isdigit() or not host:
        return
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=timeout).close()
    except OSError as exc:
        raise ClusterError(
            f"ray cluster {address}: cannot connect: {exc.strerror or type(exc).__name__} "
            "(is `ray start --head` running there, and the port open?)"
        ) from None


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split())


class RayEvaluator:
    """Ray tasks, on an existing cluster (``address`` or ``RAY_ADDRESS``) or a local Ray.

    Connecting to a cluster ships the package by :func:`package_runtime_env`, and authenticates as
    Ray documents: with token authentication on (Ray's default), the token is read from
    ``RAY_AUTH_TOKEN``, the file ``RAY_AUTH_TOKEN_PATH`` names, or ``~/.ray/auth_token``. A lost worker
    or node is retried by Ray (:data:`SYSTEM_RETRIES` times: one lost node can take several
    attempts); an evaluation that raises is retried once, as on the other backends.

    Args:
        address: Cluster address (``"HOST:PORT"`` of ``ray start --head``, ``"ray://HOST:10001"``
            or ``"auto"``); None: ``RAY_ADDRESS``, else a local Ray started here.
        workers: CPUs for a local Ray; default one per core.

    Raises:
        ClusterError: The cluster cannot be reached, or refused the token.
    """

    #: Ray's retries of a task whose worker process or node was lost.
    SYSTEM_RETRIES = 3

    def __init__(self, address: str | None = None, workers: int | None = None) -> None:
        try:
            import ray
        except ImportError:
            raise BackendError(
                "backend 'ray' needs the ray extra: pip install -e '.[ray]'"
            ) from None
        self._ray = ray
        self.workers = workers or os.cpu_count() or 1
        self.address = cluster_address(address)
        self._started = False
        if not ray.is_initialized():
            _connect(ray, self.address, self.workers)
            self._started = True
        self._task = ray.remote(max_retries=self.SYSTEM_RETRIES, retry_exceptions=False)(_run)

    def evaluate(
        self, problem: Problem, xs: Sequence[Vec], done: Callable[[], None] | None = None
    ) -> list[Evaluation]:
        ray = self._ray
        tick = done or _nothing
        ref = ray.put(problem)
        results: list[Evaluation | None] = [None] * len(xs)
        reasons = [""] * len(xs)
        pending = list(range(len(xs)))
        for _attempt in range(2):
            refs = {i: self._task.remote(ref, xs[i]) for i in pending}
            pending = []
            for i, r in refs.items():
                try:
                    results[i] = ray.get(r)
                    tick()
                except ray.exceptions.RayTaskError as exc:  # the evaluation raised: once more
                    reasons[i] = _describe(exc.cause if exc.cause is not None else exc)
                    pending.append(i)
                except ray.exceptions.RayError as exc:  # lost after Ray's own retries
                    reasons[i] = f"worker lost: {_describe(exc)}"
                    tick()
            if not pending:
                break
        for _ in pending:
            tick()
        return [
            r
            if r is not None
            else failed_evaluation(f"failed twice: {reasons[i]}", problem.n_eq, problem.n_ineq)
            for i, r in enumerate(results)
        ]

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
    raise BackendError(f"backend: must be one of serial, pool, ray, got {backend!r}")
