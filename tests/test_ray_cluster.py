"""A real Ray cluster on loopback: a head and a worker node started with `ray start`, as a user would.

The cluster (see :class:`bench.ray_cluster.LoopbackCluster`) has token authentication on; hsrwalk
connects with ``--ray-address`` and ships itself to the nodes by the runtime environment. The
results must equal the serial ones bit for bit, also when the worker node is killed in the middle of
a walk. The test stops the cluster by the process groups it started, never by ``ray stop``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pandas as pd
import pytest
import yaml

from bench.ray_cluster import LoopbackCluster, wait_for

from .conftest import ROOT

pytest.importorskip("ray")  # the only reason to skip

ROBOT = str(ROOT / "data" / "robots" / "hsrix-calibrated.yaml")
TABLE3 = str(ROOT / "data" / "cpg" / "paper-table3.yaml")


@pytest.fixture()
def cluster() -> Iterator[LoopbackCluster]:
    c = LoopbackCluster()
    try:
        yield c
    finally:
        c.stop()
        wait_for(lambda: not c.alive(), 30, "a process of the cluster outlived it")


def _hsrwalk(env: dict[str, str], *args: str, cwd: Path | None = None) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "hsrwalk", *args], env=env, cwd=cwd,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)  # fmt: skip


def _ok(p: subprocess.Popen, timeout: float = 600) -> None:
    _, err = p.communicate(timeout=timeout)
    assert p.returncode == 0, err.decode()


def _specs(d: Path) -> tuple[Path, Path]:
    opt = yaml.safe_load((ROOT / "experiments" / "optimize-quick.yaml").read_text())
    opt.update(robot=ROBOT, cpg=TABLE3, backend="serial")
    opt["gait"]["n_steps"] = 1
    opt["tpep"].update(max_evals=8, population=4, phase2_population=2, tournament=2)
    opt.update(replicates=2, validation_replicates=2)
    exp = yaml.safe_load((ROOT / "experiments" / "paper-table3.yaml").read_text())
    exp.update(robot=ROBOT, cpg=TABLE3, backend="serial", record=False)
    exp["gait"]["n_steps"] = 2
    exp["max_step"] = {"low": 0.02, "high": 0.10, "resolution": 0.04, "method": "stepped"}
    exp["replicates"] = 2
    (d / "opt.yaml").write_text(yaml.safe_dump(opt))
    (d / "exp.yaml").write_text(yaml.safe_dump(exp))
    return d / "opt.yaml", d / "exp.yaml"


def test_cluster_matches_serial_and_survives_a_lost_node(tmp_path, cluster):
    """optimize (by RAY_ADDRESS) and run-experiment (by --ray-address) through a two-node cluster
    equal the serial runs bit for bit; the worker node killed mid-walk loses nothing; a client
    without the token is refused in one line."""
    opt, exp = _specs(tmp_path)
    env = cluster.env
    serial = [_hsrwalk(env, "optimize", str(opt), "--out", str(tmp_path / "opt-serial")),
              _hsrwalk(env, "run-experiment", str(exp), "--out", str(tmp_path / "exp-serial"))]  # fmt: skip
    ray_opt = _hsrwalk(env | {"RAY_ADDRESS": cluster.address}, "optimize", str(opt), "--out",
                       str(tmp_path / "opt-ray"), "--backend", "ray")  # fmt: skip
    _ok(ray_opt)
    # run-experiment from another working directory, into a relative --out (the nodes' workers
    # run elsewhere), its worker node killed while it walks
    ray_exp = _hsrwalk(env, "run-experiment", str(exp), "--out", "exp-ray", "--backend", "ray",
                       "--ray-address", cluster.address, cwd=tmp_path)  # fmt: skip
    wait_for(cluster.worker_busy, 300, "the worker node never ran a walk")
    cluster.kill("worker")
    _ok(ray_exp)
    for p in serial:
        _ok(p)
    a, b = (
        json.loads((tmp_path / d / "result.json").read_text()) for d in ("opt-serial", "opt-ray")
    )
    assert a == b and a["failures"] == b["failures"] == []
    a, b = (pd.read_csv(tmp_path / d / "results.csv") for d in ("exp-serial", "exp-ray"))
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    assert not (b["outcome"] == "error").any()
    for d in a["walk_dir"].dropna():  # every final walk is there, whole, and the same
        m = [
            json.loads((tmp_path / r / d / "metrics.json").read_text())
            for r in ("exp-serial", "exp-ray")
        ]
        assert m[0] == m[1]
        t = [pd.read_parquet(tmp_path / r / d / "trace.parquet") for r in ("exp-serial", "exp-ray")]
        pd.testing.assert_frame_equal(t[0], t[1], check_exact=True)
    count = [
        len(list((tmp_path / r / "rollouts").glob("*.json"))) for r in ("exp-serial", "exp-ray")
    ]
    assert count[0] == count[1]  # no walk lost or failed (failed ones are not cached)
    # no token: refused with Ray's own instructions, on one line
    from ray._private.authentication.authentication_constants import TOKEN_AUTH_ERROR_MESSAGE

    bare = {k: v for k, v in env.items() if k != "RAY_AUTH_TOKEN_PATH"} | {"HOME": str(tmp_path)}
    p = _hsrwalk(bare, "optimize", str(opt), "--out", str(tmp_path / "x"), "--ray-address",
                 cluster.address)  # fmt: skip
    _, err = p.communicate(timeout=120)
    assert p.returncode == 2
    assert err.decode() == f"error: ray cluster {cluster.address}: {TOKEN_AUTH_ERROR_MESSAGE}\n"


def test_no_cluster_at_the_address(tmp_path):
    """An address where nothing listens is refused at once, in one line (Ray would retry minutes)."""
    from bench.ray_cluster import HEAD_IP, free_port

    opt, _ = _specs(tmp_path)
    address = f"{HEAD_IP}:{free_port()}"
    p = _hsrwalk({**os.environ, "RERUN_ANALYTICS": "0"}, "optimize", str(opt), "--out",
                 str(tmp_path / "x"), "--ray-address", address)  # fmt: skip
    _, err = p.communicate(timeout=120)
    assert p.returncode == 2
    assert err.decode() == (
        f"error: ray cluster {address}: cannot connect: Connection refused "
        "(is `ray start --head` running there, and the port open?)\n"
    )
