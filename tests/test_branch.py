"""Walks branched at a push (:mod:`hsrwalk.sim.walk.branch`): the metrics of each impulse are those
of the walk run whole, bit for bit, in both engines and both of MuJoCo's loops, and walks that do
not branch are walked whole."""

from __future__ import annotations

import json

import pytest

from hsrwalk.errors import SpecError
from hsrwalk.experiment.replicates import replicates
from hsrwalk.experiment.robustness import Trial
from hsrwalk.experiment.run import disturbed_walk
from hsrwalk.experiment.tasks import run_branched, run_walks
from hsrwalk.optim.evaluators import SerialEvaluator
from hsrwalk.sim.walk import compiled
from hsrwalk.sim.walk.branch import branchable, rollout_branches
from hsrwalk.sim.walk.rollout import rollout
from hsrwalk.spec.disturbance import PushSpec
from hsrwalk.spec.experiment import ExperimentSpec, load_experiment
from hsrwalk.spec.walk import WalkSpec

from .conftest import ROOT

#: A completed walk, a fall, and completed ones after it (N s).
IMPULSES = (0.0, 6.0, 0.5, 0.3)


@pytest.fixture(scope="module")
def experiment() -> ExperimentSpec:
    return load_experiment(ROOT / "experiments" / "paper-robustness.yaml")


def _grid(
    experiment: ExperimentSpec, test: int, values: tuple[float, ...], engine: str = "mujoco"
) -> list[WalkSpec]:
    """Replicate 1's cpg-feedback walks under robustness test ``test`` at ``values``."""
    rob = experiment.robustness
    assert rob is not None
    t, rep = rob.tests[test], replicates(experiment.replicates)[1]
    key = (experiment.perturbations[0].name, "cpg-feedback", t.name)
    specs = [disturbed_walk(experiment, Trial(key, 1, 0, v), t, rep) for v in values]
    return [
        s.model_copy(update={"sim": s.sim.model_copy(update={"engine": engine})}) for s in specs
    ]


def _dumps(metrics: list) -> list[str]:
    """Each walk's metrics, every float to the bit (NaN included)."""
    return [json.dumps(m.to_dict(), default=repr) for m in metrics]


def _whole(specs: list[WalkSpec]) -> list[str]:
    return _dumps([rollout(s, keep_trace=False).metrics for s in specs])


def test_compiled_branches_are_the_whole_walks(experiment):
    """MuJoCo's compiled loop: each branch's metrics (advance included) equal the whole walk's,
    through a fall, at zero impulse and after another branch."""
    specs = _grid(experiment, 0, IMPULSES)
    assert branchable(specs)
    whole = _whole(specs)
    assert [json.loads(w)["outcome"] for w in whole] == [
        "completed",
        "fall",
        "completed",
        "completed",
    ]
    assert _dumps(rollout_branches(specs)) == whole


def test_python_loop_branches_are_the_whole_walks(experiment, monkeypatch):
    """MuJoCo's Python loop (what walks when the compiled one cannot): branches equal whole walks."""
    monkeypatch.setattr(compiled, "compiled_handle", lambda *args, **kwargs: None)
    specs = _grid(experiment, 2, (0.0, 6.0, 0.5))
    assert _dumps(rollout_branches(specs)) == _whole(specs)


@pytest.mark.parametrize("loop", ["compiled", "python"])
def test_stabilized_branches_are_the_whole_walks(experiment, monkeypatch, loop):
    """Under the DCM stabilizer (its record, estimate and COM shift copied at the branch point
    with the rest of the controller), branches equal whole walks in both of MuJoCo's loops."""
    if loop == "python":
        monkeypatch.setattr(compiled, "compiled_handle", lambda *args, **kwargs: None)
    specs = [
        s.model_copy(update={"balance": experiment.balance})
        for s in _grid(experiment, 0, (0.0, 6.0, 1.2))
    ]
    whole = _whole(specs)
    assert json.loads(whole[2])["dcm_error_rms_mm"] > 0  # the stabilizer ran
    assert _dumps(rollout_branches(specs)) == whole


def test_fsr_model_branches_are_the_whole_walks(experiment):
    """A noisy, lagging FSR model (MuJoCo, Python loop): its noise generator and filter state are
    part of the engine's snapshot, and branches equal whole walks."""
    fsr = {"noise": 2.0, "bandwidth": 30.0}
    specs = [
        s.model_copy(
            update={"sim": s.sim.model_copy(update={"fsr": s.sim.fsr.model_copy(update=fsr)})}
        )
        for s in _grid(experiment, 0, (0.0, 6.0, 0.5))
    ]
    assert _dumps(rollout_branches(specs)) == _whole(specs)


def test_pybullet_branches_are_the_whole_walks(experiment):
    """PyBullet (saveState/restoreState): branches equal whole walks, a fall among them."""
    specs = _grid(experiment, 0, (0.0, 6.0, 0.5), engine="pybullet")
    whole = _whole(specs)
    assert json.loads(whole[1])["outcome"] == "fall"
    assert _dumps(rollout_branches(specs)) == whole


def _pushed_first(specs: list[WalkSpec], push: PushSpec) -> list[WalkSpec]:
    """``specs`` with ``push`` before their pushes."""
    out = []
    for s in specs:
        d = s.disturbances.model_copy(update={"pushes": (push, *s.disturbances.pushes)})
        out.append(s.model_copy(update={"disturbances": d}))
    return out


def test_a_walk_that_falls_before_the_push_is_every_branch(experiment):
    """A fall before the branch point (an earlier push) ends every branch as the whole walks end."""
    early = PushSpec(
        step=1, phase=0.5, support="single", direction=(0, 1, 0), impulse=8.0, duration=0.1
    )
    specs = _pushed_first(_grid(experiment, 0, (0.0, 1.0)), early)
    whole = _whole(specs)
    assert json.loads(whole[0])["outcome"] == "fall"
    assert _dumps(rollout_branches(specs)) == whole


def test_a_push_never_reached_raises_as_the_whole_walk(experiment):
    """A push anchored beyond the walk's steps: a zero impulse walks, a non-zero one raises, as
    :func:`rollout` does."""
    late = [
        s.model_copy(update={"gait": s.gait.model_copy(update={"n_steps": 2})})
        for s in _grid(experiment, 0, (0.0, 0.5))
    ]
    with pytest.raises(SpecError, match="never reaches its anchor"):
        rollout(late[1], keep_trace=False)
    with pytest.raises(SpecError, match="never reaches its anchor"):
        rollout_branches(late)
    assert _dumps(rollout_branches(late[:1])) == _whole(late[:1])


def test_walks_that_differ_elsewhere_do_not_branch(experiment):
    """Terrain walks (their ground differs), walks of other conditions and walks without a push
    are not branchable, and are walked whole."""
    rough = _grid(experiment, 4, (0.0, 0.004))
    assert not branchable(rough)
    assert _dumps(rollout_branches(rough)) == _whole(rough)
    pushed = _grid(experiment, 0, (0.5, 0.5))
    other = pushed[1].model_copy(update={"condition": "constant"})
    assert branchable(pushed) and not branchable([pushed[0], other])
    assert not branchable(_grid(experiment, 4, (0.0, 0.0)))


def test_run_branched_on_the_serial_evaluator(experiment):
    """Each group one task (``done`` once per group), its metrics those of :func:`run_walks`; a
    group that raises gets error dicts, one per walk."""
    groups = [_grid(experiment, 0, (0.0, 6.0)), _grid(experiment, 1, (0.4,))]
    late = [
        s.model_copy(update={"gait": s.gait.model_copy(update={"n_steps": 2})})
        for s in _grid(experiment, 0, (0.5, 1.0))
    ]
    ticks: list[int] = []
    out = run_branched(SerialEvaluator(), [*groups, late], lambda: ticks.append(1))
    assert len(ticks) == 3
    flat = run_walks(SerialEvaluator(), [s for g in groups for s in g], records=False)
    assert json.dumps(out[:2], default=repr) == json.dumps([flat[:2], flat[2:]], default=repr)
    assert [w["outcome"] for w in out[2]] == ["error", "error"]
    assert "never reaches its anchor" in str(out[2][0]["error"])
