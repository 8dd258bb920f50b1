"""`optimize --resume`'s spec: the run directory's resolved spec, with overrides re-validated."""

from __future__ import annotations

import pytest

from hsrwalk.errors import RunDirError, SpecError
from hsrwalk.experiment.optimize import load_run_spec
from hsrwalk.experiment.runs import init_run_dir
from hsrwalk.spec.optimize import load_optimize

from .conftest import ROOT


@pytest.fixture
def run(tmp_path):
    spec = load_optimize(ROOT / "experiments" / "optimize-quick.yaml")
    init_run_dir(tmp_path / "run", spec, spec.seed)
    return spec, tmp_path / "run"


def test_resolved_spec_comes_back(run):
    """Without overrides the run directory's spec is the one it was started with."""
    spec, path = run
    assert load_run_spec(path) == spec
    assert load_run_spec(path, {}) == spec


def test_overrides_are_set_and_validated(run):
    """Overrides (dotted paths) change only what they name; a bad one is refused by path."""
    spec, path = run
    resumed = load_run_spec(path, {"workers": 3, "tpep.max_evals": 64})
    assert resumed.workers == 3 and resumed.tpep.max_evals == 64
    assert resumed.model_copy(update={"workers": spec.workers, "tpep": spec.tpep}) == spec
    with pytest.raises(SpecError, match=r"^backend: "):
        load_run_spec(path, {"backend": "abacus"})


def test_not_a_run_directory(tmp_path):
    """A directory without spec.resolved.yaml is refused by name."""
    with pytest.raises(RunDirError, match=r"not an optimisation run directory"):
        load_run_spec(tmp_path)
