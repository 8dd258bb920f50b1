"""Run directories: one run at a time (a lock naming its holder), a stale lock taken over, one spec."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

from hsrwalk.errors import RunDirBusyError, RunDirSpecError
from hsrwalk.experiment.lock import LOCK_NAME, RunDirLock, claim_run_dir
from hsrwalk.spec.experiment import load_experiment

from .conftest import ROOT

ROBOT = str(ROOT / "data" / "robots" / "hsrix-calibrated.yaml")
TABLE3 = str(ROOT / "data" / "cpg" / "paper-table3.yaml")
HOST = socket.gethostname()


def _spec(tmp_path: Path, name: str, resolution: float) -> Path:
    exp = yaml.safe_load((ROOT / "experiments" / "paper-table3.yaml").read_text())
    exp.update(robot=ROBOT, cpg=TABLE3, backend="serial", record=False)
    exp["gait"]["n_steps"] = 1
    exp["max_step"] = {"low": 0.02, "high": 0.10, "resolution": resolution, "method": "stepped"}
    exp["replicates"] = 2
    f = tmp_path / name
    f.write_text(yaml.safe_dump(exp))
    return f


def _cli(*args: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "hsrwalk", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env={**os.environ, "RERUN_ANALYTICS": "0"},
    )


def _finish(p: subprocess.Popen, timeout: float = 300) -> tuple[int, str]:
    _, err = p.communicate(timeout=timeout)
    return p.returncode, err.decode()


def _holder(run: Path, pid: int, timeout: float = 60) -> dict:
    """The lock record once ``pid`` holds ``run``."""
    t0 = time.time()
    while time.time() - t0 < timeout:
        try:
            rec = json.loads((run / LOCK_NAME).read_text())
            if rec["pid"] == pid:
                return rec
        except (OSError, ValueError, KeyError):
            pass
        time.sleep(0.05)
    raise TimeoutError(f"pid {pid} never held {run}")


def test_concurrent_runs_stale_lock_and_second_spec(tmp_path):
    """A second run on a held directory is refused naming the holder; killed, its lock is taken over
    and the run resumes; another spec is refused; --force starts the directory afresh."""
    spec, other = _spec(tmp_path, "a.yaml", 0.02), _spec(tmp_path, "b.yaml", 0.04)
    out = tmp_path / "run"
    first = _cli("run-experiment", str(spec), "--out", str(out))
    rec = _holder(out, first.pid)
    code, err = _finish(_cli("run-experiment", str(spec), "--out", str(out)))
    assert code == 2
    assert err == (
        f"error: {out}: in use by pid {first.pid} on host {HOST} since {rec['started']} "
        "(use another --out, or wait for it)\n"
    )
    assert first.poll() is None  # the refused run did not disturb the first one
    first.send_signal(signal.SIGKILL)
    first.wait(timeout=60)
    code, err = _finish(_cli("run-experiment", str(spec), "--out", str(out)))
    assert code == 0, err
    assert err.splitlines()[0] == (
        f"warning: {out}: taking over the stale lock of pid {first.pid} on host {HOST} since "
        f"{rec['started']} (that run was stopped)"
    )
    assert (out / LOCK_NAME).read_text() == ""  # a clean stop leaves no stale lock
    code, err = _finish(_cli("run-experiment", str(other), "--out", str(out)))
    assert code == 2
    assert err == (
        f"error: {out}: belongs to another spec (its spec.resolved.yaml differs); "
        "use a new --out, or --force to start it afresh\n"
    )
    code, err = _finish(_cli("run-experiment", str(other), "--out", str(out), "--force"))
    assert code == 0, err
    assert load_experiment(out / "spec.resolved.yaml") == load_experiment(other)
    walks = {p.name for p in (out / "walks" / "nominal").iterdir()}
    table = pd.read_csv(out / "results.csv")
    assert walks == {Path(w).name for w in table["walk_dir"].dropna()}  # only the second spec's


def test_lock_in_process(tmp_path, monkeypatch):
    """The lock excludes a second holder even in one process, and a run dir keeps its spec."""
    held = RunDirLock(tmp_path / "r")
    try:
        with pytest.raises(RunDirBusyError, match=r"r: in use by pid \d+ on host "):
            RunDirLock(tmp_path / "r")
    finally:
        held.release()
    spec = load_experiment(_spec(tmp_path, "a.yaml", 0.02))
    with claim_run_dir(tmp_path / "r", spec, 0) as existing:
        assert not existing
    faster = spec.model_copy(update={"backend": "pool", "workers": 2, "ray_address": "auto"})
    with claim_run_dir(tmp_path / "r", faster, 0) as existing:  # where it runs may change
        assert existing
    longer = spec.model_copy(update={"cpg_warmup": 1.0})
    with (
        pytest.raises(RunDirSpecError, match="belongs to another spec"),
        claim_run_dir(tmp_path / "r", longer, 0),
    ):
        pass
    assert (tmp_path / "r" / LOCK_NAME).read_text() == ""


def test_optimize_refuses_a_held_or_foreign_run_dir(tmp_path):
    """optimize: a directory held by another process, or of another spec, is refused in one line."""
    opt = yaml.safe_load((ROOT / "experiments" / "optimize-quick.yaml").read_text())
    opt.update(robot=ROBOT, cpg=TABLE3, backend="serial", replicates=2, validation_replicates=2)
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    a.write_text(yaml.safe_dump(opt))
    b.write_text(yaml.safe_dump({**opt, "seed": opt.get("seed", 0) + 1}))
    out = tmp_path / "run"
    held = RunDirLock(out)
    try:
        started = json.loads((out / LOCK_NAME).read_text())["started"]
        code, err = _finish(_cli("optimize", str(a), "--out", str(out)))
    finally:
        held.release()
    assert code == 2
    assert err == (
        f"error: {out}: in use by pid {os.getpid()} on host {HOST} since {started} "
        "(use another --out, or wait for it)\n"
    )
    from hsrwalk.spec.optimize import load_optimize

    with claim_run_dir(out, load_optimize(a), 0):
        pass
    code, err = _finish(_cli("optimize", str(b), "--out", str(out)))
    assert code == 2
    assert err == (
        f"error: {out}: belongs to another spec (its spec.resolved.yaml differs); "
        "use a new --out, or --force to start it afresh\n"
    )


def test_a_resumed_run_records_each_resume(tmp_path, monkeypatch):
    """Continuing a run appends the resuming process's commit and start to provenance.json's
    ``resumes``; the first start's record stays as it was."""
    from hsrwalk.experiment import runs

    spec = load_experiment(_spec(tmp_path, "a.yaml", 0.02))
    monkeypatch.setattr(runs, "git_commit", lambda: "first")
    with claim_run_dir(tmp_path / "r", spec, 0):
        pass
    for commit in ("second", "third"):
        monkeypatch.setattr(runs, "git_commit", lambda c=commit: c)
        with claim_run_dir(tmp_path / "r", spec, 0) as existing:
            assert existing
    data = json.loads((tmp_path / "r" / "provenance.json").read_text())
    assert data["git_commit"] == "first" and data["seed"] == 0
    assert [r["git_commit"] for r in data["resumes"]] == ["second", "third"]
    assert all("started" in r and "packages" in r for r in data["resumes"])
