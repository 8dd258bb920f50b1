"""Faults: SIGKILL and SIGINT in the middle of optimize and run-experiment, then resume."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

from .conftest import ROOT

ROBOT = str(ROOT / "data" / "robots" / "hsrix-calibrated.yaml")
TABLE3 = str(ROOT / "data" / "cpg" / "paper-table3.yaml")


def _default_sigint() -> None:
    # a background job inherits SIGINT ignored; Python then never raises KeyboardInterrupt
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _cli(*args: str) -> subprocess.Popen:
    env = {**os.environ, "RERUN_ANALYTICS": "0"}
    return subprocess.Popen(
        [sys.executable, "-m", "hsrwalk", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=env,
        preexec_fn=_default_sigint,
    )


def _wait_for(pred, timeout: float = 120.0) -> None:
    t0 = time.time()
    while not pred():
        if time.time() - t0 > timeout:
            raise TimeoutError
        time.sleep(0.05)


def _all_files_whole(run: Path) -> None:
    """Every file of a run directory parses: nothing was left truncated."""
    for f in run.rglob("*"):
        if f.name.startswith(".") and f.suffix == ".tmp":
            continue  # a temporary sibling that was never renamed is not an output
        if f.suffix == ".json":
            json.loads(f.read_text())
        elif f.suffix == ".yaml":
            yaml.safe_load(f.read_text())
        elif f.suffix == ".parquet":
            pd.read_parquet(f)
        elif f.suffix == ".csv":
            pd.read_csv(f)


@pytest.fixture(scope="module")
def opt_spec(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("spec")
    opt = yaml.safe_load((ROOT / "experiments" / "optimize-quick.yaml").read_text())
    opt.update(robot=ROBOT, cpg=TABLE3, backend="serial")
    opt["gait"]["n_steps"] = 1
    opt["tpep"].update(max_evals=12, population=3, phase2_population=2, tournament=2)
    opt.update(replicates=2, validation_replicates=2)
    f = d / "opt.yaml"
    f.write_text(yaml.safe_dump(opt))
    return f


@pytest.fixture(scope="module")
def opt_reference(opt_spec, tmp_path_factory) -> dict:
    out = tmp_path_factory.mktemp("ref") / "run"
    p = _cli("optimize", str(opt_spec), "--out", str(out))
    assert p.wait(timeout=300) == 0, p.stderr.read().decode()
    return json.loads((out / "result.json").read_text())


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT])
def test_optimize_killed_and_resumed(tmp_path, opt_spec, opt_reference, sig):
    """optimize killed after its second generation resumes to the uninterrupted result, bit for bit."""
    out = tmp_path / "run"
    p = _cli("optimize", str(opt_spec), "--out", str(out))
    ck = out / "tpep.ckpt"

    import pickle
    import random

    rng = random.Random(int(sig))  # a random but repeatable kill point: after 1 to 3 generations
    gens, delay = rng.randint(1, 3), rng.uniform(0.0, 0.4)

    def generations_done() -> bool:
        try:
            return len(pickle.loads(ck.read_bytes()).history) >= gens
        except Exception:
            return False

    _wait_for(generations_done)
    time.sleep(delay)
    p.send_signal(sig)
    code = p.wait(timeout=60)
    assert code == (-9 if sig == signal.SIGKILL else 130)
    if sig == signal.SIGINT:
        assert b"resume with  hsrwalk optimize --resume" in p.stderr.read()
    _all_files_whole(out)
    r = _cli("optimize", "--resume", str(out))
    assert r.wait(timeout=300) == 0, r.stderr.read().decode()
    assert json.loads((out / "result.json").read_text()) == opt_reference
    _all_files_whole(out)


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT])
def test_run_experiment_killed_and_resumed(tmp_path, sig):
    """run-experiment killed mid-search resumes without redoing a finished walk, to the same table."""
    exp = yaml.safe_load((ROOT / "experiments" / "paper-table3.yaml").read_text())
    exp.update(robot=ROBOT, cpg=TABLE3, backend="serial", record=False)
    exp["gait"]["n_steps"] = 1
    exp["max_step"] = {"low": 0.02, "high": 0.10, "resolution": 0.02, "method": "stepped"}
    exp["replicates"] = 2
    spec = tmp_path / "exp.yaml"
    spec.write_text(yaml.safe_dump(exp))
    ref = tmp_path / "ref"
    assert _cli("run-experiment", str(spec), "--out", str(ref)).wait(timeout=300) == 0
    out = tmp_path / "run"
    p = _cli("run-experiment", str(spec), "--out", str(out))
    cache = out / "rollouts"
    import random

    done = random.Random(int(sig)).randint(2, 8)  # a random but repeatable kill point
    _wait_for(lambda: cache.exists() and len(list(cache.glob("*.json"))) >= done)
    p.send_signal(sig)
    code = p.wait(timeout=60)
    assert code == (-9 if sig == signal.SIGKILL else 130)
    _all_files_whole(out)
    before = {f.name: f.stat().st_mtime_ns for f in cache.glob("*.json")}
    assert _cli("run-experiment", str(spec), "--out", str(out)).wait(timeout=300) == 0
    after = {f.name: f.stat().st_mtime_ns for f in cache.glob("*.json")}
    assert all(after[k] == v for k, v in before.items())  # finished walks were not redone
    a = pd.read_csv(ref / "results.csv").drop(columns=["walk_dir"])
    b = pd.read_csv(out / "results.csv").drop(columns=["walk_dir"])
    pd.testing.assert_frame_equal(a, b)


def _children(pid: int) -> list[int]:
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def test_optimize_survives_killed_worker(tmp_path, opt_spec, opt_reference):
    """SIGKILL of a pool worker during optimize: the run completes with the serial result, bit for bit."""
    spec = yaml.safe_load(opt_spec.read_text())
    spec.update(backend="pool", workers=2)
    f = tmp_path / "opt.yaml"
    f.write_text(yaml.safe_dump(spec))
    out = tmp_path / "run"
    p = _cli("optimize", str(f), "--out", str(out))
    _wait_for(lambda: (out / "tpep.ckpt").exists() and len(_children(p.pid)) >= 3)
    workers = [
        c for c in _children(p.pid) if b"spawn_main" in Path(f"/proc/{c}/cmdline").read_bytes()
    ]
    assert workers, "no pool worker found"
    time.sleep(0.5)  # let the next generation's walks start
    os.kill(workers[-1], signal.SIGKILL)
    assert p.wait(timeout=300) == 0, p.stderr.read().decode()
    assert (
        not Path(f"/proc/{workers[-1]}").exists()
        or b"spawn_main" not in Path(f"/proc/{workers[-1]}/cmdline").read_bytes()
    )
    result = json.loads((out / "result.json").read_text())
    assert result == opt_reference
