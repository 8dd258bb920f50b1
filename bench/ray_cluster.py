"""A Ray cluster on loopback, started as a user would (``ray start``), and what a second node buys.

:class:`LoopbackCluster` starts a head on 127.0.0.2 and a worker node on 127.0.0.3 (two loopback
addresses, so that the nodes are told apart as on two machines), each ``ray start --block`` in a
process group of its own, with token authentication on and the token in a file of its own
(``RAY_AUTH_TOKEN_PATH``; ``~/.ray`` is left alone). It is stopped by those process groups, never
by ``ray stop``, which would stop every Ray of the machine. The test suite and the bench use it.

:func:`run` (``python -m bench --only ray_cluster``) measures, on one machine, a batch of walks
through the cluster with the head alone (1 CPU) and with the worker node too (1 + 1 CPUs), against
the same batch serially in this process.
"""

from __future__ import annotations

import contextlib
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

RAY = str(Path(sys.executable).with_name("ray"))
HEAD_IP, WORKER_IP = "127.0.0.2", "127.0.0.3"


def free_port() -> int:
    """A TCP port free on loopback now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def wait_for(pred: Callable[[], bool], timeout: float, what: str) -> None:
    """Poll ``pred`` until true; TimeoutError naming ``what`` after ``timeout`` seconds."""
    t0 = time.time()
    while not pred():
        if time.time() - t0 > timeout:
            raise TimeoutError(what)
        time.sleep(0.2)


def _stat(pid: str) -> list[str]:
    """Fields of /proc/PID/stat after the command name (state first, pgid third)."""
    return (Path("/proc") / pid / "stat").read_text().rsplit(")", 1)[1].split()


class LoopbackCluster:
    """A head and a (re)startable worker node with one CPU each.

    Args:
        worker: Start the worker node too.
    """

    def __init__(self, worker: bool = True) -> None:
        self.dir = Path(tempfile.mkdtemp(prefix="hsr-ray-", dir="/tmp"))  # short: socket paths
        token = self.dir / "auth_token"
        token.write_text(secrets.token_hex(32))  # what `ray get-auth-token --generate` makes
        token.chmod(0o600)
        self.env = {
            **{k: v for k, v in os.environ.items() if k != "RAY_ADDRESS"},
            "RAY_AUTH_MODE": "token",
            "RAY_AUTH_TOKEN_PATH": str(token),
            "RAY_USAGE_STATS_ENABLED": "0",
            "RERUN_ANALYTICS": "0",
        }
        self.port = free_port()
        self.address = f"{HEAD_IP}:{self.port}"
        self.groups: dict[str, subprocess.Popen[bytes]] = {}
        self.seen: set[int] = set()  # every process killed, to check that all are gone
        try:
            self._start("head", "--head", f"--port={self.port}", f"--node-ip-address={HEAD_IP}",
                        "--include-dashboard=false", f"--dashboard-port={free_port()}",
                        f"--ray-client-server-port={free_port()}", f"--temp-dir={self.dir / 'ray'}")  # fmt: skip
            wait_for(self._head_up, 120, f"the head: see {self.dir}/head.log")
            if worker:
                self.start_worker()
        except BaseException:
            self.stop()
            raise

    def _start(self, name: str, *args: str) -> None:
        with open(self.dir / f"{name}.log", "ab") as log:
            self.groups[name] = subprocess.Popen(
                [RAY, "start", "--block", "--num-cpus=1", "--disable-usage-stats",
                 f"--dashboard-agent-listen-port={free_port()}", *args],
                env=self.env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
            )  # fmt: skip

    def _head_up(self) -> bool:
        with socket.socket() as s:
            s.settimeout(1)
            return s.connect_ex((HEAD_IP, self.port)) == 0

    def nodes(self) -> int:
        """Alive nodes, from ``ray status``."""
        r = subprocess.run([RAY, "status", f"--address={self.address}"], env=self.env,
                           capture_output=True, text=True, timeout=60)  # fmt: skip
        return r.stdout.split("Pending:")[0].count(" node_") if r.returncode == 0 else 0

    def start_worker(self) -> None:
        """Start the worker node and wait until the cluster has both nodes."""
        self._start("worker", f"--address={self.address}", f"--node-ip-address={WORKER_IP}")
        wait_for(lambda: self.nodes() == 2, 120, f"two nodes: see {self.dir}/worker.log")

    def processes(self, name: str | None = None) -> list[int]:
        """Live (not zombie) processes of ``name``'s node (default: both): its ``ray start``, that
        one's process group, and every descendant of these (Ray's workers are sessions of their
        own, children of the raylet)."""
        roots = {self.groups[n].pid for n in ([name] if name else list(self.groups))}
        table: dict[int, tuple[str, int, int]] = {}  # pid: state, ppid, pgid
        for proc in Path("/proc").glob("[0-9]*"):
            with contextlib.suppress(OSError, IndexError, ValueError):
                f = _stat(proc.name)
                table[int(proc.name)] = (f[0], int(f[1]), int(f[2]))
        mine = {pid for pid, (_, _, pgid) in table.items() if pid in roots or pgid in roots}
        grew = True
        while grew:
            more = {pid for pid, (_, ppid, _) in table.items() if ppid in mine} - mine
            mine |= more
            grew = bool(more)
        return sorted(pid for pid in mine if table[pid][0] != "Z")

    def alive(self) -> list[int]:
        """Which of the processes this cluster ever ran are still alive."""
        return [pid for pid in sorted(self.seen) if _alive(pid)]

    def worker_busy(self) -> bool:
        """Whether a process of the worker node is running an evaluation now."""
        for pid in self.processes("worker"):
            with contextlib.suppress(OSError):
                if Path(f"/proc/{pid}/cmdline").read_bytes().startswith(b"ray::_run"):
                    return True
        return False

    def kill(self, name: str) -> None:
        """SIGKILL ``name``'s node: every one of its processes (see :meth:`processes`)."""
        pids = self.processes(name)
        self.seen.update(pids)
        for pid in pids:
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)
        self.groups.pop(name).wait(timeout=30)

    def stop(self) -> None:
        """Stop every process this cluster started (worker node, then head), by pid."""
        for name in ("worker", "head"):
            if name in self.groups:
                self.kill(name)
        shutil.rmtree(self.dir, ignore_errors=True)


def _alive(pid: int) -> bool:
    try:
        return _stat(str(pid))[0] != "Z"
    except (OSError, IndexError):
        return False


def _timed_batch(address: str | None, env: dict[str, str], n: int) -> dict[str, float]:
    """In a fresh driver process: connect, warm up with 2 walks, then time ``n`` walks [s]."""
    code = (
        "import json, sys, time\n"
        "from bench.performance import _batch\n"
        "from hsrwalk.optim.evaluators import make_evaluator\n"
        "addr, n = sys.argv[1], int(sys.argv[2])\n"
        "t0 = time.perf_counter()\n"
        "ev = make_evaluator('serial') if addr == '-' else make_evaluator('ray', address=addr)\n"
        "t1 = time.perf_counter()\n"
        "warm = _batch(ev, 2)\n"
        "t = _batch(ev, n)\n"
        "ev.close()\n"
        "print(json.dumps({'connect_s': t1 - t0, 'warm_s': warm, 'batch_s': t}))\n"
    )
    root = Path(__file__).resolve().parents[1]
    r = subprocess.run([sys.executable, "-c", code, address or "-", str(n)], env=env, cwd=root,
                       capture_output=True, text=True, timeout=1800, check=True)  # fmt: skip
    import json

    out: dict[str, float] = json.loads(r.stdout.strip().splitlines()[-1])
    return out


def run(n: int = 8) -> dict[str, Any]:
    """A batch of ``n`` seven-step walks: serial, one cluster node, two cluster nodes (1 CPU each).

    ``ray_cluster_overhead`` is one node's time over the serial time (the cost of going through the
    cluster); ``ray_cluster_speedup`` is one node's time over two nodes' (what the second node buys).
    """
    cluster = LoopbackCluster(worker=False)
    try:
        serial = _timed_batch(None, cluster.env, n)
        one = _timed_batch(cluster.address, cluster.env, n)
        t0 = time.perf_counter()
        cluster.start_worker()
        node_start = time.perf_counter() - t0
        two = _timed_batch(cluster.address, cluster.env, n)
    finally:
        cluster.stop()
    return {
        "ray_cluster_walks": n,
        "ray_cluster_serial_s": serial["batch_s"],
        "ray_cluster_one_node_s": one["batch_s"],
        "ray_cluster_two_nodes_s": two["batch_s"],
        "ray_cluster_connect_s": two["connect_s"],
        "ray_cluster_first_walks_s": two["warm_s"],
        "ray_cluster_node_start_s": node_start,
        "ray_cluster_overhead": one["batch_s"] / serial["batch_s"],
        "ray_cluster_speedup": one["batch_s"] / two["batch_s"],
        "ray_cluster_vs_serial": serial["batch_s"] / two["batch_s"],
    }
