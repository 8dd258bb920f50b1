"""hsrwalk sweep: grid expansion, cases, exact errors for bad sweep specs, and resume."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
import yaml

from hsrwalk.errors import SpecError
from hsrwalk.experiment.sweep import check, expand, points, run_sweep, swept
from hsrwalk.report.figures import sweep_figures
from hsrwalk.spec.sweep import load_sweep

from .conftest import ROOT

EXPERIMENT = str(ROOT / "experiments" / "paper-table3.yaml")


def _write(tmp_path: Path, body: dict) -> Path:
    f = tmp_path / "sweep.yaml"
    f.write_text(yaml.safe_dump({"experiment": EXPERIMENT, **body}))
    return f


def test_expand_is_the_product_in_order():
    """The grid is the Cartesian product in the order written, the last key fastest."""
    got = expand({"a": [1, 2], "b": ["x", "y", "z"]})
    assert len(got) == 6
    assert got[:3] == [{"a": 1, "b": "x"}, {"a": 1, "b": "y"}, {"a": 1, "b": "z"}]
    assert got[3] == {"a": 2, "b": "x"}


def test_cases_cross_the_grid(tmp_path):
    """Each case is crossed with every grid combination and named in ``case``."""
    spec = load_sweep(
        _write(tmp_path, {"cases": {"hard": {"sim.contact.model": "rigid"}, "soft": {
            "sim.contact.model": "compliant"}}, "grid": {"condition": ["constant", "cpg"]}})
    )  # fmt: skip
    got = points(spec)
    assert [(p["case"], p["condition"]) for p in got] == [
        ("hard", "constant"), ("hard", "cpg"), ("soft", "constant"), ("soft", "cpg"),
    ]  # fmt: skip
    assert [s.sim.contact.model for s in check(spec)] == ["rigid"] * 2 + ["compliant"] * 2


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ({"grid": {"sim.contact.stifness": [1.0]}}, r"^grid\.sim\.contact\.stifness: unknown key, got 1\.0 \(allowed: model, pad,"),
        ({"grid": {"sim.time_step": []}}, r"^grid\.sim\.time_step: must list at least one value, got \[\]$"),
        ({"grid": {"sim.time_step": ["abc"]}}, r"^grid\.sim\.time_step: must be a number s, got 'abc'$"),
        ({"grid": {"sim.time_step": 0.001}}, r"^grid\.sim\.time_step: must be a list, got 0\.001$"),
        ({"grid": {"backend": ["serial"]}}, r"^grid\.backend: not a field a walk is made of"),
        ({"grid": {"seed.x": [1]}}, r"^grid\.seed\.x: not a field a walk is made of"),
        ({"grid": {"sim.gravity.x": [1]}}, r"^grid\.sim\.gravity: must be a number m/s\^2, got \{x: 1\}$"),
        ({"grid": {"cpg.c.x": [1]}}, r"^grid\.cpg\.c\.x: cpg\.c is not a mapping$"),
        ({"grid": {"condition": ["walking"]}}, r"^grid\.condition: must be a vertical motion \(constant, constant-mean, constant-low, cpg-foot, cpg-com, cpg, cpg-feedback\), open loop or under a balance law \('\+dcm'\), got 'walking'$"),
        ({"cases": {"bad": {"sim.time_step": -1}}}, r"^cases\.bad\.sim\.time_step: must be > 0 s, got -1$"),
        ({}, r"^a sweep needs a grid or cases, got neither$"),
        ({"grid": {"sim.time_step": [0.001]}, "replicates": 0}, r"^replicates\.n: must be >= 1, got 0$"),
        ({"grid": {"replicates.model.joint_offset": [0.0]}}, r"^replicates_of: must be 'experiment' to sweep replicates\.model\.joint_offset \(the experiment's model error\), got 'sweep'$"),
    ],
)  # fmt: skip
def test_bad_sweep_specs(tmp_path, body, message):
    """Every bad sweep spec gets one line naming the field and the value, before any walk."""
    with pytest.raises(SpecError, match=message):
        check(load_sweep(_write(tmp_path, body)))


def test_a_sweep_of_the_model_error_changes_only_the_swept_factor(tmp_path):
    """With ``replicates_of: experiment``, a grid over ``replicates.model.joint_offset`` walks the
    experiment's drawn robots with that one factor changed: at 0 their encoder zeros are exact,
    and every other draw (servo gain, masses, FSR gains) is the same robot's at both points."""
    from hsrwalk.experiment.sweep import point_replicates

    model = {"kind": "model", "n": 3, "model": {"servo_gain": 0.2, "joint_offset": 0.01,
                                                "link_mass": 0.05}}  # fmt: skip
    base = yaml.safe_load(Path(EXPERIMENT).read_text())
    base = {**base, **{k: str(Path(EXPERIMENT).parent / base[k]) for k in ("robot", "cpg")}}
    exp = tmp_path / "experiment.yaml"
    exp.write_text(yaml.safe_dump({**base, "replicates": model}))
    spec = load_sweep(_write(tmp_path, {"experiment": str(exp),
        "grid": {"replicates.model.joint_offset": [0.0, 0.01]}, "replicates_of": "experiment"}))  # fmt: skip
    exact, drawn = (point_replicates(spec, e) for e in check(spec))
    assert len(exact) == len(drawn) == 3
    for a, b in zip(exact[1:], drawn[1:], strict=True):
        assert all(o == 0 for o in a.model.joint_offsets)
        assert 0 < max(abs(o) for o in b.model.joint_offsets) <= 0.01
        assert a.model._replace(joint_offsets=()) == b.model._replace(joint_offsets=())


def test_cli_bad_sweep_exit_code(tmp_path):
    """The CLI prints the one line and exits with code 2, no traceback."""
    from typer.testing import CliRunner

    from hsrwalk.cli import app

    f = _write(tmp_path, {"grid": {"sim.time_step": []}})
    res = CliRunner().invoke(app, ["sweep", str(f), "--out", str(tmp_path / "o")])
    assert res.exit_code == 2
    assert "grid.sim.time_step: must list at least one value" in res.output
    assert "Traceback" not in res.output


SMALL = {
    "grid": {"gait.foot_touchdown": ["eq6", "eased"], "condition": ["cpg"]},
    "step_length": 0.03,
    "replicates": {"n": 2, "kind": "ladder"},
    "backend": "serial",
}


def test_sweep_runs_and_resumes(tmp_path, monkeypatch):
    """A sweep writes one row per walk and a summary per point; rerun, it walks nothing again and
    gives the same tables."""
    spec = load_sweep(_write(tmp_path, SMALL), {"experiment.gait.n_steps": 2})
    out = tmp_path / "run"
    table, summary = run_sweep(spec, out)
    assert len(table) == 4 and set(table["replicate"]) == {0, 1}
    assert list(table["gait.foot_touchdown"]) == ["eq6", "eq6", "eased", "eased"]
    assert (table["outcome"] == "completed").all()
    assert set(summary["metric"]) == {"f_N", "zmp_var_x_cm2", "zmp_var_y_cm2"}
    (figure,) = sweep_figures(out, summary, swept(spec))
    assert figure == out / "figures" / "sweep-gait_foot_touchdown.png" and figure.exists()
    assert pd.read_csv(out / "sweep.csv").shape[0] == 4

    import hsrwalk.experiment.run as run_mod

    def refuse(*args, **kwargs):
        raise AssertionError("a finished walk was walked again")

    monkeypatch.setattr(run_mod, "run_walks", refuse)
    again, _ = run_sweep(spec, out)
    pd.testing.assert_frame_equal(table, again)


def test_balance_gains_sweep_into_the_dcm_walks(tmp_path):
    """A grid over ``balance.*`` with ``+dcm`` conditions gives each point's walks that law at
    that gain; the open-loop condition of the same point keeps no stabilizer."""
    from hsrwalk.experiment.sweep import point_walks

    spec = load_sweep(
        _write(tmp_path, {"grid": {"balance.k_p": [1.5, 3.0],
                                   "condition": ["cpg+dcm", "constant"]}, "replicates": 1})
    )  # fmt: skip
    got = []
    for values, exp in zip(points(spec), check(spec), strict=True):
        for c, _, _, walk in point_walks(spec, exp, values):
            got.append((c, walk.balance.kind, walk.balance.k_p))
    assert got == [
        ("cpg+dcm", "dcm", 1.5), ("constant", "open-loop", 2.0),
        ("cpg+dcm", "dcm", 3.0), ("constant", "open-loop", 2.0),
    ]  # fmt: skip


def test_shipped_dcm_sweep_holds_the_defaults():
    """experiments/sweep-dcm.yaml validates, and its grid contains the stabilizer's defaults (the
    sweep shows where the shipped gains sit)."""
    from hsrwalk.spec.balance import BalanceSpec

    spec = load_sweep(ROOT / "experiments" / "sweep-dcm.yaml")
    assert len(check(spec)) == 5 * 4 * 3 * 2 * 2
    d = BalanceSpec(kind="dcm")
    for key in ("k_p", "com_admittance", "foot_damping"):
        assert getattr(d, key) in spec.grid[f"balance.{key}"]


def test_point_values_read_fields_at_their_default(tmp_path):
    """A swept value equal to its field's default (which leaves the spec's dump, as the
    stabilizer at its defaults does) is still read back from the spec."""
    from hsrwalk.experiment.sweep import point_values

    spec = load_sweep(_write(tmp_path, {"grid": {"balance.k_p": [2.0], "sim.time_step": ["1e-3"]}}))
    (values,) = points(spec)
    (exp,) = check(spec)
    assert point_values(exp, values) == {"balance.k_p": 2.0, "sim.time_step": 0.001}
