"""The compiled MuJoCo walk: the same walk as the Python loop, bit for bit, however it ends."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hsrwalk.sim.engines.mujoco_engine import MujocoEngine
from hsrwalk.sim.walk import compiled
from hsrwalk.sim.walk.rollout import _walk, rollout
from hsrwalk.spec import load_robot
from hsrwalk.spec.walk import WalkSpec, load_walk

from .conftest import ROOT

WALK = ROOT / "experiments" / "walk.yaml"
CALIBRATED = ROOT / "data" / "robots" / "hsrix-calibrated.yaml"


def _spec(**overrides: object) -> WalkSpec:
    spec = load_walk(WALK, {"sim.engine": "mujoco", **overrides})
    return spec.model_copy(update={"robot": load_robot(CALIBRATED)})


def _state(w: MujocoEngine) -> list[np.ndarray]:
    d = w.data
    return [d.qpos.copy(), d.qvel.copy(), d.qacc.copy(), np.array([w.time]), w.q_target]


def _both(spec: WalkSpec) -> tuple[dict, dict]:
    """The compiled walk and the Python loop's on one engine: metrics, CPG rows, end state."""
    w = MujocoEngine(spec.robot, spec.sim)
    assert compiled.compiled_handle(spec, w, keep_trace=False) is not None
    out = []
    for run in (lambda: rollout(spec, keep_trace=False, world=w), lambda: _walk(spec, w, False)):
        r = run()
        out.append(
            {
                "metrics": json.dumps(r.metrics.to_dict(), default=str),
                "cpg": r.cpg_trace.tobytes(),
                "cpg_shape": r.cpg_trace.shape,
                "events": r.events,
                "state": [a.tobytes() for a in _state(w)],
            }
        )
    return out[0], out[1]


CASES = {
    "constant": {"condition": "constant"},
    "cpg": {"condition": "cpg"},
    "cpg-feedback": {"condition": "cpg-feedback"},
    "eased touchdown, walk window": {
        "condition": "cpg-feedback",
        "gait.foot_touchdown": "eased",
        "metrics.window": "walk",
    },
    "held targets": {"condition": "cpg", "sim.interpolate_targets": False},
    "singularity": {"condition": "cpg-feedback", "gait.command.step_length": 0.09},
    "fall": {"condition": "cpg", "sim.fall.max_tilt": 0.001},
    "blow-up": {"condition": "constant", "sim.fall.max_speed": 0.05},
    "infeasible command": {"condition": "cpg", "gait.zmp_margin": 0.034},
    "FSR gain errors": {"condition": "cpg-feedback", "sim.fsr.gain_error": [0.04, -0.03]},
    "DCM stabilizer": {"condition": "cpg-feedback", "balance": {"kind": "dcm"}},
    "DCM on the ground truth": {
        "condition": "constant",
        "balance": {"kind": "dcm", "estimator": {"kind": "ground-truth"}},
    },
    "DCM, saturated at the legs' reach": {
        "condition": "constant",
        "gait.n_steps": 5,
        "gait.command.step_length": 0.04,
        "balance": {"kind": "dcm", "reach": "saturate"},
        "disturbances": {
            "pushes": [{"step": 3, "direction": "backward", "impulse": 1.6, "duration": 0.1}]
        },
    },
    "DCM, pushed": {
        "condition": "cpg",
        "balance": {"kind": "dcm"},
        "disturbances": {
            "pushes": [{"step": 1, "direction": "inward", "impulse": 1.2, "duration": 0.1}]
        },
    },
}


@pytest.mark.parametrize("case", list(CASES))
def test_compiled_walk_is_the_python_loop(case):
    """Metrics, CPG rows, events and the engine's final state (qpos, qvel, qacc, clock, targets)
    of the compiled walk equal the Python loop's bit for bit: full walks in all three conditions
    and with the options the loop reads (the DCM stabilizer among them, its estimator's errors
    included), and walks ended by the singularity, a fall, a blow-up and a command the pattern
    cannot plan."""
    a, b = _both(_spec(**CASES[case]))
    assert a == b


def test_damped_joints_walk_compiled_as_in_python():
    """A robot with joint damping and friction (MuJoCo's dampers and friction rows on): the
    compiled walk equals the Python loop's bit for bit."""
    spec = _spec(condition="cpg-feedback")
    robot = spec.robot
    joints = robot.joints.model_copy(
        update={
            name: getattr(robot.joints, name).model_copy(update={"damping": 0.05, "friction": 0.02})
            for name in type(robot.joints).model_fields
        }
    )
    spec = spec.model_copy(update={"robot": robot.model_copy(update={"joints": joints})})
    a, b = _both(spec)
    assert a == b


def test_the_cases_end_as_named():
    """Each early-ending case above ends the way it is named (so each path is exercised)."""
    expect = {
        "singularity": "singularity",
        "fall": "fall",
        "blow-up": "blowup",
        "infeasible command": "infeasible",
    }
    for case, outcome in expect.items():
        m = rollout(_spec(**CASES[case]), keep_trace=False).metrics
        assert m.outcome == outcome, case


def test_torque_limited_servos_are_the_engines(monkeypatch):
    """With every torque limit at most 2 N m, servos saturate in hundreds of samples of a walk that
    still completes; the compiled walk's re-solve (inside its loop) gives the Python loop's walk
    (the engine's) bit for bit."""
    from hsrwalk.sim.engines import mujoco_engine

    spec = _spec(condition="cpg-feedback")
    joints = spec.robot.joints
    weak = {
        n: joints.of(n).model_copy(update={"torque": min(joints.of(n).torque, 2.0)})
        for n in type(joints).model_fields
    }
    robot = spec.robot.model_copy(update={"joints": joints.model_copy(update=weak)})
    limited = []
    steps = mujoco_engine.native_step

    def counting(*args):  # the Python loop's samples whose physics hit a limit
        last = steps(*args)
        limited.append(last >= 0)
        return last

    monkeypatch.setattr(mujoco_engine, "native_step", counting)
    a, b = _both(spec.model_copy(update={"robot": robot}))
    assert a == b
    assert sum(limited) > 300  # of the walk's 2200 samples
    assert json.loads(a["metrics"])["outcome"] == "completed"


@pytest.mark.parametrize(
    "change",
    [
        {"keep_trace": True},
        {"sim.fsr.noise": 1.0},
        {"gait.changes": [{"time": 2.0, "step_length": 0.03}]},
        {"wrapped": True},
    ],
    ids=["trace", "fsr-model", "command-changes", "wrapped-physics"],
)
def test_what_needs_python_walks_in_python(change):
    """A kept trace, an FSR model, command changes or a wrapped physics step (a benchmark's timer)
    leave the walk to the Python loop."""
    overrides = {k: v for k, v in change.items() if k not in ("keep_trace", "wrapped")}
    spec = _spec(**overrides)
    w = MujocoEngine(spec.robot, spec.sim)
    if change.get("wrapped"):
        w.physics_step = lambda m, d: None
    assert compiled.compiled_handle(spec, w, bool(change.get("keep_trace"))) is None
    plain = MujocoEngine(spec.robot, _spec().sim)
    assert compiled.compiled_handle(_spec(), plain, False) is not None
